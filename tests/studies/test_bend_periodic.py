"""Pure bending of a periodic cell (``bend(..., periodic=True)``) against closed forms.

Expected values and where they come from:

- Rectangular scales on rigid bonds, pitch ``p``, gap ``d``: before contact the cell's bare
  membrane ``d`` carries the whole turn per pitch ``kappa p``, so ``U = E I (kappa p /
  d)^2 d / 2`` per pitch and ``M = (dU/dkappa) / p = E I kappa p / d``; the gap's top
  corners, ``H = t + t_m / 2`` from the centre line, meet when it has turned ``d / H``:
  the lock at ``kappa = d / (H p)`` (the strip's ``n d / (H L_m)`` with ``L_m / n = p``).
- Imbricated plates on hinges: the endless chain's engagement, turns, moment (energy law),
  normal force and locks of ``docs/imbricated.md`` (eqs. 1-9), computed by
  :class:`scaledskin.validation.imbricated.ImbricatedChain`, a reference that imports
  nothing from the model.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import scaledskin
from scaledskin.design import DesignError
from scaledskin.solve.status import StudyArgumentError
from scaledskin.studies.bend import bend
from scaledskin.validation.imbricated import ImbricatedChain

pytestmark = pytest.mark.unit

PITCH, PLATE = 2.0, 6.0
REF = ImbricatedChain(PITCH, PLATE, 0.1, 1.0, 450.0 * 10.0 / 12.0, 0.5)


def chain(inclination=15.0, mu=0.0, count=5):
    """Imbricated plates, ``l = 3 p``, soft hinges (``K p / (E I) = 0.027``)."""
    length = count * PITCH + 4.0
    first = (length - (count - 1) * PITCH - 0.5) / 2.0
    return scaledskin.design_from_dict({
        "membrane": {"length": length, "thickness": 1.0, "width": 10.0, "modulus": 450.0},
        "scales": [{"face": "top", "positions": [first + PITCH * i for i in range(count)],
                    "length": 0.5, "thickness": 0.1, "contact_modulus": 3000.0,
                    "shape": "imbricated", "inclination": inclination,
                    "plate_length": PLATE, "friction": mu}],
        "bond": {"kind": "hinge", "hinge_stiffness": 0.5},
        "mesh": {"elements_per_segment": 2},
        "limits": {"membrane_strain": math.inf, "bond_stress_star": math.inf}})


def _at(result, kappa):
    return int(np.argmin(np.abs(result.curvature - kappa)))


def _normal_force(result):
    return np.array([sum(c.record.force for c in contacts) for contacts in result.contacts])


def test_rectangular_scales_bend_the_gap_alone_and_lock_where_it_closes():
    t, tm, d, length = 2.5, 1.4, 0.5, 50.0  # the paper's experiment: 6 scales, 7 gaps
    design = scaledskin.design_from_dict({
        "membrane": {"length": length, "thickness": tm, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "top", "count": 6, "thickness": t, "gap": d,
                    "contact_modulus": 3000.0}],
        "limits": {"membrane_strain": math.inf, "bond_stress_star": math.inf}})
    pitch = (length - d) / 6
    lock = d / ((t + tm / 2) * pitch)
    result = bend(design, to=1.3 * lock, steps=60, periodic=True)
    assert result.periodic and result.pitch == pytest.approx(pitch)
    # the turns are the cell's: kappa p in all, half at each end
    np.testing.assert_allclose(result.curvature_star, result.curvature * pitch)
    np.testing.assert_allclose(result.end_rotation, 0.5 * result.curvature * pitch)
    before = result.curvature < 0.95 * lock
    ei = design.membrane.bending_stiffness
    np.testing.assert_allclose(result.moment[before], ei * result.curvature[before] * pitch / d,
                               rtol=1e-6, atol=1e-12)
    assert result.locking_curvature == pytest.approx(lock, rel=0.02)


@pytest.mark.parametrize("degrees", [10.0, 20.0])
def test_imbricated_plates_engage_turn_and_lock_as_the_endless_chain(degrees):
    theta0 = math.radians(degrees)
    k_e, k_l = REF.engagement(theta0), REF.lock()
    result = bend(chain(degrees), to=1.02 * k_l, steps=100, periodic=True)
    assert result.status == "converged"
    # engagement: the first contact lies in the step that passes the closed form's
    onset = np.flatnonzero(result.n_scale_contacts > 0)[0]
    assert result.curvature[onset - 1] < k_e <= result.curvature[onset]
    for frac in (0.25, 0.75):
        i = _at(result, k_e + frac * (k_l - k_e))
        kappa = result.curvature[i]
        turn = REF.inclination(theta0, kappa) - theta0
        assert result.relative_rotation[i, 0] == pytest.approx(turn, rel=0.02)
        assert result.moment[i] == pytest.approx(REF.moment(theta0, kappa), rel=0.05)
    # the lock: the stiffness at 10 E I, against the law's by that criterion, and eq. 3
    assert result.locking_curvature == pytest.approx(REF.stiffened(theta0), rel=0.02)
    assert result.locking_curvature == pytest.approx(k_l, rel=0.02)


def test_friction_pushes_harder_and_locks_earlier_as_the_law_says():
    """mu = 0.3 at 15 degrees (mu_c = 3.2): the tip's normal force follows eq. 7's N up to
    nine tenths of the way to the friction lock, and the stiffness reaches 10 E I where
    the law's does."""
    theta0, mu = math.radians(15.0), 0.3
    k_e, k_f = REF.engagement(theta0), REF.friction_lock(theta0, mu)
    assert k_f < 0.97 * REF.lock()  # friction brings the lock forward by 4 %
    result = bend(chain(mu=mu), to=0.99 * k_f, steps=60, periodic=True)
    normal = _normal_force(result)
    for frac in (0.5, 0.9):
        i = _at(result, k_e + frac * (k_f - k_e))
        kappa = result.curvature[i]
        theta = REF.inclination(theta0, kappa)
        g_theta, s_theta = REF.arms(theta, kappa)
        law = REF.hinge * (theta - theta0) / (g_theta - mu * s_theta)
        assert normal[i] == pytest.approx(law, rel=0.02)
    assert result.locking_curvature == pytest.approx(REF.stiffened(theta0, mu), rel=0.02)
    assert result.dissipated[-1] > 0.0


def test_above_the_critical_coefficient_the_chain_locks_as_the_plates_touch():
    """30 degrees, mu_c = 1.44: with mu = 2 the tip sticks where it lands (eq. 8)."""
    theta0 = math.radians(30.0)
    assert REF.critical_friction(theta0) < 2.0
    k_e = REF.engagement(theta0)
    result = bend(chain(30.0, mu=2.0), to=1.1 * k_e, steps=40, periodic=True)
    assert result.status == "converged"
    assert result.locking_curvature == pytest.approx(k_e, rel=0.005)


def test_a_design_that_is_no_chain_or_a_turn_too_large_is_refused():
    uneven = chain().to_dict()
    uneven["scales"][0]["positions"][2] += 0.3
    with pytest.raises(DesignError, match="evenly spaced"):
        bend(scaledskin.design_from_dict(uneven), to=0.05, steps=5, periodic=True)
    with pytest.raises(StudyArgumentError, match="quarter turn per pitch"):
        bend(chain(), to=1.0, steps=5, periodic=True)
