"""Reference geometry: the membrane's centre line as a circular arc of curvature ``kappa``.

The imperfection is a stress-free initial curvature ``kappa = kappa* / L_m``. The centre line
is parameterised by its arc length ``s`` in ``[0, L_m]``; for ``kappa > 0`` it bows toward
+y and both ends lie on y = 0.
"""

from __future__ import annotations

import numpy as np

__all__ = ["arc_points", "rotation"]


def arc_points(s: np.ndarray, length: float, curvature: float) -> tuple[np.ndarray, ...]:
    """Points and tangent angles of the reference centre line.

    Parameters
    ----------
    s : (n,) array
        Arc-length coordinates, length units, ``0 <= s <= length``.
    length : float
        Membrane length ``L_m``.
    curvature : float
        Initial curvature ``kappa``, 1 / length.

    Returns
    -------
    x, y : (n,) arrays, length units
    angle : (n,) array, tangent angle (rad)
    """
    s = np.asarray(s, dtype=float)
    if curvature == 0.0:
        return s.copy(), np.zeros_like(s), np.zeros_like(s)
    psi = curvature * (s - 0.5 * length)
    psi_end = 0.5 * curvature * length
    if abs(psi_end) < 1e-8:  # the series, exact to round-off here (and free of underflow)
        return s.copy(), 0.5 * curvature * ((0.5 * length) ** 2 - (s - 0.5 * length) ** 2), -psi
    x = 0.5 * length + np.sin(psi) / curvature
    # product form of cos(psi) - cos(psi_end): accurate for tiny curvatures
    y = 2.0 * np.sin(0.5 * (psi_end + psi)) * np.sin(0.5 * (psi_end - psi)) / curvature
    return x, y, -psi


def rotation(angle: np.ndarray) -> np.ndarray:
    """Rotation matrices, shape ``angle.shape + (2, 2)``."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)
