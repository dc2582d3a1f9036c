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

__all__ = ["NewtonResult", "SolverSettings", "factorize", "newton"]


@dataclass(frozen=True)
class SolverSettings:
    """Numerical settings of the Newton loop and the path follower.

    Parameters
    ----------
    residual_tolerance : float
        Max scaled residual ``|g_i| s_i / (E I / L_m)``, dimensionless.
    increment_tolerance : float
        Max scaled Newton increment ``|dq_i| / s_i``, dimensionless.
    max_iterations : int
        Newton iterations per step before the step is cut.
    max_cuts : int
        Successive halvings of a step before the path gives up (status ``diverged``).
    stability_check : bool
        Check positive definiteness of the tangent at every converged step and leave an
        unstable branch along the lowest eigenvector.
    """

    residual_tolerance: float = 1e-8
    increment_tolerance: float = 1e-8
    max_iterations: int = 25
    max_cuts: int = 10
    line_search_steps: int = 8
    stability_check: bool = True
    max_branch_switches: int = 4


@dataclass(frozen=True)
class NewtonResult:
    """Outcome of one Newton solve; ``evaluation`` is the objective at ``q``."""

    q: np.ndarray
    evaluation: object
    converged: bool
    iterations: int
    residual: float


def factorize(matrix: np.ndarray):
    """Cholesky factor of a symmetric matrix, or ``None`` if it is not positive definite."""
    try:
        return scipy.linalg.cho_factor(matrix, check_finite=False)
    except np.linalg.LinAlgError:
        return None


def _direction(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
    factor = factorize(matrix)
    if factor is not None:
        return scipy.linalg.cho_solve(factor, rhs, check_finite=False)
    try:
        return scipy.linalg.solve(matrix, rhs, assume_a="sym", check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        return None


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
    residual = np.inf
    with np.errstate(all="ignore"):
        for iteration in range(settings.max_iterations + 1):
            r = ev.gradient[free]
            residual = float(np.max(np.abs(r * s_free)) / energy_scale)
            if not np.isfinite(residual) or iteration == settings.max_iterations:
                break
            if iteration == 0 and residual <= 1e-3 * settings.residual_tolerance:
                return NewtonResult(q, ev, True, 0, residual)
            dq = _direction(ev.hessian[np.ix_(free, free)], -r)
            if dq is None or not np.all(np.isfinite(dq)):
                break
            q, ev, step = _line_search(evaluate, q, ev, free, dq, s_free, residual,
                                       energy_scale, settings)
            increment = float(np.max(np.abs(step * dq / s_free)))
            new_residual = float(np.max(np.abs(ev.gradient[free] * s_free)) / energy_scale)
            if (new_residual <= settings.residual_tolerance
                    and increment <= settings.increment_tolerance):
                return NewtonResult(q, ev, True, iteration + 1, new_residual)
    return NewtonResult(q, ev, False, settings.max_iterations, residual)


def _line_search(evaluate, q, ev, free, dq, s_free, residual, energy_scale, settings):
    """Backtrack on the scaled residual norm; accept the full step when it helps."""
    best = None
    step = 1.0
    for _ in range(settings.line_search_steps):
        trial = q.copy()
        trial[free] += step * dq
        trial_ev = evaluate(trial, True)
        trial_res = float(np.max(np.abs(trial_ev.gradient[free] * s_free)) / energy_scale)
        if np.isfinite(trial_res) and (best is None or trial_res < best[2]):
            best = (trial, trial_ev, trial_res, step)
        if np.isfinite(trial_res) and trial_res <= (1.0 - 1e-4 * step) * residual:
            return trial, trial_ev, step
        step *= 0.5
    if best is None:
        return q, ev, 0.0
    return best[0], best[1], best[3]
