"""Unit tests of the compiled contact kernel against the numpy reference and finite differences.

Expected values come from the reference implementation (``tests/contact_reference.py``
over :mod:`scaledskin.model.contact`), from finite differences of the kernel's own energy
and gradient, or from the geometry of the configuration; never from the kernel's output.
"""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import scaledskin
from contact_reference import _candidates, model_energy, model_terms
from scaledskin.model import contact_broad
from scaledskin.model import contact_kernel as ck
from scaledskin.model.assembly import build_model
from scaledskin.model.contact import bounding_boxes_overlap, polygons_at

pytestmark = pytest.mark.unit

RTOL = 1e-10


def design(face="top", count=6, **membrane):
    """The paper's six-scale experiment (conftest ``paper_experiment``), any face or count."""
    strip = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5, **membrane}
    return scaledskin.design_from_dict({
        "membrane": strip,
        "scales": [{"face": face, "count": count, "thickness": 2.5, "gap": 0.5,
                    "contact_modulus": 3000.0}],
    })


def moved(model, **moves):
    """``q_ref`` with body ``k`` (``b<k>=(dX, dY, dTheta)``) displaced."""
    q = model.q_ref.copy()
    for name, step in moves.items():
        q[model.rigid_bodies[int(name[1:])].dofs] += step
    return q


def reference(model, q):
    """Assembled energy, gradient, Hessian and contacts of the numpy reference."""
    gradient, hessian = np.zeros(model.n_dof), np.zeros((model.n_dof, model.n_dof))
    energy, contacts = model_terms(model, q, gradient, hessian)
    return energy, gradient, hessian, contacts


def assembled(contact_set, q, pairs=None):
    """The kernel's energy, with per-pair terms scattered onto the global DOFs."""
    energy, dofs, grad, hess, records = contact_set.energy_gradient_hessian(q, pairs)
    n = len(q)
    gradient, hessian = np.zeros(n), np.zeros((n, n))
    np.add.at(gradient, dofs, grad)
    np.add.at(hessian, (dofs[:, :, None], dofs[:, None, :]), hess)
    return energy, gradient, hessian, records


def assert_matches_reference(model, q):
    """Kernel == reference: pairs, energies, gradient, Hessian and every record field."""
    cs = ck.ContactSet.from_model(model)
    pairs = cs.pairs(q)
    assert pairs.tolist() == [list(p) for p in _candidates(model, q)[1]]
    u_ref, g_ref, h_ref, contacts = reference(model, q)
    u, g, h, records = assembled(cs, q, pairs)
    assert u == pytest.approx(u_ref, rel=RTOL, abs=0.0)
    assert cs.energy(q, pairs) == pytest.approx(model_energy(model, q), rel=RTOL, abs=0.0)
    scale_g, scale_h = max(np.abs(g_ref).max(), 1e-300), max(np.abs(h_ref).max(), 1e-300)
    np.testing.assert_allclose(g, g_ref, rtol=RTOL, atol=RTOL * scale_g)
    np.testing.assert_allclose(h, h_ref, rtol=RTOL, atol=RTOL * scale_h)
    mine = records.body_contacts()
    assert len(mine) == len(contacts)
    for got, want in zip(mine, contacts, strict=True):
        assert got.bodies == want.bodies
        r, s = got.record, want.record
        assert (r.into, r.vertex, r.edge, r.kind, r.poly_a, r.poly_b) == (
            s.into, s.vertex, s.edge, s.kind, s.poly_a, s.poly_b)
        assert r.delta == pytest.approx(s.delta, rel=RTOL)
        assert r.force == pytest.approx(s.force, rel=RTOL)
        assert r.couple == pytest.approx(s.couple, rel=RTOL, abs=RTOL * abs(s.force))
        np.testing.assert_allclose(r.point, s.point, rtol=RTOL, atol=RTOL * 50.0)
        np.testing.assert_allclose(r.normal, s.normal, rtol=RTOL, atol=RTOL)
    # candidate pairs without penetration carry no terms (reference: they add nothing)
    quiet = np.setdiff1d(np.arange(len(pairs)), records.pair)
    assert not np.any(energy_rows(cs, q, pairs)[quiet])
    return cs, pairs, contacts


