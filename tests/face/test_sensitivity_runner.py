"""``scaledskin sensitivity`` and its runner (face/sensitivity.py): the grid is checked
before anything runs, every point and finding becomes a row, and the files say the same."""

import csv

import pytest
from click.testing import CliRunner

import scaledskin.face.sensitivity as runner
from scaledskin.face.cli import main
from scaledskin.paper.designs import CONTACT_MODULUS_RATIO, MEMBRANE_THICKNESS_STAR


@pytest.fixture
def fig9_only(monkeypatch):
    # one figure (three landscapes, under a second) stands for the four of the full grid
    monkeypatch.setattr(runner, "NORMALISED", {"fig9": ("P9",)})


@pytest.mark.parametrize("grid", [((), (600.0,)), ((0.028,), (-1.0,)),
                                  ((float("nan"),), (600.0,))])
def test_a_bad_grid_is_refused_before_anything_runs(grid, monkeypatch):
    monkeypatch.setattr(runner, "findings_at", lambda *a, **k: pytest.fail("ran"))
    with pytest.raises(ValueError):
        runner.run_sensitivity(*grid, workers=0)


def test_every_point_and_finding_is_a_row_and_the_files_agree(fig9_only, tmp_path):
    seen = []
    result = runner.run_sensitivity((MEMBRANE_THICKNESS_STAR, 0.034),
                                    (CONTACT_MODULUS_RATIO,), workers=0,
                                    progress=lambda done, total: seen.append((done, total)))
    assert seen == [(1, 2), (2, 2)]
    assert result.points == [(MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO),
                             (0.034, CONTACT_MODULUS_RATIO)]
    # fig. 9b at the paper's defaults has its stable mode II (P9, the report's verdict)
    assert result.held("P9")[(MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO)] is True
    paths = runner.write_sensitivity(result, tmp_path)
    assert [p.name for p in paths] == ["sensitivity.csv", "sensitivity.md", "sensitivity.png"]
    with open(tmp_path / "sensitivity.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    # (the CSV keeps 12 significant digits)
    assert [float(r["membrane_thickness_star"]) for r in rows] == pytest.approx(
        [MEMBRANE_THICKNESS_STAR, 0.034], rel=1e-11)
    assert [r["finding"] for r in rows] == ["P9", "P9"]
    assert [r["agreed"] == "1" for r in rows] == [r.agreed for r in result.rows]
    text = (tmp_path / "sensitivity.md").read_text()
    assert "| 0.028 (default) | 666.7 |" in text
    assert result.sentence("P9") in text


def test_the_command_refuses_a_value_that_is_not_positive(tmp_path):
    run = CliRunner().invoke(main, ["sensitivity", "--out", str(tmp_path / "s"),
                                    "--modulus-ratio", "0"])
    assert run.exit_code == 2
    assert "positive numbers" in run.output
    assert not (tmp_path / "s").exists()


def test_the_command_writes_its_files_and_a_sentence_per_finding(fig9_only, tmp_path):
    run = CliRunner().invoke(main, ["sensitivity", "--out", str(tmp_path / "s"), "--quiet",
                                    "--thickness-star", "0.028", "--modulus-ratio", "600",
                                    "--workers", "0"])
    assert run.exit_code == 0, run.output
    assert run.output.startswith("P9: ")
    assert (tmp_path / "s" / "sensitivity.png").stat().st_size > 0
