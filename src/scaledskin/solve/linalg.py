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

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.linalg import lapack

from .. import _threads  # noqa: F401  (single-threaded BLAS for the core, see _threads)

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


def lowest_mode(matrix) -> tuple[float, np.ndarray]:
    """Lowest eigenvalue and its unit eigenvector (caller's order)."""
    values, vectors = scipy.linalg.eig_banded(matrix.band, lower=True, select="i",
                                              select_range=(0, 0), check_finite=False)
    return float(values[0]), _from_band(vectors[:, 0], matrix.order)


def solve_indefinite(matrix, rhs: np.ndarray) -> np.ndarray | None:
    """Solve with a symmetric band matrix that need not be definite (banded LU with
    partial pivoting); None when it is singular."""
    band, kd = matrix.band, matrix.band.shape[0] - 1
    m = band.shape[1]
    full = np.zeros((2 * kd + 1, m))
    full[kd:] = band  # lower part: full[kd + i - j, j] = A[i, j]
    for d in range(1, kd + 1):  # upper part: full[kd - d, j + d] = A[j, j + d]
        full[kd - d, d:] = band[d, :m - d]
    try:
        x = scipy.linalg.solve_banded((kd, kd), full, _to_band(rhs, matrix.order),
                                      check_finite=False)
    except (np.linalg.LinAlgError, ValueError):
        return None
    return _from_band(x, matrix.order) if np.all(np.isfinite(x)) else None


def max_abs(matrix) -> float:
    """Largest absolute entry."""
    return float(np.abs(matrix.band).max(initial=0.0))
