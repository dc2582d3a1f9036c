"""The ``scaledskin`` command. Sits on top of everything; nothing imports it.

``compress``, ``landscape`` and ``bend`` write what they have, then exit by the study's status: 0
``converged`` or ``jammed`` (a verdict on the design), 1 for a study that stopped early
(``diverged``, ``nonfinite``, ``step_limit``), 130 ``interrupted`` (a signal or
``--max-seconds``); errors in the input exit 2 (before anything is computed), an error of
the tool itself 3, results that could not be written (a full disk) 4.
``reproduce`` exits 0 when its studies ran: a paper design that jams is one of the paper's
findings, reported in ``report.md``.
"""

from __future__ import annotations

import os
import signal
import sys
from collections import Counter
from pathlib import Path

import click
from tqdm import tqdm

from .._version import __version__
from ..design import DesignError, load_design
from ..solve.status import StudyArgumentError
from ..studies.compression import check_arguments as check_compression
from ..studies.compression import compress
from ..studies.size import StudyTooLarge
from .io import save

__all__ = ["main"]


def _fail(message: str, code: int = 2) -> None:
    click.echo(f"scaledskin: {message}", err=True)
    sys.exit(code)


#: exit codes (README, "Exit codes")
EXIT_FAILED, EXIT_INPUT, EXIT_INTERNAL, EXIT_OUTPUT, EXIT_INTERRUPTED = 1, 2, 3, 4, 130


def _cycle_energy(result, force: str, length: str, lead: str = "; ",
                  tail: str = " over the cycle") -> str:
    """A load cycle's energies for the closing line: what friction dissipated, and what
    the path's jumps released where the work was integrated between the states."""
    released = result.released_per_cycle
    return (f"{lead}dissipated {result.dissipated_per_cycle:.4g} {force} {length}"
            + (f", released {released:.4g} {force} {length} in snaps" if released else "")
            + tail)


def _fail_unless_converged(study: str, result) -> None:
    """Exit by the result's status (``str()``: a string or a ``str``-valued enum):
    ``converged`` 0; ``jammed`` 0 too, with a note (a verdict on the design, not a
    failure); ``interrupted`` 130; any other :data:`EXIT_FAILED`."""
    status = str(result.status)
    if status == "converged":
        return
    if status == "jammed":
        click.echo(f"scaledskin: {study} jammed, a verdict on the design: "
                   f"{result.message or 'no message'}", err=True)
        return
    code = EXIT_INTERRUPTED if status == "interrupted" else EXIT_FAILED
    _fail(f"{study} stopped early ({status}): {result.message or 'no message'} "
          "(the states reached are saved)", code)


def _internal(study: str, exc: BaseException) -> None:
    """Exit 3 for an error of the tool itself (not of the input): the message, and the
    traceback with ``SCALEDSKIN_DEBUG=1``."""
    if os.environ.get("SCALEDSKIN_DEBUG"):
        raise exc
    _fail(f"internal error while computing the {study} ({type(exc).__name__}: {exc}); this "
          "is a bug, not your input: please report it with the design file "
          "(SCALEDSKIN_DEBUG=1 shows the traceback)", EXIT_INTERNAL)


def _out_folder(out: Path) -> None:
    """Check, before any computing, that ``out`` can be made and written (exit 2); it is
    made when the results are saved."""
    text = str(out).strip()
    if not text or text == "." or out.resolve() == Path(out.resolve().anchor):
        _fail(f"--out {str(out)!r}: give a folder of its own for the results")
    if out.exists() and not out.is_dir():
        _fail(f"--out {out}: is a file, not a folder")
    parent = out.resolve()
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        _fail(f"--out {out}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        _fail(f"--out {out}: {parent} is not writable")


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="scaledskin")
def main() -> None:
    """Buckling, folding and jamming of soft membranes covered with rigid scales."""


def _stop_on_signals() -> None:
    """SIGINT (Ctrl-C) and SIGTERM ask the running study to stop at its next step (status
    ``interrupted``, what was reached is written); a second signal stops at once. A flag,
    not an exception: a signal that raised inside a compiled kernel would corrupt the call."""
    from ..solve.interrupt import clear_stop, request_stop

    clear_stop()

    def handler(signum, frame):
        if request_stop():  # already asked once: stop now
            raise KeyboardInterrupt

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)


