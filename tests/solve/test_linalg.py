"""The band linear algebra of :mod:`scaledskin.solve.linalg` and :mod:`scaledskin.solve.fast`
against dense numpy linear algebra on random symmetric band matrices.

Every expected value comes from a dense matrix built here, entry by entry, from the same
random numbers that fill the band (never from the band storage's own ``to_dense``), and
numpy's dense routines (``eigvalsh``, ``eigh``, ``solve``, ``cholesky``).
"""

import numpy as np
import pytest

from scaledskin.model.tangent import BandedTangent
from scaledskin.solve import fast, linalg

pytestmark = pytest.mark.unit


def _random_pair(seed, m, kd, diagonal=0.0, permute=False):
    """A random symmetric band matrix: (dense matrix in the caller's order, BandedTangent).

    The dense matrix is filled first, in band order ``B[i, j]`` with ``|i - j| <= kd``; the
    band then stores ``band[i - j, j] = B[i, j]`` and the caller's matrix is
    ``H[order[i], order[j]] = B[i, j]``.
    """
    rng = np.random.default_rng(seed)
    b = np.zeros((m, m))
    for i in range(m):
        for j in range(max(0, i - kd), i + 1):
            b[i, j] = b[j, i] = rng.uniform(-1.0, 1.0)
    b[np.diag_indices(m)] += diagonal
    band = np.zeros((kd + 1, m), order="F")
    for j in range(m):
        for i in range(j, min(m, j + kd + 1)):
            band[i - j, j] = b[i, j]
    order = rng.permutation(m) if permute else None
    if order is None:
        return b, BandedTangent(band)
    h = np.zeros((m, m))
    for i in range(m):
        for j in range(m):
            h[order[i], order[j]] = b[i, j]
    assert not np.array_equal(order, np.arange(m))
    return h, BandedTangent(band, order)


def _shifted_to(seed, m, kd, margin, permute=False):
    """A random band matrix whose lowest eigenvalue (dense eigvalsh) is ``margin``."""
    h, _ = _random_pair(seed, m, kd, permute=permute)
    lowest = np.linalg.eigvalsh(h)[0]
    return _random_pair(seed, m, kd, diagonal=margin - lowest, permute=permute)


@pytest.mark.parametrize("permute", [False, True])
@pytest.mark.parametrize("seed", range(6))
def test_cholesky_succeeds_iff_positive_definite(seed, permute):
    # margins of either sign, well away from zero, so round-off cannot flip the verdict
    for margin in (-0.5, -1e-3, 1e-3, 0.7):
        h, tangent = _shifted_to(seed, 12, 3, margin, permute)
        definite = np.linalg.eigvalsh(h)[0] > 0.0
        assert (linalg.cholesky(tangent) is not None) == definite


