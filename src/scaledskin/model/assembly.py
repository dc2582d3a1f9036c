"""From a :class:`~scaledskin.design.Design` to a discrete model: DOFs, elements, bodies.

Unknowns (SPEC section 2): the interior nodes of the free membrane segments, 3 DOF each
``(x, y, theta)``, and one body per bonded region, 3 DOF each ``(X, Y, Theta)``: the current
position of its reference point and its rotation increment. The two clamps are bodies too,
with all DOFs prescribed. A segment's end node is tied to its body by the rigid-body map
``node = (X, Y) + R(Theta) o0``, ``theta = Theta``; for a clamp ``o0 = 0``. DOFs are
numbered along the membrane, so the beam part of the tangent is banded.

Clamp jaws: on each face that carries scales, each clamp has a jaw, a rigid rectangle that
rides on the clamp's (prescribed) DOFs and takes part in contact as a scale does
(:func:`clamp_jaws`), so that an end scale turning into its clamp bears on it.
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
from .contact import clip_polygon, polygon_area
from .contact_element import ContactElements
from .geometry import arc_points, rotation
from .layout import MIN_FREE_FRACTION, ScalePlacement, layout
from .rigid import place, place_points
from .tangent import LayoutCache

__all__ = ["Body", "MembranePoint", "Model", "build_model", "clamp_jaws", "mesh_size"]


@dataclass(frozen=True)
class Body:
    """A rigid body (bonded region with its scales), a clamp, or a clamp's jaw.

    ``polygons`` are the scales' reference vertices relative to ``reference_point``, each
    (4, 2) and counter-clockwise; ``scale_lengths`` their lengths ``L`` (length units). A
    clamp has no polygons; a jaw (:func:`clamp_jaws`) is a clamp body with one polygon, on
    the clamp's DOFs.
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
    frictions: tuple[float, ...] = ()  # Coulomb's coefficient of each polygon (none: 0)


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
    fewer than two); ``layouts`` the band layouts of the tangent (:mod:`.tangent`);
    ``jaws`` the clamp jaws (:func:`clamp_jaws`, none for a bare strip).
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
    jaws: tuple[Body, ...] = ()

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
    def contact_bodies(self) -> tuple[Body, ...]:
        """The bodies that touch: :attr:`rigid_bodies`, then the clamp :attr:`jaws` (so a
        rigid body's index is the same in both). Contact records index this tuple."""
        return self.rigid_bodies + self.jaws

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
    """The scale's reference vertices relative to its body's reference point (the membrane
    point at ``s_mid``, tangent at ``angle``): its section on the surface (``y = +-t_m /
    2``) of the body's chord, counter-clockwise."""
    half_t = 0.5 * design.membrane.thickness
    side = 1.0 if scale.face == "top" else -1.0
    local = np.array([(x - s_mid, h + side * half_t) for x, h in scale.surface_outline()])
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
                tuple(s.contact_length for s in scales), tuple(s.contact_modulus for s in scales),
                is_clamp, edges, faces=tuple(sorted({s.face for s in scales})),
                frictions=tuple(s.friction for s in scales))


def clamp_jaws(design: Design, left: Body, right: Body,
               bodies: tuple[Body, ...]) -> tuple[Body, ...]:
    """The clamps' jaws: on each face that carries scales, one rigid rectangle per clamp.

    A jaw rides on its clamp's DOFs (prescribed: the left clamp fixed, the right one driven)
    and lies beyond the membrane's end, in the clamp's frame (the reference tangent there,
    x outward from the membrane's end): across the membrane from its face (y = +-t_m / 2)
    by ``t + d``, ``t`` the tallest scale on that face and ``d`` the end gap (the free
    membrane between the clamp and that face's end scale, the one nearest the clamp), and
    outward by the end scale's length ``L``.

    Why these sizes: the end scale's outer corner is ``t`` above its bonded edge, which the
    free membrane of length ``d`` lifts by at most ``d`` (unless it stretches), so the
    corner of an end scale turning into its clamp meets the jaw's side, never rides over
    its top (a jaw only ``t`` tall is passed over by a lifted end scale). The jaw takes
    the end scale's length and contact modulus, so the contact law (in which the
    penetrated body's ``L`` sets the force scale and the regularisation) meets the jaw as
    it would a neighbouring scale of the end scale's size. At rest the end scale lies its
    gap from the jaw: its inner face is the membrane's end, or, where a slanted end scale
    leans toward its clamp past that end, the end gap beyond the scale's farthest point;
    where a strongly curved reference strip already leans a scale past the clamp, the jaw
    starts beyond it (:func:`_clear_face`).

    Parameters
    ----------
    design : Design
    left, right : Body, the two clamps (no polygons)
    bodies : tuple of Body, the rigid bodies (their scales' reference polygons)

    Returns
    -------
    tuple of Body, ordered left clamp then right, bottom face then top; empty without
    scales. Each has one polygon and ``is_clamp`` True.
    """
    placed = layout(design)
    jaws = []
    for clamp, outward in ((left, -1.0), (right, 1.0)):
        for face in ("bottom", "top"):
            on_face = placed.on_face(face)
            if on_face:
                jaws.append(_jaw(design, clamp, outward, on_face, bodies))
    return tuple(jaws)