def _exit_on_signals(out: Path) -> None:
    """Ctrl-C and SIGTERM end ``reproduce`` at once (exit 130), for a process that only
    waits on its workers: an exception would wait for the pool to shut down, the running
    studies finishing first. Each worker exits as soon as its parent is gone
    (``reproduce._worker_start``); the folder's lock goes with the process."""

    def handler(signum, frame):
        sys.stderr.write(f"scaledskin: interrupted; {out / 'report.md'} is not written (the "
                         "studies that finished are in their folders)\n")
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)


#: the command-line option of each study argument, for messages about it
OPTIONS = {"to": "--to", "steps": "--steps", "end_shortening_star": "--end-shortening-star",
           "max_seconds": "--max-seconds"}


def _argument_error(exc: StudyArgumentError, options: dict | None = None) -> None:
    """Exit 2 with the message, prefixed by the option at fault where there is one
    (``options``: a command's own names for the study's arguments, over :data:`OPTIONS`)."""
    option = {**OPTIONS, **(options or {})}.get(exc.argument or "")
    _fail(f"{option}: {exc}" if option and not isinstance(exc, StudyTooLarge) else str(exc))


def _advance(bar):
    """A study's ``progress(done, total)`` shown on a tqdm bar."""

    def advance(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.update(done - bar.n)

    return advance


def _check(check, options: dict | None = None) -> None:
    """Run a study's argument check (before any file is touched); exit 2 if it fails,
    naming the option (``options`` as :func:`_argument_error`'s)."""
    try:
        check()
    except StudyArgumentError as exc:
        _argument_error(exc, options)


def _run_study(study: str, out: Path, compute, **save_options):
    """Compute a study into ``out`` under the folder's lock, save it and return the result;
    every way it can fail exits with its code (README, "Exit codes")."""
    from .io import OutputBusy, output_lock

    _stop_on_signals()
    try:
        with output_lock(out):
            try:
                result = compute()
            except StudyArgumentError as exc:
                _argument_error(exc)
            except Exception as exc:  # noqa: BLE001 - the tool's own error, said as such
                _internal(study, exc)
            try:
                save(result, out, **save_options)
            except OSError as exc:
                _fail(f"the {study} ran ({result.status}) but its files could not be written "
                      f"into {out}: {exc.strerror or exc}; free space or choose another "
                      "--out", EXIT_OUTPUT)
            except Exception as exc:  # noqa: BLE001
                _internal(f"{study}'s files", exc)
    except OutputBusy as exc:
        _fail(f"--out {exc}")
    except KeyboardInterrupt:  # a second Ctrl-C, outside the path's steps
        _fail(f"the {study} was stopped at once; {out} holds what was written before",
              EXIT_INTERRUPTED)
    except OSError as exc:
        _fail(f"--out {out}: cannot write there ({exc.strerror or exc})")
    return result


_FORMAT = click.option(
    "--format", "formats", default="png", show_default=True, metavar="LIST",
    help="the figures' formats, comma-separated: png, svg, pdf (e.g. png,svg)")


def _formats(text: str) -> tuple[str, ...]:
    """``--format``'s list, checked (exit 2 with the choices)."""
    from .io import figure_formats

    try:
        return figure_formats(text.split(","))
    except ValueError as exc:
        _fail(f"--format: {exc}")


_CYCLE = click.option(
    "--cycle", is_flag=True,
    help="load to --to and back to 0 in as many steps again: the hysteresis loop of rubbing "
    "scales, and the energy the cycle dissipates")
_MAX_SECONDS = click.option(
    "--max-seconds", "max_seconds", type=click.FloatRange(min=0, min_open=True), default=None,
    help="time budget: past it the study ends `interrupted`, what it reached saved")
_ALLOW_LARGE = click.option(
    "--allow-large", is_flag=True,
    help="run a study estimated beyond the size limits (README, \"Size limits\")")


@main.command("compress")
@click.argument("design_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--to", "to", type=float, required=True,
              help="final end shortening delta_L (with --control force: the final load)")
@click.option("--control", type=click.Choice(["displacement", "force"]),
              default="displacement", show_default=True,
              help="prescribe the end shortening, or a dead compressive load on the moving "
              "clamp (its limit points passed by arc length, snap-through reported)")
@click.option("--steps", type=click.IntRange(min=1), default=100, show_default=True,
              help="number of equal steps (each cut adaptively when needed)")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for compression.csv, summary.json and the figures")
@click.option("--profile-at", "profile_at", type=float, default=None,
              help="also write curvature.csv and curvature.png at this delta_L")
@_MAX_SECONDS
@_ALLOW_LARGE
@_FORMAT
@click.option("--quiet", is_flag=True, help="no progress bar")
@_CYCLE
def compress_command(design_file: Path, to: float, control: str, steps: int, out: Path,
                     profile_at: float | None, max_seconds: float | None, allow_large: bool,
                     formats: str, quiet: bool, cycle: bool) -> None:
    """Compress DESIGN_FILE (TOML) by end shortening (or a dead load) from 0 to --to."""
    figures = _formats(formats)
    try:
        design = load_design(design_file)
    except DesignError as exc:
        _fail(str(exc))
    if profile_at is not None and control == "displacement" and not 0 <= profile_at <= to:
        _fail(f"--profile-at {profile_at:g} lies outside the run (0 to --to {to:g})")
    _check(lambda: check_compression(design, to, steps, max_seconds, allow_large, control))
    _out_folder(out)
    total = 2 * steps if cycle else steps
    with tqdm(total=total, desc="compress", unit="step", disable=quiet, leave=False) as bar:
        result = _run_study(
            "compression", out,
            lambda: compress(design, to=to, steps=steps, max_seconds=max_seconds,
                             allow_large=allow_large, progress=_advance(bar),
                             control=control, cycle=cycle),
            profile_at=profile_at, formats=figures)
    f_cr, first = result.critical_force, result.first_contact_delta_L
    reached = (f"{len(result.end_shortening)} states to delta_L = "
               f"{result.end_shortening[-1]:.6g}" if len(result.end_shortening)
               else "no state")
    click.echo(
        f"{result.status}: {reached}; F_cr = "
        + (f"{f_cr:.6g}" if f_cr is not None else "not reached")
        + f"; mode {result.mode or '-'}; first contact at "
        + (f"delta_L = {first:.4g}" if first is not None else "none")
        + (_cycle_energy(result, design.units.force, design.units.length) if cycle else "")
        + f"; files in {out}"
    )
    for warning in result.warnings:
        click.echo(f"scaledskin: warning: {warning}", err=True)
    _fail_unless_converged("compression", result)


@main.command("landscape")
@click.argument("design_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--end-shortening-star", "star", type=float, default=0.1, show_default=True,
              help="delta_L / L_m held during the probe")
@click.option("--steps", type=click.IntRange(min=8), default=120, show_default=True,
              help="probe steps over the whole sweep")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for landscape.csv, modes.json and the figures")
@click.option("--cycle", is_flag=True,
              help="also push the probe across and back with the scales' friction: the "
              "hysteresis loop (loop.csv, loop.png) and the energy it dissipates")
@_MAX_SECONDS
@_ALLOW_LARGE
@_FORMAT
@click.option("--quiet", is_flag=True, help="no progress bar")
def landscape_command(design_file: Path, star: float, steps: int, out: Path, cycle: bool,
                      max_seconds: float | None, allow_large: bool, formats: str,
                      quiet: bool) -> None:
    """Probe the energy landscape of DESIGN_FILE: sweep the mid-point across the modes
    (--cycle: and across and back, the loop of rubbing scales)."""
    from ..studies.landscape import check_arguments as check_landscape
    from ..studies.landscape import landscape

    figures = _formats(formats)
    try:
        design = load_design(design_file)
    except DesignError as exc:
        _fail(str(exc))
    _check(lambda: check_landscape(design, star, steps, max_seconds, allow_large))
    _out_folder(out)
    with tqdm(total=steps, desc="landscape", unit="step", leave=False, disable=quiet) as bar:
        result = _run_study(
            "landscape", out,
            lambda: landscape(design, end_shortening_star=star, steps=steps,
                              max_seconds=max_seconds, allow_large=allow_large,
                              progress=_advance(bar), cycle=cycle), formats=figures)
    modes = ", ".join(f"{m.kind} at {m.delta_T_star:+.3f} ({m.verdict})" for m in result.modes)
    jam = " (jammed)" if result.jammed and result.status != "jammed" else ""
    loop = ""
    if result.loop is not None:
        units = design.units
        loop = f"; the loop {result.loop.status}" + (
            _cycle_energy(result.loop, units.force, units.length, lead=", ", tail="")
            if result.loop.dissipated_per_cycle is not None else "")
    click.echo(f"{result.status}{jam}: modes {modes or 'none'}{loop}; "
               f"files in {out}")
    _fail_unless_converged("landscape", result)


@main.command("bend")
@click.argument("design_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--to-curvature", "to", type=float, required=True,
              help="final mean curvature kappa (1/length; total turn over L_m), signed: "
              "positive puts the top face on the intrados")
@click.option("--steps", type=click.IntRange(min=1), default=100, show_default=True,
              help="number of equal steps (each cut adaptively when needed)")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for bending.csv, bending.json and the figures")
@_CYCLE
@click.option("--periodic", is_flag=True,
              help="bend the endless chain the design is a stretch of (every scale group "
              "repeating at one pitch): its periodic cell, one pitch with the next pitch's "
              "scales as images; |kappa| p at most a quarter turn")
@_MAX_SECONDS
@_ALLOW_LARGE
@_FORMAT
@click.option("--quiet", is_flag=True, help="no progress bar")
def bend_command(design_file: Path, to: float, steps: int, out: Path, cycle: bool,
                 periodic: bool, max_seconds: float | None, allow_large: bool, formats: str,
                 quiet: bool) -> None:
    """Bend DESIGN_FILE purely: turn the clamps in opposite senses to --to-curvature, the
    axial force free; moment against curvature, contact onsets and the lock (--periodic:
    the endless chain's, by its periodic cell)."""
    from ..studies.bend import bend
    from ..studies.bend import check_arguments as check_bend

    figures = _formats(formats)
    try:
        design = load_design(design_file)
    except DesignError as exc:
        _fail(str(exc))
    try:
        _check(lambda: check_bend(design, to, steps, max_seconds, allow_large, periodic),
               {"to": "--to-curvature"})
    except DesignError as exc:  # --periodic of a design that is no chain
        _fail(f"--periodic: {exc}")
    _out_folder(out)
    total = 2 * steps if cycle else steps
    with tqdm(total=total, desc="bend", unit="step", leave=False, disable=quiet) as bar:
        result = _run_study(
            "bending study", out,
            lambda: bend(design, to=to, steps=steps, max_seconds=max_seconds,
                         allow_large=allow_large, progress=_advance(bar), cycle=cycle,
                         periodic=periodic),
            formats=figures)
    unit = design.units.length
    reached = (f"{len(result.curvature)} states to kappa = {result.curvature[-1]:.6g} 1/{unit}"
               if len(result.curvature) else "no state")
    first, lock = result.first_contact_curvature, result.locking_curvature
    cell = f" (periodic cell, pitch {result.pitch:.6g} {unit})" if periodic else ""
    click.echo(f"{result.status}{cell}: {reached}; first contact at "
               + (f"kappa = {first:.4g}" if first is not None else "none")
               + "; locks at " + (f"kappa = {lock:.4g}" if lock is not None else "none")
               + (_cycle_energy(result, design.units.force, unit)
                  if cycle and result.dissipated_per_cycle is not None else "")
               + f"; files in {out}")
    _fail_unless_converged("bending study", result)


@main.command("reproduce")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
              default=Path("results"), show_default=True, help="directory for figures and report")
