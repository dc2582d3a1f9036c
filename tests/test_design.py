"""Unit tests of scaledskin.design: validation of TOML designs into frozen pydantic objects.

The contract: every bad input is one :class:`scaledskin.DesignError` (a ValueError) whose
message names the key path, the offending value and the fix; unknown keys are errors at
every level; layouts that do not fit or cannot be meshed are rejected.
"""

import copy
import math

import pydantic
import pytest

import scaledskin
from scaledskin import DesignError, design_from_dict, load_design
from scaledskin.design import Contact, Design, Imperfection, Membrane, Mesh, ScaleGroup
from scaledskin.model.layout import placements

pytestmark = pytest.mark.unit

MEMBRANE = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}  # mm, MPa
UNIFORM = {"face": "top", "count": 6, "thickness": 2.5, "gap": 0.5, "contact_modulus": 3000.0}
EXPLICIT = {"face": "top", "positions": [5.0, 20.0], "length": 8.0, "thickness": 2.5,
            "contact_modulus": 3000.0}

MEMBRANE_TOML = """\
[membrane]
length = 50.0
thickness = 1.4
width = 10.0
modulus = 4.5
"""


def design(membrane=None, scales=(), **sections):
    """A design mapping: the paper's strip, with overrides."""
    data = {"membrane": dict(MEMBRANE if membrane is None else membrane),
            "scales": [dict(s) for s in scales]}
    data.update(copy.deepcopy(sections))
    return data


def group(base=UNIFORM, drop=(), **overrides):
    """A scale group mapping from ``base`` without the keys ``drop``, with overrides."""
    result = {k: v for k, v in base.items() if k not in drop}
    result.update(overrides)
    return result


def membrane_with(**overrides):
    return {**MEMBRANE, **overrides}


def membrane_without(key):
    return {k: v for k, v in MEMBRANE.items() if k != key}


def error_of(data) -> str:
    with pytest.raises(DesignError) as info:
        design_from_dict(data)
    return str(info.value)


