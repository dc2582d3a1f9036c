"""2-node co-rotational Euler-Bernoulli beam (Crisfield), compiled, looped over elements.

Each element has DOFs ``[x1, y1, th1, x2, y2, th2]``: current node positions (length) and
rotation increments from the reference configuration (rad). With chord length ``l``, chord
angle ``beta`` and the reference values ``l0``, ``beta0``, the rigid chord rotation is
``alpha = beta - beta0`` and the local quantities are

    u = l - l0,   th1_l = th1 - alpha,   th2_l = th2 - alpha,

so an initially curved element (nodes on an arc) is stress-free in its reference state. The
energy is ``EA/(2 l0) u^2 + 2 EI/l0 (th1_l^2 + th1_l th2_l + th2_l^2)``; gradient and Hessian
are exact (verified against finite differences in the tests). The tangent is
``V^T C V`` plus the geometric terms, with ``V`` the four first-derivative rows (chord
length ``r``, chord angle times length ``z``, the two local rotations ``b1``, ``b2``).

:class:`BeamSet` is the element set of the model: the kernel on global DOFs, each end
through the rigid-body map (:mod:`.rigid`) of the node or body it is tied to.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

from .rigid import place, pull_back

__all__ = ["BeamSet", "beam_energy", "beam_energy_gradient_hessian"]


@njit(cache=True, error_model="numpy")
def _local(x1, y1, t1, x2, y2, t2, l0, c0, s0):
    """Chord length, direction cosines, stretch and local end rotations; ``c0, s0`` the
    cosine and sine of the reference chord angle ``beta0``."""
    dx, dy = x2 - x1, y2 - y1
    length = np.hypot(dx, dy)
    c, s = dx / length, dy / length
    # measure the chord rotation from the reference chord, not incrementally: no drift
    alpha = np.arctan2(s * c0 - c * s0, c * c0 + s * s0)
    return length, c, s, length - l0, t1 - alpha, t2 - alpha


@njit(cache=True, error_model="numpy")
def _element(x, l0, c0, s0, ea, ei, g, h, want_h, v):
    """Energy of one element at node coordinates ``x`` (6,); fills ``g`` (6,) and, when
    ``want_h``, ``h`` (6, 6) = ``V^T C V`` with the rows ``V = [r, z, b1, b2]``; ``v``
    (4, 6) is scratch."""
    length, c, s, u, t1, t2 = _local(x[0], x[1], x[2], x[3], x[4], x[5], l0, c0, s0)
    k_ax, k_b = ea / l0, 2.0 * ei / l0
    axial = k_ax * u
    m1 = k_b * (2.0 * t1 + t2)
    m2 = k_b * (t1 + 2.0 * t2)
    v[:, :] = 0.0
    v[0, 0], v[0, 1], v[0, 3], v[0, 4] = -c, -s, c, s  # r = dl/dq
    v[1, 0], v[1, 1], v[1, 3], v[1, 4] = s, -c, -s, c  # z = l dbeta/dq
    for i in (0, 1, 3, 4):
        v[2, i] = v[3, i] = -v[1, i] / length  # b1, b2 = d th_l / dq
    v[2, 2] = v[3, 5] = 1.0
    for i in range(6):
        g[i] = axial * v[0, i] + m1 * v[2, i] + m2 * v[3, i]
    if want_h:
        # C: EA/l0 r r^T + N/l z z^T + 2EI/l0 B^T [[2, 1], [1, 2]] B + (M1 + M2)/l^2 (r z^T + z r^T)
        geo, mix = axial / length, (m1 + m2) / length**2
        for i in range(6):
            r_i, z_i, b1_i, b2_i = v[0, i], v[1, i], v[2, i], v[3, i]
            # the row i of C V
            w0 = k_ax * r_i + mix * z_i
            w1 = geo * z_i + mix * r_i
            w2 = k_b * (2.0 * b1_i + b2_i)
            w3 = k_b * (b1_i + 2.0 * b2_i)
            for j in range(i, 6):
                acc = w0 * v[0, j] + w1 * v[1, j] + w2 * v[2, j] + w3 * v[3, j]
                h[i, j] = acc
                h[j, i] = acc
    return 0.5 * k_ax * u * u + k_b * (t1 * t1 + t1 * t2 + t2 * t2)


@njit(cache=True, error_model="numpy")
def beam_energy(q, l0, beta0, ea, ei):
    """Strain energy of each element.

    Parameters
    ----------
    q : (n, 6) array
        Element DOFs ``[x1, y1, th1, x2, y2, th2]``, length units and rad.
    l0, beta0 : (n,) arrays
        Reference chord length (length) and angle (rad).
    ea, ei : (n,) arrays
        Axial (force) and bending (force length^2) stiffness.

    Returns
    -------
    (n,) array, energy (force length)
    """
    out = np.empty(q.shape[0])
    for e in range(q.shape[0]):
        _, _, _, u, t1, t2 = _local(q[e, 0], q[e, 1], q[e, 2], q[e, 3], q[e, 4], q[e, 5],
                                    l0[e], np.cos(beta0[e]), np.sin(beta0[e]))
        out[e] = 0.5 * ea[e] / l0[e] * u * u + 2.0 * ei[e] / l0[e] * (t1 * t1 + t1 * t2
                                                                        + t2 * t2)
    return out


@njit(cache=True, error_model="numpy")
def beam_energy_gradient_hessian(q, l0, beta0, ea, ei):
    """Energy, gradient and consistent tangent of each element.

    Parameters are those of :func:`beam_energy`.

    Returns
    -------
    energy : (n,) array, force length
    gradient : (n, 6) array, force (positions) and force length (rotations)
    hessian : (n, 6, 6) symmetric array
    """
    n = q.shape[0]
    energy, gradient, hessian = np.empty(n), np.empty((n, 6)), np.empty((n, 6, 6))
    v = np.empty((4, 6))
    for e in range(n):
        energy[e] = _element(q[e], l0[e], np.cos(beta0[e]), np.sin(beta0[e]), ea[e], ei[e],
                             gradient[e], hessian[e], True, v)
    return energy, gradient, hessian


@njit(cache=True, error_model="numpy")
def _ends(q, dofs, offsets, e, x, o):
    """Node coordinates ``x`` (6,) of element ``e`` through the rigid map, and the current
    offsets ``o`` (4,) of its ends."""
    for k in range(2):
        i = 3 * k
        if offsets[e, k, 0] == 0.0 and offsets[e, k, 1] == 0.0:  # a free node or a clamp
            x[i], x[i + 1], x[i + 2] = q[dofs[e, i]], q[dofs[e, i + 1]], q[dofs[e, i + 2]]
            o[2 * k] = o[2 * k + 1] = 0.0
            continue
        px, py, ox, oy = place(q[dofs[e, i]], q[dofs[e, i + 1]], q[dofs[e, i + 2]],
                               offsets[e, k, 0], offsets[e, k, 1])
        x[i], x[i + 1], x[i + 2] = px, py, q[dofs[e, i + 2]]
        o[2 * k], o[2 * k + 1] = ox, oy


@njit(cache=True, error_model="numpy")
def _set_energy(q, dofs, offsets, l0, c0, s0, ea, ei):
    total = 0.0
    x, o = np.empty(6), np.empty(4)
    for e in range(dofs.shape[0]):
        _ends(q, dofs, offsets, e, x, o)
        _, _, _, u, t1, t2 = _local(x[0], x[1], x[2], x[3], x[4], x[5], l0[e], c0[e], s0[e])
        total += 0.5 * ea[e] / l0[e] * u * u + 2.0 * ei[e] / l0[e] * (t1 * t1 + t1 * t2
                                                                        + t2 * t2)
    return total


@njit(cache=True, error_model="numpy")
def _set_terms(q, dofs, offsets, l0, c0, s0, ea, ei, want_h):
    n = dofs.shape[0]
    g = np.zeros((n, 6))
    h = np.zeros((n, 6, 6)) if want_h else np.zeros((n, 0, 0))
    x, v, o = np.empty(6), np.empty((4, 6)), np.empty(4)
    total = 0.0
    for e in range(n):
        _ends(q, dofs, offsets, e, x, o)
        total += _element(x, l0[e], c0[e], s0[e], ea[e], ei[e], g[e], h[e], want_h, v)
        for k in range(2):
            if offsets[e, k, 0] != 0.0 or offsets[e, k, 1] != 0.0:
                pull_back(g[e], h[e], 3 * k, o[2 * k], o[2 * k + 1])
    return total, g, h


@njit(cache=True, error_model="numpy")
def _set_add(q, dofs, offsets, l0, c0, s0, ea, ei, position, gradient, band):
    """:func:`_set_terms` scattered straight into ``gradient`` (n_dof,) and the lower
    ``band`` (kd + 1, m) at the band ``position`` of each DOF (-1: prescribed); an empty
    band means no Hessian. Returns the energy."""
    want_h = band.shape[1] > 0
    kd = band.shape[0] - 1
    g, h = np.empty(6), np.empty((6, 6)) if want_h else np.empty((0, 0))
    x, v, o = np.empty(6), np.empty((4, 6)), np.empty(4)
    pos = np.empty(6, dtype=np.int64)
    total = 0.0
    for e in range(dofs.shape[0]):
        _ends(q, dofs, offsets, e, x, o)
        total += _element(x, l0[e], c0[e], s0[e], ea[e], ei[e], g, h, want_h, v)
        for k in range(2):
            if offsets[e, k, 0] != 0.0 or offsets[e, k, 1] != 0.0:
                pull_back(g, h, 3 * k, o[2 * k], o[2 * k + 1])
        for a in range(6):
            gradient[dofs[e, a]] += g[a]
        if want_h:
            for a in range(6):
                pos[a] = position[dofs[e, a]]
            for a in range(6):
                pa = pos[a]
                if pa < 0:
                    continue
                for b in range(6):
                    pb = pos[b]
                    if 0 <= pb <= pa:
                        if pa - pb > kd:
                            raise ValueError("beam coupling outside the tangent's band")
                        band[pa - pb, pb] += h[a, b]
    return total


@dataclass(frozen=True, eq=False)
class BeamSet:
    """All beam elements of a model (an element set, see :mod:`.element`).

    ``dofs`` (n_e, 6) global DOF indices of the two ends (the node's own DOFs, or those of
    the body the end is tied to), ``offsets`` (n_e, 2, 2) the rigid-map offsets ``o0`` of
    the ends (zero for free nodes and clamps), ``l0``, ``beta0``, ``ea``, ``ei`` (n_e,).
    """

    dofs: np.ndarray
    offsets: np.ndarray
    l0: np.ndarray
    beta0: np.ndarray
    ea: np.ndarray
    ei: np.ndarray
    kind: str = "beam"
    cos0: np.ndarray = field(init=False, repr=False)
    sin0: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "cos0", np.cos(self.beta0))
        object.__setattr__(self, "sin0", np.sin(self.beta0))

    def energy(self, q: np.ndarray) -> float:
        """Strain energy of all beams, force length."""
        return float(_set_energy(q, self.dofs, self.offsets, self.l0, self.cos0, self.sin0, self.ea,
                                 self.ei))

    def energy_gradient_hessian(self, q: np.ndarray, with_hessian: bool = True):
        """Energy (float), gradient (n_e, 6) and Hessian (n_e, 6, 6) on the set's DOFs."""
        return _set_terms(q, self.dofs, self.offsets, self.l0, self.cos0, self.sin0, self.ea,
                          self.ei, with_hessian)

    def add_to(self, q: np.ndarray, position: np.ndarray, gradient: np.ndarray,
               band: np.ndarray) -> float:
        """Add the gradient and (for a non-empty ``band``) the tangent into the assembled
        arrays in place (see :func:`.tangent.add_terms`); returns the energy."""
        return _set_add(q, self.dofs, self.offsets, self.l0, self.cos0, self.sin0, self.ea, self.ei,
                        position, gradient, band)

    def max_strain(self, q: np.ndarray) -> float:
        """The largest axial strain ``|l / l0 - 1|`` of the elements (``l`` the current
        chord), compiled: the membrane-strain limit is checked at every probe state."""
        return float(_max_strain(q, self.dofs, self.offsets, self.l0)) if len(self.dofs) else 0.0

    def min_chord_ratio(self, q: np.ndarray) -> float:
        """The smallest ratio ``l / l0`` of an element's current chord to its length
        (1 for no element): near 0, an element crushed flat. Compiled: the validity guard
        checks it at every state."""
        return (float(_min_chord_ratio(q, self.dofs, self.offsets, self.l0))
                if len(self.dofs) else 1.0)

    def coordinates(self, q: np.ndarray) -> np.ndarray:
        """Element end coordinates (n_e, 6) ``[x1, y1, th1, x2, y2, th2]`` through the map."""
        out = np.empty((len(self.dofs), 6))
        _coordinates(q, self.dofs, self.offsets, out)
        return out


@njit(cache=True, error_model="numpy")
def _max_strain(q, dofs, offsets, l0):
    """The largest axial strain ``|l / l0 - 1|`` over the elements (``l`` the chord)."""
    x, o = np.empty(6), np.empty(4)
    worst = 0.0
    for e in range(dofs.shape[0]):
        _ends(q, dofs, offsets, e, x, o)
        chord = np.hypot(x[3] - x[0], x[4] - x[1])
        worst = max(worst, abs(chord / l0[e] - 1.0))
    return worst


@njit(cache=True, error_model="numpy")
def _min_chord_ratio(q, dofs, offsets, l0):
    """The smallest ``l / l0`` over the elements (``l`` the chord)."""
    x, o = np.empty(6), np.empty(4)
    least = np.inf
    for e in range(dofs.shape[0]):
        _ends(q, dofs, offsets, e, x, o)
        least = min(least, np.hypot(x[3] - x[0], x[4] - x[1]) / l0[e])
    return least


@njit(cache=True, error_model="numpy")
def _coordinates(q, dofs, offsets, out):
    o = np.empty(4)
    for e in range(dofs.shape[0]):
        _ends(q, dofs, offsets, e, out[e], o)
