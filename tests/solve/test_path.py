"""The path follower (:func:`scaledskin.solve.path.follow_path`) on one free DOF driven by a
prescribed parameter, and its predictor, against closed forms."""


import numpy as np
import pytest
from solver_fakes import one_dof_problem as _problem

from scaledskin.solve.newton import SolverSettings
from scaledskin.solve.path import (
    SHORTEST_STEP,
    STALL_CUTS,
    PathPoint,
    _extrapolations,
    _predict,
    follow_path,
)
from scaledskin.solve.problem import Problem
from scaledskin.solve.status import Status

pytestmark = pytest.mark.unit

K, C4 = 2.0, 0.5




# U = k/2 (x - t)^2 + c x^4: equilibria k (x - t) + 4 c x^3 = 0, i.e. t = x + 4 c x^3 / k,
# one per t (U is convex in x)
def _smooth():
    return _problem(
        lambda q: float(0.5 * K * (q[1] - q[0]) ** 2 + C4 * q[1] ** 4),
        lambda q: np.array([-K * (q[1] - q[0]), K * (q[1] - q[0]) + 4 * C4 * q[1] ** 3]),
        lambda q: K + 12 * C4 * q[1] ** 2)


def _on_path(point):
    """On the closed-form path t = x + 4 c x^3 / k, within what the convergence test
    promises: the Newton step from the state is at most the increment tolerance (1e-8, scale
    1), so x is that close to the path's x, and t(x) within t'(x) = 1 + 12 c x^2 / k times
    it (doubled for the step's own error)."""
    t, x = point.q
    allowed = 2e-8 * (1 + 12 * C4 * x**2 / K)
    return t + 0.0 == pytest.approx(point.t, abs=1e-15) and abs(
        x + 4 * C4 * x**3 / K - t) < allowed


def test_follows_the_known_path():
    targets = np.linspace(0.0, 2.0, 11)
    result = follow_path(_smooth(), np.zeros(2), targets, SolverSettings())
    assert result.status is Status.CONVERGED
    assert result.message == ""
    assert [p.t for p in result.points] == pytest.approx(list(targets), abs=1e-12)
    assert all(_on_path(p) for p in result.points)
    assert all(p.stable for p in result.points)  # U convex in x
    assert result.bifurcations == ()


def test_stop_callback_ends_the_path_with_its_status():
    targets = np.linspace(0.0, 2.0, 11)

    def stop(point):
        return Status.JAMMED if point.t >= 1.0 - 1e-12 else None

    result = follow_path(_smooth(), np.zeros(2), targets, SolverSettings(), stop=stop)
    assert result.status is Status.JAMMED
    assert [p.t for p in result.points] == pytest.approx(list(targets[:6]), abs=1e-12)
    assert all(_on_path(p) for p in result.points)


# U = sqrt(1 + x^2) + s(t) x with s = 0 up to t = 1 and s = 2 beyond: the equilibrium is
# x = 0 for t <= 1; beyond, dU/dx = x / sqrt(1 + x^2) + 2 >= 1 never vanishes (no
# equilibrium), while U and its derivatives stay finite and the tangent positive
def _slope(t):
    return 0.0 if t <= 1.0 + 1e-12 else 2.0


def _no_equilibrium_beyond_one():
    return _problem(
        lambda q: float(np.sqrt(1.0 + q[1] ** 2) + _slope(q[0]) * q[1]),
        lambda q: np.array([0.0, q[1] / np.sqrt(1.0 + q[1] ** 2) + _slope(q[0])]),
        lambda q: (1.0 + q[1] ** 2) ** -1.5)


TARGETS = np.linspace(0.0, 2.0, 11)
REACHED = TARGETS[:6]  # 0, 0.2, ..., 1.0


def test_no_equilibrium_ends_diverged_with_the_states_kept():
    # the plain follower (no arc length): its cut count is the test
    settings = SolverSettings(max_cuts=4, continuation=False)
    result = follow_path(_no_equilibrium_beyond_one(), np.zeros(2), TARGETS, settings)
    assert result.status is Status.DIVERGED
    assert [p.t for p in result.points] == pytest.approx(list(REACHED), abs=1e-12)
    assert all(abs(p.q[1]) < 1e-9 for p in result.points)
    assert result.cuts == settings.max_cuts + 1  # the cuts of the last step, all failed


def test_non_finite_ends_nonfinite_with_the_states_kept():
    def energy(q):
        return float("nan") if q[0] > 1.0 + 1e-12 else float(0.5 * (q[1] - q[0]) ** 2)

    def gradient(q):
        if q[0] > 1.0 + 1e-12:
            return np.full(2, np.nan)
        return np.array([-(q[1] - q[0]), q[1] - q[0]])

    problem = _problem(energy, gradient, lambda q: 1.0)
    result = follow_path(problem, np.zeros(2), TARGETS, SolverSettings(max_cuts=3))
    assert result.status is Status.NONFINITE
    assert [p.t for p in result.points] == pytest.approx(list(REACHED), abs=1e-12)
    # equilibrium x = t
    assert all(p.q[1] == pytest.approx(p.t, abs=1e-9) for p in result.points)


