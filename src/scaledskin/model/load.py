"""Dead loads: a force of prescribed magnitude on one DOF, for force-controlled paths.

``V = c * q[load] * (q[target] - origin)``: the work potential of a force ``-c q[load]``
on the DOF ``target`` (``origin`` its reference value, so ``V = 0`` at rest), with
``q[load]`` a ghost DOF appended to the model and prescribed by the study (the load level,
force units), so a path in the load is a path in a prescribed DOF like any
other (:mod:`scaledskin.solve.path`), and arc length passes its limit points. The load DOF
is never free, so the set adds nothing to the free-free tangent: its Hessian couples the
target only to the load.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .tangent import LayoutCache

__all__ = ["DeadLoad", "with_dead_load"]


@dataclass(frozen=True, eq=False)
class DeadLoad:
    """One or more dead loads (an element set): ``dofs`` (k, 2) = ``(load, target)``,
    ``coefficient`` (k,) the sign and scale ``c`` of each (dimensionless), ``origin`` (k,)
    the target's reference value."""

    dofs: np.ndarray
    coefficient: np.ndarray
    origin: np.ndarray
    kind: str = "load"

    def energy(self, q: np.ndarray) -> float:
        """``sum c q_load (q_target - origin)``, force length."""
        return float(np.sum(self.coefficient * q[self.dofs[:, 0]]
                            * (q[self.dofs[:, 1]] - self.origin)))

    def energy_gradient_hessian(self, q: np.ndarray, with_hessian: bool = True):
        """Energy, gradient (k, 2) and Hessian (k, 2, 2): bilinear, so exact."""
        load, target = q[self.dofs[:, 0]], q[self.dofs[:, 1]] - self.origin
        c = self.coefficient
        gradient = np.stack([c * target, c * load], axis=1)
        hessian = np.zeros((len(c), 2, 2) if with_hessian else (len(c), 0, 0))
        if with_hessian:
            hessian[:, 0, 1] = hessian[:, 1, 0] = c
        return float(np.sum(c * load * target)), gradient, hessian


def with_dead_load(model, target: int, coefficient: float, free: np.ndarray | None = None):
    """The model with a ghost load DOF (index ``model.n_dof``, prescribed, 0 at rest) and a
    dead load ``coefficient * q[load]`` against DOF ``target``; ``free`` replaces the free
    DOFs (a force-controlled clamp frees the DOF it loads)."""
    load = model.n_dof
    element = DeadLoad(np.array([[load, target]], dtype=np.int64),
                       np.array([float(coefficient)]), np.array([float(model.q_ref[target])]))
    elements = model.elements + (element,)
    free = model.free_dofs if free is None else np.asarray(free, dtype=np.int64)
    return dataclasses.replace(
        model, n_dof=load + 1, q_ref=np.append(model.q_ref, 0.0),
        is_rotation=np.append(model.is_rotation, False), elements=elements, free_dofs=free,
        layouts=LayoutCache(free, load + 1, [s.dofs for s in elements]))
