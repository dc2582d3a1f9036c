"""Self-checks of the exact elastica reference (scaledskin.validation.elastica)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scaledskin.validation import elastica as el

pytestmark = pytest.mark.validation

# the paper's bare strip: mm, N, MPa
E, L, T, W = 4.5, 50.0, 1.4, 10.0
A, SM = W * T, W * T**3 / 12.0  # area, second moment
EI = E * SM
F0 = EI / L**2  # force scale of P* and F_T*


def _gauss(f, a, b, n=12):
    """Gauss-Legendre quadrature of a vectorised f on [a, b]."""
    x, w = np.polynomial.legendre.leggauss(n)
    t = 0.5 * (b - a) * x + 0.5 * (a + b)
    return 0.5 * (b - a) * float(np.dot(w, f(t)))


# ----------------------------------------------------------------- part A: mode SM


def test_threshold_is_extensible_euler_load():
    p_cr = el.critical_force(E, A, SM, L)
    euler = 4.0 * math.pi**2 * EI / L**2
    assert p_cr * (1.0 - p_cr / (E * A)) == pytest.approx(euler, rel=1e-13)
    assert p_cr == pytest.approx(euler, rel=3e-3)  # differs by P/EA = 0.26 %
    assert el.critical_end_shortening(E, A, SM, L) == pytest.approx(p_cr * L / (E * A))


def test_force_tends_to_critical_force_at_threshold():
    d_cr = el.critical_end_shortening(E, A, SM, L)
    p_cr = el.critical_force(E, A, SM, L)
    gaps = []
    for excess in (1e-2, 1e-3):
        st = el.clamped_compression(E, A, SM, L, d_cr * (1.0 + excess))
        assert st.mid_deflection > 0.0
        gaps.append(st.force / p_cr - 1.0)
    assert 0.0 < gaps[1] < 2e-5
    assert gaps[0] / gaps[1] == pytest.approx(10.0, rel=0.02)  # linear in the excess


def test_straight_state_below_threshold():
    d = 0.5 * el.critical_end_shortening(E, A, SM, L)
    st = el.clamped_compression(E, A, SM, L, d)
    assert st.force == pytest.approx(E * A * d / L, rel=1e-12)
    assert st.energy == pytest.approx(E * A * d**2 / (2.0 * L), rel=1e-9)
    assert st.mid_deflection == 0.0
    assert np.allclose(st.y, 0.0)


@pytest.mark.parametrize("ratio", [0.01, 0.1, 0.3, 0.6])
def test_inextensible_limit_matches_elliptic_solution(ratio):
    area = 1e13 * SM / L**2  # EA L^2 / EI = 1e13: extensibility effects ~ P/EA / (delta/L)
    st = el.clamped_compression(E, area, SM, L, ratio * L)
    p, w, u = el.inextensible_clamped_compression(EI, L, ratio * L)
    assert st.force == pytest.approx(p, rel=1e-7)
    assert st.mid_deflection == pytest.approx(w, rel=1e-7)
    assert st.energy == pytest.approx(u, rel=1e-7)


def test_elliptic_solution_small_amplitude_limit():
    d = 1e-6 * L
    p, w, u = el.inextensible_clamped_compression(EI, L, d)
    assert p == pytest.approx(4.0 * math.pi**2 * EI / L**2, rel=1e-5)
    assert w == pytest.approx(2.0 / math.pi * math.sqrt(d * L), rel=1e-5)
    assert u == pytest.approx(p * d, rel=1e-5)


def test_energy_is_work_of_the_end_force():
    d_cr = el.critical_end_shortening(E, A, SM, L)
    d_end = 0.2 * L

    def force(ds):
        return el.clamped_compression_curve(E, A, SM, L, ds)["force"]

    work = E * A * d_cr**2 / (2.0 * L) + _gauss(force, d_cr, d_end)
    assert el.clamped_compression(E, A, SM, L, d_end).energy == pytest.approx(work, rel=1e-8)


def test_energy_derivative_is_force():
    d, h = 0.1 * L, 1e-4 * L
    up, um = (el.clamped_compression(E, A, SM, L, d + s * h).energy for s in (1.0, -1.0))
    assert (up - um) / (2.0 * h) == pytest.approx(
        el.clamped_compression(E, A, SM, L, d).force, rel=1e-6)


def test_mode_one_shape():
    st = el.clamped_compression(E, A, SM, L, 0.1 * L)
    assert st.y[-1] == pytest.approx(0.0, abs=1e-9)
    assert st.theta[-1] == pytest.approx(0.0, abs=1e-9)
    assert st.x[-1] == pytest.approx(0.9 * L, abs=1e-9)
    assert np.allclose(st.y, st.y[::-1], atol=1e-9)  # symmetric C
    assert st.transverse_force == 0.0 and st.shear_left == 0.0
    # theta is extremal (M = 0: inflection points) at L/4 and 3L/4
    n = st.s.size - 1
    assert np.argmax(st.theta) == n // 4 and np.argmin(st.theta) == 3 * n // 4
    assert st.mid_deflection == pytest.approx(np.max(st.y))


def test_paper_strip_values_and_inextensible_error():
    curve = el.clamped_compression_curve(E, A, SM, L, np.array([0.05, 0.1, 0.2]) * L)
    assert curve["force"] == pytest.approx([0.166877, 0.171299, 0.180986], abs=1e-6)
    assert curve["mid_deflection"] / L == pytest.approx([0.136465, 0.192427, 0.264660],
                                                        abs=1e-6)
    assert curve["energy"] == pytest.approx([0.401409, 0.824074, 1.704286], abs=1e-6)
    _, w_inext, _ = el.inextensible_clamped_compression(EI, L, 0.1 * L)
    assert 0.010 < w_inext / curve["mid_deflection"][1] - 1.0 < 0.016  # "about 1 %"


def test_rejects_bad_input():
    with pytest.raises(ValueError):
        el.clamped_compression(E, A, -SM, L, 1.0)
    with pytest.raises(ValueError):
        el.clamped_compression(E, A, SM, L, -1.0)
    with pytest.raises(ValueError):
        el.midpoint_probe(E, A, SM, L, 0.1 * L, 0.0, branch="sideways")


# ----------------------------------------------------------------- part B: probe, mode II


DELTA = 0.1 * L


@pytest.fixture(scope="module")
def mode_one():
    return el.clamped_compression(E, A, SM, L, DELTA)


@pytest.fixture(scope="module")
def bifurcation():
    return el.bifurcation_point(E, A, SM, L, DELTA)


def test_symmetric_branch_at_mode_one_is_mode_one(mode_one):
    st = el.midpoint_probe(E, A, SM, L, DELTA, -mode_one.mid_deflection, "symmetric")
    assert st.transverse_force / F0 == pytest.approx(0.0, abs=1e-6)
    assert st.force == pytest.approx(mode_one.force, rel=1e-9)
    assert st.energy == pytest.approx(mode_one.energy, rel=1e-9)
    assert np.allclose(st.y, -mode_one.y, atol=1e-8)


def test_mode_two(mode_one):
    st = el.mode_two(E, A, SM, L, DELTA)
    assert st.transverse_force == pytest.approx(0.0, abs=1e-9 * F0)
    assert st.mid_displacement == pytest.approx(0.0, abs=1e-9)
    assert st.shear_left == st.shear_right != 0.0
    assert np.allclose(st.y, -st.y[::-1], atol=1e-8)  # point symmetry about the centre
    assert np.allclose(st.x + st.x[::-1], L - DELTA, atol=1e-8)
    assert st.y[-1] == pytest.approx(0.0, abs=1e-9) and abs(st.theta[-1]) < 1e-9
    assert st.energy / mode_one.energy == pytest.approx(2.00808, abs=1e-5)
    h = 1e-3 * L  # dU/d delta = P on mode II as well
    up, um = (el.mode_two(E, A, SM, L, DELTA + s * h).energy for s in (1.0, -1.0))
    assert (up - um) / (2.0 * h) == pytest.approx(st.force, rel=1e-5)


def test_mode_two_force_tends_to_its_critical_force():
    p_cr2 = el.critical_force(E, A, SM, L, mode=2)
    assert p_cr2 * (1.0 - p_cr2 / (E * A)) == pytest.approx(8.18 * math.pi**2 * F0, rel=1e-3)
    st = el.mode_two(E, A, SM, L, el.critical_end_shortening(E, A, SM, L, mode=2) * 1.001)
    assert st.force / p_cr2 - 1.0 == pytest.approx(0.0, abs=5e-5)
    assert st.mid_deflection < 1e-6 * L and np.max(np.abs(st.y)) > 1e-4 * L


def test_paper_probe_numbers(mode_one, bifurcation):
    assert mode_one.mid_deflection / L == pytest.approx(0.19, abs=0.005)
    assert bifurcation.mid_displacement / L == pytest.approx(-0.184863, abs=1e-6)
    assert bifurcation.transverse_force / F0 == pytest.approx(42.9913, abs=1e-3)
    assert bifurcation.energy / mode_one.energy == pytest.approx(1.04231, abs=1e-5)


def test_symmetric_branch_energy_is_work_of_probe_force(mode_one, bifurcation):
    ya, yb = -mode_one.mid_deflection, bifurcation.mid_displacement

    def ft(ys):
        return [s.transverse_force for s in el.midpoint_probe_curve(E, A, SM, L, DELTA, ys)]

    work = _gauss(ft, ya, yb, n=8)
    assert bifurcation.energy - mode_one.energy == pytest.approx(work, rel=1e-7)


def test_s_branch_energy_is_work_of_probe_force(bifurcation):
    ya, yb = bifurcation.mid_displacement, 0.0

    def ft(ys):
        states = el.midpoint_probe_curve(E, A, SM, L, DELTA, ys, "antisymmetric")
        return [s.transverse_force for s in states]

    work = _gauss(ft, ya, yb, n=10)
    u_two = el.mode_two(E, A, SM, L, DELTA).energy
    assert u_two - bifurcation.energy == pytest.approx(work, rel=1e-6)


def test_s_branch_is_point_symmetric_in_delta_t():
    ys = np.array([-0.1, 0.1]) * L
    neg, pos = el.midpoint_probe_curve(E, A, SM, L, DELTA, ys, "antisymmetric")
    assert neg.transverse_force == pytest.approx(-pos.transverse_force, rel=1e-8)
    assert neg.energy == pytest.approx(pos.energy, rel=1e-9)
    assert neg.force == pytest.approx(pos.force, rel=1e-9)
    assert neg.transverse_force > 0.0


def test_branches_meet_at_the_bifurcation(bifurcation):
    yb = bifurcation.mid_displacement
    gaps = []
    ys = yb + np.array([2e-3, 1e-3]) * L
    s_sts = el.midpoint_probe_curve(E, A, SM, L, DELTA, ys, "antisymmetric")
    c_sts = el.midpoint_probe_curve(E, A, SM, L, DELTA, ys, "symmetric")
    for s_st, c_st in zip(s_sts, c_sts, strict=True):
        gaps.append([abs(s_st.transverse_force - c_st.transverse_force) / F0,
                     abs(s_st.force - c_st.force) / F0, abs(s_st.energy - c_st.energy)])
    ratio = np.array(gaps[0]) / np.array(gaps[1])
    # both branches reach the same point: F_T and P gaps are O(h), the energy gap O(h^2)
    # (equal U and equal dU/d delta_T = F_T there)
    assert np.allclose(ratio, [2.0, 2.0, 4.0], rtol=0.05)
    assert bifurcation.shear_left == pytest.approx(-bifurcation.shear_right)
    with pytest.raises(ValueError):  # no S shape beyond the bifurcation
        el.midpoint_probe(E, A, SM, L, DELTA, yb - 2e-3 * L, "antisymmetric")
