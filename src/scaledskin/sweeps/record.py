"""One design of a sweep, computed: a pure function from a task to a :class:`Record`.

:func:`compute` runs in a worker process (local or on a Dask cluster) and returns plain
data: the row (JSON-able scalars and lists) and the curves (numpy arrays, packed as
``.npz`` bytes), so that the parent only has to commit them. It never raises for a design:
a study that fails, or code that breaks on a design, gives a row with that status and
message.
"""

from __future__ import annotations

import io
import math
import time
import traceback
from dataclasses import dataclass

import numpy as np

from .._version import __version__
from ..design import Design
from ..model.layout import coverage
from ..studies.bend import bend
from ..studies.compression import compress
from ..studies.landscape import PROBE_SETTINGS, landscape

__all__ = ["Record", "Task", "compute", "pack_curves", "unpack_curves"]

#: statuses of a row that are not a study's own (:class:`~scaledskin.solve.status.Status`)
INVALID, ERROR, CRASHED = "invalid", "error", "crashed"


@dataclass(frozen=True)
class Task:
    """What a worker needs: the design's id, its parameters, the design as JSON (None when
    it cannot be built, with the reason in ``error``) and the study (a plain mapping)."""

    id: str
    params: dict
    design_json: str | None
    study: dict
    error: str | None = None


@dataclass(frozen=True)
class Record:
    """A computed design: ``row`` (one row of the store's table) and ``curves`` (``.npz``
    bytes, empty when there are none)."""

    id: str
    row: dict
    curves: bytes


