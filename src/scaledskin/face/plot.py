"""Figures of study results (matplotlib, non-interactive backend). Part of the face: only
:mod:`.io`, :mod:`.reproduce` and the CLI import it."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from ..model.geometry import rotation  # noqa: E402

if TYPE_CHECKING:
    from ..model.assembly import Model
    from ..studies.compression import CompressionResult

__all__ = ["compression_curve", "curvature", "draw_state", "landscape_curves", "mode_shapes",
           "plain", "shapes"]


def plain(text: str) -> str:
    """``text`` shown as written: a user's name or file name with ``$`` would otherwise be
    parsed as matplotlib mathtext (and fail on TeX such as ``$\\q$``)."""
    return str(text).replace("$", r"\$")


def _save(fig, path: Path) -> Path:
    """Save atomically (a temporary file renamed): no figure is seen cut short."""
    from .io import atomic

    path = Path(path)
    fig.tight_layout()
    try:
        with atomic(path) as partial:
            fig.savefig(partial, dpi=130, format=path.suffix.lstrip(".") or "png")
    finally:
        plt.close(fig)
    return path


def compression_curve(result: CompressionResult, path: Path) -> Path:
    """Axial force against end shortening, with ``F_cr`` and the Euler load marked."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(result.end_shortening, result.force, "-", lw=1.8,
            label=plain(result.design.name or "design"))
    euler = result.design.membrane.euler_load
    ax.axhline(euler, color="0.5", ls=":", lw=1, label=r"bare Euler load $4\pi^2EI/L_m^2$")
    if result.critical_force is not None:
        ax.axhline(result.critical_force, color="C3", ls="--", lw=1,
                   label=f"$F_{{cr}}$ = {result.critical_force:.4g}")
    ax.set_xlabel(r"end shortening $\delta_L$")
    ax.set_ylabel(r"axial force $F_L$")
    ax.set_title(f"compression ({result.status})")
    ax.legend(loc="best", fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def membrane_line(model: Model, q: np.ndarray) -> np.ndarray:
    """Current (x, y) of every membrane node, (n, 2), length units."""
    return model.node_positions(q)


def draw_state(ax, model: Model, q: np.ndarray, color="C0", contacts=(), label=None):
    """Draw the membrane centre line, the scales and the contact points of one state."""
    line = membrane_line(model, q)
    ax.plot(line[:, 0], line[:, 1], "-", color=color, lw=1.5, label=label)
    for body in model.rigid_bodies:
        centre = q[body.dofs[:2]]
        turn = rotation(q[body.dofs[2]])
        if body.rigid_membrane:
            edges = centre + body.edge_offsets @ turn.T
            ax.plot(edges[:, 0], edges[:, 1], "-", color=color, lw=2.5)
        for poly in body.polygons:
            verts = centre + poly @ turn.T
            ax.add_patch(Polygon(verts, closed=True, fc=color, ec="k", lw=0.5, alpha=0.35))
    for contact in contacts:
        ax.plot(*contact.point, "o", color="C3", ms=3)


def curvature(profile: dict, hinges: dict, end_shortening: float, path: Path) -> Path:
    """Membrane curvature against position: each free stretch of beams (bonded stretches
    are rigid, zero) and, for scaled strips, the smeared curvature at each gap."""
    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    x, kappa = profile["x"], profile["kappa"]
    breaks = np.flatnonzero(np.diff(x) > 3.0 * np.median(np.diff(x))) + 1
    for i, (xs, ks) in enumerate(zip(np.split(x, breaks), np.split(kappa, breaks),
                                     strict=True)):
        ax.plot(xs, ks, "-", color="C0", lw=1.0, label="membrane (free stretches)" if i == 0
                else None)
    if len(hinges["x"]):
        ax.plot(hinges["x"], hinges["kappa_smeared"], "o--", color="C3", ms=4, lw=0.8,
                label="smeared: body rotation / pitch")
        ax.legend(fontsize=8)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("position along the membrane (reference arc length)")
    ax.set_ylabel(r"curvature $\kappa$")
    ax.set_title(rf"curvature at $\delta_L$ = {end_shortening:.3g}")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def shapes(result: CompressionResult, path: Path, count: int = 5) -> Path:
    """Deformed shapes at ``count`` states evenly spread over the run."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    n = len(result.states)
    picks = sorted({int(round(i)) for i in np.linspace(0, n - 1, min(count, n))})
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(picks)))
    for color, i in zip(colors, picks, strict=True):
        draw_state(ax, result.model, result.states[i], color=color, contacts=result.contacts[i],
                   label=rf"$\delta_L$ = {result.end_shortening[i]:.3g}")
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(fontsize=7, loc="best")
    ax.set_title("deformed shapes")
    return _save(fig, path)


def landscape_curves(results, path: Path, labels=None, title=None) -> Path:
    """``U*`` and ``F_T*`` against ``delta_T*`` (the paper's figures 5-7, 9, 10), modes
    marked: filled for stable, open for unstable."""
    fig, (ax_u, ax_f) = plt.subplots(2, 1, figsize=(6, 6.4), sharex=True)
    for k, result in enumerate(results):
        label = plain(labels[k] if labels else (result.design.name or "design"))
        line, = ax_u.plot(result.delta_T_star, result.U_star, "-", lw=1.5, color=f"C{k % 10}",
                          label=label + (" (jammed)" if result.jammed else ""))
        ax_f.plot(result.delta_T_star, result.F_T_star, "-", lw=1.5, color=line.get_color())
        for mode in result.modes:
            face = line.get_color() if mode.stable else "white"
            ax_u.plot(mode.delta_T_star, mode.U_star, "o", mec=line.get_color(), mfc=face, ms=6)
            ax_f.plot(mode.delta_T_star, 0.0, "o", mec=line.get_color(), mfc=face, ms=6)
    ax_f.axhline(0.0, color="0.5", lw=0.7)
    ax_u.set_ylabel(r"$U^* = U / U_0$")
    ax_f.set_ylabel(r"$F_T^* = F_T L_m^2 / EI$")
    ax_f.set_xlabel(r"$\delta_T^* = \delta_T / L_m$")
    finite = np.concatenate([r.F_T_star for r in results])
    span = np.percentile(np.abs(finite), 90) if len(finite) else 1.0
    ax_f.set_ylim(-1.5 * span, 1.5 * span)
    ax_u.legend(fontsize=8)
    ax_u.set_title(plain(title) if title else
                   "energy landscape (filled: stable mode, open: unstable)")
    for ax in (ax_u, ax_f):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def mode_shapes(result, path: Path) -> Path:
    """The shape at each mode found along the probe."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    n = result.model.n_dof
    colors = plt.cm.tab10(np.arange(max(1, len(result.modes))))
    for color, mode in zip(colors, result.modes, strict=False):
        i = int(np.argmin(np.abs(result.delta_T_star - mode.delta_T_star)))
        draw_state(ax, result.model, result.states[i][:n], color=color,
                   contacts=result.contacts[i],
                   label=f"{mode.kind} at {mode.delta_T_star:+.3f} "
                         f"({'stable' if mode.stable else 'unstable'})")
    ax.set_aspect("equal")
    ax.legend(fontsize=7)
    ax.set_title("modes along the probe")
    return _save(fig, path)
