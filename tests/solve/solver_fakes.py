"""What a hand-made problem's ``evaluate`` returns to the solvers in these tests."""

from dataclasses import dataclass

import numpy as np

from scaledskin.model.tangent import BandedTangent
from scaledskin.solve.problem import Problem


@dataclass
class Ev:
    """Energy, gradient, banded tangent (or None) and contact count of one state."""

    energy: float
    gradient: np.ndarray
    tangent: BandedTangent | None
    n_contacts: int = 0


def one_dof_problem(energy, gradient, curvature):
    """DOFs (t, x): DOF 0 is the path parameter, prescribed; x free. ``curvature(q)`` is
    d^2 U / dx^2, the 1 x 1 free tangent."""

    def evaluate(q, with_hessian=True):
        tangent = None
        if with_hessian:
            tangent = BandedTangent(np.array([[curvature(q)]], order="F"))
        return Ev(energy(q), gradient(q), tangent)

    def prescribe(q, t):
        q = q.copy()
        q[0] = t
        return q

    return Problem(evaluate=evaluate, energy=energy, prescribe=prescribe,
                   free=np.array([1]), scale=np.ones(2), energy_scale=1.0)
