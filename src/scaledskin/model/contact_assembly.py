"""Scale-to-scale contact summed over all pairs of rigid bodies (broad and narrow phase)."""

from __future__ import annotations

import numpy as np

from .assembly import Model

__all__ = ["contact_energy", "contact_terms"]


def contact_terms(model: Model, q: np.ndarray, gradient: np.ndarray,
                  hessian: np.ndarray | None) -> tuple[float, tuple]:
    """Add the contact gradient (and Hessian) into the arrays in place; return energy, contacts."""
    if sum(1 for b in model.bodies if b.polygons) < 2:
        return 0.0, ()
    raise NotImplementedError("contact between scales arrives with issue 3")


def contact_energy(model: Model, q: np.ndarray) -> float:
    """Contact energy at ``q``, force length."""
    return contact_terms(model, q, np.zeros(model.n_dof), None)[0]
