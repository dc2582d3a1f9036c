"""From a :class:`~scaledskin.design.Design` to a discrete model: DOFs, elements, bodies.

Unknowns (SPEC section 2): the interior nodes of the free membrane segments, 3 DOF each
``(x, y, theta)``, and one body per bonded region, 3 DOF each ``(X, Y, Theta)``: the current
position of its reference point and its rotation increment. The two clamps are bodies too,
with all DOFs prescribed. A segment's end node is tied to its body by the rigid-body map
``node = (X, Y) + R(Theta) o0``, ``theta = Theta``; for a clamp ``o0 = 0``. DOFs are
numbered along the membrane, so the beam part of the tangent is banded.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..design import Design
from .beam import BeamSet
from .bond import BondSet, layer_stiffness
from .contact_element import ContactElements
from .geometry import arc_points, rotation
from .layout import ScalePlacement, bonded_regions, free_segments, placements
from .rigid import place, place_points
from .tangent import LayoutCache

__all__ = ["Body", "MembranePoint", "Model", "build_model", "mesh_size"]


@dataclass(frozen=True)
class Body:
    """A rigid body (bonded region with its scales) or a clamp.

    ``polygons`` are the scales' reference vertices relative to ``reference_point``, each
    (4, 2) and counter-clockwise; ``scale_lengths`` their lengths ``L`` (length units).
    """

    dofs: np.ndarray
    reference_point: np.ndarray
    s_range: tuple[float, float]
    polygons: tuple[np.ndarray, ...]
    scale_lengths: tuple[float, ...]
    contact_moduli: tuple[float, ...]
    is_clamp: bool
    edge_offsets: np.ndarray  # (2, 2): the bonded membrane's ends relative to the reference
    rigid_membrane: bool = True  # False: a scale on a compliant bond, the membrane beneath
    faces: tuple[str, ...] = ()  # faces its scales are on


@dataclass(frozen=True)
class MembranePoint:
    """A material point of the membrane centre line: ``position = q[dofs[:2]] + R o0``."""

    dofs: np.ndarray
    offset: np.ndarray
    s: float

    def position(self, q: np.ndarray) -> np.ndarray:
        """Current (x, y) of the point, length units (the rigid map, :mod:`.rigid`)."""
        x, y, _, _ = place(q[self.dofs[0]], q[self.dofs[1]], q[self.dofs[2]],
                           self.offset[0], self.offset[1])
        return np.array([x, y])

    def heights(self, states: np.ndarray) -> np.ndarray:
        """Current y of the point in each of the states (k, n_dof), length units: the rigid
        map's y, ``Y + sin(Theta) o_x + cos(Theta) o_y``, for all states at once."""
        states = np.asarray(states)
        theta = states[:, self.dofs[2]]
        return (states[:, self.dofs[1]] + np.sin(theta) * self.offset[0]
                + np.cos(theta) * self.offset[1])


