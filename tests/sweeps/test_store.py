"""The store (:mod:`scaledskin.sweeps.store`): one commit per design, no duplicates, one
writer at a time, clear errors for what is not a store."""

import json
import sqlite3

import pytest

from scaledskin.sweeps.record import Record, pack_curves
from scaledskin.sweeps.store import StoreBusy, StoreError, open_store

pytestmark = pytest.mark.unit


def _record(i, status="converged", **extra):
    row = {"id": i, "params": {"count": 3}, "kind": "landscape", "version": "x",
           "status": status, "wall_seconds": 0.5, **extra}
    return Record(i, row, pack_curves({"U_star": [1.0, 2.0]}))


def test_rows_are_kept_sorted_by_id_and_never_twice(tmp_path):
    path = tmp_path / "s.sqlite"
    with open_store(path, create=True) as store:
        assert store.put(_record("b", ii_barrier=0.5), '{"x": 1}', {"kind": "landscape"})
        assert store.put(_record("a", status="jammed"), None, {"kind": "landscape"})
        assert not store.put(_record("a", status="converged"), None, {"kind": "landscape"})
        assert len(store) == 2 and "a" in store and "c" not in store
    with open_store(path) as store:  # read back after closing
        records = store.records()
        assert [r["id"] for r in records] == ["a", "b"]
        assert records[0]["status"] == "jammed"  # the first commit stands
        assert records[1]["count"] == 3 and records[1]["ii_barrier"] == 0.5
        assert store.curves("b")["U_star"].tolist() == [1.0, 2.0]
        assert store.entry("b").design == {"x": 1}
        assert store.entry("b").study == {"kind": "landscape"}
        with pytest.raises(KeyError, match="no design"):
            store.entry("zz")


def test_a_unique_id_prefix_finds_the_design(tmp_path):
    with open_store(tmp_path / "s.sqlite", create=True) as store:
        store.put(_record("abc1"), None, {})
        store.put(_record("abd2"), None, {})
        assert store.entry("abc").id == "abc1"
        with pytest.raises(KeyError, match="more than one"):
            store.entry("ab")


def test_a_second_writer_is_refused_clearly(tmp_path):
    path = tmp_path / "s.sqlite"
    with open_store(path, create=True) as first, first.lock():
        with open_store(path) as second, pytest.raises(StoreBusy, match="another sweep"):
            with second.lock():
                pass  # pragma: no cover - the lock is held
    with open_store(path) as again, again.lock():  # released
        assert (tmp_path / "s.sqlite.lock").exists()  # held: the writer's pid in it
    # a finished writer leaves no empty lock file beside its store (issue 19)
    assert not (tmp_path / "s.sqlite.lock").exists()


def test_what_is_not_a_store_is_an_error(tmp_path):
    with pytest.raises(StoreError, match="no such store"):
        open_store(tmp_path / "none.sqlite")
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"this is not a database" * 100)
    with pytest.raises(StoreError, match="not a scaledskin store"):
        open_store(junk)
    with pytest.raises(StoreError, match="is a folder"):
        open_store(tmp_path)
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE meta (key TEXT, value TEXT)").connection.commit()
    with pytest.raises(StoreError, match="schema"):
        open_store(other)


def test_lists_are_json_in_the_flat_records(tmp_path):
    with open_store(tmp_path / "s.sqlite", create=True) as store:
        store.put(_record("a", bifurcations=[0.1, -0.2]), None, {})
        (flat,) = store.records()
    assert json.loads(flat["bifurcations"]) == [0.1, -0.2]


def test_a_foreign_sqlite_file_is_not_taken_over(tmp_path):
    foreign = tmp_path / "foreign.sqlite"
    con = sqlite3.connect(foreign)
    con.execute("CREATE TABLE foo (x INTEGER)")
    con.commit()
    con.close()
    with pytest.raises(StoreError, match="other tables"):
        open_store(foreign, create=True)
    tables = {r[0] for r in sqlite3.connect(foreign).execute(
        "SELECT name FROM sqlite_master WHERE type='table'")}
    assert tables == {"foo"}


def test_a_store_under_a_file_is_a_clear_error(tmp_path):
    (tmp_path / "afile").write_text("x", encoding="utf-8")
    with pytest.raises(StoreError, match="is a file, not a folder"):
        open_store(tmp_path / "afile" / "s.sqlite", create=True)
