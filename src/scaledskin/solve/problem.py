"""What the solvers see of a model: callables and index arrays, nothing else.

The solvers import nothing from the model: a :class:`Problem` hands them the objective and
how the DOFs are scaled and split, and they never change it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np

__all__ = ["Problem"]


@dataclass(frozen=True)
class Problem:
    """The objective of a path and how its DOFs are scaled and split.

    Attributes
    ----------
    evaluate : callable
        ``evaluate(q, with_hessian) -> evaluation`` with ``energy`` (float), ``gradient``
        (n,) and ``tangent`` (the banded free-free Hessian, see :mod:`.linalg`, or None).
    energy : callable
        ``energy(q) -> float``, the same potential without derivatives (line searches).
    prescribe : callable
        ``prescribe(q, t)`` returns a copy of ``q`` with the prescribed DOFs at their
        values for the path parameter ``t``.
    free : (m,) int array
        The unknown DOFs.
    scale : (n,) array
        DOF scales (length units for positions, 1 for rotations).
    energy_scale : float
        Energy that makes residuals dimensionless, force length.
    bias : callable, optional
        ``bias(q)``, a vector whose projection on an unstable eigenvector picks the side of
        a branch switch.
    parameter_scale : float
        Scale of the path parameter ``t`` (length for an end shortening or a probe
        position): it weighs ``t`` against the scaled DOFs in the arc length of a
        continuation (:mod:`.arclength`) and sets its difference step.
    compiled : optional
        An object whose ``newton(problem, q0, settings)`` runs the solve of
        :func:`.newton.newton` compiled whole and returns its result, or None to hand the
        step back (see :mod:`scaledskin.studies.fast_newton`).
    describe : callable, optional
        ``describe(t) -> str``, the path parameter in the quantity the user reads
        (``"delta_T* = +0.1234"``, ``"delta_L = 2.05 mm"``), for messages (:meth:`where`).
    commit : callable, optional
        ``commit(q, evaluation)``, called with each state the path follower accepts, in
        order: a path-dependent objective (friction, :mod:`scaledskin.model.friction`)
        steps its history there, and every later evaluation starts from it.
    admissible : callable, optional
        ``admissible(evaluation) -> bool`` at a converged state: False where the state
        may not end its step (friction's: a contact touched in the step),
        and the follower cuts the step (down to :data:`~.path.ADMISSIBLE_FLOOR` of it).
    measure : callable, optional
        ``measure(before, after)``, called by the path follower with the last accepted
        :class:`~.path.PathPoint` and the next, before the next is committed: a
        path-dependent problem's work integrated step by step while its history is still
        the step's start (:class:`~.quadrature.StepMeter`).
    refine : callable, optional
        ``refine(evaluation) -> bool`` at a state Newton found converged: True where the
        objective was solved with data that state changes (friction's Coulomb limits,
        lagged), and the iterations go on with the new data.
    """

    evaluate: Callable
    energy: Callable
    prescribe: Callable
    free: np.ndarray
    scale: np.ndarray
    energy_scale: float
    bias: Callable | None = None
    parameter_scale: float = 1.0
    compiled: object | None = None
    describe: Callable[[float], str] | None = None
    commit: Callable | None = None
    refine: Callable | None = None
    measure: Callable | None = None
    admissible: Callable | None = None

    def where(self, t: float) -> str:
        """The path parameter ``t`` as messages say it (:attr:`describe`, else ``t = ...``)."""
        return self.describe(float(t)) if self.describe is not None else f"t = {t:.6g}"

    @cached_property
    def is_free(self) -> np.ndarray:
        """(n,) bool, True at the free DOFs."""
        mask = np.zeros(len(self.scale), dtype=np.bool_)
        mask[self.free] = True
        return mask
