"""Hostile design files (issue 10): generated structures and values, written as TOML and
read by ``load_design``, end in a ``DesignError`` or in a design whose study finishes with a
status; never in another exception. ``-s`` prints the counts. Scale counts stay below 13
here: a design of hundreds of scales is valid and merely slow (the time budget's test,
``tests/studies/test_time_budget.py``, runs one)."""

import collections

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import scaledskin
from design_files import designs, toml_text
from scaledskin import DesignError

pytestmark = pytest.mark.validation

COUNTS: collections.Counter = collections.Counter()


#: one generated design in eight is probed for its landscape (each takes some 0.5 s)
STUDIES = st.sampled_from(["compress"] * 7 + ["landscape"])


def _check(tmp_path_factory, design, study):
    path = tmp_path_factory.mktemp("fuzz") / "design.toml"
    path.write_text(toml_text(design), encoding="utf-8")
    try:
        loaded = scaledskin.load_design(path)
    except DesignError:
        COUNTS["DesignError"] += 1
        return
    if study == "landscape":
        result = scaledskin.landscape(loaded, end_shortening_star=0.05, steps=16,
                                      max_seconds=30)
    else:
        result = scaledskin.compress(loaded, to=0.02 * loaded.membrane.length, steps=3,
                                     max_seconds=30)
    assert str(result.status) in {s.value for s in scaledskin.Status}
    COUNTS[f"{study} {result.status}"] += 1


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(design=designs(), study=STUDIES)
def test_generated_design_files_end_in_a_design_error_or_a_status(tmp_path_factory, design,
                                                                  study):
    _check(tmp_path_factory, design, study)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(design=designs(), study=STUDIES)
def test_a_thousand_generated_design_files(tmp_path_factory, design, study):
    _check(tmp_path_factory, design, study)


@pytest.fixture(scope="module", autouse=True)
def _print_the_counts():
    """Shown with ``-s`` once the module's generated files have run."""
    yield
    print("\ngenerated design files:", dict(COUNTS))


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
