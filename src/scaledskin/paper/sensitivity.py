"""How the findings of the normalised studies (P7-P11) depend on the two parameters the
paper leaves unstated for them: the membrane thickness ``t_m / L_m`` and the contact
modulus ratio ``E_ct / E``.

The defaults (:data:`.designs.MEMBRANE_THICKNESS_STAR`, :data:`.designs.CONTACT_MODULUS_RATIO`)
are the experiment's and stay so: this module measures, it does not tune. Each grid point
runs the figures of :data:`NORMALISED` with the two values set on every design
(:func:`findings_at`, a pure function of its arguments), and :class:`Sensitivity` says for
each finding at which points it holds. The runner that spreads the points over worker
processes and writes the files is :mod:`scaledskin.face.sensitivity`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .designs import CONTACT_MODULUS_RATIO, MEMBRANE_THICKNESS_STAR
from .figures import FIGURES
from .findings import Finding

__all__ = ["MODULUS_RATIOS", "NORMALISED", "THICKNESS_STARS", "Sensitivity",
           "SensitivityRow", "findings_at"]

#: the figures of the normalised studies (designs built by :func:`.designs.normalised`),
#: and the findings each judges
NORMALISED = {"fig6": ("P7",), "fig7": ("P8",), "fig9": ("P9",), "fig10": ("P10", "P11")}
#: the default grid: t_m / L_m from half to 1.5 times the experiment's (0.7 to 2.1 mm on
#: the 50 mm strip) ...
THICKNESS_STARS = tuple(f * MEMBRANE_THICKNESS_STAR for f in (0.5, 0.75, 1.0, 1.25, 1.5))
#: ... and E_ct / E from two decades below the experiment's to one above (soft polymer to
#: ceramic scales against the same membrane)
MODULUS_RATIOS = tuple(f * CONTACT_MODULUS_RATIO for f in (0.01, 0.1, 1.0, 10.0))


def findings_at(figure: str, membrane_thickness_star: float, contact_modulus_ratio: float,
                limits: dict | None = None, tolerances: dict | None = None) -> list[Finding]:
    """The findings of ``figure`` (a key of :data:`NORMALISED`) with ``t_m / L_m`` and
    ``E_ct / E`` set on every one of its designs, the rigid bond, and ``limits`` (None: the
    designs' defaults; :data:`.designs.NO_LIMITS`: the paper's plain model).

    Raises
    ------
    KeyError
        ``figure`` is not a normalised study.
    """
    if figure not in NORMALISED:
        raise KeyError(f"{figure!r} is not a normalised study; choose from "
                       f"{', '.join(NORMALISED)}")
    unstated = {"membrane_thickness_star": float(membrane_thickness_star),
                "contact_modulus_ratio": float(contact_modulus_ratio)}
    found = FIGURES[figure](tolerances=tolerances, limits=limits, unstated=unstated)
    return list(found.findings)


@dataclass(frozen=True)
class SensitivityRow:
    """One finding at one grid point: whether it held, and the tool's own numbers."""

    membrane_thickness_star: float
    contact_modulus_ratio: float
    key: str
    agreed: bool
    tool: str


def _fmt(value: float) -> str:
    return f"{value:.3g}"


@dataclass(frozen=True)
class Sensitivity:
    """The findings over a grid of ``(t_m / L_m, E_ct / E)`` points, one row per finding
    and point; ``limits``: a label of the limits the designs ran with."""

    rows: tuple[SensitivityRow, ...]
    limits: str = "default limits"

    @property
    def keys(self) -> list[str]:
        """The findings, in order of first appearance."""
        return list(dict.fromkeys(r.key for r in self.rows))

    @property
    def points(self) -> list[tuple[float, float]]:
        """The grid points ``(t_m / L_m, E_ct / E)``, sorted."""
        return sorted({(r.membrane_thickness_star, r.contact_modulus_ratio)
                       for r in self.rows})

    def held(self, key: str) -> dict[tuple[float, float], bool]:
        """Whether ``key`` held, at each grid point where it was judged."""
        return {(r.membrane_thickness_star, r.contact_modulus_ratio): r.agreed
                for r in self.rows if r.key == key}

    def sentence(self, key: str) -> str:
        """Where ``key`` holds over the grid, in one sentence."""
        held = self.held(key)
        yes = sorted(p for p, ok in held.items() if ok)
        default = (MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO)
        at_default = ("" if default not in held else
                      " (it holds at the defaults)" if held[default] else
                      " (not at the defaults)")
        if not yes:
            return (f"{key}: no point of the grid makes it hold ({len(held)} points, "
                    f"t_m/L_m {self._span(0)}, E_ct/E {self._span(1)}, {self.limits}).")
        if len(yes) == len(held):
            return (f"{key}: holds at every one of the {len(held)} points (t_m/L_m "
                    f"{self._span(0)}, E_ct/E {self._span(1)}, {self.limits}).")
        by_thickness: dict[float, list[float]] = {}
        for t, e in yes:
            by_thickness.setdefault(t, []).append(e)
        where = "; ".join(f"t_m/L_m = {_fmt(t)} with E_ct/E = "
                          + ", ".join(_fmt(e) for e in es)
                          for t, es in by_thickness.items())
        return (f"{key}: holds at {len(yes)} of {len(held)} points{at_default}: "
                f"{where} ({self.limits}).")

    def _span(self, axis: int) -> str:
        values = sorted({p[axis] for p in self.points})
        return f"{_fmt(values[0])}-{_fmt(values[-1])}" if len(values) > 1 else _fmt(values[0])