def write(tmp_path, text, name="design.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# --- the error type ---------------------------------------------------------------------------


def test_design_error_is_a_value_error_and_exported():
    assert issubclass(DesignError, ValueError)
    assert scaledskin.DesignError is DesignError


# --- field errors: the message names the key path, the value and a fix ------------------------


@pytest.mark.parametrize(
    ("data", "key"),
    [
        (design(membrane_without("modulus")), "`membrane.modulus`"),
        (design(membrane_without("length")), "`membrane.length`"),
        ({}, "`membrane`"),
        (design(scales=[group(drop=("face",))]), "`scales.0.face`"),
        (design(scales=[group(drop=("thickness",))]), "`scales.0.thickness`"),
    ],
)
def test_missing_field_error_names_key_and_fix(data, key):
    message = error_of(data)
    assert key in message
    assert "add it" in message


@pytest.mark.parametrize(
    ("data", "key", "value", "fix"),
    [
        # wrong types
        (design(membrane_with(length="fifty")), "`membrane.length`", "'fifty'", "give a number"),
        (design(membrane_with(width=[1.0])), "`membrane.width`", "[1.0]", "give a number"),
        (design(scales=[group(count=6.0)]), "`scales.0.count`", "6.0", "whole number"),
        (design(scales=[group(count="6")]), "`scales.0.count`", "'6'", "whole number"),
        (design(mesh={"elements_per_segment": 2.5}), "`mesh.elements_per_segment`", "2.5",
         "whole number"),
        (design(scales=[group(face="left")]), "`scales.0.face`", "'left'", "allowed values"),
        # non-positive lengths and moduli
        (design(membrane_with(length=-1.0)), "`membrane.length`", "-1.0", "positive"),
        (design(membrane_with(length=0.0)), "`membrane.length`", "0.0", "positive"),
        (design(membrane_with(thickness=-0.1)), "`membrane.thickness`", "-0.1", "positive"),
        (design(membrane_with(width=0)), "`membrane.width`", "0", "positive"),
        (design(membrane_with(modulus=0.0)), "`membrane.modulus`", "0.0", "positive"),
        (design(membrane_with(modulus=-4.5)), "`membrane.modulus`", "-4.5", "positive"),
        (design(membrane_with(second_moment=-1.0)), "`membrane.second_moment`", "-1.0",
         "positive"),
        (design(membrane_with(area=0.0)), "`membrane.area`", "0.0", "positive"),
        (design(scales=[group(thickness=0.0)]), "`scales.0.thickness`", "0.0", "positive"),
        (design(scales=[group(contact_modulus=-3.0)]), "`scales.0.contact_modulus`", "-3.0",
         "positive"),
        (design(scales=[group(count=0)]), "`scales.0.count`", "0", "at least"),
        (design(scales=[group(gap=-0.5)]), "`scales.0.gap`", "-0.5", "at least"),
        (design(scales=[group(EXPLICIT, length=-8.0)]), "`scales.0.length`", "-8.0",
         "positive"),
        (design(mesh={"elements_per_segment": 0}), "`mesh.elements_per_segment`", "0",
         "at least"),
        (design(mesh={"max_element_length": 0.0}), "`mesh.max_element_length`", "0.0",
         "positive"),
        (design(contact={"c1": 0.0}), "`contact.c1`", "0.0", "positive"),
        (design(contact={"c2": 2.0}), "`contact.c2`", "2.0", "smaller"),
        # NaN and infinity
        (design(membrane_with(thickness=math.nan)), "`membrane.thickness`", "nan", "finite"),
        (design(membrane_with(width=math.inf)), "`membrane.width`", "inf", "finite"),
        (design(membrane_with(modulus=-math.inf)), "`membrane.modulus`", "-inf", "finite"),
        (design(imperfection={"curvature_star": math.nan}), "`imperfection.curvature_star`",
         "nan", "finite"),
        (design(scales=[group(gap=math.nan)]), "`scales.0.gap`", "nan", "finite"),
        (design(scales=[group(EXPLICIT, positions=[5.0, math.nan])]), "`scales.0.positions.1`",
         "nan", "finite"),
        (design(contact={"c1": math.inf}), "`contact.c1`", "inf", "finite"),
    ],
)
def test_field_error_names_key_value_and_fix(data, key, value, fix):
    message = error_of(data)
    assert key in message
    assert value in message
    assert fix in message


@pytest.mark.parametrize(
    ("data", "key", "value"),
    [
        (design(membrane_with(thicknes=1.4)), "membrane.thicknes", "1.4"),
        (design(scales=[group(colour="red")]), "scales.0.colour", "'red'"),
        (design(scales=[UNIFORM, group(EXPLICIT, lenght=3.0)]), "scales.1.lenght", "3.0"),
        (design(imperfection={"curvature": 1e-3}), "imperfection.curvature", "0.001"),
        (design(mesh={"elements": 3}), "mesh.elements", "3"),
        (design(contact={"c3": 0.5}), "contact.c3", "0.5"),
        (design(membrane=MEMBRANE, solver={"tol": 1e-9}), "solver", "'tol'"),
        (design(nmae="strip"), "nmae", "'strip'"),
    ],
)
def test_unknown_key_at_every_level_is_an_error(data, key, value):
    message = error_of(data)
    assert f"unknown key `{key}`" in message
    assert value in message
    assert "spelling" in message


def test_typo_reports_both_the_unknown_and_the_missing_key():
    membrane = {**membrane_without("thickness"), "thicknes": 1.4}
    message = error_of(design(membrane))
    assert "unknown key `membrane.thicknes`" in message
    assert "`membrane.thickness` is missing" in message


def test_every_problem_is_reported_on_its_own_line():
    message = error_of(design(membrane_with(length=-1.0, width="wide")))
    lines = message.splitlines()
    assert lines[0] == "design: invalid design"
    assert any("`membrane.length` = -1.0" in line for line in lines[1:])
    assert any("`membrane.width` = 'wide'" in line for line in lines[1:])


@pytest.mark.parametrize("value", ["50", "50.0", True])
def test_string_or_bool_for_a_length_is_a_type_error(value):
    message = error_of(design(membrane_with(length=value)))
    assert "`membrane.length`" in message
    assert repr(value) in message


def test_integers_are_accepted_for_floats():
    d = design_from_dict(design(membrane_with(length=50, modulus=4)))
    assert d.membrane.length == 50.0 and isinstance(d.membrane.length, float)


# --- explicit and uniform layouts: which combinations are allowed ------------------------------


@pytest.mark.parametrize(
    ("scale", "expected"),
    [
        (group(EXPLICIT, gap=0.5), "`gap` is for uniform layouts"),
        (group(EXPLICIT, drop=("length",)), "needs the scale `length`"),
        (group(EXPLICIT, count=3), "`count` = 3 but 2 positions are given"),
        (group(EXPLICIT, positions=[]), "`positions` is empty"),
        (group(length=3.0), "`length` follows from `count` and `gap`"),
        (group(drop=("gap",)), "needs either `count` and `gap`"),
        (group(drop=("count",)), "needs either `count` and `gap`"),
        (group(drop=("count", "gap")), "needs either `count` and `gap`"),
    ],
)
def test_invalid_layout_combination(scale, expected):
    message = error_of(design(scales=[UNIFORM, scale]))
    assert "`scales.1`" in message
    assert expected in message


@pytest.mark.parametrize(
    "scale",
    [
        EXPLICIT,
        group(EXPLICIT, count=2),
        group(EXPLICIT, positions=[5.0]),
        group(EXPLICIT, face="both"),
        UNIFORM,
        group(face="bottom"),
        group(face="both", count=1, gap=10.0),
    ],
)
def test_valid_layout_combination(scale):
    d = design_from_dict(design(scales=[scale]))
    assert len(d.scales) == 1
    assert isinstance(d.scales[0], ScaleGroup)


def test_explicit_layout_placements():
    d = design_from_dict(design(scales=[EXPLICIT]))
    assert [(s.face, s.x0, s.length) for s in placements(d)] == [
        ("top", 5.0, 8.0), ("top", 20.0, 8.0)]


# --- layouts that do not fit or cannot be meshed -----------------------------------------------


@pytest.mark.parametrize(
    ("scales", "expected"),
    [
        # count too large for the gap: L = (50 - 101 * 0.5) / 100 < 0
        ([group(count=100)], ["`scales.0`", "-0.005", "`count`", "`gap`"]),
        ([group(count=2, gap=20.0)], ["`scales.0`", "-5", "`count`", "`gap`"]),
        # explicit scales overlapping on one face (also across groups)
        ([group(EXPLICIT, positions=[5.0, 10.0])], ["overlap", "top", "x = 13", "x = 10"]),
        ([group(EXPLICIT, positions=[5.0]), group(EXPLICIT, positions=[12.0], face="both")],
         ["overlap", "top", "x = 13", "x = 12"]),
        ([group(EXPLICIT, positions=[5.0, 13.0 + 1e-6])], ["overlap", "cannot be meshed"]),
        # beyond the membrane (or touching a clamp)
        ([group(EXPLICIT, positions=[45.0])], ["45", "53", "0 to 50"]),
        ([group(EXPLICIT, positions=[-1.0])], ["-1", "0 to 50"]),
        ([group(EXPLICIT, positions=[0.0])], ["x = 0 to 8", "clamp"]),
        ([group(EXPLICIT, positions=[42.0])], ["42", "x = 42 to 50", "clamp"]),
        # gap too small for the mesh
        ([group(gap=0.0)], ["`scales.0.gap`", "0.005"]),
        ([group(gap=1e-6)], ["`scales.0.gap`", "0.005"]),
        # scales on opposite faces whose ends almost meet leave an unmeshable sliver
        ([group(EXPLICIT, positions=[5.0]),
          group(EXPLICIT, positions=[13.0 + 1e-6], face="bottom")], ["opposite faces"]),
    ],
)
def test_layout_that_does_not_fit(scales, expected):
    message = error_of(design(scales=scales))
    for fragment in expected:
        assert fragment in message


@pytest.mark.parametrize(
    ("scale", "value"),
    [(group(count=100), "100"),
     (group(EXPLICIT, positions=[5.0, 10.0], face="bottom"), "x = 10")],
)
def test_layout_error_names_the_scale_group_key(scale, value):
    message = error_of(design(scales=[UNIFORM, scale]))
    assert "`scales.1" in message
    assert value in message


def test_scales_on_opposite_faces_may_overlap_in_x_with_a_compliant_bond():
    # with a bond each scale is a body of its own, tied to the meshed membrane beneath
    d = design_from_dict(design(scales=[
        group(EXPLICIT, positions=[5.0]), group(EXPLICIT, positions=[9.0], face="bottom")],
        bond={}))
    assert [(s.face, s.x0) for s in placements(d)] == [("bottom", 9.0), ("top", 5.0)]
    model = scaledskin.compress(d, to=0.5, steps=1).model
    assert len(model.rigid_bodies) == 2


def test_a_partial_overlap_of_opposite_faces_under_the_rigid_bond_is_refused():
    # a top scale on 5-13 and a bottom one on 9-17: the rigid bond would fuse them and the
    # membrane from 5 to 17 into one slab (issue 11's staggered design, 44.7x Euler)
    with pytest.raises(DesignError, match="one rigid slab from x = 5 to 17"):
        design_from_dict(design(scales=[
            group(EXPLICIT, positions=[5.0]), group(EXPLICIT, positions=[9.0], face="bottom")]))


def test_scales_facing_each_other_exactly_or_apart_are_valid_under_the_rigid_bond():
    aligned = design_from_dict(design(scales=[
        group(EXPLICIT, positions=[5.0]), group(EXPLICIT, positions=[5.0], face="bottom")]))
    apart = design_from_dict(design(scales=[
        group(EXPLICIT, positions=[5.0]), group(EXPLICIT, positions=[20.0], face="bottom")]))
    assert len(placements(aligned)) == len(placements(apart)) == 2


# --- the uniform layout ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("count", "gap", "length"),
    [(6, 0.5, 7.75), (1, 0.5, 49.0), (2, 1.0, 23.5), (10, 0.25, 4.725)],
)
def test_uniform_layout_length(count, gap, length):
    """L = (L_m - (N_s + 1) d) / N_s, equal gaps between scales and at both clamps."""
    d = design_from_dict(design(scales=[group(count=count, gap=gap)]))
    scales = placements(d)
    assert len(scales) == count
    assert all(s.length == pytest.approx(length, rel=1e-12) for s in scales)
    assert scales[0].x0 == pytest.approx(gap)
    assert scales[-1].x1 == pytest.approx(50.0 - gap)
    for left, right in zip(scales, scales[1:], strict=False):
        assert right.x0 - left.x1 == pytest.approx(gap)