def _jaw(design: Design, clamp: Body, outward: float, on_face: list[ScalePlacement],
         bodies: tuple[Body, ...]) -> Body:
    """One jaw (:func:`clamp_jaws`) of ``clamp`` on the face of the scales ``on_face``;
    ``outward`` -1 at the left clamp, +1 at the right."""
    membrane = design.membrane
    end = (min(on_face, key=lambda s: s.x0) if outward < 0 else
           max(on_face, key=lambda s: s.x1))
    s_end = clamp.s_range[0]
    end_gap = end.x0 if outward < 0 else membrane.length - end.x1
    height = max(s.height for s in on_face) + end_gap
    angle = arc_points(np.array([s_end]), membrane.length,
                       design.imperfection.curvature_star / membrane.length)[2][0]
    half_t = 0.5 * membrane.thickness
    band = (half_t, half_t + height) if end.face == "top" else (-half_t - height, -half_t)
    frame = rotation(-angle)  # world offsets to the clamp's frame
    others = [(body.reference_point + poly - clamp.reference_point) @ frame.T
              for body in bodies for poly in body.polygons]
    # a slanted end scale leaning toward its clamp reaches past the membrane's end: the
    # jaw keeps the end gap from its farthest point (a rectangle's is its base: face 0)
    lean = max(outward * (x - s_end) for x, _ in end.surface_outline()) + end_gap
    start = outward * lean if lean > 1e-9 * membrane.length else 0.0
    extent = end.contact_length  # a rectangle's length, an imbricated scale's plate
    face = _clear_face(others, band, outward, extent,
                       MIN_FREE_FRACTION * membrane.length, start)
    x0 = face if outward > 0 else face - extent
    local = np.array([[x0, band[0]], [x0 + extent, band[0]],
                      [x0 + extent, band[1]], [x0, band[1]]])  # counter-clockwise
    return dataclasses.replace(clamp, polygons=(local @ rotation(angle).T,),
                               scale_lengths=(end.contact_length,),
                               contact_moduli=(end.contact_modulus,), faces=(end.face,),
                               frictions=(end.friction,))


def _clear_face(polygons: list[np.ndarray], band: tuple[float, float], outward: float,
                length: float, margin: float, start: float = 0.0) -> float:
    """Where a jaw's inner face sits, x in the clamp's frame (length): ``start`` (0, the
    membrane's end, unless a slanted end scale leans past it), unless a scale already
    reaches into the jaw's rectangle at rest (a reference strip curved enough to lean its
    end scale past the clamp); then just beyond every such scale.

    Parameters
    ----------
    polygons : list of (4, 2) arrays, the scales' reference vertices in the clamp's frame
    band : (y0, y1), the jaw's extent across the membrane, length
    outward : float, -1 (the jaw at x <= face) or +1 (at x >= face)
    length : float, the jaw's extent outward, length
    margin : float, the gap left to a scale the jaw is moved past, length
    start : float, the face's place before any scale is cleared, length
    """
    face = start
    for _ in range(len(polygons) + 1):  # each pass moves the jaw past at least one scale
        lo, hi = sorted((face, face + outward * length))
        region = np.array([[lo, band[0]], [hi, band[0]], [hi, band[1]], [lo, band[1]]])
        reach = [np.max(outward * cut[:, 0]) for cut in
                 (clip_polygon(poly, region) for poly in polygons
                  if _boxes_meet(poly, lo, hi, band))
                 if polygon_area(cut) > 0.0]
        if not reach:
            return face
        face = outward * (max(reach) + margin)
    return face


