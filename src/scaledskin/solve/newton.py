"""Newton-Raphson with an energy line search on the free DOFs of a problem.

The solver sees a :class:`~.problem.Problem` and never changes it. Each iteration
factorises the banded tangent once (:mod:`.linalg`); the line search's trials evaluate the
energy only, and the gradient and tangent are computed at the accepted point alone.
A state is converged when both its scaled residual and the scaled Newton step from it are
below their tolerances (residuals in units of ``energy_scale``, increments in
``dof_scale``): both are judged at the state returned, whose tangent was factorised, so
``definite`` is that state's own stability. Failure is a status, not an exception.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from . import linalg

__all__ = ["NewtonResult", "SolverSettings", "is_stable", "newton", "shifted_step"]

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
    line_search_steps : int
        Halvings of a Newton step in its line search.
    stability_check : bool
        Follow stable equilibria: Newton steps descend the energy (a shifted tangent where
        it is not positive definite), every converged state's tangent is tested for
        positive definiteness, and an unstable one is left along the lowest eigenvector.
        ``False`` gives plain Newton on the residual, which converges to any equilibrium.
    max_solves_per_step : int
        Budget of Newton solves per requested step (cuts and sub-steps included); a path
        that spends it ends with status ``step_limit``.
    predictor : ``"parabola"`` or ``"secant"``
        How a path step starts: extrapolated through the last three states (third order in
        the step, about two Newton iterations a step instead of three on smooth paths; the
        secant near contacts) or the last two. Where a step crosses a bifurcation, the
        predictor's side of the lost branch picks where Newton's descent slides to, so a
        coarse path through bifurcations (the landscape's probe) can differ with it: the
        fig. 9b mode II barrier is 1.39 or 1.71 at 120 probe steps depending on the
        design's contact modulus and the predictor, 1.71 with both at 480
        (docs/validation.md).
    continuation : bool
        Where a step still fails after ``arc_after_cuts`` cuts in a row, follow the path by
        pseudo-arc-length continuation (:mod:`.arclength`) through the trouble (a fold,
        a contact release that turns the path back) and return to steps in ``t`` past it;
        ``False`` keeps the plain displacement-controlled follower, which ends
        ``diverged`` there.
    arc_after_cuts : int
        Cuts in a row of one step before the follower turns to arc length.
    raise_on_failure : bool
        Raise :class:`~.status.StudyFailed` (carrying the result) instead of returning a
        result whose status is not ``converged``.
    """

    residual_tolerance: float = 1e-8
    increment_tolerance: float = 1e-8
    max_iterations: int = 25
    max_cuts: int = 10
    line_search_steps: int = 20
    stability_check: bool = True
    max_solves_per_step: int = 200
    predictor: str = "parabola"
    continuation: bool = True
    arc_after_cuts: int = 3
    raise_on_failure: bool = False

    def __post_init__(self):
        if self.predictor not in ("parabola", "secant"):
            raise ValueError(f"predictor = {self.predictor!r}: choose 'parabola' or 'secant'")


class NewtonResult(NamedTuple):
    """Outcome of one Newton solve; ``evaluation`` is the objective at ``q``.

    ``started_unstable``: the tangent at the start (the predictor) was not positive
    definite, i.e. the continued branch had lost stability within the step.
    ``definite``: whether the last tangent factorised (the last iterate's, within the
    increment tolerance of ``q``), None when no iteration was needed.
    ``finite``: False when the solve stopped on a non-finite energy, residual or tangent.
    """

    q: np.ndarray
    evaluation: object
    converged: bool
    iterations: int
    residual: float
    started_unstable: bool = False
    definite: bool | None = None
    finite: bool = True


def is_stable(result: NewtonResult) -> bool:
    """Whether a converged solve's state is stable: its last factorisation's verdict, or
    (no iteration needed) a Cholesky test of its tangent."""
    if result.definite is not None:
        return result.definite
    return linalg.cholesky(result.evaluation.tangent) is not None


def shifted_step(matrix, rhs: np.ndarray):
    """Solve with a symmetric band matrix that is not positive definite, shifted just
    enough to be: ``(A + mu I) x = b`` with ``mu = 1.5 |lambda_min|``. The step descends the
    energy.

    Returns
    -------
    step : (m,) array, or None if even the shifted matrix does not factorise
    lowest : float, the lowest eigenvalue ``lambda_min``
    mode : (m,) array, its unit eigenvector
    """
    lowest, mode = linalg.lowest_mode(matrix)
    shift = 1.5 * abs(lowest) + 1e-12 * linalg.max_abs(matrix)
    factor = linalg.cholesky(linalg.shifted(matrix, shift))
    return (None if factor is None else factor.solve(rhs)), lowest, mode


