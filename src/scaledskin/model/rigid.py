"""The one rigid-body map, compiled: a material point carried by a body ``(X, Y, Theta)``.

A point with reference offset ``o0`` (length) from a body's reference point sits at

    p = (X, Y) + R(Theta) o0,        theta_p = Theta,

so ``dp/dTheta = (-o_y, o_x)`` and ``d2p/dTheta2 = -o`` with ``o = R(Theta) o0``. A free
membrane node is the same map with ``o0 = 0``. Every element whose ends or vertices ride on
a body (beams, the probe spring, bonds, contact vertices) goes through :func:`place` and, for
its derivatives, :func:`pull_back`, the chain rule ``J^T H J + g . d2p/dTheta2``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["place", "place_points", "pull_back"]


@njit(cache=True, error_model="numpy")
def place(x, y, theta, ox0, oy0):
    """Current point of the rigid map.

    Parameters
    ----------
    x, y : float
        Body reference point, length.
    theta : float
        Body rotation from the reference configuration, rad.
    ox0, oy0 : float
        Reference offset of the point, length.

    Returns
    -------
    px, py : float, the point (length); ox, oy : float, its current offset ``R(theta) o0``
    """
    c, s = np.cos(theta), np.sin(theta)
    ox = c * ox0 - s * oy0
    oy = s * ox0 + c * oy0
    return x + ox, y + oy, ox, oy


@njit(cache=True, error_model="numpy")
def place_points(q, dofs, offsets):
    """:func:`place` for many points: ``dofs`` (k, 3) their bodies' ``(X, Y, Theta)`` DOFs
    in ``q``, ``offsets`` (k, 2) their reference offsets (length). Returns (k, 2) current
    positions, length."""
    out = np.empty((dofs.shape[0], 2))
    for k in range(dofs.shape[0]):
        x, y, _, _ = place(q[dofs[k, 0]], q[dofs[k, 1]], q[dofs[k, 2]],
                           offsets[k, 0], offsets[k, 1])
        out[k, 0], out[k, 1] = x, y
    return out


@njit(cache=True, error_model="numpy")
def pull_back(g, h, col, ox, oy):
    """Chain rule of :func:`place`, in place, for one point of an element.

    ``g`` (k,) and ``h`` (k, k) are the derivatives with respect to the point's coordinates
    ``(x, y, theta)`` at columns ``col, col + 1, col + 2``; on return they are with respect
    to the body DOFs ``(X, Y, Theta)`` at the same columns. ``h`` may be a zero-size array
    when only the gradient is wanted.
    """
    r = col + 2
    gx, gy = g[col], g[col + 1]
    if h.shape[0] > 0:
        k = h.shape[0]
        for i in range(k):  # H J: column r of J is e_r - o_y e_x + o_x e_y
            h[i, r] += -oy * h[i, col] + ox * h[i, col + 1]
        for j in range(k):  # J^T (H J)
            h[r, j] += -oy * h[col, j] + ox * h[col + 1, j]
        h[r, r] -= gx * ox + gy * oy  # g . d2p/dTheta2
    g[r] += -oy * gx + ox * gy
