"""One calibrated bond: the compliant bond's layer modulus that gives the paper's measured
critical force ratio (P2: scaled over bare, about 3), all else as the design states.

The paper bonds its scales rigidly, and that model gives an F_cr ratio of 11.7 where the
experiment measured about 3 (docs/validation.md). The compliant bond
(:class:`~scaledskin.design.Bond`) has a stiffness nobody measured; here its one free
parameter, the layer's modulus ``E_b`` (shear modulus ``E_b / 3``, thickness ``t_m / 2``),
is fitted to that ratio and nothing else, so that every other finding is a prediction.
"""

from __future__ import annotations

import functools
import math

from scipy.optimize import brentq

from ..studies.compression import compress
from .designs import bare_strip, paper_experiment

__all__ = ["P2_TARGET", "calibrated_bond", "critical_force_ratio"]

#: the paper's measured critical force ratio, scaled strip over bare (figure 4, P2)
P2_TARGET = 3.0
#: the compression of figure 4 (mode Ie) as P2's finding measures it, to 2 mm: its steps
#: (0.05 mm) and so its states and its knee (below 0.5 mm) are those of the figure's 6 mm run,
#: and the jaws' contacts from 0.65 mm made the 6 mm run 4 times slower
TO, STEPS = 2.0, 40


@functools.lru_cache(maxsize=1)
def _bare_critical_force() -> float:
    return float(compress(bare_strip(), to=TO, steps=STEPS).critical_force)


def critical_force_ratio(bond: dict | None) -> float:
    """F_cr of the six-scale experiment (mode Ie, figure 4's run) over the bare strip's."""
    run = compress(paper_experiment(curvature_star=1e-4, bond=bond), to=TO, steps=STEPS)
    if run.critical_force is None:
        raise RuntimeError(f"no critical force found with bond {bond}: {run.message}")
    return float(run.critical_force) / _bare_critical_force()


@functools.lru_cache(maxsize=4)
def calibrated_bond(target: float = P2_TARGET, low: float = 0.05,
                    high: float = 45.0) -> dict:
    """The bond table ``{"modulus": E_b}`` (MPa, as the paper's designs) whose F_cr ratio is
    ``target`` to 1e-3 (Brent's method on ``log E_b`` between ``low`` and ``high``).

    Raises
    ------
    ValueError
        ``target`` lies outside the ratios of ``low`` and ``high``.
    """
    def excess(log_modulus: float) -> float:
        return critical_force_ratio({"modulus": math.exp(log_modulus)}) - target

    log_e = brentq(excess, math.log(low), math.log(high), xtol=1e-4, rtol=1e-6)
    return {"modulus": float(f"{math.exp(log_e):.4g}")}
