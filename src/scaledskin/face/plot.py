"""Figures of study results. Part of the face: only :mod:`.io`, :mod:`.maps`,
:mod:`.reproduce` and the CLI import it (and the package root, lazily, for
:func:`scaledskin.plot`).

Every figure is a :class:`matplotlib.figure.Figure` built without pyplot: drawing or saving
one never touches the global backend, so a notebook's inline plots keep working after
:func:`scaledskin.save`, and each ``*_figure`` function's result displays inline where it is
returned. The ``path`` variants save a figure atomically.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from ..model.geometry import rotation

if TYPE_CHECKING:
    from ..model.assembly import Model
    from ..studies.bend import BendingResult
    from ..studies.compression import CompressionResult
    from ..studies.landscape import LandscapeResult

__all__ = ["bending_curve", "bending_curves_figure", "bending_figure", "bending_shapes",
           "compression_curve", "compression_curves_figure", "compression_figure",
           "curvature", "curvature_figure", "curvature_profiles_figure", "draw_state",
           "figure", "landscape_curves", "landscape_figure", "mode_shapes",
           "mode_shapes_figure", "new_figure", "plain", "shapes", "shapes_figure"]


def plain(text: str) -> str:
    """``text`` shown as written: a user's name or file name with ``$`` would otherwise be
    parsed as matplotlib mathtext (and fail on TeX such as ``$\\q$``)."""
    return str(text).replace("$", r"\$")


def new_figure(figsize=(6, 4), nrows: int = 1, ncols: int = 1, **subplots):
    """A figure and its axes (``squeeze`` as ``Figure.subplots``), laid out tight."""
    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.subplots(nrows, ncols, **subplots)


#: the formats a study's figures are saved in, while :func:`saving_formats` is active
#: (None: each figure in the format of its path's suffix)
_FORMATS: ContextVar[tuple[str, ...] | None] = ContextVar("scaledskin_figure_formats",
                                                          default=None)


@contextmanager
def saving_formats(formats: tuple[str, ...]) -> Iterator[None]:
    """Within the block, every figure saved is written in each of ``formats`` (``png``,
    ``svg``, ``pdf``), its path's suffix replaced."""
    token = _FORMATS.set(tuple(formats))
    try:
        yield
    finally:
        _FORMATS.reset(token)


def _save(fig: Figure, path: Path) -> Path:
    """Save atomically (a temporary file renamed): no figure is seen cut short. In each
    format of :func:`saving_formats` where one is active; returns the first one's path."""
    from .io import atomic

    path = Path(path)
    formats = _FORMATS.get() or (path.suffix.lstrip(".") or "png",)
    paths = [path.with_suffix(f".{fmt}") for fmt in formats]
    for target in paths:
        with atomic(target) as partial:
            fig.savefig(partial, dpi=130, format=target.suffix.lstrip("."))
    return paths[0]


def _colors(name: str, count: int) -> np.ndarray:
    return matplotlib.colormaps[name](np.linspace(0, 0.9, count))


def _units(design) -> tuple[str, str]:
    return design.units.length, design.units.force


#: the modes as figures write them: "Ii" and "II" look alike at figure size
MODE_LABELS = {"Ie": r"I$_\mathrm{e}$", "Ii": r"I$_\mathrm{i}$", "I": "I", "II": "II"}


def mode_label(kind: str | None) -> str:
    """A mode's name for a figure: mode I's sides as subscripts (I_e, I_i), II as is."""
    return MODE_LABELS.get(kind, plain(kind or "?"))


#: the kinds a label may name, longest first ("Ii" inside "mode Ii", not "I")
_KINDS = ("II", "Ie", "Ii", "I")


def _named_mode(label: str) -> str | None:
    """The mode a curve's label names (``"mode Ii"``: ``"Ii"``), if any."""
    words = str(label).replace(",", " ").split()
    return next((k for k in _KINDS if k in words), None)


# --- compression ------------------------------------------------------------------------------