@click.option("--only", multiple=True, help="run only this study (repeatable), e.g. fig2b")
@click.option("--rigid-only", is_flag=True,
              help="only the rigid bond with the default limits (neither the calibrated "
              "compliant bond nor the plain model)")
@click.option("--no-plain", "no_plain", is_flag=True,
              help="not the plain model too (the rigid bond with every limit off)")
@click.option("--tolerance", "tolerance", multiple=True, metavar="NAME=VALUE",
              help="an agreement tolerance of the report (repeatable), e.g. P2=0.1")
@click.option("--sensitivity", is_flag=True,
              help="also P7-P11 over the parameters the paper leaves unstated (t_m/L_m, "
              "E_ct/E; see `scaledskin sensitivity`): a sentence each in the report")
@_FORMAT
@click.option("--quiet", is_flag=True, help="no progress bar")
def reproduce_command(out: Path, only: tuple[str, ...], rigid_only: bool, no_plain: bool,
                      tolerance: tuple[str, ...], sensitivity: bool, formats: str,
                      quiet: bool) -> None:
    """Regenerate the paper's studies and write OUT/report.md beside the paper's numbers."""
    from .reproduce import STUDIES, reproduce

    figures = _formats(formats)
    unknown = sorted(set(only) - set(STUDIES))
    if unknown:
        _fail(f"unknown study {', '.join(unknown)}; choose from {', '.join(STUDIES)}")
    from ..paper.tolerances import resolved

    overrides = {}
    for item in tolerance:
        key, _, value = item.partition("=")
        try:
            overrides[key.strip()] = float(value)
        except ValueError:
            _fail(f"--tolerance {item!r}: give NAME=VALUE with a number, e.g. P2=0.1")
    try:
        resolved(overrides)
    except KeyError as exc:
        _fail(f"--tolerance: {exc.args[0]}")
    from .io import OutputBusy, output_lock

    _out_folder(out)
    _exit_on_signals(out)
    _warm_kernels(quiet)
    try:
        with output_lock(out), tqdm(desc="paper designs", unit="design",
                                    disable=quiet) as bar:

            def advance(done: int, total: int, note: str) -> None:
                bar.total = total
                bar.set_postfix_str(note, refresh=False)
                bar.update(done - bar.n)

            report = reproduce(out, list(only) or None, calibrated=not rigid_only,
                               tolerances=overrides or None, progress=advance,
                               plain=not (rigid_only or no_plain),
                               sensitivity=sensitivity, formats=figures)
    except OutputBusy as exc:
        _fail(f"--out {exc}")
    except OSError as exc:
        _fail(f"the results could not be written into {out}: {exc.strerror or exc}",
              EXIT_OUTPUT)
    rigid, calibrated = report.agreed
    n = len(report.rigid)
    click.echo(f"rigid bond (the paper's model): {rigid}/{n} findings agree with the paper"
               + ("" if calibrated is None else
                  f"; calibrated bond (E_b = {report.bond['modulus']:g}, fitted to P2): "
                  f"{calibrated}/{n}")
               + ("" if report.plain is None else
                  f"; rigid bond, no limits: {report.plain_agreed}/{n}")
               + f"; report: {out / 'report.md'}")


