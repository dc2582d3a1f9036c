"""Energy landscape (SPEC 3.3): a transverse probe at the mid-point of a buckled strip.

``landscape(design)`` compresses the design to ``delta_L* = end_shortening_star`` (mode I
on the side its imperfection chooses), then prescribes the transverse displacement
``delta_T`` of the membrane's mid-point (a material point at ``s = L_m / 2``, in a free
segment or inside a rigid body) and sweeps it across to the mirrored mode I and beyond,
and outward from the start. The probe is a stiff spring from the mid-point to a prescribed
ghost DOF ``p``: ``U_probe = k/2 (y_mid(q) - p)^2``, so ``F_T = k (p - y_mid)`` is the
force on the strip and ``delta_T`` the mid-point's actual displacement (the spring's
stretch, ``F_T / k``, is below 1e-6 ``L_m``). Along the path the constrained tangent is
factorised at every state and the follower leaves a branch that lost stability (the C to S
bifurcation), recording where.

Zeros of ``F_T`` are equilibria of the free system (modes); each is re-converged without
the probe and judged stable from the free tangent, cross-checked with the sign of
``dF_T / d delta_T``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import brentq

from .._version import __version__
from ..design import Classification, Contact, Design, Limits
from ..model.assembly import Model
from ..model.energy import evaluate
from ..model.friction import FrictionPath
from ..model.load import with_dead_load
from ..model.probe import with_probe
from ..solve import linalg
from ..solve.interrupt import exempt_from_budget, stop_reason, time_budget
from ..solve.newton import SolverSettings, newton
from ..solve.path import follow_path
from ..solve.problem import Problem
from ..solve.status import Status, StudyArgumentError, StudyFailed
from .arguments import ROUNDOFF, check_max_seconds, number_argument, steps_argument
from .compression import CompressionResult, compress, compression_problem, data_frame
from .observables import classify_mode, describe_limit, limit_crossed
from .probe_loop import ProbeLoop, probe_loop
from .size import check_size

__all__ = ["LandscapeResult", "Mode", "check_arguments", "landscape"]

#: probe spring stiffness, in units of E A / L_m
PROBE_STIFFNESS = 1e5
#: Newton iterations between the checks of how far the stability descent of a mode moved
MODE_CHUNK = 2
#: default settings of the probe: fewer cuts and iterations than a compression's (a probe
#: pushed against locked scales fails slowly)
PROBE_SETTINGS = SolverSettings(max_cuts=5, max_iterations=20)


def probe_problem(model: Model, end_shortening: float, control: str = "displacement",
                  friction: FrictionPath | None = None) -> tuple[Model, Problem]:
    """The compressed model with the mid-point probe spring (:mod:`~scaledskin.model.probe`)
    and its problem: DOF ``model.n_dof`` is the probe's ghost, prescribed to ``t``.

    ``control="force"``: the ghost is free and carries a dead transverse load ``t`` (force
    units, along +y; :mod:`~scaledskin.model.load`) on a second ghost DOF, so the path is
    the strip under a prescribed transverse force, whose limit points (the largest force
    the strip resists before it snaps through) arc length passes. ``friction``: the
    probe path's friction history (:meth:`~scaledskin.model.friction.FrictionPath.resume`
    of the compression's), None for the frictionless probe of the landscape."""
    membrane = model.design.membrane
    probed = with_probe(model, PROBE_STIFFNESS * membrane.axial_stiffness / membrane.length)
    ghost = probed.probe_dof
    if control == "force":
        free = np.sort(np.append(probed.free_dofs, ghost))
        probed = with_dead_load(probed, ghost, -1.0, free=free)  # V = -F (p - p_ref)
    base = compression_problem(probed, friction)
    load = probed.n_dof - 1

    def prescribe(q_ext: np.ndarray, t: float) -> np.ndarray:
        q_ext = base.prescribe(q_ext, end_shortening)
        q_ext[load if control == "force" else ghost] = t
        return q_ext

    scale = base.scale
    if control == "force":  # the load DOF's "reaction" is a displacement: no load level
        scale = scale.copy()
        scale[load] = 0.0
    y0 = model.midpoint.position(model.q_ref)[1]
    length, ei = membrane.length, membrane.bending_stiffness
    said = ((lambda t: f"F_T* = {t * length**2 / ei:+.4g}") if control == "force" else
            (lambda t: f"delta_T* = {(t - y0) / length:+.4f}"))
    return probed, replace(base, prescribe=prescribe, bias=None, scale=scale,
                           parameter_scale=(ei / length**2 if control == "force" else
                                            base.parameter_scale),
                           describe=said)


