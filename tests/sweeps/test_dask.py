"""The same rows through a ``dask.distributed`` cluster (``--scheduler``) as through the
local path: a LocalCluster started here, the sweep sent to it by the command line."""

import subprocess
import sys

import pytest

from scaledskin.sweeps import load_sweep, open_store, sweep
from sweep_files import write_sweep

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