def test_solve_budget_ends_step_limit():
    # 10 steps, 2 solves each, plus the start: 21 solves in all; reaching t = 1 takes 6
    # (the start and 5 steps), and the step past it fails for ever (30 cuts allowed), so the
    # budget runs out
    settings = SolverSettings(max_cuts=30, max_solves_per_step=2)
    result = follow_path(_no_equilibrium_beyond_one(), np.zeros(2), TARGETS, settings)
    assert result.status is Status.STEP_LIMIT
    assert [p.t for p in result.points] == pytest.approx(list(REACHED), abs=1e-12)
    # solves 7 to 21 are failed tries (cuts); the 22nd is refused by the budget
    assert result.cuts == 21 - 6


def test_keyboard_interrupt_ends_interrupted_with_the_states_kept():
    base = _smooth()

    def evaluate(q, with_hessian=True):
        if q[0] > 1.0 + 1e-12:
            raise KeyboardInterrupt
        return base.evaluate(q, with_hessian)

    problem = Problem(evaluate=evaluate, energy=base.energy, prescribe=base.prescribe,
                      free=base.free, scale=base.scale, energy_scale=1.0)
    result = follow_path(problem, np.zeros(2), TARGETS, SolverSettings())
    assert result.status is Status.INTERRUPTED
    assert [p.t for p in result.points] == pytest.approx(list(REACHED), abs=1e-12)
    assert all(_on_path(p) for p in result.points)


def test_start_without_equilibrium_ends_diverged_without_states():
    targets = np.linspace(1.5, 2.0, 3)
    result = follow_path(_no_equilibrium_beyond_one(), np.zeros(2), targets,
                         SolverSettings())
    assert result.status is Status.DIVERGED
    assert result.points == ()


# the predictor


def _quadratic(t):
    # a smooth path whose curvature is small against its slope
    return np.array([1.0 + 2.0 * t + 0.1 * t * t, -t + 0.05 * t * t, 3.0])


def test_extrapolations_reproduce_a_quadratic_path():
    t0, t1, t2, t = 0.0, 0.1, 0.25, 0.4  # unequal steps: Lagrange, not a finite difference
    out = _extrapolations(_quadratic(t0), _quadratic(t1), _quadratic(t2), t0, t1, t2, t)
    # the parabola through three points of a quadratic is the quadratic itself
    np.testing.assert_allclose(out, _quadratic(t), rtol=0, atol=1e-14)


def test_extrapolations_fall_back_to_the_secant_on_a_large_correction():
    # q = 10 t^2 at t = 0, 0.1, 0.2, extrapolated to 0.3: the secant through the last two
    # gives 0.4 + (0.4 - 0.1) = 0.7 (a move of 0.3 from q2), the parabola 0.9 (exact), a
    # correction of 0.2 > 0.15 = half the move: the secant is returned
    q = [np.array([10.0 * t * t]) for t in (0.0, 0.1, 0.2)]
    out = _extrapolations(q[0], q[1], q[2], 0.0, 0.1, 0.2, 0.3)
    np.testing.assert_allclose(out, [0.7], rtol=0, atol=1e-14)


def test_extrapolations_keep_the_parabola_at_half_the_move():
    # q = a t^2 + t at t = 0, 1, 2, to t = 3: q1 = a + 1, q2 = 4 a + 2, the secant
    # 2 q2 - q1 = 7 a + 3, a move of 3 a + 1 from q2; the parabola 9 a + 3 corrects it by
    # 2 a: kept while 2 a <= (3 a + 1) / 2, i.e. a <= 1 (a = 0.9 kept, a = 1.1 rejected)
    for a, expected in ((0.9, 9 * 0.9 + 3), (1.1, 7 * 1.1 + 3)):
        q = [np.array([a * t * t + t]) for t in (0.0, 1.0, 2.0)]
        out = _extrapolations(q[0], q[1], q[2], 0.0, 1.0, 2.0, 3.0)
        assert out[0] == pytest.approx(expected, rel=1e-13)


def _history(contacts=(0, 0, 0)):
    return [PathPoint(t, _quadratic(t), None, 1, True, c)
            for t, c in zip((0.0, 0.1, 0.25), contacts, strict=True)]


def test_predict_parabola_secant_and_contacts():
    history = _history()
    t = 0.4
    secant = _quadratic(0.25) + (t - 0.25) / (0.25 - 0.1) * (_quadratic(0.25) - _quadratic(0.1))
    np.testing.assert_allclose(_predict(history, t, "parabola"), _quadratic(t), atol=1e-14)
    np.testing.assert_allclose(_predict(history, t, "secant"), secant, atol=1e-14)
    # a contact among the last three states: the secant whatever the kind
    np.testing.assert_allclose(_predict(_history((0, 2, 0)), t, "parabola"), secant,
                               atol=1e-14)
    # two states: the secant; one: the state itself
    np.testing.assert_allclose(_predict(history[1:], t, "parabola"), secant, atol=1e-14)
    np.testing.assert_array_equal(_predict(history[:1], t, "parabola"), history[0].q)


