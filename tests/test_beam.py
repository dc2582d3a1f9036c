"""Unit tests of the co-rotational beam element: derivatives, invariances, small strains."""

import numpy as np
import pytest

from scaledskin.model.beam import beam_energy, beam_energy_gradient_hessian

pytestmark = pytest.mark.unit


def _random_elements(seed, n=20):
    rng = np.random.default_rng(seed)
    q = np.column_stack([
        rng.normal(size=n), rng.normal(size=n), rng.normal(size=n) * 0.5,
        2.0 + rng.normal(size=n), 1.0 + rng.normal(size=n), rng.normal(size=n) * 0.5,
    ])
    l0 = 1.0 + rng.random(n) * 2.0
    beta0 = rng.normal(size=n) * 0.3
    return q, l0, beta0, 1.0 + 10 * rng.random(n), 0.1 + rng.random(n)


@pytest.mark.parametrize("seed", range(5))
def test_gradient_and_hessian_match_finite_differences(seed):
    q, l0, beta0, ea, ei = _random_elements(seed)
    _, grad, hess = beam_energy_gradient_hessian(q, l0, beta0, ea, ei)
    h = 1e-6
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = h
        fd_grad = (beam_energy(q + dq, l0, beta0, ea, ei) - beam_energy(q - dq, l0, beta0, ea, ei))
        np.testing.assert_allclose(grad[:, j], fd_grad / (2 * h), rtol=1e-6, atol=1e-7)
        g_plus = beam_energy_gradient_hessian(q + dq, l0, beta0, ea, ei)[1]
        g_minus = beam_energy_gradient_hessian(q - dq, l0, beta0, ea, ei)[1]
        np.testing.assert_allclose(hess[:, :, j], (g_plus - g_minus) / (2 * h),
                                   rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(hess, hess.transpose(0, 2, 1), atol=1e-12)


def test_rigid_motion_of_a_curved_element_costs_nothing():
    l0, beta0 = np.array([2.0]), np.array([0.3])
    ref = np.array([[0.0, 0.0, 0.0, 2.0 * np.cos(0.3), 2.0 * np.sin(0.3), 0.0]])
    for angle in (0.0, 0.7, -2.5, np.pi):
        c, s = np.cos(angle), np.sin(angle)
        moved = ref.copy()
        moved[0, [0, 1]] = [1.0, -2.0]
        moved[0, [3, 4]] = [1.0 + c * ref[0, 3] - s * ref[0, 4],
                            -2.0 + s * ref[0, 3] + c * ref[0, 4]]
        moved[0, [2, 5]] = angle
        u, g, _ = beam_energy_gradient_hessian(moved, l0, beta0, np.array([5.0]), np.array([1.0]))
        assert u[0] == pytest.approx(0.0, abs=1e-20)
        np.testing.assert_allclose(g, 0.0, atol=1e-12)


def test_small_strain_limits_are_the_linear_beam():
    """Axial stretch and a pure end rotation give EA u^2/(2 l0) and the 4EI/l0 stiffness."""
    ea, ei, l0 = np.array([7.0]), np.array([3.0]), np.array([2.0])
    stretch = np.array([[0.0, 0.0, 0.0, 2.001, 0.0, 0.0]])
    assert beam_energy(stretch, l0, np.zeros(1), ea, ei)[0] == pytest.approx(7.0 * 1e-6 / 4)
    rotate = np.array([[0.0, 0.0, 1e-4, 2.0, 0.0, 0.0]])
    _, g, h = beam_energy_gradient_hessian(rotate, l0, np.zeros(1), ea, ei)
    assert h[0, 2, 2] == pytest.approx(4 * 3.0 / 2.0)
    assert h[0, 5, 2] == pytest.approx(2 * 3.0 / 2.0)
    assert g[0, 1] == pytest.approx(6 * 3.0 / 4.0 * 1e-4, rel=1e-4)  # shear 6EI theta / l0^2