def _direction(tangent, rhs: np.ndarray, scale: np.ndarray, descend: bool,
               whole: bool = False):
    """Newton direction, whether it descends the energy, whether the tangent is definite.

    With ``descend`` and a tangent that is not positive definite (an iterate deep in a
    stiff contact, or past a bifurcation), the tangent is shifted, in scaled variables,
    just enough to be positive definite (:func:`shifted_step`): the step still lowers the
    energy. A tangent with an unsymmetric coupling (friction's, :mod:`scaledskin.model.
    friction`) is solved whole by LU where ``whole`` says its contacts have settled, the
    step then judged by the residual; elsewhere its symmetric part (the Hessian of the
    step's incremental potential, the Coulomb limits held) gives a descent.
    """
    if whole and getattr(tangent, "coupling", None) is not None:
        step = linalg.solve_indefinite(tangent, rhs)
        if step is not None:
            return step, False, linalg.cholesky(tangent) is not None
    factor = linalg.cholesky(tangent)
    if factor is not None:
        return factor.solve(rhs), True, True
    if not np.isfinite(tangent.band).all():
        return None, False, False
    if descend:
        step, _, _ = shifted_step(linalg.scaled(tangent, scale), rhs * scale)
        if step is not None:
            return scale * step, True, False
    return linalg.solve_indefinite(tangent, rhs), False, False


@njit(cache=True, error_model="numpy")
def _measures(gradient, is_free, free, scale, energy_scale, q, diagonal, tolerance):
    """Load level ``W``, the largest scaled residual ``|g_i| s_i / W`` on the free DOFs, and
    whether every one is within its allowance: the tolerance, or the round-off floor
    ``10 eps |H_ii| (|q_i| + s_i) s_i / W`` (a DOF of stiffness ``H_ii`` at coordinate
    ``q_i`` cannot be placed closer than ``eps (|q_i| + s_i)``; matters only for the stiff
    contact penalty). ``diagonal`` may be empty: tolerance only."""
    level = energy_scale
    for i in range(gradient.shape[0]):
        if not is_free[i]:
            level = max(level, energy_scale + abs(gradient[i] * scale[i]))
    worst, within = 0.0, True
    eps10 = 10.0 * np.finfo(np.float64).eps
    for k in range(free.shape[0]):
        i = free[k]
        r = abs(gradient[i] * scale[i]) / level
        worst = max(worst, r) if r == r else np.inf
        allowed = tolerance
        if diagonal.shape[0] > 0:
            allowed = max(tolerance, eps10 * abs(diagonal[k]) * (abs(q[i]) + scale[i])
                          * scale[i] / level)
        if not r <= allowed:
            within = False
    return level, worst, within


def newton(problem, q0: np.ndarray, settings: SolverSettings) -> NewtonResult:
    """Solve ``gradient(q)[free] = 0`` from ``q0`` (prescribed DOFs already set in ``q0``).

    Parameters
    ----------
    problem : Problem
        The objective, the free DOFs and the scales (:mod:`.problem`).
    q0 : (n,) array
        Start, with prescribed DOFs at their values.
    settings : SolverSettings
    """
    if problem.compiled is not None:  # the same solve, compiled whole, where it can
        result = problem.compiled.newton(problem, q0, settings)
        if result is not None:
            return result
    free, scale, energy_scale = problem.free, problem.scale, problem.energy_scale
    is_free = problem.is_free
    s_free = scale[free]
    tolerance = settings.residual_tolerance
    q = q0.copy()
    ev = problem.evaluate(q, True)
    started_unstable, definite, settled = False, None, None
    level, residual, _ = _measures(ev.gradient, is_free, free, scale, energy_scale, q,
                                   _NO_DIAGONAL, tolerance)
    with np.errstate(all="ignore"):
        for iteration in range(settings.max_iterations + 1):
            if not (np.isfinite(residual) and np.isfinite(ev.energy)):
                return NewtonResult(q, ev, False, iteration, residual, started_unstable,
                                    definite, finite=False)
            if iteration == settings.max_iterations:
                break
            if iteration == 0 and residual <= 1e-3 * tolerance:
                return NewtonResult(q, ev, True, 0, residual)
            regimes = _regimes(ev)
            dq, descent, definite = _direction(ev.tangent, -ev.gradient[free], s_free,
                                               settings.stability_check,
                                               regimes is not None and regimes == settled)
            settled = regimes
            started_unstable = started_unstable or (iteration == 0 and not definite)
            if dq is None or not np.isfinite(dq).all():
                finite = dq is not None or bool(np.isfinite(ev.tangent.band).all())
                return NewtonResult(q, ev, False, iteration, residual, started_unstable,
                                    definite, finite)
            size = float(np.abs(dq / s_free).max())
            # converged at q: its residual within tolerance (or round-off, judged with its
            # own tangent) and the Newton step from it too
            _, _, within = _measures(ev.gradient, is_free, free, scale, energy_scale, q,
                                     _diagonal(ev.tangent), tolerance)
            if within and size <= settings.increment_tolerance:
                if problem.refine is not None and problem.refine(ev):
                    ev = problem.evaluate(q, True)  # the lagged data, updated here
                    level, residual, _ = _measures(ev.gradient, is_free, free, scale,
                                                   energy_scale, q, _NO_DIAGONAL, tolerance)
                    continue
                return NewtonResult(q, ev, True, iteration, residual, started_unstable,
                                    definite)
            if size > MAX_STEP:  # a near-singular tangent: keep the step physical
                dq *= MAX_STEP / size
            q, ev, _ = _line_search(problem, q, ev, dq, residual, level, descent,
                                    settings)
            level, residual, _ = _measures(ev.gradient, is_free, free, scale, energy_scale,
                                           q, _NO_DIAGONAL, tolerance)
    return NewtonResult(q, ev, False, settings.max_iterations, residual, started_unstable,
                        definite)


