"""Equilibrium paths under a prescribed parameter, with adaptive steps and branch switching.

A path is a sequence of converged states at increasing values of one parameter ``t`` (the
end shortening, a probe displacement, ...) that the caller imposes through
``prescribe(q, t)``. Each step starts from a predictor (a parabola through the last three
states, or the secant; :class:`~.newton.SolverSettings`); a step that does not converge
is halved and retried from the last converged state, and the step grows back after easy
steps. At every converged state the tangent on the free DOFs is tested for positive
definiteness (the Newton solve's last Cholesky factorisation): if it is not, the state is
unstable, and the follower descends the energy from there (:func:`.minimize.descend`,
leaving along the lowest eigenvector on the side chosen by ``bias``) to a stable
equilibrium, and records a bifurcation. Failure is a status with every converged state kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numba import njit

from . import linalg
from .interrupt import clear_stop, request_stop, stop_reason
from .minimize import descend
from .newton import NewtonResult, SolverSettings, newton
from .problem import Problem
from .status import Status

__all__ = ["PathPoint", "PathResult", "Problem", "clear_stop", "follow_path", "request_stop"]

#: no sub-step shorter than this fraction of its requested step: shorter ones only pile up
#: states at one parameter value (a stall that resets the count of cuts in a row)
SHORTEST_STEP = 1e-9

#: a requested step ends the path after this many times ``max_cuts`` cuts in all, even when
#: sub-steps in between converge (a stall)
STALL_CUTS = 4


class PathPoint(NamedTuple):
    """One converged state: parameter ``t``, DOFs ``q``, its ``evaluation``, the Newton
    iterations it took, whether its tangent is positive definite, its contact count."""

    t: float
    q: np.ndarray
    evaluation: object
    iterations: int
    stable: bool
    contacts: int = 0


@dataclass(frozen=True)
class PathResult:
    """All converged states of a path and how it ended."""

    points: tuple[PathPoint, ...]
    status: Status
    message: str = ""
    cuts: int = 0
    bifurcations: tuple[float, ...] = field(default_factory=tuple)
    iterations: int = 0


def _solve(problem: Problem, q_start, t, settings) -> NewtonResult:
    return newton(problem, problem.prescribe(q_start, t), settings)


def _is_stable(result: NewtonResult) -> bool:
    if result.definite is not None:
        return result.definite
    return linalg.cholesky(result.evaluation.tangent) is not None


def _leave_unstable(problem, result, settings):
    """Branch switch: descend from an unstable equilibrium to a stable one at the same t."""
    moved = descend(problem, result.q, settings)
    if moved.converged:
        return moved, True
    return result, False


@njit(cache=True, error_model="numpy")
def _extrapolations(q0, q1, q2, t0, t1, t2, t):
    """The secant through (t1, q1), (t2, q2) and the parabola through all three, at ``t``;
    returns the parabola where it corrects the secant by at most half the secant's move
    from ``q2``, else the secant."""
    a = (t - t2) / (t1 - t2)  # Lagrange weights of the secant: a q1 + (1 - a) q2
    w0 = (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2))
    w1 = (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2))
    w2 = (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1))
    secant = a * q1 + (1.0 - a) * q2
    parabola = w0 * q0 + w1 * q1 + w2 * q2
    move, correction = 0.0, 0.0
    for i in range(q2.shape[0]):
        move = max(move, abs(secant[i] - q2[i]))
        correction = max(correction, abs(parabola[i] - secant[i]))
    return parabola if correction <= 0.5 * move else secant


def _predict(history: list[PathPoint], t: float, kind: str) -> np.ndarray:
    """Predictor for the state at ``t`` (``kind``: ``"secant"`` or ``"parabola"``, see
    :class:`~.newton.SolverSettings`): Lagrange extrapolation of the last states, the
    secant through two, a parabola through three (third-order error in the step, so most
    steps converge in two Newton iterations instead of three). The parabola is used only
    where the path is smooth: never while a contact is active (an onset or a release is a
    kink of the path, and a parabola across it starts Newton deep in a penetration, whose
    tangent is indefinite), and only as a correction of the secant no larger than half the
    secant's own move."""
    if len(history) == 1:
        return history[0].q
    p1, p2 = history[-2], history[-1]
    if (kind == "secant" or len(history) == 2
            or any(p.contacts for p in history[-3:])):
        a = (t - p2.t) / (p1.t - p2.t)
        return a * p1.q + (1.0 - a) * p2.q
    p0 = history[-3]
    return _extrapolations(p0.q, p1.q, p2.q, p0.t, p1.t, p2.t, t)


def _flipped(problem, q_before: np.ndarray, result, settings) -> bool:
    """Whether a step that started unstable ended on the other side of the problem's
    ``bias`` (the imperfection) than the state it started from."""
    if problem.bias is None or not (settings.stability_check and result.started_unstable):
        return False
    bias = problem.bias(q_before)
    return float(q_before @ bias) >= 0.0 > float(result.q @ bias)


def _contact_count(evaluation) -> int:
    count = getattr(evaluation, "n_contacts", None)
    return len(evaluation.contacts) if count is None else count


class _Budget:
    """Newton solves left to a path: ``max_solves_per_step`` per requested step, plus the
    solve of the start."""

    def __init__(self, settings: SolverSettings, steps: int):
        self.left = settings.max_solves_per_step * max(1, steps) + 1
        self.iterations = 0

    def spend(self, result: NewtonResult) -> bool:
        self.left -= 1
        self.iterations += result.iterations
        return self.left >= 0


