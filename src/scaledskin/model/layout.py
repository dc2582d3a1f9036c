"""Where the scales sit: placements, bonded (rigid) regions and free membrane segments.

A bonded region is a maximal x-interval covered by at least one scale on either face; the
membrane there is rigid and, with every scale on it, forms one rigid body. The membrane
between regions (and between a clamp and the first region) is free and is meshed with beams.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..design import Design

__all__ = ["BondedRegion", "ScalePlacement", "check_layout", "coverage", "free_segments",
           "placements"]

#: shortest free membrane segment the mesh resolves, as a fraction of ``L_m``
MIN_FREE_FRACTION = 1e-4


@dataclass(frozen=True)
class ScalePlacement:
    """One rigid rectangular scale: ``x0 <= x <= x0 + length`` on ``face``, length units."""

    face: str
    x0: float
    length: float
    thickness: float
    contact_modulus: float
    group: int

    @property
    def x1(self) -> float:
        return self.x0 + self.length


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
        for face in group.faces:
            for x0 in starts:
                result.append(
                    ScalePlacement(face, x0, length, group.thickness, group.contact_modulus,
                                   group_index)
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


def coverage(design: Design) -> float:
    """Fraction of the membrane's length under a scale on either face (0 bare, 1 covered):
    the bonded regions' total length over ``L_m``."""
    regions = bonded_regions(placements(design))
    return sum(r.x1 - r.x0 for r in regions) / design.membrane.length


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


def check_layout(design: Design) -> None:
    """Raise ``ValueError`` (a clear message) if the scales do not fit or cannot be meshed."""
    length = design.membrane.length
    min_free = MIN_FREE_FRACTION * length
    _check_groups(design, min_free)
    scales = placements(design)
    for face in ("top", "bottom"):
        _check_face([s for s in scales if s.face == face], length, min_free)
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