@main.command("sensitivity")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
              default=Path("results") / "sensitivity", show_default=True,
              help="directory for sensitivity.csv, .md and .png")
@click.option("--thickness-star", "thickness", multiple=True, type=float,
              help="a membrane thickness ratio t_m/L_m of the grid (repeatable; default "
              "0.014, 0.021, 0.028, 0.035, 0.042)")
@click.option("--modulus-ratio", "modulus", multiple=True, type=float,
              help="a contact modulus ratio E_ct/E of the grid (repeatable; default 6.67, "
              "66.7, 667, 6667)")
@click.option("--no-limits", "plain", is_flag=True,
              help="every limit off (the paper's plain model; slower: nothing jams)")
@click.option("--workers", type=click.IntRange(min=0), default=None,
              help="worker processes (default: one per core; 0: in this process)")
@click.option("--quiet", is_flag=True, help="no progress bar")
def sensitivity_command(out: Path, thickness: tuple[float, ...], modulus: tuple[float, ...],
                        plain: bool, workers: int | None, quiet: bool) -> None:
    """Findings P7-P11 over the parameters the paper leaves unstated for its normalised
    studies (membrane thickness t_m/L_m, contact modulus ratio E_ct/E): where each holds.
    The defaults stay the experiment's; this measures, it does not tune."""
    from ..paper.sensitivity import MODULUS_RATIOS, NORMALISED, THICKNESS_STARS
    from ..sweeps.workers import default_workers
    from .sensitivity import check_grid, run_sensitivity, write_sensitivity

    thickness, modulus = thickness or THICKNESS_STARS, modulus or MODULUS_RATIOS
    try:
        check_grid(thickness, modulus)
    except ValueError as exc:
        _fail(f"--thickness-star and --modulus-ratio: {exc}")
    _out_folder(out)
    _exit_on_signals(out)
    _warm_kernels(quiet)
    jobs = len(thickness) * len(modulus) * len(NORMALISED)
    try:
        with tqdm(total=jobs, desc="sensitivity", unit="figure", disable=quiet) as bar:
            result = run_sensitivity(thickness, modulus, plain=plain,
                                     workers=default_workers() if workers is None
                                     else workers,
                                     progress=lambda done, total: bar.update(done - bar.n))
        write_sensitivity(result, out)
    except OSError as exc:
        _fail(f"the results could not be written into {out}: {exc.strerror or exc}",
              EXIT_OUTPUT)
    for key in result.keys:
        click.echo(result.sentence(key))
    click.echo(f"table: {out / 'sensitivity.md'}")