@dataclass(frozen=True)
class Mode:
    """An equilibrium of the free system met along the probe path."""

    kind: str | None
    delta_T_star: float
    U_star: float
    stable: bool
    stable_from_slope: bool
    lowest_eigenvalue: float
    barriers: dict = field(default_factory=dict)
    #: True when ``delta_T_star`` and ``U_star`` are those of the equilibrium itself (Newton
    #: on the free system from the probe state), False when interpolated between states
    refined: bool = False

    @property
    def checks_agree(self) -> bool:
        """Whether the two stability checks agree: the free system's tangent (``stable``)
        and the slope of ``F_T`` across the zero (``stable_from_slope``)."""
        return self.stable == self.stable_from_slope

    @property
    def verdict(self) -> str:
        """``"stable"`` or ``"unstable"`` (from the tangent), with the slope's dissent said
        where the two checks disagree."""
        word = "stable" if self.stable else "unstable"
        if self.checks_agree:
            return word
        slope = "stable" if self.stable_from_slope else "unstable"
        return f"{word} (the slope of F_T says {slope})"

    def to_dict(self) -> dict:
        return {"kind": self.kind, "delta_T_star": self.delta_T_star, "U_star": self.U_star,
                "stable": self.stable, "stable_from_slope": self.stable_from_slope,
                "checks_agree": self.checks_agree,
                "lowest_eigenvalue_scaled": self.lowest_eigenvalue,
                "barriers": self.barriers, "refined": self.refined}

    @classmethod
    def from_dict(cls, data: dict) -> Mode:
        """The mode written by :meth:`to_dict` (``checks_agree`` follows from the rest)."""
        return cls(kind=data["kind"], delta_T_star=data["delta_T_star"],
                   U_star=data["U_star"], stable=data["stable"],
                   stable_from_slope=data["stable_from_slope"],
                   lowest_eigenvalue=data["lowest_eigenvalue_scaled"],
                   barriers=dict(data.get("barriers") or {}),
                   refined=data.get("refined", False))


