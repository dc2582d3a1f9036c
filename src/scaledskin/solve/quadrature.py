"""The work done along a path, integrated to a tolerance between its states.

A path's states are where its steps ended; the work done on the structure between two of
them is the integral of the reactions' power ``P(t) = g(q(t)) . dq_fixed/dt`` along the
equilibrium path in between, which the states alone give only to the trapezoid rule's
error. That error is second order where the path is smooth, but first order across a kink
inside a step (the buckling load's sharp transition, a contact's onset with the stiff
penalty), and a jump of the path (a snap: the path leaves a lost branch for a remote state
at one parameter value) has no integral at all: the energy the jump releases at fixed ``t``
is done by no force and is dissipated by whatever damps the jump.

:func:`path_work` integrates each step by adaptive Simpson's rule on equilibria solved
inside it (the sub-states; Newton from the state before, with the path's stability
descent, so that each is the stable equilibrium the quasi-static path passes): a step whose
Simpson and trapezoid estimates agree to its share of the tolerance takes one sub-state;
elsewhere the step is halved where the estimates disagree, which closes in on a kink, until
each piece meets its share. A piece narrower than :data:`NARROWEST` of its step (or a
step the follower cut below :data:`NARROW_FRACTION` of the step requested) whose energy
falls by more than its work is a jump: its energy drop is counted as released (the
trapezoid of its few ``P`` stays in the work, so that the balance keeps what is left, at
most ``|P| NARROWEST h``; an energy that rises is no jump's and stays in the balance).
The path itself is not changed: its states, and what the studies report of them, stay
those of the follower.

A path-dependent problem (friction's history, committed state by state) is integrated
step by step as the follower accepts each state, before the problem commits it
(:class:`StepMeter`, :attr:`.problem.Problem.measure`): its sub-states are then each the
step from the last committed state to a parameter inside the step, the state the follower
would have reached had its step ended there. The energy friction dissipates is
integrated on the same sub-states, ``L ds`` contact by contact (:func:`_dissipation`: the
path's own count, the trapezoid rule in the slip, is second order where a slide's normal
force changes), and a step is halved until both integrals meet its tolerance. A sub-state
keeps to the step's contacts (none that neither end has, each that both have), and its
Coulomb limits are settled closer than the path's (:meth:`~scaledskin.model.friction.
FrictionPath.restart`): two sub-states at almost one parameter otherwise differed by what
the limits' tolerance lets a sliding scale move, and the halving chased that difference.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .interrupt import stop_reason
from .minimize import descend
from .newton import SolverSettings, is_stable, newton

__all__ = ["NARROWEST", "NARROW_FRACTION", "PathWork", "StepMeter", "path_work",
           "released_across"]

#: the narrowest piece of a step the halving makes, as a fraction of the step: a piece as
#: narrow as this whose energy falls by more than its work holds a jump of the path
NARROWEST = 1e-9
#: a step of the path shorter than this fraction of the step requested
#: (:attr:`.path.PathPoint.fraction`) is taken as one narrow piece: the follower cut it
#: that short at a jump it could not step across (below half the floor of its cuts at a
#: frictional touch, :data:`.path.ADMISSIBLE_FLOOR`, so that such a step is never one)
NARROW_FRACTION = 1e-4
#: the parameter difference for the prescribed DOFs' rates, in ``parameter_scale``
RATE_STEP = 1e-6
#: a frictional sub-state's Newton iterations, in the path's ``max_iterations``
RETRY_ITERATIONS = 4
#: sub-states a path may solve, per step of it (past them the rest is the trapezoid's)
SOLVES_PER_STEP = 200
#: the steps by which a sub-state that no start reaches is bridged to from the state before
BRIDGE_STEPS = 4


_NO_SLIPS = MappingProxyType({})


class _Node(NamedTuple):
    """An equilibrium inside (or at the end of) a step: parameter, DOFs, power, energy
    stored, and per frictional contact ``{key: (Coulomb limit, slip since the step's
    start)}`` (force, length; empty without friction)."""

    t: float
    q: np.ndarray
    power: float
    energy: float
    slips: MappingProxyType | dict = _NO_SLIPS


@dataclass(frozen=True)
class PathWork:
    """The work along a path, one entry per state.

    Attributes
    ----------
    work : (k,) array, the work done from the first state to each, force length
    released : (k,) array, the energy released in the path's jumps up to each state,
        force length (the balance ``W = U - U_0 + released`` of a frictionless path)
    jumps : tuple of (float, float), each jump's parameter value and the energy it
        released (:func:`released_across`)
    solves : int, the sub-states solved
    unresolved : int, the pieces left to the trapezoid rule (a sub-state that did not
        converge, the budget of :data:`SOLVES_PER_STEP` spent, a stop requested)
    dissipated : (k,) array, the energy friction dissipated up to each state, integrated
        on the same sub-states (:func:`_dissipation`; zeros without friction)
    """

    work: np.ndarray
    released: np.ndarray
    jumps: tuple[tuple[float, float], ...]
    solves: int
    unresolved: int
    dissipated: np.ndarray


def _rate(problem, q: np.ndarray, t: float) -> np.ndarray:
    """``dq/dt`` of the prescribed DOFs at ``(q, t)``, zero on the free ones (n,)."""
    h = RATE_STEP * problem.parameter_scale
    rate = (problem.prescribe(q, t + h) - problem.prescribe(q, t - h)) / (2.0 * h)
    rate[problem.free] = 0.0
    return rate


def _potential(evaluation) -> float:
    """A path-independent problem's energy: its objective."""
    return float(evaluation.energy)


