"""Newton-Raphson with a backtracking line search on the free DOFs of a model.

The solver sees an objective ``evaluate(q) -> Evaluation`` and index arrays; it never
changes the model. Convergence needs both the scaled residual and the scaled increment below
their tolerances (residuals in units of ``energy_scale``, increments in ``dof_scale``).
Failure is a status, not an exception.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

__all__ = ["NewtonResult", "SolverSettings", "factorize", "newton", "shifted_step"]

MAX_STEP = 0.2  # largest scaled Newton step: 20 % of L_m in position, 0.2 rad in rotation


@dataclass(frozen=True)
class SolverSettings:
    """Numerical settings of the Newton loop and the path follower.

    Parameters
    ----------
    residual_tolerance : float
        Max scaled residual ``|g_i| s_i / W``, dimensionless, on the free DOFs; ``W`` is the
        load level, ``E I / L_m`` plus the largest scaled reaction ``|g_j| s_j`` on the
        prescribed DOFs (so stiff designs under large loads are judged relative to them).
    increment_tolerance : float
        Max scaled Newton increment ``|dq_i| / s_i``, dimensionless.
    max_iterations : int
        Newton iterations per step before the step is cut.
    max_cuts : int
        Successive halvings of a step before the path gives up (status ``diverged``).
    stability_check : bool
        Follow stable equilibria: Newton steps descend the energy (a shifted tangent where
        it is not positive definite), every converged state is checked for positive
        definiteness, and an unstable one is left along the lowest eigenvector. ``False``
        gives plain Newton on the residual, which converges to any equilibrium.
    """

    residual_tolerance: float = 1e-8
    increment_tolerance: float = 1e-8
    max_iterations: int = 25
    max_cuts: int = 10
    line_search_steps: int = 20
    stability_check: bool = True


@dataclass(frozen=True)
class NewtonResult:
    """Outcome of one Newton solve; ``evaluation`` is the objective at ``q``.

    ``started_unstable``: the tangent at the start (the predictor) was not positive
    definite, i.e. the continued branch had lost stability within the step.
    """

    q: np.ndarray
    evaluation: object
    converged: bool
    iterations: int
    residual: float
    started_unstable: bool = False


def factorize(matrix: np.ndarray):
    """Cholesky factor of a symmetric matrix, or ``None`` if it is not positive definite."""
    try:
        return scipy.linalg.cho_factor(matrix, check_finite=False)
    except np.linalg.LinAlgError:
        return None


def shifted_step(matrix: np.ndarray, rhs: np.ndarray):
    """Solve with a symmetric matrix that is not positive definite, shifted just enough to
    be: ``(A + mu I) x = b`` with ``mu = 1.5 |lambda_min|``. The step descends the energy.

    Returns
    -------
    step : (m,) array, or None if even the shifted matrix does not factorise
    lowest : float, the lowest eigenvalue ``lambda_min``
    mode : (m,) array, its unit eigenvector
    """
    values, vectors = scipy.linalg.eigh(matrix, subset_by_index=[0, 0])
    shift = 1.5 * abs(values[0]) + 1e-12 * np.abs(matrix).max()
    factor = factorize(matrix + shift * np.eye(len(rhs)))
    step = None if factor is None else scipy.linalg.cho_solve(factor, rhs, check_finite=False)
    return step, float(values[0]), vectors[:, 0]


def _direction(matrix: np.ndarray, rhs: np.ndarray, scale: np.ndarray,
               descend: bool) -> tuple[np.ndarray | None, bool, bool]:
    """Newton direction, whether it descends the energy, whether the tangent is definite.

    With ``descend`` and a tangent that is not positive definite (an iterate deep in a
    stiff contact, or past a bifurcation), the tangent is shifted, in scaled variables,
    just enough to be positive definite (:func:`shifted_step`): the step still lowers the
    energy.
    """
    factor = factorize(matrix)
    if factor is not None:
        return scipy.linalg.cho_solve(factor, rhs, check_finite=False), True, True
    if descend:
        step, _, _ = shifted_step(matrix * scale[:, None] * scale[None, :], rhs * scale)
        if step is not None:
            return scale * step, True, False
    try:
        return scipy.linalg.solve(matrix, rhs, assume_a="sym", check_finite=False), False, False
    except (np.linalg.LinAlgError, ValueError):
        return None, False, False


def load_level(gradient: np.ndarray, free: np.ndarray, scale: np.ndarray,
               energy_scale: float) -> float:
    """``W``: the energy scale plus the largest scaled reaction on the prescribed DOFs."""
    reactions = np.abs(gradient * scale)
    reactions[free] = 0.0
    return energy_scale + float(reactions.max())


def residual_floor(h_ff: np.ndarray, q_free: np.ndarray, s_free: np.ndarray,
                   level: float) -> np.ndarray:
    """Scaled residual that round-off alone produces: a DOF of stiffness ``H_ii`` at
    coordinate ``q_i`` cannot be placed closer than ``eps (|q_i| + s_i)``, which leaves a
    force ``H_ii eps (|q_i| + s_i)``; times 10 for safety. Matters only for the stiff
    contact penalty, whose forces come out of coordinate differences near round-off."""
    stiffness = np.abs(np.diagonal(h_ff))
    return 10.0 * np.finfo(float).eps * stiffness * (np.abs(q_free) + s_free) * s_free / level


def newton(evaluate: Callable, q0: np.ndarray, free: np.ndarray, scale: np.ndarray,
           energy_scale: float, settings: SolverSettings) -> NewtonResult:
    """Solve ``gradient(q)[free] = 0`` from ``q0`` (prescribed DOFs already set in ``q0``).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(q, with_hessian) -> Evaluation`` with ``gradient`` and ``hessian``.
    q0 : (n,) array
        Start, with prescribed DOFs at their values.
    free : (m,) int array
        Indices of the unknown DOFs.
    scale : (n,) array
        DOF scales (length units for positions, 1 for rotations).
    energy_scale : float
        Energy that makes residuals dimensionless, force length.
    """
    q = q0.copy()
    s_free = scale[free]
    ev = evaluate(q, True)
    started_unstable = False
    with np.errstate(all="ignore"):
        level = load_level(ev.gradient, free, scale, energy_scale)
        scaled = np.abs(ev.gradient[free] * s_free) / level
        for iteration in range(settings.max_iterations + 1):
            r = ev.gradient[free]
            residual = float(scaled.max())
            if not np.isfinite(residual) or iteration == settings.max_iterations:
                break
            if iteration == 0 and residual <= 1e-3 * settings.residual_tolerance:
                return NewtonResult(q, ev, True, 0, residual)
            h_ff = ev.hessian[np.ix_(free, free)]
            dq, definite, positive = _direction(h_ff, -r, s_free, settings.stability_check)
            started_unstable = started_unstable or (iteration == 0 and not positive)
            if dq is None or not np.all(np.isfinite(dq)):
                break
            size = float(np.max(np.abs(dq / s_free)))
            if size > MAX_STEP:  # a near-singular tangent: keep the step physical
                dq *= MAX_STEP / size
            q, ev, step = _line_search(evaluate, q, ev, free, dq, s_free, residual,
                                       level, definite, settings)
            increment = float(np.max(np.abs(step * dq / s_free)))
            level = load_level(ev.gradient, free, scale, energy_scale)
            scaled = np.abs(ev.gradient[free] * s_free) / level
            allowed = np.maximum(settings.residual_tolerance,
                                 residual_floor(h_ff, q[free], s_free, level))
            if np.all(scaled <= allowed) and increment <= settings.increment_tolerance:
                return NewtonResult(q, ev, True, iteration + 1, float(scaled.max()),
                                    started_unstable)
    return NewtonResult(q, ev, False, settings.max_iterations, residual, started_unstable)


def _acceptable(ev, trial_ev, trial_res, residual, step, slope, descent):
    if not (np.isfinite(trial_res) and np.isfinite(trial_ev.energy)):
        return False
    if not descent:
        return trial_res <= (1.0 - 1e-4 * step) * residual
    if trial_ev.energy <= ev.energy + 1e-4 * step * slope:
        return True
    # at round-off level the energy cannot show the progress: let the residual judge
    noise = 1e-12 * (abs(ev.energy) + abs(trial_ev.energy)) + 1e-300
    return trial_ev.energy - ev.energy <= noise and trial_res < residual


def _line_search(evaluate, q, ev, free, dq, s_free, residual, level, definite, settings):
    """Backtrack the Newton step. With a positive definite tangent the step descends the
    energy and must decrease it (Armijo); otherwise (unstable states of a constrained
    path) the scaled residual norm is the merit."""
    best = None
    step = 1.0
    slope = float(ev.gradient[free] @ dq)
    descent = definite and slope < 0.0
    for _ in range(settings.line_search_steps):
        trial = q.copy()
        trial[free] += step * dq
        trial_ev = evaluate(trial, True)
        trial_res = float(np.max(np.abs(trial_ev.gradient[free] * s_free)) / level)
        if np.isfinite(trial_res) and (best is None or trial_res < best[2]):
            best = (trial, trial_ev, trial_res, step)
        if _acceptable(ev, trial_ev, trial_res, residual, step, slope, descent):
            return trial, trial_ev, step
        step *= 0.5
    if best is None:
        return q, ev, 0.0
    return best[0], best[1], best[3]