@dataclass(frozen=True, repr=False)
class LandscapeResult:
    """The probe path, its modes, bifurcations, folds and verdicts.

    The arrays follow the path as a parametric curve: from the far end of the sweep
    outward back to the start mode I, then across toward and past its mirror image. Where
    the path has folds (it turns back in ``delta_T*``, passed by arc length) it is not a
    function of ``delta_T*``, and the arrays are not sorted by it. ``branch`` says which
    sweep reached each probe state: 1 the sweep across, 0 the sweep outward.
    """

    design: Design
    model: Model = field(repr=False)
    end_shortening_star: float
    delta_T_star: np.ndarray
    F_T_star: np.ndarray
    U_star: np.ndarray
    n_contacts: np.ndarray
    branch: np.ndarray
    states: tuple = field(repr=False)
    contacts: tuple = field(repr=False)
    modes: tuple[Mode, ...]
    bifurcations: tuple[float, ...]
    jammed: bool
    status: Status
    message: str
    U0: float
    settings: SolverSettings = SolverSettings()
    version: str = __version__
    #: the compression to ``delta_L*`` the probe started from (its own, coarse, steps)
    start: CompressionResult | None = field(default=None, repr=False)
    #: where the probe jammed: ``limit`` (the name of the :class:`~scaledskin.design.Limits`
    #: crossed), its ``value``, and ``delta_T_star``, ``F_T_star``, ``U_star`` of the first
    #: state beyond it; None when it did not
    jam: dict | None = None
    #: whether the probe carried the strip to the mirrored mode I (False: it jammed, or
    #: the solver failed on the way: see ``status``)
    reached_mirror: bool = True
    #: the folds of the probe path (limit points in the probe position, where the path
    #: turns back), each ``{"delta_T_star", "F_T_star", "U_star"}`` at the fold, and
    #: ``snap``: True where the path turned back for good and snapped from there
    folds: tuple = ()
    #: the load cycle of ``cycle=True`` (:mod:`.probe_loop`): the probe across and back
    #: with the scales' friction; None without one
    loop: ProbeLoop | None = field(default=None, repr=False)

    @property
    def cycle(self) -> bool:
        """Whether the landscape has a load cycle (:attr:`loop`)."""
        return self.loop is not None

    @property
    def dissipated_per_cycle(self) -> float | None:
        """The energy the loop dissipated (force length; None: no loop)."""
        return self.loop.dissipated_per_cycle if self.loop is not None else None

    def __repr__(self) -> str:
        modes = ", ".join(f"{m.kind} {m.delta_T_star:+.3f} {m.verdict}" for m in self.modes)
        return (f"<LandscapeResult {self.design.name or 'design'!r}: {self.status}"
                f"{' (jammed)' if self.jammed and self.status is not Status.JAMMED else ''}, "
                f"{len(self.delta_T_star)} probe states "
                f"at delta_L* = {self.end_shortening_star:g}, modes: {modes or 'none'}; "
                f"mode II {self.mode_ii_verdict}>")

    def columns(self) -> dict[str, np.ndarray]:
        """One array per quantity, one entry per probe state (``landscape.csv``):
        ``delta_T_star``, ``F_T_star``, ``U_star``, ``n_contacts``, ``branch``."""
        return {"delta_T_star": self.delta_T_star, "F_T_star": self.F_T_star,
                "U_star": self.U_star, "n_contacts": self.n_contacts, "branch": self.branch}

    def to_pandas(self):
        """:meth:`columns` as a pandas DataFrame, one row per probe state."""
        return data_frame(self.columns())

    def modes_to_pandas(self):
        """The modes as a pandas DataFrame, one row each (barriers as ``barrier_left`` and
        ``barrier_right``, in ``U0``)."""
        rows = [{**{k: v for k, v in m.to_dict().items() if k != "barriers"},
                 "barrier_left": m.barriers.get("left"), "barrier_right": m.barriers.get("right")}
                for m in self.modes]
        names = ["kind", "delta_T_star", "U_star", "stable", "stable_from_slope", "checks_agree",
                 "lowest_eigenvalue_scaled", "refined", "barrier_left", "barrier_right"]
        return data_frame({n: np.array([r[n] for r in rows], dtype=object) for n in names})

    @property
    def mode_ii(self) -> Mode | None:
        """The mode II nearest ``delta_T* = 0``, if any."""
        candidates = [m for m in self.modes if m.kind == "II"]
        return min(candidates, key=lambda m: abs(m.delta_T_star)) if candidates else None

    @property
    def mode_ii_barrier(self) -> float | None:
        """Mode II's stability margin in energy, ``U0`` units: the smaller barrier to its
        neighbouring modes when it is stable, -1 when it is unstable (or has no
        neighbour), None when the probe did not reach the mirrored mode I or there is no
        mode II."""
        mode = self.mode_ii
        if mode is None or not self.reached_mirror:
            return None
        return min(mode.barriers.values()) if mode.stable and mode.barriers else -1.0

    @property
    def mode_ii_verdict(self) -> str:
        """``jammed``, ``failed`` (the solver stopped the probe before the mirrored mode I),
        ``no II``, ``stable`` (a positive barrier) or ``unstable``."""
        if self.jammed:
            return "jammed"
        if not self.reached_mirror:
            return "failed"
        barrier = self.mode_ii_barrier
        if barrier is None:
            return "no II"
        return "stable" if barrier > 0 else "unstable"


def _bare(design: Design) -> Design:
    return design.model_copy(update={"scales": (), "bond": None, "name": "bare"})


def bare_mode_energy(design: Design, end_shortening_star: float,
                     settings: SolverSettings) -> float:
    """``U0``: the energy of the bare membrane's mode I at ``delta_L*``, the landscape's
    energy unit (force length). A pure function of the membrane, its imperfection and mesh,
    computed once per process for each and reused by every landscape on that membrane."""
    bare = _bare(design).model_copy(update={"name": None, "contact": Contact(),
                                            "limits": Limits(),
                                            "classification": Classification()})
    return _bare_mode_energy(bare.model_dump_json(), float(end_shortening_star), settings)


