"""Generated design files through the command line (issue 10): every run ends within 60 s
with a clear answer, an exit code of the README's table and no traceback. ``-s`` prints
the counts. Slow: each run starts Python."""

import collections
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings

from design_files import designs, toml_text

pytestmark = [pytest.mark.cli, pytest.mark.slow]

#: exit codes of the README: converged or jammed, stopped, bad input, interrupted
EXIT_CODES = {0, 1, 2, 130}
def _run(tmp_path_factory, design, counts):
    folder = tmp_path_factory.mktemp("cli_fuzz")
    path = folder / "design.toml"
    path.write_text(toml_text(design), encoding="utf-8")
    try:
        run = subprocess.run(
            [sys.executable, "-m", "scaledskin.face.cli", "compress", str(path), "--to", "1",
             "--steps", "5", "--max-seconds", "40", "--out", str(folder / "out"), "--quiet"],
            capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        counts["hang"] += 1
        raise
    counts[f"exit {run.returncode}"] += 1
    assert "Traceback" not in run.stderr, run.stderr
    assert run.returncode in EXIT_CODES, run.stderr
    # whatever the outcome, what goes to stderr is the tool's own messages (bad input,
    # exit 2, always says why), never a crash's output
    lines = run.stderr.splitlines()
    assert all(line.startswith(("scaledskin: ", "  ")) for line in lines if line), run.stderr
    assert lines or run.returncode != 2


def test_generated_design_files_through_the_cli(tmp_path_factory):
    counts: collections.Counter = collections.Counter()

    @settings(max_examples=36, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
    @given(design=designs())
    def generated(design):
        _run(tmp_path_factory, design, counts)

    generated()
    print("\ncommand-line runs of generated design files:", dict(counts))
    # the files reached both kinds of answer: refused input and a study that ran
    assert counts["exit 2"] > 0
    assert counts["exit 0"] > 0