def _warm_kernels(quiet: bool) -> None:
    """Make the compiled kernels ready in this process before workers start, saying so:
    on a fresh install the compilation takes minutes, and the workers would otherwise
    each compile the same kernels in silence behind a bar at 0."""
    from ..studies.warmup import warm_kernels

    if not quiet:
        click.echo("preparing the compiled kernels (loaded from the disk cache in about a "
                   "second; the first run after an install compiles them: 1-3 min on 2 "
                   "cores) ...", err=True)
    seconds = warm_kernels()
    if not quiet:
        click.echo(f"kernels ready in {seconds:.0f} s", err=True)


def _progress_bar(total: int, quiet: bool, desc: str):
    return tqdm(total=total, desc=desc, unit="design", disable=quiet, smoothing=0.1)


def _sweep_progress(bar):
    def update(p):
        bar.set_postfix_str(f"done {p.done}, failed {p.failed}, running {p.running}",
                            refresh=False)
        bar.update(1)

    return update


@main.command("sweep")
@click.argument("sweep_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="the store file (SQLite; created if missing, resumed if not)")
@click.option("--workers", type=click.IntRange(min=0), default=None,
              help="local worker processes [default: every core; 0: in this process]")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="a running dask.distributed scheduler, e.g. tcp://host:8786")