def _node(problem, t: float, q: np.ndarray, evaluation, energy=_potential,
          slips=None) -> _Node:
    power = float(evaluation.gradient @ _rate(problem, q, t))
    return _Node(float(t), q, power, float(energy(evaluation)),
                 _NO_SLIPS if slips is None else slips(evaluation))


def _dissipation(x: _Node, y: _Node, m: _Node | None = None) -> float:
    """The energy friction dissipates from ``x`` to ``y``, ``sum of the integrals of L
    ds`` over the contacts that both have (``L`` a contact's Coulomb limit, ``s`` its
    slip): with the middle ``m``, each contact that it has too by the product of the
    quadratic interpolants of ``L`` and ``s`` through the three (exact where they are
    quadratic, as Simpson's rule is for the power), else by the trapezoid rule (the
    path's own, :class:`~scaledskin.model.friction.FrictionSet`)."""
    total = 0.0
    for key, (lx, sx) in x.slips.items():
        if key not in y.slips:
            continue
        ly, sy = y.slips[key]
        if m is not None and key in m.slips:
            lm, sm = m.slips[key]
            total += (lx * (4.0 * sm - 3.0 * sx - sy) + 4.0 * lm * (sy - sx)
                      + ly * (sx - 4.0 * sm + 3.0 * sy)) / 6.0
        else:
            total += 0.5 * (lx + ly) * (sy - sx)
    return total


def released_across(before: float, after: float, work: float, threshold: float) -> float:
    """The energy a jump released across a piece too narrow to resolve: the drop of the
    energy from ``before`` to ``after`` where it exceeds the piece's ``work`` by more than
    ``threshold``, else 0 (an energy that rises is no jump's: it stays in the balance; the
    piece's work stays in ``W``, so the balance keeps what is left)."""
    drop = before - after
    return drop if drop > 0.0 and drop + work > threshold else 0.0


