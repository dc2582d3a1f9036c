"""Sweep files (:mod:`scaledskin.sweeps.spec`): the grid they describe, and a clear error for
every file that cannot run, before anything runs."""

import pytest

from scaledskin.paper.designs import normalised
from scaledskin.sweeps.spec import StudySpec, SweepError, design_id, load_sweep, sweep_from_dict
from sweep_files import GRID, write_sweep

pytestmark = pytest.mark.unit

BASE = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "both", "count": 3, "thickness": 2.0, "gap": 2.5,
                    "contact_modulus": 3000.0}]}
STUDY = {"kind": "landscape"}


def _spec(vary, study=STUDY, base=BASE):
    return sweep_from_dict({"base": base, "vary": vary, "study": study})


def test_the_grid_is_the_product_in_file_order(tmp_path):
    spec = load_sweep(write_sweep(tmp_path, GRID))
    points = spec.points()
    assert len(spec) == len(points) == 12
    assert spec.parameters == ("t_star", "d_star", "count")
    # the last axis varies fastest
    assert [p.params["count"] for p in points[:4]] == [3, 20, 3, 20]
    assert [p.params["d_star"] for p in points[:6:2]] == pytest.approx([0.03, 0.04, 0.05])
    assert spec.name == "family"


def test_normalised_parameters_scale_by_the_membrane_length():
    # t* = t / L_m and d* = d / L_m, as the paper's normalised studies (paper.designs)
    spec = _spec({"t_star": [0.04], "d_star": [0.05], "count": [3]})
    (point,) = spec.points()
    paper = normalised(3, 0.04, gap_star=0.05, face="both")
    assert point.design.scales[0].thickness == pytest.approx(paper.scales[0].thickness)
    assert point.design.scales[0].gap == pytest.approx(paper.scales[0].gap)
    # the same physics has the same id, whatever the name
    assert point.id == design_id(paper, StudySpec(kind="landscape").resolved())


def test_ranges_linear_log_and_whole_numbers():
    spec = _spec({"d_star": {"from": 0.01, "to": 0.1, "num": 3, "log": True},
                  "count": {"from": 2, "to": 4}})
    values = [(p.params["d_star"], p.params["count"]) for p in spec.points()]
    # geometric: the middle value is the geometric mean of the ends
    assert sorted({v[0] for v in values}) == pytest.approx([0.01, (0.01 * 0.1) ** 0.5, 0.1])
    assert sorted({v[1] for v in values}) == [2, 3, 4]


def test_zip_varies_parameters_together():
    spec = _spec({"count": [3, 4], "zip": {"thickness": [1.0, 2.0, 3.0],
                                           "contact_modulus": [10.0, 20.0, 30.0]}})
    points = spec.points()
    assert len(points) == 6
    pairs = {(p.params["thickness"], p.params["contact_modulus"]) for p in points}
    assert pairs == {(1.0, 10.0), (2.0, 20.0), (3.0, 30.0)}


def test_dotted_design_keys_are_parameters():
    spec = _spec({"membrane.thickness": [1.0, 1.4], "imperfection.curvature_star": [-1e-3]})
    assert [p.design.membrane.thickness for p in spec.points()] == [1.0, 1.4]
    assert spec.points()[0].design.imperfection.curvature_star == -1e-3


def test_a_grid_point_that_cannot_be_built_is_recorded_not_raised():
    spec = _spec({"count": [3, 40], "d_star": [0.05]})
    good, bad = spec.points()
    assert good.error is None and good.design is not None
    assert bad.design is None and "count = 40" in bad.error
    assert bad.id.startswith("invalid-")


def test_the_study_defaults_are_written_out_and_hashed():
    a = _spec({"count": [3]}, study={"kind": "landscape"}).points()[0]
    b = _spec({"count": [3]}, study={"kind": "landscape", "steps": 120,
                                     "end_shortening_star": 0.1}).points()[0]
    c = _spec({"count": [3]}, study={"kind": "landscape", "steps": 60}).points()[0]
    assert a.id == b.id != c.id


@pytest.mark.parametrize("vary, study, words", [
    ({"t_starr": [0.1]}, STUDY, "unknown parameter `t_starr`"),
    ({"t_star": []}, STUDY, "empty list"),
    ({"count": {"from": 5, "to": 3}}, STUDY, "empty"),
    ({"d_star": {"from": 0.1, "to": 0.2}}, STUDY, "give `num`"),
    ({"d_star": {"from": -1, "to": 0.2, "num": 3, "log": True}}, STUDY, "positive"),
    ({"d_star": {"from": 0.1, "to": 0.2, "num": 0}}, STUDY, "num"),
    ({"d_star": {"start": 0.1, "to": 0.2, "num": 3}}, STUDY, "from"),
    ({"zip": {"count": [3, 4], "gap": [1.0]}}, STUDY, "differ in length"),
    ({"count": [3], "zip": {"count": [4]}}, STUDY, "varied twice"),
    ({"count": [3]}, {"kind": "probe"}, "kind"),
    ({"count": [3]}, {"kind": "compress"}, "to_star"),
    ({"count": [3]}, {"kind": "landscape", "to_star": 0.1}, "to_star"),
    ({"count": [3]}, {"kind": "landscape", "stepz": 3}, "stepz"),
    ({"count": [3]}, {"kind": "bend"}, "needs a non-zero `kappa_star`"),
    ({"count": [3]}, {"kind": "bend", "kappa_star": 1.0, "to_star": 0.1}, "`kappa_star` and"),
    ({"count": [3]}, {"kind": "landscape", "periodic": True}, "`periodic` belongs"),
    ({"count": [3]}, {"kind": "compress", "to_star": 0.1, "kappa_star": 1.0},
     "belongs to kind = \"bend\""),
    ({}, STUDY, "at least one parameter"),
])
def test_bad_sweeps_are_clear_errors(vary, study, words):
    with pytest.raises(SweepError) as info:
        _spec(vary, study)
    assert words in str(info.value)