@dataclass(frozen=True, eq=False)
class Model:
    """The discrete model; immutable, shared by every solver step.

    ``elements`` are the element sets of the potential (:mod:`.element`): the beams, the
    compliant bonds when the design has them, the probe spring once a study adds it
    (:func:`.probe.with_probe`); ``contact`` the contact between rigid bodies (None with
    fewer than two); ``layouts`` the band layouts of the tangent (:mod:`.tangent`).
    """

    design: Design
    n_dof: int
    q_ref: np.ndarray
    is_rotation: np.ndarray
    elements: tuple
    contact: ContactElements | None
    node_points: tuple[MembranePoint, ...]
    bodies: tuple[Body, ...]
    free_dofs: np.ndarray
    driven_dof: int
    midpoint: MembranePoint
    layouts: LayoutCache = field(repr=False)
    element_s: np.ndarray | None = None  # (n_e, 2) reference arc length of element ends
    probe_dof: int | None = None

    @cached_property
    def _node_maps(self) -> tuple[np.ndarray, np.ndarray]:
        """(k, 3) DOFs and (k, 2) offsets of :attr:`node_points`, for the vectorised map."""
        return (np.array([p.dofs for p in self.node_points], dtype=np.int64).reshape(-1, 3),
                np.array([p.offset for p in self.node_points], dtype=float).reshape(-1, 2))

    def node_positions(self, q: np.ndarray) -> np.ndarray:
        """(k, 2) current (x, y) of every membrane node, length units: the rigid map of
        :class:`MembranePoint` for all nodes at once."""
        dofs, offsets = self._node_maps
        return place_points(np.asarray(q, dtype=float), dofs, offsets)

    @property
    def beams(self) -> BeamSet:
        """The membrane's beam elements."""
        return self.elements[0]

    @property
    def l0(self) -> np.ndarray:
        """Reference length of each beam element, length."""
        return self.beams.l0

    @property
    def element_dofs(self) -> np.ndarray:
        """(n_e, 6) DOFs of each beam element's ends."""
        return self.beams.dofs

    @property
    def bonds(self) -> BondSet | None:
        """The compliant-bond springs, if any."""
        return next((s for s in self.elements if s.kind == "bond"), None)

    @property
    def rigid_bodies(self) -> tuple[Body, ...]:
        """The bonded regions (not the clamps)."""
        return tuple(b for b in self.bodies if not b.is_clamp)

    @property
    def curvature(self) -> float:
        return self.design.imperfection.curvature_star / self.design.membrane.length

    @property
    def energy_scale(self) -> float:
        """``E I / L_m``, the scale of bending energies (force length)."""
        return self.design.membrane.bending_stiffness / self.design.membrane.length

    @property
    def dof_scale(self) -> np.ndarray:
        """Length units for positions, 1 for rotations: makes residuals and increments
        dimensionless together with :attr:`energy_scale`."""
        return np.where(self.is_rotation, 1.0, self.design.membrane.length)


def _segment_nodes(a: float, b: float, design: Design) -> np.ndarray:
    """Arc-length coordinates of a free segment's nodes, with a node at ``L_m / 2``."""
    half = 0.5 * design.membrane.length
    limit = design.element_length_limit
    pieces = [(a, half), (half, b)] if a < half < b else [(a, b)]
    count = max(design.mesh.elements_per_segment, math.ceil((b - a) / limit - 1e-9))
    nodes = [a]
    for lo, hi in pieces:
        n = max(1, round(count * (hi - lo) / (b - a)))
        nodes.extend(np.linspace(lo, hi, n + 1)[1:])
    return np.array(nodes)


def _scale_polygon(scale: ScalePlacement, design: Design, s_mid: float, angle: float):
    half_t = 0.5 * design.membrane.thickness
    y0, y1 = (half_t, half_t + scale.thickness) if scale.face == "top" else (
        -half_t - scale.thickness, -half_t)
    x0, x1 = scale.x0 - s_mid, scale.x1 - s_mid
    local = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])  # counter-clockwise
    return local @ rotation(angle).T


class _Numbering:
    """Hands out DOF indices along the membrane."""

    def __init__(self):
        self.count = 0
        self.rotation: list[bool] = []

    def take(self) -> np.ndarray:
        dofs = np.arange(self.count, self.count + 3)
        self.count += 3
        self.rotation.extend([False, False, True])
        return dofs


def _make_body(numbering, design, s0, s1, scales, is_clamp) -> Body:
    length, curvature = design.membrane.length, design.imperfection.curvature_star
    s_mid = 0.5 * (s0 + s1)
    x, y, angle = arc_points(np.array([s_mid, s0, s1]), length, curvature / length)
    reference = np.array([x[0], y[0]])
    polygons = tuple(_scale_polygon(s, design, s_mid, angle[0]) for s in scales)
    edges = np.array([[x[1], y[1]], [x[2], y[2]]]) - reference
    return Body(numbering.take(), reference, (s0, s1), polygons,
                tuple(s.length for s in scales), tuple(s.contact_modulus for s in scales),
                is_clamp, edges, faces=tuple(sorted({s.face for s in scales})))


def mesh_size(design: Design) -> tuple[int, int, int]:
    """``(elements, bodies, dofs)`` of the model :func:`build_model` would build, counted
    by the same meshing (no arrays built): for a size estimate before building."""
    length = design.membrane.length
    scales = placements(design)
    if design.bond is not None:
        cuts = sorted({0.0, length} | {v for s in scales for v in (s.x0, s.x1)})
        nodes = np.unique(np.concatenate(
            [_segment_nodes(a, b, design) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]))
        return len(nodes) - 1, len(scales), 3 * (len(nodes) + len(scales))
    regions = bonded_regions(scales)
    counts = [len(_segment_nodes(a, b, design)) for a, b in free_segments(length, regions)]
    inner = sum(n - 2 for n in counts)
    return sum(n - 1 for n in counts), len(regions), 3 * (inner + 2 + len(regions))


