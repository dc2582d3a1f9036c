"""Compression study (SPEC 3.1): prescribed end shortening, axial reaction, energy, shape.

``compress(design, to, steps)`` is a pure function of the design and its settings: it builds
the model, follows the equilibrium path from ``delta_L = 0`` to ``to`` in equal steps
(cut and regrown where needed) and returns a :class:`CompressionResult` with one entry per
converged state.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .._version import __version__
from ..design import Design
from ..model.assembly import Model, build_model
from ..model.compiled import compiled_potential
from ..model.friction import FrictionPath
from ..model.load import with_dead_load
from ..solve.interrupt import time_budget
from ..solve.newton import SolverSettings
from ..solve.path import PathResult, follow_path
from ..solve.problem import Problem
from ..solve.status import Status, StudyArgumentError, StudyFailed
from .arguments import ROUNDOFF, check_max_seconds, number_argument, steps_argument
from .fast_newton import CompiledNewton
from .history import friction_path, problem_callables
from .observables import (
    EnergyBalance,
    classify_mode,
    closed_gaps,
    curvature_profile,
    describe_limit,
    hinge_curvatures,
    limit_crossed,
    metered,
    path_balance,
    scale_contacts,
)
from .size import check_size

__all__ = ["CONTROLS", "CompressionResult", "check_arguments", "compress", "critical_force",
           "compiled_newton", "data_frame", "follow_to", "force_problem", "jam_check",
           "path_targets"]

#: how a compression is driven: the end shortening (``to`` a length) or a dead compressive
#: load on the driven clamp (``to`` a force)
CONTROLS = ("displacement", "force")


def compiled_newton(model: Model) -> CompiledNewton | None:
    """The compiled Newton of ``model``'s potential (None where it has no compiled
    potential: bonds, loads)."""
    potential = compiled_potential(model)
    return None if potential is None else CompiledNewton(potential)


def compression_problem(model: Model, friction: FrictionPath | None = None) -> Problem:
    """The model under displacement control of the right clamp's x (``delta_L = t``);
    ``friction`` the path's friction history (:func:`.history.friction_path`)."""
    x_end = model.q_ref[model.driven_dof]
    # the imperfection picks the side: past F_cr the near-straight branch bows the other way
    imperfection = np.where(np.arange(model.n_dof) % 3 == 1, model.q_ref, 0.0)

    fixed = np.setdiff1d(np.arange(model.n_dof), model.free_dofs)

    def prescribe(q: np.ndarray, t: float) -> np.ndarray:
        q = q.copy()
        q[fixed] = model.q_ref[fixed]
        q[model.driven_dof] = x_end - t
        return q

    evaluate_here, energy_here, commit, refine, admissible = problem_callables(model, friction)
    return Problem(
        evaluate=evaluate_here, energy=energy_here, commit=commit, refine=refine,
        admissible=admissible,
        prescribe=prescribe,
        free=model.free_dofs,
        scale=model.dof_scale,
        energy_scale=model.energy_scale,
        bias=lambda q: imperfection,
        parameter_scale=model.design.membrane.length,
        compiled=compiled_newton(model),
        describe=_said(model.design, "delta_L"),
    )


def _said(design: Design, name: str):
    """How messages say a compression's parameter: the end shortening ``delta_L`` in the
    design's length unit with ``delta_L*``, or the load ``F_L`` in its force unit."""
    length, units = design.membrane.length, design.units
    if name == "F_L":
        return lambda t: f"F_L = {t:.4g} {units.force}"
    return lambda t: f"delta_L = {t:.4g} {units.length} (delta_L* = {t / length:.4g})"