def test_a_base_without_scales_cannot_vary_them():
    with pytest.raises(SweepError, match="no scales"):
        _spec({"t_star": [0.04]}, base={"membrane": BASE["membrane"]})


def test_an_invalid_base_is_an_error_before_anything_runs():
    base = {"membrane": dict(BASE["membrane"], thickness=-1.0)}
    with pytest.raises(SweepError, match="membrane.thickness"):
        _spec({"curvature_star": [1e-3]}, base=base)


def test_unknown_top_level_keys_and_missing_tables(tmp_path):
    with pytest.raises(SweepError, match="unknown key"):
        sweep_from_dict({"base": BASE, "vary": {"count": [3]}, "study": STUDY, "extra": 1})
    with pytest.raises(SweepError, match=r"\[study\] is missing"):
        sweep_from_dict({"base": BASE, "vary": {"count": [3]}})
    bad = tmp_path / "bad.toml"
    bad.write_text("[vary\n", encoding="utf-8")
    with pytest.raises(SweepError, match="not valid TOML"):
        load_sweep(bad)
    with pytest.raises(SweepError, match="cannot read"):
        load_sweep(tmp_path / "missing.toml")


def test_base_from_a_design_file_relative_to_the_sweep(tmp_path):
    (tmp_path / "d.toml").write_text(
        'membrane = { length = 50.0, thickness = 1.4, width = 10.0, modulus = 4.5 }\n'
        'scales = [{ face = "top", count = 4, thickness = 2.0, gap = 1.0, '
        'contact_modulus = 3000.0 }]\n', encoding="utf-8")
    path = tmp_path / "s.toml"
    path.write_text('base = "d.toml"\n[vary]\ngap = [1.0, 2.0]\n[study]\nkind = "compress"\n'
                    'to_star = 0.05\n', encoding="utf-8")
    spec = load_sweep(path)
    assert [p.design.scales[0].gap for p in spec.points()] == [1.0, 2.0]
    assert spec.points()[0].design.scales[0].face == "top"


def test_dotted_keys_in_a_toml_file(tmp_path):
    # TOML reads `mesh.elements_per_segment = [...]` as a nested table
    path = write_sweep(tmp_path, "mesh.elements_per_segment = [2, 4]\n"
                                 "membrane.thickness = { from = 1.0, to = 1.4, num = 2 }\n")
    spec = load_sweep(path)
    assert set(spec.parameters) == {"mesh.elements_per_segment", "membrane.thickness"}
    assert {p.design.mesh.elements_per_segment for p in spec.points()} == {2, 4}


def test_normalised_parameters_follow_a_varied_membrane_length():
    for order in (("t_star", "membrane.length"), ("membrane.length", "t_star")):
        values = {"t_star": [0.04], "membrane.length": [100.0]}
        (point,) = _spec({k: values[k] for k in order}).points()
        assert point.design.scales[0].thickness == pytest.approx(4.0)  # 0.04 * 100


def test_two_names_for_one_field_cannot_vary_together():
    with pytest.raises(SweepError, match="`t_star` and `thickness` both set"):
        _spec({"t_star": [0.04], "thickness": [3.0]})
    with pytest.raises(SweepError, match="both set `scales.gap`"):
        _spec({"d_star": [0.04], "scales.gap": [1.0]})


def test_whole_numbers_may_be_written_as_floats_and_types_are_checked():
    (point,) = _spec({"count": [3.0]}).points()
    assert point.params["count"] == 3 and isinstance(point.params["count"], int)
    for vary, words in (({"t_star": ["abc"]}, "give a number"),
                        ({"t_star": [0.04, True]}, "give a number"),
                        ({"count": [2.5]}, "whole number"),
                        ({"count": {"from": 2, "to": 4, "num": 4}}, "whole number"),
                        ({"face": ["sideways"]}, "top, bottom, both"),
                        ({"membrane_thickness": ["thick"]}, "give a number")):
        with pytest.raises(SweepError, match=words):
            _spec(vary)


def test_a_grid_too_large_is_refused_before_it_is_built():
    with pytest.raises(SweepError, match="more than 1,000,000"):
        _spec({"count": {"from": 1, "to": 2000}, "d_star": {"from": 0.01, "to": 0.02,
                                                             "num": 1000}})


def test_an_invalid_point_has_a_different_id_for_another_study():
    bad = {"count": [40], "d_star": [0.05]}
    a = _spec(bad).points()[0]
    b = _spec(bad, study={"kind": "compress", "to_star": 0.1}).points()[0]
    assert a.design is None and b.design is None and a.id != b.id
