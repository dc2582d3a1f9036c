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
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np
from numba import njit

from . import linalg
from .arclength import corrector, parameter_rate
from .interrupt import clear_stop, request_stop, stop_reason
from .minimize import descend
from .newton import NewtonResult, SolverSettings, is_stable, newton
from .problem import Problem
from .status import Status

__all__ = ["PathPoint", "PathResult", "Problem", "clear_stop", "follow_path", "request_stop"]

#: no sub-step shorter than this fraction of its requested step: shorter ones only pile up
#: states at one parameter value (a stall that resets the count of cuts in a row)
SHORTEST_STEP = 1e-9

#: a step the problem finds inadmissible (:attr:`.problem.Problem.admissible`) is cut
#: while it is longer than this fraction of its requested step
ADMISSIBLE_FLOOR = 1e-3

#: a requested step ends the path after this many times ``max_cuts`` cuts in all, even when
#: sub-steps in between converge (a stall)
STALL_CUTS = 4


class PathPoint(NamedTuple):
    """One converged state: parameter ``t``, DOFs ``q``, its ``evaluation``, the Newton
    iterations it took, whether its tangent is positive definite, its contact count, and
    the step in ``t`` that reached it as a ``fraction`` of the step requested (1 for a
    start, an arc-length step's state, a snap's)."""

    t: float
    q: np.ndarray
    evaluation: object
    iterations: int
    stable: bool
    contacts: int = 0
    fraction: float = 1.0


class Fold(NamedTuple):
    """A limit point of a path: ``index`` of the state nearest it (where ``t`` is extreme),
    and the fold itself located between that state's neighbours: ``weights`` (3,) of the
    states ``index - 1, index, index + 1`` at the vertex of the parabola ``t(s)`` through
    them (``s`` the arc length), so any quantity ``X`` at the fold is ``sum w_i X_i``;
    ``t`` the parameter there."""

    index: int
    weights: tuple[float, float, float]
    t: float


@dataclass(frozen=True)
class PathResult:
    """All converged states of a path and how it ended."""

    points: tuple[PathPoint, ...]
    status: Status
    message: str = ""
    cuts: int = 0
    bifurcations: tuple[float, ...] = field(default_factory=tuple)
    iterations: int = 0
    #: the folds (limit points: the path turns back in ``t`` there) passed by arc-length
    #: continuation
    folds: tuple[Fold, ...] = field(default_factory=tuple)
    #: where the path, turned back at a fold for good, snapped under displacement control
    #: to a remote stable state: the indices into ``points`` of the states it snapped to
    snaps: tuple[int, ...] = field(default_factory=tuple)


def _solve(problem: Problem, q_start, t, settings) -> NewtonResult:
    return newton(problem, problem.prescribe(q_start, t), settings)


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


