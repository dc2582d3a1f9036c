"""2-node co-rotational Euler-Bernoulli beam (Crisfield), vectorised over elements.

Each element has DOFs ``[x1, y1, th1, x2, y2, th2]``: current node positions (length) and
rotation increments from the reference configuration (rad). With chord length ``l``, chord
angle ``beta`` and the reference values ``l0``, ``beta0``, the rigid chord rotation is
``alpha = beta - beta0`` and the local quantities are

    u = l - l0,   th1_l = th1 - alpha,   th2_l = th2 - alpha,

so an initially curved element (nodes on an arc) is stress-free in its reference state. The
energy is ``EA/(2 l0) u^2 + 2 EI/l0 (th1_l^2 + th1_l th2_l + th2_l^2)``; gradient and Hessian
are exact (verified against finite differences in the tests).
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

    zero = np.zeros(n)
    r = np.stack([-c, -s, zero, c, s, zero], axis=1)  # d l / d q
    z = np.stack([s, -c, zero, -s, c, zero], axis=1)  # l * d beta / d q
    dbeta = z / length[:, None]
    b1 = -dbeta
    b1[:, 2] += 1.0
    b2 = -dbeta
    b2[:, 5] += 1.0

    gradient = axial[:, None] * r + m1[:, None] * b1 + m2[:, None] * b2

    rr = r[:, :, None] * r[:, None, :]
    zz = z[:, :, None] * z[:, None, :]
    rz = r[:, :, None] * z[:, None, :]
    b1b1 = b1[:, :, None] * b1[:, None, :]
    b2b2 = b2[:, :, None] * b2[:, None, :]
    b1b2 = b1[:, :, None] * b2[:, None, :]
    hessian = (
        k_ax[:, None, None] * rr
        + (axial / length)[:, None, None] * zz
        + k_b[:, None, None] * (2.0 * b1b1 + 2.0 * b2b2 + b1b2 + b1b2.transpose(0, 2, 1))
        + ((m1 + m2) / length**2)[:, None, None] * (rz + rz.transpose(0, 2, 1))
    )
    return energy, gradient, hessian
