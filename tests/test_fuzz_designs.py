"""Hostile design files (issue 10): generated structures and values, written as TOML and
read by ``load_design``, end in a ``DesignError`` or in a design whose study finishes with a
status; never in another exception. ``-s`` prints the counts. Scale counts stay below 13
here: a design of hundreds of scales is valid and merely slow, and studies have no time
budget yet (issue 10, item 2)."""

import collections
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import scaledskin
from scaledskin import DesignError

pytestmark = pytest.mark.validation

#: numbers from harmless to hostile: zero, negative, tiny, huge, non-finite
NUMBERS = st.one_of(
    st.sampled_from([0.0, -1.0, 1e-300, 1e-12, 1e-6, 0.5, 1.0, 3.0, 50.0, 1e6, 1e19, 1e308,
                     math.inf, -math.inf, math.nan]),
    st.floats(-1e3, 1e3, allow_nan=False), st.integers(-10, 12))
VALUES = st.one_of(NUMBERS, st.sampled_from(["x", "top", "both", True]), st.just([1.0]),
                   st.just({}))
KEYS = {
    "membrane": ["length", "thickness", "width", "modulus", "area", "second_moment", "oops"],
    "scales": ["face", "count", "thickness", "gap", "contact_modulus", "length", "positions"],
    "imperfection": ["curvature_star"],
    "mesh": ["elements_per_segment", "max_element_length", "max_elements"],
    "contact": ["c1", "c2", "regularization"],
    "limits": ["membrane_strain", "bond_stress_star"],
    "classification": ["mode_ii_lobe", "mode_reach_star"],
    "bond": ["modulus", "shear_modulus", "thickness"],
}


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") \
            if math.isinf(value) else repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return '"' + value + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"


def _toml(design: dict) -> str:
    lines = []
    for key, value in design.items():
        if key == "scales":
            for group in value:
                lines += ["[[scales]]"] + [f"{k} = {_toml_value(v)}" for k, v in group.items()]
        else:
            lines += [f"[{key}]"] + [f"{k} = {_toml_value(v)}" for k, v in value.items()]
    return "\n".join(lines) + "\n"


@st.composite
def designs(draw):
    base = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}}
    if draw(st.booleans()):
        base["scales"] = [{"face": draw(st.sampled_from(["top", "bottom", "both"])),
                           "count": draw(st.integers(1, 12)), "thickness": 2.0, "gap": 0.5,
                           "contact_modulus": 3000.0}]
    for _ in range(draw(st.integers(1, 3))):  # one to three hostile edits
        table = draw(st.sampled_from(sorted(KEYS)))
        key, value = draw(st.sampled_from(KEYS[table])), draw(VALUES)
        if table == "scales":
            if "scales" in base:
                base["scales"][0][key] = value
        else:
            base.setdefault(table, {})[key] = value
    return base


COUNTS: collections.Counter = collections.Counter()


def _check(tmp_path_factory, design):
    path = tmp_path_factory.mktemp("fuzz") / "design.toml"
    path.write_text(_toml(design), encoding="utf-8")
    try:
        loaded = scaledskin.load_design(path)
    except DesignError:
        COUNTS["DesignError"] += 1
        return
    result = scaledskin.compress(loaded, to=0.02 * loaded.membrane.length, steps=3)
    assert str(result.status) in {s.value for s in scaledskin.Status}
    COUNTS[f"study {result.status}"] += 1


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(design=designs())
def test_generated_design_files_end_in_a_design_error_or_a_status(tmp_path_factory, design):
    _check(tmp_path_factory, design)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(design=designs())
def test_a_thousand_generated_design_files(tmp_path_factory, design):
    _check(tmp_path_factory, design)


def test_print_the_counts():
    print("\ngenerated design files:", dict(COUNTS))  # shown with -s


@pytest.mark.parametrize("content, words", [
    (b"\xff\xfe\x00membrane", "not UTF-8"),
    (b"a = " + b"[" * 2000 + b"]" * 2000, "nested too deep"),
    (b"x" * 1_000_001, "more than 1,000,000 bytes"),
])
def test_files_that_cannot_be_read_are_design_errors(tmp_path, content, words):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    with pytest.raises(DesignError, match=words):
        scaledskin.load_design(path)


def test_a_fifo_or_a_folder_is_not_read(tmp_path):
    import os

    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    with pytest.raises(DesignError, match="not a regular file"):
        scaledskin.load_design(fifo)  # would block for ever if opened
    with pytest.raises(DesignError, match="a folder"):
        scaledskin.load_design(tmp_path)


def test_a_bond_without_scales_and_an_enormous_mesh_are_design_errors():
    strip = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}}
    with pytest.raises(DesignError, match="no scales"):
        scaledskin.design_from_dict({**strip, "bond": {}})
    with pytest.raises(DesignError, match="mesh.max_elements"):
        scaledskin.design_from_dict({**strip, "mesh": {"max_element_length": 1e-6}})