def follow_path(problem: Problem, q_start: np.ndarray, targets: np.ndarray,
                settings: SolverSettings, progress: Callable | None = None,
                stop: Callable | None = None) -> PathResult:
    """Follow the equilibrium path through the parameter values ``targets`` (increasing or
    decreasing), recording every converged state (sub-steps included).

    ``stop(point)``, if given, may return a status (e.g. ``Status.JAMMED``) that ends the
    path after that point. A ``KeyboardInterrupt`` ends it with status ``interrupted``.
    """
    points: list[PathPoint] = []
    state = {"cuts": 0, "bifurcations": []}
    budget = _Budget(settings, len(targets) - 1)

    def end(status, message=""):
        return PathResult(tuple(points), Status(status), message, state["cuts"],
                          tuple(state["bifurcations"]), budget.iterations)

    try:
        first = _solve(problem, q_start, targets[0], settings)
        budget.spend(first)
        if not first.converged:
            status = Status.DIVERGED if first.finite else Status.NONFINITE
            return end(status, f"no equilibrium at the start t = {targets[0]:.6g}")
        points.append(PathPoint(float(targets[0]), first.q, first.evaluation,
                                first.iterations, _is_stable(first),
                                _contact_count(first.evaluation)))
        return _follow(problem, targets, settings, progress, stop, points, state, budget, end)
    except KeyboardInterrupt:
        return end(Status.INTERRUPTED, f"interrupted after {len(points)} states")


def _follow(problem, targets, settings, progress, stop, points, state, budget, end):
    history = [points[0]]  # the states since the last branch switch, for the predictor
    targets = [float(t) for t in targets]
    for k in range(1, len(targets)):
        nominal = targets[k] - targets[k - 1]
        sign = math.copysign(1.0, nominal)
        h = nominal
        consecutive = cuts_here = 0
        stall = STALL_CUTS * settings.max_cuts
        while (targets[k] - points[-1].t) * sign > 1e-12 * abs(nominal):
            reason = stop_reason()
            if reason is not None:
                return end(Status.INTERRUPTED, f"{reason} after {len(points)} states")
            h = sign * min(abs(h), abs(targets[k] - points[-1].t))
            t = points[-1].t + h
            if t == points[-1].t:  # cut below round-off: the path cannot advance
                return end(Status.DIVERGED, f"the step fell below round-off near "
                           f"t = {t:.6g} after {state['cuts']} step cuts")
            result = _solve(problem, _predict(history, t, settings.predictor), t, settings)
            if not budget.spend(result):
                return end(Status.STEP_LIMIT, f"step budget spent near t = {t:.6g} "
                           f"({settings.max_solves_per_step} solves per step)")
            if result.converged and _flipped(problem, points[-1].q, result, settings):
                # a bifurcation crossed inside this one step, and Newton's descent left it on
                # the side opposite the imperfection's: a shorter step lets the imperfection
                # decide, as it does on a path of small steps
                result = result._replace(converged=False)
            if not result.converged:
                state["cuts"], consecutive, h = state["cuts"] + 1, consecutive + 1, 0.5 * h
                cuts_here += 1
                # at most max_cuts cuts in a row, no sub-step shorter than SHORTEST_STEP of the
                # nominal step, and STALL_CUTS max_cuts within one step: sub-steps that
                # converge ever shorter (a path closing in on a limit it cannot pass, a jam)
                # reset the first count and would crawl on for ever
                shortest = abs(nominal) * SHORTEST_STEP
                if consecutive > settings.max_cuts or cuts_here > stall or abs(h) < shortest:
                    status = Status.DIVERGED if result.finite else Status.NONFINITE
                    why = ("" if consecutive > settings.max_cuts else
                           f" (the step fell below {SHORTEST_STEP:g} of its nominal length: "
                           "stalled)" if abs(h) < shortest else
                           f" ({cuts_here} cuts within one step: stalled)")
                    return end(status, f"no convergence near t = {t:.6g} after "
                               f"{consecutive} step cuts" + why)
                continue
            stable = _is_stable(result)  # reported even when not acted upon
            contacts = _contact_count(result.evaluation)
            # the predictor came from the last two states: where a contact began or ended
            # between them, or at this step, an indefinite start is the onset's, not a
            # bifurcation's
            same_contacts = contacts == points[-1].contacts and (
                len(points) < 2 or points[-2].contacts == contacts)
            if result.started_unstable and stable and settings.stability_check and same_contacts:
                # the descent already left the lost branch (a contact onset, which also
                # makes the predicted tangent indefinite, is not a bifurcation)
                state["bifurcations"].append(float(t))
            bifurcated = not stable and settings.stability_check
            if bifurcated:
                result, stable = _leave_unstable(problem, result, settings)
                state["bifurcations"].append(float(t))
            if bifurcated:
                contacts = _contact_count(result.evaluation)
            points.append(PathPoint(t, result.q, result.evaluation, result.iterations, stable,
                                    contacts))
            # an extrapolation across a switch overshoots: start the history anew
            history = [points[-1]] if bifurcated else history[-2:] + [points[-1]]
            verdict = stop(points[-1]) if stop is not None else None
            if verdict:
                return end(verdict, f"{verdict} at t = {t:.6g}")
            if consecutive == 0:
                h = sign * min(2.0 * abs(h), abs(nominal))
            consecutive = 0
        if progress is not None:
            progress(k)
    return end(Status.CONVERGED)
