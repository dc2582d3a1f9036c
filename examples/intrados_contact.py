"""The paper's experiment in mode Ii (figure 4): six scales close up and jam.

Run it: ``.venv/bin/python examples/intrados_contact.py`` (writes ``out/intrados``).
"""

from pathlib import Path

import scaledskin

HERE = Path(__file__).parent


def run() -> scaledskin.CompressionResult:
    """Bow the strip toward its top scales (``kappa* < 0``) and compress it by 6 mm."""
    design = scaledskin.load_design(HERE / "paper_experiment.toml")
    design = design.model_copy(update={"imperfection": scaledskin.Imperfection(
        curvature_star=-1e-4)})
    return scaledskin.compress(design, to=6.0, steps=120)


def plot(result: scaledskin.CompressionResult, out: Path = Path("out/intrados")) -> Path:
    """Write the files, the curvature profile at 6 mm, and print the contact onsets."""
    print(f"mode {result.mode}: first contact at delta_L = {result.first_contact_delta_L}, "
          f"all gaps closed at {result.all_closed_delta_L}")
    return scaledskin.save(result, out, profile_at=6.0)


if __name__ == "__main__":
    plot(run())
