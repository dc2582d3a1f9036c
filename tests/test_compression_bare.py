"""Validation of the bare-strip compression: Euler load, stable branch, energy balance."""

import numpy as np
import pytest

import scaledskin
from scaledskin.studies.compression import critical_force

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def bare_run():
    design = scaledskin.design_from_dict({"membrane": {
        "length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}})
    return scaledskin.compress(design, to=0.2 * 50.0, steps=100)


def test_critical_force_is_the_clamped_euler_load(bare_run):
    euler = 4 * np.pi**2 * 4.5 * (10 * 1.4**3 / 12) / 50.0**2
    assert euler == pytest.approx(0.162, abs=5e-4)
    assert bare_run.critical_force == pytest.approx(euler, rel=0.01)


def test_the_whole_compression_converges_without_a_failed_step(bare_run):
    assert bare_run.status == "converged"
    assert bare_run.cuts == 0
    assert len(bare_run.end_shortening) == 101
    assert bare_run.end_shortening[-1] == pytest.approx(10.0)
    assert np.all(bare_run.stable)


def test_it_follows_the_buckled_branch_on_the_imperfection_side(bare_run):
    euler = bare_run.design.membrane.euler_load
    assert bare_run.force.max() < 1.2 * euler  # the straight path would reach ~10 F_cr
    assert np.all(bare_run.mid_deflection[1:] > 0)  # kappa* > 0 bows toward +y
    assert len(bare_run.bifurcations) == 1


def test_plain_newton_without_the_stability_check_stays_straight():
    """The failure the check prevents: with the paper's tiny imperfection and equal steps a
    plain Newton converges onto the unstable straight path."""
    design = scaledskin.design_from_dict({"membrane": {
        "length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}})
    plain = scaledskin.compress(design, to=2.0, steps=20,
                                settings=scaledskin.SolverSettings(stability_check=False))
    assert plain.force.max() > 5 * design.membrane.euler_load
    assert not np.all(plain.stable)  # the straight states it converged to are unstable


def test_work_of_the_end_force_equals_the_stored_energy(bare_run):
    work = np.trapezoid(bare_run.force, bare_run.end_shortening)
    assert work == pytest.approx(bare_run.energy[-1], rel=1e-3)


def test_same_design_gives_identical_results():
    design = scaledskin.design_from_dict({"membrane": {
        "length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}})
    first = scaledskin.compress(design, to=3.0, steps=30)
    second = scaledskin.compress(design, to=3.0, steps=30)
    np.testing.assert_array_equal(first.force, second.force)
    np.testing.assert_array_equal(first.energy, second.energy)


def test_mirrored_imperfection_gives_the_mirrored_branch():
    base = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}}
    up = scaledskin.compress(scaledskin.design_from_dict(
        {**base, "imperfection": {"curvature_star": 1e-4}}), to=3.0, steps=30)
    down = scaledskin.compress(scaledskin.design_from_dict(
        {**base, "imperfection": {"curvature_star": -1e-4}}), to=3.0, steps=30)
    np.testing.assert_allclose(down.mid_deflection, -up.mid_deflection, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(down.force, up.force, rtol=1e-6)


@pytest.mark.unit
def test_knee_detection_on_a_synthetic_bilinear_curve():
    d = np.linspace(0, 1, 21)
    f = np.minimum(2.0 * d, 0.5 + 0.1 * (d - 0.25))
    assert critical_force(d, f) == pytest.approx(0.5, rel=1e-9)
    assert critical_force(d, 2.0 * d) is None


@pytest.mark.parametrize("steps", [1, 2, 3, 5, 100])
def test_the_strip_ends_on_its_imperfections_side_at_any_step_count(paper_strip, steps):
    # kappa* = +1e-4 bows the stress-free strip toward +y: mode I must bow the same way
    # however coarse the steps (a single 10 mm step crosses the bifurcation inside it)
    result = scaledskin.compress(paper_strip, to=10.0, steps=steps)
    assert result.status == "converged"
    assert result.mid_deflection[-1] > 10.0  # mm; the mode I bow at 10 mm is 13.2 mm
