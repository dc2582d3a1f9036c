"""2-node co-rotational Euler-Bernoulli beam (Crisfield), vectorised over elements.

Each element has DOFs ``[x1, y1, th1, x2, y2, th2]``: current node positions (length) and
rotation increments from the reference configuration (rad). With chord length ``l``, chord
angle ``beta`` and the reference values ``l0``, ``beta0``, the rigid chord rotation is
``alpha = beta - beta0`` and the local quantities are

    u = l - l0,   th1_l = th1 - alpha,   th2_l = th2 - alpha,

so an initially curved element (nodes on an arc) is stress-free in its reference state. The
energy is ``EA/(2 l0) u^2 + 2 EI/l0 (th1_l^2 + th1_l th2_l + th2_l^2)``; gradient and Hessian
are exact (verified against finite differences in the tests). The tangent is assembled as
``V^T C V`` with ``V`` the four first-derivative rows (chord length, chord angle, the two
local rotations): one batched product instead of eight outer products.
"""

from __future__ import annotations

import numpy as np

__all__ = ["beam_energy", "beam_energy_gradient_hessian"]


def _kinematics(q: np.ndarray, l0: np.ndarray, beta0: np.ndarray):
    dx = q[:, 3] - q[:, 0]
    dy = q[:, 4] - q[:, 1]
    length = np.hypot(dx, dy)
    c, s = dx / length, dy / length
    # measure the chord rotation from the reference chord, not incrementally: no drift
    c0, s0 = np.cos(beta0), np.sin(beta0)
    alpha = np.arctan2(s * c0 - c * s0, c * c0 + s * s0)
    return length, c, s, length - l0, q[:, 2] - alpha, q[:, 5] - alpha


def beam_energy(q: np.ndarray, l0: np.ndarray, beta0: np.ndarray, ea: np.ndarray,
                ei: np.ndarray) -> np.ndarray:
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
    _, _, _, u, t1, t2 = _kinematics(q, l0, beta0)
    return 0.5 * ea / l0 * u**2 + 2.0 * ei / l0 * (t1**2 + t1 * t2 + t2**2)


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
    length, c, s, u, t1, t2 = _kinematics(q, l0, beta0)
    k_ax = ea / l0
    k_b = 2.0 * ei / l0
    axial = k_ax * u
    m1 = k_b * (2.0 * t1 + t2)
    m2 = k_b * (t1 + 2.0 * t2)
    energy = 0.5 * k_ax * u**2 + k_b * (t1**2 + t1 * t2 + t2**2)

    # rows of V: r = dl/dq, z = l dbeta/dq, b1 = d th1_l/dq, b2 = d th2_l/dq
    basis = np.zeros((n, 4, 6))
    basis[:, 0, 0], basis[:, 0, 1], basis[:, 0, 3], basis[:, 0, 4] = -c, -s, c, s
    basis[:, 1, 0], basis[:, 1, 1], basis[:, 1, 3], basis[:, 1, 4] = s, -c, -s, c
    basis[:, 2] = basis[:, 3] = -basis[:, 1] / length[:, None]
    basis[:, 2, 2] = basis[:, 3, 5] = 1.0
    forces = np.zeros((n, 1, 4))
    forces[:, 0, 0], forces[:, 0, 2], forces[:, 0, 3] = axial, m1, m2
    gradient = (forces @ basis)[:, 0]

    # H = V^T C V: EA/l0 r r^T + N/l z z^T + B^T (2EI/l0 [[2, 1], [1, 2]]) B
    # + (M1 + M2)/l^2 (r z^T + z r^T)
    coeff = np.zeros((n, 4, 4))
    coeff[:, 0, 0] = k_ax
    coeff[:, 1, 1] = axial / length
    coeff[:, 2, 2] = coeff[:, 3, 3] = 2.0 * k_b
    coeff[:, 2, 3] = coeff[:, 3, 2] = k_b
    coeff[:, 0, 1] = coeff[:, 1, 0] = (m1 + m2) / length**2
    hessian = basis.transpose(0, 2, 1) @ (coeff @ basis)
    return energy, gradient, hessian
