"""Where the scales sit: placements, bonded (rigid) regions and free membrane segments.

A bonded region is a maximal x-interval covered by at least one scale on either face; the
membrane there is rigid and, with every scale on it, forms one rigid body. The membrane
between regions (and between a clamp and the first region) is free and is meshed with beams.

:func:`layout` computes all of it once per design, into a :class:`Layout` value that the
mesher (:mod:`.assembly`), the size estimate and the sweeps' coverage read.
"""

from __future__ import annotations

import bisect
import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .contact import clip_polygon, polygon_area

if TYPE_CHECKING:
    from ..design import Design, ScaleGroup

__all__ = ["BondedRegion", "Layout", "ScalePlacement", "check_layout", "check_vertices",
           "coverage", "free_segments", "layout", "placements", "scale_outline"]

#: shortest free membrane segment the mesh resolves, as a fraction of ``L_m``
MIN_FREE_FRACTION = 1e-4


@dataclass(frozen=True)
class ScalePlacement:
    """One rigid scale bonded on ``x0 <= x <= x0 + length`` of ``face``, length units.

    ``outline``: its section's vertices, counter-clockwise as drawn on the top face, in the
    scale's frame (``x`` from ``x0`` along the membrane, ``y`` away from the membrane's
    surface; :func:`scale_outline`).
    """

    face: str
    x0: float
    length: float
    thickness: float
    contact_modulus: float
    group: int
    outline: tuple[tuple[float, float], ...]
    #: the length ``L`` the contact law scales with when this scale is penetrated: the
    #: bonded base, or an imbricated scale's plate (0: the base)
    plate_length: float = 0.0
    #: Coulomb's coefficient of its faces (its group's ``friction``)
    friction: float = 0.0

    @property
    def x1(self) -> float:
        return self.x0 + self.length

    @property
    def contact_length(self) -> float:
        """``L`` of the contact law for this scale (length)."""
        return self.plate_length or self.length

    @property
    def height(self) -> float:
        """How far the section stands off the membrane's surface (length)."""
        return max(y for _, y in self.outline)

    def surface_outline(self) -> list[tuple[float, float]]:
        """The section on the membrane's flat surface: ``(x, h)`` with ``x`` along the
        membrane (length) and ``h`` the height away from the surface, negative on the
        bottom face; counter-clockwise in the ``(x, h)`` plane."""
        if self.face == "top":
            return [(self.x0 + x, y) for x, y in self.outline]
        return [(self.x0 + x, -y) for x, y in reversed(self.outline)]


def _rectangle(length: float, thickness: float) -> tuple[tuple[float, float], ...]:
    return ((0.0, 0.0), (length, 0.0), (length, thickness), (0.0, thickness))


def scale_outline(group: ScaleGroup, length: float) -> tuple[tuple[float, float], ...]:
    """The section of a scale of ``group`` with base ``length`` (length units): its
    vertices counter-clockwise in the scale's frame (``x`` from the base's left end along
    the membrane, ``y`` away from the surface), as :class:`~scaledskin.design.ScaleGroup`
    describes each shape."""
    t = group.thickness
    if group.shape == "rectangle":
        return _rectangle(length, t)
    if group.shape in ("parallelogram", "trapezoid"):
        shift = t * math.tan(math.radians(group.slant))
        if group.shape == "parallelogram":
            return ((0.0, 0.0), (length, 0.0), (length + shift, t), (shift, t))
        return ((0.0, 0.0), (length, 0.0), (length - shift, t), (shift, t))
    if group.shape == "imbricated":
        return _imbricated(length, group.plate_length, t, math.radians(group.inclination))
    vertices = _counter_clockwise(group.vertices)
    return tuple((x * length, y * t) for x, y in vertices)


def _imbricated(foot: float, plate: float, t: float, angle: float):
    """An imbricated scale's section: the plate (``plate`` by ``t``) with its underside
    rising at ``angle`` from the pivot (0, 0), hulled with the foot's end (``foot``, 0)
    (a thin wedge under the plate); counter-clockwise and convex while ``foot < plate
    cos(angle)``."""
    c, s = math.cos(angle), math.sin(angle)
    return ((0.0, 0.0), (foot, 0.0), (plate * c, plate * s),
            (plate * c - t * s, plate * s + t * c), (-t * s, t * c))