def _accept(problem: Problem, points: list, point: PathPoint) -> None:
    """Record a converged state of the path, and tell the problem (a path-dependent one,
    friction's, commits its history there: :attr:`.problem.Problem.commit`, after its
    ``measure`` of the step to it)."""
    if problem.measure is not None and points:
        problem.measure(points[-1], point)
    points.append(point)
    if problem.commit is not None:
        problem.commit(point.q, point.evaluation)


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
    state = {"cuts": 0, "bifurcations": [], "folds": [], "snaps": []}
    budget = _Budget(settings, len(targets) - 1)

    def end(status, message=""):
        return PathResult(tuple(points), Status(status), message, state["cuts"],
                          tuple(state["bifurcations"]), budget.iterations,
                          tuple(state["folds"]), tuple(state["snaps"]))

    try:
        first = _solve(problem, q_start, targets[0], settings)
        budget.spend(first)
        if not first.converged:
            status = Status.DIVERGED if first.finite else Status.NONFINITE
            return end(status, f"no equilibrium at the start {problem.where(targets[0])}")
        _accept(problem, points, PathPoint(float(targets[0]), first.q, first.evaluation,
                                           first.iterations, is_stable(first),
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
                           f"{problem.where(t)} after {state['cuts']} step cuts")
            predicted = _predict(history, t, settings.predictor)
            result = _solve(problem, predicted, t, settings)
            if not budget.spend(result):
                return end(Status.STEP_LIMIT, f"step budget spent near {problem.where(t)} "
                           f"({settings.max_solves_per_step} solves per step)")
            if (result.converged and problem.admissible is not None
                    and abs(h) > ADMISSIBLE_FLOOR * abs(nominal)
                    and not problem.admissible(result.evaluation)):
                result = result._replace(converged=False)  # cut to where it may end
            if result.converged and _flipped(problem, points[-1].q, result, settings):
                # a bifurcation crossed inside this one step, and Newton's descent left it on
                # the side opposite the imperfection's: a shorter step lets the imperfection
                # decide, as it does on a path of small steps
                result = result._replace(converged=False)
            if not result.converged:
                state["cuts"], consecutive, h = state["cuts"] + 1, consecutive + 1, 0.5 * h
                cuts_here += 1
                # cuts in a row, or sub-steps that converge ever shorter (a stall): arc length
                if settings.continuation and result.finite and (
                        consecutive >= settings.arc_after_cuts or cuts_here > stall // 2):
                    outcome = _continue_by_arc(problem, settings, points, t, sign, targets,
                                               state, budget, stop)
                    if outcome is not None:  # the path ended inside the continuation
                        return end(*outcome)
                    history = [points[-1]]
                    h, consecutive, cuts_here = nominal, 0, 0
                    continue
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
                    return end(status, f"no convergence near {problem.where(t)} after "
                               f"{consecutive} step cuts" + why)
                continue
            contacts = _contact_count(result.evaluation)
            # the predictor came from the last two states: where a contact began or ended
            # between them, or at this step, an indefinite start is the onset's, not a
            # bifurcation's or a fold's
            same_contacts = contacts == points[-1].contacts and (
                len(points) < 2 or points[-2].contacts == contacts)
            # did the step leave the path? A jump of its correction (measured against the
            # predictor's move); after a zero-order predictor (the first step after a start
            # or a switch), which moves the state only by the step, an indefinite start
            # instead. Not an indefinite start elsewhere: a held contact makes the
            # predictor's tangent indefinite at most steps of a contact path (the clipped
            # overlap's curvature), and each false alarm cost a plain Newton and a fold
            # trial (fig. 10 family, N_s = 5, t* 0.08, d* 0.05: 100 fold trials, 8.6 s)
            left = (_jumped(problem, points[-1], t, predicted, result.q) if len(history) > 1
                    else result.started_unstable and same_contacts)
            if settings.continuation and left and not _branch_continues(
                    problem, points[-1], t, predicted, settings):
                # the step crossed a loss of stability: a bifurcation (the descent's branch
                # switch stands) or a fold (the descent jumped off the path's end): arc
                # length from the last state tells them apart, and traces a fold
                outcome = _fold_trial(problem, settings, points, t, sign, targets, state,
                                      budget, stop)
                if outcome is not _NO_FOLD:
                    if outcome is not None:
                        return end(*outcome)
                    history = [points[-1]]
                    h, consecutive, cuts_here = nominal, 0, 0
                    continue
            stable = is_stable(result)  # reported even when not acted upon
            # the descent already left the lost branch (a contact onset, which also makes
            # the predicted tangent indefinite, is not a bifurcation)
            lost = bool(result.started_unstable and stable and settings.stability_check
                        and same_contacts)
            bifurcated = not stable and settings.stability_check
            if bifurcated:
                result, stable = _leave_unstable(problem, result, settings)
                lost = True
            if lost:
                # a bifurcation is an event: where the branch is lost at step after step
                # (a stretch along a contact, each step's start indefinite) the stretch is
                # one, recorded at its first step
                if state.get("lost_at") != points[-1].t:
                    state["bifurcations"].append(float(t))
                state["lost_at"] = float(t)
            if bifurcated:
                contacts = _contact_count(result.evaluation)
            _accept(problem, points, PathPoint(t, result.q, result.evaluation,
                                               result.iterations, stable, contacts,
                                               abs(h / nominal)))
            # an extrapolation across a switch overshoots: start the history anew
            history = [points[-1]] if bifurcated else history[-2:] + [points[-1]]
            verdict = stop(points[-1]) if stop is not None else None
            if verdict:
                return end(verdict, f"{verdict} at {problem.where(t)}")
            if consecutive == 0:
                h = sign * min(2.0 * abs(h), abs(nominal))
            consecutive = 0
        if progress is not None:
            progress(k)
    return end(Status.CONVERGED)


#: arc-length steps one continuation may take before it gives up on returning to steps in
#: ``t`` (then the path snaps from its fold, see :func:`_snap`)
ARC_STEPS = 400
#: arc-length steps, and cuts of its step, of a trial (:func:`_fold_trial`) that meets no
#: fold before it gives up
TRIAL_STEPS = 12
TRIAL_CUTS = 3
#: a corrector of at most this many iterations lets the arc step grow by half; one of more
#: than one more halves it
ARC_EASY = 4
#: the largest turn of the path in one arc step (rad), until the step is :data:`ARC_KINK`
#: of the first: past it the step is cut (a fold's curvature resolved by short steps)
ARC_TURN = 0.2
ARC_KINK = 1e-3
#: a snap that finds no state one step past its fold tries this fraction of the step
SNAP_SHORTER = 0.25
#: Newton iterations of a snap (a jump from a fold to a remote stable state), in
#: ``max_iterations`` of the settings
SNAP_ITERATIONS = 8


class _ArcStep(NamedTuple):
    """What :class:`_Budget` reads of a solve."""

    iterations: int


def _scaled_secant(problem, a: PathPoint, b: PathPoint):
    """The step from ``a`` to ``b`` in scaled variables: ``(dq_free / s, dt / tau)``."""
    free = problem.free
    return ((b.q[free] - a.q[free]) / problem.scale[free],
            (b.t - a.t) / problem.parameter_scale)


def _unit(vq: np.ndarray, vt: float):
    norm = math.sqrt(float(vq @ vq) + vt * vt)
    return (vq / norm, vt / norm), norm


def _start_direction(problem, points, sign):
    """The path's unit tangent at its last state, oriented along ``sign`` in ``t``, and a
    first arc step: the secant of the last two states where they differ in ``t``, else the
    tangent ``K dq/dt = -dg/dt`` at the last state."""
    last = points[-1]
    if len(points) >= 2 and points[-2].t != last.t:
        (vq, vt), norm = _unit(*_scaled_secant(problem, points[-2], last))
        return (vq, vt), norm
    factor = linalg.cholesky(last.evaluation.tangent)
    rate = parameter_rate(problem, last.q, last.t)
    rhs = -rate
    dq = factor.solve(rhs) if factor is not None else linalg.solve_indefinite(
        last.evaluation.tangent, rhs)
    if dq is None:
        return None, 0.0
    s_free = problem.scale[problem.free]
    tau = problem.parameter_scale
    (vq, vt), _ = _unit(sign * dq / s_free * tau, sign * 1.0)
    return (vq, vt), 1e-3


_NO_FOLD = object()

#: a converged step whose Newton correction moved the state this many times farther than
#: the predictor did (scaled, largest component) left the path it was on: a jump
JUMP_RATIO = 5.0


#: Newton iterations of the test whether the path's own branch continues past a step
CONTINUES_ITERATIONS = 25


def _branch_continues(problem, last: PathPoint, t: float, predicted: np.ndarray,
                      settings) -> bool:
    """Whether the branch the path was on goes on to ``t``, stable or not: plain Newton
    (no stability descent) from the predictor converges within
    :data:`CONTINUES_ITERATIONS` without a jump. True past a bifurcation (the continued
    branch is there, unstable: the descent's branch switch stands); False past a fold,
    where the branch has turned back and no equilibrium lies near the predictor."""
    plain = replace(settings, stability_check=False,
                    max_iterations=min(settings.max_iterations, CONTINUES_ITERATIONS))
    result = _solve(problem, predicted, t, plain)
    return bool(result.converged) and (
        not _jumped(problem, last, t, predicted, result.q)
        or bool(np.array_equal(predicted[problem.free], last.q[problem.free])))


def _jumped(problem, last: PathPoint, t: float, predicted: np.ndarray,
            q: np.ndarray) -> bool:
    """Whether Newton's correction moved far from the predicted path (a fold passed, a
    branch switched): more than :data:`JUMP_RATIO` times the predictor's own move, the
    step in ``t`` included (scaled, largest component)."""
    return bool(_jump(predicted, last.q, q, problem.free, problem.scale,
                      abs(t - last.t) / problem.parameter_scale, JUMP_RATIO))


@njit(cache=True, error_model="numpy")
def _jump(predicted, last, q, free, scale, dt_scaled, ratio):
    """:func:`_jumped`'s test, compiled (it runs at every step)."""
    move, correction = dt_scaled, 0.0
    for k in range(free.shape[0]):
        i = free[k]
        move = max(move, abs(predicted[i] - last[i]) / scale[i])
        correction = max(correction, abs(q[i] - predicted[i]) / scale[i])
    return correction > ratio * move


def _fold_trial(problem, settings, points, t, sign, targets, state, budget, stop):
    """Arc length from the last state up to ``t`` on copies of the path: where it passes a
    fold, the copies become the path (returns what :func:`_continue_by_arc` returns);
    where it does not (a bifurcation, or the arc fails), the path is left as it was and
    the result is :data:`_NO_FOLD`."""
    trial_points = list(points)
    trial_state = {key: list(value) if isinstance(value, list) else value
                   for key, value in state.items()}
    outcome = _continue_by_arc(problem, settings, trial_points, t, sign, targets,
                               trial_state, budget, stop, require_fold=True)
    if outcome is _NO_FOLD:
        return _NO_FOLD
    if not _folds_since(trial_state, len(points)):
        return _NO_FOLD  # the arc failed (or was stopped) before it met a fold
    points[:] = trial_points
    state.update(trial_state)
    return outcome


def _continue_by_arc(problem, settings, points, t_fail, sign, targets, state, budget, stop,
                     require_fold=False):
    """Pseudo-arc-length continuation (:mod:`.arclength`) from the last state, where a step
    in ``t`` to ``t_fail`` failed: the follower traces the path through folds (recorded in
    ``state["folds"]``: the state where ``t`` turned back) and non-smooth turning points
    (a contact release), unstable states included, and hands back to steps in ``t`` at the
    first stable state past ``t_fail`` moving forward. An unstable branch carried past
    ``t_fail`` is left by the stability descent (a bifurcation). A path that turns back for
    good (back past the start, or :data:`ARC_STEPS` steps without coming forward again)
    snaps from its fold (:func:`_snap`). Returns None (hand back) or ``(status, message)``
    to end the path."""
    direction, ds = _start_direction(problem, points, sign)
    if direction is None:
        return Status.DIVERGED, f"no convergence near {problem.where(t_fail)}: singular tangent"
    ds_max = max(4.0 * ds, abs(targets[-1] - targets[0]) / problem.parameter_scale
                 / max(1, len(targets) - 1))
    # a trial (is there a fold within this one step?) is kept short (TRIAL_STEPS states,
    # TRIAL_CUTS cuts in a row); a continuation may cut its step far down (contact events)
    ds_min = ds * 2.0 ** -(settings.max_cuts + 10)
    ds_start = ds
    travel, cuts, first = sign, 0, len(points)
    ceiling = ds_max
    taken = tries = 0  # states accepted, correctors run
    while taken < (TRIAL_STEPS if require_fold and not _folds_since(state, first)
                   else ARC_STEPS) and tries < 4 * ARC_STEPS:
        tries += 1
        reason = stop_reason()
        if reason is not None:
            return Status.INTERRUPTED, f"{reason} after {len(points)} states"
        prev = points[-1]
        vq, vt = direction
        q_pred = prev.q.copy()
        q_pred[problem.free] += ds * vq * problem.scale[problem.free]
        result = corrector(problem, q_pred, prev.t + ds * vt * problem.parameter_scale,
                           direction, settings)
        if not budget.spend(_ArcStep(result.iterations)):
            return Status.STEP_LIMIT, (f"step budget spent near {problem.where(result.t)} "
                                       f"({settings.max_solves_per_step} solves per step)")
        secant = None
        if result.converged:
            secant = _scaled_secant(problem, prev, PathPoint(result.t, result.q, None, 0,
                                                             True))
            along = float(secant[0] @ vq) + secant[1] * vt
            length = math.sqrt(float(secant[0] @ secant[0]) + secant[1] ** 2)
            # back onto the old path, or far off along the hyperplane (another branch), or
            # (while the step may still shrink) turning by more than ARC_TURN: a fold's
            # curvature wants shorter steps; a kink (a contact event) turns at any step
            kink = (_contact_count(result.evaluation) != prev.contacts
                    or ds <= ARC_KINK * ds_start)
            if (along <= 0.0 or length > 2.0 * ds
                    or (along < math.cos(ARC_TURN) * length and not kink)):
                secant = None
        if secant is None:
            state["cuts"] += 1
            cuts += 1
            ceiling = 0.75 * ds  # steps grow back slowly toward a length that failed
            ds *= 0.5
            if require_fold and cuts > TRIAL_CUTS and not _folds_since(state, first):
                return _NO_FOLD  # a trial stuck (a contact event, not a fold)
            if ds < ds_min:
                if require_fold and not _folds_since(state, first):
                    return _NO_FOLD  # a trial that met no fold: the natural step stands
                return _arc_failure(problem, settings, points, first, prev, result, state,
                                    budget, stop, sign, t_fail)
            continue
        cuts = 0
        taken += 1
        stable = linalg.cholesky(result.evaluation.tangent) is not None
        point = PathPoint(float(result.t), result.q, result.evaluation, result.iterations,
                          stable, _contact_count(result.evaluation))
        if (result.t - prev.t) * travel < 0.0:  # t turned back: the last state is a fold
            state["folds"].append(_locate_fold(problem, points, point))
            travel = -travel
        _accept(problem, points, point)
        verdict = stop(point) if stop is not None else None
        if verdict:
            return verdict, f"{verdict} at {problem.where(point.t)}"
        direction, _ = _unit(*secant)
        if result.iterations <= ARC_EASY:
            ds = min(1.5 * ds, ds_max, max(ceiling, ds))
            ceiling *= 1.1
        elif result.iterations > ARC_EASY + 1:  # a hard corrector: the step was long
            ds *= 0.5
        forward = travel == sign and (point.t - t_fail) * sign >= 0.0
        if forward and require_fold and not _folds_since(state, first):
            return _NO_FOLD
        if forward and stable:
            return None
        if forward and settings.stability_check:  # an unstable branch past the trouble
            moved, ok = _leave_unstable(problem, NewtonResult(
                point.q, point.evaluation, True, 0, 0.0), settings)
            if ok:
                state["bifurcations"].append(float(point.t))
                points[-1] = point._replace(q=moved.q, evaluation=moved.evaluation,
                                            stable=True,
                                            contacts=_contact_count(moved.evaluation))
                return None
        if travel != sign and (point.t - targets[0]) * sign < 0.0:
            break  # back past the start: the path turned back for good
    if require_fold and not _folds_since(state, first):
        return _NO_FOLD  # a trial that met no fold within its steps
    return _snap(problem, settings, points, first, state, budget, stop, sign, t_fail)


def _arc_failure(problem, settings, points, first, prev, result, state, budget, stop, sign,
                 t_fail):
    """The arc step fell below its floor. Where the arc passed a fold, the path snaps from
    it; otherwise the last state is a non-smooth turning point (a contact onset or release
    beyond which the path's only continuation lies behind the arc's hyperplane, however
    short the step) and the path snaps from there (:func:`_snap`). Where no snap is found
    the path ends, its message naming what the last state shows."""
    outcome = _snap(problem, settings, points, first, state, budget, stop, sign, t_fail,
                    kink=not _folds_since(state, first))
    if outcome is None or outcome[0] is not Status.DIVERGED:
        return outcome
    cause = ("the tangent is singular there (a limit point)"
             if linalg.cholesky(prev.evaluation.tangent) is None else
             "a contact event" if _contact_count(result.evaluation) != prev.contacts else
             "a non-smooth turning point")
    return outcome[0], f"{outcome[1]} ({cause})"


def _snap(problem, settings, points, first, state, budget, stop, sign, t_fail, kink=False):
    """Under displacement control, a path that turns back at a fold for good snaps through:
    the states behind the fold are dropped, and Newton with the stability descent (and
    :data:`SNAP_ITERATIONS` times the iterations) goes from the fold's state to a stable
    state at the next parameter value, recorded in ``state["snaps"]``. Returns None (hand
    back) or ``(status, message)``."""
    folds = _folds_since(state, first)
    fold = (len(points) - 1 if kink else folds[0].index if folds else
            max(range(first - 1, len(points)), key=lambda i: points[i].t * sign))
    del points[fold + 1:]
    # the fold's state ends the path before the snap: it is the fold
    state["folds"] = [f for f in state["folds"] if f.index < fold] + [
        Fold(fold, (0.0, 1.0, 0.0), points[fold].t)]
    start = points[fold]
    step = max(abs(t_fail - start.t), 1e-6 * problem.parameter_scale)
    jump = replace(settings, max_iterations=SNAP_ITERATIONS * settings.max_iterations,
                   stability_check=True)
    for length in (step, SNAP_SHORTER * step):  # Newton's descent, then the plain descent
        t = start.t + sign * length
        result = _solve(problem, start.q, t, jump)
        budget.spend(result)
        if not result.converged and result.finite:
            result = descend(problem, problem.prescribe(start.q, t), settings)
            budget.spend(result)
        if result.converged:
            break
    if not result.converged:
        if not result.finite:
            return Status.NONFINITE, ("non-finite values beyond the fold at "
                                      f"{problem.where(start.t)}")
        # both continuations go back and nothing lies beyond: under displacement control
        # the parameter cannot be pushed further, the structure is locked there (a verdict,
        # as a limit is; the landscape names it "turning_point")
        return Status.JAMMED, (f"locked at {problem.where(start.t)}: the path turns back there and "
                               "neither Newton nor an energy descent finds an equilibrium "
                               "beyond it")
    stable = is_stable(result)
    if not stable:
        result, stable = _leave_unstable(problem, result, settings)
    _accept(problem, points, PathPoint(t, result.q, result.evaluation, result.iterations,
                                       stable, _contact_count(result.evaluation)))
    state["snaps"].append(len(points) - 1)
    verdict = stop(points[-1]) if stop is not None else None
    if verdict:
        return verdict, f"{verdict} at {problem.where(t)}"
    return None


def _folds_since(state, first: int) -> list[Fold]:
    """The folds at or after state ``first - 1`` (those of the continuation begun there)."""
    return [f for f in state["folds"] if f.index >= first - 1]


def _arc_distance(problem, a: PathPoint, b: PathPoint) -> float:
    dq, dt = _scaled_secant(problem, a, b)
    return math.sqrt(float(dq @ dq) + dt * dt)


def _locate_fold(problem, points, after: PathPoint) -> Fold:
    """The fold between ``points[-2]``, ``points[-1]`` (where ``t`` is extreme) and
    ``after``: the vertex of the parabola ``t(s)`` through the three states over their
    scaled arc length ``s`` (the middle state where the vertex falls outside them), as
    Lagrange weights of the three."""
    a, b, c = points[-2], points[-1], after
    s1 = _arc_distance(problem, a, b)
    s2 = s1 + _arc_distance(problem, b, c)
    middle = Fold(len(points) - 1, (0.0, 1.0, 0.0), b.t)
    if not (s1 > 0.0 and s2 > s1):
        return middle
    # t(s) = c0 + c1 s + c2 s^2 through (0, t_a), (s1, t_b), (s2, t_c)
    slope1, slope2 = (b.t - a.t) / s1, (c.t - b.t) / (s2 - s1)
    c2 = (slope2 - slope1) / s2
    if c2 == 0.0:
        return middle
    c1 = slope1 - c2 * s1
    vertex = -c1 / (2.0 * c2)
    if not 0.0 <= vertex <= s2:
        return middle
    nodes = (0.0, s1, s2)
    weights = tuple(
        float(np.prod([(vertex - nodes[j]) / (nodes[i] - nodes[j]) for j in range(3) if j != i]))
        for i in range(3))
    t = weights[0] * a.t + weights[1] * b.t + weights[2] * c.t
    return Fold(len(points) - 1, weights, float(t))
