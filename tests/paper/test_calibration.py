"""The one calibrated bond (:mod:`scaledskin.paper.calibration`): its layer modulus gives
the paper's measured F_cr ratio (P2: about 3), which the rigid bond misses by a factor 4."""

import pytest

from scaledskin.paper.calibration import P2_TARGET, calibrated_bond, critical_force_ratio

pytestmark = pytest.mark.validation


@pytest.mark.slow  # a dozen bonded compressions on the Python Newton (jaw contacts): 37 s
def test_the_calibrated_bond_gives_the_papers_critical_force_ratio():
    bond = calibrated_bond()
    assert set(bond) == {"modulus"} and 0.05 < bond["modulus"] < 45.0
    # the target is the paper's measurement (figure 4), not the code's output
    assert critical_force_ratio(bond) == pytest.approx(P2_TARGET, abs=2e-3)
    # the paper's rigid bond: a ratio near 12 (docs/validation.md: 11.65 by an independent
    # eigenvalue analysis of the rigid-link chain)
    assert critical_force_ratio(None) == pytest.approx(11.65, rel=0.01)
    # a stiffer layer stiffens the strip: the ratio grows with the modulus
    assert critical_force_ratio({"modulus": 2 * bond["modulus"]}) > P2_TARGET


def test_a_target_outside_the_bond_range_is_an_error():
    with pytest.raises(ValueError):
        calibrated_bond(target=50.0)
