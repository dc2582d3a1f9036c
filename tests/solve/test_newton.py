"""The Newton solve (:func:`scaledskin.solve.newton.newton`) on small potentials built by
hand, whose minimisers, saddles, gradients and Hessians are known in closed form."""


import numpy as np
import pytest
from solver_fakes import Ev

from scaledskin.model.tangent import BandedTangent
from scaledskin.solve.newton import SolverSettings, newton
from scaledskin.solve.problem import Problem

pytestmark = pytest.mark.unit




def _problem(energy, gradient, hessian, n, prescribed_value=0.0, scale=1.0):
    """A Problem on ``n`` DOFs, DOF 0 prescribed; ``hessian(q)`` the dense (n, n) Hessian,
    stored here in lower band storage (half bandwidth 1) over the free DOFs."""
    free = np.arange(1, n)

    def evaluate(q, with_hessian=True):
        tangent = None
        if with_hessian:
            h = hessian(q)[np.ix_(free, free)]
            m = len(free)
            band = np.zeros((2, m), order="F")
            band[0] = np.diag(h)
            band[1, :m - 1] = np.diag(h, -1)
            tangent = BandedTangent(band)
        return Ev(energy(q), gradient(q), tangent)

    def prescribe(q, t):
        q = q.copy()
        q[0] = prescribed_value if t is None else t
        return q

    return Problem(evaluate=evaluate, energy=energy, prescribe=prescribe, free=free,
                   scale=np.full(n, scale), energy_scale=1.0)


# a convex chain: quartic and quadratic wells at c_i and springs between neighbours,
# prescribed DOF 0 at c_0; the energy is zero at q = c and positive elsewhere, so q = c is
# the unique minimiser
C = np.array([0.3, -0.2, 0.5, 0.1, -0.4])
A, B, K = 2.0, 0.5, 1.0


def _chain_energy(q):
    d = q - C
    return float(np.sum(0.25 * A * d**4 + 0.5 * B * d**2) + 0.5 * K * np.sum(np.diff(d) ** 2))


def _chain_gradient(q):
    d = q - C
    g = A * d**3 + B * d
    s = np.diff(d)
    g[:-1] -= K * s
    g[1:] += K * s
    return g


def _chain_hessian(q):
    d = q - C
    n = len(q)
    h = np.diag(3 * A * d**2 + B)
    for i in range(n - 1):
        h[i, i] += K
        h[i + 1, i + 1] += K
        h[i, i + 1] = h[i + 1, i] = -K
    return h


def _chain():
    return _problem(_chain_energy, _chain_gradient, _chain_hessian, len(C),
                    prescribed_value=C[0])


