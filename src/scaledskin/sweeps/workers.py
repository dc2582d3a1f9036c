"""Where the designs are computed: this process, local worker processes, or a Dask cluster.

Each backend takes :class:`~.record.Task` objects and yields :class:`~.record.Record`
objects as they finish, in any order; the caller commits them. All three run the same
pure function (:func:`.record.compute`), so they give the same rows.

- :class:`InProcess` (``workers = 0``): one after the other, here; for debugging.
- :class:`LocalPool`: ``spawn``-ed worker processes (no inherited file handles or locks; the
  compiled kernels load from numba's disk cache). A worker exits on its own when the sweep's
  process dies (SIGKILL included), so no orphan keeps computing. A worker that dies (out of
  memory, a crash) breaks the pool: the designs in flight are run again on a fresh pool, one
  at a time, and the one whose worker dies alone is recorded as ``crashed``.
- :class:`DaskCluster`: a running ``dask.distributed`` scheduler (``tcp://HOST:PORT``); its
  workers need scaledskin installed. A design whose workers die repeatedly (``KilledWorker``)
  is recorded as ``crashed``; a lost cluster stops the sweep (what finished is stored).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from .._version import __version__
from ..solve.interrupt import signalled
from .record import CRASHED, Record, Task, compute

__all__ = ["DaskCluster", "InProcess", "LocalPool", "default_workers", "make_backend",
           "watch_parent"]

#: seconds to wait for a Dask scheduler to answer
CONNECT_TIMEOUT = 30.0
#: seconds between two looks at the stop flag while the designs in flight compute
POLL = 0.2


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _crashed(task: Task, why: str) -> Record:
    row = {"id": task.id, "params": task.params, "kind": task.study["kind"],
           "version": __version__, "status": CRASHED, "message": why, "wall_seconds": None}
    return Record(task.id, row, b"")


class InProcess:
    """Compute in this process, one design after the other."""

    running = 0

    def run(self, tasks: Iterable[Task]) -> Iterator[Record]:
        for task in tasks:
            if signalled():  # a stop was asked: no new design
                return
            self.running = 1
            yield compute(task)
            self.running = 0

    def close(self, abort: bool = False) -> None:
        pass


def _worker_start(parent: int) -> None:
    """A sweep worker leaves Ctrl-C to its parent (a terminal sends SIGINT to the whole
    process group: a worker that took it would end its design ``interrupted`` or, inside a
    compiled kernel, ``error``) and exits as soon as the parent is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    watch_parent(parent)


def watch_parent(parent: int) -> None:
    """In a worker: exit as soon as the process that started the pool is gone."""

    def watch():
        while True:
            if os.getppid() != parent:
                os._exit(3)
            time.sleep(0.5)

    threading.Thread(target=watch, daemon=True, name="scaledskin-parent-watch").start()