class _Integrator:
    """Adaptive Simpson's rule over the steps of one path."""

    def __init__(self, problem, settings: SolverSettings, budget: int, energy=_potential,
                 restart=None, slips=None):
        self.problem, self.settings, self.energy = problem, settings, energy
        self.restart, self.slips = restart, slips
        self.budget, self.solves, self.unresolved = budget, 0, 0
        self.jumps: list[tuple[float, float]] = []
        self.pieces: list[tuple[float, float]] = []  # the jumps of the step in hand
        self.common = self.either = frozenset()  # the step's ends' frictional contacts
        self.threshold = 0.0  # an energy change this far from a piece's work is a jump

    def settle(self, x: _Node, y: _Node, settings) -> _Node | None:
        """The equilibrium at the middle of ``x`` and ``y``, from ``x``: the branch the path
        was on, as far as it goes (the quasi-static path leaves a branch only where it is
        lost; from the two states' interpolation, Newton was measured to land on another
        stable branch inside a step across a contact's onset). Where Newton from ``x``
        does not converge (a jump too far for it), from their interpolation, then ``y``.
        Nor is a state whose frictional contacts are not the step's (:meth:`between`):
        measured on a frictional probe loop, Newton from the start of a whole step landed,
        half a step on, where one contact had let go and another touched (the step's
        history anchoring the new one where its vertex had stood, 0.1 mm away), 0.085 N
        mm below the step's branch, and the halving took that for a jump."""
        if self.solves >= self.budget or stop_reason() is not None:
            return None
        self.solves += 1
        t = 0.5 * (x.t + y.t)
        if self.restart is not None:
            # a frictional solve's iterations depend erratically on its start (the lagged
            # limits' refinements): measured on a probe loop with mu = 0.3, a sub-state
            # whose solves failed in 40 iterations from all three converged in 58 from the
            # first
            settings = replace(settings, max_iterations=RETRY_ITERATIONS
                               * self.settings.max_iterations)
        for start in (x.q, 0.5 * (x.q + y.q), y.q):
            node = self.solve(start, t, settings)
            if node is not None:
                return node
        start = self.bridge(x, t, settings)
        return self.solve(start, t, settings) if start is not None else None

    def solve(self, start: np.ndarray, t: float, settings) -> _Node | None:
        """The sub-state at ``t`` by Newton from ``start`` (a stable one: an unstable one
        descends), or None where it does not converge or is not the step's."""
        problem = self.problem
        if self.restart is not None:
            self.restart()
        result = newton(problem, problem.prescribe(start, t), settings)
        if result.converged and settings.stability_check and not is_stable(result):
            result = descend(problem, result.q, settings)
        if not result.converged:
            return None
        node = _node(problem, t, result.q, result.evaluation, self.energy, self.slips)
        return node if self.between(node) else None

    def bridge(self, x: _Node, t: float, settings) -> np.ndarray | None:
        """A start for the sub-state at ``t`` where none of the three converged: the state
        reached from ``x`` in :data:`BRIDGE_STEPS` equal steps, each solved from the one
        before (the follower's way through a step it must cut), or None. Measured on a
        frictional probe loop: a sticking contact's sub-state half a whole step on did not
        converge in 160 iterations from either end or their interpolation, and did from
        a quarter step on, in 9."""
        problem, q = self.problem, x.q
        for k in range(1, BRIDGE_STEPS):
            if self.restart is not None:
                self.restart()
            self.solves += 1
            result = newton(problem, problem.prescribe(q, x.t + k * (t - x.t) / BRIDGE_STEPS),
                            settings)
            if not result.converged:
                return None
            q = result.q
        return q

    def between(self, node: _Node) -> bool:
        """Whether a sub-state's frictional contacts are the step's: each one that both
        ends of the step have, and none that neither has."""
        keys = node.slips.keys()
        return self.common <= keys and keys <= self.either

    def step(self, a: _Node, b: _Node, tolerance: float, stable: bool,
             narrow: bool = False) -> tuple[float, float, float]:
        """The work over one step (``narrow``: one narrow piece, :data:`NARROW_FRACTION`),
        the energy friction dissipated in it and the energy its jumps released (one jump a
        step: at the piece that released the most, with the step's whole release)."""
        self.pieces, self.threshold = [], tolerance
        self.common = a.slips.keys() & b.slips.keys()
        self.either = a.slips.keys() | b.slips.keys()
        if narrow:
            return self.record(*self.narrow((a, b)))
        return self.record(*self.integrate(a, b, tolerance, stable))

    def record(self, work: float, dissipated: float,
               released: float) -> tuple[float, float, float]:
        """A step's work, dissipation and release, its jump noted."""
        if self.pieces:
            where = max(self.pieces, key=lambda piece: abs(piece[1]))[0]
            self.jumps.append((where, released))
        return work, dissipated, released

    def integrate(self, a, b, tolerance, stable):
        trapezoid = 0.5 * (a.power + b.power) * (b.t - a.t)
        settings = self.settings if stable else replace(self.settings,
                                                        stability_check=False)
        slid = _dissipation(a, b)  # the trapezoid rule's
        m = self.settle(a, b, settings)
        if m is None:
            self.unresolved += 1
            return trapezoid, slid, 0.0
        whole = _simpson(a, m, b), _dissipation(a, b, m)
        if abs(whole[0] - trapezoid) + abs(whole[1] - slid) <= tolerance:
            return whole[0], whole[1], 0.0
        narrowest = NARROWEST * abs(b.t - a.t)
        return self.piece(a, m, b, whole, tolerance, narrowest, settings)

    def piece(self, x, m, y, whole, tolerance, narrowest, settings):
        """Adaptive Simpson on ``[x, y]`` with its middle ``m`` and estimates ``whole``
        (of the work and the dissipation): the work's error is a fifteenth of the halves'
        change (Simpson's, extrapolated), the dissipation's taken as the whole change (the
        product of two interpolants is of a lower order)."""
        if abs(y.t - x.t) <= narrowest:
            return self.narrow((x, m, y))
        left, right = self.settle(x, m, settings), self.settle(m, y, settings)
        if left is None or right is None:
            self.unresolved += 1
            return whole[0], whole[1], 0.0
        halves = ((_simpson(x, left, m), _dissipation(x, m, left)),
                  (_simpson(m, right, y), _dissipation(m, y, right)))
        work, dissipated = halves[0][0] + halves[1][0], halves[0][1] + halves[1][1]
        if abs(work - whole[0]) / 15.0 + abs(dissipated - whole[1]) <= tolerance:
            return work + (work - whole[0]) / 15.0, dissipated, 0.0
        w1, d1, r1 = self.piece(x, left, m, halves[0], 0.5 * tolerance, narrowest, settings)
        w2, d2, r2 = self.piece(m, right, y, halves[1], 0.5 * tolerance, narrowest, settings)
        return w1 + w2, d1 + d2, r1 + r2

    def narrow(self, nodes):
        """A piece as narrow as :data:`NARROWEST` of its step (or a step the follower cut
        below :data:`NARROW_FRACTION`), given by its ``nodes`` in order: each interval
        between them by the trapezoid rule, and one whose energy stored and dissipated
        falls by more than its work and the step's tolerance is a jump, its energy drop
        released (an energy that rises across one is no jump's: it stays in the
        balance)."""
        work = dissipated = released = 0.0
        for u, v in zip(nodes, nodes[1:], strict=False):
            trapezoid = 0.5 * (u.power + v.power) * (v.t - u.t)
            slid = _dissipation(u, v)
            work, dissipated = work + trapezoid, dissipated + slid
            drop = released_across(u.energy, v.energy + slid, trapezoid, self.threshold)
            if drop:
                released += drop
                self.pieces.append((0.5 * (u.t + v.t), drop))
        return work, dissipated, released


