"""B5: sweep throughput on the figure-10 family (examples/sweeps/fig10_family.toml), in
designs per minute per core: local worker processes against a local ``dask.distributed``
cluster of as many single-threaded worker processes, the same designs into fresh stores.
Before its time counts, each path's rows must equal the other's (every column but the
``*_seconds`` ones)."""

from __future__ import annotations

import shutil
import tempfile
import time
from pathlib import Path

from timing import Row

ROOT = Path(__file__).resolve().parent.parent
FAMILY = ROOT / "examples" / "sweeps" / "fig10_family.toml"


def _rows(store):
    from scaledskin.sweeps import open_store

    with open_store(store) as db:
        return [{k: v for k, v in r.items() if not k.endswith("_seconds")} for r in db.records()]


def b5(quick: bool = False) -> tuple[list[Row], list[str], dict]:
    import dataclasses

    import distributed

    from scaledskin.sweeps import load_sweep, sweep
    from scaledskin.sweeps.workers import default_workers

    spec = load_sweep(FAMILY)
    if quick:  # the N_s = 3 slice: 56 designs
        axes = tuple((names, values if names != ("count",) else ((3,),))
                     for names, values in spec.axes)
        spec = dataclasses.replace(spec, axes=axes)
    cores = default_workers()
    tmp = Path(tempfile.mkdtemp(prefix="scaledskin-b5-"))
    timings, broken = {}, []
    try:
        t0 = time.perf_counter()
        local = sweep(spec, tmp / "local.sqlite", workers=cores)
        timings["local"] = time.perf_counter() - t0
        with distributed.LocalCluster(n_workers=cores, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster:
            t0 = time.perf_counter()
            sweep(spec, tmp / "dask.sqlite", scheduler=cluster.scheduler_address)
            timings["dask"] = time.perf_counter() - t0
        same = _rows(tmp / "local.sqlite") == _rows(tmp / "dask.sqlite")
        if not same:
            broken.append("B5: the Dask rows differ from the local rows")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    n = local.designs
    rate = {k: n / (v / 60.0) / cores for k, v in timings.items()}
    what = f"fig. 10 family sweep, {n} designs, landscape 120 steps, {cores} cores"
    row = Row("B5", what,
              scaledskin=(f"local {rate['local']:.0f} designs/min/core "
                          f"(wall {timings['local']:.1f} s)"),
              peer=f"Dask {rate['dask']:.0f} designs/min/core (wall {timings['dask']:.1f} s)",
              ratio=f"{timings['dask'] / timings['local']:.2f}",
              check=("local and Dask rows equal" if not broken else "ROWS DIFFER"),
              target="-", verdict="info",
              note=(f"{local.failed} designs end as failures (their rows say why); ratio = "
                    "Dask wall / local wall; Dask's includes its workers' start (a "
                    "LocalCluster of processes, one thread each)"))
    return [row], broken, {"case": "B5", "designs": n, "cores": cores, **timings}
