"""Compiled band numerics: a band Cholesky and its solve, and the lowest eigenpair.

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

__all__ = ["CONVERGED", "HANDOVER", "NOT_CONVERGED", "band_cholesky", "band_solve",
           "lowest_eigenpair"]

CONVERGED, NOT_CONVERGED, HANDOVER = 0, 1, 2


@njit(cache=True, error_model="numpy")
def band_cholesky(factor):
    """Cholesky of the lower band ``factor`` (kd + 1, m) in place; 0, or the 1-based column
    whose pivot is not positive (NaN included). Right-looking: each column, once scaled,
    updates the triangle of the next ``kd`` columns (LAPACK's ``dpbtf2`` order)."""
    kd1, n = factor.shape
    kd = kd1 - 1
    for j in range(n):
        d = factor[0, j]
        if not d > 0.0 or not np.isfinite(d):
            return j + 1
        d = np.sqrt(d)
        factor[0, j] = d
        last = min(kd, n - 1 - j)
        for a in range(1, last + 1):
            factor[a, j] /= d
        for a in range(1, last + 1):
            la = factor[a, j]
            column = j + a
            for b in range(a, last + 1):
                factor[b - a, column] -= la * factor[b, j]
    return 0


@njit(cache=True, error_model="numpy")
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




@njit(cache=True, error_model="numpy")
def _band_matvec(band, x):
    kd1, n = band.shape
    y = band[0] * x
    for d in range(1, kd1):
        for j in range(n - d):
            y[j + d] += band[d, j] * x[j]
            y[j] += band[d, j] * x[j + d]
    return y


@njit(cache=True, error_model="numpy")
def _factor_shifted(band, shift):
    """The Cholesky factor of ``A - shift I`` and its info (0: positive definite)."""
    kd1, n = band.shape
    factor = np.empty((n, kd1)).T
    factor[:, :] = band
    for j in range(n):
        factor[0, j] -= shift
    return factor, band_cholesky(factor)


@njit(cache=True, error_model="numpy")
def _bracket(band):
    """``(low, high, factor)``: ``A - low I`` positive definite (``factor`` its Cholesky),
    ``A - high I`` not, and ``high - low <= 1e-2 |low|`` or so: the lowest eigenvalue lies
    in between. Bisection by powers of two, then halving: each test is one band Cholesky."""
    kd1, n = band.shape
    tiny = np.finfo(np.float64).tiny
    if n == 0:
        return 0.0, 0.0, band.copy(), False
    factor, info = _factor_shifted(band, 0.0)
    if info == 0:  # 0 < lambda_1 <= min diagonal
        high = band[0, 0]
        for i in range(n):
            high = min(high, band[0, i])
        low = 0.0
        probe = max(high * 2.0 ** -60, tiny)
        for _ in range(64):  # geometric, between probe and high
            if not high > 2.0 * probe:
                break
            mid = np.sqrt(probe) * np.sqrt(high)
            if not probe < mid < high:
                break
            trial, trial_info = _factor_shifted(band, mid)
            if trial_info == 0:
                probe, low, factor = mid, mid, trial
            else:
                high = mid
    else:  # lambda_1 <= 0: Gershgorin bounds it below
        bound = 0.0
        for i in range(n):
            radius = 0.0
            for d in range(1, kd1):
                if i + d < n:
                    radius += abs(band[d, i])
                if i - d >= 0:
                    radius += abs(band[d, i - d])
            bound = max(bound, radius - band[0, i])
        bound = max(bound * (1.0 + 1e-8), 2.0 ** 60 * tiny)
        low, high = -bound, 0.0
        factor, info = _factor_shifted(band, low)
        if info != 0:
            return low, high, factor, False
        near = max(bound * 2.0 ** -60, tiny)
        for _ in range(64):  # geometric, on the distance below 0
            if not -low > 2.0 * near:
                break
            mid = -np.sqrt(-low) * np.sqrt(near)
            if not low < mid < -near:
                break
            trial, trial_info = _factor_shifted(band, mid)
            if trial_info == 0:
                low, factor = mid, trial
            else:
                high, near = mid, -mid
    for _ in range(12):  # halving, to about 1 % of the bracket
        if high - low <= 1e-2 * max(abs(low), abs(high)):
            break
        mid = 0.5 * (low + high)
        trial, trial_info = _factor_shifted(band, mid)
        if trial_info == 0:
            low, factor = mid, trial
        else:
            high = mid
    return low, high, factor, True


@njit(cache=True, error_model="numpy")
def lowest_eigenpair(band, max_iterations):
    """Lowest eigenvalue and unit eigenvector of the symmetric lower ``band`` by inverse
    iteration about a shift just below it (:func:`_bracket`), then *verified*:
    ``A - (lambda - tol) I`` must factorise, so no eigenvalue lies below the one found.
    Returns ``(value, vector, ok)``; ``ok`` is False when the bracket or the iteration
    failed (nearly equal lowest eigenvalues converge too slowly; a singular or empty matrix
    may not bracket) or the check did, and the caller falls back to a library eigensolver.
    The check verifies the eigenvalue; where the two lowest are within round-off of each
    other the vector is some unit vector of their plane."""
    kd1, n = band.shape
    sigma, _, factor, ok = _bracket(band)
    if not ok:
        return 0.0, np.zeros(n), False
    scale = 0.0
    for d in range(kd1):
        for j in range(n - d):
            scale = max(scale, abs(band[d, j]))
    # the Rayleigh quotient x.Ax carries round-off of order eps times the largest entries
    noise = 1e-15 * max(abs(sigma), 1e-300) + 8.0 * np.finfo(np.float64).eps * scale
    x = np.ones(n) / np.sqrt(n)
    value, previous = 0.0, np.inf
    converged = False
    for _ in range(max_iterations):
        x = band_solve(factor, x)
        x /= np.sqrt((x * x).sum())
        value = (x * _band_matvec(band, x)).sum()
        if abs(value - previous) <= noise:
            converged = True
            break
        previous = value
    if not converged:
        return value, x, False
    # verified: nothing below value (the tolerance covers round-off of the Rayleigh quotient)
    tolerance = 1e-9 * max(abs(value), abs(value - sigma)) + 1e-13 * scale
    _, check = _factor_shifted(band, value - tolerance)
    return value, x, check == 0