def test_paper_experiment_layout():
    """t = 2.5, d = 0.5, N_s = 6 on L_m = 50: L = 7.75 (examples/paper_experiment.toml)."""
    d = design_from_dict(design(scales=[UNIFORM]))
    scales = placements(d)
    assert [s.x0 for s in scales] == pytest.approx([0.5 + i * 8.25 for i in range(6)])
    assert [s.length for s in scales] == pytest.approx([7.75] * 6)
    assert {(s.face, s.thickness, s.contact_modulus, s.group) for s in scales} == {
        ("top", 2.5, 3000.0, 0)}


def test_face_both_puts_scales_on_both_faces_at_the_same_x():
    d = design_from_dict(design(scales=[group(face="both")]))
    scales = placements(d)
    top = [(s.x0, s.length) for s in scales if s.face == "top"]
    bottom = [(s.x0, s.length) for s in scales if s.face == "bottom"]
    assert len(top) == len(bottom) == 6
    assert top == bottom
    assert d.scales[0].faces == ("top", "bottom")


# --- immutability ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("target", "attribute", "value"),
    [
        (lambda d: d, "name", "other"),
        (lambda d: d, "scales", ()),
        (lambda d: d.membrane, "length", 10.0),
        (lambda d: d.scales[0], "count", 3),
        (lambda d: d.imperfection, "curvature_star", 0.0),
        (lambda d: d.mesh, "elements_per_segment", 2),
        (lambda d: d.contact, "c1", 2.0),
    ],
)
def test_frozen_objects_cannot_be_mutated(target, attribute, value):
    d = design_from_dict(design(scales=[UNIFORM], name="x"))
    obj = target(d)
    before = getattr(obj, attribute)
    with pytest.raises(pydantic.ValidationError, match="frozen"):
        setattr(obj, attribute, value)
    assert getattr(obj, attribute) == before