@functools.lru_cache(maxsize=128)
def _bare_mode_energy(bare_json: str, end_shortening_star: float,
                      settings: SolverSettings) -> float:
    bare = Design.model_validate_json(bare_json)
    delta_l = end_shortening_star * bare.membrane.length
    with exempt_from_budget():  # the energy unit: a small study, and a signal still stops it
        result = compress(bare, to=delta_l, steps=_compression_steps(end_shortening_star),
                          settings=settings, allow_large=True)
    if result.status is Status.INTERRUPTED:
        raise _Interrupted(result.message)
    if result.status is not Status.CONVERGED:
        raise RuntimeError(f"the bare membrane's mode I (U0) did not converge: {result.message}")
    return float(result.energy[-1])


def _compression_steps(end_shortening_star: float) -> int:
    return max(20, int(200 * end_shortening_star))


def _mode_at(model, problem, q: np.ndarray, settings: SolverSettings) -> tuple[bool, float]:
    """Stability of the free system (no probe) at a mode.

    From ``q``, the probe state nearest the zero of ``F_T``, the free system descends the
    energy (:func:`~scaledskin.solve.newton.newton` with the stability check). A stable
    mode is a local minimum: the descent converges next to it, to a positive definite
    tangent. From an unstable mode it slides away to another state; the descent runs in
    chunks of :data:`MODE_CHUNK` Newton iterations (the iteration is memoryless, so the
    iterates are those of one run) and stops once the mid-point is
    ``classification.mode_reach_star`` (1 % by default) of ``L_m`` from the mode: a state
    that far is not this mode. Returns the verdict and the lowest eigenvalue
    of the scaled free tangent at the mode.
    """
    reach = model.design.classification.mode_reach_star * model.design.membrane.length
    y_mode = model.midpoint.position(q)[1]
    chunk = replace(settings, max_iterations=MODE_CHUNK)
    result, spent = None, 0
    while spent < settings.max_iterations:
        result = newton(problem, q if result is None else result.q, chunk)
        spent += max(result.iterations, 1)
        moved = abs(model.midpoint.position(result.q)[1] - y_mode)
        if result.converged or moved >= reach or not result.finite:
            break
    stable = bool(result.converged and moved < reach
                  and linalg.cholesky(result.evaluation.tangent) is not None)
    # the eigenvalue at the mode: where the descent settled if stable, else where it began
    ev = result.evaluation if stable else evaluate(model, q, True)
    s = model.dof_scale[model.free_dofs] / np.sqrt(model.energy_scale)
    return stable, linalg.lowest_mode(linalg.scaled(ev.tangent, s))[0]


def _refine(model, probe, lower, upper, settings: SolverSettings):
    """The equilibrium of the free system between two probe states whose probe forces have
    opposite signs: the probe position where the probe force vanishes (Brent's method on
    the probe's own equilibrium path; each trial is one Newton solve of the probed model
    from the nearer state), which makes the probed equilibrium a free one, a minimum or a
    saddle alike. Returns the state (with the probe DOF) and its strip energy (force
    length), or None where the force does not vanish continuously between the two (a
    branch switch, a solver failure)."""
    n = model.n_dof
    starts = {float(lower[n]): lower, float(upper[n]): upper}  # probe position -> state
    solved = {}

    def force(t):  # the probe force of the probed equilibrium at t (from the nearest state)
        start = min(starts.items(), key=lambda item: abs(item[0] - t))[1]
        result = newton(probe, probe.prescribe(start, t), settings)
        if not (result.converged and result.finite):
            raise _NoRoot
        starts[t], solved[t] = result.q, result
        return float(result.evaluation.gradient[n])

    scale = model.design.membrane.bending_stiffness / model.design.membrane.length**2
    try:
        a, b = sorted(starts)
        fa, fb = force(a), force(b)
        if fa * fb > 0.0:
            return None
        # an equilibrium's energy is stationary: 1e-9 L_m in position is far below
        # round-off in energy
        t = a if fa == 0.0 else b if fb == 0.0 else brentq(
            force, a, b, xtol=1e-9 * model.design.membrane.length, rtol=1e-12, maxiter=60)
        if t not in solved:
            force(t)
        result = solved[t]
    except (_NoRoot, ValueError, RuntimeError):
        return None
    if abs(result.evaluation.gradient[n]) > 1e-6 * scale:  # a jump, not a zero
        return None
    ev = result.evaluation
    return result.q, float(ev.membrane_energy + ev.contact_energy)


class _NoRoot(Exception):
    """A probe solve failed while refining a mode."""