class LocalPool:
    """``workers`` spawned processes; at most ``2 * workers`` designs in flight.
    ``function`` computes one task (default :func:`.record.compute`; a module-level
    function, as the workers import it)."""

    def __init__(self, workers: int, function=compute):
        self.workers = workers
        self.running = 0
        self._function = function
        self._pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(max_workers=self.workers,
                                   mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_worker_start, initargs=(os.getpid(),))

    def run(self, tasks: Iterable[Task]) -> Iterator[Record]:
        pending = list(tasks)[::-1]  # pop() from the end keeps the grid's order
        suspects: list[Task] = []  # in flight when a worker died
        in_flight: dict = {}
        alone = False  # the one design in flight is a suspect, run by itself
        window = 2 * self.workers
        while pending or suspects or in_flight:
            if suspects:
                if not in_flight:  # one at a time, so that the killer is known
                    task = suspects.pop()
                    in_flight[self._pool.submit(self._function, task)] = task
                    alone = True
            elif not alone:  # a suspect still running alone keeps the pool to itself
                while pending and len(in_flight) < window:
                    task = pending.pop()
                    in_flight[self._pool.submit(self._function, task)] = task
            self.running = min(len(in_flight), self.workers)
            done, _ = wait(in_flight, timeout=POLL, return_when=FIRST_COMPLETED)
            if signalled():  # a stop was asked: what is in flight is dropped, not stored
                return
            if not done:  # nothing finished yet: look again (nothing else changes)
                continue
            broken = []
            for future in done:
                task = in_flight.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    broken.append(task)
            if not broken:
                alone = False
                continue
            for future, task in in_flight.items():  # they died with the pool
                future.cancel()
                broken.append(task)
            in_flight.clear()
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = self._new_pool()
            if alone:
                yield _crashed(broken[0], "the worker process died on this design, run "
                                          "alone (out of memory, or a crash)")
            else:
                suspects.extend(broken)
            alone = False
        self.running = 0

    def close(self, abort: bool = False) -> None:
        """Shut the pool down; ``abort``: end the designs in flight too (their workers
        are terminated), so that a stopped sweep exits at once instead of waiting for them
        at the interpreter's exit."""
        if abort:
            terminate = getattr(self._pool, "terminate_workers", None)  # Python >= 3.14
            if terminate is not None:
                terminate()
            else:
                for process in list(getattr(self._pool, "_processes", {}).values()):
                    process.terminate()
        self._pool.shutdown(wait=False, cancel_futures=True)


class DaskCluster:
    """The designs on a running ``dask.distributed`` cluster at ``address``."""

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise RuntimeError("--scheduler needs dask.distributed: "
                               "pip install 'scaledskin[sweep]'") from None
        self.running = 0
        self._cores = None
        self._futures: list = []
        try:
            self._client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, ValueError, TypeError) as exc:
            raise RuntimeError(f"cannot reach the Dask scheduler at {address} ({exc})") from None

    @property
    def cores(self) -> int:
        """Threads of the cluster's workers (at least 1)."""
        if self._cores is None:
            try:
                workers = self._client.scheduler_info().get("workers", {})
                self._cores = sum(w.get("nthreads", 1) for w in workers.values()) or 1
            except (OSError, KeyError):
                self._cores = 1
        return self._cores

    def run(self, tasks: Iterable[Task]) -> Iterator[Record]:
        from distributed import as_completed
        from distributed.client import FutureCancelledError
        from distributed.scheduler import KilledWorker

        tasks = list(tasks)
        futures = {self._client.submit(compute, task, key=f"scaledskin-{task.id}", pure=False,
                                       retries=1): task for task in tasks}
        self._futures = list(futures)
        remaining = len(futures)
        finished = as_completed(futures, loop=self._client.loop)
        while remaining:
            if signalled():  # a stop was asked: the futures left go with the client
                return
            batch = finished.next_batch(block=False)
            if not batch:
                time.sleep(POLL)
                continue
            for future in batch:
                remaining -= 1
                self.running = min(remaining, self.cores)
                task = futures[future]
                try:
                    record = future.result()
                except KilledWorker as exc:
                    record = _crashed(task, f"the Dask workers died on this design: {exc}")
                except (FutureCancelledError, OSError) as exc:
                    raise RuntimeError(f"lost the Dask cluster ({type(exc).__name__}); the "
                                       "finished designs are stored: run the sweep again"
                                       ) from None
                future.release()
                yield record
        self.running = 0

    def close(self, abort: bool = False) -> None:
        if abort and self._futures:
            self._client.cancel(self._futures, force=True)
        self._client.close()


def make_backend(workers: int | None, scheduler: str | None):
    """The backend for ``--workers`` / ``--scheduler``."""
    if scheduler:
        return DaskCluster(scheduler)
    workers = default_workers() if workers is None else workers
    if workers < 0:
        raise ValueError(f"workers = {workers}: give 0 (this process) or more")
    return InProcess() if workers == 0 else LocalPool(workers)
