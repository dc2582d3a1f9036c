"""How close the tool's number must come to the paper's for a finding to be *agreed*.

Every numeric judgement of the report is one entry here, with what it compares; nothing
else in :mod:`.figures` decides a verdict by a number. ``scaledskin reproduce --tolerance
P2=0.1`` (or :func:`~scaledskin.face.reproduce.reproduce`'s ``tolerances``) changes one,
and ``report.md`` lists the values it used.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TOLERANCES", "Tolerance", "resolved"]


@dataclass(frozen=True)
class Tolerance:
    """A default value and what it bounds."""

    value: float
    meaning: str


TOLERANCES: dict[str, Tolerance] = {
    "P1": Tolerance(0.01, "relative distance of the bare strip's F_cr (the knee of its curve) "
                          "from 4 pi^2 EI / L_m^2"),
    "P2": Tolerance(0.3, "relative distance of the F_cr ratio from the paper's 'about 3'"),
    "P3_first": Tolerance(0.2, "mm: mode Ii's first contact against the paper's 1.2 mm"),
    "P3_closed": Tolerance(0.5, "mm: mode Ii's last gap closing against the paper's 4.2 mm"),
    "P4": Tolerance(2.0, "largest over smallest interior gap curvature of mode Ii at 6 mm "
                         "that is still 'near-uniform'"),
    "P5": Tolerance(0.01, "absolute, on delta_T* of mode I and of the C-to-S bifurcation "
                          "against the paper's 0.19 and 0.18"),
    "P6": Tolerance(1e-3, "|delta_T*| of the bare strip's mode II that is 'at 0'"),
    "P7_energy": Tolerance(0.01, "U0: how much higher Ii must lie than Ie for the energy to "
                                 "'rise on the intrados side' (fig. 6)"),
    "P7_shift": Tolerance(0.005, "delta_T*: how far mode II must sit toward the intrados to be "
                                 "'shifted' (fig. 6)"),
    "P8_near": Tolerance(0.02, "|delta_T*| beyond which a jam on Ie's side of the centre is "
                               "'around Ie', short of mode II (fig. 7b)"),
    "P9_centre": Tolerance(0.01, "|delta_T*| of fig. 9b's mode II that is at the centre"),
    "P9_symmetry": Tolerance(0.01, "delta_T* and U0: how far the two mode I of fig. 9b may "
                                   "differ from mirror images"),
    "P11": Tolerance(0.1, "U0: the least change of mode II's barrier across a series of fig. "
                          "10b or 10c that 'tunes' it (stable against unstable is more than 1)"),
}


def resolved(overrides: dict[str, float] | None = None) -> dict[str, float]:
    """The tolerances' values with ``overrides`` applied.

    Raises
    ------
    KeyError
        An override names no tolerance.
    """
    values = {key: t.value for key, t in TOLERANCES.items()}
    for key, value in (overrides or {}).items():
        if key not in values:
            raise KeyError(f"no tolerance named {key!r}; the report has {', '.join(values)}")
        values[key] = float(value)
    return values
