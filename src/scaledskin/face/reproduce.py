"""``scaledskin reproduce``: regenerate the paper's studies and a report beside its numbers.

Each study of :data:`STUDIES` is a pure computation ``(bond=None) -> Figure``
(:mod:`scaledskin.paper.figures`). :func:`reproduce` runs each twice, side by side in
worker processes: with the paper's rigid bond, and with the one calibrated compliant bond
(:func:`scaledskin.paper.calibration.calibrated_bond`, fitted to P2 alone, itself computed
in a worker while the rigid studies run). Each worker also writes its figure's files
(:func:`write_figure`; the calibrated ones under ``calibrated_bond/``), so only the findings
cross back to the parent, which writes ``report.md`` with both models side by side.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import nullcontext
from pathlib import Path
from queue import Empty

import numpy as np

from ..paper.calibration import calibrated_bond
from ..paper.designs import NO_LIMITS
from ..paper.figures import BARE_FIGURES, DESIGNS, CompressionPanel, Figure, reporting
from ..paper.figures import FIGURES as STUDIES
from ..paper.findings import Finding
from ..paper.tolerances import resolved
from ..sweeps.workers import watch_parent
from . import plot
from .io import figure_formats, save, write_csv
from .report import Report, write_report

__all__ = ["CALIBRATED", "STUDIES", "reproduce", "run_study", "write_figure"]


def write_figure(figure: Figure, out: Path,
                 formats: tuple[str, ...] = ("png",)) -> list[Finding]:
    """Write a figure's results into their folders and its panels, each figure in every
    one of ``formats`` (``png``, ``svg``, ``pdf``).

    Parameters
    ----------
    figure : Figure
    out : Path
        Output directory; ``saved.folder`` and ``{panel.name}.png`` are relative to it.
    formats : tuple of str
        The figures' formats (:func:`.io.figure_formats`).

    Returns
    -------
    list of Finding
        The figure's findings.
    """
    for saved in figure.saved:
        options = {} if saved.profile_at is None else {"profile_at": saved.profile_at}
        save(saved.result, out / saved.folder, formats=formats, **options)
    with plot.saving_formats(formats):
        for panel in figure.panels:
            plot.landscape_curves(list(panel.results.values()), out / f"{panel.name}.png",
                                  labels=list(panel.results), title=panel.title)
        for panel in figure.compression_panels:
            write_compression_panel(panel, out)
    return list(figure.findings)


def write_compression_panel(panel: CompressionPanel, out: Path) -> list[Path]:
    """``{name}.png`` and its data ``{name}.csv`` (one row per point, the curve named in
    column ``curve``): the force curves, or the curvature profiles at ``curvature_at``
    (``kind`` ``smeared`` at each gap, ``beam`` along each free element)."""
    if panel.curvature_at is None:
        fig = plot.compression_curves_figure(panel.results, panel.title)
        rows = [(label, t, f) for label, r in panel.results.items()
                for t, f in zip(r.end_shortening, r.force, strict=True)]
        names = ["curve", "delta_L", "F_L"]
    else:
        fig = plot.curvature_profiles_figure(panel.results, panel.curvature_at, panel.title)
        rows = []
        for label, r in panel.results.items():
            hinges = r.hinge_curvatures_at(panel.curvature_at)
            profile = r.curvature_at(panel.curvature_at)
            rows += [(label, "smeared", x, k) for x, k in
                     zip(hinges["x"], hinges["kappa_smeared"], strict=True)]
            rows += [(label, "beam", x, k) for x, k in
                     zip(profile["x"], profile["kappa"], strict=True)]
        names = ["curve", "kind", "x", "kappa"]
    columns = list(zip(*rows, strict=True)) if rows else [[] for _ in names]
    data = write_csv(out / f"{panel.name}.csv",
                     {n: np.array(c, dtype=object) for n, c in zip(names, columns, strict=True)})
    return [data, plot._save(fig, out / f"{panel.name}.png")]


def run_study(name: str, out: Path, bond: dict | None = None,
              tolerances: dict | None = None, limits: dict | None = None,
              formats: tuple[str, ...] = ("png",)) -> list[Finding]:
    """Compute the study ``name`` (with ``bond`` and ``limits`` on every scaled design, the
    findings judged with ``tolerances``) and write its files into ``out``, the figures in
    ``formats``: one worker's job. Each design computed is reported on the worker's queue
    (:func:`_worker_start`), if it has one."""
    queue = _QUEUE.get("queue")
    with nullcontext() if queue is None else reporting(lambda: queue.put(name)):
        return write_figure(STUDIES[name](bond=bond, tolerances=tolerances, limits=limits),
                            out, formats)


#: the worker's end of the progress queue (set by :func:`_worker_start`)
_QUEUE: dict = {}


def _worker_start(parent: int, queue=None) -> None:
    """A worker leaves Ctrl-C to its parent (which stops the run), exits as soon as the
    parent is gone, however it ended, and reports each design on ``queue``."""
    _QUEUE["queue"] = queue
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    watch_parent(parent)


#: the folder of the calibrated bond's files, under the output directory
CALIBRATED = "calibrated_bond"
#: the folder of the plain model's files (rigid bond, every limit off)
PLAIN = "no_limits"
#: the folder of the sensitivity to the unstated parameters (``reproduce --sensitivity``)
SENSITIVITY = "sensitivity"


def reproduce(out: str | Path, only: list[str] | None = None,
              progress: Callable[[int, int, str], None] | None = None,
              workers: int = max(1, os.cpu_count() or 1),
              calibrated: bool = True, tolerances: dict | None = None,
              plain: bool = True, sensitivity: bool = False,
              formats: tuple[str, ...] = ("png",)) -> Report:
    """Run the paper's studies (all, or those named in ``only``) into ``out``, with the
    rigid bond, (``calibrated``) with the calibrated one, and (``plain``) with the rigid
    bond and every limit off (the paper's plain model, files in ``out/no_limits``).

    Parameters
    ----------
    out : str or Path
        Output directory (created if needed).
    only : list of str, optional
        Names from :data:`STUDIES`; all of them when None or empty.
    progress : callable, optional
        ``progress(done, total, note)`` as each design is computed (:data:`DESIGNS` per
        figure, the calibration one more), ``note`` naming the study it belongs to.
    workers : int
        Worker processes at most.
    calibrated : bool
        Also run the calibrated-bond model (where a selected figure has scales).
    plain : bool
        Also run the paper's plain model: the rigid bond with every limit off
        (:data:`~scaledskin.paper.designs.NO_LIMITS`), where a selected figure has
        scales.
    tolerances : dict, optional
        Overrides of :data:`scaledskin.paper.tolerances.TOLERANCES` (name to value).
    sensitivity : bool
        Also run the findings P7-P11 over the grid of the two parameters the paper leaves
        unstated (:func:`.sensitivity.run_sensitivity`, default limits; files in
        ``out/sensitivity``): a sentence per finding in the report.
    formats : tuple of str
        The figures' formats: ``png``, ``svg``, ``pdf`` (:func:`.io.figure_formats`).

    Raises
    ------
    KeyError
        A tolerance override names no tolerance (before anything runs).

    Returns
    -------
    Report
        The findings of each model, in the order of :data:`STUDIES`, as written to
        ``out/report.md``.
    """
    used = resolved(tolerances)  # an unknown name fails here, before any study runs
    formats = figure_formats(formats)  # so does an unknown format
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # the report comes last: an old one must not stand beside this run's files
    (out / "report.md").unlink(missing_ok=True)
    names = [name for name in STUDIES if not only or name in only]
    # a bond changes nothing in a bare figure: no calibration for those alone
    calibrated = calibrated and any(name not in BARE_FIGURES for name in names)
    plain = plain and any(name not in BARE_FIGURES for name in names)
    rigid: dict[str, list[Finding]] = {}
    bonded: dict[str, list[Finding]] = {}
    unlimited: dict[str, list[Finding]] = {}
    bond = None
    # each study is a pure function of its designs: run them side by side, one per core;
    # the worker writes its own files, so its results (models, states) never need pickling
    # each worker watches this process and exits when it dies (SIGKILL included)
    scaled = sum(DESIGNS[n] for n in names if n not in BARE_FIGURES)
    total = (sum(DESIGNS[n] for n in names) + (1 + scaled if calibrated else 0)
             + (scaled if plain else 0))
    done = 0

    def report(note: str) -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total, note)

    context = multiprocessing.get_context()
    queue = context.Queue()
    with ProcessPoolExecutor(max_workers=max(1, min(workers, 2 * len(names))),
                             mp_context=context,
                             initializer=_worker_start, initargs=(os.getpid(), queue)) as pool:
        futures = {pool.submit(run_study, name, out, None, tolerances, None, formats):
                   (name, False) for name in names}
        if plain:
            for name in names:
                if name not in BARE_FIGURES:  # a limit changes nothing without scales
                    futures[pool.submit(run_study, name, out / PLAIN, None, tolerances,
                                        NO_LIMITS, formats)] = (name, "plain")
        if calibrated:
            futures[pool.submit(calibrated_bond)] = ("calibration", None)
        pending = set(futures)
        while pending:
            done_now, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            while not queue.empty():  # the designs the workers finished meanwhile
                report(queue.get())
            for future in done_now:
                name, kind = futures[future]
                if kind is None:  # the calibration: now the bonded studies can start
                    bond = future.result()
                    report("calibration")
                    for other in names:
                        if other in BARE_FIGURES:  # no scales: the bond changes nothing
                            continue
                        extra = pool.submit(run_study, other, out / CALIBRATED, bond,
                                            tolerances, None, formats)
                        futures[extra] = (other, True)
                        pending.add(extra)
                elif kind == "plain":
                    unlimited[name] = future.result()
                elif kind:
                    bonded[name] = future.result()
                else:
                    rigid[name] = future.result()
        # the last reports may still be in the queue's pipe (empty() can say so too early)
        while done < total:
            try:
                report(queue.get(timeout=1.0))
            except Empty:
                break
    for name in names:
        if name in BARE_FIGURES:  # no scales: the bond and the limits change nothing
            bonded[name] = unlimited[name] = rigid[name]
    sentences = None
    if sensitivity:
        from .sensitivity import run_sensitivity, write_sensitivity

        swept = run_sensitivity(workers=workers, tolerances=tolerances,
                                progress=lambda k, n: progress and progress(
                                    done + k, total + n, "sensitivity"))
        write_sensitivity(swept, out / SENSITIVITY)
        sentences = [swept.sentence(key) for key in swept.keys]
    report = Report([f for name in names for f in rigid[name]],
                    [f for name in names for f in bonded[name]] if calibrated else None, bond,
                    used, [f for name in names for f in unlimited[name]] if plain else None,
                    sentences)
    write_report(out, report)
    return report
