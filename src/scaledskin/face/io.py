"""Writing study results: CSV tables, a JSON summary, figures. Nothing here computes.

Statuses are written as plain strings (``str(result.status)``), whether the result holds a
string or a ``str``-valued enum.
"""

from __future__ import annotations

import csv
import json
import math
import os
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..studies.bend import BendingResult
from ..studies.compression import CompressionResult
from ..studies.landscape import LandscapeResult

__all__ = ["OutputBusy", "atomic", "load_result", "output_lock", "save", "save_bending",
           "save_compression", "save_landscape", "write_csv", "write_json", "write_npz"]


def save(result: CompressionResult | LandscapeResult, directory: str | Path,
         **options: Any) -> Path:
    """Write every file of a study result into ``directory`` (created if needed).

    Parameters
    ----------
    result : CompressionResult or LandscapeResult
    directory : str or Path
    **options
        Passed on: ``formats`` for either (the figures' formats, a subset of
        :data:`FIGURE_FORMATS`, default ``("png",)``: ``("png", "svg", "pdf")`` writes each
        figure three times, vector formats for publication); ``profile_at`` for a
        compression (:func:`save_compression`).

    Returns
    -------
    Path
        ``directory``.
    """
    if isinstance(result, CompressionResult):
        return save_compression(result, directory, **options)
    if isinstance(result, LandscapeResult):
        return save_landscape(result, directory, **options)
    if isinstance(result, BendingResult):
        return save_bending(result, directory, **options)
    raise TypeError(f"scaledskin.save writes the result of compress(), landscape() or bend(), not "
                    f"{type(result).__name__}")


