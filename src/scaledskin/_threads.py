"""BLAS threads under control: the numerical core runs its BLAS single-threaded.

The tangents are small and banded: a multi-threaded BLAS spends far more time waking and
synchronising threads than computing (measured on 2 cores: a dense Cholesky of 141 unknowns
took 24 ms with OpenBLAS's 2 threads against 0.17 ms with one). Parallelism comes from
processes instead (``scaledskin reproduce``, sweeps), which a threaded BLAS would
oversubscribe. So importing the numerical core limits the BLAS of this process to
``SCALEDSKIN_BLAS_THREADS`` threads (default 1; ``0`` leaves the libraries' own setting),
and :func:`set_blas_threads` changes it at run time.
"""

from __future__ import annotations

import os

# threadpoolctl limits the libraries already loaded: load numpy's and scipy's BLAS first
import numpy  # noqa: F401
import scipy.linalg  # noqa: F401
from threadpoolctl import threadpool_limits

__all__ = ["DEFAULT_BLAS_THREADS", "blas_threads_from_environment", "set_blas_threads"]

DEFAULT_BLAS_THREADS = 1


def blas_threads_from_environment() -> int:
    """``SCALEDSKIN_BLAS_THREADS`` as an int (default 1); a clear error if it is not one."""
    raw = os.environ.get("SCALEDSKIN_BLAS_THREADS", str(DEFAULT_BLAS_THREADS)).strip()
    try:
        value = int(raw)
    except ValueError:
        raise ValueError(f"SCALEDSKIN_BLAS_THREADS = {raw!r} must be a whole number of "
                         "threads (0: leave the BLAS library's own setting)") from None
    if value < 0:
        raise ValueError(f"SCALEDSKIN_BLAS_THREADS = {value} must be 0 or more")
    return value


_LIMITS: list = []  # the limiters applied, the first remembers the libraries' own setting


def set_blas_threads(threads: int | None) -> None:
    """Limit the BLAS libraries loaded in this process to ``threads`` threads; None or 0
    gives them back their own setting."""
    if threads:
        _LIMITS.append(threadpool_limits(limits=int(threads), user_api="blas"))
    else:
        while _LIMITS:
            _LIMITS.pop().restore_original_limits()


set_blas_threads(blas_threads_from_environment())
