"""The sweep commands: ``scaledskin sweep``, ``table``, ``map``, ``show`` and ``optimize``,
in process (CliRunner) with ``--workers 0``."""

import csv
import io
import json

import pytest
from click.testing import CliRunner

from scaledskin.face.cli import main
from sweep_files import BASE, write_sweep

pytestmark = pytest.mark.cli

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
GRID = "t_star = [0.02, 0.04]\nd_star = [0.03, 0.05]\ncount = [3, 20]\n"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture
def store(tmp_path):
    path = write_sweep(tmp_path, GRID)
    out = tmp_path / "family.sqlite"
    result = run("sweep", path, "--out", out, "--workers", 0, "--quiet")
    assert result.exit_code == 0, result.output
    assert "8 computed (2 failed), 0 already stored" in result.output
    return out


def test_a_second_sweep_computes_nothing(store, tmp_path):
    again = run("sweep", tmp_path / "family.toml", "--out", store, "--workers", 0, "--quiet")
    assert again.exit_code == 0
    assert "0 computed (0 failed), 8 already stored" in again.output


def test_table_is_sorted_by_id_with_the_parameters_as_columns(store, tmp_path):
    result = run("table", store)
    assert result.exit_code == 0
    rows = list(csv.DictReader(io.StringIO(result.stdout)))
    assert len(rows) == 8
    assert [r["id"] for r in rows] == sorted(r["id"] for r in rows)
    assert {"t_star", "d_star", "count", "status", "ii_verdict", "ii_barrier",
            "wall_seconds", "version"} <= set(rows[0])
    assert sum(r["status"] == "invalid" for r in rows) == 2
    out = tmp_path / "t.csv"
    assert run("table", store, "--out", out).exit_code == 0
    assert out.read_text(encoding="utf-8") == result.stdout


def test_map_draws_the_stability_map(store, tmp_path):
    out = tmp_path / "map.png"
    result = run("map", store, "--x", "t_star", "--y", "d_star", "--facet", "count",
                 "--out", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == PNG_MAGIC
    assert "8 designs" in result.output and "failed 2" in result.output
    bad = run("map", store, "--x", "tstar", "--y", "d_star", "--out", out)
    assert bad.exit_code == 2 and "no design has the parameter `tstar`" in bad.output


def test_show_replots_one_design_without_computing(store, tmp_path):
    rows = list(csv.DictReader(io.StringIO(run("table", store).stdout)))
    good = next(r for r in rows if r["status"] == "converged")
    out = tmp_path / "show"
    result = run("show", store, good["id"][:6], "--out", out)
    assert result.exit_code == 0, result.output
    for name in ("landscape.png", "shapes.png"):
        assert (out / name).read_bytes()[:8] == PNG_MAGIC
    saved = json.loads((out / "design.json").read_text(encoding="utf-8"))
    assert saved["id"] == good["id"] and saved["row"]["status"] == "converged"
    missing = run("show", store, "zzzz", "--out", out)
    assert missing.exit_code == 2 and "no design with id 'zzzz'" in missing.output


def test_bad_sweep_files_and_stores_exit_2(tmp_path):
    bad = write_sweep(tmp_path, "t_starr = [0.1]\n", name="bad")
    result = run("sweep", bad, "--out", tmp_path / "s.sqlite", "--workers", 0)
    assert result.exit_code == 2 and "unknown parameter `t_starr`" in result.output
    assert not (tmp_path / "s.sqlite").exists()  # nothing ran, nothing written
    result = run("table", tmp_path / "none.sqlite")
    assert result.exit_code == 2 and "no such store" in result.output


def test_optimize_reports_its_best_design_with_figures(tmp_path):
    search = tmp_path / "search.toml"
    search.write_text(BASE + """
[search]
t_star = { from = 0.02, to = 0.05 }
d_star = { from = 0.02, to = 0.06 }
[constraints]
min_coverage = 0.75
[study]
kind = "landscape"
steps = 16
[optimizer]
trials = 4
batch = 2
""", encoding="utf-8")
    out = tmp_path / "best.sqlite"
    result = run("optimize", search, "--out", out, "--workers", 0, "--quiet")
    assert result.exit_code == 0, result.output
    assert "4 designs computed, 0 reused" in result.output
    report = json.loads((tmp_path / "best-best" / "search.json").read_text(encoding="utf-8"))
    assert len(report["ranked"]) == 4
    margins = [r["margin"] for r in report["ranked"]]
    assert margins == sorted(margins, reverse=True)
    assert all(r["coverage"] >= 0.75 - 1e-12 for r in report["ranked"])
    assert (tmp_path / "best-best" / "landscape.png").read_bytes()[:8] == PNG_MAGIC
    # --trials overrides the file's budget: two more, on the same store
    more = run("optimize", search, "--out", out, "--workers", 0, "--quiet", "--trials", 2)
    assert more.exit_code == 0, more.output
    assert "2 designs computed, 4 reused" in more.output  # the store's four seed it


def test_output_paths_and_stores_without_landscapes_are_clear_errors(store, tmp_path):
    bad = run("map", store, "--x", "t_star", "--y", "d_star", "--out", tmp_path / "m.xyz")
    assert bad.exit_code == 2 and "give a file ending in .png" in bad.output
    (tmp_path / "afile").write_text("x", encoding="utf-8")
    bad = run("table", store, "--out", tmp_path / "afile" / "t.csv")
    assert bad.exit_code == 2 and "cannot write there" in bad.output
    nested = tmp_path / "new" / "t.csv"  # a missing folder is made
    assert run("table", store, "--out", nested).exit_code == 0 and nested.exists()
    compress = write_sweep(tmp_path, "count = [3]\n", name="c",
                           study='[study]\nkind = "compress"\nto_star = 0.02\nsteps = 5\n')
    cstore = tmp_path / "c.sqlite"
    assert run("sweep", compress, "--out", cstore, "--workers", 0, "--quiet").exit_code == 0
    bad = run("map", cstore, "--x", "count", "--y", "count", "--out", tmp_path / "m.png")
    assert bad.exit_code == 2 and "compressions only" in bad.output


def test_an_empty_store_says_so(tmp_path):
    from scaledskin.sweeps import open_store

    open_store(tmp_path / "e.sqlite", create=True).close()
    result = run("table", tmp_path / "e.sqlite")
    assert result.exit_code == 0 and "holds no design yet" in result.output


def test_a_store_of_bending_runs_maps_where_the_designs_lock(tmp_path):
    """Two gaps of the base's two-faced strip bent until both lock: the intrados's four
    gaps close at kappa L_m = 4 d / (t + t_m / 2) = 1.48 and 2.22 (t = 2, t_m = 1.4, d = 1
    and 1.5 mm), below the 3.0 asked; the map colours each by its lock."""
    bend = write_sweep(tmp_path, "d_star = [0.02, 0.03]\ncount = [3]\n", name="b",
                       study='[study]\nkind = "bend"\nkappa_star = 3.0\nsteps = 60\n')
    bstore = tmp_path / "b.sqlite"
    assert run("sweep", bend, "--out", bstore, "--workers", 0, "--quiet").exit_code == 0
    drawn = run("map", bstore, "--x", "d_star", "--y", "count", "--out", tmp_path / "l.png")
    assert drawn.exit_code == 0, drawn.output
    assert "2 bent designs (locked 2)" in drawn.output
    assert (tmp_path / "l.png").read_bytes()[:8] == PNG_MAGIC