def _simpson(x: _Node, m: _Node, y: _Node) -> float:
    return (y.t - x.t) * (x.power + 4.0 * m.power + y.power) / 6.0


def path_work(problem, points, settings: SolverSettings,
              tolerance: float = 1e-8) -> PathWork:
    """The work done along a path of a path-independent problem, each step integrated by
    adaptive Simpson's rule to its share of ``tolerance`` (module docstring).

    Parameters
    ----------
    problem : the path's :class:`~.problem.Problem` (no ``commit``: not path-dependent)
    points : the path's states (:class:`~.path.PathPoint`), in order
    settings : the path's solver settings (the sub-states are solved with them)
    tolerance : float, of the sum of the steps' trapezoid works' magnitudes, shared among
        the steps in proportion to their lengths in the parameter

    Returns
    -------
    PathWork
    """
    if problem.commit is not None:
        raise ValueError("path_work integrates path-independent problems only: a "
                         "frictional path's states depend on its steps")
    nodes = [_node(problem, p.t, p.q, p.evaluation) for p in points]
    k = len(nodes)
    work, released = np.zeros(k), np.zeros(k)
    if k < 2:
        return PathWork(work, released, (), 0, 0, np.zeros(k))
    lengths = np.abs(np.diff([n.t for n in nodes]))
    scale = sum(abs(0.5 * (a.power + b.power) * (b.t - a.t))
                for a, b in zip(nodes, nodes[1:], strict=False))
    travel = float(lengths.sum())
    integrator = _Integrator(problem, settings, SOLVES_PER_STEP * (k - 1))
    for i in range(1, k):
        share = tolerance * scale * (lengths[i - 1] / travel if travel else 1.0)
        stable = points[i - 1].stable and points[i].stable
        w, _, r = integrator.step(nodes[i - 1], nodes[i], share, stable,
                                  points[i].fraction < NARROW_FRACTION)
        work[i], released[i] = work[i - 1] + w, released[i - 1] + r
    return PathWork(work, released, tuple(integrator.jumps), integrator.solves,
                    integrator.unresolved, np.zeros(k))