def force_problem(model: Model,
                  friction: FrictionPath | None = None) -> tuple[Model, Problem]:
    """The model under a dead compressive load ``t`` (force units) on the right clamp: its
    x is freed (its y and rotation stay clamped) and loaded through a ghost load DOF
    (:mod:`~scaledskin.model.load`), prescribed to ``t``. Returns the loaded model (one DOF
    more) and its problem; the compiled Newton does not cover the load (Python Newton).
    ``friction``: the path's friction history (:func:`.history.friction_path` of
    ``model``; the ghost DOF carries none)."""
    driven = model.driven_dof
    free = np.sort(np.append(model.free_dofs, driven))
    loaded = with_dead_load(model, driven, 1.0, free=free)  # V = P (x - x_ref)
    load = loaded.n_dof - 1
    imperfection = np.where(np.arange(loaded.n_dof) % 3 == 1, loaded.q_ref, 0.0)
    fixed = np.setdiff1d(np.arange(loaded.n_dof), free)
    # the load DOF's "reaction" is a displacement, not a force: it must not set the load
    # level that residuals are judged against
    scale = loaded.dof_scale.copy()
    scale[load] = 0.0

    def prescribe(q: np.ndarray, t: float) -> np.ndarray:
        q = q.copy()
        q[fixed] = loaded.q_ref[fixed]
        q[load] = t
        return q

    evaluate_here, energy_here, commit, refine, admissible = problem_callables(loaded, friction)
    return loaded, Problem(
        evaluate=evaluate_here, energy=energy_here, commit=commit, refine=refine,
        admissible=admissible,
        prescribe=prescribe, free=free, scale=scale,
        energy_scale=loaded.energy_scale, bias=lambda q: imperfection,
        parameter_scale=model.design.membrane.euler_load,
        describe=_said(model.design, "F_L"))


def critical_force(end_shortening: np.ndarray, force: np.ndarray) -> float | None:
    """Critical force at the knee of a force / end-shortening curve.

    The knee is the first step whose secant stiffness falls below half the initial one;
    ``F_cr`` is where the initial (pre-buckling) line meets a line fitted to the next few
    post-buckling points. ``None`` if the curve has no knee, or the two lines meet outside
    the curve or at a force that is not compressive.
    """
    d, f = np.asarray(end_shortening, float), np.asarray(force, float)
    if len(d) < 4:
        return None
    slopes = np.diff(f) / np.diff(d)
    k0 = slopes[0]
    soft = np.nonzero(slopes < 0.5 * k0)[0]
    if k0 <= 0 or len(soft) == 0 or soft[0] + 2 >= len(d):
        return None
    knee = soft[0]
    post = slice(knee + 1, min(knee + 5, len(d)))
    k1, f1 = np.polyfit(d[post], f[post], 1)
    pre_slope, pre_f0 = k0, f[0] - k0 * d[0]
    delta_cross = (f1 - pre_f0) / (pre_slope - k1)
    value = float(pre_f0 + pre_slope * delta_cross)
    # a knee is where the two lines meet within the curve, at a compressive force: a curve
    # whose "knee" is a contact stiffening (gaps closing at once) has none
    if not (value > 0.0 and d[0] <= delta_cross <= d[post.stop - 1]):
        return None
    return value


def data_frame(columns: dict[str, np.ndarray]):
    """A pandas DataFrame of ``columns`` (pandas is the ``sweep`` extra: a clear error where
    it is missing)."""
    try:
        import pandas
    except ImportError:  # pragma: no cover - pandas is installed with the extra
        raise ImportError("to_pandas() needs pandas: pip install pandas (or the sweep "
                          "extra, pip install 'scaledskin[sweep]')") from None
    return pandas.DataFrame({name: np.asarray(values) for name, values in columns.items()})