def _clean(value: Any) -> Any:
    """JSON-safe: numpy scalars to Python, NaN/inf to null, tuples to lists."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@contextmanager
def atomic(path: Path):
    """Yield a temporary path beside ``path``; on success it is renamed to ``path`` (one
    ``os.replace``), so no file is ever seen cut short under its final name. On failure the
    temporary file is removed."""
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial")
    try:
        yield partial
        os.replace(partial, path)
    finally:
        if partial.exists():
            partial.unlink()


def write_json(path: Path, data: dict[str, Any]) -> Path:
    """Write ``data`` as indented JSON with sorted keys (stable across runs), atomically."""
    with atomic(path) as partial:
        partial.write_text(json.dumps(_clean(data), indent=2, sort_keys=True) + "\n",
                           encoding="utf-8")
    return path


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> Path:
    """Write equal-length columns; floats with 12 significant digits (reproducible text),
    atomically."""
    names = list(columns)
    rows = zip(*(np.asarray(columns[n]) for n in names), strict=True)
    with atomic(path) as partial, partial.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(names)
        for row in rows:
            writer.writerow([_format(v) for v in row])
    return path


#: the summaries of the two studies, each written last
SUMMARIES = ("summary.json", "modes.json", "bending.json")
#: the formats a study's figures may be written in (``save(..., formats=...)``)
FIGURE_FORMATS = ("png", "svg", "pdf")
_FIGURES = ("compression", "curvature", "shapes", "landscape", "bending", "loop")
#: every file a study writes: a run removes them all (summaries first), so a folder never
#: holds one run's summary beside another run's files, even after a run killed half way
STUDY_FILES = SUMMARIES + (
    "compression.csv", "contacts.csv", "curvature.csv", "hinge_curvature.csv",
    "landscape.csv", "bending.csv", "rotations.csv", "loop.csv", "states.npz") + tuple(
        f"{name}.{fmt}" for name in _FIGURES for fmt in FIGURE_FORMATS)


def figure_formats(formats) -> tuple[str, ...]:
    """``formats`` checked: a non-empty subset of :data:`FIGURE_FORMATS`, in its order.

    Raises
    ------
    ValueError
        An unknown or empty format list.
    """
    given = [f.strip().lower().lstrip(".") for f in formats]
    unknown = sorted(set(given) - set(FIGURE_FORMATS))
    if unknown or not given:
        raise ValueError(f"figure formats {', '.join(unknown) or '(none)'}: choose from "
                         f"{', '.join(FIGURE_FORMATS)}")
    return tuple(f for f in FIGURE_FORMATS if f in given)


def _in_formats(written: list[Path], formats: tuple[str, ...]) -> list[Path]:
    """The files written, each figure (saved in every format of ``formats`` by
    :func:`.plot.saving_formats`) listed in each."""
    out = []
    for path in written:
        if path.stem in _FIGURES and path.suffix.lstrip(".") in FIGURE_FORMATS:
            out += [path.with_suffix(f".{fmt}") for fmt in formats]
        else:
            out.append(path)
    return out


def write_npz(path: Path, arrays: dict[str, np.ndarray]) -> Path:
    """Write ``arrays`` as one compressed ``.npz``, atomically (exact floats: what
    :func:`load_result` reads back)."""
    with atomic(path) as partial, partial.open("wb") as handle:
        np.savez_compressed(handle, **{k: np.asarray(v) for k, v in arrays.items()})
    return path


def _states(result, n_dof: int) -> np.ndarray:
    return np.array(result.states) if len(result.states) else np.zeros((0, n_dof))


def _begin(directory: Path) -> None:
    """Start a run's files in ``directory``: the previous run's summaries go first (so a
    run stopped half way never leaves one beside this run's files), then every other file
    a study writes (whatever the old summary listed is among them), then the temporary
    files a killed run left. Files of other names are left alone."""
    directory.mkdir(parents=True, exist_ok=True)
    for name in STUDY_FILES:  # the summaries first
        stale = directory / name
        if stale.is_file():
            stale.unlink()
    for partial in directory.glob(".*.partial"):
        partial.unlink()


class OutputBusy(RuntimeError):
    """Another run holds the output folder's lock."""


#: the lock file of an output folder (held while a run computes and writes there)
LOCK_NAME = ".scaledskin.lock"


@contextmanager
def output_lock(directory: Path):
    """Hold ``directory``'s lock (made if needed) for the block, so two runs never write
    into one folder; raise :class:`OutputBusy`, naming the other run's process, if it is
    held. The lock file is removed when the block ends (the kernel drops the lock itself
    when a process dies, however it ends; a stale file is then taken over)."""
    import fcntl

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / LOCK_NAME
    for _ in range(10):  # the file may be removed between our open and our flock
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "?"
            os.close(fd)
            raise OutputBusy(f"{directory}: another scaledskin run (process {holder}) is "
                             "writing there; wait for it to end, or give another folder"
                             ) from None
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # locked a file that its holder removed as it ended: take the new one
    else:  # pragma: no cover - ten removals in a row
        raise OutputBusy(f"{directory}: its lock keeps changing hands; try again")
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode("ascii"), 0)
        yield directory
    finally:
        path.unlink(missing_ok=True)  # while held: nobody else holds this file
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


def _format(value: Any) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, bool | np.bool_):
        return str(int(value))
    if isinstance(value, int | np.integer):
        return str(int(value))
    return f"{float(value) + 0.0:.12g}"  # + 0.0: no "-0" in the tables


def _tables(result, directory: Path, table: str, parameter: str) -> list[Path]:
    """Start a path study's files in ``directory`` (:func:`_begin`) and write its tables:
    ``table`` (:meth:`columns`), ``contacts.csv`` (its parameter named ``parameter``) and
    ``states.npz``; returns the paths written."""
    _begin(directory)
    columns = result.columns()
    return [write_csv(directory / table, columns),
            write_csv(directory / "contacts.csv", contact_columns(result, parameter)),
            write_npz(directory / "states.npz",
                      {"states": _states(result, result.model.n_dof), **columns})]


def _energy_summary(result) -> dict[str, Any]:
    """A study's energy balance in its summary: the energy a load cycle dissipated and
    the energy its jumps released (None: no cycle), the largest residual of
    ``W - (U - U_0) - D - R`` over its states, how the work was integrated and the jumps."""
    return {"dissipated_per_cycle": result.dissipated_per_cycle,
            "released_per_cycle": result.released_per_cycle,
            "max_energy_balance": (float(np.abs(result.energy_balance).max())
                                   if len(result.energy) else None),
            "work_quadrature": result.work_quadrature,
            "jumps": [{"at": float(t), "released": float(r)} for t, r in result.jumps]}