def test_sequences_are_immutable_tuples():
    d = design_from_dict(design(scales=[EXPLICIT]))
    assert isinstance(d.scales, tuple)
    assert isinstance(d.scales[0].positions, tuple)
    with pytest.raises(TypeError):
        d.scales[0].positions[0] = 1.0  # type: ignore[index]


def test_design_is_hashable_and_compares_by_value():
    a = design_from_dict(design(scales=[EXPLICIT]))
    b = design_from_dict(design(scales=[EXPLICIT]))
    assert a == b
    assert hash(a) == hash(b)


# --- round trip and defaults -------------------------------------------------------------------


@pytest.mark.parametrize(
    "data",
    [
        design(),
        design(scales=[UNIFORM], name="experiment"),
        design(membrane_with(second_moment=2.0, area=14.0),
               scales=[group(count=2, gap=5.0),
                       group(EXPLICIT, face="both", positions=[1.0, 23.0], length=3.0)],
               imperfection={"curvature_star": -1e-3},
               mesh={"elements_per_segment": 4, "max_element_length": 0.5},
               contact={"c1": 1.0, "c2": 0.5, "regularization": 1e-3}),
    ],
)
def test_to_dict_round_trips(data):
    original = design_from_dict(data)
    plain = original.to_dict()
    assert design_from_dict(plain) == original
    assert design_from_dict(copy.deepcopy(plain)).to_dict() == plain


