"""The closed forms of the imbricated chain (``validation/imbricated.py``) against the
geometry they come from and their own limits (docs/imbricated.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scaledskin.validation.imbricated import ImbricatedChain

pytestmark = pytest.mark.unit

CHAIN = ImbricatedChain(pitch=2.0, plate=6.0, thickness=0.1, membrane_thickness=1.0,
                        ei=375.0, hinge=0.5)


def _gap_by_construction(chain, theta, kappa):
    """Two pivots a turn ``kappa p`` apart on the surface circle (radius ``1 / kappa -
    t_m / 2``, centre above), each plate at ``theta`` to its own tangent: the previous
    plate's tip's distance from the next plate's top face, built from the points."""
    radius = 1.0 / kappa - chain.membrane_thickness / 2
    centre = np.array([0.0, radius])
    psi = kappa * chain.pitch

    def pivot(turn):  # on the circle, the tangent turned by ``turn``
        return centre + radius * np.array([math.sin(turn), -math.cos(turn)])
    a, b = pivot(-psi), pivot(0.0)
    tip = a + chain.plate * np.array([math.cos(theta - psi), math.sin(theta - psi)])
    along, normal = np.array([math.cos(theta), math.sin(theta)]), np.array(
        [-math.sin(theta), math.cos(theta)])
    face = b + chain.thickness * normal
    assert np.dot(tip - face, along) > 0.0  # the tip lies over the plate
    return float(np.dot(tip - face, normal))


@pytest.mark.parametrize("theta, kappa", [(0.3, 0.05), (0.5, 0.1), (0.9, 0.14)])
def test_the_gap_is_the_tips_distance_from_the_next_plate(theta, kappa):
    assert CHAIN.gap(theta, kappa) == pytest.approx(_gap_by_construction(CHAIN, theta, kappa),
                                                    abs=1e-12)


def test_flat_the_gap_is_the_clearance_of_parallel_plates():
    theta = 0.3
    assert CHAIN.gap(theta, 1e-9) == pytest.approx(2.0 * math.sin(theta) - 0.1, abs=1e-6)


def test_engagement_for_small_turns_is_the_linearised_law():
    """psi_e = (p sin theta0 - t) / (l - (p / 2) cos theta0), to first order in psi."""
    chain = ImbricatedChain(2.0, 60.0, 0.01, 0.01, 1.0, 1.0)
    theta0 = math.radians(5.0)
    psi = (2.0 * math.sin(theta0) - 0.01) / (60.0 - math.cos(theta0))
    assert chain.engagement(theta0) * 2.0 == pytest.approx(psi, rel=1e-2)


def test_thin_plates_lock_where_the_tip_reaches_the_next_pivots_chord():
    chain = ImbricatedChain(2.0, 6.0, 1e-12, 1.0, 1.0, 1.0)
    kappa = chain.lock()
    assert 1.0 / kappa - 0.5 == pytest.approx(6.0 * math.cos(kappa), rel=1e-9)


def test_the_turn_closes_the_gap_and_stands_square_to_the_chord_at_the_lock():
    theta0 = math.radians(15.0)
    kappa = 0.5 * (CHAIN.engagement(theta0) + CHAIN.lock())
    assert CHAIN.gap(CHAIN.inclination(theta0, kappa), kappa) == pytest.approx(0, abs=1e-12)
    k_l = CHAIN.lock() * (1 - 1e-9)
    assert CHAIN.inclination(theta0, k_l) == pytest.approx(
        math.pi / 2 - k_l * 2.0 / 2, abs=1e-3)


def test_friction_locks_earlier_and_at_engagement_past_the_critical_coefficient():
    theta0 = math.radians(15.0)
    locks = [CHAIN.friction_lock(theta0, mu) for mu in (0.0, 0.1, 0.3)]
    assert locks[0] == CHAIN.lock() and locks[0] > locks[1] > locks[2]
    mu_c = CHAIN.critical_friction(theta0)
    assert CHAIN.friction_lock(theta0, mu_c) == CHAIN.engagement(theta0)
    # just below mu_c the friction lock follows engagement closely
    assert CHAIN.friction_lock(theta0, 0.999 * mu_c) == pytest.approx(
        CHAIN.engagement(theta0), rel=1e-2)
