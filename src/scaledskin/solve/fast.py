"""Compiled numerics for compiled Newton solves: a band Cholesky and its solve.

A compiled Newton solve (:mod:`scaledskin.studies.fast_newton`) runs the iteration of
:func:`.newton.newton` in one compiled call and needs its linear algebra compiled too.
Its outcome codes are :data:`CONVERGED`, :data:`NOT_CONVERGED` and :data:`HANDOVER` (the
step goes back to the Python Newton).

The band Cholesky here is written out (:func:`band_cholesky`): LAPACK's ``dpbtrf`` cannot be
called from cached compiled code, and for the narrow bands of this path (kd = 5 for beams)
the loop is as fast (measured 5.9 us against 6.5 us for 117 unknowns); for the wide bands
of contact, LAPACK is 3-4 times faster and :mod:`.linalg` uses it.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["CONVERGED", "HANDOVER", "NOT_CONVERGED", "band_cholesky", "band_solve"]

CONVERGED, NOT_CONVERGED, HANDOVER = 0, 1, 2


@njit(cache=True)
def band_cholesky(factor):
    """Cholesky of the lower band ``factor`` (kd + 1, m) in place; 0, or the 1-based column
    whose pivot is not positive (NaN included)."""
    kd1, n = factor.shape
    kd = kd1 - 1
    for j in range(n):
        d = factor[0, j]
        for k in range(max(0, j - kd), j):
            d -= factor[j - k, k] ** 2
        if not d > 0.0 or not np.isfinite(d):
            return j + 1
        d = np.sqrt(d)
        factor[0, j] = d
        for i in range(j + 1, min(n, j + kd + 1)):
            s = factor[i - j, j]
            for k in range(max(0, i - kd), j):
                s -= factor[i - k, k] * factor[j - k, k]
            factor[i - j, j] = s / d
    return 0


@njit(cache=True)
def band_solve(factor, rhs):
    """``A^-1 rhs`` from :func:`band_cholesky`'s factor; a new (m,) array."""
    kd = factor.shape[0] - 1
    n = rhs.shape[0]
    x = rhs.copy()
    for j in range(n):
        s = x[j]
        for k in range(max(0, j - kd), j):
            s -= factor[j - k, k] * x[k]
        x[j] = s / factor[0, j]
    for j in range(n - 1, -1, -1):
        s = x[j]
        for i in range(j + 1, min(n, j + kd + 1)):
            s -= factor[i - j, j] * x[i]
        x[j] = s / factor[0, j]
    return x