def _compression_axes(ax, result: CompressionResult, label=None, color=None, marks=True):
    """One compression curve. The stretch past the membrane strain limit (where the
    result warns that the linear membrane is not trusted) is dashed and named in the
    legend; a label naming a mode other than the one reached says which was reached."""
    length, force = _units(result.design)
    text = plain(label or result.design.name or "design")
    named = _named_mode(text)
    if named is not None and result.mode is not None and named != result.mode:
        text += f" (reached {mode_label(result.mode)})"
    limit = result.design.limits.membrane_strain
    past = np.nonzero(np.asarray(result.membrane_strain, dtype=float) > limit)[0]
    # solid through the last state within the limit, dashed from there on (a compression
    # that locks at the limit has one state beyond it: one dashed segment)
    end = max(int(past[0]) - 1, 0) if len(past) else len(result.force)
    line, = ax.plot(result.end_shortening[:end + 1], result.force[:end + 1], "-", lw=1.8,
                    color=color, label=text)
    if end < len(result.force) - 1:
        ax.plot(result.end_shortening[end:], result.force[end:], "--", lw=1.2,
                color=line.get_color(), alpha=0.7,
                label=f"{text}: past the membrane strain limit {limit:g}")
    if marks and result.critical_force is not None:
        ax.axhline(result.critical_force, color=line.get_color(), ls="--", lw=0.8,
                   label=f"$F_{{cr}}$ = {result.critical_force:.4g} {plain(force)}")
    ax.set_xlabel(rf"end shortening $\delta_L$ ({plain(length)})")
    ax.set_ylabel(rf"axial force $F_L$ ({plain(force)})")
    ax.grid(alpha=0.3)
    return line


def compression_figure(result: CompressionResult) -> Figure:
    """Axial force against end shortening, with ``F_cr`` and the Euler load marked."""
    fig = Figure(figsize=(6, 4), layout="constrained")
    _draw_compression(fig, result)
    return fig


def _draw_compression(fig, result: CompressionResult) -> None:
    ax = fig.subplots()
    _compression_axes(ax, result)
    euler = result.design.membrane.euler_load
    ax.axhline(euler, color="0.5", ls=":", lw=1, label=r"bare Euler load $4\pi^2EI/L_m^2$")
    ax.set_title(f"compression ({result.status}" + (f", mode {mode_label(result.mode)})"
                                                    if result.mode else ")"))
    ax.legend(loc="best", fontsize=8)


def compression_curve(result: CompressionResult, path: Path) -> Path:
    """:func:`compression_figure`, saved to ``path``."""
    return _save(compression_figure(result), path)


def compression_curves_figure(results: dict[str, CompressionResult],
                              title: str | None = None) -> Figure:
    """Several compressions on one axes (the paper's figure 4c: Ie, Ii and the bare strip),
    each with its first contact marked where it has one."""
    fig, ax = new_figure((6, 4.2))
    for k, (label, result) in enumerate(results.items()):
        line = _compression_axes(ax, result, label=label, color=f"C{k % 10}", marks=False)
        first = result.first_contact_delta_L
        if first is not None:
            i = result.state_index(first)
            unit = plain(_units(result.design)[0])
            ax.plot(first, result.force[i], "o", mec=line.get_color(), mfc="white", ms=6,
                    label=rf"first contact, $\delta_L$ = {first:.3g} {unit}")
    ax.legend(loc="upper left", fontsize=8)
    if title:
        ax.set_title(plain(title))
    return fig


# --- shapes -----------------------------------------------------------------------------------

def draw_state(ax, model: Model, q: np.ndarray, color="C0", contacts=(), label=None):
    """Draw the membrane centre line, the scales, the clamp jaws (grey) and the contact
    points of one state; a periodic cell's next cell (its image) dashed and paler."""
    from .geometry import state_geometry  # the outlines the export writes, drawn

    geometry = state_geometry(model, q)
    line = geometry.membrane
    ax.plot(line[:, 0], line[:, 1], "-", color=color, lw=1.5, label=label)
    for _, verts in geometry.jaws:
        ax.add_patch(Polygon(verts, closed=True, fc="0.6", ec="0.3", lw=0.5, alpha=0.25))
    for body in model.rigid_bodies:
        if body.rigid_membrane:
            edges = q[body.dofs[:2]] + body.edge_offsets @ rotation(q[body.dofs[2]]).T
            ax.plot(edges[:, 0], edges[:, 1], "-", color=color, lw=2.5)
    for _, verts in geometry.scales:
        ax.add_patch(Polygon(verts, closed=True, fc=color, ec="k", lw=0.5, alpha=0.35))
    if len(geometry.next_membrane):
        nxt = geometry.next_membrane
        ax.plot(nxt[:, 0], nxt[:, 1], "--", color=color, lw=1.0, alpha=0.6)
        for _, verts in geometry.images:
            ax.add_patch(Polygon(verts, closed=True, fc=color, ec="0.4", lw=0.5, ls="--",
                                 alpha=0.15))
    for contact in contacts:
        ax.plot(*contact.point, "o", color="C3", ms=3)