@pytest.mark.parametrize("permute", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_cholesky_solve_matches_dense_solve(seed, permute):
    h, tangent = _shifted_to(seed, 15, 4, 0.3, permute)
    rhs = np.random.default_rng(100 + seed).normal(size=15)
    factor = linalg.cholesky(tangent)
    assert factor is not None
    np.testing.assert_allclose(factor.solve(rhs), np.linalg.solve(h, rhs), rtol=1e-10,
                               atol=1e-12)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("where", ["diagonal", "off_diagonal", "last"])
def test_cholesky_of_non_finite_matrix_is_none(value, where):
    _, tangent = _shifted_to(3, 10, 2, 1.0)
    band = np.array(tangent.band, order="F")
    position = {"diagonal": (0, 4), "off_diagonal": (1, 4), "last": (0, 9)}[where]
    band[position] = value  # a definite matrix (margin 1), but for one non-finite entry
    assert linalg.cholesky(BandedTangent(band)) is None


@pytest.mark.parametrize("value", [np.nan, np.inf])
@pytest.mark.parametrize("kd", [2, 12])  # the compiled path and LAPACK's
def test_lowest_mode_of_a_non_finite_matrix_is_nan_not_an_error(value, kd):
    _, tangent = _shifted_to(3, 30, kd, 1.0)
    band = np.array(tangent.band, order="F")
    band[0, 4] = value  # an inf in the tangent made LAPACK's eigensolver raise ValueError
    lowest, vector = linalg.lowest_mode(BandedTangent(band))
    assert np.isnan(lowest) and np.isnan(vector).all() and vector.shape == (30,)


@pytest.mark.parametrize("permute", [False, True])
def test_shifted_matches_dense_shift(permute):
    h, tangent = _random_pair(7, 11, 3, permute=permute)
    out = linalg.shifted(tangent, 2.5)
    dense = _dense_of(out)
    np.testing.assert_allclose(dense, h + 2.5 * np.eye(11), rtol=0, atol=1e-15)
    # the input is left alone
    np.testing.assert_array_equal(_dense_of(tangent), h)


@pytest.mark.parametrize("permute", [False, True])
def test_scaled_matches_dense_dad(permute):
    h, tangent = _random_pair(8, 11, 3, permute=permute)
    scale = np.random.default_rng(9).uniform(0.5, 3.0, size=11)
    out = linalg.scaled(tangent, scale)
    d = np.diag(scale)
    np.testing.assert_allclose(_dense_of(out), d @ h @ d, rtol=1e-14, atol=1e-15)
    np.testing.assert_array_equal(_dense_of(tangent), h)


@pytest.mark.parametrize("permute", [False, True])
def test_solve_indefinite_matches_dense_solve(permute):
    h, tangent = _shifted_to(10, 14, 3, -0.8, permute)
    eigenvalues = np.linalg.eigvalsh(h)
    assert eigenvalues[0] < 0 < eigenvalues[-1]  # indefinite
    assert np.abs(eigenvalues).min() > 1e-3  # and well conditioned
    rhs = np.random.default_rng(11).normal(size=14)
    x = linalg.solve_indefinite(tangent, rhs)
    np.testing.assert_allclose(x, np.linalg.solve(h, rhs), rtol=1e-9, atol=1e-12)


def test_solve_indefinite_singular_is_none():
    # a zero matrix is singular whatever the pivoting
    tangent = BandedTangent(np.zeros((3, 8), order="F"))
    assert linalg.solve_indefinite(tangent, np.ones(8)) is None


def _dense_of(matrix):
    """Dense matrix in the caller's order from a lower band (independent of to_dense)."""
    band, order = matrix.band, matrix.order
    kd, m = band.shape[0] - 1, band.shape[1]
    order = np.arange(m) if order is None else order
    h = np.zeros((m, m))
    for j in range(m):
        for i in range(j, min(m, j + kd + 1)):
            h[order[i], order[j]] = h[order[j], order[i]] = band[i - j, j]
    return h


def _isolated_lowest(seed, m, kd, lowest, permute):
    """A band matrix with a clearly isolated lowest eigenvalue near ``lowest``: a random
    band with eigenvalues in about [1, 1 + 2 (2 kd + 1)], one diagonal entry pulled down."""
    rng = np.random.default_rng(seed)
    h, tangent = _random_pair(seed, m, kd, diagonal=1.0 + (2 * kd + 1), permute=permute)
    k = int(rng.integers(m))
    band = np.array(tangent.band, order="F")
    band[0, k] = lowest
    out = BandedTangent(band, tangent.order)
    return _dense_of(out), out


@pytest.mark.parametrize("path", ["inverse iteration", "library"])
@pytest.mark.parametrize("permute", [False, True])
@pytest.mark.parametrize("lowest", [-3.0, 0.5])  # indefinite and definite
@pytest.mark.parametrize("m", [40, linalg.DIRECT_EIGEN_LIMIT, linalg.DIRECT_EIGEN_LIMIT + 1,
                               300])  # library: LAPACK banded path, then shift-invert Lanczos
def test_lowest_mode_matches_dense_eigh(m, lowest, permute, path, monkeypatch):
    if path == "library":  # no band is narrow enough for the inverse iteration
        monkeypatch.setattr(linalg, "INVERSE_ITERATION_MAX_KD", -1)
    h, tangent = _isolated_lowest(20 + m, m, 4, lowest, permute)
    values, vectors = np.linalg.eigh(h)
    assert values[1] - values[0] > 0.1 * abs(values[0])  # an isolated lowest mode
    assert (values[0] < 0) == (lowest < 0)
    value, vector = linalg.lowest_mode(tangent)
    assert value == pytest.approx(values[0], rel=1e-12)
    assert np.linalg.norm(vector) == pytest.approx(1.0, rel=1e-12)
    reference = vectors[:, 0] * np.sign(vectors[:, 0] @ vector)  # up to sign
    np.testing.assert_allclose(vector, reference, rtol=0, atol=1e-9)
    # the residual of the eigenpair, in the caller's order
    assert np.linalg.norm(h @ vector - value * vector) <= 1e-10 * np.abs(values).max()


@pytest.mark.parametrize("m", [60, 300])
def test_nearly_equal_lowest_eigenvalues_fall_back_to_the_library(m):
    """Two lowest eigenvalues 1e-9 apart: inverse iteration cannot separate them within its
    iterations and says so; lowest_mode still returns the lowest (numpy's eigvalsh)."""
    rng = np.random.default_rng(m)
    diagonal = rng.uniform(2.0, 3.0, m)
    diagonal[[3, m // 2]] = [-1.0, -1.0 + 1e-9]
    band = np.zeros((3, m), order="F")
    band[0] = diagonal
    band[2, :m - 2] = 1e-6 * rng.normal(size=m - 2)  # a weak coupling, kd = 2
    tangent = BandedTangent(band)
    *_, ok = fast.lowest_eigenpair(band, linalg.INVERSE_ITERATIONS)
    assert not ok
    value, vector = linalg.lowest_mode(tangent)
    dense = _dense_of(tangent)
    assert value == pytest.approx(np.linalg.eigvalsh(dense)[0], rel=1e-12)
    assert np.linalg.norm(dense @ vector - value * vector) <= 1e-9


@pytest.mark.parametrize("m", [50, 400])
def test_lowest_mode_is_deterministic(m):
    _, tangent = _isolated_lowest(5, m, 3, -1.0, True)
    v1, x1 = linalg.lowest_mode(tangent)
    v2, x2 = linalg.lowest_mode(tangent)
    assert v1 == v2
    np.testing.assert_array_equal(x1, x2)


@pytest.mark.parametrize("seed", range(4))
def test_fast_band_cholesky_solve_matches_dense(seed):
    h, tangent = _shifted_to(30 + seed, 17, 5, 0.2)
    factor = np.array(tangent.band, order="F")
    assert fast.band_cholesky(factor) == 0
    # the factor is the band of numpy's dense lower Cholesky factor
    dense_l = np.linalg.cholesky(h)
    for j in range(17):
        for i in range(j, min(17, j + 6)):
            assert factor[i - j, j] == pytest.approx(dense_l[i, j], rel=1e-10, abs=1e-12)
    rhs = np.random.default_rng(seed).normal(size=17)
    np.testing.assert_allclose(fast.band_solve(factor, rhs), np.linalg.solve(h, rhs),
                               rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_fast_band_cholesky_reports_indefinite(seed):
    h, tangent = _shifted_to(40 + seed, 17, 5, -0.2)
    assert np.linalg.eigvalsh(h)[0] < 0
    factor = np.array(tangent.band, order="F")
    column = fast.band_cholesky(factor)
    assert 1 <= column <= 17
    # the first failing pivot is where a leading principal minor stops being positive
    minors = [np.linalg.eigvalsh(h[:k, :k])[0] for k in range(1, 18)]
    assert column == 1 + next(k for k, v in enumerate(minors) if v <= 0)


def test_fast_band_cholesky_reports_nan():
    _, tangent = _shifted_to(50, 9, 2, 1.0)
    factor = np.array(tangent.band, order="F")
    factor[0, 3] = np.nan
    assert fast.band_cholesky(factor) == 4


@pytest.mark.parametrize("diagonal", [[1.0, 0.0], [0.0], [-1e-160], [1e-160], [2.0, 1e-300],
                                      [0.0, 0.0, 0.0]])
@pytest.mark.parametrize("kd", [0, 1, 13])  # 13: wider than the inverse iteration's limit
def test_lowest_mode_of_singular_and_tiny_matrices_terminates(diagonal, kd):
    """The brackets bisect in powers of two: near zero they must stop at the smallest
    normal number, not underflow to a shift of 0 for ever (a review found that loop). The
    eigenvalues of a diagonal matrix are its entries."""
    m = len(diagonal)
    band = np.zeros((kd + 1, m), order="F")
    band[0] = diagonal
    value, vector = linalg.lowest_mode(BandedTangent(band))
    assert value == pytest.approx(min(diagonal), abs=1e-12)
    assert np.linalg.norm(vector) == pytest.approx(1.0)


def test_lowest_eigenpair_of_an_empty_band_is_not_ok_and_lowest_mode_says_why():
    band = np.zeros((3, 0), order="F")
    *_, ok = fast.lowest_eigenpair(band, linalg.INVERSE_ITERATIONS)
    assert not ok
    with pytest.raises(ValueError, match="no free DOFs"):
        linalg.lowest_mode(BandedTangent(band))


def test_lanczos_path_terminates_on_a_singular_matrix():
    """200 unknowns, kd = 13 (the shift-invert Lanczos path): the identity with one zero on
    its diagonal, whose lowest eigenvalue is 0 (the reviewer's hanging case)."""
    m, kd = 200, 13
    band = np.zeros((kd + 1, m), order="F")
    band[0] = 1.0
    band[0, 57] = 0.0
    value, vector = linalg.lowest_mode(BandedTangent(band))
    assert value == pytest.approx(0.0, abs=1e-12)
    assert abs(vector[57]) == pytest.approx(1.0, rel=1e-9)
