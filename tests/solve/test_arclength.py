"""Pseudo-arc-length continuation (:mod:`scaledskin.solve.arclength`): the bordered solve
against a dense solve, the parameter rate against its closed form, the corrector onto a
known curve, and the path follower through folds (:func:`scaledskin.solve.path.follow_path`)
against the closed form of an S-shaped path."""

import math

import numpy as np
import pytest
from solver_fakes import one_dof_problem

from scaledskin.model.tangent import BandedTangent
from scaledskin.solve.arclength import bordered_solve, corrector, parameter_rate
from scaledskin.solve.newton import SolverSettings
from scaledskin.solve.path import follow_path
from scaledskin.solve.status import Status

pytestmark = pytest.mark.unit


def _band_of(dense: np.ndarray, kd: int) -> np.ndarray:
    m = dense.shape[0]
    band = np.zeros((kd + 1, m), order="F")
    for d in range(kd + 1):
        band[d, :m - d] = np.diag(dense, -d)
    return band


def _random_band(m, kd, rng, shift):
    dense = np.zeros((m, m))
    for d in range(kd + 1):
        values = rng.normal(size=m - d)
        dense += np.diag(values, -d) + (np.diag(values, d) if d else 0)
    return dense + shift * np.eye(m)


@pytest.mark.parametrize("shift", [12.0, 0.0])  # positive definite, then indefinite
def test_bordered_solve_matches_a_dense_solve(shift):
    rng = np.random.default_rng(3)
    m, kd = 30, 4
    banded = _random_band(m, kd, rng, shift)  # in band order
    column, row, rhs = rng.normal(size=m), rng.normal(size=m), rng.normal(size=m)
    corner, last = 0.7, -0.3
    order = rng.permutation(m)  # band position i holds free DOF order[i]
    tangent = BandedTangent(_band_of(banded, kd), order)
    dense = np.empty_like(banded)
    dense[np.ix_(order, order)] = banded  # in free-DOF order
    x, y = bordered_solve(tangent, column, row, corner, rhs, last)
    full = np.block([[dense, column[:, None]], [row[None, :], np.array([[corner]])]])
    expected = np.linalg.solve(full, np.append(rhs, last))
    np.testing.assert_allclose(np.append(x, y), expected, rtol=1e-9, atol=1e-10)


