"""The ``scaledskin`` command. Sits on top of everything; nothing imports it.

``compress`` and ``landscape`` write what they have, then exit 1 when the study did not end
``converged`` (with its status and message on stderr); errors in the input exit 2.
``reproduce`` exits 0 when its studies ran: a paper design that jams is one of the paper's
findings, reported in ``report.md``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import click
from tqdm import tqdm

from .._version import __version__
from ..design import DesignError, load_design
from ..studies.compression import compress
from .io import save

__all__ = ["main"]


def _fail(message: str, code: int = 2) -> None:
    click.echo(f"scaledskin: {message}", err=True)
    sys.exit(code)


def _fail_unless_converged(study: str, result) -> None:
    """Exit 1 with the status and message of a result that did not end ``converged``
    (``str()``: the status may be a string or a ``str``-valued enum)."""
    status = str(result.status)
    if status != "converged":
        _fail(f"{study} stopped early ({status}): {result.message or 'no message'} "
              "(the states reached are saved)", 1)


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="scaledskin")
def main() -> None:
    """Buckling, folding and jamming of soft membranes covered with rigid scales."""


@main.command("compress")
@click.argument("design_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--to", "to", type=float, required=True, help="final end shortening delta_L")
@click.option("--steps", type=click.IntRange(min=1), default=100, show_default=True,
              help="number of equal steps (each cut adaptively when needed)")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for compression.csv, summary.json and the figures")
@click.option("--profile-at", "profile_at", type=float, default=None,
              help="also write curvature.csv and curvature.png at this delta_L")
@click.option("--quiet", is_flag=True, help="no progress bar")
def compress_command(design_file: Path, to: float, steps: int, out: Path,
                     profile_at: float | None, quiet: bool) -> None:
    """Compress DESIGN_FILE (TOML) by end shortening from 0 to --to."""
    try:
        design = load_design(design_file)
    except DesignError as exc:
        _fail(str(exc))
    if profile_at is not None and not 0 <= profile_at <= to:
        _fail(f"--profile-at {profile_at:g} lies outside the run (0 to --to {to:g})")
    with tqdm(total=steps, desc="compress", unit="step", disable=quiet, leave=False) as bar:
        try:
            result = compress(design, to=to, steps=steps,
                              progress=lambda k: bar.update(k - bar.n))
        except ValueError as exc:
            _fail(f"--to/--steps: {exc}")
    save(result, out, profile_at=profile_at)
    f_cr, first = result.critical_force, result.first_contact_delta_L
    click.echo(
        f"{result.status}: {len(result.end_shortening)} states to delta_L = "
        f"{result.end_shortening[-1]:.6g}; F_cr = "
        + (f"{f_cr:.6g}" if f_cr is not None else "not reached")
        + f"; mode {result.mode or '-'}; first contact at "
        + (f"delta_L = {first:.4g}" if first is not None else "none")
        + f"; files in {out}"
    )
    _fail_unless_converged("compression", result)


@main.command("landscape")
@click.argument("design_file", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--end-shortening-star", "star", type=float, default=0.1, show_default=True,
              help="delta_L / L_m held during the probe")
@click.option("--steps", type=click.IntRange(min=8), default=120, show_default=True,
              help="probe steps over the whole sweep")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="directory for landscape.csv, modes.json and the figures")
@click.option("--quiet", is_flag=True, help="no progress bar")
def landscape_command(design_file: Path, star: float, steps: int, out: Path,
                      quiet: bool) -> None:
    """Probe the energy landscape of DESIGN_FILE: sweep the mid-point across the modes."""
    from ..studies.landscape import landscape

    try:
        design = load_design(design_file)
        with tqdm(total=steps, desc="landscape", unit="step", leave=False,
                  disable=quiet) as bar:
            result = landscape(design, end_shortening_star=star, steps=steps,
                               progress=bar.update)
    except DesignError as exc:
        _fail(str(exc))
    except ValueError as exc:
        _fail(f"--end-shortening-star: {exc}")
    save(result, out)
    modes = ", ".join(f"{m.kind} at {m.delta_T_star:+.3f} ({'stable' if m.stable else 'unstable'})"
                      for m in result.modes)
    click.echo(f"{result.status}{' (jammed)' if result.jammed else ''}: modes {modes or 'none'}; "
               f"files in {out}")
    _fail_unless_converged("landscape", result)


@main.command("reproduce")
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path),
              default=Path("results"), show_default=True, help="directory for figures and report")
@click.option("--only", multiple=True, help="run only this study (repeatable), e.g. fig2b")
@click.option("--quiet", is_flag=True, help="no progress bar")
def reproduce_command(out: Path, only: tuple[str, ...], quiet: bool) -> None:
    """Regenerate the paper's studies and write OUT/report.md beside the paper's numbers."""
    from .reproduce import STUDIES, reproduce

    unknown = sorted(set(only) - set(STUDIES))
    if unknown:
        _fail(f"unknown study {', '.join(unknown)}; choose from {', '.join(STUDIES)}")
    total = len(only) if only else len(STUDIES)
    with tqdm(total=total, desc="paper studies", unit="study", disable=quiet) as bar:
        findings = reproduce(out, list(only) or None,
                             progress=lambda name: (bar.set_postfix_str(name), bar.update(1)))
    agreed = sum(f.agreed for f in findings)
    click.echo(f"{agreed}/{len(findings)} findings agree with the paper; "
               f"report: {out / 'report.md'}")


if __name__ == "__main__":  # pragma: no cover
    main()
