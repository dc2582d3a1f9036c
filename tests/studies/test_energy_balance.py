"""The energy balance every compression and bend reports: the work done on the skin (the
reactions at the prescribed DOFs times their moves, trapezoid rule) against the energy it
stores and the energy friction dissipates (scaledskin.studies.observables)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import scaledskin
from scaledskin.studies.compression import compress

pytestmark = pytest.mark.unit


def _six_scales(friction: float = 0.0):
    return scaledskin.design_from_dict({
        "membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "top", "count": 6, "thickness": 2.5, "gap": 0.5,
                    "contact_modulus": 3000.0, "friction": friction}],
        "limits": {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}})


def test_a_compression_cycle_gives_its_work_back_without_friction():
    """Compressed past buckling and released: an elastic skin returns to its reference
    state, the work done on it returns to zero and W = U - U_0 at every state (no jump: the
    buckling of a perfect strip is a pitchfork, whose branches meet at F_cr). A cycle's
    work is integrated between its states (``work_quadrature`` "adaptive"): the trapezoid
    rule over the states was first order at the force's kinks, the buckling load inside
    the third step and the first contact (1.1e-3 of the peak work at 20 steps)."""
    result = compress(_six_scales(), to=1.0, steps=20, cycle=True)
    assert result.cycle and result.end_shortening[-1] == 0.0
    assert result.work_quadrature == "adaptive"
    assert result.dissipated_per_cycle == 0.0 and result.released_per_cycle == 0.0
    assert result.jumps == ()
    peak = result.work.max()
    assert peak > 0.0
    assert abs(result.work[-1]) < 1e-9 * peak
    assert np.abs(result.energy_balance).max() < 1e-6 * peak
    assert abs(result.energy[-1] - result.energy[0]) < 1e-9 * peak
    # the trapezoid rule over the same states, the balance's value before
    trapezoid = cumulative_trapezoid(result.force, result.end_shortening, initial=0.0)
    assert np.abs(trapezoid - (result.energy - result.energy[0])).max() > 1e-4 * peak


def test_a_frictional_compression_cycle_closes_its_balance_step_by_step():
    """The same cycle with mu = 0.3: the work integrated step by step as the path goes
    (each step's sub-states from its start, the friction history held), and a step in
    which a contact touches cut short (the contact's slip counts from where its vertex
    stood at the step's start; over a whole step that was energy dissipated that no work
    paid for, 1.66e-5 N mm at 20 steps and 6.5e-6 at 40, the balance's residual at the
    onsets' steps). W = U - U_0 + D at every state, and the skin gives back what it did
    not dissipate."""
    result = compress(_six_scales(0.3), to=1.0, steps=20, cycle=True)
    # a frictional sub-state may fail to converge, its piece left to the trapezoid rule
    # and counted (one here)
    assert result.status == "converged" and result.work_quadrature.startswith("adaptive")
    peak = result.work.max()
    assert np.abs(result.energy_balance).max() < 1e-6 * peak
    assert result.dissipated_per_cycle >= 0.0
    assert result.work[-1] == pytest.approx(result.dissipated_per_cycle, abs=1e-6 * peak)


def test_a_compression_without_cycle_keeps_the_trapezoid_rule():
    """One way, the work is the trapezoid rule's over the states (a sweep's compressions
    pay for no sub-state): the same states, the balance within its first-order error."""
    result = compress(_six_scales(), to=1.0, steps=20)
    assert result.work_quadrature == "trapezoid" and not result.released_column.any()
    peak = result.work.max()
    assert np.abs(result.energy_balance).max() < 2e-3 * peak


def test_under_a_dead_load_the_work_is_the_loads_and_the_energy_the_skins():
    """Force control: the work done on the skin is the dead load's, F_L times the clamp's
    move (the load's ghost DOF is a level, not a move), and U is the energy the skin
    stores, the load's potential not in it, so the balance closes as under displacement
    control. Checked against the trapezoid of the reported force over the reported end
    shortening, which the study's own work sum does not read."""
    strip = scaledskin.design_from_dict({
        "membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}})
    loaded = compress(strip, to=1.5 * strip.membrane.euler_load, steps=30, control="force")
    independent = np.trapezoid(loaded.force, loaded.end_shortening)
    assert loaded.work[-1] == pytest.approx(independent, rel=1e-12)
    assert loaded.energy[-1] > 0.0 and abs(loaded.energy[0]) < 1e-12 * loaded.energy[-1]
    assert loaded.energy[-1] == pytest.approx(loaded.work[-1], rel=2e-3)
