"""``scaledskin reproduce``: regenerate the paper's studies and a report beside its numbers.

Each study of :data:`STUDIES` is a pure computation ``() -> Figure``
(:mod:`scaledskin.paper.figures`). :func:`reproduce` runs them side by side in worker
processes; each worker also writes its figure's files (:func:`write_figure`), so only the
findings cross back to the parent, which writes ``report.md``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from ..paper.figures import FIGURES as STUDIES
from ..paper.figures import Figure
from ..paper.findings import Finding
from . import plot
from .io import save
from .report import write_report

__all__ = ["STUDIES", "reproduce", "run_study", "write_figure"]


def write_figure(figure: Figure, out: Path) -> list[Finding]:
    """Write a figure's results into their folders and its landscape panels as PNG.

    Parameters
    ----------
    figure : Figure
    out : Path
        Output directory; ``saved.folder`` and ``{panel.name}.png`` are relative to it.

    Returns
    -------
    list of Finding
        The figure's findings.
    """
    for saved in figure.saved:
        options = {} if saved.profile_at is None else {"profile_at": saved.profile_at}
        save(saved.result, out / saved.folder, **options)
    for panel in figure.panels:
        plot.landscape_curves(list(panel.results.values()), out / f"{panel.name}.png",
                              labels=list(panel.results), title=panel.title)
    return list(figure.findings)


def run_study(name: str, out: Path) -> list[Finding]:
    """Compute the study ``name`` and write its files into ``out``: one worker's job."""
    return write_figure(STUDIES[name](), out)


def reproduce(out: str | Path, only: list[str] | None = None,
              progress: Callable[[str], None] | None = None,
              workers: int = max(1, os.cpu_count() or 1)) -> list[Finding]:
    """Run the paper's studies (all, or those named in ``only``) into ``out``.

    Parameters
    ----------
    out : str or Path
        Output directory (created if needed).
    only : list of str, optional
        Names from :data:`STUDIES`; all of them when None or empty.
    progress : callable, optional
        Called with each study's name as it finishes.
    workers : int
        Worker processes at most.

    Returns
    -------
    list of Finding
        In the order of :data:`STUDIES`, as written to ``out/report.md``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = [name for name in STUDIES if not only or name in only]
    results: dict[str, list[Finding]] = {}
    # each study is a pure function of its designs: run them side by side, one per core;
    # the worker writes its own files, so its results (models, states) never need pickling
    with ProcessPoolExecutor(max_workers=min(workers, len(names)) or 1) as pool:
        futures = {pool.submit(run_study, name, out): name for name in names}
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            if progress is not None:
                progress(futures[future])
    findings = [f for name in names for f in results[name]]
    write_report(out, findings)
    return findings
