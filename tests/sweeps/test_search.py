"""The design search (:mod:`scaledskin.sweeps.search`): it keeps to its constraints, reuses
what the store holds, and is reproducible from its seed."""

import pytest

from scaledskin.sweeps import open_store
from scaledskin.sweeps.search import PENALTY, load_search, margin, search, search_from_dict
from scaledskin.sweeps.spec import SweepError

pytestmark = pytest.mark.integration

BASE = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "both", "count": 3, "thickness": 2.0, "gap": 2.5,
                    "contact_modulus": 3000.0}],
        "mesh": {"elements_per_segment": 2}}


def _spec(trials=6, min_coverage=0.75, seed=0):
    return search_from_dict({
        "base": BASE,
        "search": {"t_star": {"from": 0.02, "to": 0.06},
                   "d_star": {"from": 0.02, "to": 0.08},
                   "count": {"from": 2, "to": 4, "integer": True}},
        "constraints": {"min_coverage": min_coverage},
        "study": {"kind": "landscape", "steps": 16},
        "optimizer": {"trials": trials, "batch": 2, "seed": seed}})


def test_margin_is_the_barrier_of_a_stable_mode_ii_and_orders_the_rest():
    assert margin({"status": "converged", "ii_verdict": "stable", "ii_barrier": 0.7}) == 0.7
    ranks = [margin({"status": "converged", "ii_verdict": "unstable"}),
             margin({"status": "converged", "ii_verdict": "no II"}),
             margin({"status": "jammed", "ii_verdict": "jammed"}),
             margin({"status": "diverged"})]
    assert ranks == sorted(ranks, reverse=True) and max(ranks) < 0


def test_margin_grades_the_designs_within_each_tier():
    # nearer stability scores higher: a mode II whose lowest eigenvalue is nearer 0, a
    # jammed probe that got farther across; each grade stays inside its tier
    unstable = [margin({"status": "converged", "ii_verdict": "unstable",
                        "ii_lowest_eigenvalue": lam}) for lam in (-0.01, -0.5, -3.0, -1e6)]
    assert unstable == sorted(unstable, reverse=True)
    assert PENALTY["no II"] < min(unstable) < max(unstable) <= PENALTY["unstable"]
    jammed = [margin({"status": "jammed", "ii_verdict": "jammed", "jam_reach": r})
              for r in (0.9, 0.5, 0.0)]
    assert jammed == sorted(jammed, reverse=True)
    assert PENALTY["jammed"] <= min(jammed) < max(jammed) < PENALTY["no II"]


def test_a_search_on_a_family_without_a_stable_mode_ii_still_tells_its_designs_apart(
        tmp_path):
    # one-face designs: mode II is unstable or absent (P7), so every trial is a failure of
    # the objective; the sampler needs them told apart (before: -1 for all)
    spec = search_from_dict({
        "base": {**BASE, "scales": [{**BASE["scales"][0], "face": "top"}]},
        "search": {"t_star": {"from": 0.02, "to": 0.06},
                   "d_star": {"from": 0.04, "to": 0.08},
                   "count": {"from": 2, "to": 4, "integer": True}},
        "study": {"kind": "landscape", "steps": 16},
        "optimizer": {"trials": 20, "batch": 2, "seed": 3}})
    result = search(spec, tmp_path / "s.sqlite", workers=0)
    scores = [value for value, *_ in result.ranked]
    assert len(scores) == 20 and max(scores) < 0  # no stable mode II among them
    assert len(set(scores)) > 10


def test_a_search_keeps_its_constraint_and_repeats_from_its_seed(tmp_path):
    spec = _spec()
    store = tmp_path / "s.sqlite"
    first = search(spec, store, workers=0)
    assert first.computed == len(first.ranked) == 6
    # every design it reports meets the coverage constraint: 1 - (N_s + 1) d* >= 0.75
    for value, _, params, row in first.ranked:
        assert row["coverage"] >= 0.75 - 1e-12
        assert row["coverage"] == pytest.approx(1 - (params["count"] + 1) * params["d_star"])
        assert value == margin(row)
    assert first.best[0] == max(v for v, *_ in first.ranked)
    with open_store(store) as db:
        assert len(db) == first.computed
    # the same seed on a fresh store: the same designs
    fresh = search(spec, tmp_path / "t.sqlite", workers=0)
    assert [i for _, i, _, _ in fresh.ranked] == [i for _, i, _, _ in first.ranked]


def test_a_search_never_computes_a_design_the_store_holds(tmp_path):
    # a space of four designs: six trials meet some twice, and a second run of six more
    # computes at most the ones still missing
    spec = search_from_dict({
        "base": BASE, "search": {"t_star": [0.02, 0.04], "count": [2, 3]},
        "study": {"kind": "landscape", "steps": 16},
        "optimizer": {"trials": 6, "batch": 2, "seed": 1}})
    store = tmp_path / "s.sqlite"
    first = search(spec, store, workers=0)
    again = search(spec, store, workers=0)
    assert again.reused >= first.computed  # the store's designs seed the second run
    with open_store(store) as db:
        assert len(db) == first.computed + again.computed <= 4


def test_an_impossible_constraint_evaluates_nothing(tmp_path):
    # coverage 0.99 needs d* <= 0.0025 with two scales: outside the space
    result = search(_spec(trials=2, min_coverage=0.99), tmp_path / "s.sqlite", workers=0)
    assert result.ranked == () and result.computed == 0
    assert PENALTY["constraint"] < PENALTY["failed"]


def test_bad_search_files_are_clear_errors(tmp_path):
    with pytest.raises(SweepError, match="at least one parameter"):
        search_from_dict({"base": BASE, "search": {}, "study": {"kind": "landscape"}})
    with pytest.raises(SweepError, match="`from` < `to`"):
        search_from_dict({"base": BASE, "search": {"t_star": {"from": 0.1, "to": 0.05}},
                          "study": {"kind": "landscape"}})
    with pytest.raises(SweepError, match="unknown parameter"):
        search_from_dict({"base": BASE, "search": {"tstar": [1]},
                          "study": {"kind": "landscape"}})
    with pytest.raises(SweepError, match="add `integer = true`"):
        search_from_dict({"base": BASE, "search": {"count": {"from": 2, "to": 5}},
                          "study": {"kind": "landscape"}})
    with pytest.raises(SweepError, match="needs kind = \"landscape\""):
        search_from_dict({"base": BASE, "search": {"count": [2, 3]},
                          "study": {"kind": "compress", "to_star": 0.1}})
    with pytest.raises(SweepError, match="optimizer"):
        search_from_dict({"base": BASE, "search": {"count": [2, 3]},
                          "study": {"kind": "landscape"}, "optimizer": {"trails": 3}})
    bad = tmp_path / "s.toml"
    bad.write_text("[search\n", encoding="utf-8")
    with pytest.raises(SweepError, match="not valid TOML"):
        load_search(bad)
