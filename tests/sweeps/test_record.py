"""One design computed (:func:`scaledskin.sweeps.record.compute`): its row carries the same
verdicts as the study run directly, its curves round-trip, and a failure is a row."""

import numpy as np
import pytest

import scaledskin
from scaledskin.studies.landscape import PROBE_SETTINGS
from scaledskin.sweeps.record import Task, compute, pack_curves, unpack_curves
from scaledskin.sweeps.spec import sweep_from_dict

pytestmark = pytest.mark.unit

BASE = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "both", "count": 3, "thickness": 2.0, "gap": 2.5,
                    "contact_modulus": 3000.0}],
        "mesh": {"elements_per_segment": 2}}


def _task(vary, study, base=BASE):
    spec = sweep_from_dict({"base": base, "vary": vary, "study": study})
    point = spec.points()[0]
    return point, Task(point.id, point.params,
                       point.design.model_dump_json() if point.design else None,
                       spec.study.to_dict(), point.error)


def test_a_landscape_row_is_the_landscape_study_itself():
    point, task = _task({"t_star": [0.04], "d_star": [0.05]},
                        {"kind": "landscape", "steps": 16})
    record = compute(task)
    direct = scaledskin.landscape(point.design, 0.1, steps=16, settings=PROBE_SETTINGS)
    row = record.row
    assert row["id"] == point.id and row["params"] == {"t_star": 0.04, "d_star": 0.05}
    assert row["status"] == str(direct.status)
    assert row["ii_verdict"] == direct.mode_ii_verdict
    assert [m["delta_T_star"] for m in row["modes"]] == [m.delta_T_star for m in direct.modes]
    assert row["coverage"] == pytest.approx(1 - 4 * 0.05)  # N_s L + (N_s + 1) d = L_m
    assert row["version"] == scaledskin.__version__ and row["wall_seconds"] > 0
    curves = unpack_curves(record.curves)
    np.testing.assert_array_equal(curves["U_star"], direct.U_star)
    assert curves["mode_states"].shape == (len(direct.modes), direct.model.n_dof)


def test_a_compression_row_has_the_critical_force_and_onsets():
    point, task = _task({"d_star": [0.01]}, {"kind": "compress", "to_star": 0.08, "steps": 40})
    record = compute(task)
    direct = scaledskin.compress(point.design, to=0.08 * 50.0, steps=40)
    m = point.design.membrane
    assert record.row["F_cr_star"] == pytest.approx(
        direct.critical_force * m.length**2 / m.bending_stiffness)
    assert record.row["first_contact_star"] == pytest.approx(direct.first_contact_delta_L / 50.0)
    curves = unpack_curves(record.curves)
    np.testing.assert_array_equal(curves["force_star"], direct.force_star)


def test_a_bending_row_has_the_lock_and_the_free_skin_stiffness():
    slanted = {**BASE, "scales": [{**BASE["scales"][0], "shape": "parallelogram",
                                   "slant": 0.0}]}
    point, task = _task({"slant": [20.0]}, {"kind": "bend", "kappa_star": 4.5, "steps": 45},
                        slanted)
    assert point.design.scales[0].slant == 20.0
    record = compute(task)
    direct = scaledskin.bend(point.design, to=4.5 / 50.0, steps=45)
    m = point.design.membrane
    assert record.row["kind"] == "bend" and record.row["status"] == str(direct.status)
    assert record.row["lock_kappa_star"] == pytest.approx(direct.locking_curvature * 50.0)
    assert record.row["stiffness_star"] == pytest.approx(
        direct.initial_stiffness / m.bending_stiffness)
    curves = unpack_curves(record.curves)
    np.testing.assert_array_equal(curves["M_star"], direct.moment_star)


def test_an_invalid_point_is_a_row_with_its_reason():
    _, task = _task({"count": [40], "d_star": [0.05]}, {"kind": "landscape"})
    record = compute(task)
    assert record.row["status"] == "invalid" and "count = 40" in record.row["message"]
    assert record.curves == b""


def test_a_study_that_raises_is_a_row_not_a_crash(monkeypatch):
    import scaledskin.sweeps.record as rec

    def boom(*args, **kwargs):
        raise ZeroDivisionError("a bug met by one design")

    monkeypatch.setattr(rec, "landscape", boom)
    _, task = _task({"count": [3]}, {"kind": "landscape", "steps": 16})
    row = compute(task).row
    assert row["status"] == "error"
    assert "ZeroDivisionError: a bug met by one design" in row["message"]


def test_curves_round_trip_without_pickles():
    arrays = {"a": np.arange(5.0), "b": np.zeros((2, 3)), "c": np.array([1, 2], dtype=int)}
    back = unpack_curves(pack_curves(arrays))
    assert set(back) == set(arrays)
    for key, value in arrays.items():
        np.testing.assert_array_equal(back[key], value)
    assert unpack_curves(b"") == {}


def test_a_periodic_bending_row_is_the_cells_in_units_of_the_strip():
    """[study] periodic = true: the chain's periodic cell, its lock and final curvature in
    the study's kappa_star units (times L_m, not the cell's pitch)."""
    chain = {
        "membrane": {"length": 14.0, "thickness": 1.0, "width": 10.0, "modulus": 450.0},
        "scales": [{"face": "top", "positions": [2.75 + 2.0 * i for i in range(5)],
                    "length": 0.5, "thickness": 0.1, "contact_modulus": 3000.0,
                    "shape": "imbricated", "inclination": 15.0, "plate_length": 6.0}],
        "bond": {"kind": "hinge", "hinge_stiffness": 0.5},
        "mesh": {"elements_per_segment": 2},
        "limits": {"membrane_strain": float("inf"), "bond_stress_star": float("inf")}}
    point, task = _task({"scales.friction": [0.2]},
                        {"kind": "bend", "kappa_star": 2.0, "steps": 60, "periodic": True},
                        chain)
    record = compute(task)
    direct = scaledskin.bend(point.design, to=2.0 / 14.0, steps=60, periodic=True)
    assert record.row["status"] == str(direct.status)
    assert record.row["lock_kappa_star"] == pytest.approx(direct.locking_curvature * 14.0)
    assert record.row["final_kappa_star"] == pytest.approx(2.0)