def energy_rows(cs, q, pairs):
    _, _, grad, hess, _ = cs.energy_gradient_hessian(q, pairs)
    return np.concatenate([grad, hess.reshape(len(pairs), 36)], axis=1)


@pytest.fixture(scope="module")
def top():
    return build_model(design("top"))


@pytest.fixture(scope="module")
def both():
    return build_model(design("both"))


# --------------------------------------------------------------------------- (a) reference


def test_paper_fixture_is_the_design_used_here(paper_experiment, top):
    """The module's models are the conftest's paper design (so the fixture is what's tested)."""
    ref = build_model(paper_experiment)
    for a, b in zip(ref.rigid_bodies, top.rigid_bodies, strict=True):
        np.testing.assert_array_equal(a.dofs, b.dofs)
        np.testing.assert_array_equal(a.polygons[0], b.polygons[0])


@pytest.mark.parametrize("angle", [0.09, 0.12])  # quadratic zone, power law (delta_r 0.0775)
def test_closing_scales_corner_on_corner_flat_contacts(top, angle):
    """Neighbours 1-2 and 3-4 rotated toward each other: their top corners meet."""
    q = moved(top, b1=(0, 0, -angle), b2=(0, 0, angle), b3=(0, 0, -angle), b4=(0, 0, angle))
    _, _, contacts = assert_matches_reference(top, q)
    # geometry: each top corner enters the other scale: two flat contacts of two vertices
    assert [c.bodies for c in contacts] == [(1, 2)] * 2 + [(3, 4)] * 2
    assert {c.record.kind for c in contacts} == {"flat"}
    delta = np.array([c.record.delta for c in contacts])
    assert np.all(delta > 0.0) and ((delta > 0.0775).all() == (angle > 0.1))


def test_non_neighbour_overlap_body_two_on_body_zero(top):
    q = moved(top, b2=tuple(top.q_ref[top.rigid_bodies[0].dofs]
                            - top.q_ref[top.rigid_bodies[2].dofs] + [3.0, 0.3, 0.0]))
    _, pairs, contacts = assert_matches_reference(top, q)
    assert [0, 2] in pairs.tolist()
    assert {c.bodies for c in contacts} >= {(0, 2)}
    assert {c.record.into for c in contacts if c.bodies == (0, 2)} == {"ab", "ba"}


@pytest.mark.parametrize("move", [(-0.6, 0.0, -0.05), (-0.55, 0.2, -0.02), (-0.6, 0.0, 0.05)])
def test_side_contacts_sharp_and_flat(top, move):
    """Body 1 pushed into body 0 with a tilt: one corner (sharp) or both sides (flat)."""
    _, _, contacts = assert_matches_reference(top, moved(top, b1=move))
    assert contacts and {c.bodies for c in contacts} == {(0, 1)}


@pytest.mark.parametrize("moves, polygons", [
    # the shift presses both the bottom (polygon 0) and the top (1) scales of 2-3 together
    ({"b3": (-0.7, 0.1, 0.02)}, {(0, 0), (1, 1)}),
    # turning 1 and 2 toward each other closes their top scales only
    ({"b1": (0, 0, -0.1), "b2": (0, 0, 0.1)}, {(1, 1)}),
    # turned the other way their bottoms close, and 4 shifted into 3 presses both faces
    ({"b1": (0, 0, 0.1), "b2": (0, 0, -0.1), "b4": (-0.6, 0.0, 0.03)}, {(0, 0), (1, 1)}),
])
def test_two_faced_design(both, moves, polygons):
    assert len(both.rigid_bodies[0].polygons) == 2
    _, _, contacts = assert_matches_reference(both, moved(both, **moves))
    assert {(c.record.poly_a, c.record.poly_b) for c in contacts} == polygons


