"""The local worker pool (:mod:`scaledskin.sweeps.workers`): a design whose worker dies is
found out and recorded as ``crashed``, and no other design is blamed for it."""

import pytest

from scaledskin.sweeps import sweep_from_dict
from scaledskin.sweeps.run import tasks_of
from scaledskin.sweeps.workers import LocalPool
from sweep_files import compute_or_die

pytestmark = pytest.mark.integration

BASE = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "both", "count": 3, "thickness": 2.0, "gap": 2.0,
                    "contact_modulus": 3000.0}],
        "mesh": {"elements_per_segment": 2}}


def test_a_design_that_kills_its_worker_is_the_only_one_crashed():
    spec = sweep_from_dict({"base": BASE, "vary": {"count": [2, 3, 5, 4], "t_star": [0.02, 0.04]},
                            "study": {"kind": "landscape", "steps": 16}})
    tasks = tasks_of(spec.points(), spec.study.to_dict(), set())
    pool = LocalPool(2, function=compute_or_die)
    try:
        records = list(pool.run(tasks))
    finally:
        pool.close()
    assert sorted(r.id for r in records) == sorted(t.id for t in tasks)  # each once
    crashed = {r.row["params"]["count"] for r in records if r.row["status"] == "crashed"}
    assert crashed == {5}
    assert all("run alone" in r.row["message"] for r in records if r.row["status"] == "crashed")
    assert {r.row["status"] for r in records if r.row["params"]["count"] != 5} <= {
        "converged", "jammed", "diverged"}