class StepMeter:
    """The work along a path-dependent problem's path, integrated step by step as the
    follower accepts each state: set as the problem's ``measure``
    (:attr:`.problem.Problem.measure`), it is called with the last accepted state and the
    next before the problem commits the next, and integrates the step between them as
    :func:`path_work` does, its sub-states solved from the last committed history.

    The energy friction dissipates in a step is integrated on the same sub-states, ``L
    ds`` contact by contact (:func:`_dissipation`), and the step is halved until both the
    work and the dissipation meet its tolerance: the path's own count of it (the trapezoid
    rule in the slip, :class:`~scaledskin.model.friction.FrictionSet`) is second order
    where the normal forces change along a slide.

    Parameters
    ----------
    settings : the path's solver settings
    energy : callable, ``energy(evaluation) -> float``: the energy stored at a state
        (force length)
    slips : callable, ``slips(evaluation, start) -> {key: (limit, slip)}``: per frictional
        contact its Coulomb limit (force) and the length it slipped in the step to the
        state (``start``: the step's start, each slip 0)
    restart : callable, optional: makes the problem's next evaluation start a new solve
        (a frictional one's lagged limits, at a sub-state tried again from another start)
    tolerance : float, of each step's own trapezoid work (or, where that is smaller, of
        the problem's ``energy_scale`` over a step of one ``parameter_scale``); the
        sub-states, :data:`SOLVES_PER_STEP` a step, as in :func:`path_work`, a step
        spending what the steps before it left

    Attributes
    ----------
    problem : the problem it measures (set once the problem holding it is made)
    steps : list of ``(work, dissipated, released)``, one per step measured
    jumps : list of ``(t, released)``
    solves, unresolved : as :class:`PathWork`'s
    """

    def __init__(self, settings: SolverSettings, energy, slips, restart=None,
                 tolerance: float = 1e-8):
        self.problem = None
        self.settings, self.energy, self.tolerance = settings, energy, tolerance
        self.slips, self.restart = slips, restart
        self.steps: list[tuple[float, float, float]] = []
        self.jumps: list[tuple[float, float]] = []
        self.solves = self.unresolved = 0
        self.left = 0  # sub-states the steps so far left unspent, for the steps to come

    def __call__(self, before, after) -> None:
        problem = self.problem
        a = _node(problem, before.t, before.q, before.evaluation, self.energy,
                  lambda evaluation: self.slips(evaluation, True))
        b = _node(problem, after.t, after.q, after.evaluation, self.energy, self.slips)
        trapezoid = 0.5 * (a.power + b.power) * (b.t - a.t)
        floor = problem.energy_scale * abs(b.t - a.t) / problem.parameter_scale
        self.left += SOLVES_PER_STEP
        integrator = _Integrator(problem, self.settings, self.left, self.energy,
                                 self.restart, self.slips)
        self.steps.append(integrator.step(a, b, self.tolerance * max(abs(trapezoid), floor),
                                          before.stable and after.stable,
                                          after.fraction < NARROW_FRACTION))
        self.jumps += integrator.jumps
        self.solves += integrator.solves
        self.left -= integrator.solves
        self.unresolved += integrator.unresolved

    def work(self, points) -> PathWork | None:
        """The path's :class:`PathWork` from the steps measured, or None where they are
        not its steps (a state the follower dropped after it was measured)."""
        if len(self.steps) != max(0, len(points) - 1):
            return None
        steps = np.array(self.steps).reshape(-1, 3)
        work, dissipated, released = (np.concatenate([[0.0], np.cumsum(steps[:, i])])
                                      for i in range(3))
        return PathWork(work, released, tuple(self.jumps), self.solves, self.unresolved,
                        dissipated)
