"""The numpy reference of the compiled contact kernel: contact summed over every pair of
contact bodies (``model.contact_bodies``: the rigid bodies, then the clamp jaws) with the
per-pair functions of :mod:`scaledskin.model.contact` (the code the
model used before :mod:`scaledskin.model.contact_kernel`; the kernel's tests compare with it).


Broad phase: one axis-aligned box per body around all its current scales; every pair of
bodies whose boxes overlap goes to the narrow phase (:mod:`.contact`), neighbours or not.
A pair of bodies with different contact moduli uses the harmonic mean
``2 / (1/E_a + 1/E_b)``, which is ``E_ct`` for identical scales.
"""

from __future__ import annotations

import numpy as np

from scaledskin.model.assembly import Model
from scaledskin.model.contact import (
    BodyContact,
    bounding_boxes_overlap,
    pair_energy,
    pair_energy_gradient_hessian,
    polygons_at,
)

__all__ = ["BodyContact", "contact_energy", "contact_terms"]


def _candidates(model: Model, q: np.ndarray):
    """Broad phase: the current polygons of every body, and the pairs whose boxes overlap."""
    current = [polygons_at(q[body.dofs], body.polygons) for body in model.contact_bodies]
    verts = [np.concatenate(polys) for polys in current]
    boxes = np.array([np.concatenate([v.min(axis=0), v.max(axis=0)]) for v in verts])
    overlap = bounding_boxes_overlap(boxes[:, None], boxes[None, :])
    a, b = np.nonzero(np.triu(overlap, k=1))
    return current, list(zip(a.tolist(), b.tolist(), strict=True))


def _law(model: Model, a, b) -> dict:
    """Keyword arguments of the pair functions for bodies ``a`` and ``b``."""
    law = model.design.contact
    return {"width": model.design.membrane.width, "c1": law.c1, "c2": law.c2,
            "regularization": law.regularization,
            "contact_modulus": 2.0 / (1.0 / np.mean(a.contact_moduli)
                                      + 1.0 / np.mean(b.contact_moduli))}


def contact_terms(model: Model, q: np.ndarray, gradient: np.ndarray,
                  hessian: np.ndarray | None) -> tuple[float, tuple[BodyContact, ...]]:
    """Add the contact gradient (and Hessian, when given) into the arrays in place.

    Returns
    -------
    energy : float, force length
    contacts : tuple of :class:`BodyContact`
    """
    bodies = model.contact_bodies
    if len(bodies) < 2:
        return 0.0, ()
    current, pairs = _candidates(model, q)
    total, found = 0.0, []
    for i, j in pairs:
        a, b = bodies[i], bodies[j]
        u, g, h, records = pair_energy_gradient_hessian(
            q[a.dofs], q[b.dofs], a.polygons, b.polygons, a.scale_lengths, b.scale_lengths,
            current=(current[i], current[j]), **_law(model, a, b))
        if not records:
            continue
        dofs = np.concatenate([a.dofs, b.dofs])
        total += u
        gradient[dofs] += g
        if hessian is not None:
            hessian[np.ix_(dofs, dofs)] += h
        found.extend(BodyContact((i, j), r) for r in records)
    return total, tuple(found)


def contact_energy(model: Model, q: np.ndarray) -> float:
    """Contact energy at ``q``, force length (no derivatives)."""
    bodies = model.contact_bodies
    if len(bodies) < 2:
        return 0.0
    current, pairs = _candidates(model, q)
    return sum(pair_energy(q[bodies[i].dofs], q[bodies[j].dofs], bodies[i].polygons,
                           bodies[j].polygons, bodies[i].scale_lengths, bodies[j].scale_lengths,
                           current=(current[i], current[j]), **_law(model, bodies[i], bodies[j]))
               for i, j in pairs)
