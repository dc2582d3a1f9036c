"""A path's friction history, as the solver sees it: the problem's callables.

A frictional model (:mod:`scaledskin.model.friction`) depends on its path: every trial
state steps from the last converged one. :func:`friction_path` starts that history at the
reference state; :func:`problem_callables` gives a study's :class:`~scaledskin.solve.
problem.Problem` its ``evaluate``, ``energy`` and ``commit``: each evaluation with
derivatives (a Newton iterate) holds its Coulomb limits for the line search's trials from
it (their energy is the step's incremental potential), and each accepted state commits
the history. A frictionless model gets the plain potential and no commit.
"""

from __future__ import annotations

import numpy as np

from ..model.assembly import Model
from ..model.energy import energy, evaluate
from ..model.friction import FrictionPath

__all__ = ["friction_path", "problem_callables"]


def friction_path(model: Model) -> FrictionPath | None:
    """A fresh friction history for a path of ``model`` from its reference state, or None
    for a frictionless model."""
    if model.contact is None or model.contact.friction is None:
        return None
    return FrictionPath.start(model.q_ref)


def problem_callables(model: Model, friction: FrictionPath | None):
    """``(evaluate, energy, commit, refine, admissible)`` for a
    :class:`~scaledskin.solve.problem.Problem` of ``model`` along the history ``friction``
    (None: frictionless, the last three None)."""
    if friction is None:
        def plain_evaluate(q, with_hessian=True):
            return evaluate(model, q, with_hessian)

        def plain_energy(q):
            return energy(model, q)

        return plain_evaluate, plain_energy, None, None, None

    fixed = np.setdiff1d(np.arange(model.n_dof), model.free_dofs)

    def evaluate_along(q, with_hessian=True):
        friction.solving(np.asarray(q)[fixed])
        result = evaluate(model, q, with_hessian, friction.history, friction.lagged)
        friction.hold(result.friction)
        return result

    def energy_along(q):
        return energy(model, q, friction.history, friction.frozen)

    return (evaluate_along, energy_along, friction.commit, friction.refine,
            friction.admissible)

