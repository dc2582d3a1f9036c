"""Answers that must not mislead (issue 11): a landscape's verdicts do not depend on the
probe's steps; a path that stalls against closed gaps ends with a clear status, no critical
force and a warning of the strain; a mode says when its two stability checks disagree."""

import numpy as np
import pytest

import scaledskin
from scaledskin import Status
from scaledskin.studies.landscape import Mode

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def strip_landscapes():
    strip = scaledskin.load_design(ROOT / "examples" / "paper_strip.toml")
    return {steps: scaledskin.landscape(strip, steps=steps) for steps in (8, 16, 24, 40, 60, 120)}


def test_the_bare_strips_verdicts_do_not_depend_on_the_probe_steps(strip_landscapes):
    # the exact elastica: mode I on either side is stable, the antisymmetric mode II between
    # them unstable (the paper's figure 5); 16 and 24 steps once called the left I unstable
    for steps, result in strip_landscapes.items():
        assert [(m.kind, m.stable) for m in result.modes] == [
            ("I", True), ("II", False), ("I", True)], steps
        assert all(m.checks_agree and m.refined for m in result.modes), steps


def test_the_bare_strips_modes_sit_at_the_same_places_at_any_probe_steps(strip_landscapes):
    positions = np.array([[m.delta_T_star for m in r.modes] for r in strip_landscapes.values()])
    energies = np.array([[m.U_star for m in r.modes] for r in strip_landscapes.values()])
    # refined equilibria: the spread is the refinement's tolerance, not the probe's step
    assert np.ptp(positions, axis=0).max() < 1e-6
    assert np.ptp(energies, axis=0).max() < 1e-6


def test_a_mode_whose_checks_disagree_says_so():
    agree = Mode("I", 0.2, 1.0, stable=True, stable_from_slope=True, lowest_eigenvalue=1.0)
    split = Mode("I", 0.2, 1.0, stable=True, stable_from_slope=False, lowest_eigenvalue=1.0)
    assert agree.verdict == "stable" and agree.checks_agree
    assert split.verdict == "stable (the slope of F_T says unstable)"
    assert not split.to_dict()["checks_agree"]
    assert Mode.from_dict(split.to_dict()) == split


def _ten_close_scales(limits=None):
    # ten scales on the bottom face with 0.1 mm gaps (issue 11): the gaps close at once and
    # the 1.1 mm of free membrane is squeezed; before issue 17 the path stalled at 1.09 mm
    # ("diverged", 87 rows piled up at one delta_L, F_cr read -5.8)
    data = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
            "scales": [{"face": "bottom", "count": 10, "thickness": 2.5, "gap": 0.1,
                        "contact_modulus": 3000.0}]}
    if limits:
        data["limits"] = limits
    return scaledskin.design_from_dict(data)


@pytest.fixture(scope="module")
def locked():
    return scaledskin.compress(_ten_close_scales(), to=3.0, steps=6)


def test_a_locked_compression_ends_jammed_at_the_strain_limit(locked):
    # the eleven 0.1 mm gaps can shorten by 1.1 mm at most: the free membrane carries the
    # load, and its strain passes the default limit (0.2) long before
    assert locked.status is Status.JAMMED
    assert locked.message.startswith("locked at delta_L* = ")
    assert "membrane strain" in locked.message
    assert locked.jam["limit"] == "membrane_strain"
    assert locked.membrane_strain[-1] > 0.2 >= locked.membrane_strain[-2]
    assert locked.end_shortening[-1] < 1.1  # before every gap could have closed
    assert "membrane strain passes limits.membrane_strain = 0.2" in locked.warnings[0]


def test_without_limits_the_validity_guard_ends_it():
    # the paper's plain model (every limit off) squeezes a gap element's chord toward zero:
    # the guard that no setting switches off (a chord below CRUSHED_CHORD of its length)
    # ends the study jammed, naming the crushed element, where it used to stall in Newton
    from scaledskin.studies.observables import CRUSHED_CHORD

    off = {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}
    result = scaledskin.compress(_ten_close_scales(off), to=3.0, steps=6)
    assert result.status is Status.JAMMED
    assert result.jam["limit"] == "crushed_chord"
    assert result.jam["value"] < CRUSHED_CHORD
    assert "crushed" in result.message
    ratios = [result.model.beams.min_chord_ratio(q) for q in result.states]
    assert ratios[-1] < CRUSHED_CHORD <= min(ratios[:-1])
    # the end shortening it got to is bounded by the free membrane's length (1.1 mm)
    assert result.end_shortening[-1] < 1.1


def test_a_compression_within_the_limits_has_no_warning():
    strip = scaledskin.load_design(ROOT / "examples" / "paper_strip.toml")
    result = scaledskin.compress(strip, to=2.0, steps=20)
    assert result.warnings == ()
    # the bare strip's axial strain stays near its pre-buckling F_cr / E A = 0.16 / 63
    assert result.membrane_strain.max() < 0.01


def test_contact_onsets_are_not_bifurcations():
    # mode Ii of the paper's experiment: contacts begin at 0.55, 0.9 and 1.8 mm (pairs of
    # gaps closing); the one loss of stability is the buckling itself, just past F_cr
    # (0.15 mm at 0.05 mm steps: the straight path's delta_L at F_cr = 1.89 N is
    # F_cr L / EA ~ 1.89 x 3.5 / 63 = 0.105 mm over the gaps)
    from scaledskin.paper.designs import paper_experiment

    result = scaledskin.compress(paper_experiment(curvature_star=-1e-4), to=6.0, steps=120)
    onsets = result.end_shortening[1:][np.diff(result.n_contacts) > 0]
    assert len(onsets) >= 3
    assert result.bifurcations == pytest.approx((0.15,))