def compression_summary(result: CompressionResult) -> dict[str, Any]:
    """The content of ``summary.json``."""
    membrane = result.design.membrane
    return {
        "software": {"name": "scaledskin", "version": __version__},
        "design": result.design.to_dict(),
        "study": {"kind": "compression", "to": result.requested_to, "control": result.control,
                  "steps": result.requested_steps, "cycle": result.cycle,
                  "settings": vars(result.settings)},
        **_energy_summary(result),
        "status": str(result.status),
        "message": result.message,
        "F_cr": result.critical_force,
        "euler_load": membrane.euler_load,
        "F_cr_over_euler": (result.critical_force / membrane.euler_load
                            if result.critical_force else None),
        "converged_states": len(result.end_shortening),
        "step_cuts": result.cuts,
        "bifurcations_delta_L": list(result.bifurcations),
        "folds": list(result.folds),
        "first_contact_delta_L": result.first_contact_delta_L,
        "all_closed_delta_L": result.all_closed_delta_L,
        "mode": result.mode,
        "max_contacts": int(result.n_contacts.max()) if len(result.n_contacts) else 0,
        "max_membrane_strain": (float(result.membrane_strain.max())
                                if len(result.membrane_strain) else None),
        "warnings": list(result.warnings),
        "final": {
            "delta_L": result.end_shortening[-1] if len(result.end_shortening) else None,
            "F_L": result.force[-1] if len(result.force) else None,
            "U": result.energy[-1] if len(result.energy) else None,
        },
    }


def save_compression(result: CompressionResult, directory: str | Path,
                     profile_at: float | None = None,
                     formats: tuple[str, ...] = ("png",)) -> Path:
    """Write every file of a compression study into ``directory`` (created if needed).

    Parameters
    ----------
    result : CompressionResult
    directory : str or Path
        Folder for ``compression.csv``, ``contacts.csv``, ``summary.json``,
        ``compression.png`` and ``shapes.png``.
    profile_at : float, optional
        End shortening (length units) at which to add ``curvature.csv``,
        ``hinge_curvature.csv`` and ``curvature.png``.

    Returns
    -------
    Path
        ``directory``.
    """
    from . import plot  # matplotlib only when a figure is drawn

    formats = figure_formats(formats)
    directory = Path(directory)
    written = _tables(result, directory, "compression.csv", "delta_L")
    summary = compression_summary(result)
    if profile_at is not None and len(result.states):
        index = result.state_index(profile_at)
        profile = result.curvature_at(profile_at)
        hinges = result.hinge_curvatures_at(profile_at)
        with plot.saving_formats(formats):
            written += [write_csv(directory / "curvature.csv", profile),
                        write_csv(directory / "hinge_curvature.csv", hinges),
                        plot.curvature(profile, hinges, result.end_shortening[index],
                                       directory / "curvature.png",
                                       result.design.units.length)]
        summary["profile_delta_L"] = float(result.end_shortening[index])
    if len(result.end_shortening):
        with plot.saving_formats(formats):
            written += [plot.compression_curve(result, directory / "compression.png"),
                        plot.shapes(result, directory / "shapes.png")]
    written = _in_formats(written, formats)
    # last: the summary says the run is complete, and which files are its own
    summary["files"] = sorted(p.name for p in written)
    write_json(directory / "summary.json", summary)
    return directory


