"""The element protocol: every term of the total potential is an element set.

An element set holds fixed-shape arrays over all its elements and offers

``dofs``
    (n_e, k) int array, the global DOF indices each element's terms act on;
``energy(q) -> float``
    the summed energy of the set at the global DOF vector ``q`` (force length), with no
    derivatives (the line search's trials);
``energy_gradient_hessian(q, with_hessian=True) -> (energy, gradient, hessian)``
    the summed energy, the per-element gradients (n_e, k) and Hessians (n_e, k, k) on
    ``dofs`` (a (n_e, 0, 0) array when ``with_hessian`` is false);
``kind``
    a short name (``"beam"``, ``"bond"``, ``"probe"``) for reports and profiles.

The assembler (:mod:`.energy`, :mod:`.tangent`) sums any sequence of sets into the energy,
the gradient on all DOFs and the banded tangent on the free DOFs; it knows nothing else of
them. Contact (:mod:`.contact_element`) follows the same protocol with a DOF map that
depends on the state: its elements are the pairs of bodies the broad phase finds.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

__all__ = ["ElementSet"]


class ElementSet(Protocol):
    """A set of elements of one type; see the module docstring."""

    kind: str
    dofs: np.ndarray

    def energy(self, q: np.ndarray) -> float: ...

    def energy_gradient_hessian(self, q: np.ndarray, with_hessian: bool = True): ...
