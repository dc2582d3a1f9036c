"""The paper's reproduction: one figure end to end, the figures as data, the report's shape."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from scaledskin.face.cli import main
from scaledskin.face.report import Report, write_report
from scaledskin.face.reproduce import STUDIES, write_figure
from scaledskin.paper.figures import FIGURES, Figure, LandscapePanel
from scaledskin.paper.findings import Finding

pytestmark = pytest.mark.cli


def test_reproduce_one_figure_writes_its_data_and_the_report(tmp_path):
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig5",
                                       "--quiet"])
    assert result.exit_code == 0, result.output
    assert "findings agree" in result.output
    assert "calibrated" not in result.output  # a bare figure needs no calibration
    report = (tmp_path / "report.md").read_text()
    rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[1:-1]]
            for line in report.splitlines() if line.startswith("| P")}
    assert set(rows) == {"P5", "P6"}
    # the bare strip's landscape is the exact elastica's (tests/test_landscape.py checks the
    # modes and the bifurcation against it): both findings must read agreed, with no reason
    assert rows["P5"][4] == rows["P6"][4] == "agreed"
    # the elastica's mode I at -0.1926 and C-to-S bifurcation at -0.1849 (tests/test_landscape)
    assert "-0.193; -0.184" in rows["P5"][3]
    assert (tmp_path / "fig5.png").stat().st_size > 1000
    assert (tmp_path / "fig5" / "bare" / "modes.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig5", "fig5.png", "report.md"]
    assert sorted(p.name for p in (tmp_path / "fig5" / "bare").iterdir()) == [
        "landscape.csv", "landscape.png", "modes.json", "shapes.png", "states.npz"]


def test_unknown_study_is_refused(tmp_path):
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig99"])
    assert result.exit_code != 0
    assert "fig99" in result.output and "fig5" in result.output


def test_every_paper_figure_has_a_study():
    assert set(STUDIES) == {"fig2b", "fig4", "fig5", "fig6", "fig7", "fig9", "fig10"}
    assert STUDIES is FIGURES


def test_a_figure_is_data_the_face_writes_it(tmp_path, monkeypatch):
    """fig2b computes without writing a file; write_figure writes its folder."""
    monkeypatch.chdir(tmp_path)
    figure = FIGURES["fig2b"]()
    assert list(tmp_path.iterdir()) == []
    assert isinstance(figure, Figure) and figure.panels == ()
    assert [f.key for f in figure.findings] == ["P1"]
    (saved,) = figure.saved
    assert saved.folder == "fig2b_bare_compression" and saved.profile_at is None
    out = tmp_path / "out"
    out.mkdir()
    assert write_figure(figure, out) == list(figure.findings)
    assert sorted(p.name for p in (out / "fig2b_bare_compression").iterdir()) == [
        "compression.csv", "compression.png", "contacts.csv", "shapes.png", "states.npz",
        "summary.json"]


def test_a_panels_landscapes_are_saved_in_its_folder():
    panel = LandscapePanel("fig6", "title", {"N_s=3": None, "t*=0.02 / x": None})
    assert panel.folder("N_s=3") == "fig6/N_s3"
    assert panel.folder("t*=0.02 / x") == "fig6/t*0.02___x"


def test_report_lists_each_finding_with_its_verdict(tmp_path):
    findings = [Finding("P1", "a", "1", "1.0", True), Finding("P2", "b", "3", "11", False, "why")]
    text = write_report(tmp_path, Report(findings)).read_text()
    assert "| P1 | a | 1 | 1.0 | agreed |  |" in text
    assert "| P2 | b | 3 | 11 | differs | why |" in text
    assert "1/2 findings agreed" in text


def test_report_sets_the_two_bond_models_side_by_side(tmp_path):
    rigid = [Finding("P1", "a", "1", "1.0", True), Finding("P2", "b", "3", "11", False, "why")]
    bonded = [Finding("P1", "a", "1", "1.0", True), Finding("P2", "b", "3", "3.0", True)]
    report = Report(rigid, bonded, {"modulus": 1.028})
    assert report.agreed == (1, 2)
    text = write_report(tmp_path, report).read_text()
    assert "| P2 | b | 3 | 11 | differs | 3.0 | agreed | why |" in text
    assert "E_b = 1.028 MPa" in text and "2/2 findings agreed" in text


def test_report_gives_the_sensitivity_a_sentence_per_finding(tmp_path):
    findings = [Finding("P9", "a", "1", "1.0", True)]
    text = write_report(tmp_path, Report(findings)).read_text()
    assert "unstated" not in text  # not run: no section
    sentences = ["P9: holds at 2 of 4 points.", "P10: no point of the grid makes it hold."]
    text = write_report(tmp_path, Report(findings, sensitivity=sentences)).read_text()
    assert "parameters the paper leaves unstated" in text
    assert "- P9: holds at 2 of 4 points.\n- P10: no point" in text


def test_tolerances_are_settable_and_listed(tmp_path):
    # P5's tolerance tightened to nothing: the bare landscape's P5 now differs, and the
    # report says which value judged it
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig5",
                                       "--tolerance", "P5=1e-9", "--quiet"])
    assert result.exit_code == 0, result.output
    report = (tmp_path / "report.md").read_text()
    p5 = next(line for line in report.splitlines() if line.startswith("| P5 |"))
    assert "| differs |" in p5
    assert "`P5` = 1e-09 (default 0.01)" in report
    bad = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path / "x"), "--only",
                                    "fig5", "--tolerance", "P55=1"])
    assert bad.exit_code == 2 and "no tolerance named 'P55'" in bad.output
    assert not (tmp_path / "x").exists()


def _children(pid: int) -> set[int]:
    """The child processes of ``pid`` (Linux's /proc)."""
    found = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        found |= {int(c) for c in (task / "children").read_text().split()}
    return found


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


def _stop_reproduce(tmp_path, signum):
    """Start ``reproduce --only fig10``, send ``signum`` once its workers compute; return
    the exit code, stderr, and whether any worker is still alive 10 s later (each checks its
    parent every 0.5 s)."""
    proc = subprocess.Popen([sys.executable, "-m", "scaledskin.face.cli", "reproduce",
                             "--only", "fig10", "--out", str(tmp_path), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    workers: set[int] = set()
    while len(workers) < 2 and time.monotonic() < deadline:  # the pool has started
        time.sleep(0.2)
        workers = _children(proc.pid)
    time.sleep(1.0)  # the workers are computing
    proc.send_signal(signum)
    _, stderr = proc.communicate(timeout=60)
    deadline = time.monotonic() + 10
    while any(_alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    return proc.returncode, stderr, workers, any(_alive(w) for w in workers)


def test_reproduces_workers_die_with_it_when_it_is_killed(tmp_path):
    """SIGKILL of ``reproduce`` (no cleanup runs): its workers exit within seconds instead
    of computing on and writing into the folder."""
    code, _, workers, alive = _stop_reproduce(tmp_path, signal.SIGKILL)
    assert code == -signal.SIGKILL and workers and not alive
    assert not (tmp_path / "report.md").exists()


def test_ctrl_c_stops_reproduce_at_once_with_its_workers(tmp_path):
    code, stderr, workers, alive = _stop_reproduce(tmp_path, signal.SIGINT)
    assert code == 130 and "interrupted" in stderr and "Traceback" not in stderr
    assert workers and not alive
    assert not (tmp_path / "report.md").exists()


def test_every_figure_has_its_design_count():
    from scaledskin.paper.figures import DESIGNS

    assert set(DESIGNS) == set(FIGURES)


@pytest.mark.parametrize("name", ["fig2b", "fig4", "fig5"])
def test_a_figure_reports_each_design_it_computes(name):
    from scaledskin.paper.figures import DESIGNS, reporting

    ticks = []
    with reporting(lambda: ticks.append(1)):
        FIGURES[name]()
    assert len(ticks) == DESIGNS[name]


def test_reproduce_reports_progress_design_by_design(tmp_path):
    from scaledskin.face.reproduce import reproduce

    calls = []
    reproduce(tmp_path, ["fig2b", "fig5"], progress=lambda d, t, note: calls.append((d, t)))
    assert calls == [(1, 2), (2, 2)]  # one design each, no calibration for bare figures


def test_reproduce_says_it_prepares_the_kernels_before_its_workers(tmp_path, monkeypatch):
    # a first run compiles for minutes: the message comes before any worker starts, and
    # the warm-up runs in this process (the workers then load the kernels from disk)
    import scaledskin.studies.warmup as warmup

    calls = []
    monkeypatch.setattr(warmup, "warm_kernels", lambda: calls.append("warm") or 0.5)
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig5",
                                       "--rigid-only"])
    assert result.exit_code == 0, result.output
    assert calls == ["warm"]
    assert result.stderr.startswith("preparing the compiled kernels")
    assert "kernels ready in 0 s" in result.stderr
    assert result.stderr.index("kernels ready") < result.stderr.index("paper designs")


def test_the_warm_up_reaches_both_studies_kernels():
    # after it, the kernels of the compiled Newton, of contact and of the band solves are
    # compiled (or loaded) in this process: each numba dispatcher holds a signature
    # (the band solves are compiled inside the Newton kernel, not on their own)
    from scaledskin.model import contact_kernel
    from scaledskin.studies import fast_newton
    from scaledskin.studies.warmup import warm_kernels

    warm_kernels()
    for kernel in (fast_newton.newton_kernel, contact_kernel.contact_terms_kernel,
                   contact_kernel.contact_energy_only):
        assert kernel.signatures, kernel


def test_reproduce_writes_its_figures_in_the_formats_asked(tmp_path):
    result = CliRunner().invoke(main, ["reproduce", "--out", str(tmp_path), "--only", "fig5",
                                       "--format", "png,svg", "--quiet"])
    assert result.exit_code == 0, result.output
    # the panel and the study's own figures, each in both formats
    assert (tmp_path / "fig5.svg").read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "fig5.png").stat().st_size > 1000
    for name in ("landscape", "shapes"):
        assert (tmp_path / "fig5" / "bare" / f"{name}.svg").is_file()