def scale_numbers(model) -> dict[tuple[int, int], tuple[str, int | str]]:
    """``(body, polygon)`` to ``(face, number)``: each scale's face and its number on that
    face, 1 at the left clamp (the numbering of the design's scales, left to right); a clamp
    jaw (``model.jaws``, after the rigid bodies in ``model.contact_bodies``) is named
    ``"clamp_left"`` or ``"clamp_right"`` instead of a number; a periodic cell's image of
    its scale ``k`` (after its rigid bodies) ``"next_<k>"``."""
    on_face: dict[str, list[tuple[float, int, int]]] = {"top": [], "bottom": []}
    for b, body in enumerate(model.rigid_bodies):
        for p, poly in enumerate(body.polygons):
            face = "top" if float(np.mean(poly[:, 1])) > 0.0 else "bottom"
            on_face[face].append((float(body.s_range[0]), b, p))
    numbers: dict[tuple[int, int], tuple[str, int | str]] = {
        (b, p): (face, k + 1) for face, scales in on_face.items()
        for k, (_, b, p) in enumerate(sorted(scales))}
    first_jaw = len(model.rigid_bodies)
    for j, jaw in enumerate(model.jaws):
        side = "clamp_left" if jaw.s_range[0] == 0.0 else "clamp_right"
        numbers[(first_jaw + j, 0)] = (jaw.faces[0], side)
    if model.contact is not None and model.contact.image is not None:
        for (b, p), (face, k) in list(numbers.items()):  # a periodic cell's images
            numbers[(first_jaw + b, p)] = (face, f"next_{k}")
    return numbers


def contact_columns(result, parameter: str = "delta_L") -> dict[str, np.ndarray]:
    """``contacts.csv``: one row per penetrating vertex per state; ``body_a``, ``body_b``
    index the model's contact bodies (the rigid bodies, then the clamp jaws), ``face``,
    ``scale_a``, ``scale_b`` name the scales as the design numbers them (1 at the left
    clamp, on each face), or ``clamp_left`` / ``clamp_right`` for a clamp's jaw. The
    second column is the study's parameter, ``parameter``: a compression's ``delta_L``, a
    bending run's ``kappa``."""
    numbers = scale_numbers(result.model)
    rows = []
    for k, contacts in enumerate(result.contacts):
        for c in contacts:
            face, a = numbers.get((c.bodies[0], c.record.poly_a), ("", 0))
            _, b = numbers.get((c.bodies[1], c.record.poly_b), ("", 0))
            at = result.curvature[k] if parameter == "kappa" else result.end_shortening[k]
            rows.append((k, at, c.bodies[0], c.bodies[1], face, a, b,
                         c.record.kind, c.record.into, c.record.delta, c.record.force,
                         *c.record.point))
    names = ["step", parameter, "body_a", "body_b", "face", "scale_a", "scale_b", "kind",
             "penetrating", "penetration", "force", "x", "y"]
    columns = list(zip(*rows, strict=True)) if rows else [[] for _ in names]
    return {n: np.array(v, dtype=object) for n, v in zip(names, columns, strict=True)}


def bending_summary(result: BendingResult) -> dict[str, Any]:
    """The content of ``bending.json``."""
    membrane = result.design.membrane
    k0 = result.initial_stiffness
    return {
        "software": {"name": "scaledskin", "version": __version__},
        "design": result.design.to_dict(),
        "study": {"kind": "bend", "to": result.requested_to, "steps": result.requested_steps,
                  "cycle": result.cycle, "lock_stiffening": result.lock_stiffening,
                  "periodic": result.periodic, "pitch": result.pitch,
                  "settings": vars(result.settings)},
        **_energy_summary(result),
        "status": str(result.status),
        "message": result.message,
        "converged_states": len(result.curvature),
        "step_cuts": result.cuts,
        "bending_stiffness": membrane.bending_stiffness,
        "initial_stiffness": k0,
        "initial_stiffness_over_EI": k0 / membrane.bending_stiffness if k0 else None,
        "first_contact_kappa": result.first_contact_curvature,
        "locking_kappa": result.locking_curvature,
        "locking_kappa_star": (result.locking_curvature * result.turned_length
                               if result.locking_curvature is not None else None),
        "onsets": [{"bodies": list(o["bodies"]), "kappa": o["kappa"]} for o in result.onsets],
        "jam": result.jam,
        "max_contacts": int(result.n_contacts.max()) if len(result.n_contacts) else 0,
        "max_membrane_strain": (float(result.membrane_strain.max())
                                if len(result.membrane_strain) else None),
        "final": {
            "kappa": result.curvature[-1] if len(result.curvature) else None,
            "M": result.moment[-1] if len(result.moment) else None,
            "U": result.energy[-1] if len(result.energy) else None,
        },
    }


