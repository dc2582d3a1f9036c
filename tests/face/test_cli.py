"""The ``scaledskin`` command line: ``scaledskin compress DESIGN.toml --to D --steps N --out DIR``
and ``scaledskin landscape DESIGN.toml --out DIR``.

Most runs go through click's CliRunner (in process, fast); one goes through a subprocess to
prove ``python -m scaledskin.face.cli`` works as an entry point. The design is the paper's
bare strip (examples/paper_strip.toml), compressed to delta_L = 2 mm in 20 steps. A study
that does not end ``converged`` still writes its files and exits 1.
"""

import csv
import dataclasses
import enum
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import scaledskin
import scaledskin.face.cli as cli
from scaledskin.face.cli import main

pytestmark = pytest.mark.cli

ROOT = Path(__file__).resolve().parents[2]
STRIP = ROOT / "examples" / "paper_strip.toml"
TO, STEPS = 2.0, 20
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
# clamped-clamped Euler load of the strip: 4 pi^2 E I / L^2, I = w t^3 / 12 (mm, N, MPa)
EULER = 4 * math.pi**2 * 4.5 * (10.0 * 1.4**3 / 12) / 50.0**2


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def compress_args(design, out, to=TO, steps=STEPS, *extra):
    return ["compress", design, "--to", to, "--steps", steps, "--out", out, "--quiet", *extra]


@pytest.fixture(scope="module")
def strip_run(tmp_path_factory):
    """One CliRunner run on the bare strip, shared by the output checks."""
    out = tmp_path_factory.mktemp("strip")
    result = run(*compress_args(STRIP, out))
    return result, out


def read_csv(path):
    with path.open(newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    return rows[0], [[float(v) for v in row] for row in rows[1:]]


# --- a successful run --------------------------------------------------------------------------


def test_compress_succeeds(strip_run):
    result, out = strip_run
    assert result.exit_code == 0, result.output + result.stderr
    assert result.stdout.startswith("converged: ")
    assert "F_cr = 0.16" in result.stdout
    assert str(out) in result.stdout
    assert result.stderr == ""


def test_compression_csv(strip_run):
    _, out = strip_run
    header, rows = read_csv(out / "compression.csv")
    assert {"delta_L", "F_L", "U", "y_mid", "delta_L_star", "F_L_star"} <= set(header)
    assert len(set(header)) == len(header)
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    # one row per converged state, from delta_L = 0 to --to
    assert len(rows) == summary["converged_states"]
    # the bare strip's compression needs no cut: exactly the requested steps and the start
    assert summary["step_cuts"] == 0
    assert len(rows) == STEPS + 1
    assert all(len(row) == len(header) for row in rows)
    col = {name: [row[i] for row in rows] for i, name in enumerate(header)}
    assert col["delta_L"][0] == 0.0
    assert col["F_L"][0] == pytest.approx(0.0, abs=1e-12)
    assert col["delta_L"][-1] == pytest.approx(TO)
    assert all(b > a for a, b in zip(col["delta_L"], col["delta_L"][1:], strict=False))
    for d, d_star in zip(col["delta_L"], col["delta_L_star"], strict=True):
        assert d_star == pytest.approx(d / 50.0, abs=1e-12)
    ei = 4.5 * 10.0 * 1.4**3 / 12
    for f, f_star in zip(col["F_L"], col["F_L_star"], strict=True):
        assert f_star == pytest.approx(f * 50.0**2 / ei, rel=1e-9, abs=1e-9)
    assert all(math.isfinite(v) for row in rows for v in row)
    # past buckling the strip has bowed out
    assert abs(col["y_mid"][-1]) > 1.0


def test_summary_json(strip_run):
    _, out = strip_run
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "converged"
    assert summary["software"]["name"] == "scaledskin"
    assert summary["software"]["version"] == scaledskin.__version__
    assert summary["design"]["name"] == "paper_strip"
    assert scaledskin.design_from_dict(summary["design"]) == scaledskin.load_design(STRIP)
    assert summary["study"]["to"] == TO and summary["study"]["steps"] == STEPS
    assert summary["euler_load"] == pytest.approx(EULER, rel=1e-12)
    assert EULER == pytest.approx(0.1625, abs=5e-4)
    assert summary["F_cr"] == pytest.approx(EULER, rel=0.01)
    assert summary["final"]["delta_L"] == pytest.approx(TO)


@pytest.mark.parametrize("name", ["compression.png", "shapes.png"])
def test_figures_are_png(strip_run, name):
    _, out = strip_run
    data = (out / name).read_bytes()
    assert len(data) > 1000
    assert data.startswith(PNG_MAGIC)


def test_same_command_twice_gives_identical_csv(strip_run, tmp_path):
    _, first = strip_run
    result = run(*compress_args(STRIP, tmp_path / "again"))
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "again" / "compression.csv").read_bytes() == (
        first / "compression.csv").read_bytes()


