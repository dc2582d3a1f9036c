"""The same rows through a ``dask.distributed`` cluster (``--scheduler``) as through the
local path: a LocalCluster started here, the sweep sent to it by the command line; a
cluster of worker processes that loses one worker (the rows are still the local ones) or
goes away altogether (the sweep stops, exit 2, with what finished stored)."""

import subprocess
import sys
import time

import pytest

from scaledskin.sweeps import load_sweep, open_store, sweep
from sweep_files import stored_count, write_sweep

pytestmark = pytest.mark.integration

distributed = pytest.importorskip("distributed")


def _rows(store_path):
    with open_store(store_path) as store:
        return [{k: v for k, v in r.items() if not k.endswith("_seconds")}
                for r in store.records()]


@pytest.fixture
def cluster():
    # a scheduler and one single-threaded worker in this process, on a TCP port
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as local:
        yield local


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
@pytest.mark.filterwarnings("ignore::ResourceWarning")
def test_a_sweep_through_the_scheduler_gives_the_local_rows(tmp_path, cluster):
    path = write_sweep(tmp_path, "t_star = [0.02, 0.04]\nd_star = [0.03, 0.05]\n"
                                 "count = [3, 20]\n")
    local = tmp_path / "local.sqlite"
    sweep(load_sweep(path), local, workers=0)
    remote = tmp_path / "dask.sqlite"
    done = subprocess.run([sys.executable, "-m", "scaledskin.face.cli", "sweep", str(path),
                           "--out", str(remote), "--scheduler", cluster.scheduler_address,
                           "--quiet"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "8 computed (2 failed)" in done.stdout
    assert cluster.scheduler_address in done.stderr  # it said where the designs went
    assert _rows(remote) == _rows(local)


def test_an_unreachable_scheduler_is_a_clear_error(monkeypatch):
    from scaledskin.sweeps import workers

    monkeypatch.setattr(workers, "CONNECT_TIMEOUT", 1.0)
    with pytest.raises(RuntimeError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        workers.DaskCluster("tcp://127.0.0.1:9")


#: 16 quick designs (compressions of the both-faces family, about 0.1 s each)
GRID = "t_star = [0.02, 0.03, 0.04, 0.05]\nd_star = [0.04, 0.06]\ncount = [2, 3]\n"
COMPRESS = '\n[study]\nkind = "compress"\nto_star = 0.02\nsteps = 20\n'


def _sweep_started(path, remote, cluster, rows: int = 2):
    """The sweep command sent to ``cluster``, once ``rows`` designs are stored."""
    proc = subprocess.Popen([sys.executable, "-m", "scaledskin.face.cli", "sweep", str(path),
                             "--out", str(remote), "--scheduler", cluster.scheduler_address,
                             "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    while stored_count(remote) < rows and proc.poll() is None:
        time.sleep(0.01)
    return proc


def _process_cluster():
    # worker processes under nannies, as a real cluster has: one can die or be lost
    return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                    protocol="tcp", host="127.0.0.1", dashboard_address=None)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
@pytest.mark.filterwarnings("ignore::ResourceWarning")
def test_a_worker_killed_mid_sweep_is_replaced_and_the_rows_are_the_local_ones(tmp_path):
    psutil = pytest.importorskip("psutil")
    path = write_sweep(tmp_path, GRID, study=COMPRESS)
    local = tmp_path / "local.sqlite"
    sweep(load_sweep(path), local, workers=0)
    remote = tmp_path / "dask.sqlite"
    with _process_cluster() as cluster:
        proc = _sweep_started(path, remote, cluster)
        pids = [w.pid for w in cluster.scheduler.workers.values()
                if getattr(w, "pid", None)] or [
            p.pid for p in psutil.Process().children(recursive=True)
            if "distributed" in " ".join(p.cmdline()) and "worker" in " ".join(p.cmdline())]
        assert pids  # a worker process to kill
        psutil.Process(pids[0]).kill()
        out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert _rows(remote) == _rows(local)  # the lost designs were run again elsewhere


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
@pytest.mark.filterwarnings("ignore::ResourceWarning")
def test_a_lost_cluster_stops_the_sweep_with_what_finished_stored(tmp_path):
    path = write_sweep(tmp_path, GRID, study=COMPRESS)
    local = tmp_path / "local.sqlite"
    sweep(load_sweep(path), local, workers=0)
    remote = tmp_path / "dask.sqlite"
    cluster = _process_cluster()
    try:
        proc = _sweep_started(path, remote, cluster)
    finally:
        cluster.close()
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 2, (out, err)
    assert "lost the Dask cluster" in err or "cannot reach" in err, err
    rows = _rows(remote)
    assert 2 <= len(rows) < 16
    expected = _rows(local)
    assert all(r in expected for r in rows)  # what finished is whole and right
