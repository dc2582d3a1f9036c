"""The paper's designs as data (mm, N, MPa). Normalised studies use ``t_m / L_m = 0.028``
and ``E_ct / E = 3000 / 4.5`` where the paper gives no value (docs/paper_findings.md)."""

from __future__ import annotations

from ..design import Design, design_from_dict

__all__ = ["CONTACT_MODULUS_RATIO", "MEMBRANE_THICKNESS_STAR", "NO_LIMITS",
           "PAPER_MEMBRANE", "bare_strip", "normalised", "normalised_design",
           "paper_experiment"]

PAPER_MEMBRANE = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}
CONTACT_MODULUS = 3000.0
#: the normalised studies' values of the two parameters the paper leaves unstated there:
#: the experiment's membrane thickness ratio t_m / L_m and contact modulus ratio E_ct / E
MEMBRANE_THICKNESS_STAR = PAPER_MEMBRANE["thickness"] / PAPER_MEMBRANE["length"]
CONTACT_MODULUS_RATIO = CONTACT_MODULUS / PAPER_MEMBRANE["modulus"]
#: every limit of :class:`~scaledskin.design.Limits` off: exactly the paper's model (linear
#: elastic, no bound on strain or bond stress), the report's third column
NO_LIMITS = {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}


def bare_strip(curvature_star: float = 1e-4) -> Design:
    """The bare polyurethane strip of figure 2."""
    return design_from_dict({"membrane": dict(PAPER_MEMBRANE), "name": "bare strip",
                             "imperfection": {"curvature_star": curvature_star}})


def _bonded(data: dict, bond: dict | None, limits: dict | None = None) -> dict:
    """The design mapping with a compliant ``[bond]`` table, or the paper's rigid bond, and
    ``[limits]`` where given (:data:`NO_LIMITS`: the paper's plain model)."""
    data = data if bond is None else {**data, "bond": dict(bond)}
    return data if limits is None else {**data, "limits": dict(limits)}


def paper_experiment(curvature_star: float = 1e-4, face: str = "top",
                     bond: dict | None = None, limits: dict | None = None) -> Design:
    """Six scales t = 2.5, d = 0.5 mm (L = 7.75 mm), E_ct = 3 GPa, on one face (figure 4);
    ``bond``: a compliant bond's table (:class:`~scaledskin.design.Bond`), None: rigid."""
    return design_from_dict(_bonded({
        "membrane": dict(PAPER_MEMBRANE),
        "name": "paper experiment",
        "scales": [{"face": face, "count": 6, "thickness": 2.5, "gap": 0.5,
                    "contact_modulus": CONTACT_MODULUS}],
        "imperfection": {"curvature_star": curvature_star},
    }, bond, limits))


def normalised(count: int, thickness_star: float, *, gap_star: float | None = None,
               length_star: float | None = None, face: str = "top",
               curvature_star: float = 1e-4, name: str | None = None,
               bond: dict | None = None, limits: dict | None = None,
               membrane_thickness_star: float = MEMBRANE_THICKNESS_STAR,
               contact_modulus_ratio: float = CONTACT_MODULUS_RATIO) -> Design:
    """A uniform design of the normalised studies on the paper's strip: ``t / L_m``, and
    ``d / L_m`` or ``L / L_m`` (the other follows from ``N_s L + (N_s + 1) d = L_m``).

    ``membrane_thickness_star`` (``t_m / L_m``) and ``contact_modulus_ratio``
    (``E_ct / E``) are the two parameters the paper leaves unstated for these studies; the
    defaults are the experiment's, 0.028 and 3000 / 4.5 (:mod:`.sensitivity` varies them).
    """
    length = PAPER_MEMBRANE["length"]
    if gap_star is None:
        gap_star = (1.0 - count * length_star) / (count + 1)
    membrane = {**PAPER_MEMBRANE, "thickness": membrane_thickness_star * length}
    return design_from_dict(_bonded({
        "membrane": membrane,
        "name": name or f"{face}, N_s={count}, t*={thickness_star:g}, d*={gap_star:.4g}",
        "scales": [{"face": face, "count": count, "thickness": thickness_star * length,
                    "gap": gap_star * length,
                    "contact_modulus": contact_modulus_ratio * PAPER_MEMBRANE["modulus"]}],
        "imperfection": {"curvature_star": curvature_star},
    }, bond, limits))


#: the public name of :func:`normalised` (``scaledskin.normalised_design``)
normalised_design = normalised