@pytest.mark.parametrize("face", ["top", "both"])
@pytest.mark.parametrize("seed", range(6))
def test_random_perturbations_with_mixed_moduli(face, seed, top, both):
    """Random body motions; each body gets its own contact modulus (harmonic mean) and each
    scale its own length (the penetrated scale's length enters the law)."""
    model = top if face == "top" else both
    bodies = tuple(b if b.is_clamp else dataclasses.replace(
        b, contact_moduli=tuple(1000.0 * (1 + k) for _ in b.contact_moduli),
        scale_lengths=tuple(7.75 * (1.0 + 0.1 * k + 0.05 * i)
                            for i in range(len(b.scale_lengths))))
        for k, b in enumerate(model.bodies))
    model = dataclasses.replace(model, bodies=bodies)
    rng = np.random.default_rng(seed)
    q = model.q_ref.copy()
    for body in model.rigid_bodies:
        q[body.dofs] += rng.normal(0.0, [0.5, 0.5, 0.1])
    assert_matches_reference(model, q)


def test_random_perturbations_do_make_contacts(top):
    """The random cases above are not vacuous: most seeds penetrate (checked on the
    reference)."""
    touched = 0
    for seed in range(6):
        rng = np.random.default_rng(seed)
        q = top.q_ref.copy()
        for body in top.rigid_bodies:
            q[body.dofs] += rng.normal(0.0, [0.5, 0.5, 0.1])
        touched += bool(reference(top, q)[3])
    assert touched >= 3


def test_deep_overlap_small_scale_inside_a_large_one(top):
    """Body 1's scale shrunk to half size about its centre and laid on body 0's: all four
    of its vertices are strictly inside (geometry), a "deep" contact."""
    b0, b1 = top.rigid_bodies[0], top.rigid_bodies[1]
    poly = b1.polygons[0]
    small = poly.mean(axis=0) + 0.5 * (poly - poly.mean(axis=0))
    bodies = tuple(dataclasses.replace(b, polygons=(small,), scale_lengths=(3.875,))
                   if b is b1 else b for b in top.bodies)
    model = dataclasses.replace(top, bodies=bodies)
    q = moved(model, b1=tuple(top.q_ref[b0.dofs] - top.q_ref[b1.dofs] + [0.3, 0.0, 0.1]))
    _, _, contacts = assert_matches_reference(model, q)
    assert [(c.record.into, c.record.vertex, c.record.kind) for c in contacts] == [
        ("ba", v, "deep") for v in range(4)]


def test_no_contact_and_empty_pairs(top):
    cs = ck.ContactSet.from_model(top)
    q = top.q_ref  # gaps of 0.5 mm between scales: nothing touches (geometry)
    assert cs.pairs(q).shape == (0, 2)
    energy, dofs, grad, hess, records = cs.energy_gradient_hessian(q)
    assert energy == 0.0 and cs.energy(q) == 0.0 and records.n_records == 0
    assert dofs.shape == (0, 6) and grad.shape == (0, 6) and hess.shape == (0, 6, 6)
    assert records.ints.shape == (0, 9) and records.floats.shape == (0, len(ck.FLOAT_COLUMNS))


def test_non_positive_regularization_is_refused(top):
    """As the reference's ``_law``: the unregularised power law has no finite stiffness."""
    cs = ck.ContactSet.from_model(top)
    q = moved(top, b1=(0, 0, -0.1), b2=(0, 0, 0.1))
    with pytest.raises(ValueError, match="regularization"):
        dataclasses.replace(cs, regularization=0.0).energy(q)


def test_body_boxes_bound_the_current_polygons(top):
    cs = ck.ContactSet.from_model(top)
    q = top.q_ref + np.random.default_rng(1).normal(0.0, 0.1, top.n_dof)
    for box, body in zip(cs.boxes(q), top.contact_bodies, strict=True):  # jaws included
        verts = np.concatenate(polygons_at(q[body.dofs], body.polygons))  # reference map
        np.testing.assert_allclose(box, [*verts.min(axis=0), *verts.max(axis=0)], rtol=1e-15)


