"""Pseudo-arc-length continuation: the path parameter joins the unknowns.

A displacement-controlled path ``g_free(q(t)) = 0`` cannot pass a *fold* (a limit point,
where the path turns back in ``t``): beyond it there is no equilibrium at the next ``t``,
and the Newton solve of :func:`.newton.newton` either fails or jumps to a remote branch.
Keller's pseudo-arc-length method solves for ``(q_free, t)`` together, on the hyperplane
orthogonal to the path's secant at a distance ``ds`` from the last state,

.. math::

    g_{free}(q, t) = 0, \\qquad
    v_q \\cdot \\frac{q - q_p}{s} + v_t \\frac{t - t_p}{\\tau} = 0,

in scaled variables (``s`` the DOF scales, ``tau`` the parameter's scale, ``(v_q, v_t)`` the
unit secant, ``(q_p, t_p)`` the predictor), so the corrector passes folds, smooth or
non-smooth (a contact release), with the path's orientation carried by the secant.

Each corrector iteration solves the bordered system

.. math::

    \\begin{bmatrix} K & \\partial_t g \\\\ a^T & b \\end{bmatrix}
    \\begin{bmatrix} \\Delta q \\\\ \\Delta t \\end{bmatrix} = -
    \\begin{bmatrix} g \\\\ c \\end{bmatrix}

with the banded tangent ``K`` plus one border row and column, by a sparse LU
(:func:`scipy.sparse.linalg.splu`, O(m kd^2) for the band): the bordered matrix stays
regular at a fold, where ``K`` itself is singular, so no block elimination through a
singular ``K`` is needed. ``d g / d t`` (the coupling of the prescribed DOFs to the free
ones) comes from a central difference of the gradient along the prescription
(``prescribe(q, t +- h)``): exact for the probe spring (the gradient is linear in the
ghost DOF) and second order in ``h`` for the driven clamp.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from . import linalg
from .newton import MAX_STEP, _diagonal, _measures, scaled_residual
from .problem import Problem

__all__ = ["ArcResult", "bordered_solve", "corrector", "parameter_rate"]

#: corrector iterations before the arc step is cut (a corrector that converges at all
#: takes 2-5 near the path; more only spend solves before the cut that comes anyway:
#: 6 against 10 took 11 s against 16 s on a locked fig. 10-family design)
CORRECTOR_ITERATIONS = 6
#: corrector iterations between two evaluations of ``d g / d t`` (the coupling of the
#: prescribed DOF changes with the rotation of the elements it drives, slowly: a column
#: a few iterations old keeps the corrector's convergence, and each costs two gradients)
RATE_REFRESH = 3
#: central-difference step of ``d g / d t``, a fraction of the parameter's scale ``tau``
RATE_STEP = 1e-6


class ArcResult(NamedTuple):
    """One corrector solve: the state ``q`` (prescribed DOFs at ``t``), its parameter
    ``t``, ``evaluation`` at ``q``, whether it converged, the iterations it took, the
    largest scaled residual, and ``finite`` (False: a value stopped being finite)."""

    q: np.ndarray
    t: float
    evaluation: object
    converged: bool
    iterations: int
    residual: float
    finite: bool = True


def parameter_rate(problem: Problem, q: np.ndarray, t: float) -> np.ndarray:
    """``d g_free / d t`` at ``(q, t)``, (m,): the central difference of the gradient
    along the prescription, with step ``RATE_STEP tau``. (A forward difference from the
    corrector's own gradient saves an evaluation but was measured to lose the crushed-chord
    lock of ten close scales without limits: 915 states to the step budget instead of a
    jam; the stiff element's gradient is too curved in ``t`` for a one-sided difference.)"""
    h = RATE_STEP * problem.parameter_scale
    plus = problem.evaluate(problem.prescribe(q, t + h), False).gradient[problem.free]
    minus = problem.evaluate(problem.prescribe(q, t - h), False).gradient[problem.free]
    return (plus - minus) / (2.0 * h)


def _band_to_csc(tangent) -> scipy.sparse.csc_matrix:
    """The symmetric band in band order as a sparse (m, m) matrix."""
    band = tangent.band
    kd, m = band.shape[0] - 1, band.shape[1]
    rows, cols, values = [], [], []
    for d in range(kd + 1):
        j = np.arange(m - d)
        rows.append(j + d)
        cols.append(j)
        values.append(band[d, :m - d])
        if d:
            rows.append(j)
            cols.append(j + d)
            values.append(band[d, :m - d])
    return scipy.sparse.csc_matrix((np.concatenate(values),
                                    (np.concatenate(rows), np.concatenate(cols))),
                                   shape=(m, m))


def bordered_solve(tangent, column: np.ndarray, row: np.ndarray, corner: float,
                   rhs: np.ndarray, rhs_last: float):
    """Solve ``[[K, column], [row^T, corner]] [x; y] = [rhs; rhs_last]``, ``K`` the
    banded tangent, vectors in free-DOF order. Returns ``(x, y)``, or None where the
    bordered matrix is singular or a value is not finite.

    By block elimination on the banded LU of ``K`` (both right-hand sides in one LAPACK
    call): ``K z1 = rhs``, ``K z2 = column``, ``y = (rhs_last - row.z1) / (corner -
    row.z2)``, ``x = z1 - y z2``; near a fold ``K`` is ill-conditioned, but the errors of
    ``z1`` and ``z2`` lie along its null vector and cancel in ``x`` (Keller's bordering
    algorithm). Where ``K`` is singular to working precision (or the elimination's pivot
    vanishes) the bordered matrix is factorised whole (:func:`_bordered_sparse`)."""
    both = linalg.solve_indefinite(tangent, np.column_stack([rhs, column]))
    if both is not None:
        z1, z2 = both[:, 0], both[:, 1]
        pivot = corner - float(row @ z2)
        scale_ = abs(corner) + float(np.abs(row) @ np.abs(z2))
        if pivot != 0.0 and abs(pivot) > 1e-10 * scale_:
            y = (rhs_last - float(row @ z1)) / pivot
            x = z1 - y * z2
            if np.isfinite(x).all() and np.isfinite(y):
                return x, float(y)
    return _bordered_sparse(tangent, column, row, corner, rhs, rhs_last)


def _bordered_sparse(tangent, column, row, corner, rhs, rhs_last):
    """:func:`bordered_solve` by a sparse LU of the whole bordered matrix."""
    order = tangent.order
    perm = (lambda v: v) if order is None else (lambda v: v[order])
    m = tangent.band.shape[1]
    k = _band_to_csc(tangent)
    border_col = scipy.sparse.csc_matrix(perm(column).reshape(m, 1))
    border_row = scipy.sparse.csc_matrix(perm(row).reshape(1, m))
    matrix = scipy.sparse.bmat([[k, border_col], [border_row, [[corner]]]], format="csc")
    b = np.append(perm(rhs), rhs_last)
    if not (np.isfinite(matrix.data).all() and np.isfinite(b).all()):
        return None
    try:
        with np.errstate(all="ignore"):
            solution = scipy.sparse.linalg.splu(matrix).solve(b)
    except RuntimeError:  # "Factor is exactly singular"
        return None
    if not np.isfinite(solution).all():
        return None
    x = solution[:m]
    if order is not None:
        out = np.empty_like(x)
        out[order] = x
        x = out
    return x, float(solution[m])


def corrector(problem: Problem, q_pred: np.ndarray, t_pred: float,
              direction: tuple[np.ndarray, float], settings) -> ArcResult:
    """Newton on ``(q_free, t)`` from the predictor ``(q_pred, t_pred)`` on the hyperplane
    through it orthogonal to ``direction`` = ``(v_q, v_t)`` (scaled free DOFs, scaled
    parameter; a unit vector). Converged as :func:`.newton.newton` judges a state: its
    scaled residual within tolerance (or round-off, judged with its own tangent) and the
    scaled step from it within the increment tolerance."""
    free, scale = problem.free, problem.scale
    s_free = scale[free]
    tau = problem.parameter_scale
    v_q, v_t = direction
    row, corner = v_q / s_free, v_t / tau
    q, t = problem.prescribe(q_pred, t_pred), float(t_pred)
    tolerance = settings.residual_tolerance
    residual = np.inf
    iterations = min(settings.max_iterations, CORRECTOR_ITERATIONS)
    ev = problem.evaluate(q, True)
    with np.errstate(all="ignore"):
        for iteration in range(iterations + 1):
            level, residual, _ = _measures(ev.gradient, problem.is_free, free, scale,
                                           problem.energy_scale, q, _NO_DIAGONAL, tolerance)
            if not (np.isfinite(residual) and np.isfinite(ev.energy)):
                return ArcResult(q, t, ev, False, iteration, residual, finite=False)
            if iteration == iterations:
                break
            gap = float(row @ (q[free] - q_pred[free]) + corner * (t - t_pred))
            if iteration % RATE_REFRESH == 0:  # the border column changes slowly
                rate = parameter_rate(problem, q, t)
            solved = bordered_solve(ev.tangent, rate, row, corner, -ev.gradient[free], -gap)
            if solved is None:
                return ArcResult(q, t, ev, False, iteration, residual,
                                 finite=bool(np.isfinite(ev.tangent.band).all()))
            dq, dt = solved
            size = max(float(np.abs(dq / s_free).max(initial=0.0)), abs(dt) / tau)
            _, _, within = _measures(ev.gradient, problem.is_free, free, scale,
                                     problem.energy_scale, q, _diagonal(ev.tangent), tolerance)
            if within and size <= settings.increment_tolerance:
                return ArcResult(q, t, ev, True, iteration, residual)
            if size > MAX_STEP:  # a near-singular bordered matrix: keep the step physical
                dq, dt = dq * (MAX_STEP / size), dt * (MAX_STEP / size)
            q, t, ev = _backtrack(problem, q, t, dq, dt, residual, level, settings)
    return ArcResult(q, t, ev, False, iterations, residual)


def _backtrack(problem, q, t, dq, dt, residual, level, settings):
    """The corrector's step, halved (up to :data:`BACKTRACKS` times) while it blows the
    scaled residual up by more than :data:`BLOW_UP` (a stiff contact met within the step:
    its full Newton step lands deep in a penetration); else the full step, as Newton
    takes it (the residual of a converging Newton iteration need not fall monotonically
    in the largest component). The residual is the merit (the bordered system is not an
    energy minimisation). Returns ``(q, t, evaluation)``: each trial is evaluated with
    its tangent, which the corrector's next iteration needs at the accepted one (a trial
    is seldom rejected, so this saves an evaluation per iteration)."""
    free = problem.free
    step, best = 1.0, None
    for _ in range(BACKTRACKS + 1):
        trial = q.copy()
        trial[free] += step * dq
        trial = problem.prescribe(trial, t + step * dt)
        ev = problem.evaluate(trial, True)
        value = scaled_residual(ev.gradient, free, problem.scale, level)
        if np.isfinite(value) and value <= BLOW_UP * residual:
            return trial, t + step * dt, ev
        if np.isfinite(value) and (best is None or value < best[0]):
            best = (value, trial, t + step * dt, ev)
        step *= 0.5
    if best is None:
        trial = q.copy()
        trial[free] += dq
        trial = problem.prescribe(trial, t + dt)
        return trial, t + dt, problem.evaluate(trial, True)
    return best[1], best[2], best[3]


#: a corrector step is cut where it multiplies the scaled residual by more than this...
BLOW_UP = 4.0
#: ...at most this many times
BACKTRACKS = 4


_NO_DIAGONAL = np.zeros(0)
