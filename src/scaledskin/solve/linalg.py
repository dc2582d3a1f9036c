"""Linear algebra on the banded tangent: Cholesky (which is the stability test), solves,
shifts, scaling and the lowest eigenpair.

The tangent arrives as any object with ``band`` (kd + 1, m), the lower band storage
``band[i - j, j] = H[order[i], order[j]]``, and ``order`` (m,) or None (the identity)
(:class:`scaledskin.model.tangent.BandedTangent`); vectors are in the caller's (free-DOF)
order. LAPACK does the work: ``dpbtrf``/``dpbtrs`` (band Cholesky), ``dgbsv`` through
:func:`scipy.linalg.solve_banded` for an indefinite matrix, and ``dsbevx`` through
:func:`scipy.linalg.eig_banded` for the lowest eigenpair, all O(m kd^2) or so, never dense.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg
from scipy.linalg import lapack

from .. import _threads  # noqa: F401  (single-threaded BLAS for the core, see _threads)
from . import fast

__all__ = ["Band", "Cholesky", "cholesky", "lowest_mode", "scaled", "shifted",
           "solve_indefinite"]


@dataclass(frozen=True, eq=False)
class Band:
    """A band matrix as the solver builds it (shifted or scaled copies of a tangent)."""

    band: np.ndarray
    order: np.ndarray | None = None


def _to_band(x: np.ndarray, order) -> np.ndarray:
    return x if order is None else x[order]


def _from_band(y: np.ndarray, order) -> np.ndarray:
    if order is None:
        return y
    out = np.empty_like(y)
    out[order] = y
    return out


@dataclass(frozen=True, eq=False)
class Cholesky:
    """The factor of a positive definite band matrix."""

    factor: np.ndarray
    order: np.ndarray | None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``A^-1 rhs`` for a (m,) vector in the caller's order."""
        x, info = lapack.dpbtrs(self.factor, _to_band(rhs, self.order), lower=1)
        if info != 0:  # pragma: no cover - LAPACK argument error
            raise ValueError(f"dpbtrs failed with info = {info}")
        return _from_band(x, self.order)


def cholesky(matrix) -> Cholesky | None:
    """Band Cholesky factor, or None when the matrix is not positive definite (or not
    finite): this is the stability test of an equilibrium."""
    factor, info = lapack.dpbtrf(matrix.band, lower=1)
    # LAPACK passes NaN and inf through; they reach the factor's diagonal
    if info != 0 or not np.isfinite(factor[0]).all():
        return None
    return Cholesky(factor, matrix.order)


def shifted(matrix, shift: float) -> Band:
    """``A + shift I``."""
    band = np.array(matrix.band, order="F")
    band[0] += shift
    return Band(band, matrix.order)


def scaled(matrix, scale: np.ndarray) -> Band:
    """``D A D`` with ``D = diag(scale)``, ``scale`` (m,) in the caller's order."""
    s = _to_band(scale, matrix.order)
    band = np.array(matrix.band, order="F")
    m = band.shape[1]
    for d in range(band.shape[0]):
        band[d, :m - d] *= s[d:] * s[:m - d]
    return Band(band, matrix.order)


#: inverse iterations before :func:`lowest_mode` falls back to a library eigensolver, and
#: the widest band it tries them on
INVERSE_ITERATIONS = 60
INVERSE_ITERATION_MAX_KD = 12

#: up to this many unknowns the lowest eigenpair comes from LAPACK's banded eigensolver
#: (``dsbevx``, cost ~ m^2 kd: 0.5 ms at 117 unknowns, 250 ms at 1,400 with kd = 30);
#: above, from shift-invert Lanczos on the band Cholesky (cost ~ m kd^2)
DIRECT_EIGEN_LIMIT = 160


def lowest_mode(matrix) -> tuple[float, np.ndarray]:
    """Lowest eigenvalue and its unit eigenvector (caller's order).

    For narrow bands, first by compiled inverse iteration about a shift just below it,
    checked by a Cholesky that nothing lies lower (:func:`.fast.lowest_eigenpair`: 60 us at
    117 unknowns, kd = 5, against 350 us for LAPACK's banded eigensolver, measured); where
    that does not converge or fails the check (nearly equal lowest eigenvalues), and for
    wide bands (where the written-out Cholesky is slower than LAPACK's), by LAPACK's banded
    eigensolver or shift-invert Lanczos. A matrix with an entry that is not finite has no
    eigenpair: NaN and a NaN vector (the caller's state is reported ``nonfinite``)."""
    band = matrix.band
    if band.shape[1] == 0:
        raise ValueError("lowest_mode of an empty matrix (no free DOFs)")
    if not np.isfinite(band).all():
        return math.nan, np.full(band.shape[1], math.nan)
    if band.shape[0] - 1 <= INVERSE_ITERATION_MAX_KD:
        value, vector, ok = fast.lowest_eigenpair(np.asfortranarray(band), INVERSE_ITERATIONS)
        if ok:
            return float(value), _from_band(vector, matrix.order)
    if band.shape[1] <= DIRECT_EIGEN_LIMIT:
        values, vectors = scipy.linalg.eig_banded(band, lower=True, select="i",
                                                  select_range=(0, 0), check_finite=False)
        value, vector = float(values[0]), vectors[:, 0]
    else:
        value, vector = _lowest_by_lanczos(band)
    return value, _from_band(vector, matrix.order)


