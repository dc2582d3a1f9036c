"""Figures of a sweep store: the stability map, and one stored design replotted.

Part of the face: the CLI calls it. Nothing is recomputed; everything comes from the store.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import plot

__all__ = ["StoredLandscape", "lock_class", "lock_map", "map_class", "show_design",
           "stability_map"]

#: map classes: label, marker, colour (stable II is coloured by its barrier instead)
_CLASSES = {
    "unstable": ("II unstable", "o", "0.55"),
    "no II": ("no mode II", "s", "0.8"),
    "jammed": ("jammed", "X", "C3"),
    "failed": ("failed / invalid", "x", "k"),
}


def map_class(record: dict) -> str:
    """The map's class of a design: ``stable``, ``unstable``, ``no II``, ``jammed`` or
    ``failed``."""
    status = record.get("status")
    if status not in ("converged", "jammed"):
        return "failed"
    if record.get("kind") != "landscape":
        return "jammed" if status == "jammed" else "no II"
    return record.get("ii_verdict") or "failed"


def _order(value):
    """Numbers in numeric order, then everything else by its text."""
    return (0, value, "") if isinstance(value, int | float) else (1, 0, str(value))


#: axis labels of the sweep parameters (``{length}``: the designs' length unit)
AXES = {
    "t_star": r"scale thickness $t^* = t / L_m$",
    "d_star": r"gap $d^* = d / L_m$",
    "count": r"scales per face $N_s$",
    "thickness": "scale thickness t ({length})",
    "gap": "gap d ({length})",
    "membrane_thickness": "membrane thickness t_m ({length})",
    "membrane_modulus": "membrane modulus E (MPa)",
    "contact_modulus": "contact modulus E_ct (MPa)",
    "curvature_star": r"imperfection $\kappa^* = \kappa L_m$",
    "slant": "slant of the scales' side faces (degrees)",
    "scales.inclination": "plates' inclination (degrees)",
    "scales.friction": r"coefficient of friction $\mu$",
}


def axis_label(name: str, length: str = "mm") -> str:
    """The axis label of a sweep parameter, with its unit (the name itself if unknown)."""
    known = AXES.get(name)
    return known.format(length=length) if known else plot.plain(name)


def _panels(records: list[dict], x: str, y: str, facet: str | None, what: str):
    """The designs that have both axes (a store may hold several sweeps), the facet
    values, and a figure of one panel per value; raises ``KeyError`` naming a parameter no
    design of ``records`` (``what`` says which designs) varies."""
    known = sorted({k for r in records for k in r.get("params", {})})
    for name in (x, y) + ((facet,) if facet else ()):
        if name not in known:
            raise KeyError(f"no {what} has the parameter `{name}`; the store varies "
                           f"{', '.join(known) or 'nothing'}")
    records = [r for r in records if x in r["params"] and y in r["params"]
               and (facet is None or facet in r["params"])]
    facets = (sorted({r.get(facet) for r in records}, key=_order) if facet else [None])
    fig, axes = plot.new_figure((4.2 * len(facets) + 1.2, 4.0), 1, len(facets),
                                squeeze=False, sharey=True)
    return records, facets, fig, axes


def _label_panel(ax, x: str, length: str, facet, value, title, default: str) -> None:
    ax.set_xlabel(axis_label(x, length))
    ax.set_title(plot.plain(f"{facet} = {value}") if facet else
                 (plot.plain(title) if title else default), fontsize=10)
    ax.grid(alpha=0.3)


def _finish(fig, axes, y: str, length: str, scatter, colour: str, facet, title,
            path: Path) -> Path:
    """The y label, one legend under the panels (each label once), the colour bar of
    ``scatter`` (labelled ``colour``), the title; the figure written atomically."""
    axes[0][0].set_ylabel(axis_label(y, length))
    handles, labels = [], []
    for ax in axes[0]:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=len(labels),
               bbox_to_anchor=(0.5, -0.06), frameon=False)
    if scatter is not None:
        fig.colorbar(scatter, ax=list(axes[0]), label=colour, shrink=0.9)
    if facet and title:
        fig.suptitle(plot.plain(title), fontsize=10)
    from .io import atomic

    with atomic(Path(path)) as partial:
        fig.savefig(partial, dpi=130, bbox_inches="tight",
                    format=Path(path).suffix.lstrip(".") or "png")
    return path


def stability_map(records: list[dict], x: str, y: str, path: Path, facet: str | None = None,
                  title: str | None = None, length: str = "mm") -> Path:
    """Scatter of the designs over two parameters, one panel per value of ``facet``:
    mode II stable (coloured by its energy barrier, ``U0`` units), unstable, no mode II,
    jammed, failed.

    Raises
    ------
    KeyError
        A named parameter is varied by no design of ``records`` (each a row with its
        ``params``).
    """
    records, facets, fig, axes = _panels(records, x, y, facet, "design")
    barriers = [r["ii_barrier"] for r in records if map_class(r) == "stable"
                and r.get("ii_barrier") is not None]
    vmax = max(barriers) if barriers else 1.0
    scatter = None
    for ax, value in zip(axes[0], facets, strict=True):
        chosen = [r for r in records if facet is None or r.get(facet) == value]
        for cls, (label, marker, color) in _CLASSES.items():
            pts = [(r[x], r[y]) for r in chosen if map_class(r) == cls and x in r and y in r]
            if pts:
                ax.scatter(*zip(*pts, strict=True), marker=marker, c=color, s=36, label=label,
                           linewidths=1.2)
        stable = [r for r in chosen if map_class(r) == "stable"]
        if stable:
            scatter = ax.scatter([r[x] for r in stable], [r[y] for r in stable], marker="o",
                                 c=[r.get("ii_barrier") or 0.0 for r in stable], cmap="viridis",
                                 vmin=0.0, vmax=vmax, s=60, edgecolors="k", linewidths=0.5,
                                 label="II stable")
        _label_panel(ax, x, length, facet, value, title, "mode II stability")
    return _finish(fig, axes, y, length, scatter, "mode II barrier (U0)", facet, title, path)


def lock_class(record: dict) -> str:
    """A bending row's class on the lock map: ``locked`` (a lock found, the run to its
    end or jammed), ``stopped`` (a lock found, then the run stopped in the solver), ``no
    lock``, or ``failed``."""
    lock = record.get("lock_kappa_star")
    status = record.get("status")
    if lock is not None:
        return "locked" if status in ("converged", "jammed") else "stopped"
    return "no lock" if status in ("converged", "jammed") else "failed"


def lock_map(records: list[dict], x: str, y: str, path: Path, facet: str | None = None,
             title: str | None = None, length: str = "mm") -> Path:
    """The bending rows of a store over two parameters, one panel per value of ``facet``:
    coloured by the locking curvature ``kappa L_m`` (:attr:`scaledskin.BendingResult.
    locking_curvature` times ``L_m``), a red edge where the run stopped in the solver
    after its lock, open where it did not lock, a cross where it failed.

    Raises
    ------
    KeyError
        A named parameter is varied by no bending row of ``records``.
    """
    records, facets, fig, axes = _panels([r for r in records if r.get("kind") == "bend"],
                                         x, y, facet, "bending design")
    locks = [r["lock_kappa_star"] for r in records if r.get("lock_kappa_star") is not None]
    low, high = (min(locks), max(locks)) if locks else (0.0, 1.0)
    scatter = None
    for ax, value in zip(axes[0], facets, strict=True):
        chosen = [r for r in records if facet is None or r.get(facet) == value]
        for cls, edge in (("locked", "k"), ("stopped", "C3")):
            pts = [r for r in chosen if lock_class(r) == cls]
            if pts:
                scatter = ax.scatter([r[x] for r in pts], [r[y] for r in pts], marker="o",
                                     c=[r["lock_kappa_star"] for r in pts], cmap="viridis",
                                     vmin=low, vmax=high, s=70, edgecolors=edge,
                                     linewidths=0.6 if cls == "locked" else 1.8,
                                     label=("locked" if cls == "locked" else
                                            "locked, then stopped in the solver"))
        for cls, marker, label in (("no lock", "o", "no lock within the run"),
                                   ("failed", "x", "failed / invalid")):
            pts = [(r[x], r[y]) for r in chosen if lock_class(r) == cls]
            if pts:
                ax.scatter(*zip(*pts, strict=True), marker=marker, s=50, label=label,
                           facecolors="none" if marker == "o" else "k", edgecolors="k")
        _label_panel(ax, x, length, facet, value, title, "where the skin locks")
    return _finish(fig, axes, y, length, scatter, r"locking curvature $\kappa L_m$", facet,
                   title, path)


@dataclass(frozen=True)
class _StoredMode:
    kind: str | None
    delta_T_star: float
    U_star: float
    stable: bool


@dataclass(frozen=True)
class StoredLandscape:
    """A landscape read back from a store, shaped as the plots expect a result."""

    name: str
    delta_T_star: np.ndarray
    F_T_star: np.ndarray
    U_star: np.ndarray
    modes: tuple
    jammed: bool

    @classmethod
    def of(cls, name: str, row: dict, curves: dict) -> StoredLandscape:
        modes = tuple(_StoredMode(m["kind"], m["delta_T_star"], m["U_star"], m["stable"])
                      for m in row.get("modes", []))
        return cls(name, curves["delta_T_star"], curves["F_T_star"], curves["U_star"], modes,
                   bool(row.get("jammed")))


def show_design(entry, curves: dict, out: Path) -> list[Path]:
    """Replot one stored design into ``out``: ``landscape.png`` and ``shapes.png`` (a
    landscape) or ``compression.png`` and ``shapes.png`` (a compression); none for a design
    without curves. Returns the files written."""
    from ..design import design_from_dict
    from ..model.assembly import build_model

    out.mkdir(parents=True, exist_ok=True)
    row = entry.row
    name = (entry.design or {}).get("name") or entry.id
    written = []
    if not curves:
        return written
    model = build_model(design_from_dict(entry.design))
    if row["kind"] == "bend":  # a moment-curvature curve; a sweep keeps no bent states
        fig, ax = plot.new_figure((6, 4))
        ax.plot(curves["kappa_star"], curves["M_star"], "-", lw=1.5)
        ax.set_xlabel(r"$\kappa L_m$ (total turn, rad)")
        ax.set_ylabel(r"$M^* = M L_m / EI$")
        ax.set_title(plot.plain(name), fontsize=9)
        ax.grid(alpha=0.3)
        return [plot._save(fig, out / "bending.png")]
    if row["kind"] == "landscape":
        result = StoredLandscape.of(name, row, curves)
        written.append(plot.landscape_curves([result], out / "landscape.png", labels=[name]))
        labels = [f"{m.kind} at {m.delta_T_star:+.3f} ({'stable' if m.stable else 'unstable'})"
                  for m in result.modes]
        states = curves["mode_states"]
        title = "modes along the probe"
    else:
        fig, ax = plot.new_figure((6, 4))
        ax.plot(curves["end_shortening_star"], curves["force_star"], "-", lw=1.5)
        ax.set_xlabel(r"$\delta_L^* = \delta_L / L_m$")
        ax.set_ylabel(r"$F_L^* = F_L L_m^2 / EI$")
        ax.set_title(plot.plain(name), fontsize=9)
        ax.grid(alpha=0.3)
        written.append(plot._save(fig, out / "compression.png"))
        states = curves["shape_states"]
        labels = [rf"$\delta_L^*$ = {curves['end_shortening_star'][i]:.3g}"
                  for i in curves["shape_index"]]
        title = "deformed shapes"
    fig, ax = plot.new_figure((7, 3.6))
    colors = plot._colors("viridis", len(states))
    for color, q, label in zip(colors, states, labels, strict=True):
        plot.draw_state(ax, model, q, color=color, label=label)
    ax.set_aspect("equal")
    if len(states):
        ax.legend(fontsize=7, loc="best")
    ax.set_title(title)
    written.append(plot._save(fig, out / "shapes.png"))
    return written
