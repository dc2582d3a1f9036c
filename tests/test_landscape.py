"""Energy landscape of the bare paper strip (SPEC 3.3, P5, P6) against the exact elastica.

At ``delta_L* = 0.1`` the mid-point probe sweeps the strip from its mode I (the
imperfection ``kappa* = +1e-4`` bows it toward +y, ``delta_T* = +0.19``) across the S
branch to the mirrored mode I and back out. The reference is the independent shooting
solution of the clamped extensible elastica (:mod:`scaledskin.validation.elastica`) with
the mid-point displacement prescribed: the symmetric (C) branch and the antisymmetric (S)
branch, mode I, mode II and the C-to-S bifurcation point.

The comparisons are made where they are well conditioned. Near mode I the probe force is
steep (``dF_T*/d delta_T* ~ 7000``) and crosses zero, so the default 40-element mesh's
0.1 % error in the mode I position moves ``F_T*`` by several per cent there: on that part
of the C branch the test compares ``delta_T*`` at given ``F_T*`` instead, and ``F_T*`` at
given ``delta_T*`` only farther out (0.21, 0.22), where the shift matters less.
"""

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import scaledskin
from scaledskin.paper.designs import bare_strip
from scaledskin.validation import elastica

pytestmark = pytest.mark.validation

E, LENGTH, AREA, SECOND = 4.5, 50.0, 14.0, 10 * 1.4**3 / 12
EI = E * SECOND
STAR = 0.1
DELTA_L = STAR * LENGTH
S_POINTS = (-0.15, -0.1, -0.05, 0.05, 0.1, 0.15)
# the symmetric branch of the elastica is continued through these targets in order (its own
# continuation step is too coarse once the strip goes into tension, beyond delta_T* ~ 0.216)
C_GRID = np.round(np.arange(0.186, 0.2215, 0.001), 6)


def _force_star(state):
    return state.transverse_force * LENGTH**2 / EI


@pytest.fixture(scope="module")
def result():
    return scaledskin.landscape(bare_strip(), end_shortening_star=STAR, steps=120)


@pytest.fixture(scope="module")
def exact():
    """The elastica's mode I, mode II, bifurcation, S branch samples and a dense C branch."""
    args = (E, AREA, SECOND, LENGTH, DELTA_L)
    c_branch = elastica.midpoint_probe_curve(*args, C_GRID * LENGTH, branch="symmetric")
    s_branch = elastica.midpoint_probe_curve(*args, np.array(S_POINTS) * LENGTH,
                                             branch="antisymmetric")
    return {
        "mode_one": elastica.clamped_compression(*args),
        "mode_two": elastica.mode_two(*args),
        "bifurcation": elastica.bifurcation_point(*args, sign=1),
        "c_force": np.array([_force_star(s) for s in c_branch]),
        "s_force": np.array([_force_star(s) for s in s_branch]),
    }


def _modes(result, kind):
    return [m for m in result.modes if m.kind == kind]


# --------------------------------------------------------------------------- P6: the modes


def test_the_probe_runs_to_the_end_without_jamming(result):
    assert result.status == "converged", result.message
    assert not result.jammed
    assert np.all(np.diff(result.delta_T_star) > 0)
    assert result.delta_T_star[0] < -0.25 and result.delta_T_star[-1] > 0.25
    assert np.all(result.n_contacts == 0)


def test_two_mirrored_stable_mode_one_states(result, exact):
    ones = sorted(_modes(result, "I"), key=lambda m: m.delta_T_star)
    assert len(ones) == 2
    left, right = ones
    for mode in ones:
        assert mode.stable and mode.stable_from_slope
        assert mode.lowest_eigenvalue > 0
    assert left.delta_T_star < 0 < right.delta_T_star
    assert left.delta_T_star == pytest.approx(-right.delta_T_star, rel=1e-3)
    assert left.U_star == pytest.approx(right.U_star, rel=1e-3)
    assert right.U_star == pytest.approx(1.0, abs=1e-3)  # the start state is the U0 state
    deflection = exact["mode_one"].mid_deflection / LENGTH  # 0.192427
    for mode in ones:
        assert abs(mode.delta_T_star) == pytest.approx(deflection, rel=0.01)


def test_unstable_mode_two_at_the_middle_with_the_elastica_energy(result, exact):
    twos = _modes(result, "II")
    assert len(twos) == 1
    two = twos[0]
    assert abs(two.delta_T_star) < 1e-3
    assert not two.stable and not two.stable_from_slope
    assert two.lowest_eigenvalue < 0
    ratio = exact["mode_two"].energy / exact["mode_one"].energy  # 2.00808
    assert two.U_star == pytest.approx(ratio, rel=0.01)
    assert result.U0 == pytest.approx(exact["mode_one"].energy, rel=0.005)
    # the barrier out of either mode I is the climb to mode II
    for mode in _modes(result, "I"):
        (barrier,) = mode.barriers.values()
        assert barrier == pytest.approx(ratio - 1.0, rel=0.01)
    # the modes alternate stable, unstable, stable along delta_T
    assert [m.stable for m in result.modes] == [True, False, True]


