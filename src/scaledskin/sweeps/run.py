"""Run a sweep into a store: compute what is missing, commit each design as it finishes.

A sweep is restartable by construction: the designs already in the store (by id, whatever
their status) are skipped, each finished design is committed on its own, so a sweep
stopped at any moment (Ctrl-C, SIGKILL, a lost cluster) and started again with the same
command computes exactly what is missing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .._version import __version__
from ..solve.interrupt import signalled, signals_stop
from ..solve.status import Status
from .record import Task
from .spec import Point, SweepSpec, load_sweep, sweep_from_dict
from .store import open_store
from .workers import make_backend

__all__ = ["SweepInterrupted", "SweepProgress", "SweepSummary", "commit", "sweep",
           "tasks_of"]


@dataclass(frozen=True)
class SweepProgress:
    """What a progress callback is told after each committed design."""

    done: int
    failed: int
    running: int
    total: int
    last_id: str
    last_status: str


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep did: designs in the grid, already stored, computed now, failed now
    (a status other than ``converged`` or ``jammed``), and the store."""

    designs: int
    skipped: int
    computed: int
    failed: int
    store: Path


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by SIGINT or SIGTERM: ``computed`` of the ``todo`` designs were
    committed; the rest (those in flight included) are computed by the next run."""

    def __init__(self, computed: int, todo: int):
        super().__init__(f"interrupted after {computed} of {todo} designs")
        self.computed, self.todo = computed, todo


def is_failure(status: str) -> bool:
    """Whether a row's status is a failure of the computation (a jam is a verdict)."""
    return status not in (Status.CONVERGED, Status.JAMMED)


def commit(db, record, design_json: str | None, study: dict) -> bool:
    """Commit a finished design; a study ended by Ctrl-C (``interrupted``) is not a result
    and is left for the next run. False when nothing was written."""
    if record.row["status"] == Status.INTERRUPTED:
        return False
    return db.put(record, design_json, study)


def tasks_of(points: list[Point], study: dict, skip: set[str]) -> list[Task]:
    """One task per distinct design id not in ``skip``, in grid order."""
    tasks, seen = [], set(skip)
    for point in points:
        if point.id in seen:
            continue
        seen.add(point.id)
        tasks.append(Task(point.id, point.params,
                          point.design.model_dump_json() if point.design else None,
                          study, point.error))
    return tasks


def sweep(spec: SweepSpec | str | Path | dict, store: str | Path, workers: int | None = None,
          scheduler: str | None = None,
          progress: Callable[[SweepProgress], None] | None = None,
          on_start: Callable[[int, int, int], None] | None = None) -> SweepSummary:
    """Compute every design of ``spec`` that ``store`` lacks, and commit each.

    Parameters
    ----------
    spec : SweepSpec, path or mapping
        A validated sweep (:func:`~.spec.load_sweep`, :func:`~.spec.sweep_from_dict`), a
        sweep file's path, or a mapping as read from one.
    store : str or Path
        The store file (created if missing).
    workers : int, optional
        Local worker processes (default: every core this process may use; 0: compute in
        this process).
    scheduler : str, optional
        Address of a running ``dask.distributed`` scheduler; replaces the local workers.
    progress : callable, optional
        Called with a :class:`SweepProgress` after each committed design.
    on_start : callable, optional
        Called with ``(to compute, already stored, of those stored by another software
        version)`` before the first design starts.

    Raises
    ------
    StoreBusy
        Another sweep is writing to ``store``.
    SweepInterrupted
        SIGINT (Ctrl-C) or SIGTERM arrived (in the main thread, while the sweep ran): the
        sweep stops at once, stores nothing computed after the signal, and a rerun
        computes what is missing. A second signal raises ``KeyboardInterrupt`` at once.
    """
    if isinstance(spec, dict):
        spec = sweep_from_dict(spec)
    elif not isinstance(spec, SweepSpec):
        spec = load_sweep(spec)
    points = spec.points()
    study = spec.study.to_dict()
    with open_store(store, create=True) as db, db.lock(), signals_stop():
        stored = db.ids()
        tasks = tasks_of(points, study, stored)
        by_id = {t.id: t for t in tasks}
        distinct = len({p.id for p in points})
        if on_start:
            grid = {p.id for p in points}
            others = sum(1 for e in db.entries() if e.id in grid
                         and e.row.get("version") != __version__)
            on_start(len(tasks), distinct - len(tasks), others)
        done = failed = 0
        if tasks:
            backend = make_backend(workers, scheduler)
            try:
                for record in backend.run(tasks):
                    if signalled():
                        # a stop was asked: this row may be the signal's doing (a study
                        # ended `interrupted`, a kernel broken `error`); it is computed
                        # again on restart, never stored
                        break
                    if not commit(db, record, by_id[record.id].design_json, study):
                        continue
                    done += 1
                    failed += is_failure(record.row["status"])
                    if progress:
                        progress(SweepProgress(done, failed, backend.running, len(tasks),
                                               record.id, record.row["status"]))
            finally:
                backend.close(abort=signalled())
        if signalled():
            raise SweepInterrupted(done, len(tasks))
        return SweepSummary(distinct, distinct - len(tasks), done, failed, Path(store))
