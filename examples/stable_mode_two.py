"""Scales on both faces make mode II stable (figure 9b): the energy landscape.

Run it: ``.venv/bin/python examples/stable_mode_two.py`` (writes ``out/mode_two``).
"""

from pathlib import Path

import scaledskin
from scaledskin.paper.designs import normalised


def run() -> scaledskin.LandscapeResult:
    """Three scales on both faces, t / L_m = 0.04, d / L_m = 0.05, probed at delta_L* = 0.1."""
    design = normalised(3, 0.04, gap_star=0.05, face="both")
    return scaledskin.landscape(design, end_shortening_star=0.1, steps=120)


def plot(result: scaledskin.LandscapeResult, out: Path = Path("out/mode_two")) -> Path:
    """Write the landscape files and print each mode with its verdict."""
    for mode in result.modes:
        print(f"{mode.kind:>3} at delta_T* = {mode.delta_T_star:+.3f}: U* = {mode.U_star:.2f}, "
              f"{'stable' if mode.stable else 'unstable'}")
    return scaledskin.save(result, out)


if __name__ == "__main__":
    plot(run())