def test_progress_bar_run_without_quiet(tmp_path):
    args = ["compress", STRIP, "--to", 0.5, "--steps", 5, "--out", tmp_path / "o"]
    result = run(*args)
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "o" / "compression.csv").is_file()


def test_module_entry_point_in_a_subprocess(tmp_path):
    out = tmp_path / "sub"
    proc = subprocess.run(
        [sys.executable, "-m", "scaledskin.face.cli",
         *map(str, compress_args(STRIP, out, 0.5, 5))],
        capture_output=True, text=True, timeout=120, check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("converged: ")
    for name in ("compression.csv", "summary.json", "compression.png", "shapes.png"):
        assert (out / name).stat().st_size > 0
    _, rows = read_csv(out / "compression.csv")
    assert len(rows) >= 6 and rows[0][0] == 0.0


# --- errors ------------------------------------------------------------------------------------


BAD_DESIGNS = {
    "typo": ("[membrane]\nlength = 50.0\nthicknes = 1.4\nwidth = 10.0\nmodulus = 4.5\n",
             ["unknown key `membrane.thicknes`", "`membrane.thickness` is missing"]),
    "negative": ("[membrane]\nlength = -50.0\nthickness = 1.4\nwidth = 10.0\nmodulus = 4.5\n",
                 ["`membrane.length` = -50.0", "positive"]),
    "nan": ("[membrane]\nlength = 50.0\nthickness = 1.4\nwidth = 10.0\nmodulus = nan\n",
            ["`membrane.modulus` = nan", "finite"]),
    "not_toml": ("[membrane\nlength = 50.0\n", ["not valid TOML"]),
}


@pytest.mark.parametrize("case", sorted(BAD_DESIGNS))
def test_bad_design_file(tmp_path, case):
    text, fragments = BAD_DESIGNS[case]
    path = tmp_path / f"{case}.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    result = run(*compress_args(path, out))
    assert result.exit_code != 0
    assert result.stderr.startswith(f"scaledskin: {path}")
    for fragment in fragments:
        assert fragment in result.stderr
    assert result.stdout == ""
    assert not out.exists()


def test_missing_design_file(tmp_path):
    path = tmp_path / "missing.toml"
    result = run(*compress_args(path, tmp_path / "out"))
    assert result.exit_code != 0
    assert str(path) in result.stderr
    assert "cannot read the design file" in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("to", ["-2", "0", "60", "nan", "inf"])
def test_bad_end_shortening(tmp_path, to):
    result = run("compress", STRIP, "--to", to, "--steps", STEPS, "--out", tmp_path / "out")
    assert result.exit_code != 0
    assert "end shortening `to`" in result.stderr
    assert "must be a positive number below the membrane length 50" in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--to", "abc", "--steps", "5"], "'--to'"),
        (["--to", "2", "--steps", "0"], "'--steps'"),
        (["--steps", "5"], "--to"),
    ],
)
def test_bad_options_are_usage_errors(tmp_path, args, fragment):
    result = run("compress", STRIP, *args, "--out", tmp_path / "out")
    assert result.exit_code == 2
    assert fragment in result.stderr