@dataclass(frozen=True, repr=False)
class CompressionResult(EnergyBalance):
    """One compression run: arrays with one entry per converged state.

    Attributes
    ----------
    end_shortening, force : arrays, length and force (compressive reaction positive)
    energy, membrane_energy, contact_energy : arrays, force length
    mid_deflection : array, transverse displacement of the mid-point, length
    n_contacts, stable, iterations : arrays, contacts, tangent positive definite, Newton
        iterations of each state
    states : tuple of (n_dof,) arrays, the DOFs of each state
    status : :class:`~scaledskin.solve.status.Status` (a ``str``), with ``message``
    """

    design: Design
    model: Model = field(repr=False)
    end_shortening: np.ndarray
    force: np.ndarray
    energy: np.ndarray
    membrane_energy: np.ndarray
    contact_energy: np.ndarray
    mid_deflection: np.ndarray
    n_contacts: np.ndarray
    stable: np.ndarray
    iterations: np.ndarray
    states: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    #: the largest axial strain ``|l / l0 - 1|`` of a membrane element at each state
    membrane_strain: np.ndarray = field(default_factory=lambda: np.zeros(0))
    work: np.ndarray = field(default_factory=lambda: np.zeros(0))
    dissipated: np.ndarray = field(default_factory=lambda: np.zeros(0))
    #: the energy released where the path jumped, and the jumps ``(delta_L, released)``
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
    bifurcations: tuple[float, ...] = ()
    #: the folds of the path (limit points in ``delta_L``, passed by arc length), each
    #: ``{"delta_L", "F_L", "U", "snap"}`` at the fold
    folds: tuple = ()
    #: where the compression jammed (status ``jammed``): ``limit`` (the name of the
    #: :class:`~scaledskin.design.Limits` crossed, or ``crushed_chord``, the validity
    #: guard), its ``value``, and ``delta_L``, ``F_L`` of the first state beyond it
    jam: dict | None = None
    requested_to: float = 0.0
    requested_steps: int = 0
    #: ``"displacement"`` (the end shortening prescribed) or ``"force"`` (a dead load)
    control: str = "displacement"
    settings: SolverSettings = SolverSettings()
    version: str = __version__
    #: friction's history at the last state (:class:`~scaledskin.model.friction.
    #: FrictionHistory`: a path that goes on from there starts from it); None without
    #: friction
    friction_history: object = field(default=None, repr=False)

    @property
    def end_shortening_star(self) -> np.ndarray:
        """``delta_L / L_m``."""
        return self.end_shortening / self.design.membrane.length

    def __repr__(self) -> str:
        span = (f"delta_L {self.end_shortening[0]:.4g} to {self.end_shortening[-1]:.4g}"
                if len(self.end_shortening) else "no state")
        f_cr = self.critical_force
        return (f"<CompressionResult {self.design.name or 'design'!r}: {self.status}, "
                f"{len(self.end_shortening)} states, {span}, F_cr "
                + (f"{f_cr:.4g}" if f_cr is not None else "none")
                + f", mode {self.mode or '-'}>")

    def columns(self) -> dict[str, np.ndarray]:
        """One array per quantity, one entry per converged state (``compression.csv``):
        ``delta_L``, ``delta_L_star``, ``F_L``, ``F_L_star``, energies, ``y_mid``,
        ``n_contacts``, ``membrane_strain``, ``stable``, ``iterations``."""
        return {
            "delta_L": self.end_shortening, "delta_L_star": self.end_shortening_star,
            "F_L": self.force, "F_L_star": self.force_star, "U": self.energy,
            "U_membrane": self.membrane_energy, "U_contact": self.contact_energy,
            "y_mid": self.mid_deflection, "n_contacts": self.n_contacts,
            "membrane_strain": self.membrane_strain, "W": self.work, "D": self.dissipated,
            "R": self.released_column,
            "balance": self.energy_balance, "stable": self.stable,
            "iterations": self.iterations,
        }

    def to_pandas(self):
        """:meth:`columns` as a pandas DataFrame, one row per converged state."""
        return data_frame(self.columns())

    @property
    def warnings(self) -> tuple[str, ...]:
        """What the numbers cannot be trusted for: a membrane strained past
        ``limits.membrane_strain`` (the membrane is linear elastic; issue 11's design
        carried 62.5 N of its E A = 63 N, a strain near 100 %)."""
        limit = self.design.limits.membrane_strain
        beyond = np.flatnonzero(self.membrane_strain > limit)
        if not len(beyond):
            return ()
        k = int(beyond[0])
        return (f"the membrane strain passes limits.membrane_strain = {limit:g} at delta_L = "
                f"{self.end_shortening[k]:.4g} and reaches {self.membrane_strain.max():.3g}: "
                "the linear elastic membrane is not trusted there (closed gaps carry the "
                "load)",)

    @property
    def force_star(self) -> np.ndarray:
        """``F_L L_m^2 / (E I)``."""
        m = self.design.membrane
        return self.force * m.length**2 / m.bending_stiffness

    @property
    def n_scale_contacts(self) -> np.ndarray:
        """Penetrating vertices between two scales at each state (``n_contacts`` counts a
        scale bearing on a clamp jaw too)."""
        return np.array([scale_contacts(self.model, c) for c in self.contacts], dtype=int)

    @property
    def first_contact_delta_L(self) -> float | None:
        """End shortening of the first state with a scale-to-scale contact (None: never;
        a scale bearing on a clamp jaw does not count)."""
        touching = np.flatnonzero(self.n_scale_contacts > 0)
        return float(self.end_shortening[touching[0]]) if len(touching) else None

    @property
    def all_closed_delta_L(self) -> float | None:
        """End shortening of the first state with every gap of a face closed (None: never)."""
        if not self.model.rigid_bodies:
            return None
        for t, contacts in zip(self.end_shortening, self.contacts, strict=True):
            if contacts and closed_gaps(self.model, contacts)[1]:
                return float(t)
        return None

    @property
    def mode(self) -> str | None:
        """Mode of the last state from its shape (:func:`classify_mode`)."""
        return classify_mode(self.model, self.states[-1]) if self.states else None

    def state_index(self, end_shortening: float) -> int:
        """Index of the converged state nearest to ``end_shortening``."""
        return int(np.argmin(np.abs(self.end_shortening - end_shortening)))

    def curvature_at(self, end_shortening: float) -> dict[str, np.ndarray]:
        """Membrane curvature profile at the state nearest ``end_shortening``
        (:func:`curvature_profile`)."""
        return curvature_profile(self.model, self.states[self.state_index(end_shortening)])

    def hinge_curvatures_at(self, end_shortening: float) -> dict[str, np.ndarray]:
        """Smeared curvature at each gap (:func:`hinge_curvatures`)."""
        return hinge_curvatures(self.model, self.states[self.state_index(end_shortening)])

    @property
    def critical_force(self) -> float | None:
        """``F_cr`` from the knee of the curve (:func:`critical_force`), force units."""
        return critical_force(self.end_shortening, self.force)