def pack_curves(arrays: dict[str, np.ndarray]) -> bytes:
    """``.npz`` bytes of named arrays (compressed; no pickled objects)."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **{k: np.asarray(v) for k, v in arrays.items()})
    return buffer.getvalue()


def unpack_curves(data: bytes) -> dict[str, np.ndarray]:
    """The arrays of :func:`pack_curves`."""
    if not data:
        return {}
    with np.load(io.BytesIO(data), allow_pickle=False) as npz:
        return {k: npz[k] for k in npz.files}


def _number(value) -> float | None:
    return None if value is None or not math.isfinite(float(value)) else float(value)


def _base_row(task: Task) -> dict:
    return {"id": task.id, "params": task.params, "kind": task.study["kind"],
            "version": __version__}


def _jam_reach(result) -> float | None:
    """How far across a jammed probe got: 0 at the start mode I, 1 at its mirror (None:
    not jammed; 0 for a start compression that locked). The search grades jammed designs
    by it (:func:`.search.margin`)."""
    if not result.jammed:
        return None
    start = result.start
    if result.jam is None or start is None or not len(start.mid_deflection):
        return 0.0
    t0 = float(start.mid_deflection[-1]) / result.design.membrane.length
    if t0 == 0.0:
        return 0.0
    reach = (t0 - float(result.jam["delta_T_star"])) / (2.0 * t0)
    return _number(min(max(reach, 0.0), 1.0))


def _landscape_row(design: Design, study: dict):
    result = landscape(design, end_shortening_star=study["end_shortening_star"],
                       steps=study["steps"], reach=study["reach"], settings=PROBE_SETTINGS)
    membrane = design.membrane
    start = result.start
    mode = result.mode_ii
    barrier = result.mode_ii_barrier
    # the start compression's own steps (delta_L* / 20) are too coarse for F_cr's knee:
    # a landscape row gives the force held at delta_L* instead; F_cr needs kind = "compress"
    held = float(start.force[-1]) if start is not None and len(start.force) else None
    first = start.first_contact_delta_L if start is not None else None
    row = {
        "status": str(result.status), "message": result.message,
        "jammed": bool(result.jammed),
        "ii_verdict": result.mode_ii_verdict,
        "ii_barrier": _number(barrier) if barrier is not None and barrier > 0 else None,
        "ii_lowest_eigenvalue": _number(mode.lowest_eigenvalue) if mode else None,
        "ii_delta_T_star": _number(mode.delta_T_star) if mode else None,
        "ii_U_star": _number(mode.U_star) if mode else None,
        "modes": [m.to_dict() for m in result.modes],
        "n_modes": len(result.modes),
        "U0": _number(result.U0),
        "F_L_star": (_number(held * membrane.length**2 / membrane.bending_stiffness)
                     if held is not None else None),
        "first_contact_star": _number(first / membrane.length) if first is not None else None,
        "bifurcations": [float(b) for b in result.bifurcations],
        "folds": [dict(f) for f in result.folds],
        "max_contacts": int(result.n_contacts.max()) if len(result.n_contacts) else 0,
        "jam_reach": _jam_reach(result),
    }
    n = result.model.n_dof
    picks = [int(np.argmin(np.abs(result.delta_T_star - m.delta_T_star)))
             for m in result.modes]
    curves = {
        "delta_T_star": result.delta_T_star, "F_T_star": result.F_T_star,
        "U_star": result.U_star, "n_contacts": result.n_contacts, "branch": result.branch,
        "mode_states": (np.array([result.states[i][:n] for i in picks]) if picks
                        else np.zeros((0, n))),
    }
    return row, curves


def _compress_row(design: Design, study: dict):
    membrane = design.membrane
    result = compress(design, to=study["to_star"] * membrane.length, steps=study["steps"])
    f_cr = result.critical_force
    first = result.first_contact_delta_L
    closed = result.all_closed_delta_L
    row = {
        "status": str(result.status), "message": result.message,
        "jammed": str(result.status) == "jammed",
        "mode": result.mode,
        "F_cr_star": (_number(f_cr * membrane.length**2 / membrane.bending_stiffness)
                      if f_cr else None),
        "first_contact_star": _number(first / membrane.length) if first is not None else None,
        "all_closed_star": _number(closed / membrane.length) if closed is not None else None,
        "bifurcations": [float(b) / membrane.length for b in result.bifurcations],
        "folds": [dict(f) for f in result.folds],
        "max_contacts": int(result.n_contacts.max()) if len(result.n_contacts) else 0,
    }
    count = len(result.states)
    picks = sorted({int(round(i)) for i in np.linspace(0, count - 1, min(6, count))})
    curves = {
        "end_shortening_star": result.end_shortening_star, "force_star": result.force_star,
        "energy": result.energy, "mid_deflection": result.mid_deflection,
        "n_contacts": result.n_contacts, "stable": result.stable,
        "shape_index": np.array(picks, dtype=int),
        "shape_states": (np.array([result.states[i] for i in picks]) if picks
                         else np.zeros((0, 0))),
    }
    return row, curves


def _bend_row(design: Design, study: dict):
    membrane = design.membrane
    result = bend(design, to=study["kappa_star"] / membrane.length, steps=study["steps"],
                  periodic=bool(study.get("periodic")))
    first, lock, k0 = (result.first_contact_curvature, result.locking_curvature,
                       result.initial_stiffness)
    row = {
        "status": str(result.status), "message": result.message,
        "jammed": str(result.status) == "jammed",
        "first_contact_kappa_star": _number(first * membrane.length) if first else None,
        "lock_kappa_star": _number(lock * membrane.length) if lock else None,
        "stiffness_star": _number(k0 / membrane.bending_stiffness) if k0 else None,
        "final_kappa_star": (_number(result.curvature[-1] * membrane.length)
                             if len(result.curvature) else None),
        "max_contacts": int(result.n_contacts.max()) if len(result.n_contacts) else 0,
    }
    # kappa times L_m, as the study's kappa_star (a periodic run's own is times its pitch)
    curves = {"kappa_star": result.curvature * membrane.length, "M_star": result.moment_star,
              "energy": result.energy, "n_contacts": result.n_contacts}
    return row, curves


_ROWS = {"landscape": _landscape_row, "compress": _compress_row, "bend": _bend_row}


def compute(task: Task) -> Record:
    """The row and curves of one design (never raises for the design's sake).

    Returns
    -------
    Record
        ``row`` holds ``id``, ``params``, ``kind``, ``status``, ``message``, the study's
        verdicts (a landscape: ``jammed``, ``ii_verdict``, ``ii_barrier`` in ``U0`` units,
        ``ii_lowest_eigenvalue`` of the scaled free tangent, ``modes``, ``bifurcations``
        in ``delta_T*``, ``F_L_star`` the force held at ``delta_L*`` and
        ``first_contact_star`` at the start compression's resolution, ``delta_L* / 20`` or
        finer; a compression: ``mode``, ``F_cr_star`` = ``F_cr L_m^2 / EI``,
        ``first_contact_star`` and ``bifurcations`` in ``delta_L*``; a bending run:
        ``first_contact_kappa_star``, ``lock_kappa_star`` (``kappa L_m``),
        ``stiffness_star`` = the free skin's ``dM/dkappa / EI``), ``coverage``,
        ``version`` and ``wall_seconds``.
    """
    row = _base_row(task)
    started = time.perf_counter()
    curves: dict = {}
    if task.design_json is None:
        row.update(status=INVALID, message=task.error or "invalid design")
    else:
        design = Design.model_validate_json(task.design_json)
        row["coverage"] = coverage(design)
        try:
            kind = task.study["kind"]
            extra, curves = _ROWS[kind](design, task.study)
            row.update(extra)
        except Exception as exc:  # noqa: BLE001 - a design's failure is its row, not a crash
            last = traceback.format_exception_only(type(exc), exc)[-1].strip()
            row.update(status=ERROR, message=f"{last} (in {_where(exc)})")
            curves = {}
    row["wall_seconds"] = time.perf_counter() - started
    return Record(task.id, row, pack_curves(curves) if curves else b"")


def _where(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    frame = frames[-1] if frames else None
    return f"{frame.filename.rsplit('/', 1)[-1]}:{frame.lineno}" if frame else "?"
