"""``examples/notebook.ipynb`` runs in a real Jupyter kernel (issue 11): a compression, a
landscape, ``to_pandas()``, figures shown inline before and after ``save()``, a saved
result read back. Every cell must run without an error, and each ``scaledskin.plot`` cell
must show an image."""

import json
import shutil
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    folder = tmp_path_factory.mktemp("notebook")
    shutil.copy(ROOT / "examples" / "paper_experiment.toml", folder)
    notebook = nbformat.read(ROOT / "examples" / "notebook.ipynb", as_version=4)
    # allow_errors: a cell that raises is kept with its error output (and the cells after
    # it run), so the test below sees every error instead of the first one aborting here
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     allow_errors=True,
                                     resources={"metadata": {"path": str(folder)}})
    client.execute()
    return notebook, folder


def _code_cells(notebook):
    return [c for c in notebook.cells if c.cell_type == "code"]


def test_every_cell_runs_without_an_error(executed):
    notebook, _ = executed
    errors = [o for c in _code_cells(notebook) for o in c.outputs if o.output_type == "error"]
    assert not errors, errors


def test_each_plot_cell_shows_an_image_after_save_too(executed):
    notebook, _ = executed
    plots = [c for c in _code_cells(notebook) if "scaledskin.plot(" in c.source]
    assert len(plots) == 3  # one before save(), two after
    for cell in plots:
        assert any("image/png" in o.get("data", {}) for o in cell.outputs), cell.source


def test_the_results_are_tables_and_one_line_reprs(executed):
    notebook, folder = executed
    texts = [o["data"]["text/plain"] for c in _code_cells(notebook) for o in c.outputs
             if o.output_type == "execute_result" and "text/plain" in o.get("data", {})]
    assert any(t.startswith("<CompressionResult 'paper_experiment': converged") for t in texts)
    assert any(t.startswith("<LandscapeResult") for t in texts)
    summary = json.loads((folder / "notebook_out" / "compression" / "summary.json").read_text())
    assert summary["status"] == "converged" and "states.npz" in summary["files"]


def test_the_last_cell_finds_fig_9bs_stable_mode_ii(executed):
    # the notebook's closing point, the paper's figure 9b (P9): scales on both faces hold a
    # stable mode II near delta_T* = 0
    notebook, _ = executed
    last = _code_cells(notebook)[-1]
    assert "normalised_design(3, 0.04, gap_star=0.05, face=\"both\")" in last.source
    shown = [o["data"]["text/plain"] for o in last.outputs if o.output_type == "execute_result"]
    assert len(shown) == 1
    assert shown[0].endswith("'stable')"), shown[0]
    assert "Mode(kind='II'" in shown[0]
