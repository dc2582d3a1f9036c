"""The paper's bare strip (figure 2): compress to delta_L* = 0.2, compare with Euler.

Run it: ``.venv/bin/python examples/bare_strip.py`` (writes ``out/bare_strip``).
"""

from pathlib import Path

import scaledskin

HERE = Path(__file__).parent


def run() -> scaledskin.CompressionResult:
    """Compress the strip of ``paper_strip.toml`` by 10 mm in 100 equal steps."""
    design = scaledskin.load_design(HERE / "paper_strip.toml")
    return scaledskin.compress(design, to=10.0, steps=100)


def plot(result: scaledskin.CompressionResult, out: Path = Path("out/bare_strip")) -> Path:
    """Write the usual files; print F_cr beside the clamped Euler load."""
    print(f"F_cr = {result.critical_force:.4f} N, Euler 4 pi^2 EI / L^2 = "
          f"{result.design.membrane.euler_load:.4f} N")
    return scaledskin.save(result, out)


if __name__ == "__main__":
    plot(run())