def build_model(design: Design) -> Model:
    """Discretise a design: number the DOFs, mesh the free segments, set the bodies.

    With ``design.bond`` set, the membrane under the scales is meshed too and each scale is
    a rigid body of its own, tied to the membrane nodes beneath it by bond springs.
    """
    if design.bond is not None:
        return _build_bonded(design)
    membrane = design.membrane
    length, curvature = membrane.length, design.imperfection.curvature_star / membrane.length
    scales = placements(design)
    regions = bonded_regions(scales)
    numbering = _Numbering()
    bodies = [_make_body(numbering, design, 0.0, 0.0, (), True)]
    elements, points = [], []
    for k, (a, b) in enumerate(free_segments(length, regions)):
        s_nodes = _segment_nodes(a, b, design)
        xs, ys, _ = arc_points(s_nodes, length, curvature)
        ends = [(bodies[-1], None)]
        ends.extend((None, numbering.take()) for _ in range(len(s_nodes) - 2))
        if k < len(regions):
            region = regions[k]
            nxt = _make_body(numbering, design, region.x0, region.x1,
                             tuple(scales[i] for i in region.scales), False)
        else:
            nxt = _make_body(numbering, design, length, length, (), True)
        bodies.append(nxt)
        ends.append((nxt, None))
        seg_points = []
        for (body, dofs), x, y, s in zip(ends, xs, ys, s_nodes, strict=True):
            if body is None:
                seg_points.append(MembranePoint(dofs, np.zeros(2), float(s)))
            else:
                offset = np.array([x, y]) - body.reference_point
                seg_points.append(MembranePoint(body.dofs, offset, float(s)))
        points.extend(seg_points)  # a body's two edge points bound its rigid stretch
        elements.extend(zip(seg_points[:-1], seg_points[1:], strict=True))
    return _finish(design, numbering, bodies, elements, points)


def _build_bonded(design: Design) -> Model:
    membrane = design.membrane
    length, curvature = membrane.length, design.imperfection.curvature_star / membrane.length
    scales = placements(design)
    cuts = sorted({0.0, length} | {v for s in scales for v in (s.x0, s.x1)})
    numbering = _Numbering()
    left = _make_body(numbering, design, 0.0, 0.0, (), True)
    bodies, points = [left], [MembranePoint(left.dofs, np.zeros(2), 0.0)]
    s_nodes = np.unique(np.concatenate(
        [_segment_nodes(a, b, design) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]))
    scale_bodies = {}
    for s in s_nodes[1:-1]:
        points.append(MembranePoint(numbering.take(), np.zeros(2), float(s)))
        for i, scale in enumerate(scales):
            if abs(scale.x0 - s) < 1e-12 * length:
                body = _make_body(numbering, design, scale.x0, scale.x1, (scale,), False)
                body = dataclasses.replace(body, rigid_membrane=False)
                scale_bodies[i] = body
                bodies.append(body)
    right = _make_body(numbering, design, length, length, (), True)
    bodies.append(right)
    points.append(MembranePoint(right.dofs, np.zeros(2), length))
    elements = list(zip(points[:-1], points[1:], strict=True))
    bonds = _bonds(design, scales, scale_bodies, points, curvature)
    return _finish(design, numbering, bodies, elements, points, bonds)