def test_version():
    result = run("--version")
    assert result.exit_code == 0
    assert result.stdout.strip() == f"scaledskin, version {scaledskin.__version__}"


def test_help_lists_compress():
    result = run("--help")
    assert result.exit_code == 0
    assert "compress" in result.stdout


# --- a study that stops: files written, status printed, exit 1 ---------------------------------


class Status(enum.StrEnum):
    """Stands in for the coming result status enum: the CLI and the files take either."""

    CONVERGED = "converged"
    DIVERGED = "diverged"
    JAMMED = "jammed"
    INTERRUPTED = "interrupted"


@pytest.mark.parametrize("status", ["diverged", Status.DIVERGED])
def test_compression_that_stops_writes_its_files_and_exits_1(tmp_path, monkeypatch, status):
    real = cli.compress

    def stopping(*args, **kwargs):
        result = real(*args, **kwargs)
        return dataclasses.replace(result, status=status, message="Newton failed at 0.4")

    monkeypatch.setattr(cli, "compress", stopping)
    out = tmp_path / "o"
    result = run(*compress_args(STRIP, out, 0.5, 5))
    assert result.exit_code == 1
    assert result.stdout.startswith("diverged: ")
    assert "compression stopped early (diverged): Newton failed at 0.4" in result.stderr
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "diverged"
    assert (out / "compression.csv").is_file() and (out / "compression.png").is_file()