def test_defaults():
    d = design_from_dict(design())
    assert d.scales == ()
    assert d.name is None
    assert d.imperfection == Imperfection() and d.imperfection.curvature_star == 1e-4
    assert d.mesh == Mesh() and d.mesh.elements_per_segment == 8
    assert d.mesh.max_element_length is None
    assert d.element_length_limit == pytest.approx(50.0 / 40)
    assert d.contact == Contact()
    assert (d.contact.c1, d.contact.c2) == (1.1, 0.23)
    assert d.contact.regularization == 1e-2
    assert isinstance(d, Design) and isinstance(d.membrane, Membrane)


def test_membrane_derived_stiffnesses():
    m = design_from_dict(design()).membrane
    second_moment = 10.0 * 1.4**3 / 12
    assert m.bending_stiffness == pytest.approx(4.5 * second_moment)
    assert m.axial_stiffness == pytest.approx(4.5 * 14.0)
    assert m.euler_load == pytest.approx(4 * math.pi**2 * 4.5 * second_moment / 50.0**2)
    assert m.euler_load == pytest.approx(0.1625, rel=1e-3)
    given = design_from_dict(design(membrane_with(second_moment=3.0, area=7.0))).membrane
    assert given.bending_stiffness == pytest.approx(13.5)
    assert given.axial_stiffness == pytest.approx(31.5)


# --- load_design: files ------------------------------------------------------------------------


def test_load_design_reads_toml_and_names_it_after_the_file(tmp_path):
    path = write(tmp_path, MEMBRANE_TOML + "\n[[scales]]\nface = \"top\"\ncount = 6\n"
                 "thickness = 2.5\ngap = 0.5\ncontact_modulus = 3000.0\n", "strip6.toml")
    d = load_design(path)
    assert d.name == "strip6"
    assert d == design_from_dict(design(scales=[UNIFORM], name="strip6"))
    assert load_design(str(path)) == d


def test_load_design_keeps_an_explicit_name(tmp_path):
    path = write(tmp_path, 'name = "mine"\n' + MEMBRANE_TOML)
    assert load_design(path).name == "mine"


@pytest.mark.parametrize("example", ["paper_strip", "paper_experiment"])
def test_examples_are_valid(example):
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / f"{example}.toml"
    d = load_design(path)
    assert d.name == example
    assert d.membrane == Membrane(**MEMBRANE)


def test_load_design_missing_file(tmp_path):
    path = tmp_path / "nope.toml"
    with pytest.raises(DesignError, match="cannot read the design file") as info:
        load_design(path)
    assert str(path) in str(info.value)


def test_load_design_directory(tmp_path):
    with pytest.raises(DesignError, match="cannot read the design file"):
        load_design(tmp_path)