def _find_modes(model, probe, t_star, f_star, u_star, states, settings, u0) -> list[Mode]:
    """The zeros of ``F_T*`` along the probe path, each refined as an equilibrium of the free
    system (:func:`_refine`): its ``delta_T*`` and ``U*`` are the equilibrium's, not an
    interpolation between probe states, so they do not depend on the probe's steps. A zero
    that does not refine (a jump of the path) keeps the interpolated values."""
    modes, segments = [], []
    free_problem = compression_problem(model)  # the strip without the probe
    y0 = model.midpoint.position(model.q_ref)[1]
    length = model.design.membrane.length
    n = model.n_dof
    a, b = f_star[:-1], f_star[1:]
    for i in np.flatnonzero(((a < 0) & (b >= 0)) | ((a > 0) & (b <= 0))):
        w = f_star[i] / (f_star[i] - f_star[i + 1])
        slope = (f_star[i + 1] - f_star[i]) / (t_star[i + 1] - t_star[i])
        # a study being stopped keeps the interpolated zeros: a refinement costs solves
        refined = (None if stop_reason() is not None else
                   _refine(model, probe, states[i], states[i + 1], settings))
        if refined is not None:
            q_eq, energy = refined
            at = float((model.midpoint.heights(q_eq[None, :n])[0] - y0) / length)
            u_mode, q_mode = energy / u0, q_eq[:n]
        else:
            at = float(t_star[i] + w * (t_star[i + 1] - t_star[i]))
            u_mode = float(u_star[i] + w * (u_star[i + 1] - u_star[i]))
            q_mode = states[i if w < 0.5 else i + 1][:n]
        stable, lowest = _mode_at(model, free_problem, q_mode, settings)
        modes.append(Mode(classify_mode(model, q_mode), at, float(u_mode), stable,
                          bool(slope > 0), lowest, refined=refined is not None))
        segments.append(int(i))
    return _with_barriers(modes, segments, u_star)


def _with_barriers(modes, segments, u_star) -> list[Mode]:
    """Each mode's barrier to each neighbouring mode along the path, ``U0`` units (mode
    ``k`` lies between probe states ``segments[k]`` and ``segments[k] + 1``; "left" is the
    neighbour before it along the path, "right" the one after). Where the neighbour is a
    refined unstable equilibrium (a saddle of the free system, the top of the pass) the
    barrier is the difference of the two equilibria's energies, which no probe step
    changes; otherwise (a neighbour that is stable, or not refined) it is the highest
    probe state between them along the path. An unstable mode has none (it is a top, not
    a well)."""
    out = []
    for k, mode in enumerate(modes):
        barriers = {}
        for side, other in (("left", k - 1), ("right", k + 1)):
            if mode.stable and 0 <= other < len(modes):  # a saddle is a top, not a well
                neighbour = modes[other]
                if mode.refined and neighbour.refined and not neighbour.stable:
                    peak = neighbour.U_star
                else:
                    lo, hi = sorted((segments[k], segments[other]))
                    between = u_star[lo + 1:hi + 1]
                    peak = max(between.max(initial=-np.inf), neighbour.U_star)
                barriers[side] = float(peak - mode.U_star)
        out.append(replace(mode, barriers=barriers))
    return out


def _sweep(problem, model, q_start, start, stop, steps, settings, progress=None):
    """Follow the probe from ``start`` to ``stop`` (mid-point heights, length); the path
    ends ``jammed`` at the first state beyond one of the design's limits, and ``crossed``
    (the sweep's second value) says which: ``(name, value)``."""
    targets = np.linspace(start, stop, steps + 1)
    crossed: list[tuple[str, float]] = []
    limits = model.design.limits.model_dump()

    def jammed(point):
        beyond = limit_crossed(model, point.q, point.evaluation, limits)
        if beyond is not None:
            crossed.append(beyond)
            return Status.JAMMED
        return None

    path = follow_path(problem, q_start, targets, settings, progress=progress, stop=jammed)
    if path.status is Status.JAMMED and crossed:  # said in delta_T*, not the probe's mm
        n, length = model.n_dof, model.design.membrane.length
        y0 = model.midpoint.position(model.q_ref)[1]
        at = (model.midpoint.heights(path.points[-1].q[None, :n])[0] - y0) / length
        path = replace(path, message=f"jammed at delta_T* = {at:+.4f}: "
                       f"{describe_limit(*crossed[0])}")
    return path, (crossed[0] if crossed else None)