def _result(design, model, path: PathResult, to, steps, settings,
            crossed, control: str, cycle: bool, history,
            balance: dict) -> CompressionResult:
    """The study's result from its path; ``balance`` its energy fields
    (:func:`~.observables.path_balance`)."""
    pts = path.points
    ev = [p.evaluation for p in pts]
    mid0 = model.midpoint.position(model.q_ref)[1]
    driven = model.driven_dof
    if control == "force":  # the load is the parameter; the shortening is the clamp's move
        shortening = np.array([model.q_ref[driven] - p.q[driven] for p in pts])
        force = np.array([p.t for p in pts])
    else:
        shortening = np.array([p.t for p in pts])
        force = np.array([-e.gradient[driven] for e in ev])
    return CompressionResult(
        design=design, model=model,
        end_shortening=shortening,
        force=force,
        energy=np.array([e.stored_energy for e in ev]),
        membrane_energy=np.array([e.membrane_energy for e in ev]),
        contact_energy=np.array([e.contact_energy for e in ev]),
        **balance,
        cycle=bool(cycle),
        mid_deflection=(model.midpoint.heights(np.array([p.q for p in pts])) - mid0
                        if pts else np.zeros(0)),
        n_contacts=np.array([p.contacts for p in pts], dtype=int),
        stable=np.array([p.stable for p in pts], dtype=bool),
        iterations=np.array([p.iterations for p in pts], dtype=int),
        states=tuple(p.q for p in pts), contacts=tuple(e.contacts for e in ev),
        membrane_strain=np.array([model.beams.max_strain(p.q) for p in pts]),
        status=path.status, message=path.message, cuts=path.cuts,
        bifurcations=path.bifurcations, folds=_folds(model, path, control),
        jam=_jam(model, path, crossed, control),
        requested_to=float(to), requested_steps=int(steps), settings=settings,
        control=control, friction_history=history,
    )


def _jam(model, path: PathResult, crossed, control: str = "displacement") -> dict | None:
    """The jam of a compression that ended ``jammed``: the limit crossed, its value, and
    the first state beyond it."""
    if path.status is not Status.JAMMED or not path.points:
        return None
    last = path.points[-1]
    # no limit crossed: the path turned back and nothing lies beyond (a turning point)
    name, value = crossed[0] if crossed else ("turning_point", float("nan"))
    shortening, force = _shortening_force(model, last, control)
    return {"limit": name, "value": float(value), "delta_L": shortening, "F_L": force}


def _shortening_force(model, point, control: str) -> tuple[float, float]:
    """``(delta_L, F_L)`` of one path state under either control."""
    driven = model.driven_dof
    if control == "force":
        return float(model.q_ref[driven] - point.q[driven]), float(point.t)
    return float(point.t), float(-point.evaluation.gradient[driven])


