"""Hardening of the command line (issue 10): a clear answer to every input, bounded runs,
and output folders that never lie, even after SIGINT or SIGKILL at any moment.

Kill trials run ``python -m scaledskin`` in a subprocess and stop it at seeded random
moments; after each, the output folder must hold either the previous run's complete files
or this run's (each file whole under its final name, the summary listing exactly the study
files present), never a mix.
"""

import csv
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from scaledskin.face.cli import main
from scaledskin.face.io import STUDY_FILES, output_lock

pytestmark = pytest.mark.cli

ROOT = Path(__file__).resolve().parents[2]
STRIP = ROOT / "examples" / "paper_strip.toml"
EXPERIMENT = ROOT / "examples" / "paper_experiment.toml"
PNG_END = b"IEND\xaeB`\x82"  # the last chunk of every PNG file


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def cli(*args, **kwargs):
    return subprocess.Popen([sys.executable, "-m", "scaledskin.face.cli", *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kwargs)


# --- bounded runs ---------------------------------------------------------------------------

def test_max_seconds_ends_a_run_interrupted_with_what_it_reached(tmp_path):
    out = tmp_path / "o"
    result = run("compress", STRIP, "--to", "5", "--steps", "1000000", "--allow-large",
                 "--max-seconds", "0.5", "--out", out, "--quiet")
    assert result.exit_code == 130, result.stderr
    assert "time budget of 0.5 s spent" in result.stderr
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "interrupted"
    with (out / "compression.csv").open(encoding="utf-8") as handle:
        assert sum(1 for _ in handle) - 1 == summary["converged_states"] >= 1


def test_a_study_too_large_is_refused_before_any_file_with_the_way_to_lift_it(tmp_path):
    result = run("compress", STRIP, "--to", "5", "--steps", "10000000", "--out",
                 tmp_path / "o", "--quiet")
    assert result.exit_code == 2
    assert "too large" in result.stderr and "--allow-large" in result.stderr
    assert "--steps:" not in result.stderr  # not blamed on one option: the study's size
    assert not (tmp_path / "o").exists()


def test_a_study_whose_first_state_fails_says_so_without_a_traceback(tmp_path):
    # a bond layer 2e6 times stiffer in shear than in tension: no equilibrium at the start
    design = tmp_path / "stiff_bond.toml"
    design.write_text(EXPERIMENT.read_text(encoding="utf-8")
                      + "\n[bond]\nshear_modulus = 1e7\n", encoding="utf-8")
    result = run("compress", design, "--to", "1", "--steps", "5", "--out", tmp_path / "o",
                 "--quiet")
    assert result.exit_code == 1, result.stderr
    assert "no state" in result.stdout and "no equilibrium at the start" in result.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text(encoding="utf-8"))
    assert summary["converged_states"] == 0


def test_tex_specials_in_a_design_name_are_drawn_as_written(tmp_path):
    design = tmp_path / "$\\q$ strip.toml"
    design.write_text('name = "$\\\\q$ 50% #1 _x_ ^2 &"\n' + STRIP.read_text(encoding="utf-8"),
                      encoding="utf-8")
    result = run("compress", design, "--to", "1", "--steps", "5", "--out", tmp_path / "o",
                 "--quiet")
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "o" / "compression.png").read_bytes().endswith(PNG_END)


def test_a_busy_out_folder_is_refused(tmp_path):
    with output_lock(tmp_path / "o"):
        result = run("compress", STRIP, "--to", "1", "--steps", "5", "--out", tmp_path / "o",
                     "--quiet")
    assert result.exit_code == 2
    assert f"another scaledskin run (process {os.getpid()})" in result.stderr
    assert not (tmp_path / "o" / "summary.json").exists()


def test_a_full_disk_exits_4_and_says_so(tmp_path, monkeypatch):
    import errno

    import scaledskin.face.cli as cli_module

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(cli_module, "save", full)
    result = run("compress", STRIP, "--to", "1", "--steps", "5", "--out", tmp_path / "o",
                 "--quiet")
    assert result.exit_code == 4
    assert "No space left on device" in result.stderr and "Traceback" not in result.stderr


# --- folders that never lie -----------------------------------------------------------------

def _whole(path: Path) -> None:
    """A file under its final name is complete: JSON parses, CSV rows all have the header's
    width, a PNG ends with its IEND chunk."""
    data = path.read_bytes()
    if path.suffix == ".json":
        json.loads(data)
    elif path.suffix == ".csv":
        rows = list(csv.reader(data.decode("utf-8").splitlines()))
        assert rows and all(len(row) == len(rows[0]) for row in rows), path
    elif path.suffix == ".png":
        assert data.endswith(PNG_END), path


