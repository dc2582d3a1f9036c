"""An independent reference for the critical force of a clamped strip with rigid bonded
segments: the linear buckling eigenproblem of a plane frame of Euler-Bernoulli beams
(textbook element stiffness and geometric stiffness, consistent formulation), solved as
``K phi = P K_g phi``. The bonded segments are beams 1e5 times stiffer; nothing here uses
scaledskin's model or solver."""

import numpy as np
import scipy.linalg


def _element(ei: float, ea: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and unit-compression geometric stiffness of one element, DOFs
    ``(u1, v1, th1, u2, v2, th2)``."""
    h = length
    k = np.zeros((6, 6))
    k[np.ix_([0, 3], [0, 3])] = ea / h * np.array([[1, -1], [-1, 1]])
    bend = ei / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                 [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    geo = 1.0 / (30 * h) * np.array([[36, 3 * h, -36, 3 * h], [3 * h, 4 * h * h, -3 * h, -h * h],
                                     [-36, -3 * h, 36, -3 * h], [3 * h, -h * h, -3 * h, 4 * h * h]])
    idx = [1, 2, 4, 5]
    k[np.ix_(idx, idx)] = bend
    g = np.zeros((6, 6))
    g[np.ix_(idx, idx)] = geo
    return k, g


def critical_force(segments: list[tuple[float, bool]], ei: float, ea: float,
                   per_length: float) -> float:
    """The lowest buckling load of a clamped-clamped column made of ``segments`` (length,
    rigid?) from left to right, each meshed with elements of at most ``per_length``."""
    lengths, stiff = [], []
    for length, rigid in segments:
        n = max(4, int(np.ceil(length / per_length)))
        lengths += [length / n] * n
        stiff += [rigid] * n
    nodes = len(lengths) + 1
    k_tot = np.zeros((3 * nodes, 3 * nodes))
    g_tot = np.zeros_like(k_tot)
    for e, (length, rigid) in enumerate(zip(lengths, stiff, strict=True)):
        factor = 1e5 if rigid else 1.0
        k, g = _element(factor * ei, factor * ea, length)
        dofs = np.arange(3 * e, 3 * e + 6)
        k_tot[np.ix_(dofs, dofs)] += k
        g_tot[np.ix_(dofs, dofs)] += g
    free = np.setdiff1d(np.arange(3 * nodes), [0, 1, 2, 3 * nodes - 2, 3 * nodes - 1])
    # K_g is only semi-definite (no axial terms): solve K_g phi = (1 / P) K phi instead,
    # with K positive definite, and take the largest 1 / P
    values = scipy.linalg.eigh(g_tot[np.ix_(free, free)], k_tot[np.ix_(free, free)],
                               eigvals_only=True)
    return float(1.0 / values.max())