def _counter_clockwise(vertices) -> list[tuple[float, float]]:
    points = [(float(x), float(y)) for x, y in vertices]
    return points if polygon_area(np.array(points)) > 0.0 else points[::-1]


def check_vertices(vertices) -> None:
    """Raise ``ValueError`` unless ``vertices`` (a polygon scale's, in units of its length
    and thickness) make a convex polygon of positive area, without repeated vertices, that
    sits on the membrane (lowest ``y`` 0) and is as tall as the scale (highest ``y`` 1)."""
    points = [(float(x), float(y)) for x, y in vertices]
    if len(points) < 3:
        raise ValueError(f"`vertices` has {len(points)} points; a polygon needs at least 3")
    n = len(points)
    for i in range(n):
        (x0, y0), (x1, y1) = points[i], points[(i + 1) % n]
        if math.hypot(x1 - x0, y1 - y0) < 1e-9:
            raise ValueError(f"`vertices` {i} and {(i + 1) % n} coincide at {points[i]}; "
                             "remove one")
    area = polygon_area(np.array(points))
    if abs(area) < 1e-9:
        raise ValueError("`vertices` enclose no area (they lie on a line); give a polygon")
    points = points if area > 0.0 else points[::-1]
    for i in range(n):
        (ax, ay), (bx, by), (cx, cy) = points[i - 1], points[i], points[(i + 1) % n]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) < -1e-12:
            raise ValueError(f"`vertices` are not convex at {points[i]}: the contact model "
                             "works on convex scales; split the scale or take its convex "
                             "hull")
    low, high = min(y for _, y in points), max(y for _, y in points)
    if abs(low) > 1e-9 or abs(high - 1.0) > 1e-9:
        raise ValueError(f"`vertices` span y = {low:g} to {high:g}; y is in units of the "
                         "scale's thickness from the membrane's surface, so the lowest "
                         "vertex has y = 0 and the highest y = 1")


@dataclass(frozen=True)
class BondedRegion:
    """A rigid body: the membrane on ``[x0, x1]`` and the scales bonded to it."""

    x0: float
    x1: float
    scales: tuple[int, ...]  # indices into :func:`placements`


def placements(design: Design) -> tuple[ScalePlacement, ...]:
    """Every scale of the design, sorted by face then position."""
    result = []
    for group_index, group in enumerate(design.scales):
        starts, length = group.scale_starts(design.membrane.length)
        outline = scale_outline(group, length)
        plate = group.plate_length or 0.0
        for face in group.faces:
            for x0 in starts:
                result.append(
                    ScalePlacement(face, x0, length, group.thickness, group.contact_modulus,
                                   group_index, outline, plate, group.friction)
                )
    return tuple(sorted(result, key=lambda s: (s.face, s.x0)))


def bonded_regions(scales: tuple[ScalePlacement, ...]) -> tuple[BondedRegion, ...]:
    """Merge the x-intervals of all scales (any face) into rigid bodies, left to right."""
    order = sorted(range(len(scales)), key=lambda i: scales[i].x0)
    regions: list[list] = []
    for i in order:
        scale = scales[i]
        if regions and scale.x0 <= regions[-1][1]:
            regions[-1][1] = max(regions[-1][1], scale.x1)
            regions[-1][2].append(i)
        else:
            regions.append([scale.x0, scale.x1, [i]])
    return tuple(BondedRegion(a, b, tuple(idx)) for a, b, idx in regions)