def save_bending(result: BendingResult, directory: str | Path,
                 formats: tuple[str, ...] = ("png",)) -> Path:
    """Write every file of a bending study into ``directory`` (created if needed):
    ``bending.csv`` (moment against curvature), ``rotations.csv`` (each scale's turn),
    ``contacts.csv``, ``states.npz``, ``bending.png``, ``shapes.png`` and, last,
    ``bending.json``.

    Returns
    -------
    Path
        ``directory``.
    """
    from . import plot  # matplotlib only when a figure is drawn

    formats = figure_formats(formats)
    directory = Path(directory)
    written = _tables(result, directory, "bending.csv", "kappa")
    written.append(write_csv(directory / "rotations.csv", result.rotation_columns()))
    if len(result.curvature):
        with plot.saving_formats(formats):
            written += [plot.bending_curve(result, directory / "bending.png"),
                        plot.bending_shapes(result, directory / "shapes.png")]
    written = _in_formats(written, formats)
    summary = bending_summary(result)
    summary["files"] = sorted(p.name for p in written)
    write_json(directory / "bending.json", summary)
    return directory


def landscape_summary(result: LandscapeResult) -> dict[str, Any]:
    """The content of ``modes.json``."""
    return {
        "software": {"name": "scaledskin", "version": __version__},
        "design": result.design.to_dict(),
        "study": {"kind": "landscape", "end_shortening_star": result.end_shortening_star,
                  "settings": vars(result.settings)},
        "U0": result.U0,
        "status": str(result.status),
        "message": result.message,
        "jammed": result.jammed,
        "jam": result.jam,
        "reached_mirror": result.reached_mirror,
        "mode_ii": result.mode_ii_verdict,
        "bifurcations": [{"delta_T_star": b} for b in result.bifurcations],
        "folds": list(result.folds),
        "modes": [m.to_dict() for m in result.modes],
        **_loop_summary(result.loop),
    }


def _loop_summary(loop) -> dict[str, Any]:
    """A landscape's load cycle in its summary (nothing without one)."""
    if loop is None:
        return {}
    balance = loop.energy_balance
    return {"loop": {"status": str(loop.status), "message": loop.message,
                     "states": len(loop.work),
                     "dissipated_per_cycle": loop.dissipated_per_cycle,
                     "released_per_cycle": loop.released_per_cycle,
                     "work_quadrature": loop.work_quadrature,
                     "jumps": [{"delta_T_star": float(t), "released": float(r)}
                               for t, r in loop.jumps],
                     "work_per_cycle": float(loop.work[-1]) if len(loop.work) else None,
                     "max_energy_balance": (float(np.abs(balance).max()) if len(balance)
                                            else None),
                     "snaps": list(loop.snaps)}}


def save_landscape(result: LandscapeResult, directory: str | Path,
                   formats: tuple[str, ...] = ("png",)) -> Path:
    """Write every file of a landscape study into ``directory`` (created if needed).

    Parameters
    ----------
    result : LandscapeResult
    directory : str or Path
        Folder for ``landscape.csv``, ``modes.json``, ``landscape.png`` and ``shapes.png``;
        with a load cycle, ``loop.csv`` and ``loop.png`` too.

    Returns
    -------
    Path
        ``directory``.
    """
    from . import plot  # matplotlib only when a figure is drawn

    formats = figure_formats(formats)
    directory = Path(directory)
    _begin(directory)
    columns = result.columns()
    written = [write_csv(directory / "landscape.csv", columns),
               write_npz(directory / "states.npz",
                         {"states": _states(result, result.model.n_dof + 1), **columns})]
    if result.loop is not None:
        written.append(write_csv(directory / "loop.csv", result.loop.columns()))
    if len(result.delta_T_star):
        with plot.saving_formats(formats):
            written += [plot.landscape_curves([result], directory / "landscape.png"),
                        plot.mode_shapes(result, directory / "shapes.png")]
            if result.loop is not None and len(result.loop.work):
                written.append(plot.probe_loop(result, directory / "loop.png"))
    written = _in_formats(written, formats)
    summary = landscape_summary(result)  # last: the run is complete, these are its files
    summary["files"] = sorted(p.name for p in written)
    write_json(directory / "modes.json", summary)
    return directory


