"""The tangent on the free DOFs, assembled into a symmetric band.

DOFs are numbered along the membrane, so beams and bonds couple only near neighbours: the
free-free tangent is banded (half bandwidth 5 for a bare strip). It is stored in LAPACK's
lower band form, ``band[i - j, j] = H[order[i], order[j]]`` for ``0 <= i - j <= kd``, over
the free DOFs permuted by ``order``. A :class:`TangentLayout` is the permutation and the
half bandwidth; the solver (:mod:`scaledskin.solve.linalg`) only sees :class:`BandedTangent`.

Contact between two bodies couples their DOFs wherever they sit in the numbering. Between
neighbouring bodies that widens the band to about one free segment; between distant ones
(a deep fold) the natural order would densify it, so a layout is chosen per set of touching
body pairs: the natural order, or a reverse Cuthill-McKee order of the DOF blocks
(``scipy.sparse.csgraph``) when that gives a narrower band. Layouts are cached per pair set.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse
from numba import njit
from scipy.sparse.csgraph import reverse_cuthill_mckee

__all__ = ["BandedTangent", "LayoutCache", "TangentLayout", "add_coupling", "add_terms"]


@dataclass(frozen=True, eq=False)
class BandedTangent:
    """A symmetric matrix on the free DOFs in lower band storage, and any unsymmetric
    correction beside it (friction's, :mod:`.friction`).

    ``band`` (kd + 1, m); ``order`` (m,) the free-DOF index (into the model's ``free_dofs``)
    stored at each band position, or ``None`` for the identity; ``coupling`` None, or
    (2 kd + 1, m) a general band matrix ``C`` in LAPACK's ``gbsv`` layout,
    ``coupling[kd + i - j, j] = C[i, j]``: the whole matrix is ``sym(band) + C``, and
    ``band`` alone is what the stability tests read.
    """

    band: np.ndarray
    order: np.ndarray | None = None
    coupling: np.ndarray | None = None

    @property
    def size(self) -> int:
        return self.band.shape[1]

    def to_dense(self) -> np.ndarray:
        """The (m, m) matrix in free-DOF order (tests and diagnostics)."""
        m, kd = self.size, self.band.shape[0] - 1
        dense = np.zeros((m, m))
        for d in range(kd + 1):
            idx = np.arange(m - d)
            dense[idx + d, idx] = self.band[d, :m - d]
            dense[idx, idx + d] = self.band[d, :m - d]
            if self.coupling is not None:
                dense[idx + d, idx] += self.coupling[kd + d, :m - d]
                if d:
                    dense[idx, idx + d] += self.coupling[kd - d, d:]
        if self.order is None:
            return dense
        out = np.empty_like(dense)
        out[np.ix_(self.order, self.order)] = dense
        return out


@dataclass(frozen=True, eq=False)
class TangentLayout:
    """Band positions of the DOFs: ``position`` (n_dof,) int, -1 for prescribed DOFs;
    ``order`` as in :class:`BandedTangent`; ``kd`` the half bandwidth."""

    position: np.ndarray
    order: np.ndarray | None
    kd: int
    size: int = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "size", int((self.position >= 0).sum()))

    def empty(self) -> np.ndarray:
        """A zero band (kd + 1, m), Fortran-ordered as LAPACK takes it."""
        return np.zeros((self.kd + 1, self.size), order="F")


def _span(position: np.ndarray, dofs: np.ndarray) -> int:
    """Largest band distance between two free DOFs of one element."""
    if dofs.size == 0:
        return 0
    p = position[dofs]
    hi = p.max(axis=1)
    lo = np.where(p < 0, np.iinfo(np.int64).max, p).min(axis=1)
    spans = np.where(hi >= 0, hi - lo, 0)
    return int(max(spans.max(initial=0), 0))


def _natural(free: np.ndarray, n_dof: int) -> np.ndarray:
    position = np.full(n_dof, -1, dtype=np.int64)
    position[free] = np.arange(len(free))
    return position


def _rcm(free: np.ndarray, n_dof: int,
         dof_maps: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Reverse Cuthill-McKee order of the free DOFs, by 3-DOF blocks (a node or a body)."""
    blocks = n_dof // 3 + 1
    rows, cols = [], []
    for dofs in dof_maps:
        b = dofs // 3
        rows.append(np.repeat(b, b.shape[1], axis=1).ravel())
        cols.append(np.tile(b, (1, b.shape[1])).ravel())
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    graph = scipy.sparse.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(blocks, blocks))
    block_order = reverse_cuthill_mckee(graph, symmetric_mode=True)
    rank = np.empty(blocks, dtype=np.int64)
    rank[block_order] = np.arange(blocks)
    free_rank = rank[free // 3] * 3 + free % 3
    order = np.argsort(free_rank, kind="stable")  # free indices in band order
    position = np.full(n_dof, -1, dtype=np.int64)
    position[free[order]] = np.arange(len(free))
    return position, order


class LayoutCache:
    """Layouts of one model, per set of extra (contact) couplings; see the module docstring.

    A small mutable cache shared by every evaluation of a model: it changes no result, only
    which band layout is reused.
    """

    def __init__(self, free: np.ndarray, n_dof: int, fixed_maps: list[np.ndarray]):
        self.free, self.n_dof, self.fixed_maps = free, n_dof, fixed_maps
        position = _natural(free, n_dof)
        kd = max((_span(position, d) for d in fixed_maps), default=0)
        self.base = TangentLayout(position, None, kd)
        self._cache: dict[bytes, TangentLayout] = {}

    def layout(self, extra: np.ndarray | None) -> TangentLayout:
        """The layout for the fixed elements plus the (k, 6) DOF maps in ``extra``."""
        if extra is None or len(extra) == 0:
            return self.base
        key = np.ascontiguousarray(extra).tobytes()
        found = self._cache.get(key)
        if found is None:  # the spans only on a miss: a hit costs the key alone
            natural_kd = max(self.base.kd, _span(self.base.position, extra))
            position, order = _rcm(self.free, self.n_dof, self.fixed_maps + [extra])
            kd = max(_span(position, d) for d in self.fixed_maps + [extra])
            found = (TangentLayout(position, order, kd) if kd < natural_kd
                     else TangentLayout(self.base.position, None, natural_kd))
            if len(self._cache) > 512:
                self._cache.clear()
            self._cache[key] = found
        return found


@njit(cache=True, error_model="numpy")
def add_terms(dofs, g_e, h_e, position, gradient, band):
    """Scatter element gradients into ``gradient`` (n_dof,) and, when ``h_e`` is not empty,
    the free-free Hessian entries into the lower ``band`` (kd + 1, m)."""
    n_e, k = dofs.shape
    kd = band.shape[0] - 1
    for e in range(n_e):
        for a in range(k):
            gradient[dofs[e, a]] += g_e[e, a]
    if h_e.shape[1] == 0:
        return
    for e in range(n_e):
        for a in range(k):
            pa = position[dofs[e, a]]
            if pa < 0:
                continue
            for b in range(k):
                pb = position[dofs[e, b]]
                if pb < 0 or pb > pa:
                    continue
                if pa - pb > kd:
                    raise ValueError("element coupling outside the tangent's band")
                band[pa - pb, pb] += h_e[e, a, b]


@njit(cache=True, error_model="numpy")
def add_coupling(dofs, c_e, position, coupling):
    """Scatter general element matrices ``c_e`` (n_e, k, k) into the band ``coupling``
    (2 kd + 1, m) of :class:`BandedTangent` (``coupling[kd + pa - pb, pb] += C[a, b]``)."""
    n_e, k = dofs.shape
    kd = (coupling.shape[0] - 1) // 2
    for e in range(n_e):
        for a in range(k):
            pa = position[dofs[e, a]]
            if pa < 0:
                continue
            for b in range(k):
                pb = position[dofs[e, b]]
                if pb < 0:
                    continue
                if abs(pa - pb) > kd:
                    raise ValueError("element coupling outside the tangent's band")
                coupling[kd + pa - pb, pb] += c_e[e, a, b]