@dataclass(frozen=True)
class Layout:
    """A design's layout, computed once (:func:`layout`), length units.

    ``scales``: every placement (:func:`placements`); ``regions``: the rigid bodies of the
    paper's rigid bond (:func:`bonded_regions`); ``free``: the free membrane segments
    between them (:func:`free_segments`); ``cuts``: the ends of every scale's bonded base
    with 0 and ``L_m``, sorted, where a compliant bond's mesh is cut.
    """

    length: float
    scales: tuple[ScalePlacement, ...]
    regions: tuple[BondedRegion, ...]
    free: tuple[tuple[float, float], ...]
    cuts: tuple[float, ...]

    @property
    def coverage(self) -> float:
        """Fraction of the membrane's length under a scale on either face (0 bare, 1
        covered): the bonded regions' total length over ``L_m``."""
        return sum(r.x1 - r.x0 for r in self.regions) / self.length

    def on_face(self, face: str) -> list[ScalePlacement]:
        """The scales of ``face``, left to right."""
        return [s for s in self.scales if s.face == face]


@functools.lru_cache(maxsize=256)
def layout(design: Design) -> Layout:
    """The design's :class:`Layout`, computed once per design (designs are immutable and
    hashable; the cache keeps the last 256)."""
    scales = placements(design)
    regions = bonded_regions(scales)
    length = design.membrane.length
    cuts = tuple(sorted({0.0, length} | {v for s in scales for v in (s.x0, s.x1)}))
    return Layout(length, scales, regions, free_segments(length, regions), cuts)


def coverage(design: Design) -> float:
    """Fraction of the membrane's length under a scale on either face (0 bare, 1 covered):
    :attr:`Layout.coverage`."""
    return layout(design).coverage


