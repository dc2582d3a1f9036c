"""The paper's reproduction: one figure end to end, and the report's shape."""

import pytest
from click.testing import CliRunner

from scaledskin.cli import main
from scaledskin.paper.findings import Finding
from scaledskin.paper.reproduce import STUDIES, write_report

pytestmark = pytest.mark.cli


def test_reproduce_one_figure_writes_its_data_and_the_report(tmp_path):
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig5",
                                       "--quiet"])
    assert result.exit_code == 0, result.output
    assert "findings agree" in result.output
    report = (tmp_path / "report.md").read_text()
    assert "| P5 |" in report and "| P6 |" in report
    assert "agreed" in report
    assert (tmp_path / "fig5.png").stat().st_size > 1000
    assert (tmp_path / "fig5" / "bare" / "modes.json").exists()


def test_unknown_study_is_refused(tmp_path):
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig99"])
    assert result.exit_code != 0
    assert "fig99" in result.output and "fig5" in result.output


def test_every_paper_figure_has_a_study():
    assert set(STUDIES) == {"fig2b", "fig4", "fig5", "fig6", "fig7", "fig9", "fig10"}


def test_report_lists_each_finding_with_its_verdict(tmp_path):
    findings = [Finding("P1", "a", "1", "1.0", True), Finding("P2", "b", "3", "11", False, "why")]
    text = write_report(tmp_path, findings).read_text()
    assert "| P1 | a | 1 | 1.0 | agreed |  |" in text
    assert "| P2 | b | 3 | 11 | differs | why |" in text