@click.option("--quiet", is_flag=True, help="no progress bar")
def sweep_command(sweep_file: Path, out: Path, workers: int | None, scheduler: str | None,
                  quiet: bool) -> None:
    """Compute every design of SWEEP_FILE (TOML) that the store --out lacks.

    Each design is committed as it finishes; a sweep stopped at any moment and started
    again with the same command computes only what is missing. Exits 0 when every design
    has its row (failed designs included: their status is in the table)."""
    from ..sweeps import StoreError, SweepError, load_sweep
    from ..sweeps.run import sweep

    try:
        spec = load_sweep(sweep_file)
    except SweepError as exc:
        _fail(str(exc))
    bar = None
    if workers != 0 and not scheduler:  # local workers would each compile on a cold cache
        _warm_kernels(quiet)

    def start(todo: int, stored: int, others: int) -> None:
        nonlocal bar
        where = (f"on {scheduler}" if scheduler else "in this process" if workers == 0 else
                 f"on {workers if workers is not None else 'all'} local workers")
        click.echo(f"{len(spec)} grid points, {stored} already in {out}, {todo} to compute "
                   f"{where}", err=True)
        if others:
            click.echo(f"note: {others} of the stored designs were computed by another "
                       f"scaledskin version than {__version__}; their rows are kept (the "
                       "version column says which)", err=True)
        bar = _progress_bar(todo, quiet, "sweep")

    try:
        summary = sweep(spec, out, workers=workers, scheduler=scheduler,
                        progress=lambda p: _sweep_progress(bar)(p), on_start=start)
    except (StoreError, SweepError, RuntimeError) as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        _fail(f"interrupted; every finished design is in {out}: run the same command again "
              "to compute the rest", 130)
    finally:
        if bar is not None:
            bar.close()
    click.echo(f"{summary.computed} computed ({summary.failed} failed), {summary.skipped} "
               f"already stored; {summary.designs} designs in {out}")


def _writable(path: Path, suffixes: tuple[str, ...] = ()) -> None:
    """Exit 2 unless ``path`` can be written (its folder is made), before any work."""
    if suffixes and path.suffix.lower() not in suffixes:
        _fail(f"{path}: give a file ending in {', '.join(suffixes)}")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        _fail(f"{path}: cannot write there ({exc.strerror})")
    if path.is_dir():
        _fail(f"{path}: is a folder; give a file")


def _open(store: Path):
    from ..sweeps import StoreError, open_store

    try:
        return open_store(store)
    except StoreError as exc:
        _fail(str(exc))


