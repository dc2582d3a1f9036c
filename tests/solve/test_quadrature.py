"""The work along a path integrated between its states (:func:`scaledskin.solve.quadrature.
path_work`), on one free DOF driven by a prescribed parameter, against closed forms: a
smooth path, a kink (a stiff stop, the contact's onset), and a snap of a tilted double well
whose fold and released energy are known exactly."""

import numpy as np
import pytest
from solver_fakes import one_dof_problem

from scaledskin.solve.newton import SolverSettings
from scaledskin.solve.path import follow_path
from scaledskin.solve.quadrature import NARROWEST, path_work
from scaledskin.solve.status import Status

pytestmark = pytest.mark.unit

K = 1.0


def _trapezoid(points) -> float:
    """The trapezoid rule over the states: the power is the reaction at DOF 0 (its rate 1)."""
    return float(sum(0.5 * (a.evaluation.gradient[0] + b.evaluation.gradient[0]) * (b.t - a.t)
                     for a, b in zip(points, points[1:], strict=False)))


def _energies(points) -> np.ndarray:
    return np.array([p.evaluation.energy for p in points])


def test_a_smooth_path_gives_its_energy_as_work_where_the_trapezoid_rule_does_not():
    # U = k/2 (x - t)^2 + x^4 / 2, convex in x: one path, W(t) = U(t) - U(0) exactly
    problem = one_dof_problem(
        lambda q: float(0.5 * K * (q[1] - q[0]) ** 2 + 0.5 * q[1] ** 4),
        lambda q: np.array([-K * (q[1] - q[0]), K * (q[1] - q[0]) + 2.0 * q[1] ** 3]),
        lambda q: K + 6.0 * q[1] ** 2)
    path = follow_path(problem, np.zeros(2), np.linspace(0.0, 2.0, 5), SolverSettings())
    assert path.status is Status.CONVERGED
    work = path_work(problem, path.points, SolverSettings())
    gained = _energies(path.points) - path.points[0].evaluation.energy
    # the tolerance, 1e-9 of the trapezoid sum, is met to its estimate: allow a factor 5
    assert np.abs(work.work - gained).max() < 5e-9 * gained[-1]
    assert abs(_trapezoid(path.points) - gained[-1]) > 1e-3 * gained[-1]  # what it mends
    assert work.jumps == () and not work.released.any() and work.unresolved == 0


def test_a_kink_inside_a_step_is_closed_in_on():
    # a stiff stop at x = g: U = k/2 (x - t)^2 + S/2 max(0, x - g)^2; x = t until t = g,
    # then x = (k t + S g) / (k + S): the reaction's slope jumps from 0 to k S / (k + S)
    g, stiff = 0.35, 1e3

    def energy(q):
        return float(0.5 * K * (q[1] - q[0]) ** 2 + 0.5 * stiff * max(0.0, q[1] - g) ** 2)

    problem = one_dof_problem(
        energy,
        lambda q: np.array([-K * (q[1] - q[0]),
                            K * (q[1] - q[0]) + stiff * max(0.0, q[1] - g)]),
        lambda q: K + (stiff if q[1] > g else 0.0))
    settings = SolverSettings(continuation=False)
    path = follow_path(problem, np.zeros(2), np.linspace(0.0, 1.0, 5), settings)
    assert path.status is Status.CONVERGED
    work = path_work(problem, path.points, settings)
    t = 1.0
    x = (K * t + stiff * g) / (K + stiff)
    exact = 0.5 * K * (x - t) ** 2 + 0.5 * stiff * (x - g) ** 2  # U(1) - U(0), U(0) = 0
    assert work.work[-1] == pytest.approx(exact, rel=1e-9)
    assert abs(_trapezoid(path.points) - exact) > 1e-3 * exact
    assert work.jumps == ()


