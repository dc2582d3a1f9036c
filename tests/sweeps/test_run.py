"""Sweeps that lose nothing (:mod:`scaledskin.sweeps.run`): killed with SIGKILL at random
moments and restarted, a sweep ends with exactly the rows of an uninterrupted run; local
worker processes give the rows of the in-process path; a restart computes only what is
missing."""

import hashlib
import os
import random
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from scaledskin.sweeps import load_sweep, open_store, sweep
from scaledskin.sweeps.store import StoreBusy
from sweep_files import stored_count, write_sweep

pytestmark = pytest.mark.integration

#: 40 designs of the both-faces family, about 25 ms each
KILL_GRID = """
t_star = [0.02, 0.03, 0.04, 0.05]
d_star = { from = 0.02, to = 0.08, num = 5 }
count = [2, 3]
"""


def _digest(curves: dict) -> str:
    """The curves of a design as one hash of their arrays (names, dtypes, shapes, bytes)."""
    h = hashlib.sha256()
    for name in sorted(curves):
        a = np.ascontiguousarray(curves[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _rows(store_path):
    """Every row, without the columns that vary from run to run (``*_seconds``), with the
    design's curves (the store's second table) as a digest: a commit that wrote its row
    but not its curves, or other curves, differs."""
    with open_store(store_path) as store:
        return [{**{k: v for k, v in r.items() if not k.endswith("_seconds")},
                 "curves": _digest(store.curves(r["id"]))} for r in store.records()]


def _cli(*args):
    return [sys.executable, "-m", "scaledskin.face.cli", *map(str, args)]


@pytest.mark.slow  # 60 s on 2 cores since issue 17 (its killed designs pass folds now)
def test_a_sweep_killed_three_times_ends_with_the_rows_of_one_run(tmp_path):
    path = write_sweep(tmp_path, KILL_GRID)
    reference = tmp_path / "reference.sqlite"
    sweep(load_sweep(path), reference, workers=0)
    expected = _rows(reference)
    assert len(expected) == 40

    store = tmp_path / "killed.sqlite"
    # random moments (the same in every run of the test): once the store holds a random
    # number of rows, after a random further delay, so a kill lands while a design is being
    # computed, sent back or committed
    rng = random.Random(20261215)
    counts = []
    for low, high in ((2, 10), (14, 22), (26, 34)):
        target, extra = rng.randint(low, high), rng.uniform(0.0, 0.06)
        proc = subprocess.Popen(_cli("sweep", path, "--out", store, "--workers", 1, "--quiet"),
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 60
        while stored_count(store) < target and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(extra)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        rows = _rows(store)  # whatever the moment, what is there reads back whole
        ids = [r["id"] for r in rows]
        assert len(ids) == len(set(ids))
        assert all(r in expected for r in rows)
        counts.append(len(rows))
    assert counts == sorted(counts)  # nothing committed is ever lost
    assert 0 < counts[0] and counts[-1] < 40  # the kills fell inside the sweep
    print("rows after each kill:", counts)
    done = subprocess.run(_cli("sweep", path, "--out", store, "--workers", 1, "--quiet"),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{40 - (counts[-1] if counts else 0)} computed" in done.stdout
    assert _rows(store) == expected


def test_local_workers_give_the_rows_of_the_in_process_path(tmp_path):
    path = write_sweep(tmp_path, 't_star = [0.02, 0.04]\nd_star = [0.03, 0.05]\n'
                                 'count = [3, 20]\n')
    spec = load_sweep(path)
    a, b = tmp_path / "a.sqlite", tmp_path / "b.sqlite"
    first = sweep(spec, a, workers=0)
    sweep(spec, b, workers=2)
    assert first.designs == 8 and first.computed == 8
    assert first.failed == 2  # 20 scales do not fit at d* = 0.05: invalid, recorded
    assert _rows(a) == _rows(b)


def test_a_restart_computes_only_what_is_missing(tmp_path):
    small = write_sweep(tmp_path, "t_star = [0.02, 0.04]\ncount = [3]\n", name="small")
    big = write_sweep(tmp_path, "t_star = [0.02, 0.04, 0.06]\ncount = [3]\n", name="big")
    store = tmp_path / "s.sqlite"
    seen = []
    sweep(load_sweep(small), store, workers=0)
    summary = sweep(load_sweep(big), store, workers=0,
                    progress=lambda p: seen.append((p.done, p.total, p.last_status)))
    assert (summary.skipped, summary.computed) == (2, 1)
    assert [(d, t) for d, t, _ in seen] == [(1, 1)]
    assert seen[0][2] in ("converged", "jammed")  # t* = 0.06 jams in this model (P10)
    again = sweep(load_sweep(big), store, workers=0)
    assert (again.skipped, again.computed) == (3, 0)


def test_two_sweeps_into_one_store_at_once_refuse_clearly(tmp_path):
    path = write_sweep(tmp_path, "count = [3]\n")
    store = tmp_path / "s.sqlite"
    with open_store(store, create=True) as held, held.lock():
        with pytest.raises(StoreBusy, match=f"pid {os.getpid()}"):
            sweep(load_sweep(path), store, workers=0)


#: the sweep command, with the store's seam set: at the N-th commit (N from the
#: environment), between the row's write and the curves', it marks a file and waits
INSIDE_PUT_RUNNER = """
import os, sys, time
import scaledskin.sweeps.store as store
seen = []
def inside(design_id):
    seen.append(design_id)
    if len(seen) == int(os.environ["KILL_AT_PUT"]):
        open(os.environ["KILL_MARK"], "w").write(design_id)
        time.sleep(60)
store.INSIDE_PUT = inside
from scaledskin.face.cli import main
sys.argv[0] = "scaledskin"
main()
"""


@pytest.mark.parametrize("at", [pytest.param(1, marks=pytest.mark.slow), 7])
def test_a_kill_inside_a_commit_leaves_neither_half_of_it(kill_grid, tmp_path, at):
    # synchronised on the transaction (a kill at a random moment lands there about 3 % of
    # the time): the row is written, the curves are not; SIGKILL; the store must hold
    # neither (one transaction). (A restart completing the rows: the Ctrl-C tests.)
    path, expected = kill_grid
    store, mark = tmp_path / "s.sqlite", tmp_path / "mark"
    env = {**os.environ, "KILL_AT_PUT": str(at), "KILL_MARK": str(mark)}
    proc = subprocess.Popen([sys.executable, "-c", INSIDE_PUT_RUNNER, "sweep", str(path),
                             "--out", str(store), "--workers", "0", "--quiet"], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not mark.exists() and proc.poll() is None:
        assert time.monotonic() < deadline
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    killed = mark.read_text()
    rows = _rows(store)  # every row read back has its curves (the digest reads them)
    assert len(rows) == at - 1
    assert killed not in {r["id"] for r in rows}
    assert all(r in expected for r in rows)


@pytest.fixture(scope="module")
def kill_grid(tmp_path_factory):
    """The 40-design grid and the rows of one uninterrupted in-process run of it."""
    folder = tmp_path_factory.mktemp("kill_grid")
    path = write_sweep(folder, KILL_GRID)
    reference = folder / "reference.sqlite"
    sweep(load_sweep(path), reference, workers=0)
    return path, _rows(reference)


def test_ctrl_c_between_designs_stops_the_sweep_and_stores_only_what_finished(
        kill_grid, tmp_path):
    # the progress callback runs after each commit: a SIGINT sent there arrives between
    # two designs; the sweep must stop there (before, it went on with the next design)
    path, expected = kill_grid
    store = tmp_path / "s.sqlite"

    def after(progress):
        if progress.done == 2:
            os.kill(os.getpid(), signal.SIGINT)

    before = signal.getsignal(signal.SIGINT)  # another test's command may have set one
    with pytest.raises(KeyboardInterrupt) as stopped:
        sweep(load_sweep(path), store, workers=0, progress=after)
    assert (stopped.value.computed, stopped.value.todo) == (2, 40)
    rows = _rows(store)
    assert {r["id"] for r in rows} == {p.id for p in load_sweep(path).points()[:2]}
    assert all(r in expected for r in rows)
    # the sweep's handlers are gone with it
    assert signal.getsignal(signal.SIGINT) is before


def test_ctrl_c_inside_a_design_stores_nothing_of_it(kill_grid, tmp_path):
    # a SIGINT landing while a study runs (from another thread, as a terminal's would):
    # the study ends at its next step and its row, `interrupted`, is not stored
    path, expected = kill_grid
    store = tmp_path / "s.sqlite"
    started = threading.Event()
    import scaledskin.sweeps.workers as workers

    real = workers.compute

    def compute(task):
        started.set()
        return real(task)

    def send():
        started.wait(30)
        time.sleep(0.01)
        os.kill(os.getpid(), signal.SIGINT)

    sender = threading.Thread(target=send)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(workers, "compute", compute)
        sender.start()
        with pytest.raises(KeyboardInterrupt):
            sweep(load_sweep(path), store, workers=0)
    sender.join()
    rows = _rows(store)
    assert len(rows) < 40
    assert all(r in expected for r in rows)  # no `interrupted` or `error` row


def _ctrl_c_and_restart(path, expected, store, workers, target, extra, sig=signal.SIGINT):
    """Start the sweep command, send ``sig`` once ``target`` rows are stored and ``extra``
    seconds more have passed; then restart it. Returns the rows after the stop."""
    # its own session: Ctrl-C at a terminal signals the whole process group (the workers
    # too), as killpg does here; SIGTERM, as `kill` sends it, reaches the sweep alone
    proc = subprocess.Popen(_cli("sweep", path, "--out", store, "--workers", workers,
                                 "--quiet"), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)
    deadline = time.monotonic() + 90
    while stored_count(store) < target and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.005)
    time.sleep(extra)
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, (out, err)
    assert "interrupted" in err
    stopped = _rows(store)
    assert 0 < len(stopped) < 40  # the signal fell inside the sweep
    assert all(r in expected for r in stopped)  # no `interrupted` or `error` row, no other
    done = subprocess.run(_cli("sweep", path, "--out", store, "--workers", workers,
                               "--quiet"), capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    assert f"{40 - len(stopped)} computed" in done.stdout  # nothing dropped
    assert _rows(store) == expected
    return stopped


#: three seeded moments: a number of stored rows, then a delay (s) within a design
MOMENTS = [(t, round(random.Random(20261221 + t).uniform(0.0, 0.05), 4))
           for t in (3, 17, 31)]


# the default run: the first moment in process (where the sweep used to carry on past a
# Ctrl-C); the slow set: every moment, in process and with two workers
@pytest.mark.parametrize("workers", [0, pytest.param(2, marks=pytest.mark.slow)])
@pytest.mark.parametrize("moment", [MOMENTS[0], pytest.param(MOMENTS[1], marks=pytest.mark.slow),
                                    pytest.param(MOMENTS[2], marks=pytest.mark.slow)])
def test_ctrl_c_exits_130_and_a_restart_gives_the_rows_of_one_run(kill_grid, tmp_path,
                                                                   workers, moment):
    path, expected = kill_grid
    _ctrl_c_and_restart(path, expected, tmp_path / "s.sqlite", workers, *moment)


@pytest.mark.slow
@pytest.mark.parametrize("workers", [0, 2])
def test_sigterm_stops_a_sweep_as_ctrl_c_does(kill_grid, tmp_path, workers):
    path, expected = kill_grid
    _ctrl_c_and_restart(path, expected, tmp_path / "s.sqlite", workers, 5, 0.01,
                        signal.SIGTERM)


def test_workers_exit_when_the_sweep_is_killed(tmp_path):
    # a SIGKILL-ed sweep leaves no worker computing on (each watches its parent)
    psutil = pytest.importorskip("psutil")
    path = write_sweep(tmp_path, KILL_GRID)
    store = tmp_path / "s.sqlite"
    proc = subprocess.Popen(_cli("sweep", path, "--out", store, "--workers", 2, "--quiet"),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while stored_count(store) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    children = psutil.Process(proc.pid).children(recursive=True)
    assert children  # the worker processes
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    gone, alive = psutil.wait_procs(children, timeout=10)
    assert not alive, [p.cmdline() for p in alive]
