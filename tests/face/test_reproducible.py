"""The same inputs give the same bytes, from one process to the next (compiled kernels,
band layouts, the eigensolvers' start vectors and the worker pool included)."""

import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.cli

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_experiment.toml"


def _run(design: Path, out: Path) -> dict[str, bytes]:
    command = [sys.executable, "-m", "scaledskin.face.cli", "compress", str(design),
               "--to", "4", "--steps", "40", "--profile-at", "4", "--quiet", "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return {p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.suffix in (".csv", ".json")}


def test_a_contact_study_is_byte_identical_in_two_processes(tmp_path):
    # the example bows away from its scales (Ie, no contact); toward them (Ii) they touch
    text = EXAMPLE.read_text(encoding="utf-8")
    assert "curvature_star = 1e-4" in text
    design = tmp_path / "intrados.toml"
    design.write_text(text.replace("curvature_star = 1e-4", "curvature_star = -1e-4"),
                      encoding="utf-8")
    first = _run(design, tmp_path / "a")
    second = _run(design, tmp_path / "b")
    assert first.keys() == second.keys()
    assert first["contacts.csv"].count(b"\n") > 10  # contacts were found and written
    for name in first:
        assert first[name] == second[name], name
