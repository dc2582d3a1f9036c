"""Hostile design files (issue 10): generated structures and values, written as TOML and
read by ``load_design``, end in a ``DesignError`` or in a design whose study finishes with a
status; never in another exception. ``-s`` prints the counts, and the tests assert that
some files are refused and some studies converge. Scale counts stay below 13
here: a design of hundreds of scales is valid and merely slow (the time budget's test,
``tests/studies/test_time_budget.py``, runs one)."""

import collections

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import scaledskin
from design_files import designs, toml_text
from scaledskin import DesignError

pytestmark = pytest.mark.validation

#: one generated design in four is probed for its landscape (each takes some 0.5 s)
STUDIES = st.sampled_from(["compress"] * 3 + ["landscape"])


def _finished(result, study):
    """The invariants of any finished result, whatever its status: one entry per state in
    every column, finite energies and forces (a failed study keeps only converged states)."""
    assert isinstance(result.status, scaledskin.Status), result.status
    if study == "landscape":
        columns = (result.delta_T_star, result.F_T_star, result.U_star, result.n_contacts)
        finite = (result.F_T_star, result.U_star)
    else:
        columns = (result.end_shortening, result.force, result.energy)
        finite = (result.force, result.energy)
    assert {len(c) for c in columns} == {len(result.states)}, [len(c) for c in columns]
    assert all(np.isfinite(np.asarray(c, dtype=float)).all() for c in finite)


def _check(tmp_path_factory, design, study, counts):
    path = tmp_path_factory.mktemp("fuzz") / "design.toml"
    path.write_text(toml_text(design), encoding="utf-8")
    try:
        loaded = scaledskin.load_design(path)
    except DesignError:
        counts["DesignError"] += 1
        return
    if study == "landscape":
        result = scaledskin.landscape(loaded, end_shortening_star=0.05, steps=16,
                                      max_seconds=30)
    else:
        result = scaledskin.compress(loaded, to=0.02 * loaded.membrane.length, steps=3,
                                     max_seconds=30)
    _finished(result, study)
    counts[f"{study} {result.status}"] += 1


def _generate(tmp_path_factory, examples: int) -> collections.Counter:
    """Run ``examples`` generated files (the same ones every run: derandomised) and count
    the outcomes."""
    counts: collections.Counter = collections.Counter()

    @settings(max_examples=examples, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
    @given(design=designs(), study=STUDIES)
    def generated(design, study):
        _check(tmp_path_factory, design, study, counts)

    generated()
    print(f"\ngenerated design files ({examples}):", dict(counts))
    return counts


def _reached_each_kind(counts):
    # a generator that produced only bad files, or studies that always failed, would test
    # nothing: some files are refused, some compressions and some landscapes converge
    assert counts["DesignError"] > 0
    assert counts["compress converged"] > 0
    assert counts["landscape converged"] > 0


def test_generated_design_files_end_in_a_design_error_or_a_status(tmp_path_factory):
    _reached_each_kind(_generate(tmp_path_factory, 60))


@pytest.mark.slow
def test_a_thousand_generated_design_files(tmp_path_factory):
    _reached_each_kind(_generate(tmp_path_factory, 1000))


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