def landscape(design: Design, end_shortening_star: float = 0.1, steps: int = 120,
              reach: float = 1.4, settings: SolverSettings | None = None,
              progress=None, max_seconds: float | None = None,
              allow_large: bool = False, cycle: bool = False) -> LandscapeResult:
    """Probe the energy landscape of a design at ``delta_L* = end_shortening_star``
    (gradual underflow to zero is never an error here).

    Parameters
    ----------
    design : Design
    end_shortening_star : float
        ``delta_L / L_m`` held during the probe (1e-9 to 0.5).
    steps : int
        Probe steps across the whole sweep (split over the two directions), at least 2 (the
        command line asks for 8).
    reach : float
        The sweep runs from the start mode I ``delta_T0`` to ``-reach delta_T0`` and out to
        ``reach delta_T0``.
    settings : SolverSettings, optional
    progress : callable, optional
        ``progress(done, total)`` after each step of the start compression and of the
        probe: steps done, steps in all (the same call as
        :func:`~.compression.compress`'s).
    max_seconds : float, optional
        Time budget, seconds: past it the study ends with status ``interrupted``, with the
        probe states converged so far (modes among them are not refined).
    allow_large : bool
        Run a study estimated beyond the size limits (:mod:`.size`).
    cycle : bool
        Also push the probe across and bring it back to the start, with the scales'
        friction (:mod:`.probe_loop`): a hysteresis loop and the energy it dissipates
        (:attr:`LandscapeResult.loop`, :attr:`LandscapeResult.dissipated_per_cycle`).
    """
    star = check_arguments(design, end_shortening_star, steps, max_seconds, allow_large)
    with np.errstate(under="ignore"), time_budget(max_seconds):
        return _landscape(design, star, int(steps), reach, settings, progress, cycle)


def check_arguments(design: Design, end_shortening_star: float, steps: int,
                    max_seconds: float | None = None, allow_large: bool = False) -> float:
    """Check the arguments of :func:`landscape` (and the study's size) without running it:
    raise :class:`StudyArgumentError` (or :class:`~.size.StudyTooLarge`) naming the one at
    fault; return ``end_shortening_star`` as a float."""
    star = number_argument(end_shortening_star, "end_shortening_star")
    if not ROUNDOFF <= star < 0.5:
        raise StudyArgumentError(
            f"end_shortening_star = {end_shortening_star!r} must lie in [{ROUNDOFF:g}, 0.5): "
            "a shortening of L_m / 2 or more folds the strip flat, and one below "
            f"{ROUNDOFF:g} L_m is lost to round-off", "end_shortening_star")
    steps = steps_argument(steps, 2, " (the probe's sweep across and outward)")
    check_max_seconds(max_seconds)
    if not allow_large:  # the estimate only decides a refusal
        check_size(design, _compression_steps(star) + steps + 1)
    return star


def _landscape(design: Design, end_shortening_star: float = 0.1, steps: int = 120,
               reach: float = 1.4, settings: SolverSettings | None = None,
               progress=None, cycle: bool = False) -> LandscapeResult:
    """The body of :func:`landscape`."""
    settings = settings or PROBE_SETTINGS
    length = design.membrane.length
    delta_l = end_shortening_star * length
    steps_in = _compression_steps(end_shortening_star)
    across_steps = int(steps * (1 + reach) / (2 * reach))
    outward_steps = max(4, int(steps * (reach - 1) / (2 * reach)))
    ticks = _Progress(progress, steps_in + (3 if cycle else 1) * across_steps
                      + outward_steps)
    start = compress(design, to=delta_l, steps=steps_in, settings=settings, allow_large=True,
                     progress=ticks.at(0))
    if start.status is not Status.CONVERGED:  # no start mode: nothing to probe
        result = _unprobed(design, start, settings, end_shortening_star)
        if settings.raise_on_failure:
            raise StudyFailed(result)
        return result
    if not design.scales and design.bond is None:
        u0 = float(start.energy[-1])  # a bare design's own mode I is its U0
    else:
        try:
            u0 = bare_mode_energy(design, end_shortening_star, settings)
        except _Interrupted as stopped:
            return _unprobed(design, start, settings, end_shortening_star, Status.INTERRUPTED,
                             f"the bare membrane's mode I (U0): {stopped}")
    model = start.model
    _, problem = probe_problem(model, delta_l)
    y0 = model.midpoint.position(model.q_ref)[1]
    t0 = float(start.mid_deflection[-1])
    q0 = np.append(start.states[-1], y0 + t0)
    across, crossed = _sweep(problem, model, q0, y0 + t0, y0 - reach * t0, across_steps,
                             settings, ticks.at(steps_in))
    outward, _ = _sweep(problem, model, q0, y0 + t0, y0 + reach * t0, outward_steps,
                        settings, ticks.at(steps_in + across_steps))
    result = _assemble(design, model, problem, start, u0, across, outward, y0, settings,
                       end_shortening_star, crossed)
    if cycle:
        loop = probe_loop(model, lambda friction: probe_problem(model, delta_l,
                                                                friction=friction),
                          q0, start.friction_history, y0 + t0, y0 - reach * t0,
                          across_steps, settings,
                          ticks.at(steps_in + across_steps + outward_steps))
        result = replace(result, loop=loop)
    if settings.raise_on_failure and result.status is not Status.CONVERGED:
        raise StudyFailed(result)
    return result


