"""Pure bending study: the two clamps turned in opposite senses, the axial force free.

The glove problem of the paper's introduction (a scaled palm whose scales jam as the hand
closes) is a bending problem. ``bend(design, to, steps)`` turns the left clamp by
``-kappa L_m / 2`` and the right one by ``+kappa L_m / 2`` (the membrane's reference
tangent there plus that turn), both clamps' ``y`` held, the right clamp's ``x`` free, so
the strip carries no axial force and, bare, bends into a circular arc of curvature
``kappa``: ``kappa`` is the *mean curvature*, the total turn over ``L_m``. It is a pure
function of the design and its settings, and follows the path as a compression does
(:func:`~scaledskin.solve.path.follow_path`: cut steps, arc length past folds, the
design's limits as jams, the time budget).

Sign: ``kappa > 0`` curves the strip about a centre on its ``+y`` side (a bowl: the left
clamp turns clockwise, the right one counter-clockwise), so the top face is on the
*intrados* (the concave side, where the gaps close) and the bottom face on the *extrados*.
(The imperfection's ``curvature_star > 0``, a bow toward ``+y``, is a curvature of the
other sense; the turns are measured from the reference shape.)

Moment: ``M = (dU/d theta_R - dU/d theta_L) / 2``, the mean of the two clamps' reactions
in the sense of their turns, so that ``dU / d kappa = M L_m`` (``M`` the work conjugate of
``kappa``); positive where the strip resists the bending. Force times length.

Periodic: ``bend(design, to, steps, periodic=True)`` bends the endless chain of which the
design is a stretch instead (every scale group repeating at one pitch ``p``): one pitch of
it, its right end's position free and the next pitch's scales its images
(:mod:`scaledskin.model.cell`, :mod:`scaledskin.model.periodic`), turned by ``-+ kappa p /
2`` at its ends. Its scales have no free end, so they turn as the periodic laws of the
scale-covered-beam literature have them (``docs/imbricated.md``); ``M`` is the chain's
moment, and the energies are per pitch.

Locking: the tangent bending stiffness ``dM/dkappa`` between two states; a design *locks*
in the first step where it exceeds ``lock_stiffening`` times its value over the first step
(the bending stiffness of the free skin: the membrane with rigid bonded segments), located
inside that step (:attr:`BendingResult.locking_curvature`): the curvature where the scales
on the intrados have closed their gaps and their contacts, not the membrane, carry the
moment.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .._version import __version__
from ..design import Design
from ..model.assembly import Model, build_model
from ..model.cell import cell_design, cell_model, chain_pitch
from ..model.friction import FrictionPath
from ..model.tangent import LayoutCache
from ..solve.interrupt import time_budget
from ..solve.newton import SolverSettings
from ..solve.path import PathResult
from ..solve.problem import Problem
from ..solve.status import Status, StudyArgumentError, StudyFailed
from .arguments import check_max_seconds, number_argument, steps_argument
from .compression import compiled_newton, data_frame, follow_to
from .history import friction_path, problem_callables
from .observables import EnergyBalance, metered, path_balance, scale_contacts
from .size import check_size

__all__ = ["LOCK_STIFFENING", "MAX_CELL_TURN", "BendingResult", "bend", "bending_model",
           "bending_problem", "check_arguments", "scale_rotations"]

#: the rise of the tangent bending stiffness, over the free skin's, that marks a lock
LOCK_STIFFENING = 10.0
#: the largest mean curvature a study takes, times ``L_m``: one full turn (beyond it the
#: strip, bent into a circle, would pass through itself; the model has no membrane
#: self-contact)
MAX_TURN = 2.0 * np.pi
#: the largest turn per pitch of a periodic cell, ``kappa p``: a quarter turn (the cell's
#: scales meet the next cell's only, and past this the scales two cells on face them)
MAX_CELL_TURN = 0.5 * np.pi


def bending_model(model: Model) -> Model:
    """``model`` with the right clamp's ``x`` among the free DOFs (the axial force free)
    and its tangent layouts rebuilt for that set."""
    free = np.union1d(model.free_dofs, [model.driven_dof])
    return dataclasses.replace(model, free_dofs=free, layouts=LayoutCache(
        free, model.n_dof, [s.dofs for s in model.elements]))


def _clamps(model: Model):
    """The left and the right clamp (the model's first and last bodies)."""
    left = model.bodies[0]
    right = model.bodies[-1]
    return left, right


def bending_problem(model: Model, friction: FrictionPath | None = None) -> Problem:
    """The (freed, :func:`bending_model`) model under opposite clamp turns ``-+ t L_m / 2``
    (``t`` the mean curvature ``kappa``, 1 / length); ``friction`` the path's friction
    history (:func:`friction_path`), committed state by state."""
    left, right = _clamps(model)
    length = model.design.membrane.length
    fixed = np.setdiff1d(np.arange(model.n_dof), model.free_dofs)
    theta_l, theta_r = model.q_ref[left.dofs[2]], model.q_ref[right.dofs[2]]
    imperfection = np.where(np.arange(model.n_dof) % 3 == 1, model.q_ref, 0.0)

    def prescribe(q: np.ndarray, t: float) -> np.ndarray:
        q = q.copy()
        q[fixed] = model.q_ref[fixed]
        q[left.dofs[2]] = theta_l - 0.5 * t * length
        q[right.dofs[2]] = theta_r + 0.5 * t * length
        return q

    units = model.design.units
    # a periodic cell's membrane is one pitch: its turn is kappa p
    periodic = model.contact is not None and model.contact.image is not None
    turned = "kappa p" if periodic else "kappa L_m"
    evaluate_here, energy_here, commit, refine, admissible = problem_callables(model, friction)
    return Problem(
        evaluate=evaluate_here, energy=energy_here, commit=commit, refine=refine,
        admissible=admissible,
        prescribe=prescribe, free=model.free_dofs, scale=model.dof_scale,
        energy_scale=model.energy_scale, bias=lambda q: imperfection,
        parameter_scale=1.0 / length, compiled=compiled_newton(model),
        describe=lambda t: (f"kappa = {t:.4g} 1/{units.length} "
                            f"({turned} = {t * length:.4g})"))


def _moments(model: Model, gradients: np.ndarray) -> np.ndarray:
    left, right = _clamps(model)
    return 0.5 * (gradients[:, right.dofs[2]] - gradients[:, left.dofs[2]])


def scale_rotations(model: Model, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each scale body's turn from its reference, and relative to the membrane it is bonded
    to (under a rigid bond the body is that membrane: 0; under a compliant layer the mean
    turn of the membrane nodes beneath it; under a hinge the turn at its pivot, what the
    hinge's spring carries), rad, (k, n_bodies)."""
    bodies = model.rigid_bodies
    if not bodies or not len(states):
        return np.zeros((len(states), 0)), np.zeros((len(states), 0))
    turn = np.stack([states[:, b.dofs[2]] - model.q_ref[b.dofs[2]] for b in bodies], axis=1)
    relative = np.zeros_like(turn)
    bonds = model.bonds
    if bonds is not None:
        for k, body in enumerate(bodies):
            nodes = bonds.dofs[bonds.dofs[:, 5] == body.dofs[2], 2]  # the bonded nodes' th
            rot = (states[:, nodes] - model.q_ref[nodes]).mean(axis=1)
            relative[:, k] = turn[:, k] - rot
    return turn, relative


@dataclass(frozen=True, repr=False)
class BendingResult(EnergyBalance):
    """One pure bending run: arrays with one entry per converged state.

    Attributes
    ----------
    curvature : array, the mean curvature ``kappa`` (1 / length): total turn over ``L_m``
    moment : array, ``M`` (force length), positive resisting the bending
    energy, membrane_energy, contact_energy : arrays, force length
    end_shortening : array, the right clamp's move toward the left one, length
    n_contacts, stable, iterations : arrays per state
    scale_rotation, relative_rotation : (k, n_bodies) arrays, rad: each scale body's turn
        from its reference, and relative to the membrane beneath it
    states, contacts : tuples per state
    status : :class:`~scaledskin.solve.status.Status`, with ``message``
    periodic : bool, a periodic cell's run (module docstring): the model is one pitch,
        the energies per pitch
    """

    design: Design
    model: Model = field(repr=False)
    curvature: np.ndarray
    moment: np.ndarray
    energy: np.ndarray
    membrane_energy: np.ndarray
    contact_energy: np.ndarray
    end_shortening: np.ndarray
    n_contacts: np.ndarray
    stable: np.ndarray
    iterations: np.ndarray
    scale_rotation: np.ndarray = field(repr=False)
    relative_rotation: np.ndarray = field(repr=False)
    states: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    membrane_strain: np.ndarray = field(default_factory=lambda: np.zeros(0))
    work: np.ndarray = field(default_factory=lambda: np.zeros(0))
    dissipated: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: the energy released where the path jumped, and the jumps ``(kappa, released)``
    #: (:func:`~.observables.path_balance`)
    released: np.ndarray = field(default_factory=lambda: np.zeros(0))
    jumps: tuple = ()
    #: how ``work`` was integrated: ``"adaptive"`` (a load cycle's, between the states)
    #: or ``"trapezoid"`` (over the states)
    work_quadrature: str = "trapezoid"
    cycle: bool = False
    status: Status = Status.CONVERGED
    message: str = ""
    cuts: int = 0
    jam: dict | None = None
    periodic: bool = False
    requested_to: float = 0.0
    requested_steps: int = 0
    lock_stiffening: float = LOCK_STIFFENING
    settings: SolverSettings = SolverSettings()
    version: str = __version__

    def __repr__(self) -> str:
        lock = self.locking_curvature
        return (f"<BendingResult {self.design.name or 'design'!r}"
                + (" (periodic cell)" if self.periodic else "") + f": {self.status}, "
                f"{len(self.curvature)} states, kappa to "
                + (f"{self.curvature[-1]:.4g}" if len(self.curvature) else "-")
                + ", lock " + (f"{lock:.4g}" if lock is not None else "none") + ">")

    @property
    def pitch(self) -> float | None:
        """A periodic run's pitch ``p`` (length); None for a strip."""
        return float(self.model.design.membrane.length) if self.periodic else None

    @property
    def turned_length(self) -> float:
        """The length the curvature turns: ``L_m``, or a periodic run's pitch (length)."""
        return self.pitch if self.periodic else float(self.design.membrane.length)

    @property
    def curvature_star(self) -> np.ndarray:
        """``kappa L_m``, the total turn of the strip (a periodic run: ``kappa p``, the
        cell's), rad."""
        return self.curvature * self.turned_length

    @property
    def end_rotation(self) -> np.ndarray:
        """Each clamp's turn (a periodic run: each end of the cell's), ``kappa L_m / 2``
        (rad)."""
        return 0.5 * self.curvature_star

    @property
    def moment_star(self) -> np.ndarray:
        """``M L_m / (E I)``: the moment over the bare strip's at ``kappa = 1 / L_m``."""
        m = self.design.membrane
        return self.moment * m.length / m.bending_stiffness

    @property
    def tangent_stiffness(self) -> np.ndarray:
        """``dM/dkappa`` over each step (force length^2), one fewer than the states."""
        return np.diff(self.moment) / np.diff(self.curvature)

    @property
    def n_scale_contacts(self) -> np.ndarray:
        """Penetrating vertices between two scales at each state (a jaw not counted)."""
        return np.array([scale_contacts(self.model, c) for c in self.contacts], dtype=int)

    @property
    def first_contact_curvature(self) -> float | None:
        """``kappa`` of the first state with a scale-to-scale contact (None: never)."""
        touching = np.flatnonzero(self.n_scale_contacts > 0)
        return float(self.curvature[touching[0]]) if len(touching) else None

    @property
    def onsets(self) -> tuple[dict, ...]:
        """Each pair of contact bodies that touches, with the ``kappa`` of its first
        contact, in the order they meet: ``{"bodies": (a, b), "kappa": ...}`` (indices
        into ``model.contact_bodies``: the rigid bodies, then the clamp jaws; a periodic
        cell's images of its rigid bodies, in their order, after them)."""
        seen: dict[tuple[int, int], float] = {}
        for kappa, contacts in zip(self.curvature, self.contacts, strict=True):
            for c in contacts or ():
                seen.setdefault(tuple(int(b) for b in c.bodies), float(kappa))
        return tuple({"bodies": pair, "kappa": kappa} for pair, kappa in seen.items())

    @property
    def locking_curvature(self) -> float | None:
        """Where the tangent stiffness runs away (None: no lock within the run).

        The first step whose tangent stiffness exceeds :attr:`lock_stiffening` times the
        first step's holds the lock; inside it the curve is the free skin's line (the
        slope of the step before) until the contacts take over (the slope of the step
        after), so the lock is where those two lines meet, within the step (a step's start
        where they meet outside it). 1 / length.
        """
        k = self.tangent_stiffness
        if len(k) < 2 or not k[0] > 0.0:
            return None
        stiff = np.flatnonzero(k[1:] > self.lock_stiffening * k[0])
        if not len(stiff):
            return None
        i = int(stiff[0]) + 1  # the step from state i to i + 1
        kappa, moment = self.curvature, self.moment
        before, after = k[i - 1], k[i + 1] if i + 1 < len(k) else k[i]
        if after == before:
            return float(kappa[i])
        # M_i + before (x - kappa_i) = M_(i+1) + after (x - kappa_(i+1))
        meet = ((moment[i + 1] - moment[i] + before * kappa[i] - after * kappa[i + 1])
                / (before - after))
        lo, hi = sorted((kappa[i], kappa[i + 1]))
        return float(meet) if lo <= meet <= hi else float(kappa[i])

    @property
    def initial_stiffness(self) -> float | None:
        """``dM/dkappa`` over the first step, force length^2 (the free skin's)."""
        k = self.tangent_stiffness
        return float(k[0]) if len(k) else None

    def columns(self) -> dict[str, np.ndarray]:
        """One array per quantity, one entry per converged state (``bending.csv``)."""
        return {
            "kappa": self.curvature, "kappa_star": self.curvature_star,
            "end_rotation": self.end_rotation, "M": self.moment, "M_star": self.moment_star,
            "U": self.energy, "U_membrane": self.membrane_energy,
            "U_contact": self.contact_energy, "delta_L": self.end_shortening,
            "n_contacts": self.n_contacts, "membrane_strain": self.membrane_strain,
            "W": self.work, "D": self.dissipated, "R": self.released_column,
            "balance": self.energy_balance,
            "stable": self.stable, "iterations": self.iterations,
        }

    def rotation_columns(self) -> dict[str, np.ndarray]:
        """``rotations.csv``: per state, each scale body's turn and its turn relative to
        the membrane beneath (``turn_<k>``, ``relative_<k>``, rad, ``k`` counted from the
        left clamp)."""
        out = {"kappa": self.curvature}
        for k in range(self.scale_rotation.shape[1]):
            out[f"turn_{k + 1}"] = self.scale_rotation[:, k]
            out[f"relative_{k + 1}"] = self.relative_rotation[:, k]
        return out

    def to_pandas(self):
        """:meth:`columns` as a pandas DataFrame."""
        return data_frame(self.columns())


def _result(design, model, path: PathResult, to, steps, settings, crossed, cycle: bool,
            periodic: bool, balance: dict) -> BendingResult:
    """The study's result from its path; ``balance`` its energy fields
    (:func:`~.observables.path_balance`)."""
    pts = path.points
    ev = [p.evaluation for p in pts]
    states = np.array([p.q for p in pts]) if pts else np.zeros((0, model.n_dof))
    gradients = (np.array([e.gradient for e in ev]) if ev else np.zeros((0, model.n_dof)))
    turn, relative = scale_rotations(model, states)
    jam = None
    if path.status is Status.JAMMED and pts:
        name, value = crossed[0] if crossed else ("turning_point", float("nan"))
        jam = {"limit": name, "value": float(value), "kappa": float(pts[-1].t),
               "M": float(_moments(model, gradients[-1:])[0])}
    driven = model.driven_dof
    return BendingResult(
        design=design, model=model, curvature=np.array([p.t for p in pts]),
        moment=_moments(model, gradients),
        energy=np.array([e.stored_energy for e in ev]),
        membrane_energy=np.array([e.membrane_energy for e in ev]),
        contact_energy=np.array([e.contact_energy for e in ev]),
        end_shortening=model.q_ref[driven] - states[:, driven],
        n_contacts=np.array([p.contacts for p in pts], dtype=int),
        stable=np.array([p.stable for p in pts], dtype=bool),
        iterations=np.array([p.iterations for p in pts], dtype=int),
        scale_rotation=turn, relative_rotation=relative,
        states=tuple(p.q for p in pts), contacts=tuple(e.contacts for e in ev),
        membrane_strain=np.array([model.beams.max_strain(p.q) for p in pts]),
        **balance,
        cycle=bool(cycle), periodic=bool(periodic),
        status=path.status, message=path.message, cuts=path.cuts, jam=jam,
        requested_to=float(to), requested_steps=int(steps), settings=settings)


def bend(design: Design, to: float, steps: int = 100, settings: SolverSettings | None = None,
         progress=None, max_seconds: float | None = None,
         allow_large: bool = False, cycle: bool = False,
         periodic: bool = False) -> BendingResult:
    """Bend a design by opposite clamp turns from ``kappa = 0`` to ``to`` in ``steps``
    equal steps (the axial force free; module docstring).

    Parameters
    ----------
    design : Design
    to : float
        Final mean curvature ``kappa``, 1 / length units, signed: positive puts the top face
        on the intrados; ``|to| L_m`` at most :data:`MAX_TURN`.
    steps : int
        Number of equal steps (each may be cut adaptively).
    settings : SolverSettings, optional
    progress : callable, optional
        ``progress(done, total)`` after each requested step.
    max_seconds : float, optional
        Time budget, seconds: past it the study ends ``interrupted``, every state so far
        kept.
    allow_large : bool
        Run a study estimated beyond the size limits instead of raising.
    cycle : bool
        Load to ``to`` and unload back to ``kappa = 0`` in as many steps: a hysteresis loop
        where the scales rub (``friction``), and the energy it dissipates
        (:attr:`BendingResult.dissipated_per_cycle`).
    periodic : bool
        Bend the endless chain the design is a stretch of, by its periodic cell (module
        docstring; every scale group repeating at one pitch ``p``, ``|to| p`` at most
        :data:`MAX_CELL_TURN`).

    Returns
    -------
    BendingResult
    """
    to = check_arguments(design, to, steps, max_seconds, allow_large, periodic)
    settings = settings or SolverSettings()
    with np.errstate(under="ignore"), time_budget(max_seconds):
        model = cell_model(design) if periodic else bending_model(build_model(design))
        friction = friction_path(model)
        problem = bending_problem(model, friction)
        # a frictional cycle's work, integrated step by step as the path goes
        problem, meter = metered(problem, settings, friction) if cycle else (problem, None)
        length = design.membrane.length
        path, crossed = follow_to(model, problem, to, steps, settings, progress,
                                  lambda p: f"kappa L_m = {p.t * length:.4g}", cycle)
        balance = path_balance(model, problem, path, settings, refine=cycle, meter=meter,
                               dissipated=None if friction is None else friction.log)
    result = _result(design, model, path, to, steps, settings, crossed, cycle, periodic,
                     balance)
    if settings.raise_on_failure and result.status is not Status.CONVERGED:
        raise StudyFailed(result)
    return result


def check_arguments(design: Design, to: float, steps: int, max_seconds: float | None = None,
                    allow_large: bool = False, periodic: bool = False) -> float:
    """Check the arguments of :func:`bend` without running it: raise
    :class:`StudyArgumentError` naming the one at fault (a design that is no chain, with
    ``periodic``: :class:`~scaledskin.design.DesignError`); return ``to`` as a float."""
    length = design.membrane.length
    to = number_argument(to, "to")
    if periodic:
        pitch = chain_pitch(design)
        cell_model(design)  # one pitch, cheap: where the cell ends, and its scales at rest
        if not (np.isfinite(to) and to != 0.0 and abs(to) * pitch <= MAX_CELL_TURN):
            raise StudyArgumentError(
                f"the final curvature `to` = {to!r} must be a non-zero number with |to| p at "
                f"most {MAX_CELL_TURN:.4g} (a quarter turn per pitch, p = {pitch:g}, for a "
                "periodic cell): 1 / length units, positive to put the top face on the "
                "intrados", "to")
        steps = steps_argument(steps, 1)
        check_max_seconds(max_seconds)
        if not allow_large:
            check_size(cell_design(design), steps + 1)
        return to
    if not (np.isfinite(to) and to != 0.0 and abs(to) * length <= MAX_TURN):
        raise StudyArgumentError(
            f"the final curvature `to` = {to!r} must be a non-zero number with |to| L_m at "
            f"most {MAX_TURN:.4g} (one full turn, beyond which the strip would pass through "
            f"itself; L_m = {length:g}): 1 / length units, positive to put the top face on "
            "the intrados", "to")
    steps = steps_argument(steps, 1)
    check_max_seconds(max_seconds)
    if not allow_large:
        check_size(design, steps + 1)
    return to
