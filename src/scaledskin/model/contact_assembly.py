"""Scale-to-scale contact summed over every pair of rigid bodies (broad and narrow phase).

Broad phase: one axis-aligned box per body around all its current scales; every pair of
bodies whose boxes overlap goes to the narrow phase (:mod:`.contact`), neighbours or not.
A pair of bodies with different contact moduli uses the harmonic mean
``2 / (1/E_a + 1/E_b)``, which is ``E_ct`` for identical scales.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .assembly import Model
from .contact import ContactRecord, pair_energy_gradient_hessian, polygons_at

__all__ = ["BodyContact", "contact_energy", "contact_terms"]


class BodyContact(NamedTuple):
    """One penetrating vertex between rigid bodies ``bodies = (a, b)`` (indices into
    ``model.rigid_bodies``, left to right), with the narrow phase's record."""

    bodies: tuple[int, int]
    record: ContactRecord

    @property
    def point(self) -> np.ndarray:
        return self.record.point


def _candidate_pairs(model: Model, q: np.ndarray) -> list[tuple[int, int]]:
    bodies = model.rigid_bodies
    boxes = []
    for body in bodies:
        verts = np.concatenate(polygons_at(q[body.dofs], body.polygons))
        boxes.append(np.concatenate([verts.min(axis=0), verts.max(axis=0)]))
    boxes = np.array(boxes)
    overlap = ((boxes[:, None, 0] <= boxes[None, :, 2]) & (boxes[None, :, 0] <= boxes[:, None, 2])
               & (boxes[:, None, 1] <= boxes[None, :, 3])
               & (boxes[None, :, 1] <= boxes[:, None, 3]))
    a, b = np.nonzero(np.triu(overlap, k=1))
    return list(zip(a.tolist(), b.tolist(), strict=True))


def contact_terms(model: Model, q: np.ndarray, gradient: np.ndarray,
                  hessian: np.ndarray | None) -> tuple[float, tuple[BodyContact, ...]]:
    """Add the contact gradient (and Hessian, when given) into the arrays in place.

    Returns
    -------
    energy : float, force length
    contacts : tuple of :class:`BodyContact`
    """
    bodies = model.rigid_bodies
    if len(bodies) < 2:
        return 0.0, ()
    law = model.design.contact
    width = model.design.membrane.width
    total, found = 0.0, []
    for i, j in _candidate_pairs(model, q):
        a, b = bodies[i], bodies[j]
        modulus = 2.0 / (1.0 / np.mean(a.contact_moduli) + 1.0 / np.mean(b.contact_moduli))
        u, g, h, records = pair_energy_gradient_hessian(
            q[a.dofs], q[b.dofs], a.polygons, b.polygons, a.scale_lengths, b.scale_lengths,
            width=width, contact_modulus=modulus, c1=law.c1, c2=law.c2,
            regularization=law.regularization)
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
    """Contact energy at ``q``, force length."""
    return contact_terms(model, q, np.zeros(model.n_dof), None)[0]
