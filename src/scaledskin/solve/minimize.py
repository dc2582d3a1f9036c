"""Leave an unstable equilibrium: modified-Newton descent to a stable one.

Newton's method finds equilibria, stable or not. From a saddle (an equilibrium whose
tangent is not positive definite) this routine descends the energy instead: on the free
DOFs, in scaled variables ``z = q / s``, each iteration takes

    d = -(H + mu I)^-1 g  +  a phi,

with ``mu`` lifting the lowest eigenvalue above zero and ``phi`` the lowest eigenvector
(oriented downhill, or by the caller's ``bias`` where the gradient gives no side), capped
to a trust radius and backtracked by Newton's own energy line search
(:func:`.newton._line_search`, 30 halvings) until the energy decreases. Where the tangent is
positive definite the iteration is plain Newton, so the end is quadratic.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import linalg
from .interrupt import stop_reason
from .newton import (
    _NO_DIAGONAL,
    NewtonResult,
    SolverSettings,
    _line_search,
    _measures,
    shifted_step,
)

__all__ = ["descend"]

TRUST_RADIUS = 0.05  # max scaled step: 5 % of L_m in position, 0.05 rad in rotation


def _step(h_s, g_s: np.ndarray, bias_s: np.ndarray | None):
    factor = linalg.cholesky(h_s)
    if factor is not None:
        return factor.solve(-g_s), True
    step, lowest, phi = shifted_step(h_s, -g_s)
    if step is None:
        step = np.zeros_like(g_s)
    side = np.dot(phi, g_s)
    # at (or near) a saddle the slope along phi is round-off: the caller's bias picks the side
    if abs(side) < 0.5 * abs(lowest) * TRUST_RADIUS and bias_s is not None:
        side = -np.dot(phi, bias_s)
    phi = -phi if side > 0 else phi
    return step + TRUST_RADIUS * phi / np.max(np.abs(phi)), False


def descend(problem, q_start: np.ndarray, settings: SolverSettings,
            max_iterations: int = 300) -> NewtonResult:
    """Descend from ``q_start`` (prescribed DOFs set) to a stable equilibrium.

    Returns a :class:`NewtonResult`, ``converged`` when the residual and increment are
    below tolerance at a positive definite tangent.
    """
    free, s = problem.free, problem.scale[problem.free]
    scale_e = problem.energy_scale
    bias = problem.bias(q_start)[free] / s if problem.bias is not None else None
    q = q_start.copy()
    ev = problem.evaluate(q, True)
    descent_settings = dataclasses.replace(settings, line_search_steps=30)
    for iteration in range(max_iterations):
        if not np.isfinite(ev.tangent.band).all() or stop_reason() is not None:
            break
        g_s = ev.gradient[free] * s / scale_e
        h_s = linalg.scaled(ev.tangent, s / np.sqrt(scale_e))
        d, definite = _step(h_s, g_s, bias)
        size = np.max(np.abs(d))
        if size > TRUST_RADIUS:
            d *= TRUST_RADIUS / size
        level, residual, _ = _measures(ev.gradient, problem.is_free, free, problem.scale,
                                       scale_e, q, _NO_DIAGONAL, settings.residual_tolerance)
        if (definite and residual <= settings.residual_tolerance
                and np.max(np.abs(d)) <= settings.increment_tolerance):
            return NewtonResult(q, ev, True, iteration, residual, definite=True)
        q, ev, step = _line_search(problem, q, ev, d * s, residual, level, True,
                                   descent_settings, downhill=not definite)
        if step == 0.0:
            break
    _, residual, _ = _measures(ev.gradient, problem.is_free, free, problem.scale, scale_e, q,
                               _NO_DIAGONAL, settings.residual_tolerance)
    return NewtonResult(q, ev, False, max_iterations, residual)
