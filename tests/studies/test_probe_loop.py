"""A landscape's load cycle (``landscape(..., cycle=True)``, ``studies/probe_loop.py``): the
probe across and back. Expected from physics, not from the code's output: a frictionless
skin gives its work back over the loop and dissipates nothing; rubbing scales keep part of
it, what friction dissipated, and the force on the way back falls below the force on the
way out."""

from __future__ import annotations

import numpy as np
import pytest

import scaledskin

pytestmark = pytest.mark.unit


def three_scales(mu: float):
    """Three scales on both faces of the paper's strip (t = 1.5, d = 2 mm): the probe
    carries it across to the mirrored mode I, the scales touching on the way."""
    return scaledskin.design_from_dict({
        "membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "both", "count": 3, "thickness": 1.5, "gap": 2.0,
                    "contact_modulus": 3000.0, "friction": mu}],
        "limits": {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}})


def test_a_frictionless_loop_goes_back_to_its_start_and_gives_its_work_back():
    result = scaledskin.landscape(three_scales(0.0), end_shortening_star=0.1, steps=40,
                                  cycle=True)
    loop = result.loop
    assert result.cycle and loop.status == "converged"
    assert loop.delta_T_star[-1] == pytest.approx(loop.delta_T_star[0], abs=1e-9)
    assert loop.delta_T_star.min() < -0.2  # across past the mirrored mode I (-0.174)
    assert result.dissipated_per_cycle == 0.0
    peak = loop.work.max()
    assert abs(loop.energy[-1] - loop.energy[0]) < 1e-6 * peak
    assert loop.n_contacts.max() > 0
    # the loop's work is integrated between its states: W = U - U_0 + R at every state,
    # R the energy released where the path jumps at one position of the probe (a snap
    # from a lost branch, released at fixed displacement, so never negative); over the
    # loop the skin keeps nothing, and the work done is what the jumps released
    assert loop.work_quadrature == "adaptive"
    assert np.abs(loop.energy_balance).max() < 1e-6 * peak
    assert loop.jumps and all(released > 0.0 for _, released in loop.jumps)
    assert loop.work[-1] == pytest.approx(loop.released_per_cycle, abs=1e-6 * peak)
    assert loop.released_per_cycle > 0.0


@pytest.mark.slow
def test_rubbing_scales_make_the_probe_loop_dissipate():
    """With mu = 0.3 the loop's work and dissipation are integrated step by step on the
    same sub-states (``StepMeter``): W = U - U_0 + D + R at every state, to 1e-6 of the
    peak work (measured 8.7e-7 at 40 steps: the trapezoid rule over the states had left
    0.24 N mm of a peak work of 66, 3.6e-3, first order at the contacts' releases inside
    steps and at the kinks of the contact-free stretch past the mirrored mode). What the
    loop keeps is what friction dissipated and its snaps released."""
    result = scaledskin.landscape(three_scales(0.3), end_shortening_star=0.1, steps=40,
                                  cycle=True)
    loop = result.loop
    assert loop.status == "converged"
    assert loop.work_quadrature.startswith("adaptive")
    assert result.dissipated_per_cycle > 0.0
    peak = loop.work.max()
    assert np.abs(loop.energy_balance).max() < 1e-6 * peak
    # a snap at one probe position releases energy, never takes it: two where the probe
    # pushes a scale past another (three contacts giving way to one), each way
    assert loop.jumps and all(released > 0.0 for _, released in loop.jumps)
    assert max(released for _, released in loop.jumps) > 1e-3 * peak
    kept = loop.work[-1] - (loop.energy[-1] - loop.energy[0])
    assert kept == pytest.approx(result.dissipated_per_cycle + loop.released_per_cycle,
                                 abs=1e-6 * peak)
    # the work done against friction: the probe pushes harder out than it is pushed back
    turn = int(np.argmin(loop.delta_T_star))
    x = 0.5 * (loop.delta_T_star[0] + loop.delta_T_star[turn])
    out = np.interp(-x, -loop.delta_T_star[:turn + 1], loop.F_T_star[:turn + 1])
    back = np.interp(x, loop.delta_T_star[turn:], loop.F_T_star[turn:])
    assert out < back  # F_T pulls toward -y on the way out: more negative out than back
