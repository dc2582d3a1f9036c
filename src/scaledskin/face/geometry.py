"""The deformed geometry of one state, for CAD or to overlay on a photograph of an
experiment: the membrane's centre line, every scale's outline and the clamp jaws, in the
design's length unit, as CSV and as SVG.

A periodic cell's state (``bend(..., periodic=True)``) adds the next cell, its image:
``next_membrane`` and ``image`` parts.

``state.csv``: one row per vertex, ``part`` (``membrane``, ``scale``, ``jaw``, and for a
periodic cell ``next_membrane`` and ``image``),
``index`` (the scale's number counted along the strip from the left, with its face; the
jaw's side), ``vertex`` and ``x``, ``y``. ``state.svg``: the same outlines, y up (the
figure's frame, flipped into SVG's), one ``<polyline>`` for the membrane and one
``<polygon>`` per scale and jaw, sized in the design's unit where SVG has it (mm, cm, in).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from ..model.geometry import rotation
from .io import atomic, write_csv

__all__ = ["StateGeometry", "export_states", "state_geometry", "write_state_csv",
           "write_state_svg"]

#: the length units SVG sizes directly (others are drawn unitless)
_SVG_UNITS = {"mm", "cm", "in"}


@dataclass(frozen=True)
class StateGeometry:
    """The outlines of one state, length units: ``membrane`` (n, 2), and ``scales`` and
    ``jaws`` as ``(label, (k, 2) vertices)`` in drawing order; a periodic cell's next cell,
    ``next_membrane`` (n, 2) and its scales ``images`` (none for a strip)."""

    membrane: np.ndarray
    scales: tuple[tuple[str, np.ndarray], ...]
    jaws: tuple[tuple[str, np.ndarray], ...]
    length_unit: str = "mm"
    name: str = ""
    next_membrane: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    images: tuple[tuple[str, np.ndarray], ...] = ()


def state_geometry(model, q: np.ndarray) -> StateGeometry:
    """The outlines of the model's state ``q`` (the model's DOFs first; a probe's or a
    load's ghost DOFs after them are ignored)."""
    q = np.asarray(q, dtype=float)[:model.n_dof]
    membrane = model.node_positions(q)
    scales = []
    for body in model.rigid_bodies:
        centre, turn = q[body.dofs[:2]], rotation(q[body.dofs[2]])
        for poly in body.polygons:
            # in the body's own frame a scale lies above (top) or below (bottom) the
            # membrane's segment
            face = "top" if poly[:, 1].mean() > 0.0 else "bottom"
            scales.append((face, centre + poly @ turn.T))
    # number the scales along the strip on each face, from the left clamp
    order = sorted(range(len(scales)), key=lambda k: (scales[k][0], scales[k][1][:, 0].mean()))
    counts: dict[str, int] = {}
    labelled = [None] * len(scales)
    for k in order:
        face = scales[k][0]
        counts[face] = counts.get(face, 0) + 1
        labelled[k] = (f"{face} {counts[face]}", scales[k][1])
    jaws = []
    for jaw in model.jaws:
        verts = q[jaw.dofs[:2]] + jaw.polygons[0] @ rotation(q[jaw.dofs[2]]).T
        left = verts[:, 0].mean() < membrane[:, 0].mean()
        end = membrane[0] if left else membrane[-1]
        face = "top" if verts[:, 1].mean() > end[1] else "bottom"
        jaws.append((f"{'left' if left else 'right'} {face}", verts))
    design = model.design
    image = model.contact.image if model.contact is not None else None
    if image is None:
        return StateGeometry(membrane, tuple(labelled), tuple(jaws), design.units.length,
                             design.name or "")
    return StateGeometry(membrane, tuple(labelled), tuple(jaws), design.units.length,
                         design.name or "", image.carry(q, membrane),
                         tuple((f"next {label}", image.carry(q, verts))
                               for label, verts in labelled))


def write_state_csv(geometry: StateGeometry, path: Path) -> Path:
    """``path``: one row per vertex (see the module docstring), atomically."""
    rows = [("membrane", "", i, x, y) for i, (x, y) in enumerate(geometry.membrane)]
    rows += [("next_membrane", "", i, x, y) for i, (x, y) in enumerate(geometry.next_membrane)]
    for part, outlines in (("scale", geometry.scales), ("jaw", geometry.jaws),
                           ("image", geometry.images)):
        rows += [(part, label, i, x, y) for label, verts in outlines
                 for i, (x, y) in enumerate(verts)]
    names = ["part", "index", "vertex", "x", "y"]
    columns = list(zip(*rows, strict=True))
    return write_csv(Path(path), {n: np.array(c, dtype=object)
                                  for n, c in zip(names, columns, strict=True)})