def _double_well():
    # U = k/2 (x - t)^2 + (x^2 - 1)^2, k = 1: equilibria t = x + 4 x (x^2 - 1); the left
    # branch is stable for x < -1/2 and ends in a fold at x = -1/2, t = 1, where the only
    # other equilibrium is x = 1 (4 x^3 - 3 x - 1 = (x - 1)(2 x + 1)^2); by symmetry the
    # right branch ends at t = -1, x = 1/2, and jumps to x = -1
    return one_dof_problem(
        lambda q: float(0.5 * K * (q[1] - q[0]) ** 2 + (q[1] ** 2 - 1.0) ** 2),
        lambda q: np.array([-K * (q[1] - q[0]),
                            K * (q[1] - q[0]) + 4.0 * q[1] * (q[1] ** 2 - 1.0)]),
        lambda q: K + 12.0 * q[1] ** 2 - 4.0)


def test_a_snap_releases_the_energy_between_its_branches_at_the_fold():
    problem = _double_well()
    settings = SolverSettings(continuation=False)
    out = np.linspace(-1.9, 2.1, 9)  # the step from 0.6 to 1.1 holds the fold
    targets = np.concatenate([out, out[::-1][1:]])
    start = np.array([-1.9, -1.2])
    path = follow_path(problem, start, targets, settings)
    assert path.status is Status.CONVERGED
    assert path.points[8].q[1] > 1.0 and path.points[-1].q[1] < -1.0  # it snapped both ways
    work = path_work(problem, path.points, settings)
    # at the fold, U(x = -1/2, t = 1) - U(x = 1, t = 1) = 1.5^2 / 2 + 0.75^2, and the
    # same back at t = -1
    released = 0.5 * 1.5**2 + 0.75**2
    assert [r for _, r in work.jumps] == pytest.approx([released, released], rel=1e-7)
    # each located within the narrowest piece of its step (0.5 long)
    assert [t for t, _ in work.jumps] == pytest.approx([1.0, -1.0], abs=2 * NARROWEST * 0.5)
    assert work.released[-1] == pytest.approx(2 * released, rel=1e-7)
    # over the closed cycle the work done is what the jumps released, and at every state
    # the balance W = U - U_0 + R closes
    gained = _energies(path.points) - path.points[0].evaluation.energy
    assert work.work[-1] == pytest.approx(2 * released, rel=1e-7)
    assert np.abs(work.work - gained - work.released).max() < 1e-7 * released


def test_a_path_dependent_problem_is_refused():
    problem = _double_well()
    from dataclasses import replace

    frictional = replace(problem, commit=lambda q, evaluation: None)
    path = follow_path(problem, np.array([-1.9, -1.2]), np.linspace(-1.9, -1.0, 3),
                       SolverSettings())
    with pytest.raises(ValueError, match="path-independent"):
        path_work(frictional, path.points, SolverSettings())


def test_a_step_meter_integrates_each_step_as_the_path_goes():
    """A StepMeter as the problem's measure: the follower hands it each step before the
    problem commits it, and it integrates the step as path_work does after the path (the
    double well's snaps, here under a problem that commits nothing, so that both see the
    same potential)."""
    from dataclasses import replace

    from scaledskin.solve.quadrature import StepMeter

    settings = SolverSettings(continuation=False)
    committed = []
    meter = StepMeter(settings, lambda ev: ev.energy, lambda ev, start=False: {})
    problem = replace(_double_well(), commit=lambda q, ev: committed.append(q[0]),
                      measure=meter)
    meter.problem = problem
    out = np.linspace(-1.9, 2.1, 9)
    targets = np.concatenate([out, out[::-1][1:]])
    path = follow_path(problem, np.array([-1.9, -1.2]), targets, settings)
    assert path.status is Status.CONVERGED and len(committed) == len(path.points)
    measured = meter.work(path.points)
    after = path_work(replace(problem, commit=None, measure=None), path.points, settings)
    # the two share their tolerance differently (a step's own work, the path's): 1e-8
    released = 0.5 * 1.5**2 + 0.75**2
    np.testing.assert_allclose(measured.work, after.work, rtol=0, atol=1e-7 * released)
    np.testing.assert_allclose(measured.released, after.released, rtol=0,
                               atol=1e-7 * released)
    assert len(measured.jumps) == 2 and measured.unresolved == 0
    assert meter.work(path.points[:-1]) is None  # not its path's steps: no answer