def _ends_at_one():
    """Equilibria x = t up to t = 1, none beyond (NaN energy)."""

    def energy(q):
        return float("nan") if q[0] >= 1.0 else float(0.5 * (q[1] - q[0]) ** 2)

    def gradient(q):
        if q[0] >= 1.0:
            return np.full(2, np.nan)
        return np.array([-(q[1] - q[0]), q[1] - q[0]])

    return _problem(energy, gradient, lambda q: 1.0)


def test_a_path_closing_in_on_a_limit_ends_as_stalled():
    # each sub-step that converges is shorter than the one before (they close in on t = 1,
    # and each resets the count of cuts in a row): the path ends after STALL_CUTS * max_cuts
    # cuts within the step instead of crawling on
    result = follow_path(_ends_at_one(), np.zeros(2), [0.0, 0.5, 1.5],
                         SolverSettings(max_cuts=3))
    assert result.status is Status.NONFINITE
    assert f"{STALL_CUTS * 3 + 1} cuts within one step: stalled" in result.message
    assert result.cuts == STALL_CUTS * 3 + 1
    assert 1.0 - 1e-3 < result.points[-1].t < 1.0


def test_no_sub_step_is_shorter_than_the_floor():
    # with cuts enough to pass the stall count, the sub-steps closing in on t = 1 would
    # halve on toward round-off; below SHORTEST_STEP of the nominal step the path ends
    result = follow_path(_ends_at_one(), np.zeros(2), [0.0, 0.5, 1.5],
                         SolverSettings(max_cuts=40))
    assert "the step fell below 1e-09 of its nominal length: stalled" in result.message
    t = np.array([p.t for p in result.points])
    assert np.diff(t).min() >= SHORTEST_STEP * 1.0


def test_a_path_that_stalls_below_round_off_ends_diverged():
    # with 60 cuts allowed and a requested step of 2e-8 at t = 1, the sub-steps reach the
    # round-off of t (1.1e-16) before the floor (SHORTEST_STEP of 2e-8 = 2e-17) and the
    # cut limit
    start = 1.0 - 1e-8
    result = follow_path(_ends_at_one(), np.array([start, start]), [start, 1.0 + 1e-8],
                         SolverSettings(max_cuts=60, max_solves_per_step=10_000))
    assert result.cuts < STALL_CUTS * 60  # round-off comes first
    assert result.status is Status.DIVERGED
    assert "round-off" in result.message
    assert result.points[-1].t == pytest.approx(1.0, abs=1e-12) and result.points[-1].t < 1.0


def test_a_stop_request_ends_the_path_interrupted_with_its_states():
    from scaledskin.solve.path import clear_stop, request_stop

    calls = []
    problem = _smooth()
    real = problem.evaluate

    def evaluate(q, with_hessian=True):
        calls.append(q[0])
        if len(calls) == 30:  # a signal arrives half way
            assert request_stop() is False
        return real(q, with_hessian)

    import dataclasses

    try:
        result = follow_path(dataclasses.replace(problem, evaluate=evaluate), np.zeros(2),
                             TARGETS, SolverSettings())
        assert result.status is Status.INTERRUPTED and "signal" in result.message
        assert 1 < len(result.points) < len(TARGETS)
        assert all(_on_path(p) for p in result.points)
        assert request_stop() is True  # the request stands until cleared
    finally:
        clear_stop()
    assert follow_path(problem, np.zeros(2), TARGETS, SolverSettings()).status is \
        Status.CONVERGED


def test_a_step_the_problem_finds_inadmissible_is_cut_short():
    """``Problem.admissible``: a state that may not end its step (friction's: a contact
    touched in it) makes the follower cut the step, down to ADMISSIBLE_FLOOR of it. Here
    x crossing 1/2 inside a step is such an event: the step that crosses it ends up no
    longer than the floor, and the path goes on to its end."""
    from dataclasses import replace

    from scaledskin.solve.path import ADMISSIBLE_FLOOR

    base = _smooth()
    accepted = [0.0]

    def evaluate(q, with_hessian=True):
        ev = base.evaluate(q, with_hessian)
        ev.crossed = accepted[-1] < 0.5 <= q[1]
        return ev

    problem = replace(base, evaluate=evaluate, commit=lambda q, ev: accepted.append(q[1]),
                      admissible=lambda ev: not ev.crossed)
    targets = np.linspace(0.0, 2.0, 5)
    result = follow_path(problem, np.zeros(2), targets, SolverSettings(continuation=False))
    assert result.status is Status.CONVERGED
    assert result.points[-1].t == pytest.approx(2.0)
    x = np.array([p.q[1] for p in result.points])
    t = np.array([p.t for p in result.points])
    k = int(np.flatnonzero(x >= 0.5)[0])  # the first state past the event
    assert t[k] - t[k - 1] <= ADMISSIBLE_FLOOR * 0.5 + 1e-15
    # each state knows the part of its requested step that reached it
    assert result.points[k].fraction == pytest.approx((t[k] - t[k - 1]) / 0.5)
    assert result.points[1].fraction == 1.0