def write_state_svg(geometry: StateGeometry, path: Path, margin: float = 2.0) -> Path:
    """``path``: the outlines as SVG (y up), ``margin`` length units around them."""
    every = np.vstack([geometry.membrane, geometry.next_membrane,
                       *(v for _, v in geometry.scales), *(v for _, v in geometry.jaws),
                       *(v for _, v in geometry.images)])
    low, high = every.min(axis=0) - margin, every.max(axis=0) + margin
    width, height = high - low

    def points(verts: np.ndarray) -> str:  # SVG's y runs down: flip about the box
        return " ".join(f"{x - low[0]:.6g},{high[1] - y:.6g}" for x, y in verts)

    unit = geometry.length_unit if geometry.length_unit in _SVG_UNITS else ""
    stroke = 0.002 * max(width, height)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.6g}{unit}" '
        f'height="{height:.6g}{unit}" viewBox="0 0 {width:.6g} {height:.6g}">',
        f"<title>{escape(geometry.name or 'state')} (lengths in "
        f"{escape(geometry.length_unit)})</title>",
        f'<g id="jaws" fill="#999999" fill-opacity="0.3" stroke="#4d4d4d" '
        f'stroke-width="{stroke:.3g}">',
        *(f'<polygon id="jaw {escape(label)}" points="{points(v)}"/>'
          for label, v in geometry.jaws),
        "</g>",
        f'<g id="scales" fill="#1f77b4" fill-opacity="0.35" stroke="#000000" '
        f'stroke-width="{stroke:.3g}">',
        *(f'<polygon id="scale {escape(label)}" points="{points(v)}"/>'
          for label, v in geometry.scales),
        "</g>",
        f'<polyline id="membrane" fill="none" stroke="#1f77b4" '
        f'stroke-width="{3 * stroke:.3g}" points="{points(geometry.membrane)}"/>',
        *([f'<g id="next cell" fill="#1f77b4" fill-opacity="0.15" stroke="#7f7f7f" '
           f'stroke-width="{stroke:.3g}" stroke-dasharray="{4 * stroke:.3g}">',
           *(f'<polygon id="{escape(label)}" points="{points(v)}"/>'
             for label, v in geometry.images),
           f'<polyline id="next membrane" fill="none" '
           f'stroke-width="{3 * stroke:.3g}" points="{points(geometry.next_membrane)}"/>',
           "</g>"] if len(geometry.next_membrane) else []),
        "</svg>",
    ]
    path = Path(path)
    with atomic(path) as partial:
        partial.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def export_states(result, out: Path, indices: list[int] | None = None) -> list[Path]:
    """Write the geometry of states of a study result (as :func:`scaledskin.load_result`
    or a study returns it) into ``out``, CSV and SVG each: the states at ``indices``
    (negative: from the end), or by default the last state of a compression and each
    mode's state of a landscape (``mode_II_+0.000.csv``, ...). Returns the paths.

    Raises
    ------
    IndexError
        An index outside the result's states.
    """
    out = Path(out)
    states, model = result.states, result.model
    named: list[tuple[str, int]] = []
    if indices:
        for i in indices:
            if not -len(states) <= i < len(states):
                raise IndexError(f"state {i}: the result has {len(states)} states "
                                 f"(0 to {len(states) - 1}, or negative from the end)")
            named.append((f"state_{i % len(states):04d}", i % len(states)))
    elif hasattr(result, "modes"):
        for mode in result.modes:
            i = int(np.argmin(np.abs(result.delta_T_star - mode.delta_T_star)))
            named.append((f"mode_{mode.kind}_{mode.delta_T_star:+.3f}", i))
    elif len(states):
        named.append((f"state_{len(states) - 1:04d}", len(states) - 1))
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, i in named:
        geometry = state_geometry(model, states[i])
        written += [write_state_csv(geometry, out / f"{name}.csv"),
                    write_state_svg(geometry, out / f"{name}.svg")]
    return written
