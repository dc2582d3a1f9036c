"""Scale-to-scale (and scale-to-clamp-jaw) contact as an element set whose elements are
pairs of touching bodies (``model.contact_bodies``).

The broad phase (:func:`.contact_kernel.candidate_pairs`, sort and sweep over the bodies'
boxes) finds the candidate pairs of rigid bodies at the current state; the compiled narrow
phase (:mod:`.contact_kernel`, the semantics of :mod:`.contact`) gives each pair's energy,
its gradient and Hessian on the pair's six DOFs ``(X_a, Y_a, Th_a, X_b, Y_b, Th_b)`` and the
penetrating vertices. Only the pairs that touch are elements of the evaluation: the others
add nothing, and leaving them out keeps the tangent's band narrow. A pair of bodies with
different contact moduli uses the harmonic mean ``2 / (1/E_a + 1/E_b)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .contact_kernel import ContactSet, ContactTable
from .friction import FrictionSet
from .periodic import PeriodicImage

__all__ = ["ContactElements", "ContactTerms"]


class ContactTerms(NamedTuple):
    """Contact at one state: energy (force length), ``dofs`` (n_c, 6) of the touching
    pairs, their gradients (n_c, 6) and Hessians (n_c, 6, 6), and the record table."""

    energy: float
    dofs: np.ndarray
    gradient: np.ndarray
    hessian: np.ndarray
    table: ContactTable


@dataclass(frozen=True, eq=False)
class ContactElements:
    """The contact of a model's rigid bodies and clamp jaws (``packed``: the kernel's
    arrays and law; ``friction``: Coulomb friction at its points, None where every scale
    is frictionless, :mod:`.friction`; ``image``: a periodic cell's images of its bodies,
    packed after them, whose poses follow from the cell's DOFs, :mod:`.periodic`; their
    pairs' terms come back on the cell's DOFs, 12 columns a pair instead of 6)."""

    packed: ContactSet
    kind: str = "contact"
    friction: FrictionSet | None = None
    image: PeriodicImage | None = None

    @classmethod
    def from_model(cls, model) -> ContactElements:
        packed = ContactSet.from_model(model)
        return cls(packed, friction=FrictionSet.from_model(model, packed))

    def energy(self, q: np.ndarray) -> float:
        """Contact energy at ``q``, force length (no derivatives)."""
        return float(self.packed.energy(q if self.image is None else self.image.augment(q)))

    def terms(self, q: np.ndarray, with_hessian: bool = True) -> ContactTerms:
        """Energy, derivatives and records of the touching pairs at ``q``."""
        at = q if self.image is None else self.image.augment(q)
        u, dofs, gradient, hessian, table = self.packed.energy_gradient_hessian(at)
        touching = np.unique(table.ints[:, 0])  # the pairs with a penetrating vertex
        if len(touching) < len(dofs):
            dofs, gradient, hessian = dofs[touching], gradient[touching], hessian[touching]
        if self.image is not None:
            dofs, gradient, hessian, _ = self.image.pull_back(q, dofs, gradient, hessian)
            if hessian is None:
                hessian = np.zeros((len(dofs), 12, 12))
        return ContactTerms(float(u), dofs, gradient, hessian, table)