def test_converged_enum_status_exits_0(tmp_path, monkeypatch):
    real = cli.compress
    monkeypatch.setattr(cli, "compress", lambda *a, **k: dataclasses.replace(
        real(*a, **k), status=Status.CONVERGED))
    result = run(*compress_args(STRIP, tmp_path / "o", 0.5, 5))
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith("converged: ")
    summary = json.loads((tmp_path / "o" / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "converged"


# --- landscape ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("landscape") / "out"
    run = CliRunner().invoke(main, ["landscape", str(STRIP), "--out", str(out),
                                    "--steps", "60"], catch_exceptions=False)
    return run, out


def test_cli_landscape_writes_its_files(cli_run):
    run, out = cli_run
    assert run.exit_code == 0, run.output + run.stderr
    assert run.stdout.startswith("converged: modes I at")
    with open(out / "landscape.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert rows
    for column in ("delta_T_star", "F_T_star", "U_star", "n_contacts"):
        assert column in rows[0]
    t = np.array([float(r["delta_T_star"]) for r in rows])
    assert np.all(np.diff(t) > 0)
    summary = json.loads((out / "modes.json").read_text())
    assert summary["jammed"] is False
    assert summary["status"] == "converged"
    kinds = [m["kind"] for m in summary["modes"]]
    assert kinds == ["I", "II", "I"]
    for mode in summary["modes"]:
        for key in ("kind", "delta_T_star", "U_star", "stable", "barriers"):
            assert key in mode
    assert [m["stable"] for m in summary["modes"]] == [True, False, True]
    assert isinstance(summary["bifurcations"], list) and summary["bifurcations"]
    for bifurcation in summary["bifurcations"]:
        assert isinstance(bifurcation["delta_T_star"], float)
    for figure in ("landscape.png", "shapes.png"):
        assert (out / figure).read_bytes()[:8] == PNG_MAGIC


def test_cli_rejects_a_bad_end_shortening(tmp_path):
    run = CliRunner().invoke(main, ["landscape", str(STRIP), "--out", str(tmp_path / "o"),
                                    "--end-shortening-star", "0.9"], catch_exceptions=False)
    assert run.exit_code != 0
    assert "--end-shortening-star" in run.stderr
    assert "0.9" in run.stderr and "0.5)" in run.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("status, code", [("stopped", 1), (Status.DIVERGED, 1),
                                          (Status.INTERRUPTED, 130)])
def test_landscape_that_stops_writes_its_files_and_exits_by_status(tmp_path, monkeypatch,
                                                                   status, code):
    """A landscape that stops early writes its files and exits 1 (130 when interrupted),
    whatever its status is called."""
    import scaledskin.studies.landscape as study

    real = study.landscape

    def stopping(*args, **kwargs):
        result = real(*args, **kwargs)
        return dataclasses.replace(result, status=status, jammed=True,
                                   message="membrane strain beyond its limit")

    monkeypatch.setattr(study, "landscape", stopping)
    out = tmp_path / "o"
    run = CliRunner().invoke(main, ["landscape", str(STRIP), "--out", str(out), "--steps", "16",
                                    "--quiet"], catch_exceptions=False)
    assert run.exit_code == code
    assert run.stdout.startswith(f"{status} (jammed): modes ")
    assert (f"landscape stopped early ({status}): membrane strain beyond its limit"
            in run.stderr)
    summary = json.loads((out / "modes.json").read_text(encoding="utf-8"))
    assert summary["status"] == str(status) and summary["jammed"] is True
    assert (out / "landscape.csv").is_file() and (out / "landscape.png").is_file()


def test_landscape_whose_probe_jams_writes_its_files_and_exits_0(tmp_path):
    """A real jam: with the membrane strain limit lowered to 0.4 % the bare strip's probe
    (0.56 % at its first step across) stops at the first state beyond it. A jam is a verdict
    on the design, not a failure: exit 0, with a note on stderr."""
    design = tmp_path / "strict.toml"
    design.write_text(STRIP.read_text(encoding="utf-8")
                      + "\n[limits]\nmembrane_strain = 0.004\n", encoding="utf-8")
    out = tmp_path / "o"
    run = CliRunner().invoke(main, ["landscape", str(design), "--out", str(out), "--steps", "16",
                                    "--quiet"], catch_exceptions=False)
    assert run.exit_code == 0, run.output
    status = run.stdout.split(":", 1)[0]
    assert status == "jammed" and "(jammed)" not in run.stdout  # said once, not twice
    assert run.stderr.startswith("scaledskin: landscape jammed, a verdict on the design: ")
    summary = json.loads((out / "modes.json").read_text(encoding="utf-8"))
    assert summary["jammed"] is True and summary["status"] == status
    jam = summary["jam"]
    assert jam["limit"] == "membrane_strain" and jam["value"] > 0.004
    assert set(jam) == {"limit", "value", "reason", "delta_T_star", "F_T_star", "U_star"}
    _, rows = read_csv(out / "landscape.csv")
    assert rows and all(len(row) == 5 for row in rows)
    assert (out / "landscape.png").read_bytes()[:8] == PNG_MAGIC


def test_an_internal_error_is_not_blamed_on_an_option(tmp_path, monkeypatch):
    """A bug inside the study exits 3 and says so, instead of blaming --to/--steps."""
    import scaledskin.face.cli as cli_module

    def broken(*args, **kwargs):
        raise ValueError("an internal inconsistency")

    monkeypatch.setattr(cli_module, "compress", broken)
    result = run("compress", STRIP, "--to", "2", "--steps", "5", "--out", tmp_path / "o")
    assert result.exit_code == 3
    assert "internal error while computing the compression" in result.stderr
    assert "--to" not in result.stderr


def test_an_out_folder_that_cannot_be_written_is_refused_before_computing(tmp_path):
    (tmp_path / "afile").write_text("x", encoding="utf-8")
    for out in (tmp_path / "afile", tmp_path / "afile" / "sub", Path("/")):
        result = run("compress", STRIP, "--to", "2", "--steps", "5", "--out", out)
        assert result.exit_code == 2, out
        assert "--out" in result.stderr


@pytest.mark.slow  # the same handler as Ctrl-C, which tests/face/test_cli_hardening.py runs
def test_sigterm_ends_a_compression_as_interrupted_with_its_files(tmp_path):
    """SIGTERM (a scheduler's kill, a closed terminal) is Ctrl-C: the study ends
    ``interrupted``, what was reached is written, the exit code is 130."""
    import signal
    import time

    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "scaledskin.face.cli", "compress",
                             str(ROOT / "examples" / "paper_experiment.toml"), "--to", "6",
                             "--steps", "100000", "--out", str(out), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # the folder's lock is taken with the signal handlers in place, as the study starts
    deadline = time.monotonic() + 60
    while not (out / ".scaledskin.lock").exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "the run never took its folder"
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "interrupted"
    assert summary["converged_states"] >= 1
    assert (out / "compression.csv").is_file()


def test_python_dash_m_scaledskin_is_the_command():
    run_ = subprocess.run([sys.executable, "-m", "scaledskin", "--version"],
                          capture_output=True, text=True, timeout=120)
    assert run_.returncode == 0 and run_.stdout.startswith("scaledskin, version ")


def test_format_writes_the_figures_in_each_format_and_refuses_an_unknown_one(tmp_path):
    out = tmp_path / "o"
    run_ = CliRunner().invoke(main, ["compress", str(STRIP), "--to", "1", "--steps", "4",
                                     "--out", str(out), "--format", "png,svg", "--quiet"])
    assert run_.exit_code == 0, run_.output
    assert (out / "compression.svg").is_file() and (out / "compression.png").is_file()
    assert not (out / "compression.pdf").exists()
    bad = CliRunner().invoke(main, ["compress", str(STRIP), "--to", "1", "--steps", "4",
                                    "--out", str(tmp_path / "p"), "--format", "gif"])
    assert bad.exit_code == 2 and "choose from png, svg, pdf" in bad.output
    assert not (tmp_path / "p").exists()  # refused before anything ran


# --- bend ------------------------------------------------------------------------------------


def test_bend_writes_its_files_and_names_its_lock(tmp_path):
    design = ROOT / "examples" / "paper_experiment.toml"
    result = run("bend", design, "--to-curvature", 0.03, "--steps", 30, "--out", tmp_path,
                 "--quiet")
    assert result.exit_code == 0, result.output  # jammed (a verdict) exits 0
    assert "locks at kappa = 0.02" in result.output
    summary = json.loads((tmp_path / "bending.json").read_text())
    assert summary["study"]["kind"] == "bend" and summary["status"] == "jammed"
    # the closed form of the paper's experiment: 7 gaps of 0.5 mm, each closing at
    # d / (t + t_m / 2) = 0.15625 rad, over L_m = 50 mm
    assert summary["locking_kappa"] == pytest.approx(7 * 0.5 / 3.2 / 50.0, rel=0.02)
    assert set(summary["files"]) <= {p.name for p in tmp_path.iterdir()}


def test_bend_names_its_own_option_in_an_argument_error(tmp_path):
    design = ROOT / "examples" / "paper_experiment.toml"
    result = run("bend", design, "--to-curvature", 0, "--out", tmp_path, "--quiet")
    assert result.exit_code == 2 and "--to-curvature:" in result.output
    assert not any(tmp_path.iterdir())  # nothing written before the check


def test_a_cycle_loads_unloads_and_reports_its_dissipation(tmp_path):
    """--cycle on bend and compress: back to the start in as many steps, the energy the
    cycle dissipated in the closing line and the summary, the balance columns in the
    table. The paper's frictionless experiment dissipates nothing."""
    design = ROOT / "examples" / "paper_experiment.toml"
    bent = run("bend", design, "--to-curvature", 0.015, "--steps", 6, "--cycle", "--out",
               tmp_path / "bend", "--quiet")
    assert bent.exit_code == 0, bent.output
    assert "dissipated 0 N mm over the cycle" in bent.output
    summary = json.loads((tmp_path / "bend" / "bending.json").read_text())
    assert summary["study"]["cycle"] is True and summary["dissipated_per_cycle"] == 0.0
    with open(tmp_path / "bend" / "bending.csv") as table:
        rows = list(csv.DictReader(table))
    assert float(rows[-1]["kappa"]) == 0.0 and {"W", "D", "balance"} <= set(rows[0])
    pressed = run(*compress_args(STRIP, tmp_path / "compress", 1.0, 10, "--cycle"))
    assert pressed.exit_code == 0, pressed.output
    assert "over the cycle" in pressed.output
    summary = json.loads((tmp_path / "compress" / "summary.json").read_text())
    assert summary["study"]["cycle"] is True and summary["dissipated_per_cycle"] == 0.0
    assert summary["work_quadrature"] == "adaptive" and summary["released_per_cycle"] == 0.0
    back = scaledskin.load_result(tmp_path / "compress")
    assert back.work_quadrature == "adaptive" and back.released_column.shape == back.work.shape


def test_periodic_bends_the_endless_chain_by_its_cell_and_reads_back(tmp_path):
    """--periodic: the cell's run, its pitch in the closing line and the summary, the
    next cell's scale named in contacts.csv, and the result read back as the run made it."""
    design = ROOT / "examples" / "imbricated_chain.toml"
    bent = run("bend", design, "--to-curvature", 0.06, "--steps", 10, "--periodic", "--out",
               tmp_path / "cell", "--quiet")
    assert bent.exit_code == 0, bent.output
    assert "periodic cell, pitch 2 mm" in bent.output
    summary = json.loads((tmp_path / "cell" / "bending.json").read_text())
    assert summary["study"]["periodic"] is True and summary["study"]["pitch"] == 2.0
    with open(tmp_path / "cell" / "contacts.csv") as table:
        rows = list(csv.DictReader(table))
    assert rows and {r["scale_b"] for r in rows} == {"next_1"}
    back = scaledskin.load_result(tmp_path / "cell")
    assert back.periodic and back.pitch == 2.0
    assert back.moment[-1] == pytest.approx(summary["final"]["M"])
    assert back.n_scale_contacts[-1] > 0


def test_periodic_refuses_a_design_that_is_no_chain(tmp_path):
    bent = run("bend", STRIP, "--to-curvature", 0.01, "--periodic", "--out",
               tmp_path / "cell", "--quiet")
    assert bent.exit_code != 0 and "--periodic" in bent.output
    assert "chain" in bent.output and not (tmp_path / "cell").exists()


def test_a_landscape_cycle_writes_its_loop_and_reads_it_back(tmp_path):
    """landscape --cycle: the loop's line, loop.csv, loop.png and the summary's loop, read
    back by load_result as the run made it."""
    design = tmp_path / "three.toml"
    design.write_text(
        '[membrane]\nlength = 50.0\nthickness = 1.4\nwidth = 10.0\nmodulus = 4.5\n'
        '[[scales]]\nface = "both"\ncount = 3\nthickness = 1.5\ngap = 2.0\n'
        'contact_modulus = 3000.0\n[limits]\nmembrane_strain = inf\nbond_stress_star = inf\n')
    probed = run("landscape", design, "--steps", 40, "--cycle", "--out", tmp_path / "loop",
                 "--quiet")
    assert probed.exit_code == 0, probed.output
    assert "the loop converged, dissipated 0 N mm" in probed.output
    folder = tmp_path / "loop"
    assert (folder / "loop.csv").is_file() and (folder / "loop.png").is_file()
    summary = json.loads((folder / "modes.json").read_text())
    assert summary["loop"]["dissipated_per_cycle"] == 0.0
    assert {"loop.csv", "loop.png"} <= set(summary["files"])
    back = scaledskin.load_result(folder)
    assert back.cycle and len(back.loop.work) == summary["loop"]["states"]
    assert back.loop.work[-1] == pytest.approx(summary["loop"]["work_per_cycle"], rel=1e-9)
    # the loop's work integrated between its states, the energy its snaps released (the
    # line, the summary, loop.csv's R read back)
    assert summary["loop"]["work_quadrature"] == back.loop.work_quadrature == "adaptive"
    assert "in snaps" in probed.output and summary["loop"]["jumps"]
    assert back.loop.released_per_cycle == pytest.approx(
        summary["loop"]["released_per_cycle"], rel=1e-9)
    assert back.loop.jumps == tuple((j["delta_T_star"], j["released"])
                                    for j in summary["loop"]["jumps"])
