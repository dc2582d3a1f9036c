"""The paper's plain model (every limit off) traced through folds of the probe path by arc
length: a design whose landscape loops (issue 17), its folds, and its modes."""

import numpy as np
import pytest

import scaledskin

PAPER_STRIP = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}
NO_LIMITS = {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}


def _both_faces(count, d_star, t_star):
    return scaledskin.design_from_dict({
        "membrane": dict(PAPER_STRIP),
        "scales": [{"face": "both", "count": count, "thickness": t_star * 50.0,
                    "gap": d_star * 50.0, "contact_modulus": 3000.0}],
        "imperfection": {"curvature_star": 1e-4}, "limits": dict(NO_LIMITS)})


@pytest.fixture(scope="module")
def looped():
    # N_s = 2, t* = 0.04, d* = 0.06: the plain follower stopped in the solver here; the
    # audit's arc-length prototype found the probe path turning back from delta_T* -0.042
    # to +0.051 (issue 17), a loop holding more than one mode II
    return scaledskin.landscape(_both_faces(2, 0.06, 0.04), 0.1, 120)


def test_the_loop_is_traced_to_the_mirrored_mode_i(looped):
    assert looped.status == "converged" and looped.reached_mirror
    # the path is a parametric curve that turns back in delta_T*
    steps = np.diff(looped.delta_T_star)
    assert (steps > 0).any() and (steps < 0).any()
    assert len(looped.folds) >= 2


def test_the_folds_lie_where_the_audit_found_them(looped):
    # the first two folds of the across sweep near -0.042 and +0.051 (the audit's
    # prototype, issue 17: an independent arc-length run), to 0.005 L_m (its probe steps)
    turning = [f["delta_T_star"] for f in looped.folds]
    assert min(abs(t + 0.042) for t in turning) < 0.005
    assert min(abs(t - 0.051) for t in turning) < 0.005
    # at a fold the probe force is extreme along the path: no state beyond it in t
    for fold in looped.folds:
        assert np.isfinite(fold["F_T_star"]) and np.isfinite(fold["U_star"])


def test_the_loop_keeps_more_than_one_mode_ii(looped):
    two = [m for m in looped.modes if m.kind == "II"]
    assert len(two) >= 2
    # mirror symmetry of the design: the outer mode I equal and opposite
    ones = sorted((m for m in looped.modes if m.kind == "I" and m.stable),
                  key=lambda m: m.delta_T_star)
    assert ones[0].delta_T_star == pytest.approx(-ones[-1].delta_T_star, abs=1e-3)


def test_the_folds_are_saved_and_read_back(looped, tmp_path):
    scaledskin.save(looped, tmp_path / "loop")
    back = scaledskin.load_result(tmp_path / "loop")
    assert back.folds == looped.folds
    np.testing.assert_array_equal(back.delta_T_star, looped.delta_T_star)


def test_force_control_finds_the_displacement_controlled_path(tmp_path):
    # a dead load of 1.5 Euler loads on the moving clamp: the end shortening it reaches,
    # compressed to under displacement control, gives the same force back (one equilibrium
    # path, two parametrisations), to the solver's tolerance
    strip = scaledskin.design_from_dict({"membrane": dict(PAPER_STRIP)})
    euler = strip.membrane.euler_load
    loaded = scaledskin.compress(strip, to=1.5 * euler, steps=30, control="force")
    assert loaded.status == "converged" and loaded.control == "force"
    np.testing.assert_allclose(loaded.force, np.linspace(0, 1.5 * euler, 31))
    assert np.all(np.diff(loaded.end_shortening) > 0)  # the clamp moves in with the load
    back = scaledskin.compress(strip, to=float(loaded.end_shortening[-1]), steps=60)
    assert back.force[-1] == pytest.approx(1.5 * euler, rel=1e-6)
    scaledskin.save(loaded, tmp_path / "force")
    again = scaledskin.load_result(tmp_path / "force")
    assert again.control == "force"
    np.testing.assert_array_equal(again.end_shortening, loaded.end_shortening)


def test_a_force_control_argument_out_of_range_is_refused():
    strip = scaledskin.design_from_dict({"membrane": dict(PAPER_STRIP)})
    with pytest.raises(scaledskin.StudyArgumentError, match="final load"):
        scaledskin.compress(strip, to=-1.0, control="force")
    with pytest.raises(scaledskin.StudyArgumentError, match="control"):
        scaledskin.compress(strip, to=1.0, control="torque")
