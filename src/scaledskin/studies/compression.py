"""Compression study (SPEC 3.1): prescribed end shortening, axial reaction, energy, shape.

``compress(design, to, steps)`` is a pure function of the design and its settings: it builds
the model, follows the equilibrium path from ``delta_L = 0`` to ``to`` in equal steps
(cut and regrown where needed) and returns a :class:`CompressionResult` with one entry per
converged state.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._version import __version__
from ..design import Design
from ..model.assembly import Model, build_model
from ..model.compiled import compiled_potential
from ..model.energy import energy, evaluate
from ..solve.interrupt import time_budget
from ..solve.newton import SolverSettings
from ..solve.path import PathResult, follow_path
from ..solve.problem import Problem
from ..solve.status import Status, StudyArgumentError, StudyFailed
from .arguments import ROUNDOFF, check_max_seconds, number_argument, steps_argument
from .fast_newton import CompiledNewton
from .observables import classify_mode, closed_gaps, curvature_profile, hinge_curvatures
from .size import check_size

__all__ = ["CompressionResult", "check_arguments", "compress", "critical_force", "data_frame"]


def _compiled(model: Model) -> CompiledNewton | None:
    potential = compiled_potential(model)
    return None if potential is None else CompiledNewton(potential)


def compression_problem(model: Model) -> Problem:
    """The model under displacement control of the right clamp's x (``delta_L = t``)."""
    x_end = model.q_ref[model.driven_dof]
    # the imperfection picks the side: past F_cr the near-straight branch bows the other way
    imperfection = np.where(np.arange(model.n_dof) % 3 == 1, model.q_ref, 0.0)

    fixed = np.setdiff1d(np.arange(model.n_dof), model.free_dofs)

    def prescribe(q: np.ndarray, t: float) -> np.ndarray:
        q = q.copy()
        q[fixed] = model.q_ref[fixed]
        q[model.driven_dof] = x_end - t
        return q

    return Problem(
        evaluate=lambda q, with_hessian=True: evaluate(model, q, with_hessian),
        energy=lambda q: energy(model, q),
        prescribe=prescribe,
        free=model.free_dofs,
        scale=model.dof_scale,
        energy_scale=model.energy_scale,
        bias=lambda q: imperfection,
        compiled=_compiled(model),
    )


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
class CompressionResult:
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
    status: Status = Status.CONVERGED
    message: str = ""
    cuts: int = 0
    bifurcations: tuple[float, ...] = ()
    requested_to: float = 0.0
    requested_steps: int = 0
    settings: SolverSettings = SolverSettings()
    version: str = __version__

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
            "membrane_strain": self.membrane_strain, "stable": self.stable,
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
    def first_contact_delta_L(self) -> float | None:
        """End shortening of the first state with a scale-to-scale contact (None: never)."""
        touching = np.flatnonzero(self.n_contacts > 0)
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


def _result(design, model, path: PathResult, to, steps, settings) -> CompressionResult:
    pts = path.points
    ev = [p.evaluation for p in pts]
    mid0 = model.midpoint.position(model.q_ref)[1]
    return CompressionResult(
        design=design, model=model,
        end_shortening=np.array([p.t for p in pts]),
        force=np.array([-e.gradient[model.driven_dof] for e in ev]),
        energy=np.array([e.energy for e in ev]),
        membrane_energy=np.array([e.membrane_energy for e in ev]),
        contact_energy=np.array([e.contact_energy for e in ev]),
        mid_deflection=(model.midpoint.heights(np.array([p.q for p in pts])) - mid0
                        if pts else np.zeros(0)),
        n_contacts=np.array([p.contacts for p in pts], dtype=int),
        stable=np.array([p.stable for p in pts], dtype=bool),
        iterations=np.array([p.iterations for p in pts], dtype=int),
        states=tuple(p.q for p in pts), contacts=tuple(e.contacts for e in ev),
        membrane_strain=np.array([model.beams.max_strain(p.q) for p in pts]),
        status=path.status, message=path.message, cuts=path.cuts,
        bifurcations=path.bifurcations, requested_to=float(to), requested_steps=int(steps),
        settings=settings,
    )


def compress(design: Design, to: float, steps: int = 100,
             settings: SolverSettings | None = None, progress=None,
             max_seconds: float | None = None, allow_large: bool = False) -> CompressionResult:
    """Compress a design by end shortening from 0 to ``to`` in ``steps`` equal steps.

    Parameters
    ----------
    design : Design
    to : float
        Final end shortening ``delta_L``, length units (``1e-9 L_m`` to ``L_m``).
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

    Returns
    -------
    CompressionResult
    """
    to = check_arguments(design, to, steps, max_seconds, allow_large)
    settings = settings or SolverSettings()
    # gradual underflow to zero is never an error here
    with np.errstate(under="ignore"), time_budget(max_seconds):
        model = build_model(design)
        targets = np.linspace(0.0, to, int(steps) + 1)
        tick = (lambda k: progress(k, int(steps))) if progress is not None else None
        path = follow_path(compression_problem(model), model.q_ref, targets, settings, tick)
    result = _result(design, model, path, to, steps, settings)
    if settings.raise_on_failure and result.status is not Status.CONVERGED:
        raise StudyFailed(result)
    return result


def check_arguments(design: Design, to: float, steps: int, max_seconds: float | None = None,
                    allow_large: bool = False) -> float:
    """Check the arguments of :func:`compress` (and the study's size) without running it:
    raise :class:`StudyArgumentError` (or :class:`~.size.StudyTooLarge`) naming the one at
    fault; return ``to`` as a float."""
    length = design.membrane.length
    to = number_argument(to, "to")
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