@main.command("table")
@click.argument("store", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--format", "fmt", type=click.Choice(["csv", "parquet"]), default="csv",
              show_default=True)
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="file to write [default: standard output, csv only]")
def table_command(store: Path, fmt: str, out: Path | None) -> None:
    """Write the rows of STORE, one per design, sorted by design id."""
    import csv

    from ..sweeps import StoreError

    if out is not None:
        _writable(out)
    with _open(store) as db:
        records = db.records()
        if not records:
            click.echo(f"{store}: the store holds no design yet", err=True)
        if fmt == "parquet":
            if out is None:
                _fail("--format parquet needs --out FILE")
            try:
                frame = db.to_pandas()
                frame.to_parquet(out, index=False)
            except (ImportError, StoreError) as exc:
                _fail(f"--format parquet needs pandas and pyarrow ({exc}); "
                      "pip install pyarrow, or use --format csv")
            click.echo(f"{len(records)} designs written to {out}", err=True)
            return
    columns: dict[str, None] = {}
    for record in records:
        columns.update(dict.fromkeys(record))
    handle = open(out, "w", newline="", encoding="utf-8") if out else sys.stdout  # noqa: SIM115
    try:
        writer = csv.DictWriter(handle, fieldnames=list(columns), lineterminator="\n")
        writer.writeheader()
        writer.writerows(records)
    finally:
        if out:
            handle.close()
            click.echo(f"{len(records)} designs written to {out}", err=True)


@main.command("map")
@click.argument("store", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--x", "x", required=True, help="parameter on the horizontal axis, e.g. t_star")
@click.option("--y", "y", required=True, help="parameter on the vertical axis, e.g. d_star")
@click.option("--facet", default=None, help="one panel per value of this parameter")
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="the figure (PNG)")
def map_command(store: Path, x: str, y: str, facet: str | None, out: Path) -> None:
    """Draw the mode II stability map of STORE over two of its parameters (a store of
    bending runs: where each design locks)."""
    from .maps import lock_class, lock_map, map_class, stability_map

    _writable(out, (".png", ".pdf", ".svg"))
    with _open(store) as db:
        entries = db.entries()
        records = [{**e.row.get("params", {}), **e.row} for e in entries]
    designs = [e.design for e in entries if e.design]
    length = (designs[0].get("units") or {}).get("length", "mm") if designs else "mm"
    if not records:
        _fail(f"{store}: the store holds no design yet")
    if any(r.get("kind") == "landscape" for r in records):
        draw, classify, noun = stability_map, map_class, "designs"
        title = f"mode II stability, {len(records)} designs"
    elif any(r.get("kind") == "bend" for r in records):
        records = [r for r in records if r.get("kind") == "bend"]
        draw, classify, noun = lock_map, lock_class, "bent designs"
        title = f"where the skin locks, {len(records)} designs"
    else:
        _fail(f"{store}: the map shows mode II's stability, from landscapes, or where "
              "bent designs lock; this store holds compressions only (use `scaledskin "
              "table`)")
    try:
        draw(records, x, y, out, facet=facet, length=length, title=title)
    except KeyError as exc:
        _fail(str(exc.args[0]))
    counts = Counter(classify(r) for r in records)
    shown = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    click.echo(f"{len(records)} {noun} ({shown}); map: {out}")