def jam_check(model, crossed: list):
    """The path's stop test: ``jammed`` at the first state beyond a limit of the design
    or the validity guard (:func:`~.observables.limit_crossed`), recorded in ``crossed``."""

    limits = model.design.limits.model_dump()

    def stop(point):
        beyond = limit_crossed(model, point.q, point.evaluation, limits)
        if beyond is None:
            return None
        crossed.append(beyond)
        return Status.JAMMED

    return stop


def _folds(model, path: PathResult, control: str = "displacement") -> tuple[dict, ...]:
    """The path's folds as ``{"delta_L", "F_L", "U", "snap"}``, interpolated at each fold
    from its three states (:class:`~scaledskin.solve.path.Fold`): under force control a
    fold is a limit point of the load (snap-through when the path turns back for good)."""
    snapped = {i - 1 for i in path.snaps}
    out = []
    for fold in path.folds:
        if fold.index == 0 or fold.index + 1 >= len(path.points):  # the path's end
            around, weights = [path.points[fold.index]], np.ones(1)
        else:
            around = [path.points[i] for i in range(fold.index - 1, fold.index + 2)]
            weights = np.asarray(fold.weights)
        pairs = np.array([_shortening_force(model, p, control) for p in around])
        out.append({"delta_L": float(weights @ pairs[:, 0]),
                    "F_L": float(weights @ pairs[:, 1]),
                    "U": float(weights @ [p.evaluation.energy for p in around]),
                    "snap": fold.index in snapped})
    return tuple(out)


#: a frictional cycle's first step back, in units of its steps: the turn reverses every
#: sliding contact's friction within a slip of twice the pre-sliding slip, a near jump of
#: the reactions that a whole step would put inside itself (the trapezoid rule first
#: order there: 1.3e-6 of the work done on the imbricated hysteresis test, 1.4e-7 with
#: this step)
TURN_STEP = 1e-3


def path_targets(to: float, steps: int, cycle: bool = False,
                 turn: bool = False) -> np.ndarray:
    """The path parameter's requested values: ``steps`` equal steps from 0 to ``to``, and
    with ``cycle`` as many back to 0 (``2 steps + 1`` values); ``turn`` (a frictional
    cycle) starts the way back with a short step (:data:`TURN_STEP`), one value more. A
    frictionless cycle retraces its states, so that the trapezoid rule's errors cancel
    over it."""
    out = np.linspace(0.0, to, int(steps) + 1)
    if not cycle:
        return out
    back = out[-2::-1]
    first = [to + TURN_STEP * (back[0] - to)] if turn else []
    return np.concatenate([out, first, back])


def follow_to(model: Model, problem: Problem, to: float, steps: int,
              settings: SolverSettings, progress, where,
              cycle: bool = False) -> tuple[PathResult, list]:
    """Follow ``problem`` from the reference state to ``t = to`` in ``steps`` equal steps
    (and back, with ``cycle``), jammed at the first state beyond a limit of the design
    (:func:`jam_check`).

    Parameters
    ----------
    model, problem : the study's model and its problem
    to, steps, settings, progress : as the studies take them (``progress(done, total)``)
    where : callable, a jammed path's last point to how the message names it (e.g.
        ``"delta_L* = 0.041"``)
    cycle : bool, load to ``to`` and unload to 0 (:func:`path_targets`)

    Returns
    -------
    path : PathResult, a jammed one's message saying where it locked and why
    crossed : list, the limit crossed, ``[(name, value)]``, empty for a turning point
    """
    if problem.commit is not None:
        # a path-dependent problem (friction) commits its history at each accepted state:
        # steps in the parameter only, no arc-length trials on copies of the path
        settings = replace(settings, continuation=False)
    targets = path_targets(to, steps, cycle, turn=problem.commit is not None)
    total = len(targets) - 1
    tick = (lambda k: progress(k, total)) if progress is not None else None
    crossed: list = []
    path = follow_path(problem, model.q_ref, targets, settings, tick,
                       stop=jam_check(model, crossed))
    if path.status is Status.JAMMED and path.points:
        why = (describe_limit(*crossed[0]) if crossed else
               "the path turns back there and no equilibrium lies beyond it")
        path = replace(path, message=f"locked at {where(path.points[-1])}: {why}")
    return path, crossed


