"""A landscape's load cycle (``landscape(..., cycle=True)``): the probe pushed across and
brought back, with the scales' friction.

The energy landscape maps the energy the skin stores (its modes and barriers are those of
the frictionless potential: friction changes which equilibria a path reaches, not the
energy stored in them, so the landscape's own probe leaves it out). Where the scales rub
(``scales.friction``), the loop is what friction adds: from the compressed start mode,
with the compression's friction history (:meth:`~scaledskin.model.friction.FrictionPath.
resume`), the probe moves the mid-point across toward the mirrored mode and back to the
start, and the force it takes on the way back is not the force on the way out. The loop
reports ``F_T*`` against ``delta_T*`` in path order, the work done through the probe, the
energy friction dissipated and the balance ``W - (U - U_0) - D`` per state, with ``U`` the
skin's stored energy and the probe spring's (the work is done at the spring's far end).

A frictionless loop's work is integrated between its states
(:func:`~scaledskin.solve.quadrature.path_work`), the energy its jumps release counted
apart (``released``: where the probe pushes a scale past another, the skin snaps at one
probe position). Measured on three scales per face (``tests/studies/test_probe_loop.py``,
40 probe steps): ``W = U - U_0 + R`` to 2e-8 of the peak work at every state, the loop
taking 0.058 N mm that its snaps released (the trapezoid rule over the states had given
-0.031, the wrong sign: first order across the kinks). A frictional loop's work and
dissipation are integrated step by step as the path goes, on the same sub-states
(:class:`~scaledskin.solve.quadrature.StepMeter`): with ``mu = 0.3`` the loop dissipated
4.99 N mm, its two snaps (three contacts giving way to one) released 0.141, and ``W = U -
U_0 + D + R`` closed to 5.7e-5 N mm at every state, 8.7e-7 of the peak work of 66 (the
trapezoid rule over the states had left 0.24 N mm, at the contacts' releases inside steps
and the kinks of the contact-free stretch past the mirrored mode). What is left, -2.3e-5
N mm at the loop's end: +3.3e-5 at the snaps' four narrow steps (the trapezoid work of a
step the follower cut to 1e-5 of its length) and -5.3e-5 along the slides, where the stick
springs stiffen with the normal force and no force pays for it (``g_e**2 / (2 s0) dL``
summed over the states, :mod:`~scaledskin.model.friction`). 170 s against 44 by the
trapezoid rule.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..model.assembly import Model
from ..model.friction import FrictionPath
from ..solve.newton import SolverSettings
from ..solve.path import follow_path
from ..solve.status import Status
from .observables import EnergyBalance, metered, path_balance, stored_energy

__all__ = ["LOOP_SETTINGS", "ProbeLoop", "probe_loop"]

#: the least cuts and iterations of a frictional loop's steps (the landscape's probe
#: settings give up sooner: measured on a two-faced strip of three scales with mu = 0.3,
#: 5 cuts stalled at the first contact, 10 with 40 iterations passed it)
LOOP_SETTINGS = SolverSettings(max_cuts=10, max_iterations=40)


@dataclass(frozen=True, repr=False)
class ProbeLoop(EnergyBalance):
    """One probe cycle: arrays with one entry per converged state, in path order.

    Attributes
    ----------
    delta_T_star, F_T_star : arrays, the mid-point's move over ``L_m`` and the probe's
        force, ``F_T L_m^2 / (E I)``
    energy : array, the skin's stored energy and the probe spring's (force length)
    work, dissipated : arrays, force length (:class:`~.observables.EnergyBalance`)
    n_contacts : array
    snaps : tuple of float, ``delta_T*`` where the path left a lost branch
    status, message : how the loop's path ended
    """

    delta_T_star: np.ndarray
    F_T_star: np.ndarray
    energy: np.ndarray
    work: np.ndarray
    dissipated: np.ndarray
    n_contacts: np.ndarray
    #: the energy released where the path jumped, and the jumps ``(delta_T*, released)``
    #: (:func:`~.observables.path_balance`)
    released: np.ndarray = field(default_factory=lambda: np.zeros(0))
    jumps: tuple = ()
    #: how ``work`` was integrated: ``"adaptive"`` (between the states)
    #: or ``"trapezoid"`` (over the states)
    work_quadrature: str = "trapezoid"
    snaps: tuple = ()
    status: Status = Status.CONVERGED
    message: str = ""
    cycle: bool = True
    states: tuple = field(default=(), repr=False)

    def __repr__(self) -> str:
        return (f"<ProbeLoop: {self.status}, {len(self.delta_T_star)} states, dissipated "
                f"{self.dissipated_per_cycle}>")

    def columns(self) -> dict[str, np.ndarray]:
        """``loop.csv``: one row per state of the loop."""
        return {"delta_T_star": self.delta_T_star, "F_T_star": self.F_T_star,
                "U": self.energy, "W": self.work, "D": self.dissipated,
                "R": self.released_column,
                "balance": self.energy_balance, "n_contacts": self.n_contacts}


def probe_loop(model: Model, problem_for, q0: np.ndarray, history, start: float,
               stop: float, steps: int, settings: SolverSettings,
               progress=None) -> ProbeLoop:
    """Push the probe from ``start`` to ``stop`` (mid-point heights, length) and back in
    ``steps`` steps each way.

    Parameters
    ----------
    model : the compressed design's model (without the probe)
    problem_for : callable, ``problem_for(friction) -> (probed model, Problem)``, the
        probe problem along a friction history (:func:`.landscape.probe_problem`)
    q0 : the start state with the probe's ghost DOF
    history : the compression's last :class:`~scaledskin.model.friction.FrictionHistory`,
        or None (a frictionless design: the loop retraces its path but where it snaps)
    settings : the probe's; a frictional loop takes at least :data:`LOOP_SETTINGS`' cuts
        and iterations, and steps in the parameter only (no arc length)
    """
    n, membrane = model.n_dof, model.design.membrane
    y0 = model.midpoint.position(model.q_ref)[1]
    friction = FrictionPath.resume(history) if history is not None else None
    probed, problem = problem_for(friction)
    if friction is not None:
        settings = replace(settings, continuation=False,
                           max_cuts=max(settings.max_cuts, LOOP_SETTINGS.max_cuts),
                           max_iterations=max(settings.max_iterations,
                                              LOOP_SETTINGS.max_iterations))
    targets = np.concatenate([np.linspace(start, stop, steps + 1),
                              np.linspace(stop, start, steps + 1)[1:]])
    problem, meter = metered(problem, settings, friction)  # a frictional loop's, step by step
    path = follow_path(problem, q0, targets, settings, progress=progress)
    balance = path_balance(probed, problem, path, settings, refine=True, meter=meter,
                           dissipated=friction.log if friction is not None else None)
    balance["jumps"] = tuple((float((t - y0) / membrane.length), r) for t, r in balance["jumps"])
    points = path.points
    states = np.array([p.q for p in points]).reshape(len(points), probed.n_dof)
    gradients = np.array([p.evaluation.gradient for p in points]).reshape(states.shape)
    heights = model.midpoint.heights(states[:, :n]) if len(points) else np.zeros(0)
    return ProbeLoop(
        delta_T_star=(heights - y0) / membrane.length,
        F_T_star=gradients[:, n] * membrane.length**2 / membrane.bending_stiffness,
        energy=np.array([stored_energy(p.evaluation) for p in points]),
        **balance,
        n_contacts=np.array([p.contacts for p in points], dtype=int),
        snaps=tuple((b - y0) / membrane.length for b in path.bifurcations),
        status=path.status, message=path.message, states=tuple(p.q for p in points))