def test_only_a_drop_beyond_the_work_is_a_jumps_release():
    from scaledskin.solve.quadrature import released_across

    assert released_across(2.0, 1.0, 0.1, 1e-6) == 1.0  # energy lost at a fixed parameter
    assert released_across(1.0, 2.0, 0.1, 1e-6) == 0.0  # a rise is no jump's
    assert released_across(1.1, 1.0, -0.1, 1e-6) == 0.0  # the drop is the work given back


def test_a_step_meter_integrates_the_dissipation_on_its_sub_states():
    """The energy a contact dissipates, ``integral of L ds``, integrated on the meter's
    sub-states: on the smooth path of the first test (x from 0 to ``x(2)``), a contact
    whose Coulomb limit is ``L = 1 + x^2`` and whose slip is ``s = x`` dissipates
    ``x + x^3 / 3`` exactly; the trapezoid rule over the path's four states, the
    follower's own count, is second order."""
    from dataclasses import replace

    from scaledskin.solve.quadrature import StepMeter

    problem = one_dof_problem(
        lambda q: float(0.5 * K * (q[1] - q[0]) ** 2 + 0.5 * q[1] ** 4),
        lambda q: np.array([-K * (q[1] - q[0]), K * (q[1] - q[0]) + 2.0 * q[1] ** 3]),
        lambda q: K + 6.0 * q[1] ** 2)
    settings = SolverSettings()
    states = {}  # an evaluation's DOF x, for the fake contact (the evaluation lacks q)

    def slips(evaluation, start=False):
        x = states[id(evaluation)]
        return {"contact": (1.0 + x**2, x)}  # slips from a fixed origin: their differences

    def evaluate(q, with_hessian=True):
        evaluation = problem.evaluate(q, with_hessian)
        states[id(evaluation)] = float(q[1])
        return evaluation

    meter = StepMeter(settings, lambda ev: ev.energy, slips)
    metered = replace(problem, evaluate=evaluate, commit=lambda q, ev: None, measure=meter)
    meter.problem = metered
    path = follow_path(metered, np.zeros(2), np.linspace(0.0, 2.0, 5), settings)
    assert path.status is Status.CONVERGED
    measured = meter.work(path.points)
    x = np.array([p.q[1] for p in path.points])
    exact = x + x**3 / 3.0
    np.testing.assert_allclose(measured.dissipated, exact, rtol=0, atol=1e-7 * exact[-1])
    limits = 1.0 + x**2
    trapezoid = float(np.sum(0.5 * (limits[1:] + limits[:-1]) * np.diff(x)))
    assert abs(trapezoid - exact[-1]) > 1e-3 * exact[-1]  # what it mends


def test_a_sub_state_keeps_to_its_steps_contacts():
    """A sub-state belongs to its step where its frictional contacts are the step's: each
    that both ends have, and none that neither has (a contact that touches or lets go in
    the step is one end's). Newton from a step's start was measured to land, half a
    frictional step on, where one contact had let go and another touched: another branch,
    0.085 N mm below the step's."""
    from scaledskin.solve.quadrature import _Integrator, _Node

    def node(*keys):
        return _Node(0.0, np.zeros(1), 0.0, 0.0, {k: (1.0, 0.0) for k in keys})

    integrator = _Integrator(None, SolverSettings(), 0)
    integrator.step(node("held", "lets go"), node("held", "touches"), 0.0, True, narrow=True)
    assert integrator.between(node("held", "lets go"))
    assert integrator.between(node("held", "lets go", "touches"))
    assert integrator.between(node("held"))
    assert not integrator.between(node("lets go", "touches"))  # "held" is gone
    assert not integrator.between(node("held", "elsewhere"))