@pytest.mark.parametrize(
    "text",
    [
        "[membrane\nlength = 50.0\n",
        "[membrane]\nlength = \n",
        "[membrane]\nlength = 1\nlength = 2\n",
        "length = 5 0\n",
    ],
)
def test_load_design_invalid_toml(tmp_path, text):
    path = write(tmp_path, text)
    with pytest.raises(DesignError, match="not valid TOML") as info:
        load_design(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize(
    ("text", "key", "value"),
    [
        (MEMBRANE_TOML.replace("length = 50.0", "length = nan"), "`membrane.length`", "nan"),
        (MEMBRANE_TOML.replace("modulus = 4.5", "modulus = inf"), "`membrane.modulus`", "inf"),
        (MEMBRANE_TOML.replace("width = 10.0", "width = -inf"), "`membrane.width`", "-inf"),
        (MEMBRANE_TOML.replace("thickness", "thicknes"), "`membrane.thicknes`", "1.4"),
        (MEMBRANE_TOML.replace("modulus = 4.5\n", ""), "`membrane.modulus`", "missing"),
        (MEMBRANE_TOML.replace("length = 50.0", 'length = "fifty"'), "`membrane.length`",
         "'fifty'"),
        (MEMBRANE_TOML + "[imperfection]\ncurvature_star = nan\n",
         "`imperfection.curvature_star`", "nan"),
    ],
)
def test_load_design_invalid_design(tmp_path, text, key, value):
    path = write(tmp_path, text)
    with pytest.raises(DesignError) as info:
        load_design(path)
    message = str(info.value)
    assert message.startswith(f"{path}: invalid design")
    assert key in message
    assert value in message


# --- limits of physical sense, checked up front (issue 10) -------------------------------------

@pytest.mark.parametrize("data, words", [
    # t^3 of a float power overflows with an exception; the product overflows to inf, which
    # the range check names
    (design({**MEMBRANE, "thickness": 1e308}), "outside the range the model computes in"),
    # c1 L w E_ct = 1e300 x 7.75 x 10 x 3000: a contact force far beyond double precision
    (design(scales=[UNIFORM], contact={"c1": 1e300}), "contact force scale"),
    # a membrane as thick as it is long is a block, not a beam
    (design({**MEMBRANE, "thickness": 50.0}), "slender beam"),
    (design({**MEMBRANE, "thickness": 11.0}), "L_m >= 5 t_m"),
    # posts 20 mm tall on 1.3 mm: 15 times thicker than long
    (design(scales=[{**UNIFORM, "count": 30, "gap": 0.3, "thickness": 20.0}]),
     "more than 10 times the scale length"),
    # below 1e-4 Newton stalls at the first touch (the experiment diverges at 1e-6)
    (design(scales=[UNIFORM], contact={"regularization": 1e-300}), "below 0.0001"),
    (design(scales=[UNIFORM], contact={"regularization": 1e-6}), "regularization^(c2 - 1)"),
])
def test_designs_outside_the_models_physics_are_refused_with_the_reason(data, words):
    with pytest.raises(DesignError, match=words.replace("(", r"\(").replace(")", r"\)")
                       .replace("^", r"\^")):
        design_from_dict(data)


def test_the_limits_of_physical_sense_leave_the_paper_designs_valid():
    # the thickest paper membrane (1.4 of 50) and fig. 10's thickest scales (t* = 0.09 with
    # nine scales: 4.5 mm on about 5 mm) stay inside the limits
    design_from_dict(design({**MEMBRANE, "thickness": 10.0}))
    design_from_dict(design(scales=[{**UNIFORM, "count": 9, "gap": 0.5, "thickness": 4.5}]))
    design_from_dict(design(scales=[UNIFORM], contact={"regularization": 1e-4}))


# --- every way of building a design is validated (issue 11) -------------------------------------

def test_model_copy_validates_the_copy():
    d = design_from_dict(design(scales=[UNIFORM]))
    wide = d.scales[0].model_copy(update={"gap": 20.0})  # a group alone cannot know L_m
    with pytest.raises(DesignError, match="-15 long"):  # (50 - 7 x 20) / 6 = -15
        d.model_copy(update={"scales": (wide,)})
    with pytest.raises(DesignError, match="greater than 0"):
        d.membrane.model_copy(update={"length": -1.0})
    with pytest.raises(DesignError, match="no field 'oops'"):
        d.model_copy(update={"oops": 1})
    renamed = d.model_copy(update={"name": "renamed"})
    assert renamed.name == "renamed" and renamed.scales == d.scales


def test_model_copy_without_changes_is_an_equal_copy():
    d = design_from_dict(design(scales=[UNIFORM]))
    assert d.model_copy() == d and d.model_copy(deep=True) == d