def test_bordered_solve_is_regular_where_the_tangent_is_singular():
    # at a fold K is singular and the bordered matrix is not: here K = diag(0, 1, 2) with
    # the border reaching the null direction
    dense = np.diag([0.0, 1.0, 2.0])
    tangent = BandedTangent(_band_of(dense, 1))
    column, row = np.array([1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    x, y = bordered_solve(tangent, column, row, 0.0, np.array([1.0, 2.0, 4.0]), 3.0)
    # rows: y = 1, x1 = 2, 2 x2 = 4, x0 = 3
    np.testing.assert_allclose(np.append(x, y), [3.0, 2.0, 2.0, 1.0], atol=1e-12)


# the S-curve: U = (x - t)^2 / 2 + x^4 / 4 - x^2, so dU/dx = x^3 - x - t: the equilibria are
# t = x^3 - x, with folds where dt/dx = 3 x^2 - 1 = 0, at x = -+1/sqrt(3), t = +-2/(3 sqrt 3);
# the tangent d2U/dx2 = 3 x^2 - 1 is negative between them (unstable)
FOLD_T = 2.0 / (3.0 * math.sqrt(3.0))


def _s_curve():
    return one_dof_problem(
        lambda q: float(0.5 * (q[1] - q[0]) ** 2 + q[1]**4 / 4 - q[1]**2),
        lambda q: np.array([-(q[1] - q[0]), q[1]**3 - q[1] - q[0]]),
        lambda q: 3 * q[1]**2 - 1)


def _start(t):
    roots = np.roots([1.0, 0.0, -1.0, -t])
    return np.array([t, float(min(r.real for r in roots if abs(r.imag) < 1e-12))])


def test_parameter_rate_is_the_coupling_of_the_prescribed_dof():
    # dg_x / dt = -1 (g_x = x^3 - x - t)
    rate = parameter_rate(_s_curve(), np.array([0.3, -0.2]), 0.3)
    np.testing.assert_allclose(rate, [-1.0], atol=1e-9)


def test_corrector_lands_on_the_curve_and_the_hyperplane_at_the_fold():
    # start on the curve just below the fold, step along the tangent there: the state found
    # is on t = x^3 - x and on the hyperplane through the predictor
    problem = _s_curve()
    x0 = -1.0 / math.sqrt(3.0) - 0.05
    q0 = np.array([x0**3 - x0, x0])
    direction = (np.array([1.0]) / math.sqrt(2.0), 1.0 / math.sqrt(2.0))
    ds = 0.1
    q_pred = q0 + ds * np.array([direction[1], direction[0][0]])
    result = corrector(problem, q_pred, q_pred[0], direction, SolverSettings())
    assert result.converged
    x, t = result.q[1], result.t
    assert t == result.q[0]
    assert abs(x**3 - x - t) < 1e-8
    hyperplane = direction[0][0] * (x - q_pred[1]) + direction[1] * (t - q_pred[0])
    assert abs(hyperplane) < 1e-10


def test_the_path_is_traced_through_both_folds_of_an_s_curve():
    targets = np.linspace(-2.0, 2.0, 21)
    result = follow_path(_s_curve(), _start(-2.0), targets, SolverSettings())
    assert result.status is Status.CONVERGED
    # both folds, each located within 1e-3 of the closed form (the vertex of t(s) through
    # the three states around it)
    assert [round(np.sign(f.t)) for f in result.folds] == [1, -1]
    for fold in result.folds:
        assert abs(abs(fold.t) - FOLD_T) < 1e-3
    # every state on the curve; unstable exactly between the folds (|x| < 1/sqrt 3)
    for p in result.points:
        x = p.q[1]
        assert abs(x**3 - x - p.t) < 1e-7
        if abs(abs(x) - 1 / math.sqrt(3)) > 1e-3:
            assert p.stable == (abs(x) > 1 / math.sqrt(3))
    t = np.array([p.t for p in result.points])
    assert (np.diff(t) < 0).any()  # the path turns back in t
    assert result.points[-1].t == pytest.approx(2.0)


def test_without_continuation_the_path_jumps_over_the_fold():
    # the plain follower's Newton descent leaves the branch at the fold for the far one:
    # no state between the folds, none unstable
    targets = np.linspace(-2.0, 2.0, 21)
    result = follow_path(_s_curve(), _start(-2.0), targets, SolverSettings(continuation=False))
    assert result.status is Status.CONVERGED and result.folds == ()
    assert all(abs(p.q[1]) > 1 / math.sqrt(3) for p in result.points)


def _turning_back():
    # U = x^2/2 - x^3/3 - t x: equilibria t = x - x^2, one fold at x = 1/2, t = 1/4, and no
    # equilibrium at all for t > 1/4 (U unbounded below in x)
    return one_dof_problem(
        lambda q: float(q[1]**2 / 2 - q[1]**3 / 3 - q[0] * q[1]),
        lambda q: np.array([-q[1], q[1] - q[1]**2 - q[0]]),
        lambda q: 1 - 2 * q[1])


def test_a_path_that_turns_back_for_good_ends_at_its_fold():
    # start on the stable branch x < 1/2 at t = -2 (x = -1)
    result = follow_path(_turning_back(), np.array([-2.0, -1.0]), np.linspace(-2, 1, 13),
                         SolverSettings())
    # nothing lies beyond the fold: the parameter cannot be pushed further, a lock (a
    # verdict under displacement control, as a limit is)
    assert result.status is Status.JAMMED
    assert result.message.startswith("locked at t = 0.25")
    assert len(result.folds) == 1 and abs(result.folds[0].t - 0.25) < 1e-3
    # the path ends at the fold's state: the branch behind it is dropped
    assert result.points[-1].t == pytest.approx(result.folds[0].t, abs=5e-3)
    assert all(p.t <= 0.25 + 1e-9 for p in result.points)