def free_segments(length: float,
                  regions: tuple[BondedRegion, ...]) -> tuple[tuple[float, float], ...]:
    """The free membrane intervals between the clamps and the bonded regions."""
    edges = [0.0] + [v for r in regions for v in (r.x0, r.x1)] + [length]
    return tuple((edges[2 * i], edges[2 * i + 1]) for i in range(len(edges) // 2))


def _check_groups(design: Design, min_free: float) -> None:
    """Uniform layouts: scales of positive length and gaps the mesh can resolve."""
    length = design.membrane.length
    for i, group in enumerate(design.scales):
        if group.positions is not None:
            continue
        scale_length = (length - (group.count + 1) * group.gap) / group.count
        if scale_length <= 0:
            raise ValueError(
                f"`scales.{i}`: count = {group.count} with gap = {group.gap:g} leaves each scale "
                f"(L_m - (count + 1) gap) / count = {scale_length:.6g} long; reduce `count` or "
                "`gap`"
            )
        if group.gap < min_free:
            raise ValueError(
                f"`scales.{i}.gap` = {group.gap:g} is below the {min_free:.3g} the mesh can "
                f"resolve (1e-4 L_m); increase `gap` to at least {min_free:.3g}"
            )


def _where(scale: ScalePlacement) -> str:
    return f"`scales.{scale.group}` ({scale.face} scale at x = {scale.x0:.6g})"


def _check_face(scales: list[ScalePlacement], length: float, min_free: float) -> None:
    for scale in scales:
        if scale.x0 < min_free or scale.x1 > length - min_free:
            raise ValueError(
                f"{_where(scale)} spans x = {scale.x0:.6g} to {scale.x1:.6g} but the free "
                f"membrane runs from 0 to {length:.6g} and needs a gap of at least "
                f"{min_free:.3g} at each clamp; move `positions` inward or shorten `length`"
            )
    for left, right in zip(scales, scales[1:], strict=False):
        if right.x0 < left.x1 + min_free:
            raise ValueError(
                f"scales overlap on the {left.face} face: {_where(left)} ends at "
                f"x = {left.x1:.6g} but {_where(right)} starts at x = {right.x0:.6g} "
                f"(gaps below {min_free:.3g} cannot be meshed); move `positions` apart or "
                "shorten `length`"
            )


def _check_opposite_faces(scales: tuple[ScalePlacement, ...], length: float) -> None:
    """Under the rigid bond a top and a bottom scale either face each other exactly (the
    paper's two-face design, ``face = "both"``) or do not overlap in x: a partial overlap
    would silently make both scales and the membrane between one rigid slab."""
    tol = 1e-9 * length
    bottom = sorted((s for s in scales if s.face == "bottom"), key=lambda s: s.x0)
    ends = [s.x1 for s in bottom]  # increasing: scales on one face do not overlap
    for top in (s for s in scales if s.face == "top"):
        for other in bottom[bisect.bisect_right(ends, top.x0 + tol):]:
            if other.x0 >= top.x1 - tol:
                break
            if abs(other.x0 - top.x0) <= tol and abs(other.x1 - top.x1) <= tol:
                continue
            raise ValueError(
                f"{_where(top)} and {_where(other)} overlap in x without facing each other "
                "exactly: under the paper's rigid bond the membrane under each scale is "
                "rigid, so both scales and the membrane between would be one rigid slab from "
                f"x = {min(top.x0, other.x0):.6g} to {max(top.x1, other.x1):.6g}. Align them "
                "(the same x0 and length, as `face = \"both\"` does), move them apart, or "
                "add a `[bond]` table, which models each scale as a body of its own")


def _check_shapes(design: Design) -> None:
    """A trapezoid's top face of positive length; an imbricated scale's foot under its
    plate."""
    for i, group in enumerate(design.scales):
        length = group.scale_starts(design.membrane.length)[1]
        if group.shape == "imbricated":
            reach = group.plate_length * math.cos(math.radians(group.inclination))
            if not length < reach:
                raise ValueError(
                    f"`scales.{i}`: the foot (the scale's `length`, {length:.4g}) reaches "
                    f"past its plate's end ({reach:.4g} along the membrane: plate_length x "
                    "cos(inclination)); give a shorter foot, a longer plate or a smaller "
                    "inclination")
        if group.shape != "trapezoid":
            continue
        top = length - 2.0 * group.thickness * math.tan(math.radians(group.slant))
        if not top > 1e-9 * length:
            raise ValueError(
                f"`scales.{i}`: a trapezoid {length:.4g} long and {group.thickness:g} thick "
                f"with slant = {group.slant:g} degrees has a top face {top:.3g} long; give a "
                "smaller `slant` (or a triangle as shape = \"polygon\")")


def _check_interpenetration(scales: list[ScalePlacement]) -> None:
    """Scales of one face may overlap in plan (a slanted scale leaning over its neighbour's
    base) but not cut into each other at rest: on the flat surface, no two sections share
    area."""
    outlines = [np.array(s.surface_outline()) for s in scales]
    reach = [(o[:, 0].min(), o[:, 0].max()) for o in outlines]
    order = sorted(range(len(scales)), key=lambda k: reach[k][0])
    for n, i in enumerate(order):
        for j in order[n + 1:]:
            if reach[j][0] >= reach[i][1]:
                break
            common = polygon_area(clip_polygon(outlines[i], outlines[j]))
            smaller = min(polygon_area(outlines[i]), polygon_area(outlines[j]))
            if common > 1e-9 * smaller:
                a, b = sorted((scales[i], scales[j]), key=lambda s: s.x0)
                raise ValueError(
                    f"{_where(a)} and {_where(b)} cut into each other at rest (their "
                    f"sections share {common:.3g} of area): a scale may lean over its "
                    "neighbour, not through it. Give a smaller `slant`, a wider `gap`, or "
                    "thinner scales")


def check_layout(design: Design) -> None:
    """Raise ``ValueError`` (a clear message) if the scales do not fit or cannot be meshed."""
    length = design.membrane.length
    min_free = MIN_FREE_FRACTION * length
    _check_groups(design, min_free)
    _check_shapes(design)
    scales = placements(design)  # not the cached layout: the design is not valid yet
    for face in ("top", "bottom"):
        on_face = [s for s in scales if s.face == face]
        _check_face(on_face, length, min_free)
        if any(design.scales[s.group].shape != "rectangle" for s in on_face):
            _check_interpenetration(on_face)  # rectangles on one face cannot overlap
    if design.bond is None:
        _check_opposite_faces(scales, length)
    for a, b in free_segments(length, bonded_regions(scales)):
        if b - a < min_free:
            raise ValueError(
                f"the free membrane between x = {a:.10g} and {b:.10g} ({b - a:.3g} long) is "
                f"shorter than the {min_free:.3g} the mesh can resolve (scales on opposite "
                "faces almost meet); "
                "align them or widen the gap"
            )