class _Progress:
    """``progress(done, total)`` over the parts of a landscape: each part reports its own
    steps done (``at(offset)`` makes its callback), the total runs on."""

    def __init__(self, progress, total: int):
        self.progress, self.total = progress, total

    def at(self, offset: int):
        if self.progress is None:
            return None
        return lambda done, *_: self.progress(offset + done, self.total)


class _Interrupted(Exception):
    """The bare membrane's compression (``U0``) was stopped by a signal."""


def _unprobed(design, start, settings, star, status=None, message=None) -> LandscapeResult:
    """The result of a landscape whose start compression failed: its status and message
    (or those given), no probe states."""
    empty = np.zeros(0)
    locked = status is None and start.status is Status.JAMMED and start.jam is not None
    jam = None
    if locked:  # the start compression locked: the probe never starts, the design jams
        mid = start.mid_deflection[-1] if len(start.mid_deflection) else 0.0
        jam = {"limit": start.jam["limit"], "value": start.jam["value"],
               "delta_T_star": float(mid / design.membrane.length), "F_T_star": 0.0,
               "U_star": None, "at": "start compression",
               "delta_L_star": float(start.jam["delta_L"] / design.membrane.length)}
    return LandscapeResult(
        design=design, model=start.model, end_shortening_star=star, delta_T_star=empty,
        F_T_star=empty, U_star=empty, n_contacts=np.zeros(0, dtype=int),
        branch=np.zeros(0, dtype=int), states=(), contacts=(), modes=(), bifurcations=(),
        jammed=locked, status=status or start.status,
        message=message or f"start compression to delta_L* = {star:g}: {start.message}",
        U0=float("nan"), settings=settings, start=start, reached_mirror=False, jam=jam)


def _status(across, outward, past_mirror: bool) -> Status:
    """The study's status. The sweep across decides, up to the mirrored mode I: a jam there
    is the ``jammed`` verdict. Beyond the mirror (the rest of the across sweep) and beyond
    the start mode (the outward sweep) the probe only adds context, so a jam there is no
    failure (it is in the message); any other way of stopping is."""
    context = (Status.CONVERGED, Status.JAMMED)
    if across.status is not Status.CONVERGED and not (past_mirror
                                                      and across.status in context):
        return across.status
    if outward.status not in context:
        return outward.status
    return Status.CONVERGED