def compress(design: Design, to: float, steps: int = 100,
             settings: SolverSettings | None = None, progress=None,
             max_seconds: float | None = None, allow_large: bool = False,
             control: str = "displacement", cycle: bool = False) -> CompressionResult:
    """Compress a design by end shortening (or a dead load) from 0 to ``to`` in ``steps``
    equal steps.

    Parameters
    ----------
    design : Design
    to : float
        Final end shortening ``delta_L``, length units (``1e-9 L_m`` to ``L_m``); under
        ``control="force"`` the final compressive load, force units (positive).
    steps : int
        Number of equal steps (each may be cut adaptively).
    settings : SolverSettings, optional
    progress : callable, optional
        ``progress(done, total)`` after each requested step: steps done, steps in all
        (the same call as :func:`~.landscape.landscape`'s).
    max_seconds : float, optional
        Time budget, seconds: past it the study ends with status ``interrupted``, every
        state converged so far kept.
    allow_large : bool
        Run a study estimated beyond the size limits (:mod:`.size`) instead of raising
        :class:`~.size.StudyTooLarge`.
    control : ``"displacement"`` or ``"force"``
        What is prescribed: the end shortening, or a dead compressive load on the driven
        clamp (:func:`force_problem`; its limit points are passed by arc length and
        reported in ``folds``, a snap-through where the path turns back for good).

    Returns
    -------
    CompressionResult
    """
    to = check_arguments(design, to, steps, max_seconds, allow_large, control)
    settings = settings or SolverSettings()
    # gradual underflow to zero is never an error here
    with np.errstate(under="ignore"), time_budget(max_seconds):
        model = build_model(design)
        friction = friction_path(model)
        if control == "force":
            model, problem = force_problem(model, friction)
        else:
            problem = compression_problem(model, friction)
        # a frictional cycle's work, integrated step by step as the path goes
        problem, meter = (metered(problem, settings, friction) if cycle and control != "force"
                          else (problem, None))
        length = design.membrane.length
        path, crossed = follow_to(
            model, problem, to, steps, settings, progress,
            lambda p: f"delta_L* = {_shortening_force(model, p, control)[0] / length:.4g}",
            cycle)
        balance = path_balance(model, problem, path, settings, refine=cycle, meter=meter,
                               dissipated=None if friction is None else friction.log)
    result = _result(design, model, path, to, steps, settings, crossed, control, cycle,
                     None if friction is None else friction.history, balance)
    if settings.raise_on_failure and result.status is not Status.CONVERGED:
        raise StudyFailed(result)
    return result


def check_arguments(design: Design, to: float, steps: int, max_seconds: float | None = None,
                    allow_large: bool = False, control: str = "displacement") -> float:
    """Check the arguments of :func:`compress` (and the study's size) without running it:
    raise :class:`StudyArgumentError` (or :class:`~.size.StudyTooLarge`) naming the one at
    fault; return ``to`` as a float."""
    length = design.membrane.length
    if control not in CONTROLS:
        raise StudyArgumentError(f"control = {control!r}: choose one of "
                                 f"{', '.join(CONTROLS)}", "control")
    to = number_argument(to, "to")
    if control == "force":
        if not (np.isfinite(to) and to > 0):
            raise StudyArgumentError(f"the final load `to` = {to!r} must be a positive "
                                     "number (force units, compressive)", "to")
        steps = steps_argument(steps, 1)
        check_max_seconds(max_seconds)
        if not allow_large:
            check_size(design, steps + 1)
        return to
    if not (np.isfinite(to) and 0 < to < length):
        raise StudyArgumentError(
            f"end shortening `to` = {to!r} must be a positive number below the membrane "
            f"length {length:g}", "to")
    if to < ROUNDOFF * length:
        raise StudyArgumentError(
            f"end shortening `to` = {to:g} is {to / length:.3g} of the membrane length; below "
            f"{ROUNDOFF:g} L_m it is lost to round-off in the node positions: give a larger "
            "`to` (or lengths in smaller units)", "to")
    steps = steps_argument(steps, 1)
    check_max_seconds(max_seconds)
    if not allow_large:  # the estimate only decides a refusal
        check_size(design, steps + 1)
    return to
