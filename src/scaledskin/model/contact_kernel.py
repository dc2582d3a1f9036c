"""Compiled scale-to-scale contact over all body pairs: broad phase and narrow phase in numba.

Contract
--------
This module is the one implementation of the contact physics of :mod:`.contact` (its
docstring is the contract), on fixed-shape arrays and without Python objects in the loops,
summed over every candidate pair of bodies, for any convex polygons. The numpy reference
that checks it lives with the tests (``tests/contact_reference.py``): the same penetrating
vertices, penetrated edges, regularised law, energies, gradients, exact Hessians and
contact records, in the same order, equal up to round-off.

Packed data (built once per model, :func:`pack_bodies`; ``n_b`` bodies in
``model.contact_bodies`` order, the rigid bodies then the clamp jaws, bare clamps excluded,
and ``n_p`` polygons)

- ``body_dofs`` (n_b, 3) int64: global DOF indices of ``(X, Y, Theta)`` of each body;
- ``poly_ref`` (n_p, n_v, 2) float64: reference vertices of every scale (convex,
  counter-clockwise, relative to its body's reference point, length), ``n_v`` the most
  vertices of any polygon; the polygons of body ``b`` are the rows
  ``body_first_poly[b]:body_first_poly[b + 1]``, in the order of ``Body.polygons``;
- ``poly_nv`` (n_p,) int64: the number of vertices of each polygon (at least 3); the rows
  of ``poly_ref`` beyond it are padding, never read;
- ``poly_body`` (n_p,) int64: owning body; ``poly_length`` (n_p,) float64: scale length
  ``L`` (length), used when that polygon is the penetrated one;
- ``body_first_poly`` (n_b + 1,) int64: CSR start offsets of each body's polygons;
- ``body_modulus`` (n_b,) float64: mean of the body's scales' contact moduli (force /
  length**2); a pair uses the harmonic mean ``2 / (1/E_a + 1/E_b)``.

Law constants ``width`` (length), ``c1``, ``c2``, ``regularization`` (dimensionless) are those
of the contact law (:class:`scaledskin.design.Contact`); ``facing_tolerance`` is
:data:`FACING_TOLERANCE` (passed explicitly rather than frozen into the compiled code, so
that numba's on-disk cache, keyed on this file only, can never hold a stale value).

Current vertex: ``(X, Y) + R(Theta) v0``. Broad phase: one axis-aligned box per body over
all its current vertices (:func:`body_boxes`), pairs ``i < j`` whose boxes overlap, touching
included (:func:`candidate_pairs`, sort and sweep on ``x_min``: ``O(n log n + k)`` for ``k``
pairs overlapping in ``x``). Inside a candidate pair, polygon pairs whose own boxes overlap
go to the narrow phase (strictly-inside vertices, facing edges within
the tolerance, nearest among them with ties to the lowest edge index).

Per candidate pair ``k`` (bodies ``a = pairs[k, 0]``, ``b = pairs[k, 1]``) the gradient
and Hessian are on the six DOFs ``(X_a, Y_a, Th_a, X_b, Y_b, Th_b)``, zero when nothing
penetrates. Records, one per penetrating vertex, follow the reference order: pairs in the
given (lexicographic) order, polygon pairs ``(i, j)`` with ``i`` over a's polygons, a's
vertices into b first, then b's into a, ascending vertex index. They are returned as two
tables, ``ints`` (m, 9) with columns :data:`INT_COLUMNS` and ``floats`` (m, 9) with columns
:data:`FLOAT_COLUMNS`, wrapped by :class:`ContactTable`.

Units: any consistent set (the project uses mm, N, MPa); angles in rad. Energies are
force * length, gradients force (positions) and force * length (rotations).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, NamedTuple

import numba
import numpy as np

from .contact_broad import _boxes_overlap, body_boxes, candidate_pairs, without_jaw_pairs
from .rigid import place

if TYPE_CHECKING:
    from collections.abc import Sequence

    from .assembly import Body, Model
    from .contact import BodyContact

#: edges whose facing score is within this of the best one count as facing the vertex
#: (:func:`_penetrations`)
FACING_TOLERANCE = 0.25
#: how fast the distance to an edge that does not face the vertex is weighted up beyond
#: the facing band (:func:`_facing_weight`). Defined here, where the kernels are
#: compiled with it: numba's cache notices an edit of this file only
FACING_PENALTY = 100.0

__all__ = [
    "FLOAT_COLUMNS",
    "INT_COLUMNS",
    "ContactSet",
    "ContactTable",
    "body_boxes",
    "candidate_pairs",
    "contact_energy_only",
    "contact_terms_kernel",
    "pack_bodies",
]

INT_COLUMNS = ("pair", "body_a", "body_b", "poly_a", "poly_b", "into_b", "vertex", "edge",
               "count")
"""Columns of the integer record table: pair index ``k``, the two bodies (indices into
``model.contact_bodies``: a jaw, last there, is always ``body_b``), the polygons' indices
within their bodies, 1 where a vertex of a is
inside b, the penetrating vertex, the penetrated edge (vertices ``edge``, ``edge + 1``) and
the number of penetrating vertices of that polygon pair (1 sharp, 2 flat, >= 3 deep; 0 for
the one record of a crossing, :func:`_crossing`)."""
FLOAT_COLUMNS = ("delta", "force", "point_x", "point_y", "normal_x", "normal_y", "distance",
                 "facing_x", "facing_dx")
#: the width of the float table
N_FLOATS = len(FLOAT_COLUMNS)
"""Columns of the float record table: penetration (length), force magnitude (force),
current vertex (length), unit inward normal of the penetrated edge."""



# --------------------------------------------------------------------------- geometry
# (the broad phase, boxes and candidate pairs, is in :mod:`.contact_broad`)


@numba.njit(cache=True, error_model="numpy")
def _geometry(q, body_dofs, poly_ref, poly_nv, body_first_poly, pairs):
    """Current vertices, unit inward edge normals and boxes of the polygons of the bodies
    that appear in ``pairs`` (other rows, and the padding of each, are left unset)."""
    n_b, n_p = body_dofs.shape[0], poly_ref.shape[0]
    cur = np.empty((n_p, poly_ref.shape[1], 2))
    nrm = np.empty((n_p, poly_ref.shape[1], 2))
    box = np.empty((n_p, 4))
    used = np.zeros(n_b, dtype=np.bool_)
    for k in range(pairs.shape[0]):
        used[pairs[k, 0]] = True
        used[pairs[k, 1]] = True
    for b in range(n_b):
        if not used[b]:
            continue
        x, y, th = q[body_dofs[b, 0]], q[body_dofs[b, 1]], q[body_dofs[b, 2]]
        for p in range(body_first_poly[b], body_first_poly[b + 1]):
            n_v = poly_nv[p]
            for v in range(n_v):  # the rigid map of the vertex (:mod:`.rigid`)
                cur[p, v, 0], cur[p, v, 1], _, _ = place(x, y, th, poly_ref[p, v, 0],
                                                         poly_ref[p, v, 1])
            for e in range(n_v):
                nxt = (e + 1) % n_v
                t0 = cur[p, nxt, 0] - cur[p, e, 0]
                t1 = cur[p, nxt, 1] - cur[p, e, 1]
                h = np.hypot(t0, t1)
                nrm[p, e, 0] = -t1 / h
                nrm[p, e, 1] = t0 / h
            lo_x, lo_y, hi_x, hi_y = cur[p, 0, 0], cur[p, 0, 1], cur[p, 0, 0], cur[p, 0, 1]
            for v in range(1, n_v):
                lo_x, hi_x = min(lo_x, cur[p, v, 0]), max(hi_x, cur[p, v, 0])
                lo_y, hi_y = min(lo_y, cur[p, v, 1]), max(hi_y, cur[p, v, 1])
            box[p, 0], box[p, 1], box[p, 2], box[p, 3] = lo_x, lo_y, hi_x, hi_y
    return cur, nrm, box


@numba.njit(cache=True, error_model="numpy")
def _penetrations(cur, nrm, nv, pv, pe, into_b, tol, ints, floats, m):
    """The vertices of polygon ``pv`` strictly inside polygon ``pe``, each with its
    penetrated edge (the contract's detection, :mod:`.contact`; ``nv`` the polygons'
    vertex counts).

    Appends one row per penetrating vertex at ``m`` (columns into_b, vertex, edge of
    ``ints``; delta, point, normal of ``floats``) and returns the new row count.
    """
    n_i, n_j = nv[pv], nv[pe]
    dist = np.empty(n_j)
    facing = np.empty(n_j)
    turn = np.empty(n_j)
    for i in range(n_i):
        inside = True
        for j in range(n_j):
            dist[j] = ((cur[pv, i, 0] - cur[pe, j, 0]) * nrm[pe, j, 0]
                       + (cur[pv, i, 1] - cur[pe, j, 1]) * nrm[pe, j, 1])
            inside = inside and dist[j] > 0.0
        if not inside:
            continue
        prev = (i + n_i - 1) % n_i  # the two edges of pv meeting at vertex i: i and i - 1
        best, best_at = np.inf, -1
        for j in range(n_j):
            f_own = nrm[pv, i, 0] * nrm[pe, j, 0] + nrm[pv, i, 1] * nrm[pe, j, 1]
            f_prev = nrm[pv, prev, 0] * nrm[pe, j, 0] + nrm[pv, prev, 1] * nrm[pe, j, 1]
            o = prev if f_prev < f_own else i  # the own edge that faces edge j the most
            facing[j] = min(f_own, f_prev)
            # d facing / d theta of the vertex's body: (J u) . n, J the quarter turn
            turn[j] = -nrm[pv, o, 1] * nrm[pe, j, 0] + nrm[pv, o, 0] * nrm[pe, j, 1]
            if facing[j] < best:
                best, best_at = facing[j], j
        edge, nearest, raw, x_at, dx_at = -1, np.inf, 0.0, 0.0, 0.0
        for j in range(n_j):
            x = (facing[j] - best) / tol
            w, _, _ = _facing_weight(x)
            if dist[j] * w < nearest:  # argmin: first wins
                edge, nearest, raw = j, dist[j] * w, dist[j]
                x_at, dx_at = x, (turn[j] - turn[best_at]) / tol
        ints[m, 5], ints[m, 6], ints[m, 7] = into_b, i, edge
        floats[m, 0] = nearest
        floats[m, 2], floats[m, 3] = cur[pv, i, 0], cur[pv, i, 1]
        floats[m, 4], floats[m, 5] = nrm[pe, edge, 0], nrm[pe, edge, 1]
        floats[m, 6], floats[m, 7], floats[m, 8] = raw, x_at, dx_at
        m += 1
    return m


@numba.njit(cache=True, error_model="numpy")
def _facing_weight(x):
    """The weight ``W(x)`` on a vertex's distance to an edge, ``x`` the edge's facing
    score above the best one in units of :data:`FACING_TOLERANCE`: 1 within the facing band
    (``x <= 1``), ``1 + FACING_PENALTY (x - 1)^2`` beyond; with ``dW/dx`` and
    ``d2W/dx2``."""
    if x <= 1.0:
        return 1.0, 0.0, 0.0
    return (1.0 + FACING_PENALTY * (x - 1.0) ** 2, 2.0 * FACING_PENALTY * (x - 1.0),
            2.0 * FACING_PENALTY)


@numba.njit(cache=True, error_model="numpy")
def _crossing(cur, nrm, nv, pa, pb, ints, floats, m):
    """One record at ``m`` for polygons ``pa`` and ``pb`` that overlap with no vertex
    inside the other (the contract's crossing, :mod:`.contact`): over the edges of both, the
    one whose line the other polygon reaches least deep past, with that polygon's deepest
    vertex past it; ties to a's vertices into b, then the lowest index. Returns the new row
    count (``m`` when an edge line separates them)."""
    best, b_into, b_vertex, b_edge, b_poly, b_other = np.inf, 0, 0, 0, 0, 0
    for side in range(2):
        pv, pe = (pa, pb) if side == 0 else (pb, pa)
        smallest, edge, vertex = np.inf, -1, -1
        for j in range(nv[pe]):
            deepest, at = -np.inf, -1
            for i in range(nv[pv]):
                d = ((cur[pv, i, 0] - cur[pe, j, 0]) * nrm[pe, j, 0]
                     + (cur[pv, i, 1] - cur[pe, j, 1]) * nrm[pe, j, 1])
                if d > deepest:
                    deepest, at = d, i
            if not deepest > 0.0:
                return m  # this edge's line separates them
            if deepest < smallest:
                smallest, edge, vertex = deepest, j, at
        if smallest < best:
            best, b_into, b_vertex, b_edge, b_poly, b_other = (smallest, 1 - side, vertex,
                                                              edge, pv, pe)
    ints[m, 5], ints[m, 6], ints[m, 7] = b_into, b_vertex, b_edge
    floats[m, 0] = best
    floats[m, 2], floats[m, 3] = cur[b_poly, b_vertex, 0], cur[b_poly, b_vertex, 1]
    floats[m, 4], floats[m, 5] = nrm[b_other, b_edge, 0], nrm[b_other, b_edge, 1]
    floats[m, 6], floats[m, 7], floats[m, 8] = best, 0.0, 0.0
    return m + 1


@numba.njit(cache=True, error_model="numpy")
def _polygon_pair(cur, nrm, nv, pa, pb, tol, ints, floats, m):
    """The records of polygons ``pa``, ``pb`` at ``m`` (a's vertices into b, b's into a,
    or one crossing record); returns the new row count and whether it is a crossing."""
    m0 = m
    m = _penetrations(cur, nrm, nv, pa, pb, 1, tol, ints, floats, m)
    m = _penetrations(cur, nrm, nv, pb, pa, 0, tol, ints, floats, m)
    if m == m0:
        m = _crossing(cur, nrm, nv, pa, pb, ints, floats, m)
        return m, m > m0
    return m, False


@numba.njit(cache=True, error_model="numpy")
def _pair_hits(cur, nrm, nv, box, pairs, k, first, tol, ints, floats, m):
    """Broad and narrow phase over the polygon pairs of candidate pair ``k`` (polygon
    boxes, then :func:`_polygon_pair`); appends complete records at ``m``, returns the
    count."""
    a, b = pairs[k, 0], pairs[k, 1]
    for pa in range(first[a], first[a + 1]):
        for pb in range(first[b], first[b + 1]):
            if not _boxes_overlap(box, pa, pb):
                continue
            m0 = m
            m, crossing = _polygon_pair(cur, nrm, nv, pa, pb, tol, ints, floats, m)
            for r in range(m0, m):
                ints[r, 0], ints[r, 1], ints[r, 2] = k, a, b
                ints[r, 3], ints[r, 4] = pa - first[a], pb - first[b]
                ints[r, 8] = 0 if crossing else m - m0
    return m


@numba.njit(cache=True, error_model="numpy")
def _law(delta, length, width, modulus, c1, c2, regularization):
    """Energy, force and stiffness of the regularised law (the contract's law,
    :mod:`.contact`), scalar: ``delta`` the penetration and ``length`` the penetrated
    scale's ``L`` (length), ``width`` (length), ``modulus`` ``E_ct`` (force / length**2)."""
    scale = c1 * width * modulus * length
    d_r = regularization * length
    f_r = scale * regularization**c2
    if delta >= d_r:
        u_r = f_r * d_r * (4.0 - c2) / 6.0
        f = scale * (delta / length) ** c2
        u = u_r + scale * length / (c2 + 1.0) * (
            (delta / length) ** (c2 + 1.0) - regularization ** (c2 + 1.0))
        return u, f, c2 * f / delta
    s = min(max(delta, 0.0), d_r)
    a = f_r / d_r
    f = a * s * ((2.0 - c2) - (1.0 - c2) * s / d_r)
    k = a * ((2.0 - c2) - 2.0 * (1.0 - c2) * s / d_r) if delta > 0.0 else 0.0
    u = a * s * s * ((2.0 - c2) / 2.0 - (1.0 - c2) * s / (3.0 * d_r))
    return u, f, k


@numba.njit(cache=True, error_model="numpy")
def _check(q, body_dofs, poly_ref, poly_nv, body_first_poly, pairs, regularization):
    if not regularization > 0.0:
        raise ValueError("regularization must be > 0: the power law with C2 < 1 has an "
                         "infinite stiffness at first touch")
    if poly_ref.shape[2] != 2 or poly_nv.shape[0] != poly_ref.shape[0]:
        raise ValueError("poly_ref must be (n_p, n_v, 2) and poly_nv (n_p,)")
    for p in range(poly_nv.shape[0]):
        if not 3 <= poly_nv[p] <= poly_ref.shape[1]:
            raise ValueError("every polygon needs 3 to n_v vertices")
    if body_first_poly.shape[0] != body_dofs.shape[0] + 1 or pairs.shape[1] != 2:
        raise ValueError("body_first_poly must be (n_b + 1,) and pairs (n_c, 2)")
    n_b = body_dofs.shape[0]
    for k in range(pairs.shape[0]):
        if not 0 <= pairs[k, 0] < pairs[k, 1] < n_b:
            raise ValueError("pairs must hold body indices i < j")
    for b in range(n_b):
        for c in range(3):
            if not 0 <= body_dofs[b, c] < q.shape[0]:
                raise IndexError("body_dofs out of range of q")


@numba.njit(cache=True, error_model="numpy")
def _record_bound(pairs, first, n_v):
    """The most records the pairs can give: every vertex of both polygons of every
    polygon pair penetrating."""
    bound = 0
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        bound += 2 * n_v * (first[a + 1] - first[a]) * (first[b + 1] - first[b])
    return bound


# --------------------------------------------------------------------------- kernels


@numba.njit(cache=True, error_model="numpy")
def contact_energy_only(q, body_dofs, poly_ref, poly_nv, poly_length, body_first_poly,
                        body_modulus, pairs, width, c1, c2, regularization, facing_tolerance):
    """Total contact energy over the candidate pairs, without derivatives.

    Parameters
    ----------
    q : (n_dof,) float64, global DOFs (length, rad)
    body_dofs, poly_ref, poly_nv, poly_length, body_first_poly, body_modulus : packed
        bodies, see the module docstring
    pairs : (n_c, 2) int64, candidate pairs ``i < j`` (:func:`candidate_pairs`)
    width, c1, c2, regularization : float, law constants (:class:`scaledskin.design.Contact`)
    facing_tolerance : float, :data:`FACING_TOLERANCE`

    Returns
    -------
    float, force * length; the energy of :func:`contact_terms_kernel`
    """
    _check(q, body_dofs, poly_ref, poly_nv, body_first_poly, pairs, regularization)
    cur, nrm, box = _geometry(q, body_dofs, poly_ref, poly_nv, body_first_poly, pairs)
    hits = 2 * poly_ref.shape[1]  # rows of one polygon pair at a time
    ints = np.empty((hits, 9), dtype=np.int64)
    floats = np.empty((hits, N_FLOATS))
    first = body_first_poly
    total = 0.0
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        modulus = 2.0 / (1.0 / body_modulus[a] + 1.0 / body_modulus[b])
        pair_total = 0.0
        for pa in range(first[a], first[a + 1]):
            for pb in range(first[b], first[b + 1]):
                if not _boxes_overlap(box, pa, pb):
                    continue
                m, _ = _polygon_pair(cur, nrm, poly_nv, pa, pb, facing_tolerance, ints,
                                     floats, 0)
                for r in range(m):
                    length = poly_length[pb] if ints[r, 5] else poly_length[pa]
                    pair_total += _law(floats[r, 0], length, width, modulus, c1, c2,
                                       regularization)[0]
        total += pair_total
    return total


@numba.njit(cache=True, error_model="numpy")
def contact_terms_kernel(q, body_dofs, poly_ref, poly_nv, poly_length, body_first_poly,
                         body_modulus, pairs, width, c1, c2, regularization, facing_tolerance):
    """Contact energy, per-pair gradients and exact Hessians, and the contact records.

    Parameters
    ----------
    as :func:`contact_energy_only`

    Returns
    -------
    energy : float, force * length
    grad : (n_c, 6) float64, per pair on ``(X_a, Y_a, Th_a, X_b, Y_b, Th_b)``, ``a =
        pairs[k, 0]`` (force; force * length for rotations); zero without penetration
    hess : (n_c, 6, 6) float64, symmetric, exact for fixed vertex / edge identities
    ints : (m, 9) int64, one row per penetrating vertex, columns :data:`INT_COLUMNS`
    floats : (m, 9) float64, columns :data:`FLOAT_COLUMNS`

    Scattering ``grad[k]`` and ``hess[k]`` onto ``body_dofs[pairs[k]].ravel()`` gives the
    contact's part of the global gradient and Hessian.
    """
    _check(q, body_dofs, poly_ref, poly_nv, body_first_poly, pairs, regularization)
    n_c = pairs.shape[0]
    first = body_first_poly
    cur, nrm, box = _geometry(q, body_dofs, poly_ref, poly_nv, first, pairs)
    bound = _record_bound(pairs, first, poly_ref.shape[1])
    ints = np.empty((bound, 9), dtype=np.int64)
    floats = np.empty((bound, N_FLOATS))
    grad = np.zeros((n_c, 6))
    hess = np.zeros((n_c, 6, 6))
    kgg = np.empty((6, 6))
    fh = np.empty((6, 6))
    g = np.empty(6)
    ge = np.empty(6)
    total, m = 0.0, 0
    for k in range(n_c):
        start = m
        m = _pair_hits(cur, nrm, poly_nv, box, pairs, k, first, facing_tolerance, ints,
                       floats, m)
        if m == start:
            continue
        a, b = pairs[k, 0], pairs[k, 1]
        modulus = 2.0 / (1.0 / body_modulus[a] + 1.0 / body_modulus[b])
        xa, ya = q[body_dofs[a, 0]], q[body_dofs[a, 1]]
        xb, yb = q[body_dofs[b, 0]], q[body_dofs[b, 1]]
        kgg[:, :] = 0.0
        fh[:, :] = 0.0
        pair_total = 0.0
        for r in range(start, m):
            into_b = ints[r, 5] == 1
            pen = first[b] + ints[r, 4] if into_b else first[a] + ints[r, 3]
            u, f, stiff = _law(floats[r, 0], poly_length[pen], width, modulus, c1, c2,
                               regularization)
            raw, x, dx = floats[r, 6], floats[r, 7], floats[r, 8]
            w, w1, w2 = _facing_weight(x)
            floats[r, 1] = f * w  # the normal force on the vertex (with the facing penalty)
            pair_total += u
            px, py, n0, n1 = floats[r, 2], floats[r, 3], floats[r, 4], floats[r, 5]
            # _penetration_derivatives in (vertex body, edge body) order, placed at offsets
            # ov, oe of the (a, b) order (the swap of _oriented_derivatives)
            if into_b:
                ov, oe, xv, yv, xe, ye = 0, 3, xa, ya, xb, yb
            else:
                ov, oe, xv, yv, xe, ye = 3, 0, xb, yb, xa, ya
            rvx, rvy, rex, rey = px - xv, py - yv, px - xe, py - ye
            g[ov], g[ov + 1], g[ov + 2] = n0, n1, rvx * n1 - rvy * n0
            g[oe], g[oe + 1], g[oe + 2] = -n0, -n1, -(rex * n1 - rey * n0)
            th_v, th_e = ov + 2, oe + 2
            # delta = W(x) d: its gradient W grad d + d W' grad x, grad x = dx on the
            # vertex body's rotation and -dx on the edge body's
            for i in range(6):
                ge[i] = w * g[i]
            ge[th_v] += raw * w1 * dx
            ge[th_e] -= raw * w1 * dx
            for i in range(6):
                grad[k, i] += f * ge[i]
                for j in range(6):
                    kgg[i, j] += stiff * ge[i] * ge[j]
            fw = f * w
            nr_v = n0 * rvx + n1 * rvy
            nr_e = n0 * rex + n1 * rey
            for i, value in ((ov, -n1), (ov + 1, n0), (oe, n1), (oe + 1, -n0),
                             (ov + 2, nr_v)):
                fh[i, th_e] += fw * value
                fh[th_e, i] += fw * value
            fh[ov + 2, ov + 2] += fw * -nr_v
            fh[th_e, th_e] += fw * -nr_e
            if w1 != 0.0:  # W' (grad d grad x + grad x grad d) + d (W'' grad x grad x
                # + W' hess x), hess x = x [[-1, 1], [1, -1]] on the two rotations
                for i in range(6):
                    fh[i, th_v] += f * w1 * g[i] * dx
                    fh[th_v, i] += f * w1 * g[i] * dx
                    fh[i, th_e] -= f * w1 * g[i] * dx
                    fh[th_e, i] -= f * w1 * g[i] * dx
                c2x = f * raw * (w2 * dx * dx - w1 * x)
                fh[th_v, th_v] += c2x
                fh[th_e, th_e] += c2x
                fh[th_v, th_e] -= c2x
                fh[th_e, th_v] -= c2x
        for i in range(6):
            for j in range(6):
                hess[k, i, j] = kgg[i, j] + fh[i, j]
        total += pair_total
    return total, grad, hess, ints[:m].copy(), floats[:m].copy()


# --------------------------------------------------------------------------- Python side


def pack_bodies(bodies: Sequence[Body]):
    """Packed arrays of the module docstring from the bodies that touch.

    Parameters
    ----------
    bodies : sequence of :class:`.assembly.Body`, e.g. ``model.contact_bodies`` (a jaw packs
        as any body: its DOFs are its clamp's); every polygon (n, 2) with ``n >= 3``

    Returns
    -------
    body_dofs (n_b, 3) int64, poly_ref (n_p, n_v, 2) float64 (padded with zeros beyond each
    polygon's count), poly_nv (n_p,) int64, poly_body (n_p,) int64, poly_length (n_p,)
    float64, body_first_poly (n_b + 1,) int64, body_modulus (n_b,) float64 (nan for a body
    without scales, which never touches anything)
    """
    counts = np.array([len(b.polygons) for b in bodies], dtype=np.int64)
    polys = [np.asarray(p, dtype=np.float64) for b in bodies for p in b.polygons]
    if any(p.ndim != 2 or p.shape[1] != 2 or len(p) < 3 for p in polys):
        raise ValueError("every scale polygon must be (n, 2) with n >= 3 vertices")
    n_v = max((len(p) for p in polys), default=4)
    poly_nv = np.array([len(p) for p in polys], dtype=np.int64)
    poly_ref = np.zeros((len(polys), n_v, 2))
    for row, p in zip(poly_ref, polys, strict=True):
        row[:len(p)] = p
    body_dofs = np.array([np.asarray(b.dofs) for b in bodies], dtype=np.int64).reshape(-1, 3)
    poly_body = np.repeat(np.arange(len(bodies), dtype=np.int64), counts)
    poly_length = np.array([x for b in bodies for x in b.scale_lengths], dtype=np.float64)
    if len(poly_length) != len(poly_ref):
        raise ValueError("one scale length per polygon is needed")
    first = np.concatenate(([0], np.cumsum(counts))).astype(np.int64)
    modulus = np.array([np.mean(b.contact_moduli) if b.contact_moduli else np.nan
                        for b in bodies], dtype=np.float64)
    return body_dofs, poly_ref, poly_nv, poly_body, poly_length, first, modulus


def body_sides(model: Model) -> np.ndarray:
    """(n_b,) int64: the side of mid-length each contact body's reference point lies on,
    -1 left, +1 right, 0 within 1e-9 L_m of it (a jaw rides on its clamp's point)."""
    length = model.design.membrane.length
    x = np.array([b.reference_point[0] for b in model.contact_bodies], dtype=float)
    offset = x - 0.5 * length
    return np.where(np.abs(offset) <= 1e-9 * length, 0, np.sign(offset)).astype(np.int64)


class ContactTable(NamedTuple):
    """Contact records as two tables, one row per penetrating vertex.

    ``ints`` (m, 9) int64 with columns :data:`INT_COLUMNS`, ``floats`` (m, 9) float64 with
    columns :data:`FLOAT_COLUMNS`; the properties are views of their columns.
    """

    ints: np.ndarray
    floats: np.ndarray

    @property
    def n_records(self) -> int:
        """m, the number of penetrating vertices (``len(table)`` is the tuple's 2)."""
        return len(self.ints)

    @property
    def pair(self) -> np.ndarray:
        """(m,) candidate-pair index ``k``."""
        return self.ints[:, 0]

    @property
    def bodies(self) -> np.ndarray:
        """(m, 2) the two bodies ``(a, b)``, indices into ``model.contact_bodies``."""
        return self.ints[:, 1:3]

    @property
    def poly_a(self) -> np.ndarray:
        """(m,) polygon index within body a."""
        return self.ints[:, 3]

    @property
    def poly_b(self) -> np.ndarray:
        """(m,) polygon index within body b."""
        return self.ints[:, 4]

    @property
    def into_b(self) -> np.ndarray:
        """(m,) bool, True where a vertex of a is inside b (``into == "ab"``)."""
        return self.ints[:, 5].astype(bool)

    @property
    def vertex(self) -> np.ndarray:
        """(m,) penetrating vertex index."""
        return self.ints[:, 6]

    @property
    def edge(self) -> np.ndarray:
        """(m,) penetrated edge index."""
        return self.ints[:, 7]

    @property
    def count(self) -> np.ndarray:
        """(m,) penetrating vertices of the record's polygon pair."""
        return self.ints[:, 8]

    @property
    def delta(self) -> np.ndarray:
        """(m,) penetration, length."""
        return self.floats[:, 0]

    @property
    def force(self) -> np.ndarray:
        """(m,) force magnitude, force."""
        return self.floats[:, 1]

    @property
    def point(self) -> np.ndarray:
        """(m, 2) current position of the penetrating vertex, length."""
        return self.floats[:, 2:4]

    @property
    def normal(self) -> np.ndarray:
        """(m, 2) unit inward normal of the penetrated edge."""
        return self.floats[:, 4:6]

    def body_contacts(self) -> tuple[BodyContact, ...]:
        """The records as :class:`.contact.BodyContact` objects (a Python loop: for
        reports, not for the solver's inner loop)."""
        from .contact import BodyContact, ContactRecord

        kinds = {0: "crossing", 1: "sharp", 2: "flat"}
        weights = np.array([_facing_weight(x)[:2] for x in self.floats[:, 7]]).reshape(-1, 2)
        w, w1 = weights[:, 0], weights[:, 1]
        # the couple F d W' dx, F = force / W the law's force
        couple = self.floats[:, 1] / w * self.floats[:, 6] * w1 * self.floats[:, 8]
        return tuple(
            BodyContact((int(row[1]), int(row[2])), ContactRecord(
                "ab" if row[5] else "ba", int(row[6]), int(row[7]), float(val[0]),
                kinds.get(int(row[8]), "deep"), val[2:4].copy(), val[4:6].copy(),
                int(row[3]), int(row[4]), float(val[1]), float(c)))
            for row, val, c in zip(self.ints, self.floats, couple, strict=True))


@dataclass(frozen=True, eq=False)
class ContactSet:
    """The packed scales of a model and its contact law, for the compiled kernels.

    Attributes are the packed arrays and law constants of the module docstring.
    """

    body_dofs: np.ndarray
    poly_ref: np.ndarray
    poly_nv: np.ndarray
    poly_body: np.ndarray
    poly_length: np.ndarray
    body_first_poly: np.ndarray
    body_modulus: np.ndarray
    width: float
    c1: float
    c2: float
    regularization: float
    facing_tolerance: float = FACING_TOLERANCE
    #: the first clamp jaw among the bodies (they come last) and each body's side of
    #: mid-length (-1, 0, +1): a jaw touches only its own side's scales, never another
    #: jaw (:func:`.contact_broad.without_jaw_pairs`); the defaults, no jaw
    first_jaw: int = 2**62
    body_side: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @classmethod
    def from_model(cls, model: Model) -> ContactSet:
        """Pack ``model.contact_bodies`` (scales and clamp jaws) with the design's width
        and contact law."""
        law = model.design.contact
        if not law.regularization > 0.0:
            raise ValueError(f"regularization must be > 0 (got {law.regularization})")
        return cls(*pack_bodies(model.contact_bodies), width=float(model.design.membrane.width),
                   c1=float(law.c1), c2=float(law.c2),
                   regularization=float(law.regularization),
                   first_jaw=len(model.rigid_bodies), body_side=body_sides(model))

    @property
    def n_bodies(self) -> int:
        return len(self.body_dofs)

    @property
    def sides(self) -> np.ndarray:
        """(n_b,) int64 :attr:`body_side`, all 0 (no side) for a set packed without it."""
        if len(self.body_side) == self.n_bodies:
            return self.body_side
        return np.zeros(self.n_bodies, dtype=np.int64)

    def boxes(self, q: np.ndarray) -> np.ndarray:
        """(n_b, 4) current boxes of the bodies (:func:`body_boxes`), length."""
        return body_boxes(np.ascontiguousarray(q, dtype=np.float64), self.body_dofs,
                          self.poly_ref, self.poly_nv, self.body_first_poly)

    def pairs(self, q: np.ndarray) -> np.ndarray:
        """(n_c, 2) int64 candidate pairs of bodies at ``q`` (:func:`candidate_pairs`), two
        clamp jaws excepted."""
        return without_jaw_pairs(candidate_pairs(self.boxes(q)), self.first_jaw, self.sides)

    def energy(self, q: np.ndarray, pairs: np.ndarray | None = None) -> float:
        """Contact energy (force * length) over ``pairs`` (default: :meth:`pairs` at ``q``)."""
        q = np.ascontiguousarray(q, dtype=np.float64)
        pairs = self.pairs(q) if pairs is None else np.ascontiguousarray(pairs, dtype=np.int64)
        return contact_energy_only(q, self.body_dofs, self.poly_ref, self.poly_nv,
                                   self.poly_length,
                                   self.body_first_poly, self.body_modulus, pairs,
                                   self.width, self.c1, self.c2, self.regularization,
                                   self.facing_tolerance)

    def energy_gradient_hessian(self, q: np.ndarray, pairs: np.ndarray | None = None):
        """Energy, per-pair DOFs, gradients, Hessians and records over ``pairs``.

        Returns
        -------
        energy : float, force * length
        pair_dofs : (n_c, 6) int64, global DOFs ``(X_a, Y_a, Th_a, X_b, Y_b, Th_b)``
        grad : (n_c, 6) and hess : (n_c, 6, 6) float64, see :func:`contact_terms_kernel`
        records : :class:`ContactTable`
        """
        q = np.ascontiguousarray(q, dtype=np.float64)
        pairs = self.pairs(q) if pairs is None else np.ascontiguousarray(pairs, dtype=np.int64)
        u, grad, hess, ints, floats = contact_terms_kernel(
            q, self.body_dofs, self.poly_ref, self.poly_nv, self.poly_length,
            self.body_first_poly,
            self.body_modulus, pairs, self.width, self.c1, self.c2, self.regularization,
            self.facing_tolerance)
        pair_dofs = self.body_dofs[pairs].reshape(-1, 6)
        return u, pair_dofs, grad, hess, ContactTable(ints, floats)
