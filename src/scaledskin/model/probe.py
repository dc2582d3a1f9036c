"""The landscape's probe: a stiff spring from the membrane's mid-point to a ghost DOF.

``U_probe = k/2 (y_mid(q) - p)^2`` with ``y_mid`` the height of the material point at
``s = L_m / 2`` (a node, or a point of a rigid body, through the rigid map) and ``p`` a
ghost DOF appended to the model and prescribed by the study. ``F_T = k (p - y_mid)`` is the
transverse force on the strip; ``-dU/dp`` at the ghost DOF is its reaction.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numba import njit

from .rigid import place, pull_back
from .tangent import LayoutCache

__all__ = ["ProbeSpring", "with_probe"]


@njit(cache=True, error_model="numpy")
def _terms(q, dofs, offset, k, want_h):
    _, y, ox, oy = place(q[dofs[0]], q[dofs[1]], q[dofs[2]], offset[0], offset[1])
    stretch = y - q[dofs[3]]
    g = np.zeros((1, 4))
    h = np.zeros((1, 4, 4)) if want_h else np.zeros((1, 0, 0))
    g[0, 1], g[0, 3] = k * stretch, -k * stretch
    if want_h:
        h[0, 1, 1], h[0, 3, 3] = k, k
        h[0, 1, 3] = h[0, 3, 1] = -k
    pull_back(g[0], h[0], 0, ox, oy)
    return 0.5 * k * stretch * stretch, g, h


@dataclass(frozen=True, eq=False)
class ProbeSpring:
    """One spring (an element set): ``dofs`` (1, 4) = the mid-point's carrier
    ``(x, y, theta)`` and the ghost DOF; ``offset`` (2,) the point's rigid-map offset;
    ``stiffness`` ``k`` (force / length)."""

    dofs: np.ndarray
    offset: np.ndarray
    stiffness: float
    kind: str = "probe"

    def energy(self, q: np.ndarray) -> float:
        """Spring energy, force length."""
        return float(_terms(q, self.dofs[0], self.offset, self.stiffness, False)[0])

    def energy_gradient_hessian(self, q: np.ndarray, with_hessian: bool = True):
        """Energy, gradient (1, 4) and Hessian (1, 4, 4)."""
        return _terms(q, self.dofs[0], self.offset, self.stiffness, with_hessian)


def with_probe(model, stiffness: float):
    """The model with a ghost DOF (index ``model.n_dof``, prescribed) and the probe spring
    on the mid-point; ``stiffness`` in force / length."""
    ghost = model.n_dof
    mid = model.midpoint
    spring = ProbeSpring(np.array([[*mid.dofs, ghost]], dtype=np.int64),
                         np.asarray(mid.offset, dtype=float), float(stiffness))
    y_ref = mid.position(model.q_ref)[1]
    elements = model.elements + (spring,)
    return dataclasses.replace(
        model, n_dof=ghost + 1, q_ref=np.append(model.q_ref, y_ref),
        is_rotation=np.append(model.is_rotation, False), elements=elements, probe_dof=ghost,
        layouts=LayoutCache(model.free_dofs, ghost + 1, [s.dofs for s in elements]))
