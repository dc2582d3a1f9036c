"""Compiled broad phase of contact: current boxes of the bodies, and the pairs whose boxes
overlap, by sort and sweep on ``x_min`` (``O(n log n + k)`` for ``k`` pairs overlapping in
``x``), in the lexicographic order of ``np.nonzero(np.triu(overlap, 1))``.

Packed arrays as in :mod:`.contact_kernel`; vertices placed by the rigid map
(:mod:`.rigid`).
"""

from __future__ import annotations

import numba
import numpy as np

from .rigid import place

__all__ = ["body_boxes", "candidate_pairs", "without_jaw_pairs"]

@numba.njit(cache=True, error_model="numpy")
def body_boxes(q, body_dofs, poly_ref, poly_nv, body_first_poly):
    """Current axis-aligned box of each body over all its scales' vertices.

    Parameters
    ----------
    q : (n_dof,) float64, global DOFs (length, rad)
    body_dofs : (n_b, 3) int64; poly_ref : (n_p, n_v, 2) float64; poly_nv : (n_p,) int64;
        body_first_poly : (n_b + 1,) int64, see :mod:`.contact_kernel`

    Returns
    -------
    (n_b, 4) float64, ``[x_min, y_min, x_max, y_max]`` (length); a body without polygons
    gets ``[inf, inf, -inf, -inf]``, which overlaps nothing
    """
    n_b = body_dofs.shape[0]
    boxes = np.empty((n_b, 4))
    for b in range(n_b):
        x, y, th = q[body_dofs[b, 0]], q[body_dofs[b, 1]], q[body_dofs[b, 2]]
        lo_x, lo_y, hi_x, hi_y = np.inf, np.inf, -np.inf, -np.inf
        for p in range(body_first_poly[b], body_first_poly[b + 1]):
            for v in range(poly_nv[p]):
                px, py, _, _ = place(x, y, th, poly_ref[p, v, 0], poly_ref[p, v, 1])
                lo_x, hi_x = min(lo_x, px), max(hi_x, px)
                lo_y, hi_y = min(lo_y, py), max(hi_y, py)
        boxes[b, 0], boxes[b, 1], boxes[b, 2], boxes[b, 3] = lo_x, lo_y, hi_x, hi_y
    return boxes


@numba.njit(cache=True, error_model="numpy")
def _boxes_overlap(box, i, j):
    """:func:`.contact.bounding_boxes_overlap` of rows ``i`` and ``j`` (touching counts)."""
    return (box[i, 0] <= box[j, 2] and box[j, 0] <= box[i, 2]
            and box[i, 1] <= box[j, 3] and box[j, 1] <= box[i, 3])


@numba.njit(cache=True, error_model="numpy")
def _argsort(keys):
    """Stable bottom-up merge sort of the indices of ``keys`` (no nan), ``O(n log n)``.

    (Plain loops: numba's own ``np.argsort`` takes seconds to compile.)
    """
    n = keys.shape[0]
    idx = np.arange(n)
    tmp = np.empty(n, dtype=np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j = lo, mid
            for o in range(lo, hi):
                if j < hi and (i >= mid or keys[idx[j]] < keys[idx[i]]):
                    tmp[o] = idx[j]
                    j += 1
                else:
                    tmp[o] = idx[i]
                    i += 1
        idx, tmp = tmp, idx
        width *= 2
    return idx


@numba.njit(cache=True, error_model="numpy")
def _sweep(boxes, out):
    """Sort and sweep on ``x_min``; writes pairs ``(min, max)`` into ``out`` while it has room.

    Returns
    -------
    count : int, number of overlapping pairs (also those that did not fit)
    tests : int, number of box tests made (the sweep's work beyond sorting)
    """
    n = boxes.shape[0]
    keys = np.empty(n)
    for i in range(n):  # a nan x_min overlaps nothing: sort it last, with the empty boxes
        keys[i] = boxes[i, 0] if boxes[i, 0] == boxes[i, 0] else np.inf
    order = _argsort(keys)
    count, tests = 0, 0
    for ii in range(n):
        i = order[ii]
        x_max = boxes[i, 2]
        for jj in range(ii + 1, n):
            j = order[jj]
            if not boxes[j, 0] <= x_max:  # sorted on x_min: no later box can overlap
                break
            tests += 1
            if _boxes_overlap(boxes, i, j):
                if count < out.shape[0]:
                    out[count, 0], out[count, 1] = min(i, j), max(i, j)
                count += 1
    return count, tests


@numba.njit(cache=True, error_model="numpy")
def candidate_pairs(boxes):
    """Broad phase: every pair of boxes that overlap, touching included.

    Parameters
    ----------
    boxes : (n_b, 4) float64, ``[x_min, y_min, x_max, y_max]`` (length), e.g. from
        :func:`body_boxes`

    Returns
    -------
    (n_c, 2) int64, pairs ``(i, j)`` with ``i < j``, sorted lexicographically: the pairs, and
    the order, of ``np.nonzero(np.triu(bounding_boxes_overlap(boxes[:, None], boxes), 1))``.
    Cost ``O(n_b log n_b + k)``, ``k`` the pairs whose ``x`` intervals overlap.
    """
    n = boxes.shape[0]
    out = np.empty((4 * n + 16, 2), dtype=np.int64)
    count, _ = _sweep(boxes, out)
    if count > out.shape[0]:  # more than 4 per body: run again with room for all
        out = np.empty((count, 2), dtype=np.int64)
        count, _ = _sweep(boxes, out)
    return _lexicographic(out[:count].copy(), n)


@numba.njit(cache=True, error_model="numpy")
def _lexicographic(pairs, n):
    """Pairs of indices in ``range(n)`` sorted on (first, second): two stable counting
    sorts, least significant key first, ``O(n + len(pairs))``."""
    by_second = np.empty_like(pairs)
    result = np.empty_like(pairs)
    _counting_sort(pairs, by_second, 1, n)
    _counting_sort(by_second, result, 0, n)
    return result


@numba.njit(cache=True, error_model="numpy")
def _counting_sort(src, dst, column, n):
    """Rows of ``src`` into ``dst``, stably sorted on ``src[:, column]`` in ``range(n)``."""
    start = np.zeros(n + 1, dtype=np.int64)
    for r in range(src.shape[0]):
        start[src[r, column] + 1] += 1
    for i in range(n):
        start[i + 1] += start[i]
    for r in range(src.shape[0]):
        slot = start[src[r, column]]
        start[src[r, column]] += 1
        dst[slot, 0], dst[slot, 1] = src[r, 0], src[r, 1]


@numba.njit(cache=True, error_model="numpy")
def without_jaw_pairs(pairs, first_jaw, side):
    """``pairs`` (n_c, 2), ``i < j``, less those a clamp's jaw may not make. A jaw stands
    for its clamp's face against the end scales of its own side (``side`` (n_b,): -1 for
    the bodies left of mid-length, +1 right, 0 at it; the jaws, from ``first_jaw`` on, are
    last): two jaws never touch, nor a jaw and a body on the other side. Both meet only when
    a bend brings the strip round to a full turn, and no rig's clamps are modelled to."""
    keep = 0
    out = np.empty_like(pairs)
    for r in range(pairs.shape[0]):
        i, j = pairs[r, 0], pairs[r, 1]
        if j >= first_jaw and (i >= first_jaw or side[i] * side[j] < 0):
            continue
        out[keep, 0], out[keep, 1] = i, j
        keep += 1
    return out[:keep]