def _shape_axes(ax, design, title: str) -> None:
    length = plain(design.units.length)
    ax.set_aspect("equal")
    ax.set_xlabel(f"x ({length})")
    ax.set_ylabel(f"y ({length})")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.2)


#: height of one state's panel in a stack of shapes (inches)
PANEL_HEIGHT = 1.45


def _stack_height(count: int) -> float:
    """Height (inches) of a stack of ``count`` shape panels with its title."""
    return 0.8 + PANEL_HEIGHT * max(count, 1)


def _stack(fig, count: int):
    """``count`` axes one above the other, sharing x (one state each: overlaid, five
    translucent states could not be told apart)."""
    axes = fig.subplots(max(count, 1), 1, sharex=True, squeeze=False)[:, 0]
    return list(axes)


def _finish_stack(fig, axes, title: str) -> None:
    """One x label, under the stack, and the stack's title."""
    for ax in axes[:-1]:
        ax.set_xlabel("")
    fig.suptitle(title, fontsize=10)


def shapes_figure(result: CompressionResult, count: int = 5) -> Figure:
    """Deformed shapes at ``count`` states evenly spread over the run, one panel each (red
    dots: contacts)."""
    fig = Figure(figsize=(7, _stack_height(min(count, len(result.states)))),
                 layout="constrained")
    _draw_shapes(fig, result, count)
    return fig


def _draw_shapes(fig, result: CompressionResult, count: int = 5) -> None:
    n = len(result.states)
    picks = sorted({int(round(i)) for i in np.linspace(0, n - 1, min(count, n))})
    length = plain(result.design.units.length)
    axes = _stack(fig, len(picks))
    for ax, color, i in zip(axes, _colors("viridis", len(picks)), picks, strict=False):
        draw_state(ax, result.model, result.states[i], color=color, contacts=result.contacts[i])
        _shape_axes(ax, result.design, rf"$\delta_L$ = {result.end_shortening[i]:.3g} "
                    f"{length}")
    _finish_stack(fig, axes, "deformed shapes (red: contacts)")


def shapes(result: CompressionResult, path: Path, count: int = 5) -> Path:
    """:func:`shapes_figure`, saved to ``path``."""
    return _save(shapes_figure(result, count), path)


# --- bending ----------------------------------------------------------------------------------

def _bending_axes(ax, result: BendingResult, label=None, color=None, marks=True):
    """One moment-curvature curve, with its first contact (open circle) and its lock
    (filled) marked where it has them."""
    length, force = _units(result.design)
    text = plain(label or result.design.name or "design")
    line, = ax.plot(result.curvature, result.moment, "-", lw=1.8, color=color, label=text)
    first, lock = result.first_contact_curvature, result.locking_curvature
    if marks and first is not None:
        i = int(np.argmin(np.abs(result.curvature - first)))
        ax.plot(first, result.moment[i], "o", mec=line.get_color(), mfc="white", ms=6,
                label=rf"{text}: first contact, $\kappa$ = {first:.4g}")
    if marks and lock is not None:
        ax.plot(lock, np.interp(lock, *_ascending(result.curvature, result.moment)), "o",
                color=line.get_color(), ms=5, label=rf"{text}: locks, $\kappa$ = {lock:.4g}")
    ax.set_xlabel(rf"mean curvature $\kappa$ (1/{plain(length)})")
    ax.set_ylabel(rf"moment $M$ ({plain(force)} {plain(length)})")
    ax.grid(alpha=0.3)
    return line