def load_result(directory: str | Path) -> CompressionResult | LandscapeResult:
    """Read back a study saved by :func:`save`: the design, the status, every array exactly
    (from ``states.npz``), the deformed states, and the model rebuilt from the design, so
    the result plots, profiles and saves as the original did. A landscape's start
    compression is not saved (``start`` is None); its load cycle comes back from
    ``loop.csv``, to the 12 significant digits of the table, without its states.

    Parameters
    ----------
    directory : str or Path
        A folder written by :func:`save` (``summary.json`` or ``modes.json`` in it).

    Raises
    ------
    FileNotFoundError
        The folder holds no complete study (its summary is written last).
    ValueError
        The files do not belong together (another version's, edited by hand).
    """
    from ..design import design_from_dict
    from ..model.assembly import build_model
    from ..model.energy import evaluate
    from ..solve.newton import SolverSettings
    from ..solve.status import Status
    from ..studies.landscape import Mode

    directory = Path(directory)
    kind = next((name for name in SUMMARIES if (directory / name).is_file()), None)
    if kind is None:
        raise FileNotFoundError(f"{directory}: no summary.json, modes.json or bending.json, so "
                                "no complete "
                                "study (a run writes its summary last)")
    summary = json.loads((directory / kind).read_text(encoding="utf-8"))
    design = design_from_dict(summary["design"], source=str(directory / kind))
    try:
        with np.load(directory / "states.npz") as data:
            arrays = {k: data[k] for k in data.files}
    except FileNotFoundError:
        raise FileNotFoundError(f"{directory}: no states.npz beside {kind} (a study saved by "
                                "scaledskin 0.2 or later has one)") from None
    if "states" not in arrays:
        raise ValueError(f"{directory / 'states.npz'}: holds no states")
    model = build_model(design)
    if summary["study"].get("control") == "force":  # the load DOF follows the model's
        from ..studies.compression import force_problem

        model = force_problem(model)[0]
    if kind == "bending.json" and summary["study"].get("periodic"):  # the chain's cell
        from ..model.cell import cell_model

        model = cell_model(design)
    elif kind == "bending.json":  # the right clamp's x is free
        from ..studies.bend import bending_model

        model = bending_model(model)
    states = tuple(arrays.pop("states"))
    n = model.n_dof
    if any(len(q) not in (n, n + 1) for q in states):
        raise ValueError(f"{directory}: the states do not fit the design's model ({n} DOFs)")
    contacts = tuple(evaluate(model, q[:n], False).contacts for q in states)
    settings = SolverSettings(**summary["study"]["settings"])
    version = summary["software"]["version"]
    status, message = Status(summary["status"]), summary.get("message") or ""
    if kind == "bending.json":
        return _bending_result(design, model, summary, arrays, states, contacts, status,
                               message, settings, version)
    if kind == "summary.json":
        study = summary["study"]
        return CompressionResult(
            design=design, model=model, end_shortening=arrays["delta_L"],
            force=arrays["F_L"], energy=arrays["U"], membrane_energy=arrays["U_membrane"],
            contact_energy=arrays["U_contact"], mid_deflection=arrays["y_mid"],
            n_contacts=arrays["n_contacts"], stable=arrays["stable"].astype(bool),
            iterations=arrays["iterations"], states=states, contacts=contacts,
            membrane_strain=arrays["membrane_strain"],
            **_balance_arrays(arrays, study, summary, len(states)), status=status,
            message=message,
            cuts=int(summary.get("step_cuts", 0)),
            bifurcations=tuple(summary.get("bifurcations_delta_L", ())),
            folds=tuple(summary.get("folds", ())),
            requested_to=float(study["to"]), requested_steps=int(study["steps"]),
            control=study.get("control", "displacement"),
            settings=settings, version=version)
    return LandscapeResult(
        design=design, model=model,
        end_shortening_star=float(summary["study"]["end_shortening_star"]),
        delta_T_star=arrays["delta_T_star"], F_T_star=arrays["F_T_star"],
        U_star=arrays["U_star"], n_contacts=arrays["n_contacts"], branch=arrays["branch"],
        states=states, contacts=contacts,
        modes=tuple(Mode.from_dict(m) for m in summary["modes"]),
        bifurcations=tuple(b["delta_T_star"] for b in summary["bifurcations"]),
        jammed=bool(summary["jammed"]), status=status, message=message,
        U0=float("nan") if summary["U0"] is None else float(summary["U0"]),
        settings=settings, version=version, start=None, jam=summary.get("jam"),
        reached_mirror=bool(summary.get("reached_mirror", True)),
        folds=tuple(summary.get("folds", ())), loop=_read_loop(directory, summary))