def test_packed_layout(both):
    body_dofs, poly_ref, poly_nv, poly_body, poly_length, first, modulus = ck.pack_bodies(
        both.rigid_bodies)
    assert poly_ref.shape == (12, 4, 2) and first.tolist() == list(range(0, 13, 2))
    assert poly_nv.tolist() == [4] * 12  # rectangles
    assert poly_body.tolist() == [k // 2 for k in range(12)]
    np.testing.assert_array_equal(poly_ref[3], both.rigid_bodies[1].polygons[1])
    np.testing.assert_array_equal(body_dofs, [b.dofs for b in both.rigid_bodies])
    np.testing.assert_allclose(poly_length, 7.75)  # (50 - 7 * 0.5) / 6, the design's layout
    np.testing.assert_allclose(modulus, 3000.0)


# --------------------------------------------------------------------------- (b) derivatives


FD_CASES = {
    "closing, quadratic zone": {"b1": (0, 0, -0.09), "b2": (0, 0, 0.09)},
    "closing, power law": {"b3": (0, 0, -0.12), "b4": (0, 0, 0.12)},
    "sharp corner into a side": {"b1": (-0.6, 0.0, -0.05)},
    "flat sides": {"b1": (-0.6, 0.0, 0.05)},
}


@pytest.mark.parametrize("case", FD_CASES)
def test_gradient_and_hessian_match_finite_differences(top, case):
    """Central differences of the kernel's energy and gradient at fixed candidate pairs.

    Steps of 1e-6 (mm, rad) stay far from topology switches: every penetration here is
    > 1e-2 mm and every distance to a competing edge is > 1e-2 mm.
    """
    cs = ck.ContactSet.from_model(top)
    q = moved(top, **FD_CASES[case])
    pairs = cs.pairs(q)
    _, g, h, records = assembled(cs, q, pairs)
    assert records.n_records and records.delta.min() > 1e-2
    dofs = np.unique(cs.body_dofs[np.unique(records.bodies)])
    step = 1e-6
    fd_g, fd_h = [], []
    for i in dofs:
        e = np.zeros_like(q)
        e[i] = step
        fd_g.append((cs.energy(q + e, pairs) - cs.energy(q - e, pairs)) / (2 * step))
        fd_h.append((assembled(cs, q + e, pairs)[1] - assembled(cs, q - e, pairs)[1])[dofs]
                    / (2 * step))
    np.testing.assert_allclose(g[dofs], fd_g, rtol=1e-6, atol=1e-7 * np.abs(g).max())
    np.testing.assert_allclose(h[np.ix_(dofs, dofs)], np.array(fd_h), rtol=1e-5,
                               atol=1e-6 * np.abs(h).max())
    np.testing.assert_allclose(h, h.T, rtol=0, atol=1e-12 * np.abs(h).max())


# --------------------------------------------------------------------------- (c) broad phase


def brute_force_pairs(boxes):
    """The reference broad phase: all pairs, O(n^2), in ``np.nonzero(np.triu)`` order."""
    if len(boxes) == 0:
        return []
    overlap = bounding_boxes_overlap(boxes[:, None], boxes[None, :])
    return [list(p) for p in zip(*np.nonzero(np.triu(overlap, k=1)), strict=True)]


@st.composite
def box_arrays(draw, coordinates):
    n = draw(st.integers(0, 25))
    lo = np.array(draw(st.lists(st.tuples(coordinates, coordinates), min_size=n, max_size=n)),
                  dtype=float).reshape(n, 2)
    size = np.array(draw(st.lists(st.tuples(coordinates, coordinates), min_size=n,
                                  max_size=n)), dtype=float).reshape(n, 2)
    return np.ascontiguousarray(np.concatenate((lo, lo + np.abs(size)), axis=1))


@settings(deadline=None, max_examples=150)
@given(box_arrays(st.integers(-6, 6)))  # small integers: many exactly touching boxes
def test_sweep_equals_brute_force_on_touching_integer_boxes(boxes):
    assert ck.candidate_pairs(boxes).tolist() == brute_force_pairs(boxes)


@settings(deadline=None, max_examples=150)
@given(box_arrays(st.floats(-100.0, 100.0, allow_nan=False, allow_subnormal=False)))
def test_sweep_equals_brute_force_on_float_boxes(boxes):
    assert ck.candidate_pairs(boxes).tolist() == brute_force_pairs(boxes)


def test_sweep_handles_many_pairs_per_body():
    """All boxes overlapping (n (n - 1) / 2 pairs, more than the initial buffer)."""
    boxes = np.tile([0.0, 0.0, 1.0, 1.0], (40, 1))
    pairs = ck.candidate_pairs(boxes)
    assert len(pairs) == 40 * 39 // 2 and pairs.tolist() == brute_force_pairs(boxes)


def test_sweep_skips_nan_and_empty_boxes():
    """A nan coordinate fails every comparison of the reference test, and an empty body's
    box ``[inf, inf, -inf, -inf]`` lies nowhere: neither overlaps, the others are found."""
    boxes = np.array([[0.0, 0.0, 2.0, 2.0], [np.nan, 0.0, 1.0, 1.0], [np.inf, np.inf, -np.inf,
                      -np.inf], [1.0, 1.0, 3.0, np.nan], [1.0, 1.0, 3.0, 3.0]])
    assert ck.candidate_pairs(boxes).tolist() == brute_force_pairs(boxes) == [[0, 4]]


def test_broad_phase_of_a_200_body_strip_is_linear():
    """200 scales of the paper's size with their centres brought 10 % closer: centre
    spacing 0.9 * 8.25 = 7.425 mm is below the 7.75 mm scale length (neighbours' boxes
    overlap) and 2 * 7.425 above it (next-but-one boxes do not). The sweep finds the
    brute-force pairs, O(n) of them, with O(n) box tests."""
    model = build_model(design("top", count=200, length=200 * 8.25 + 0.5))
    n = len(model.rigid_bodies)
    q = model.q_ref.copy()
    for body in model.rigid_bodies:
        q[body.dofs[0]] *= 0.9
    cs = ck.ContactSet.from_model(model)
    boxes = cs.boxes(q)
    pairs = cs.pairs(q)
    assert pairs.tolist() == brute_force_pairs(boxes)
    assert pairs.tolist() == [[k, k + 1] for k in range(n - 1)]  # geometry: neighbours only
    count, tests = contact_broad._sweep(boxes, np.empty((0, 2), dtype=np.int64))
    assert count == n - 1 and tests <= 2 * n
    shuffled = np.random.default_rng(0).permutation(n)  # the sweep sorts: order is irrelevant
    assert ck.candidate_pairs(np.ascontiguousarray(boxes[shuffled])).tolist() == (
        brute_force_pairs(boxes[shuffled]))


def test_a_crossing_bar_through_a_scale_matches_the_reference(top):
    """Body 1's scale replaced by a bar 1 wide and 8 tall standing through the middle of
    body 0's scale (7.75 x 2.5), slightly turned: edges cross edges, no vertex of either is
    inside the other, and both codes push them apart with one "crossing" record."""
    b0, b1 = top.rigid_bodies[0], top.rigid_bodies[1]
    centre = top.q_ref[b0.dofs[:2]] + b0.polygons[0].mean(axis=0)  # body 0's scale centre
    bar = np.array([[-0.5, -4.0], [0.5, -4.0], [0.5, 4.0], [-0.5, 4.0]])  # CCW
    bar = bar + (centre - top.q_ref[b1.dofs[:2]])
    bodies = tuple(dataclasses.replace(b, polygons=(bar,), scale_lengths=(8.0,))
                   if b is b1 else b for b in top.bodies)
    model = dataclasses.replace(top, bodies=bodies)
    q = moved(model, b1=(0.2, 0.1, 0.05))
    _, _, contacts = assert_matches_reference(model, q)
    assert [c.record.kind for c in contacts] == ["crossing"]
    assert contacts[0].record.delta > 0.0


@pytest.mark.parametrize("degrees", [54.0, 55.5, 57.0])
def test_a_turned_corner_across_the_edge_switch_matches_the_reference(top, degrees):
    """Body 1's scale turned by 54 to 57 degrees about its corner, which sits inside body
    0's scale 0.03 from its side and 0.05 from its top: the side stops facing the corner
    at 55.2 degrees and the top takes over through the facing weight's blend (W > 1 and a
    couple at 55.5)."""
    b0, b1 = top.rigid_bodies[0], top.rigid_bodies[1]
    world = top.q_ref[b0.dofs[:2]] + b0.polygons[0]  # body 0's scale, unturned
    corner_at = np.array([world[:, 0].max() - 0.03, world[:, 1].max() - 0.05])
    phi = np.radians(degrees)
    turn = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    plate = np.array([[0.0, 0.0], [7.75, 0.0], [7.75, 2.5], [0.0, 2.5]]) @ turn.T
    plate = plate + (corner_at - top.q_ref[b1.dofs[:2]])
    bodies = tuple(dataclasses.replace(b, polygons=(plate,), scale_lengths=(7.75,))
                   if b is b1 else b for b in top.bodies)
    model = dataclasses.replace(top, bodies=bodies)
    _, _, contacts = assert_matches_reference(model, model.q_ref.copy())
    corner = [c.record for c in contacts if c.bodies == (0, 1) and c.record.into == "ba"
              and c.record.vertex == 0]
    assert len(corner) == 1 and (corner[0].couple != 0.0) == (degrees == 55.5)


# --------------------------------------------------------------------------- (f) any convex polygon


def convex_polygon(rng, centre, size, count):
    """A random convex polygon of at most ``count`` vertices around ``centre``: the convex
    hull (scipy) of random points in a ``size`` box, counter-clockwise (the hull's order in
    2D), so vertex counts of 3 to ``count`` all occur."""
    from scipy.spatial import ConvexHull

    points = centre + rng.uniform(-0.5, 0.5, (count, 2)) * size
    return points[ConvexHull(points).vertices]


def with_polygons(model, seed, counts=(3, 8)):
    """``model`` with each rigid body's scales replaced by random convex polygons of 3 to 7
    vertices, 1.4 times as long as the scale they replace (so neighbours overlap), the jaws
    dropped (they stay rectangles); same lengths and moduli."""
    rng = np.random.default_rng(seed)
    bodies = []
    for body in model.bodies:
        if body.is_clamp:
            bodies.append(body)
            continue
        polys = tuple(convex_polygon(rng, p.mean(axis=0), np.ptp(p, axis=0) * [1.4, 1.0],
                                     int(rng.integers(*counts))) for p in body.polygons)
        bodies.append(dataclasses.replace(body, polygons=polys))
    return dataclasses.replace(model, bodies=tuple(bodies), jaws=())


@pytest.mark.parametrize("seed", range(12))
def test_random_convex_polygons_match_the_reference(top, seed):
    """Triangles to heptagons on the paper's bodies, pushed together at random: the kernel
    equals the numpy reference (which is written for any convex polygon) in every term."""
    model = with_polygons(top, seed)
    rng = np.random.default_rng(100 + seed)
    cs = ck.ContactSet.from_model(model)
    for _ in range(40):  # the first draw (seeded) in which some polygons overlap
        q = model.q_ref + rng.normal(0.0, [1.5, 0.5, 0.15] * (model.n_dof // 3), model.n_dof)
        if cs.energy(q) > 0.0:
            break
    cs, pairs, contacts = assert_matches_reference(model, q)
    assert contacts  # the test exercises contact, not empty sums
    nv = cs.poly_nv
    assert nv.min() >= 3 and nv.max() <= 7 and len(set(nv.tolist())) > 1


def test_mixed_polygon_counts_derivatives_match_finite_differences(top):
    """The kernel's gradient and Hessian with polygons of different vertex counts (the
    padding of the packed array never read): central differences at fixed pairs."""
    model = with_polygons(top, 3)
    cs = ck.ContactSet.from_model(model)
    rng = np.random.default_rng(7)
    for _ in range(50):  # a state whose penetrations are all clear of a topology switch
        q = model.q_ref + rng.normal(0.0, [0.5, 0.2, 0.05] * (model.n_dof // 3), model.n_dof)
        _, g, h, records = assembled(cs, q, cs.pairs(q))
        if records.n_records and records.delta.min() > 1e-2:
            break
    else:
        pytest.fail("no state with clear penetrations")
    pairs = cs.pairs(q)
    dofs = np.unique(cs.body_dofs[np.unique(records.bodies)])
    step = 1e-7
    fd_g = [(cs.energy(q + step * e, pairs) - cs.energy(q - step * e, pairs)) / (2 * step)
            for e in np.eye(len(q))[dofs]]
    fd_h = [(assembled(cs, q + step * e, pairs)[1] - assembled(cs, q - step * e, pairs)[1])[dofs]
            / (2 * step) for e in np.eye(len(q))[dofs]]
    np.testing.assert_allclose(g[dofs], fd_g, rtol=1e-5, atol=1e-6 * np.abs(g).max())
    np.testing.assert_allclose(h[np.ix_(dofs, dofs)], np.array(fd_h), rtol=1e-4,
                               atol=1e-5 * np.abs(h).max())


def test_a_polygon_of_two_vertices_is_refused(top):
    flat = dataclasses.replace(top.rigid_bodies[0], polygons=(np.zeros((2, 2)),))
    with pytest.raises(ValueError, match="n >= 3"):
        ck.pack_bodies((flat,))


def test_a_jaw_touches_only_its_own_sides_scales_and_never_another_jaw():
    """A jaw stands for its clamp's face against the end scales: the broad phase drops a
    pair of two jaws (the bodies from ``first_jaw`` on) and a jaw with a body on the other
    side of mid-length, and keeps every other pair whatever the boxes say (a strip bent
    near a full turn brings its ends round to each other: an imbricated chain of 17 scales
    'locked' on its jaws at kappa L_m = 4.4, and its first scale met the right clamp's jaw
    at 5.5)."""
    from scaledskin.model.contact_broad import without_jaw_pairs

    # bodies 0, 1 left, 2 at mid-length, 3 right; jaws 4 (left) and 5 (right)
    side = np.array([-1, -1, 0, 1, -1, 1], dtype=np.int64)
    pairs = np.array([[0, 1], [0, 4], [0, 5], [1, 3], [2, 4], [2, 5], [3, 4], [3, 5],
                      [4, 5]], dtype=np.int64)
    kept = without_jaw_pairs(pairs, 4, side)
    np.testing.assert_array_equal(kept, [[0, 1], [0, 4], [1, 3], [2, 4], [2, 5], [3, 5]])
    np.testing.assert_array_equal(without_jaw_pairs(pairs, 2**62, side), pairs)


def test_contact_set_knows_where_the_jaws_begin(paper_experiment):
    model = build_model(paper_experiment)
    packed = ck.ContactSet.from_model(model)
    assert len(model.jaws) > 0
    assert packed.first_jaw == len(model.rigid_bodies) == packed.n_bodies - len(model.jaws)
    # six scales: three each side of mid-length; the jaws on their clamps' sides
    np.testing.assert_array_equal(packed.body_side[:6], [-1, -1, -1, 1, 1, 1])
    assert sorted(packed.body_side[6:].tolist()) == [-1, 1]
