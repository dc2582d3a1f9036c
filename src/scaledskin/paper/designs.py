"""The paper's designs as data (mm, N, MPa). Normalised studies use ``t_m / L_m = 0.028``
and ``E_ct / E = 3000 / 4.5`` where the paper gives no value (SPEC section 4)."""

from __future__ import annotations

from ..design import Design, design_from_dict

__all__ = ["PAPER_MEMBRANE", "bare_strip", "paper_experiment"]

PAPER_MEMBRANE = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}
CONTACT_MODULUS = 3000.0


def bare_strip(curvature_star: float = 1e-4) -> Design:
    """The bare polyurethane strip of figure 2."""
    return design_from_dict({"membrane": dict(PAPER_MEMBRANE), "name": "bare strip",
                             "imperfection": {"curvature_star": curvature_star}})


def paper_experiment(curvature_star: float = 1e-4, face: str = "top") -> Design:
    """Six scales t = 2.5, d = 0.5 mm (L = 7.75 mm), E_ct = 3 GPa, on one face (figure 4)."""
    return design_from_dict({
        "membrane": dict(PAPER_MEMBRANE),
        "name": "paper experiment",
        "scales": [{"face": face, "count": 6, "thickness": 2.5, "gap": 0.5,
                    "contact_modulus": CONTACT_MODULUS}],
        "imperfection": {"curvature_star": curvature_star},
    })