def test_chain_derivatives_by_finite_differences():
    # the hand-written gradient and Hessian are the energy's (central differences)
    q = np.array([0.1, 0.4, -0.3, 0.2, 0.6])
    h = 1e-6
    fd_g = [(_chain_energy(q + h * e) - _chain_energy(q - h * e)) / (2 * h)
            for e in np.eye(5)]
    fd_h = np.array([(_chain_gradient(q + h * e) - _chain_gradient(q - h * e)) / (2 * h)
                     for e in np.eye(5)])
    np.testing.assert_allclose(_chain_gradient(q), fd_g, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(_chain_hessian(q), fd_h, rtol=1e-7, atol=1e-9)


def test_newton_converges_to_the_known_minimiser():
    problem = _chain()
    q0 = problem.prescribe(C + np.array([0.0, 0.15, -0.1, 0.12, 0.05]), None)
    result = newton(problem, q0, SolverSettings())
    assert result.converged and result.finite
    assert result.definite is True
    assert not result.started_unstable
    np.testing.assert_allclose(result.q, C, rtol=0, atol=1e-10)  # q = c, see above
    assert result.iterations <= 6  # quadratic convergence from 0.15 away


def test_newton_convergence_is_quadratic():
    # the same solve stopped after k iterations (the iteration is deterministic): the
    # error e_k = |q_k - c| obeys e_{k+1} <= M e_k^2 until round-off
    problem = _chain()
    q0 = problem.prescribe(C + np.array([0.0, 0.3, -0.25, 0.2, 0.1]), None)
    errors = []
    for k in range(1, 7):
        result = newton(problem, q0, SolverSettings(max_iterations=k))
        errors.append(float(np.abs(result.q - C).max()))
    errors = np.array(errors)
    big = errors > 1e-12
    ratios = errors[1:][big[1:]] / errors[:-1][big[1:]] ** 2
    assert len(ratios) >= 2
    assert ratios.max() < 10.0  # e_{k+1} <= 10 e_k^2
    assert errors[-1] < 1e-12


# a double well in x coupled to y, DOFs (p, x, y), p prescribed at 0:
# U = (x^2 - 1)^2 / 4 + (y - x - p)^2 / 2; minima x = y = +-1, saddle x = y = 0; the
# free Hessian [[3 x^2, -1], [-1, 1]] is indefinite for |x| < 1 / sqrt(3)
def _well_energy(q):
    p, x, y = q
    return float(0.25 * (x * x - 1.0) ** 2 + 0.5 * (y - x - p) ** 2)


def _well_gradient(q):
    p, x, y = q
    s = y - x - p
    return np.array([-s, x * (x * x - 1.0) - s, s])


def _well_hessian(q):
    p, x, y = q
    return np.array([[1.0, 1.0, -1.0], [1.0, 3 * x * x, -1.0], [-1.0, -1.0, 1.0]])


def _well():
    return _problem(_well_energy, _well_gradient, _well_hessian, 3)


def test_descent_from_near_the_saddle_reaches_a_minimum():
    problem = _well()
    q0 = np.array([0.0, 0.1, 0.1])  # on the +x side of the saddle, tangent indefinite
    result = newton(problem, q0, SolverSettings(stability_check=True))
    assert result.converged
    assert result.started_unstable
    assert result.definite is True
    # the gradient at q0 points to -x (dU/dx = -0.099), so descent goes to x = +1
    np.testing.assert_allclose(result.q, [0.0, 1.0, 1.0], atol=1e-9)
    assert result.evaluation.energy < _well_energy(q0)


def test_plain_newton_converges_to_the_saddle():
    problem = _well()
    q0 = np.array([0.0, 0.1, 0.1])
    result = newton(problem, q0, SolverSettings(stability_check=False))
    assert result.converged
    assert result.definite is False  # the saddle's tangent is indefinite
    np.testing.assert_allclose(result.q, [0.0, 0.0, 0.0], atol=1e-9)


def test_nan_potential_is_reported_not_finite():
    n = 4

    def energy(q):
        return float("nan")

    problem = _problem(energy, lambda q: np.full(n, np.nan),
                       lambda q: np.full((n, n), np.nan), n)
    result = newton(problem, np.zeros(n), SolverSettings())
    assert result.converged is False
    assert result.finite is False


def test_nan_tangent_is_reported_not_finite():
    # a finite energy and gradient but a NaN Hessian: no direction can be found
    n = 4
    problem = _problem(lambda q: float(np.sum(q**2)), lambda q: 2 * q,
                       lambda q: np.full((n, n), np.nan), n)
    result = newton(problem, np.array([0.0, 1.0, 1.0, 1.0]), SolverSettings())
    assert result.converged is False
    assert result.finite is False


# U = sqrt(1 + x^2) + (y - p)^2 / 2, DOFs (p, x, y): the minimiser is x = 0, y = p. From
# x = 1.5 the full Newton step in x is -x (1 + x^2) = -4.875, to x = -3.375, where the
# energy is higher (sqrt(1 + 3.375^2) = 3.52 > sqrt(1 + 1.5^2) = 1.80): the line search
# rejects it and halves the step, to x = -0.9375 (energy 1.37, accepted by Armijo)
def _arch_energy(q):
    p, x, y = q
    return float(np.sqrt(1.0 + x * x) + 0.5 * (y - p) ** 2)


def _arch_gradient(q):
    p, x, y = q
    return np.array([-(y - p), x / np.sqrt(1.0 + x * x), y - p])


def _arch_hessian(q):
    p, x, y = q
    return np.array([[1.0, 0.0, -1.0], [0.0, (1.0 + x * x) ** -1.5, 0.0], [-1.0, 0.0, 1.0]])


def test_line_search_evaluates_derivatives_only_at_accepted_points():
    base = _problem(_arch_energy, _arch_gradient, _arch_hessian, 3, scale=100.0)
    calls = {"evaluate": [], "energy": []}

    def evaluate(q, with_hessian=True):
        calls["evaluate"].append((q.copy(), with_hessian))
        return base.evaluate(q, with_hessian)

    def energy(q):
        calls["energy"].append(q.copy())
        return base.energy(q)

    problem = Problem(evaluate=evaluate, energy=energy, prescribe=base.prescribe,
                      free=base.free, scale=base.scale, energy_scale=1.0)
    q0 = np.array([0.2, 1.5, 0.7])
    result = newton(problem, q0, SolverSettings())
    assert result.converged
    np.testing.assert_allclose(result.q, [0.2, 0.0, 0.2], atol=1e-9)

    evaluated = [q for q, _ in calls["evaluate"]]
    tried = calls["energy"]
    assert all(with_hessian for _, with_hessian in calls["evaluate"])
    # one evaluation with derivatives at the start and one per accepted iterate
    assert len(evaluated) == result.iterations + 1
    np.testing.assert_array_equal(evaluated[0], q0)
    np.testing.assert_array_equal(evaluated[-1], result.q)
    # every accepted point was first a trial of the energy alone
    for q in evaluated[1:]:
        assert any(np.array_equal(q, t) for t in tried)
    # the rejected full step (closed form above) had its energy computed, nothing else
    rejected = np.array([0.2, 1.5 - 1.5 * (1 + 1.5**2), 0.2])
    assert any(np.allclose(t, rejected, atol=1e-12) for t in tried)
    assert not any(np.allclose(q, rejected, atol=1e-6) for q in evaluated)
    # the halved step was accepted (y, whose Newton step is exactly p - y, moves half way)
    halved = [0.2, 1.5 - 0.5 * 1.5 * (1 + 1.5**2), 0.7 + 0.5 * (0.2 - 0.7)]
    np.testing.assert_allclose(evaluated[1], halved, rtol=0, atol=1e-12)
    assert len(tried) > len(evaluated) - 1  # some trial was rejected