def _bonds(design, scales, scale_bodies, points, curvature) -> BondSet:
    """One spring per membrane node under each scale, over its tributary length."""
    bond, membrane = design.bond, design.membrane
    s_all = np.array([p.s for p in points])
    rows = []
    for i, scale in enumerate(scales):
        body = scale_bodies[i]
        under = np.flatnonzero((s_all >= scale.x0 - 1e-12) & (s_all <= scale.x1 + 1e-12))
        s = s_all[under]
        edges = np.concatenate([[s[0]], 0.5 * (s[1:] + s[:-1]), [s[-1]]])
        x, y, angle = arc_points(s, membrane.length, curvature)
        side = 1.0 if scale.face == "top" else -1.0
        a0 = side * 0.5 * membrane.thickness * np.stack([-np.sin(angle), np.cos(angle)], 1)
        b0 = np.stack([x, y], 1) + a0 - body.reference_point
        turn = np.arctan2(body.edge_offsets[1, 1] - body.edge_offsets[0, 1],
                          body.edge_offsets[1, 0] - body.edge_offsets[0, 0])
        t0 = np.tile([np.cos(turn), np.sin(turn)], (len(s), 1))
        k_t, k_n = layer_stiffness(bond.modulus_for(membrane), bond.shear_modulus_for(membrane),
                                   bond.thickness_for(membrane), membrane.width, np.diff(edges))
        dofs = np.array([np.concatenate([points[j].dofs, body.dofs]) for j in under])
        rows.append((dofs, a0, b0, t0, np.broadcast_to(k_t, len(s)), np.broadcast_to(k_n, len(s))))
    dofs, a0, b0, t0, k_t, k_n = (np.concatenate(parts) for parts in zip(*rows, strict=True))
    return BondSet(dofs.astype(np.int64), a0, b0, t0, np.array(k_t), np.array(k_n))


def _finish(design, numbering, bodies, elements, points, bonds=None) -> Model:
    membrane = design.membrane
    n_dof = numbering.count
    q_ref = np.zeros(n_dof)
    for body in bodies:
        q_ref[body.dofs[:2]] = body.reference_point
    body_starts = {int(b.dofs[0]) for b in bodies}
    nodes = [p for p in points if int(p.dofs[0]) not in body_starts]
    if nodes:
        q_ref[np.array([p.dofs[:2] for p in nodes])] = _ref_positions(
            np.array([p.s for p in nodes]), design)
    element_dofs = np.array([np.concatenate([a.dofs, b.dofs]) for a, b in elements],
                            dtype=np.int64)
    offsets = np.array([[a.offset, b.offset] for a, b in elements], dtype=float)
    start = _ref_positions(np.array([a.s for a, _ in elements]), design)
    end = _ref_positions(np.array([b.s for _, b in elements]), design)
    chord = end - start
    n_e = len(elements)
    beams = BeamSet(element_dofs, offsets, np.hypot(chord[:, 0], chord[:, 1]),
                    np.arctan2(chord[:, 1], chord[:, 0]),
                    np.full(n_e, membrane.axial_stiffness),
                    np.full(n_e, membrane.bending_stiffness))
    sets = (beams,) if bonds is None else (beams, bonds)
    fixed = np.concatenate([bodies[0].dofs, bodies[-1].dofs])
    free = np.setdiff1d(np.arange(n_dof), fixed)
    model = Model(
        design=design, n_dof=n_dof, q_ref=q_ref, is_rotation=np.array(numbering.rotation),
        elements=sets, node_points=tuple(points), bodies=tuple(bodies),
        free_dofs=free, driven_dof=int(bodies[-1].dofs[0]),
        midpoint=_midpoint(design, bodies, points),
        layouts=LayoutCache(free, n_dof, [s.dofs for s in sets]),
        element_s=np.array([[a.s, b.s] for a, b in elements]), contact=None,
    )
    if len(model.rigid_bodies) >= 2:
        model = dataclasses.replace(model, contact=ContactElements.from_model(model))
    return model


def _ref_positions(s: np.ndarray, design: Design) -> np.ndarray:
    """Reference (x, y) (n, 2) of the centre-line points at arc lengths ``s``."""
    length = design.membrane.length
    x, y, _ = arc_points(s, length, design.imperfection.curvature_star / length)
    return np.stack([x, y], axis=1)


def _ref_position(point: MembranePoint, design: Design) -> np.ndarray:
    length = design.membrane.length
    x, y, _ = arc_points(np.array([point.s]), length, design.imperfection.curvature_star / length)
    return np.array([x[0], y[0]])


def _midpoint(design, bodies, points) -> MembranePoint:
    """The material point at ``s = L_m / 2``: a node, or a point of a rigid body."""
    half = 0.5 * design.membrane.length
    for p in points:
        if abs(p.s - half) < 1e-9 * design.membrane.length:
            return p
    body = next(b for b in bodies if b.s_range[0] <= half <= b.s_range[1])
    offset = _ref_position(MembranePoint(body.dofs, np.zeros(2), half), design)
    return MembranePoint(body.dofs, offset - body.reference_point, half)