def _ascending(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(x)
    return np.asarray(x)[order], np.asarray(y)[order]


def _bare_line(ax, results) -> None:
    """The bare strip's closed form ``M = E I kappa`` over the curvatures drawn."""
    first = next(iter(results))
    ei = first.design.membrane.bending_stiffness
    kappa = np.concatenate([r.curvature for r in results])
    if len(kappa):
        span = np.array([min(kappa.min(), 0.0), max(kappa.max(), 0.0)])
        ax.plot(span, ei * span, ":", color="0.4", lw=1.2,
                label=r"bare strip, $M = EI\kappa$")


def bending_figure(result: BendingResult) -> Figure:
    """Moment against mean curvature, with the bare strip's ``E I kappa``, the first
    contact and the lock marked; the clamps' turn on a second axis."""
    fig = Figure(figsize=(6, 4), layout="constrained")
    _draw_bending(fig, result)
    return fig


def _draw_bending(fig, result: BendingResult) -> None:
    ax = fig.subplots()
    _bending_axes(ax, result)
    _bare_line(ax, [result])
    length = result.pitch if result.periodic else result.design.membrane.length
    top = ax.secondary_xaxis("top", functions=(lambda k: k * length, lambda r: r / length))
    top.set_xlabel(r"turn per pitch $\kappa p$ (rad)" if result.periodic else
                   r"total turn $\kappa L_m$ (rad)")
    ax.set_title("pure bending" + (", the periodic cell" if result.periodic else "")
                 + f" ({result.status})", fontsize=10)
    ax.legend(loc="best", fontsize=8)


def bending_curve(result: BendingResult, path: Path) -> Path:
    """:func:`bending_figure`, saved to ``path``."""
    return _save(bending_figure(result), path)


def bending_curves_figure(results: dict[str, BendingResult], title: str | None = None,
                          absolute: bool = True) -> Figure:
    """Several bending runs on one axes (the scales on the intrados, on the extrados, the
    bare strip), against ``|kappa|`` and ``|M|`` where ``absolute``, so that runs bent in
    opposite senses compare."""
    from dataclasses import replace

    fig, ax = new_figure((6.4, 4.4))
    shown = {}
    for label, result in results.items():
        if absolute:
            sign = 1.0 if not len(result.curvature) or result.curvature[-1] >= 0 else -1.0
            result = replace(result, curvature=sign * result.curvature,
                             moment=sign * result.moment)
        shown[label] = result
    for k, (label, result) in enumerate(shown.items()):
        _bending_axes(ax, result, label=label, color=f"C{k % 10}")
    _bare_line(ax, list(shown.values()))
    if absolute:
        ax.set_xlabel(ax.get_xlabel().replace(r"$\kappa$", r"$|\kappa|$"))
        ax.set_ylabel(ax.get_ylabel().replace("$M$", "$|M|$"))
    ax.legend(loc="upper left", fontsize=7)
    if title:
        ax.set_title(plain(title), fontsize=10)
    return fig


def bending_shapes(result: BendingResult, path: Path, count: int = 5) -> Path:
    """Deformed shapes of a bending run at ``count`` states, one panel each, saved."""
    n = len(result.states)
    picks = sorted({int(round(i)) for i in np.linspace(0, n - 1, min(count, n))})
    fig = Figure(figsize=(7, _stack_height(len(picks))), layout="constrained")
    axes = _stack(fig, len(picks))
    length = plain(result.design.units.length)
    for ax, color, i in zip(axes, _colors("viridis", len(picks)), picks, strict=False):
        draw_state(ax, result.model, result.states[i], color=color, contacts=result.contacts[i])
        _shape_axes(ax, result.design, rf"$\kappa$ = {result.curvature[i]:.4g} 1/{length}")
    _finish_stack(fig, axes, "bent shapes (red: contacts)")
    return _save(fig, path)


# --- curvature --------------------------------------------------------------------------------

#: the spikes of the short gap elements are drawn clipped to this many times the largest
#: smeared curvature, so that the smeared profile (the paper's figure 4d) stays readable
SPIKE_CLIP = 3.0


def _curvature_axes(ax, profile: dict, hinges: dict, color, label: str, sign: float,
                    spikes: bool = True) -> float:
    """One mode's curvature: the smeared profile over the gaps (body rotations over their
    pitch) and (``spikes``) the free stretches; returns the largest magnitude drawn."""
    x, kappa = profile["x"], sign * profile["kappa"]
    breaks = np.flatnonzero(np.diff(x) > 3.0 * np.median(np.diff(x))) + 1 if len(x) > 1 else []
    pieces = list(zip(np.split(x, breaks), np.split(kappa, breaks), strict=True))
    smeared = sign * hinges["kappa_smeared"]
    scale = float(np.max(np.abs(smeared))) if len(smeared) else 0.0
    if len(hinges["x"]):
        ax.plot(hinges["x"], smeared, "o-", color=color, ms=4, lw=1.6,
                label=f"{plain(label)}: smeared over each gap")
        # the free stretches: long ones (the ends) as they are, the short gaps as faint spikes
        limit = SPIKE_CLIP * scale
        for xs, ks in pieces if spikes else ():
            ax.plot(xs, np.clip(ks, -limit, limit), "-", color=color, lw=0.6, alpha=0.35)
        return scale
    for i, (xs, ks) in enumerate(pieces):
        ax.plot(xs, ks, "-", color=color, lw=1.5, label=plain(label) if i == 0 else None)
    return float(np.max(np.abs(kappa))) if len(kappa) else 0.0


def curvature_figure(profile: dict, hinges: dict, end_shortening: float,
                     units: str = "mm") -> Figure:
    """Membrane curvature against position: the smeared curvature at each gap, for scaled
    strips, and each free stretch of beams (bonded stretches are rigid)."""
    fig, ax = new_figure((6.5, 3.5))
    scale = _curvature_axes(ax, profile, hinges, "C0", "membrane", 1.0)
    _curvature_labels(ax, units, scale, bool(len(hinges["x"])))
    ax.set_title(rf"curvature at $\delta_L$ = {end_shortening:.3g} {plain(units)}")
    ax.legend(fontsize=8)
    return fig


def _curvature_labels(ax, units: str, scale: float, scaled: bool) -> None:
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel(f"position along the membrane, reference arc length ({plain(units)})")
    ax.set_ylabel(rf"curvature $\kappa$ (1/{plain(units)})")
    if scaled is None and scale > 0:  # smeared profiles only
        ax.set_ylim(-1.3 * scale, 1.3 * scale)
    elif scaled and scale > 0:
        ax.set_ylim(-1.3 * SPIKE_CLIP * scale, 1.3 * SPIKE_CLIP * scale)
        ax.text(0.01, 0.02, f"faint: the beams in the gaps, clipped at {SPIKE_CLIP:g}x the "
                "smeared peak", transform=ax.transAxes, fontsize=7, color="0.4")
    ax.grid(alpha=0.3)


def curvature(profile: dict, hinges: dict, end_shortening: float, path: Path,
              units: str = "mm") -> Path:
    """:func:`curvature_figure`, saved to ``path``."""
    return _save(curvature_figure(profile, hinges, end_shortening, units), path)


def curvature_profiles_figure(results: dict[str, CompressionResult], end_shortening: float,
                              title: str | None = None) -> Figure:
    """The curvature of several compressions at one end shortening (the paper's figure 4d:
    Ie and Ii at 6 mm). Each is signed so that the bow's own curvature is positive (a bow
    up has negative curvature at its crown), so the modes compare side by side. Scaled
    strips show the smeared curvature at each gap (the beams inside the short gaps are in
    the data, not drawn)."""
    fig, ax = new_figure((6.5, 3.8))
    scale = 0.0
    units = "mm"
    for k, (label, result) in enumerate(results.items()):
        units = result.design.units.length
        index = result.state_index(end_shortening)
        bow = np.sign(result.mid_deflection[index]) or 1.0
        scale = max(scale, _curvature_axes(
            ax, result.curvature_at(end_shortening), result.hinge_curvatures_at(end_shortening),
            f"C{k % 10}", label, -bow, spikes=False))
    _curvature_labels(ax, units, scale, None)
    ax.set_ylabel(rf"curvature of the bow $-\kappa\,\mathrm{{sign}}(y_{{mid}})$ "
                  f"(1/{plain(units)})")
    ax.set_title(plain(title) if title else
                 rf"curvature at $\delta_L$ = {end_shortening:.3g} {plain(units)}")
    ax.legend(fontsize=8, loc="upper right")
    return fig


# --- landscapes -------------------------------------------------------------------------------

def landscape_figure(results, labels=None, title=None) -> Figure:
    """``U*`` and ``F_T*`` against ``delta_T*`` (the paper's figures 5-7, 9, 10), modes
    marked and named: filled for stable, open for unstable."""
    fig = Figure(figsize=(6, 6.4), layout="constrained")
    _draw_landscapes(fig, results, labels, title)
    return fig


def _draw_landscapes(fig, results, labels=None, title=None) -> None:
    ax_u, ax_f = fig.subplots(2, 1, sharex=True)
    for k, result in enumerate(results):
        label = plain(labels[k] if labels else (result.design.name or "design"))
        line, = ax_u.plot(result.delta_T_star, result.U_star, "-", lw=1.5, color=f"C{k % 10}",
                          label=label + (" (jammed)" if result.jammed else ""))
        ax_f.plot(result.delta_T_star, result.F_T_star, "-", lw=1.5, color=line.get_color())
        for mode in result.modes:
            face = line.get_color() if mode.stable else "white"
            ax_u.plot(mode.delta_T_star, mode.U_star, "o", mec=line.get_color(), mfc=face, ms=6)
            ax_f.plot(mode.delta_T_star, 0.0, "o", mec=line.get_color(), mfc=face, ms=6)
            if mode.kind:  # every curve's modes, each curve's names a row higher
                ax_u.annotate(mode_label(mode.kind), (mode.delta_T_star, mode.U_star),
                              fontsize=7, xytext=(0, 7 + 9 * k), textcoords="offset points",
                              ha="center", color=line.get_color())
    ax_f.axhline(0.0, color="0.5", lw=0.7)
    ax_u.set_ylabel(r"$U^* = U / U_0$")
    ax_f.set_ylabel(r"$F_T^* = F_T L_m^2 / EI$")
    ax_f.set_xlabel(r"$\delta_T^* = \delta_T / L_m$ (mid-point, + toward +y)")
    finite = np.concatenate([r.F_T_star for r in results]) if results else np.zeros(0)
    span = np.percentile(np.abs(finite), 90) if len(finite) else 1.0
    if span > 0:
        ax_f.set_ylim(-1.5 * span, 1.5 * span)
    ax_u.legend(fontsize=8)
    ax_u.set_title(plain(title) if title else
                   "energy landscape (filled: stable mode, open: unstable)")
    for ax in (ax_u, ax_f):
        ax.grid(alpha=0.3)


def landscape_curves(results, path: Path, labels=None, title=None) -> Path:
    """:func:`landscape_figure`, saved to ``path``."""
    return _save(landscape_figure(results, labels, title), path)


def probe_loop_figure(result: LandscapeResult) -> Figure:
    """A landscape's load cycle: ``F_T*`` against ``delta_T*`` out and back (the
    hysteresis loop of rubbing scales), and what the skin kept of the work against what
    friction dissipated, state by state."""
    loop = result.loop
    fig = Figure(figsize=(6, 6.4), layout="constrained")
    ax_f, ax_e = fig.subplots(2, 1)
    turn = int(np.argmin(loop.delta_T_star * np.sign(loop.delta_T_star[0] or 1.0)))
    ax_f.plot(loop.delta_T_star[:turn + 1], loop.F_T_star[:turn + 1], "-", color="C0",
              lw=1.5, label="across")
    ax_f.plot(loop.delta_T_star[turn:], loop.F_T_star[turn:], "-", color="C3", lw=1.5,
              label="back")
    ax_f.axhline(0.0, color="0.5", lw=0.7)
    span = np.percentile(np.abs(loop.F_T_star), 90) if len(loop.F_T_star) else 0.0
    if span > 0:  # the far end of the sweep, pressed into locked scales, off the scale
        ax_f.set_ylim(-1.5 * span, 1.5 * span)
    ax_f.set_xlabel(r"$\delta_T^* = \delta_T / L_m$")
    ax_f.set_ylabel(r"$F_T^* = F_T L_m^2 / EI$")
    length, force = _units(result.design)
    dissipated = loop.dissipated_per_cycle
    ax_f.set_title(f"the probe's load cycle ({loop.status}): dissipated "
                   f"{dissipated:.4g} {plain(force)} {plain(length)}", fontsize=10)
    ax_f.legend(fontsize=8)
    states = np.arange(len(loop.work))
    ax_e.plot(states, loop.work - (loop.energy - loop.energy[0]), "-",
              label=r"$W - (U - U_0)$: the work the skin kept")
    ax_e.plot(states, loop.dissipated, "-", label="D: the energy friction dissipated")
    ax_e.plot(states, loop.energy_balance, ":", color="k", label="their difference, the balance")
    ax_e.set_xlabel("state along the loop")
    ax_e.set_ylabel(f"energy ({plain(force)} {plain(length)})")
    ax_e.legend(fontsize=8)
    for ax in (ax_f, ax_e):
        ax.grid(alpha=0.3)
    return fig


def probe_loop(result: LandscapeResult, path: Path) -> Path:
    """:func:`probe_loop_figure`, saved to ``path``."""
    return _save(probe_loop_figure(result), path)


def mode_shapes_figure(result: LandscapeResult) -> Figure:
    """The shape at each mode found along the probe, one panel each, at the mode's own
    equilibrium state (the probe state nearest it)."""
    fig = Figure(figsize=(7, _stack_height(len(result.modes))), layout="constrained")
    _draw_mode_shapes(fig, result)
    return fig


def _draw_mode_shapes(fig, result: LandscapeResult) -> None:
    n = result.model.n_dof
    axes = _stack(fig, len(result.modes))
    for ax, color, mode in zip(axes, _colors("tab10", len(result.modes)), result.modes,
                               strict=False):
        i = int(np.argmin(np.abs(result.delta_T_star - mode.delta_T_star)))
        draw_state(ax, result.model, result.states[i][:n], color=color,
                   contacts=result.contacts[i])
        _shape_axes(ax, result.design, rf"mode {mode_label(mode.kind)} at $\delta_T^*$ = "
                    f"{mode.delta_T_star:+.3f} ({mode.verdict})")
    if not result.modes:
        _shape_axes(axes[0], result.design, "no mode found along the probe")
    _finish_stack(fig, axes, "modes along the probe (red: contacts)")


def mode_shapes(result: LandscapeResult, path: Path) -> Path:
    """:func:`mode_shapes_figure`, saved to ``path``."""
    return _save(mode_shapes_figure(result), path)


def figure(result) -> Figure:
    """The figure of one study result, for a notebook: a compression's force curve above
    its shapes, or a landscape's ``U*`` and ``F_T*`` above its mode shapes."""
    from ..studies.bend import BendingResult
    from ..studies.compression import CompressionResult
    from ..studies.landscape import LandscapeResult

    if isinstance(result, BendingResult):
        fig = bending_figure(result)
    elif isinstance(result, CompressionResult):
        shapes = _stack_height(min(5, len(result.states)))
        fig = Figure(figsize=(7, 4 + shapes), layout="constrained")
        top, bottom = fig.subfigures(2, 1, height_ratios=[4, shapes])
        _draw_compression(top, result)
        _draw_shapes(bottom, result)
    elif isinstance(result, LandscapeResult):
        shapes = _stack_height(len(result.modes))
        fig = Figure(figsize=(7, 6.4 + shapes), layout="constrained")
        top, bottom = fig.subfigures(2, 1, height_ratios=[6.4, shapes])
        _draw_landscapes(top, [result])
        _draw_mode_shapes(bottom, result)
    else:
        raise TypeError(f"scaledskin.plot draws the result of compress(), landscape() or "
                        f"bend(), not "
                        f"{type(result).__name__}")
    return fig
