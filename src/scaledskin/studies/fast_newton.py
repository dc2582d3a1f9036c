"""The Newton solve compiled whole, for a model whose potential is compiled.

:func:`scaledskin.solve.newton.newton` is the reference: :func:`newton_kernel` runs exactly
its iteration (the same direction, step cap, energy-only Armijo line search with its
round-off rule, measures and convergence test) in one compiled call on the model's
compiled potential (:mod:`scaledskin.model.compiled`), so a path step costs one call
instead of a dozen Python-level calls per iteration. It covers the common case only and
*hands the step back* (the Python Newton then solves it from the same start) as soon as it
meets anything else: an indefinite tangent without the stability check, or one whose
lowest eigenpair the compiled inverse iteration does not find (where the Python Newton
turns to LAPACK), a step that does not descend, a non-finite value, or an active contact
(whose couplings change the tangent's layout). An indefinite tangent with the stability
check takes the shifted step of :func:`~scaledskin.solve.newton.shifted_step` here
too. So every result is the Python Newton's, to round-off (tested).

It lives here, where the model and the solver meet, because it calls both directly:
numba caches compiled code on disk only for functions that call other compiled functions
by name, not for functions handed in as arguments.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..model.compiled import potential_energy, potential_terms
from ..solve.fast import (
    CONVERGED,
    HANDOVER,
    NOT_CONVERGED,
    band_cholesky,
    band_solve,
    lowest_eigenpair,
)
from ..solve.linalg import INVERSE_ITERATION_MAX_KD, INVERSE_ITERATIONS
from ..solve.newton import MAX_STEP, NewtonResult, _measures, scaled_residual

__all__ = ["CompiledNewton", "newton_kernel"]


@njit(cache=True, error_model="numpy")
def _evaluate(data, q, n, kd, m):
    gradient = np.zeros(n)
    band = np.zeros((m, kd + 1)).T  # Fortran order, as the Python path stores it
    parts = potential_terms(data, q, gradient, band)
    return parts, gradient, band


@njit(cache=True, error_model="numpy")
def _shifted_step(band, rhs, s):
    """:func:`scaledskin.solve.newton.shifted_step` on the tangent scaled by ``s`` (the
    free DOFs' scales), with the step scaled back: ``s (S A S + mu I)^-1 (s rhs)``, ``mu =
    1.5 |lambda_min| + 1e-12 max |S A S|``. An empty array where the Python path would take
    another route (a non-finite or wide band, an eigenpair the compiled inverse iteration
    does not find, a shifted matrix that does not factorise)."""
    kd1, n = band.shape
    empty = np.zeros(0)
    if kd1 - 1 > INVERSE_ITERATION_MAX_KD:
        return empty
    scaled = np.empty((n, kd1)).T
    biggest = 0.0
    for d in range(kd1):
        for j in range(n):  # the band's unused corner (j >= n - d) is copied as it is
            value = band[d, j] * (s[j + d] * s[j]) if j < n - d else band[d, j]
            if not np.isfinite(value):
                return empty
            biggest = max(biggest, abs(value))
            scaled[d, j] = value
    lowest, _, ok = lowest_eigenpair(scaled, INVERSE_ITERATIONS)
    if not ok:
        return empty
    shift = 1.5 * abs(lowest) + 1e-12 * biggest
    for j in range(n):
        scaled[0, j] += shift
    if band_cholesky(scaled) != 0:
        return empty
    step = band_solve(scaled, rhs * s)
    return s * step


@njit(cache=True, error_model="numpy")
def newton_kernel(data, q0, free, is_free, scale, energy_scale, kd, m,
                  tolerance, increment_tolerance, max_iterations, line_search_steps,
                  max_step, descend):
    """One Newton solve; see the module docstring. Returns ``(code, q, parts, gradient,
    band, iterations, residual, definite, started_unstable)`` with ``code`` one of
    :data:`CONVERGED`, :data:`NOT_CONVERGED`, :data:`HANDOVER` and ``definite`` -1 (no
    factorisation), 0 or 1. ``descend``: shift an indefinite tangent (the Python Newton's
    ``stability_check``); without it an indefinite tangent is handed back."""
    n = q0.shape[0]
    empty = np.zeros(0)
    q = q0.copy()
    parts, gradient, band = _evaluate(data, q, n, kd, m)
    if parts[2] > 0.0:
        return HANDOVER, q, parts, gradient, band, 0, np.inf, -1, False
    total = parts[0] + parts[1]
    level, residual, within = _measures(gradient, is_free, free, scale, energy_scale, q,
                                        empty, tolerance)
    definite, started_unstable = -1, False
    s_free = scale[free]
    for iteration in range(max_iterations + 1):
        if not (np.isfinite(residual) and np.isfinite(total)):
            return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
        if iteration == max_iterations:
            break
        if iteration == 0 and residual <= 1e-3 * tolerance:
            return CONVERGED, q, parts, gradient, band, 0, residual, -1, False
        factor = np.empty((m, kd + 1)).T  # a Fortran-ordered copy
        factor[:, :] = band
        if band_cholesky(factor) == 0:
            definite = 1
            dq = band_solve(factor, -gradient[free])
        else:
            definite = 0
            started_unstable = started_unstable or iteration == 0
            dq = _shifted_step(band, -gradient[free], s_free) if descend else empty
            if dq.shape[0] == 0:  # no shift found, or no descent asked: the Python path
                return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
        size = 0.0
        for k in range(dq.shape[0]):
            if not np.isfinite(dq[k]):
                return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
            size = max(size, abs(dq[k] / s_free[k]))
        # converged at q: its residual (judged with its own tangent) and the step from it
        _, _, within = _measures(gradient, is_free, free, scale, energy_scale, q, band[0],
                                 tolerance)
        if within and size <= increment_tolerance:
            return (CONVERGED, q, parts, gradient, band, iteration, residual, definite,
                    started_unstable)
        if size > max_step:  # a near-singular tangent: keep the step physical
            dq *= max_step / size
        slope = 0.0
        for k in range(dq.shape[0]):
            slope += gradient[free[k]] * dq[k]
        if not slope < 0.0:
            return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
        # energy-only Armijo line search, as newton._line_search
        step, best_energy, best_step = 1.0, np.inf, -1.0
        found, evaluated = False, False
        trial = q
        for _ in range(line_search_steps):
            trial = q.copy()
            for k in range(dq.shape[0]):
                trial[free[k]] += step * dq[k]
            e = potential_energy(data, trial)
            if np.isfinite(e) and e <= total + 1e-4 * step * slope:
                found = True
                break
            if np.isfinite(e) and e < best_energy:
                best_energy, best_step = e, step
            noise = 1e-12 * (abs(total) + abs(e)) + 1e-300
            if np.isfinite(e) and e - total <= noise:
                t_parts, t_gradient, t_band = _evaluate(data, trial, n, kd, m)
                if t_parts[2] > 0.0:
                    return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
                if scaled_residual(t_gradient, free, scale, level) < residual:
                    found, evaluated = True, True
                    parts, gradient, band = t_parts, t_gradient, t_band
                    break
            step *= 0.5
        if not found:
            if best_step < 0.0:
                step = 0.0
                trial = q.copy()
            else:
                step = best_step
                trial = q.copy()
                for k in range(dq.shape[0]):
                    trial[free[k]] += step * dq[k]
        q = trial
        if not evaluated:
            parts, gradient, band = _evaluate(data, q, n, kd, m)
        if parts[2] > 0.0:
            return (HANDOVER, q, parts, gradient, band, iteration, residual, definite,
                        started_unstable)
        total = parts[0] + parts[1]
        level, residual, within = _measures(gradient, is_free, free, scale, energy_scale, q,
                                            empty, tolerance)
    return (NOT_CONVERGED, q, parts, gradient, band, max_iterations, residual, definite,
            started_unstable)



@dataclass(frozen=True, eq=False)
class CompiledNewton:
    """The compiled solve of one model (``potential``: its
    :class:`~scaledskin.model.compiled.CompiledPotential`), as the solver's problems carry
    it (:attr:`scaledskin.solve.problem.Problem.compiled`)."""

    potential: object

    def newton(self, problem, q0: np.ndarray, settings) -> NewtonResult | None:
        """The solve of :func:`~scaledskin.solve.newton.newton`, or None when handed back."""
        c = self.potential
        (code, q, parts, gradient, band, iterations, residual, definite,
         started_unstable) = newton_kernel(
            c.data, q0, problem.free, problem.is_free, problem.scale, problem.energy_scale,
            c.kd, c.size, settings.residual_tolerance, settings.increment_tolerance,
            settings.max_iterations, settings.line_search_steps, MAX_STEP,
            settings.stability_check)
        if code == HANDOVER:
            return None
        return NewtonResult(q, c.evaluation(parts, gradient, band), code == CONVERGED,
                            int(iterations), float(residual), bool(started_unstable),
                            None if definite < 0 else bool(definite))
