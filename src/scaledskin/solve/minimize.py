"""Leave an unstable equilibrium: modified-Newton descent to a stable one.

Newton's method finds equilibria, stable or not. From a saddle (an equilibrium whose
tangent is not positive definite) this routine descends the energy instead: on the free
DOFs, in scaled variables ``z = q / s``, each iteration takes

    d = -(H + mu I)^-1 g  +  a phi,

with ``mu`` lifting the lowest eigenvalue above zero and ``phi`` the lowest eigenvector
(oriented downhill, or by the caller's ``bias`` where the gradient gives no side), capped
to a trust radius and backtracked until the energy decreases. Where the tangent is
positive definite the iteration is plain Newton, so the end is quadratic.
"""

from __future__ import annotations

import numpy as np

from . import linalg
from .newton import NewtonResult, SolverSettings, load_level, shifted_step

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
    for iteration in range(max_iterations):
        if not np.isfinite(ev.tangent.band).all():
            break
        g_s = ev.gradient[free] * s / scale_e
        h_s = linalg.scaled(ev.tangent, s / np.sqrt(scale_e))
        d, definite = _step(h_s, g_s, bias)
        size = np.max(np.abs(d))
        if size > TRUST_RADIUS:
            d *= TRUST_RADIUS / size
        level = load_level(ev.gradient, free, problem.scale, scale_e) / scale_e
        if (definite and np.max(np.abs(g_s)) <= settings.residual_tolerance * level
                and np.max(np.abs(d)) <= settings.increment_tolerance):
            return NewtonResult(q, ev, True, iteration, float(np.max(np.abs(g_s)) / level),
                                definite=True)
        q, ev, moved = _backtrack(problem, q, ev, d * s, definite)
        if not moved:
            break
    level = load_level(ev.gradient, free, problem.scale, scale_e)
    residual = float(np.max(np.abs(ev.gradient[free] * s)) / level)
    return NewtonResult(q, ev, False, max_iterations, residual)


def _backtrack(problem, q, ev, dq, definite):
    """Halve the step until the energy decreases (or, near a minimum, the residual does);
    trials evaluate the energy only."""
    free = problem.free
    step = 1.0
    for _ in range(30):
        trial = q.copy()
        trial[free] += step * dq
        energy = problem.energy(trial)
        if np.isfinite(energy) and energy < ev.energy:
            return trial, problem.evaluate(trial, True), True
        if definite and step == 1.0:
            # at round-off level the energy cannot decrease any more: accept a full
            # Newton step that reduces the residual
            trial_ev = problem.evaluate(trial, True)
            if np.max(np.abs(trial_ev.gradient[free])) < np.max(np.abs(ev.gradient[free])):
                return trial, trial_ev, True
        step *= 0.5
    return q, ev, False