def _boxes_meet(poly: np.ndarray, lo: float, hi: float, band: tuple[float, float]) -> bool:
    """Whether the box of ``poly`` (n, 2) meets the rectangle ``[lo, hi] x band``."""
    return bool(poly[:, 0].min() < hi and poly[:, 0].max() > lo
                and poly[:, 1].min() < band[1] and poly[:, 1].max() > band[0])


def mesh_size(design: Design) -> tuple[int, int, int]:
    """``(elements, bodies, dofs)`` of the model :func:`build_model` would build, counted
    by the same meshing (no arrays built): for a size estimate before building."""
    placed = layout(design)
    if design.bond is not None:
        cuts = placed.cuts
        nodes = np.unique(np.concatenate(
            [_segment_nodes(a, b, design) for a, b in zip(cuts[:-1], cuts[1:], strict=True)]))
        return len(nodes) - 1, len(placed.scales), 3 * (len(nodes) + len(placed.scales))
    counts = [len(_segment_nodes(a, b, design)) for a, b in placed.free]
    inner = sum(n - 2 for n in counts)
    return sum(n - 1 for n in counts), len(placed.regions), 3 * (inner + 2 + len(placed.regions))


def build_model(design: Design) -> Model:
    """Discretise a design: number the DOFs, mesh the free segments, set the bodies.

    With ``design.bond`` set, the membrane under the scales is meshed too and each scale is
    a rigid body of its own, tied to the membrane nodes beneath it by bond springs.
    """
    if design.bond is not None:
        return _build_bonded(design)
    membrane = design.membrane
    length, curvature = membrane.length, design.imperfection.curvature_star / membrane.length
    placed = layout(design)
    scales, regions = placed.scales, placed.regions
    numbering = _Numbering()
    bodies = [_make_body(numbering, design, 0.0, 0.0, (), True)]
    elements, points = [], []
    for k, (a, b) in enumerate(placed.free):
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
    placed = layout(design)
    scales, cuts = placed.scales, placed.cuts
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
    """One spring per membrane node under each scale, over its tributary length; a hinge's
    one spring, a pin with a rotational spring, at the node of its pivot (the foot's left
    end)."""
    bond, membrane = design.bond, design.membrane
    hinge = bond.kind == "hinge"
    s_all = np.array([p.s for p in points])
    rows, turning = [], []
    for i, scale in enumerate(scales):
        body = scale_bodies[i]
        if hinge:
            under = np.flatnonzero(np.abs(s_all - scale.x0) <= 1e-12 * membrane.length)[:1]
        else:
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
        if hinge:
            k_t = k_n = np.array([bond.pin_stiffness_for(membrane)])
            turning.append(bond.hinge_stiffness_for(membrane, scale.length))
        else:
            k_t, k_n = layer_stiffness(bond.modulus_for(membrane),
                                       bond.shear_modulus_for(membrane),
                                       bond.thickness_for(membrane), membrane.width,
                                       np.diff(edges))
        dofs = np.array([np.concatenate([points[j].dofs, body.dofs]) for j in under])
        rows.append((dofs, a0, b0, t0, np.broadcast_to(k_t, len(s)), np.broadcast_to(k_n, len(s))))
    dofs, a0, b0, t0, k_t, k_n = (np.concatenate(parts) for parts in zip(*rows, strict=True))
    return BondSet(dofs.astype(np.int64), a0, b0, t0, np.array(k_t), np.array(k_n),
                   k_r=np.array(turning) if hinge else None)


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
    rigid = tuple(b for b in bodies if not b.is_clamp)
    model = Model(
        design=design, n_dof=n_dof, q_ref=q_ref, is_rotation=np.array(numbering.rotation),
        elements=sets, node_points=tuple(points), bodies=tuple(bodies),
        free_dofs=free, driven_dof=int(bodies[-1].dofs[0]),
        midpoint=_midpoint(design, bodies, points),
        layouts=LayoutCache(free, n_dof, [s.dofs for s in sets]),
        element_s=np.array([[a.s, b.s] for a, b in elements]), contact=None,
        jaws=clamp_jaws(design, bodies[0], bodies[-1], rigid),
    )
    if len(model.contact_bodies) >= 2:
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