def test_the_c_to_s_bifurcation_is_located(result, exact):
    point = exact["bifurcation"].mid_displacement / LENGTH  # +0.184863 (mirror of -0.18)
    assert point > 0
    assert len(result.bifurcations) >= 1
    nearest = min(result.bifurcations, key=lambda b: abs(abs(b) - point))
    # the path records the first probe state past the bifurcation: one probe step, 2.4 x
    # 0.1926 over the sweep's 102 steps = 0.0045, while mode I lies only 0.0077 beyond it,
    # so a looser bound could not tell the bifurcation from the mode
    step = 2.4 * abs(result.modes[0].delta_T_star) / 102
    assert abs(abs(nearest) - point) <= step
    assert abs(abs(nearest) - point) < abs(abs(nearest) - abs(result.modes[0].delta_T_star))


# --------------------------------------------------------------------------- the branches


def test_s_branch_force_matches_the_elastica(result, exact):
    tool = np.interp(S_POINTS, result.delta_T_star, result.F_T_star)
    np.testing.assert_allclose(tool, exact["s_force"], rtol=0.02)


def test_c_branch_near_mode_one_matches_the_elastica(result, exact):
    """delta_T* at given F_T* on the C branch, inner and outer side of mode I (well
    conditioned where the force is steep), then F_T* farther out."""
    bifurcation = exact["bifurcation"].mid_displacement / LENGTH
    on_c = result.delta_T_star > bifurcation
    t_c, f_c = result.delta_T_star[on_c], result.F_T_star[on_c]
    assert np.all(np.diff(f_c) > 0)
    assert np.all(np.diff(exact["c_force"]) > 0)
    for force in (-20.0, -10.0, 10.0, 20.0, 50.0):
        tool = np.interp(force, f_c, t_c)
        reference = np.interp(force, exact["c_force"], C_GRID)
        assert tool == pytest.approx(reference, rel=3e-3), force
    for where in (0.21, 0.22):
        tool = np.interp(where, t_c, f_c)
        reference = np.interp(where, C_GRID, exact["c_force"])
        assert tool == pytest.approx(reference, rel=0.02), where


# --------------------------------------------------------------------------- consistency


def test_energy_is_the_work_of_the_probe(result):
    force = result.F_T_star * EI / LENGTH**2
    displacement = result.delta_T_star * LENGTH
    energy = result.U_star * result.U0
    work = cumulative_trapezoid(force, displacement, initial=0.0)
    change = energy - energy[0]
    variation = energy.max() - energy.min()
    assert np.max(np.abs(work - change)) < 5e-3 * variation


def test_the_bare_landscape_is_mirror_symmetric(result):
    t, f, u = result.delta_T_star, result.F_T_star, result.U_star
    side = t[t > 0]
    u_plus, u_minus = np.interp(side, t, u), np.interp(-side, t, u)
    f_plus, f_minus = np.interp(side, t, f), np.interp(-side, t, f)
    np.testing.assert_allclose(u_plus, u_minus, rtol=0.01)
    # F_T* is odd: 1 % of the local force, floored at 1 % of the probe's force scale
    # (the force at the bifurcation) where F_T* crosses zero
    scale = np.max(np.abs(f[np.abs(t) < 0.18]))
    assert np.all(np.abs(f_plus + f_minus) <= 0.01 * np.maximum(np.abs(f_plus), scale))


def test_energy_consistency_on_the_stable_mode_two_design():
    """Fig. 9b (both faces, contacts, three bifurcations): the work of the probe equals the
    change of U along the whole path. At 120 steps the trapezoid rule misses 1.7 % of the
    variation across contact onsets and the steep flanks of mode I; at 480 steps the miss
    is 0.03 %: quadrature error, not an inconsistency of the model."""
    from scipy.integrate import cumulative_trapezoid

    from scaledskin.paper.designs import normalised

    result = scaledskin.landscape(normalised(3, 0.04, gap_star=0.05, face="both"), 0.1,
                                  steps=480)
    m = result.design.membrane
    force = result.F_T_star * m.bending_stiffness / m.length**2
    energy = result.U_star * result.U0
    work = cumulative_trapezoid(force, result.delta_T_star * m.length, initial=0.0)
    miss = np.abs(work - (energy - energy[0])).max() / (energy.max() - energy.min())
    assert miss < 5e-3
    assert not result.jammed and len(result.bifurcations) >= 1