def _read_loop(directory: Path, summary: dict):
    """A saved landscape's load cycle from ``loop.csv`` and its summary (None without
    one; its states are not saved)."""
    from ..solve.status import Status
    from ..studies.probe_loop import ProbeLoop

    saved = summary.get("loop")
    if saved is None:
        return None
    table = np.genfromtxt(directory / "loop.csv", delimiter=",", names=True, ndmin=1)
    return ProbeLoop(
        delta_T_star=table["delta_T_star"], F_T_star=table["F_T_star"], energy=table["U"],
        work=table["W"], dissipated=table["D"], n_contacts=table["n_contacts"].astype(int),
        released=(table["R"] if "R" in table.dtype.names else np.zeros(len(table))),
        jumps=tuple((j["delta_T_star"], j["released"]) for j in saved.get("jumps", ())),
        work_quadrature=saved.get("work_quadrature", "trapezoid"),
        snaps=tuple(saved.get("snaps", ())), status=Status(saved["status"]),
        message=saved.get("message") or "")


def _balance_arrays(arrays, study, summary, n: int) -> dict:
    """A saved study's energy balance: ``work``, ``dissipated``, ``released`` (zeros for
    files written before they were), ``cycle``, and from the ``summary`` how the work was
    integrated and the jumps."""
    return {"work": arrays["W"] if "W" in arrays else np.zeros(n),
            "dissipated": arrays["D"] if "D" in arrays else np.zeros(n),
            "released": arrays["R"] if "R" in arrays else np.zeros(n),
            "cycle": bool(study.get("cycle", False)),
            "work_quadrature": summary.get("work_quadrature", "trapezoid"),
            "jumps": tuple((j["at"], j["released"]) for j in summary.get("jumps", ()))}


def _bending_result(design, model, summary, arrays, states, contacts, status, message,
                    settings, version) -> BendingResult:
    """A :class:`BendingResult` from its saved arrays (the scales' turns recomputed from
    the states, as the run computed them)."""
    from ..studies.bend import scale_rotations

    study = summary["study"]
    turn, relative = scale_rotations(model, np.array(states).reshape(len(states), -1))
    return BendingResult(
        design=design, model=model, curvature=arrays["kappa"], moment=arrays["M"],
        energy=arrays["U"], membrane_energy=arrays["U_membrane"],
        contact_energy=arrays["U_contact"], end_shortening=arrays["delta_L"],
        n_contacts=arrays["n_contacts"], stable=arrays["stable"].astype(bool),
        iterations=arrays["iterations"], scale_rotation=turn, relative_rotation=relative,
        states=states, contacts=contacts, membrane_strain=arrays["membrane_strain"],
        **_balance_arrays(arrays, study, summary, len(states)),
        status=status, message=message, cuts=int(summary.get("step_cuts", 0)),
        jam=summary.get("jam"), requested_to=float(study["to"]),
        requested_steps=int(study["steps"]), lock_stiffening=float(study["lock_stiffening"]),
        periodic=bool(study.get("periodic", False)), settings=settings, version=version)