@main.command("show")
@click.argument("store", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("design_id")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for the figures and design.json")
def show_command(store: Path, design_id: str, out: Path) -> None:
    """Replot one design of STORE (by id, or a unique prefix) without recomputing it."""
    from .io import write_json
    from .maps import show_design

    with _open(store) as db:
        try:
            entry = db.entry(design_id)
        except KeyError as exc:
            _fail(str(exc.args[0]))
        curves = db.curves(entry.id)
    written = show_design(entry, curves, out)
    write_json(out / "design.json", {"id": entry.id, "row": entry.row, "design": entry.design,
                                     "study": entry.study})
    click.echo(f"{entry.id}: {entry.row['status']}"
               + (f", mode II {entry.row['ii_verdict']}" if "ii_verdict" in entry.row else "")
               + f"; {len(written) + 1} files in {out}")


@main.command("export")
@click.argument("result_dir", type=click.Path(file_okay=False, exists=True, path_type=Path))
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for the geometry files")
@click.option("--state", "states", multiple=True, type=int,
              help="a state's index (repeatable; negative from the end) [default: the last "
              "state of a compression, each mode of a landscape]")
def export_command(result_dir: Path, out: Path, states: tuple[int, ...]) -> None:
    """Export the deformed geometry of a saved study (RESULT_DIR, written by `compress` or
    `landscape`): the membrane's centre line, every scale's outline and the clamp jaws,
    in the design's length unit, as CSV (a row per vertex) and SVG, for CAD or to overlay
    on a photograph of an experiment."""
    from .geometry import export_states
    from .io import load_result

    try:
        result = load_result(result_dir)
    except (OSError, ValueError, KeyError) as exc:
        _fail(f"{result_dir}: not a saved study ({exc})")
    try:
        written = export_states(result, out, list(states) or None)
    except IndexError as exc:
        _fail(f"--state {exc.args[0]}")
    except OSError as exc:
        _fail(f"the geometry could not be written into {out}: {exc.strerror or exc}",
              EXIT_OUTPUT)
    click.echo(f"{len(written) // 2} states exported (CSV and SVG) into {out}")


@main.command("optimize")
@click.argument("search_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", "out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="the store file (shared with sweeps; resumed if it exists)")
@click.option("--report", "report", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="folder for the best design's figures [default: OUT-best]")
@click.option("--workers", type=click.IntRange(min=0), default=None,
              help="local worker processes [default: every core; 0: in this process]")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="a running dask.distributed scheduler, e.g. tcp://host:8786")
@click.option("--trials", type=click.IntRange(min=1, max=100_000), default=None,
              help="designs this run evaluates [default: the file's [optimizer] trials]")
@click.option("--quiet", is_flag=True, help="no progress bar")
def optimize_command(search_file: Path, out: Path, report: Path | None, workers: int | None,
                     scheduler: str | None, trials: int | None, quiet: bool) -> None:
    """Search the space of SEARCH_FILE (TOML) for the largest mode II stability margin.

    The file (README, "Design maps: sweeps, stores, search"): a base design, a [search]
    table of ranges and choices, optional [constraints] (min_coverage, max_coverage), the
    [study], and [optimizer] (trials, batch, seed)."""
    import dataclasses

    from ..sweeps import StoreError, SweepError
    from ..sweeps.search import load_search, search
    from .io import write_json
    from .maps import show_design

    try:
        spec = load_search(search_file)
    except SweepError as exc:
        _fail(str(exc))
    if trials is not None:
        spec = dataclasses.replace(spec, optimizer=spec.optimizer.model_copy(
            update={"trials": trials}))
    report = report or out.with_name(out.stem + "-best")
    with tqdm(total=spec.optimizer.trials, desc="search", unit="trial", disable=quiet) as bar:
        def tick(done, total, best):
            bar.set_postfix_str(f"best margin {best:.3g}", refresh=False)
            bar.update(done - bar.n)

        try:
            result = search(spec, out, workers=workers, scheduler=scheduler, progress=tick)
        except (StoreError, RuntimeError) as exc:
            _fail(str(exc))
        except KeyboardInterrupt:
            _fail(f"interrupted; every finished design is in {out}: run the same command "
                  "again to go on", 130)
    if result.best is None:
        _fail("the search evaluated no design", 1)
    top = [i for _, i, _, _ in result.ranked[:TOP_DESIGNS]]
    with _open(out) as db:  # the best in REPORT, the next ones in REPORT/2, REPORT/3
        for rank, design_id in enumerate(top, start=1):
            folder = report if rank == 1 else report / str(rank)
            show_design(db.entry(design_id), db.curves(design_id), folder)
    write_json(report / "search.json", {
        "search": str(search_file), "store": str(out), "computed": result.computed,
        "reused": result.reused,
        "ranked": [{"margin": v, "id": i, "params": p, "coverage": r.get("coverage"),
                    "ii_verdict": r.get("ii_verdict")} for v, i, p, r in result.ranked[:20]]})
    click.echo(f"{result.computed} designs computed, {result.reused} reused from {out}; best:")
    for v, i, p, r in result.ranked[:5]:
        shown = ", ".join(f"{k}={_short(x)}" for k, x in p.items())
        click.echo(f"  {i}  margin {v:+.4g}  ({r.get('ii_verdict')}, coverage "
                   f"{r.get('coverage', float('nan')):.3f})  {shown}")
    click.echo(f"figures of the best design in {report}"
               + (f", of the next {len(top) - 1} in {report}/2 ..." if len(top) > 1 else ""))


#: designs of a search whose figures are written
TOP_DESIGNS = 3


def _short(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


if __name__ == "__main__":  # pragma: no cover
    main()
