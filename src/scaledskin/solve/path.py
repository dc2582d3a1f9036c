"""Equilibrium paths under a prescribed parameter, with adaptive steps and branch switching.

A path is a sequence of converged states at increasing values of one parameter ``t`` (the
end shortening, a probe displacement, ...) that the caller imposes through
``prescribe(q, t)``. Each step starts from a secant predictor; a step that does not converge
is halved and retried from the last converged state, and the step grows back after easy
steps. At every converged state the tangent on the free DOFs is factorised: if it is not
positive definite the state is unstable, and the follower descends the energy from there
(:func:`.minimize.descend`, leaving along the lowest eigenvector on the side chosen by
``bias``) to a stable equilibrium, and records a bifurcation. Failure is a status with
every converged state kept.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .minimize import descend
from .newton import NewtonResult, SolverSettings, factorize, newton

__all__ = ["PathPoint", "PathResult", "Problem", "follow_path"]


@dataclass(frozen=True)
class Problem:
    """What the path follower needs: the objective and how the DOFs are scaled and split.

    ``evaluate(q, with_hessian)`` returns an object with ``energy``, ``gradient`` and
    ``hessian``; ``prescribe(q, t)`` returns a copy of ``q`` with the prescribed DOFs at
    their values for parameter ``t``; ``bias(q)`` is a vector whose sign of projection on
    an unstable eigenvector picks the side of a branch switch.
    """

    evaluate: Callable
    prescribe: Callable
    free: np.ndarray
    scale: np.ndarray
    energy_scale: float
    bias: Callable | None = None


@dataclass(frozen=True)
class PathPoint:
    """One converged state: parameter ``t``, DOFs ``q``, its ``evaluation``."""

    t: float
    q: np.ndarray
    evaluation: object
    iterations: int
    stable: bool


@dataclass(frozen=True)
class PathResult:
    """All converged states of a path and how it ended."""

    points: tuple[PathPoint, ...]
    status: str
    message: str = ""
    cuts: int = 0
    bifurcations: tuple[float, ...] = field(default_factory=tuple)


def _solve(problem: Problem, q_start, t, settings) -> NewtonResult:
    q0 = problem.prescribe(q_start, t)
    return newton(problem.evaluate, q0, problem.free, problem.scale, problem.energy_scale,
                  settings)


def _is_stable(problem: Problem, result: NewtonResult) -> bool:
    free = problem.free
    return factorize(result.evaluation.hessian[np.ix_(free, free)]) is not None


def _leave_unstable(problem, result, settings):
    """Branch switch: descend from an unstable equilibrium to a stable one at the same t."""
    moved = descend(problem, result.q, settings)
    if moved.converged:
        return moved, True
    return result, False


def follow_path(problem: Problem, q_start: np.ndarray, targets: np.ndarray,
                settings: SolverSettings, progress: Callable | None = None,
                stop: Callable | None = None) -> PathResult:
    """Follow the equilibrium path through the parameter values ``targets`` (increasing or
    decreasing), recording every converged state (sub-steps included).

    ``stop(point)``, if given, may return a status (e.g. ``"jammed"``) that ends the path
    after that point.
    """
    first = _solve(problem, q_start, targets[0], settings)
    if not first.converged:
        return PathResult((), "diverged", f"no equilibrium at the start t = {targets[0]:.6g}")
    points = [PathPoint(float(targets[0]), first.q, first.evaluation, first.iterations,
                        _is_stable(problem, first))]
    cuts, bifurcations = 0, []
    velocity = np.zeros_like(q_start)
    for k in range(1, len(targets)):
        nominal = targets[k] - targets[k - 1]
        h = nominal
        consecutive = 0
        while (targets[k] - points[-1].t) * np.sign(nominal) > 1e-12 * abs(nominal):
            h = np.sign(nominal) * min(abs(h), abs(targets[k] - points[-1].t))
            t = points[-1].t + h
            result = _solve(problem, points[-1].q + velocity * h, t, settings)
            if not result.converged:
                cuts, consecutive, h = cuts + 1, consecutive + 1, 0.5 * h
                if consecutive > settings.max_cuts:
                    return PathResult(tuple(points), "diverged",
                                      f"no convergence near t = {t:.6g} after {consecutive} "
                                      "step cuts", cuts, tuple(bifurcations))
                continue
            stable = _is_stable(problem, result)  # reported even when not acted upon
            velocity = (result.q - points[-1].q) / h
            same_contacts = (len(result.evaluation.contacts)
                             == len(points[-1].evaluation.contacts))
            if result.started_unstable and stable and settings.stability_check and same_contacts:
                # the descent already left the lost branch (a contact onset, which also
                # makes the predicted tangent indefinite, is not a bifurcation)
                bifurcations.append(float(t))
            if not stable and settings.stability_check:
                result, stable = _leave_unstable(problem, result, settings)
                bifurcations.append(float(t))
                velocity = np.zeros_like(velocity)  # the secant across a switch overshoots
            points.append(PathPoint(float(t), result.q, result.evaluation, result.iterations,
                                    stable))
            verdict = stop(points[-1]) if stop is not None else None
            if verdict:
                return PathResult(tuple(points), verdict, f"{verdict} at t = {t:.6g}", cuts,
                                  tuple(bifurcations))
            if consecutive == 0:
                h = np.sign(nominal) * min(2.0 * abs(h), abs(nominal))
            consecutive = 0
        if progress is not None:
            progress(k)
    return PathResult(tuple(points), "converged", "", cuts, tuple(bifurcations))