def _assemble(design, model, probe, start, u0, across, outward, y0, settings, star, crossed):
    membrane = design.membrane
    n = model.n_dof
    points = list(reversed(outward.points[1:])) + list(across.points)
    branch = np.array([0] * (len(outward.points) - 1) + [1] * len(across.points))
    y = (model.midpoint.heights(np.array([p.q[:n] for p in points])) if points
         else np.zeros(0))
    f_t = np.array([p.evaluation.gradient[n] for p in points])
    # the strip's energy, without the probe spring's
    u = np.array([p.evaluation.membrane_energy + p.evaluation.contact_energy for p in points])
    # the path's own order, a parametric curve, oriented from its -y end to its +y end
    # (increasing delta_T* wherever the path has no fold)
    flip = len(points) > 1 and y[0] > y[-1]
    order = np.arange(len(points))[::-1] if flip else np.arange(len(points))
    t_star = (y[order] - y0) / membrane.length
    f_star = f_t[order] * membrane.length**2 / membrane.bending_stiffness
    u_star = u[order] / u0
    states = tuple(points[i].q for i in order)
    # jammed: the probe could not carry the strip across to the mirrored mode I
    reached = (across.points[-1].t - y0) / membrane.length if across.points else 0.0
    start_star = (start.mid_deflection[-1]) / membrane.length
    past_mirror = reached * np.sign(start_star) <= -abs(start_star)
    jammed = across.status is Status.JAMMED and not past_mirror
    jam = None
    if jammed:  # the state beyond the limit (or the turning point) ended the sweep
        last = across.points[-1]
        crossed = crossed or ("turning_point", float("nan"))
        jam = {"limit": crossed[0], "value": float(crossed[1]),
               "reason": (describe_limit(*crossed) if crossed[0] != "turning_point" else
                          across.message),
               "delta_T_star": float((model.midpoint.heights(last.q[None, :n])[0] - y0)
                                     / membrane.length),
               "F_T_star": float(last.evaluation.gradient[n] * membrane.length**2
                                 / membrane.bending_stiffness),
               "U_star": float((last.evaluation.membrane_energy
                                + last.evaluation.contact_energy) / u0)}
    modes = _find_modes(model, probe, t_star, f_star, u_star, states, settings, u0)
    bifurcations = tuple(sorted((b - y0) / membrane.length
                                for b in across.bifurcations + outward.bifurcations))
    folds = (_folds(outward, model, y0, u0, reverse=True)
             + _folds(across, model, y0, u0, reverse=False))
    folds = folds[::-1] if flip else folds
    status = _status(across, outward, past_mirror)
    message = "; ".join(f"{name} sweep: {_sweep_message(p, name, past_mirror)}"
                        for name, p in (("across", across), ("outward", outward))
                        if p.message)
    return LandscapeResult(
        design=design, model=model, end_shortening_star=star, delta_T_star=t_star,
        F_T_star=f_star, U_star=u_star,
        n_contacts=np.array([points[i].contacts for i in order], dtype=int),
        branch=branch[order], states=states,
        contacts=tuple(points[i].evaluation.contacts for i in order), modes=tuple(modes),
        bifurcations=bifurcations, jammed=jammed, status=status, message=message, U0=u0,
        settings=settings, start=start, jam=jam, reached_mirror=bool(past_mirror),
        folds=folds,
    )


def _sweep_message(path, name: str, past_mirror: bool) -> str:
    """A sweep's message as the landscape reports it. A limit met where the probe only
    adds context (the across sweep past the mirrored mode I, or the outward sweep) ends
    that sweep but is no jam of the design: said as where the sweep stopped, so that a
    row whose status is ``converged`` does not read "jammed"."""
    context = path.status is Status.JAMMED and (name == "outward" or past_mirror)
    if not context or not path.message.startswith("jammed at "):
        return path.message
    where = "beyond the mirrored mode I" if name == "across" else "beyond the start mode"
    return "stopped " + where + " at " + path.message.removeprefix("jammed at ")


def _folds(path, model, y0, u0, reverse: bool) -> tuple[dict, ...]:
    """The folds of one probe sweep as ``{"delta_T_star", "F_T_star", "U_star", "snap"}``,
    each interpolated at the fold from its three states (:class:`~.path.Fold`), in the
    order of the landscape's arrays (``reverse`` for the outward sweep)."""
    membrane = model.design.membrane
    n = model.n_dof
    snapped = {i - 1 for i in path.snaps}
    out = []
    for fold in path.folds:
        around = [path.points[i] for i in range(fold.index - 1, fold.index + 2)
                  if 0 <= i < len(path.points)]
        weights = fold.weights if len(around) == 3 else (1.0,)
        if len(around) != 3:
            around = [path.points[fold.index]]
        y = model.midpoint.heights(np.array([p.q[:n] for p in around]))
        f = np.array([p.evaluation.gradient[n] for p in around])
        u = np.array([p.evaluation.membrane_energy + p.evaluation.contact_energy
                      for p in around])
        w = np.asarray(weights)
        out.append({"delta_T_star": float((w @ y - y0) / membrane.length),
                    "F_T_star": float(w @ f * membrane.length**2
                                      / membrane.bending_stiffness),
                    "U_star": float(w @ u / u0), "snap": fold.index in snapped})
    return tuple(reversed(out)) if reverse else tuple(out)