def _below_lowest(band: np.ndarray):
    """A shift ``sigma`` below the lowest eigenvalue, within a factor of two of it where it
    is negative, and the Cholesky factor of ``A - sigma I``: bisection, in powers of two,
    on whether the shifted matrix factorises (each test costs one band Cholesky)."""
    factor, info = lapack.dpbtrf(band, lower=1)
    if info == 0:
        return 0.0, factor
    m, kd = band.shape[1], band.shape[0] - 1
    radius = np.zeros(m)  # Gershgorin: the off-diagonal absolute row sums
    for d in range(1, kd + 1):
        radius[:m - d] += np.abs(band[d, :m - d])
        radius[d:] += np.abs(band[d, :m - d])
    tiny = np.finfo(float).tiny
    high = max(float(np.max(radius - band[0])) * (1.0 + 1e-8), 2.0 ** 60 * tiny)
    low = max(high * 2.0 ** -60, tiny)  # not positive definite below (it failed at 0)
    best = None
    for _ in range(64):
        if not high > 2.0 * low:
            break
        mid = np.sqrt(low) * np.sqrt(high)
        if not low < mid < high:
            break
        shifted_band = band.copy()
        shifted_band[0] += mid
        factor, info = lapack.dpbtrf(shifted_band, lower=1)
        if info == 0:
            high, best = mid, factor
        else:
            low = mid
    if best is None:
        shifted_band = band.copy()
        shifted_band[0] += high
        best, _ = lapack.dpbtrf(shifted_band, lower=1)
    return -high, best


def _lowest_by_lanczos(band: np.ndarray) -> tuple[float, np.ndarray]:
    """The lowest eigenpair by shift-invert Lanczos (ARPACK, :func:`scipy.sparse.linalg.eigsh`)
    about a shift below it, the inverse applied by the band Cholesky; a fixed start vector
    keeps the result the same from run to run."""
    m = band.shape[1]
    sigma, factor = _below_lowest(band)

    def matvec(x):
        return scipy.linalg.blas.dsbmv(band.shape[0] - 1, 1.0, band, np.ravel(x), lower=1)

    def solve(x):
        return lapack.dpbtrs(factor, np.ravel(x), lower=1)[0]

    operator = scipy.sparse.linalg.LinearOperator((m, m), matvec=matvec, dtype=float)
    inverse = scipy.sparse.linalg.LinearOperator((m, m), matvec=solve, dtype=float)
    with np.errstate(under="ignore"):  # the converged Krylov vectors' tiny components
        values, vectors = scipy.sparse.linalg.eigsh(operator, k=1, sigma=sigma, which="LM",
                                                    OPinv=inverse, v0=np.ones(m), tol=0.0)
        vector = vectors[:, 0]
        return float(values[0]), vector / np.linalg.norm(vector)


def solve_indefinite(matrix, rhs: np.ndarray) -> np.ndarray | None:
    """Solve with a band matrix that need not be definite, nor symmetric where it carries
    an unsymmetric coupling (``matrix.coupling``, friction's: ``A = sym(band) + C``), by
    banded LU with partial pivoting; None when it is singular."""
    band, kd = matrix.band, matrix.band.shape[0] - 1
    coupling = getattr(matrix, "coupling", None)
    m = band.shape[1]
    full = np.zeros((2 * kd + 1, m)) if coupling is None else np.array(coupling)
    full[kd:] += band  # lower part: full[kd + i - j, j] = A[i, j]
    for d in range(1, kd + 1):  # upper part: full[kd - d, j + d] = A[j, j + d]
        full[kd - d, d:] += band[d, :m - d]
    try:
        x = scipy.linalg.solve_banded((kd, kd), full, _to_band(rhs, matrix.order),
                                      check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        return None
    return _from_band(x, matrix.order) if np.all(np.isfinite(x)) else None


def max_abs(matrix) -> float:
    """Largest absolute entry."""
    return float(np.abs(matrix.band).max(initial=0.0))