_NO_DIAGONAL = np.zeros(0)


def _regimes(evaluation):
    """Friction's contacts and which of them slip at an iterate (None: no friction): the
    consistent tangent is used whole once two iterates in a row agree."""
    terms = getattr(evaluation, "friction", None)
    if terms is None or getattr(evaluation.tangent, "coupling", None) is None:
        return None
    return terms.keys, terms.slipping.tobytes()


def _diagonal(tangent) -> np.ndarray:
    """The tangent's diagonal in free-DOF order."""
    diagonal = tangent.band[0]
    if tangent.order is None:
        return diagonal
    out = np.empty_like(diagonal)
    out[tangent.order] = diagonal
    return out


@njit(cache=True, error_model="numpy")
def scaled_residual(gradient, free, scale, level):
    """Largest scaled residual ``|g_i| s_i / W`` over the free DOFs, for a given load level
    ``W`` (the line search keeps the start's); shared with the compiled Newton solve."""
    worst = 0.0
    for k in range(free.shape[0]):
        worst = max(worst, abs(gradient[free[k]] * scale[free[k]]))
    return worst / level


def _line_search(problem, q, ev, dq, residual, level, descent, settings,
                 downhill=False):
    """Backtrack the Newton step. Where the step descends the energy (a positive definite
    or shifted tangent), the energy must decrease (Armijo), judged from the energy alone;
    otherwise (unstable states of a constrained path) the scaled residual is the merit.
    ``downhill``: the step is known to lower the energy although its slope may be zero or
    round-off positive (the descent's step off a saddle along the lowest mode), so any
    decrease of the energy is accepted. The gradient and tangent are computed at the
    accepted point only."""
    free = problem.free
    slope = float(ev.gradient[free] @ dq)
    if downhill:
        slope = min(slope, 0.0)
    descent = (descent and slope < 0.0) or downhill
    step, best = 1.0, None
    for _ in range(settings.line_search_steps):
        trial = q.copy()
        trial[free] += step * dq
        if descent:
            energy = problem.energy(trial)
            accepted = (energy < ev.energy if downhill and slope == 0.0
                        else energy <= ev.energy + 1e-4 * step * slope)
            if np.isfinite(energy) and accepted:
                return trial, problem.evaluate(trial, True), step
            if np.isfinite(energy) and (best is None or energy < best[0]):
                best = (energy, trial, step)
            # at round-off level the energy cannot show the progress: let the residual judge
            noise = 1e-12 * (abs(ev.energy) + abs(energy)) + 1e-300
            if np.isfinite(energy) and energy - ev.energy <= noise:
                trial_ev = problem.evaluate(trial, True)
                if scaled_residual(trial_ev.gradient, free, problem.scale, level) < residual:
                    return trial, trial_ev, step
        else:
            trial_ev = problem.evaluate(trial, True)
            trial_res = scaled_residual(trial_ev.gradient, free, problem.scale, level)
            if np.isfinite(trial_res) and (best is None or trial_res < best[0]):
                best = (trial_res, trial, step, trial_ev)
            if np.isfinite(trial_res) and trial_res <= (1.0 - 1e-4 * step) * residual:
                return trial, trial_ev, step
        step *= 0.5
    if best is None:
        return q, ev, 0.0
    trial_ev = best[3] if len(best) > 3 else problem.evaluate(best[1], True)
    return best[1], trial_ev, best[2]