def check_folder(out: Path) -> str:
    """The invariants of an output folder after any kill; returns which run it shows."""
    if not out.exists():
        return "none"
    present = {p.name for p in out.iterdir() if p.name in STUDY_FILES}
    for name in present:
        _whole(out / name)
    if "summary.json" not in present:
        return "no summary"
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    # exactly this run's files beside its summary: none missing, none from another run
    assert present - {"summary.json"} == set(summary["files"]), (present, summary["files"])
    with (out / "compression.csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == summary["converged_states"]
    assert float(rows[-1]["delta_L"]) <= summary["study"]["to"] + 1e-9
    return f"to={summary['study']['to']:g} {summary['status']}"


PREVIOUS = ("compress", EXPERIMENT, "--to", "2", "--steps", "20", "--profile-at", "1",
            "--quiet")


def _kill_trial(tmp_path: Path, seed: int, signum: int, within: float) -> tuple[str, bool]:
    """Kill a run ``within`` a seeded fraction of a second after its write phase began
    (the previous run's summary removed: :func:`scaledskin.face.io._begin` removes it
    first), not at a moment of the clock: the compute phase's length varies with the
    machine. Returns what the folder shows, and whether the signal landed while the run
    was writing (alive, its own summary not yet there)."""
    out = tmp_path / f"o{seed}"
    assert run(*PREVIOUS, "--out", out).exit_code == 0
    proc = cli("compress", EXPERIMENT, "--to", "6", "--steps", "300", "--out", out, "--quiet")
    deadline = time.monotonic() + 120
    while (out / "summary.json").exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "the run never began to write"
        time.sleep(0.001)
    time.sleep(random.Random(seed).uniform(0.0, within))
    writing = proc.poll() is None and not (out / "summary.json").exists()
    proc.send_signal(signum)
    _, stderr = proc.communicate(timeout=120)
    assert "Traceback" not in stderr, stderr
    return check_folder(out), writing


@pytest.mark.parametrize("seed", [1, 2])
def test_sigkill_in_the_write_phase_leaves_no_lie_on_disk(tmp_path, seed):
    # within 20 ms of the write phase's start (it lasts about 0.9 s on 2 cores: the
    # figures): the kill lands mid-write, and the folder holds no summary (this run's is
    # written last, the previous run's went first) and only whole files
    shown, writing = _kill_trial(tmp_path, seed, signal.SIGKILL, 0.02)
    assert writing
    assert shown == "no summary"


def test_sigint_ends_interrupted_and_the_folder_shows_this_run(tmp_path):
    out = tmp_path / "o"
    assert run(*PREVIOUS, "--out", out).exit_code == 0
    lock = out / ".scaledskin.lock"
    assert not lock.exists()  # the previous run removed its own
    proc = cli("compress", EXPERIMENT, "--to", "6", "--steps", "100000", "--out", out,
               "--quiet")
    # the folder's lock is taken once the command has started and checked its input, with
    # its signal handlers in place: from then on a Ctrl-C is the study's to answer
    deadline = time.monotonic() + 60
    while not lock.exists() and proc.poll() is None:
        assert time.monotonic() < deadline, "the run never took its folder"
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert check_folder(out) == "to=6 interrupted"
    assert not (out / "curvature.csv").exists()  # the previous run's profile went with it


@pytest.mark.slow
def test_twenty_kills_at_random_moments_of_the_write_phase(tmp_path):
    # SIGINT is left to the test above, at a moment after start-up: during Python's own
    # imports (the first second) Ctrl-C ends in Python's KeyboardInterrupt traceback.
    # A kill within 0.8 s of the write phase's start may also come after its end (a whole
    # new folder): at least half must land inside it
    trials = [_kill_trial(tmp_path, seed, random.Random(seed).choice(
        [signal.SIGKILL, signal.SIGTERM]), 0.8) for seed in range(100, 120)]
    landed = sum(writing for _, writing in trials)
    shown = [s for s, _ in trials]
    print(f"\nkill trials: {landed} of {len(trials)} in the write phase; the folder showed",
          {s: shown.count(s) for s in set(shown)})
    assert landed >= len(trials) // 2
    # a kill mid-write never leaves the previous run's folder or a summary of this run's
    # half-written files (check_folder asserts the latter for every trial)
    assert not any(s.startswith("to=2") for s, writing in trials if writing)


def test_two_runs_into_one_folder_one_is_refused(tmp_path):
    out = tmp_path / "o"
    first = cli("compress", EXPERIMENT, "--to", "6", "--steps", "100000", "--out", out,
                "--quiet")
    try:
        lock = out / ".scaledskin.lock"
        deadline = time.monotonic() + 60
        while not lock.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        second = run("compress", STRIP, "--to", "1", "--steps", "5", "--out", out, "--quiet")
        assert second.exit_code == 2
        assert f"process {first.pid}" in second.stderr
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=120)
    assert check_folder(out) == "to=6 interrupted"
