"""``scaledskin sensitivity``: the findings P7-P11 over the two parameters the paper leaves
unstated (:mod:`scaledskin.paper.sensitivity`), computed side by side in worker
processes, written as a table, a CSV and a map::

    sensitivity.csv     one row per grid point and finding (t_m/L_m, E_ct/E, finding,
                        agreed, the tool's numbers)
    sensitivity.md      the grid as a table, one column per finding, and a sentence each
    sensitivity.png     one panel per finding: the grid, each point held or not
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from .._version import __version__
from ..paper.designs import CONTACT_MODULUS_RATIO, MEMBRANE_THICKNESS_STAR, NO_LIMITS
from ..paper.sensitivity import (
    MODULUS_RATIOS,
    NORMALISED,
    THICKNESS_STARS,
    Sensitivity,
    SensitivityRow,
    findings_at,
)
from . import plot
from .io import atomic, write_csv

__all__ = ["check_grid", "run_sensitivity", "write_sensitivity"]


def check_grid(thickness_stars: Sequence[float],
               modulus_ratios: Sequence[float]) -> list[tuple[float, float]]:
    """The grid's points ``(t_m / L_m, E_ct / E)``, checked.

    Raises
    ------
    ValueError
        An empty grid, or a value that is not a positive number.
    """
    grid = [(float(t), float(e)) for t in thickness_stars for e in modulus_ratios]
    if not grid:
        raise ValueError("the grid is empty: give at least one t_m/L_m and one E_ct/E")
    bad = [v for point in grid for v in point if not (np.isfinite(v) and v > 0.0)]
    if bad:
        raise ValueError(f"t_m/L_m and E_ct/E must be positive numbers, not {bad[0]:g}")
    return grid


def run_sensitivity(thickness_stars: Sequence[float] = THICKNESS_STARS,
                    modulus_ratios: Sequence[float] = MODULUS_RATIOS, plain: bool = False,
                    workers: int = max(1, os.cpu_count() or 1),
                    progress: Callable[[int, int], None] | None = None,
                    tolerances: dict | None = None) -> Sensitivity:
    """The findings of :data:`~scaledskin.paper.sensitivity.NORMALISED` at every
    ``(t_m / L_m, E_ct / E)`` of the grid, one figure at one point per worker job.

    Parameters
    ----------
    thickness_stars, modulus_ratios : sequences of float
        The grid: membrane thickness ratios ``t_m / L_m`` (> 0) and contact modulus ratios
        ``E_ct / E`` (> 0).
    plain : bool
        Every limit off (the paper's plain model) instead of the designs' defaults.
    workers : int
        Worker processes at most (0 or 1: in this process).
    progress : callable, optional
        ``progress(done, total)`` as each job ends.
    tolerances : dict, optional
        Overrides of :data:`scaledskin.paper.tolerances.TOLERANCES`.

    Raises
    ------
    ValueError
        An empty grid, or a value that is not a positive number.
    """
    grid = check_grid(thickness_stars, modulus_ratios)
    limits = NO_LIMITS if plain else None
    jobs = [(figure, t, e) for t, e in grid for figure in NORMALISED]
    results: dict[tuple[str, float, float], list] = {}
    if workers <= 1:
        for k, job in enumerate(jobs, 1):
            results[job] = findings_at(*job, limits=limits, tolerances=tolerances)
            if progress is not None:
                progress(k, len(jobs))
    else:
        from .reproduce import _worker_start

        context = multiprocessing.get_context()
        with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context,
                                 initializer=_worker_start, initargs=(os.getpid(),)) as pool:
            futures = {pool.submit(findings_at, *job, limits=limits, tolerances=tolerances):
                       job for job in jobs}
            for k, future in enumerate(as_completed(futures), 1):
                results[futures[future]] = future.result()
                if progress is not None:
                    progress(k, len(jobs))
    rows = tuple(SensitivityRow(t, e, f.key, bool(f.agreed), f.tool)
                 for figure, t, e in jobs for f in results[(figure, t, e)])
    return Sensitivity(rows, "no limits" if plain else "default limits")


def _table(sensitivity: Sensitivity) -> list[str]:
    keys = sensitivity.keys
    lines = ["| t_m/L_m | E_ct/E | " + " | ".join(keys) + " |",
             "|---|---|" + "---|" * len(keys)]
    held = {key: sensitivity.held(key) for key in keys}
    default = (MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO)
    for point in sensitivity.points:
        mark = " (default)" if point == default else ""
        cells = ["holds" if held[k].get(point) else "-" if point not in held[k] else "differs"
                 for k in keys]
        lines.append(f"| {point[0]:.3g}{mark} | {point[1]:.4g} | " + " | ".join(cells) + " |")
    return lines


def sensitivity_figure(sensitivity: Sensitivity):
    """One panel per finding over the grid: a filled marker where it holds, an open one
    where it differs (E_ct / E on a log axis)."""
    keys = sensitivity.keys
    fig, axes = plot.new_figure(figsize=(2.6 * len(keys), 2.8), ncols=len(keys),
                                squeeze=False, sharey=True)
    for ax, key in zip(axes[0], keys, strict=True):
        held = sensitivity.held(key)
        for ok, style in ((True, {"color": "C2", "label": "holds"}),
                          (False, {"facecolors": "none", "edgecolors": "C3",
                                   "label": "differs"})):
            pts = np.array([p for p, v in held.items() if v is ok]).reshape(-1, 2)
            ax.scatter(pts[:, 0], pts[:, 1], s=60, **style)
        ax.scatter([MEMBRANE_THICKNESS_STAR], [CONTACT_MODULUS_RATIO], s=160, marker="s",
                   facecolors="none", edgecolors="0.4", label="defaults")
        ax.set_yscale("log")
        ax.set_title(key)
        ax.set_xlabel("membrane thickness $t_m/L_m$")
    axes[0][0].set_ylabel("contact modulus ratio $E_{ct}/E$")
    axes[0][-1].legend(fontsize=7, loc="best")
    fig.suptitle(f"findings over the unstated parameters ({sensitivity.limits})",
                 fontsize=9)
    return fig


def write_sensitivity(sensitivity: Sensitivity, out: Path) -> list[Path]:
    """Write ``sensitivity.csv``, ``sensitivity.md`` and ``sensitivity.png`` into ``out``
    (created if needed); returns their paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = sensitivity.rows
    data = write_csv(out / "sensitivity.csv", {
        "membrane_thickness_star": np.array([r.membrane_thickness_star for r in rows]),
        "contact_modulus_ratio": np.array([r.contact_modulus_ratio for r in rows]),
        "finding": np.array([r.key for r in rows], dtype=object),
        "agreed": np.array([r.agreed for r in rows], dtype=object),
        "tool": np.array([r.tool for r in rows], dtype=object)})
    lines = ["# The findings over the parameters the paper leaves unstated", "",
             f"Software: scaledskin {__version__}. Rigid bond, {sensitivity.limits}. The "
             f"defaults (the experiment's values) are t_m/L_m = {MEMBRANE_THICKNESS_STAR:.3g}"
             f" and E_ct/E = {CONTACT_MODULUS_RATIO:.4g}; the tool's numbers at each point "
             "are in sensitivity.csv.", "", *_table(sensitivity), ""]
    lines += [f"- {sensitivity.sentence(key)}" for key in sensitivity.keys]
    text = out / "sensitivity.md"
    with atomic(text) as partial:
        partial.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [data, text, plot._save(sensitivity_figure(sensitivity), out / "sensitivity.png")]
