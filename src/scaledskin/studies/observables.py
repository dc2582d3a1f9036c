"""What a state shows: its mode, the membrane's curvature, which gaps are closed.

Pure functions of a model and a state vector; the studies and the reports call them.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.integrate import cumulative_trapezoid

from ..model.assembly import Model
from ..model.energy import element_coordinates
from ..solve.quadrature import NARROW_FRACTION, StepMeter, path_work, released_across
from ..solve.status import Status

__all__ = ["CRUSHED_CHORD", "adjacent_pairs", "scale_contacts", "classify_mode", "closed_gaps",
           "curvature_profile", "hinge_curvatures", "limit_crossed", "limit_values",
           "metered", "path_balance", "step_slips", "stored_energy", "work_done", "EnergyBalance"]

#: an element whose chord is below this fraction of its length is crushed: the model's
#: validity guard, which no setting switches off (the discrete membrane has left any
#: physical state: a scale pressed through the membrane, a gap squeezed to nothing)
CRUSHED_CHORD = 0.05


def _deflection(model: Model, q: np.ndarray) -> np.ndarray:
    """Transverse displacement of every membrane node, length."""
    return model.node_positions(q)[:, 1] - model.node_positions(model.q_ref)[:, 1]


def limit_values(model: Model, q: np.ndarray, evaluation) -> dict[str, float]:
    """What the design's :class:`~scaledskin.design.Limits` bound, at one state.

    ``membrane_strain``: the largest axial strain ``|l / l0 - 1|`` of the membrane's beam
    elements (``l`` the current chord). ``bond_stress_star``: the largest contact force on
    a scale per bonded area, ``F_ct / (L w)`` (``L`` the penetrated scale's length, ``w``
    the width), over the membrane's modulus; 0 without contact. ``evaluation`` is the
    state's :class:`~scaledskin.model.energy.Evaluation` (its contact records).
    """
    strain = model.beams.max_strain(q[:model.n_dof])
    stress = 0.0
    table = evaluation.contact_table
    if table is not None and table.n_records:
        packed = model.contact.packed
        first = packed.body_first_poly
        ints, floats = table.ints, table.floats
        into_b = ints[:, 5] == 1
        pen = np.where(into_b, first[ints[:, 2]] + ints[:, 4], first[ints[:, 1]] + ints[:, 3])
        membrane = model.design.membrane
        stress = float(np.max(floats[:, 1] / (packed.poly_length[pen] * membrane.width))
                       / membrane.modulus)
    return {"membrane_strain": strain, "bond_stress_star": stress}


def scale_contacts(model: Model, contacts) -> int:
    """The penetrating vertices between two scales' bodies among ``contacts`` (a state's
    :class:`~scaledskin.model.contact.BodyContact` records): a scale bearing on a clamp
    jaw is not a scale-to-scale contact (the paper's onsets count these only); a periodic
    cell's images of its scales (after its rigid bodies, :mod:`scaledskin.model.cell`)
    are scales."""
    first, last = len(model.rigid_bodies), len(model.rigid_bodies) + len(model.jaws)
    return sum(1 for c in contacts if not any(first <= b < last for b in c.bodies))


def limit_crossed(model: Model, q: np.ndarray, evaluation,
                  limits: dict | None = None) -> tuple[str, float] | None:
    """The first of the design's limits (:func:`limit_values`) that the state passes, as
    ``(name, value)``, or the validity guard ``("crushed_chord", l / l0)`` where an element's
    chord is below :data:`CRUSHED_CHORD` of its length; None where the state is within
    every one. This is what ends a study ``jammed``. ``limits``: the design's limits as a
    mapping, given by a caller that checks every state of a path (read once)."""
    limits = model.design.limits.model_dump() if limits is None else limits
    strain = model.beams.max_strain(q[:model.n_dof])
    if strain > limits["membrane_strain"]:
        return "membrane_strain", strain
    table = evaluation.contact_table
    if table is not None and table.n_records:  # the bond stress needs contacts
        stress = limit_values(model, q, evaluation)["bond_stress_star"]
        if stress > limits["bond_stress_star"]:
            return "bond_stress_star", stress
    ratio = model.beams.min_chord_ratio(q[:model.n_dof])
    if ratio < CRUSHED_CHORD:
        return "crushed_chord", ratio
    return None


def describe_limit(name: str, value: float) -> str:
    """A jam's cause in words: ``"membrane strain 0.25 (limit 0.2)"``."""
    if name == "crushed_chord":
        return (f"a membrane element crushed to {value:.3g} of its length (the model's "
                f"validity guard, {CRUSHED_CHORD:g})")
    return f"{name.replace('_', ' ')} {value:.3g}"


def classify_mode(model: Model, q: np.ndarray) -> str | None:
    """``"Ie"``, ``"Ii"``, ``"I"`` or ``"II"`` from the shape; ``None`` while still flat.

    Mode I is a single bow (C shape), mode II an S shape: the deflection changes sign and
    the smaller lobe is at least ``classification.mode_ii_lobe`` of the larger (5 % by
    default; the paper's mode II shifted toward the intrados of a one-face design has lobes
    of about 10 %). For scales on one face only, a
    bow away from that face puts them on the extrados (``Ie``), toward it on the intrados
    (``Ii``); a bare or two-faced design is plain ``I``.
    """
    y = _deflection(model, q)
    peak = np.max(np.abs(y))
    if peak < 1e-6 * model.design.membrane.length:
        return None
    lobe = model.design.classification.mode_ii_lobe
    if y.max() > lobe * peak and y.min() < -lobe * peak:
        return "II"
    faces = {f for b in model.rigid_bodies for f in b.faces}
    if len(faces) != 1:
        return "I"
    bows_up = y[np.argmax(np.abs(y))] > 0
    return "Ie" if bows_up == (faces == {"top"}) else "Ii"


def curvature_profile(model: Model, q: np.ndarray) -> dict[str, np.ndarray]:
    """Membrane curvature along its length, one value per beam element.

    ``kappa = kappa0 + (theta_2 - theta_1) / l0``, the element's mean curvature (1/length,
    positive counter-clockwise), at the element's reference mid-length ``x`` (arc length)
    and current mid-point ``x_current``; bonded (rigid) segments have zero curvature.
    """
    dofs = model.element_dofs
    turn = q[dofs[:, 5]] - q[dofs[:, 2]]
    ends = element_coordinates(model, q)
    return {
        "x": model.element_s.mean(axis=1),
        "x_current": 0.5 * (ends[:, 0] + ends[:, 3]),
        "kappa": model.curvature + turn / model.l0,
    }


def adjacent_pairs(model: Model) -> dict[str, list[tuple[int, int]]]:
    """Per face, the consecutive bodies (indices into ``rigid_bodies``) with scales there."""
    bodies = model.rigid_bodies
    order = sorted(range(len(bodies)), key=lambda i: bodies[i].s_range[0])
    pairs = {}
    for face in ("top", "bottom"):
        on_face = [i for i in order if face in bodies[i].faces]
        pairs[face] = [tuple(sorted(p)) for p in zip(on_face, on_face[1:], strict=False)]
    return pairs


def closed_gaps(model: Model, contacts) -> tuple[int, bool]:
    """Number of gaps (adjacent pairs on a face) in contact, and whether every gap of some
    face is closed."""
    touching = {c.bodies for c in contacts}
    faces = {f: pairs for f, pairs in adjacent_pairs(model).items() if pairs}
    per_face = {f: sum(p in touching for p in pairs) for f, pairs in faces.items()}
    all_closed = any(per_face[f] == len(faces[f]) for f in faces)
    return sum(per_face.values()), all_closed


def hinge_curvatures(model: Model, q: np.ndarray) -> dict[str, np.ndarray]:
    """Smeared curvature of the scaled strip at each gap: the rotation of the next body (or
    clamp) relative to the previous one over the distance between their centres
    (1/length), at the gap's mid-point ``x``. Empty for a bare strip."""
    unique = {b.s_range: b for b in reversed(model.bodies)}  # one per x-range
    bodies = sorted(unique.values(), key=lambda b: b.s_range[0])
    if len(bodies) <= 2:
        return {"x": np.zeros(0), "kappa_smeared": np.zeros(0)}
    centres = np.array([0.5 * sum(b.s_range) for b in bodies])
    rotations = np.array([q[b.dofs[2]] for b in bodies])
    gaps = np.array([0.5 * (a.s_range[1] + b.s_range[0]) for a, b in zip(bodies, bodies[1:],
                                                                          strict=False)])
    return {"x": gaps, "kappa_smeared": np.diff(rotations) / np.diff(centres)}


def work_done(model: Model, states: np.ndarray, gradients: np.ndarray) -> np.ndarray:
    """The work done on the skin from the first state to each (force length, (k,)): the
    reactions at the prescribed DOFs (the gradient there) times their moves, and a dead
    load's force ``-c q[load]`` times its target's move (:mod:`..model.load`; its ghost
    load DOF is a level, not a move), each summed by the trapezoid rule. With the energy
    the skin stores ``U`` and the dissipated ``D``, ``W = U - U_0 + D`` is the energy
    balance (second order in the step)."""
    if not len(states):
        return np.zeros(0)
    loads = [s for s in model.elements if s.kind == "load"]
    ghosts = np.concatenate([s.dofs[:, 0] for s in loads]) if loads else np.zeros(0, int)
    fixed = np.setdiff1d(np.setdiff1d(np.arange(model.n_dof), model.free_dofs), ghosts)
    work = cumulative_trapezoid(gradients[:, fixed], states[:, fixed], axis=0,
                                initial=0.0).sum(axis=1)
    for load in loads:
        for (ghost, target), c in zip(load.dofs, load.coefficient, strict=True):
            work += cumulative_trapezoid(-c * states[:, ghost], states[:, target],
                                         initial=0.0)
    return work


def stored_energy(evaluation) -> float:
    """The energy stored at a state (the stick springs' with it, and the probe spring's
    where there is one), force length."""
    return float(evaluation.stored_energy) + float(getattr(evaluation, "probe_energy", 0.0))


def step_slips(evaluation, start: bool = False) -> dict:
    """Per frictional contact of a state, ``{key: (Coulomb limit, slip)}``: the limit
    ``mu F_n`` it held (force) and the length it slipped in the step to the state
    (``start``: of the step's start, whose slips are its own step's, so 0); empty without
    friction."""
    terms = getattr(evaluation, "friction", None)
    if terms is None:
        return {}
    slips = np.zeros(len(terms.keys)) if start else terms.slips
    return dict(zip(terms.keys, zip(terms.limit.tolist(), slips.tolist(), strict=True),
                    strict=True))


def metered(problem, settings, friction) -> tuple:
    """``(problem, meter)``: a path-dependent problem along the history ``friction``
    (:class:`~scaledskin.model.friction.FrictionPath`) with a
    :class:`~scaledskin.solve.quadrature.StepMeter` as its ``measure`` (the meter None, and
    the problem as it was, for a path-independent one)."""
    if problem.commit is None or friction is None:
        return problem, None
    meter = StepMeter(settings, stored_energy, step_slips, friction.restart)
    problem = replace(problem, measure=meter)
    meter.problem = problem
    return problem, meter


def path_balance(model: Model, problem, path, settings, refine: bool,
                 meter: StepMeter | None = None, dissipated=None) -> dict:
    """The work done along a study's path, as the result's fields ``work``,
    ``dissipated``, ``released``, ``jumps`` and ``work_quadrature`` (``"adaptive"``, with
    the number of pieces left to the trapezoid rule where a sub-state did not converge, or
    ``"trapezoid"``).

    ``refine`` (a load cycle's): the work integrated between the states to 1e-8 by
    sub-states, the energy the path's jumps release apart (``"adaptive"``): a
    path-independent problem's after the path
    (:func:`~scaledskin.solve.quadrature.path_work`), a frictional one's step by step by
    its ``meter`` (:func:`metered`), the energy friction dissipated integrated on the same
    sub-states. Otherwise, and for a path under a dead load or one
    interrupted, the trapezoid rule over the states (:func:`work_done`, ``"trapezoid"``);
    a frictional cycle's without a meter with its jumps apart, from ``dissipated`` (the
    energy friction dissipated up to each state): a step the follower cut below
    :data:`~scaledskin.solve.quadrature.NARROW_FRACTION` of its requested step whose
    energy stored and dissipated falls by more than its trapezoid work and 1e-8 of the
    path's released the drop (the trapezoid's few ``P`` kept in ``W``; a rise is no jump's
    and stays in the balance); ``dissipated`` is then the path's own (zeros: None).
    """
    points = path.points
    loads = any(s.kind == "load" for s in model.elements)
    if (refine and not loads and len(points) > 1
            and path.status is not Status.INTERRUPTED):
        work = (path_work(problem, points, settings) if problem.commit is None else
                meter.work(points) if meter is not None else None)
        if work is not None:
            left = work.unresolved  # pieces left to the trapezoid rule (a failed sub-state)
            return {"work": work.work, "dissipated": work.dissipated,
                    "released": work.released, "jumps": work.jumps,
                    "work_quadrature": "adaptive" + (
                        f" ({left} piece{'s' if left > 1 else ''} by the trapezoid rule)"
                        if left else "")}
    n = problem.scale.shape[0]
    states = np.array([p.q for p in points]).reshape(len(points), n)
    gradients = np.array([p.evaluation.gradient for p in points]).reshape(states.shape)
    work = work_done(model, states, gradients)
    released, jumps = np.zeros(len(points)), []
    slid = (np.array(dissipated[:len(points)], dtype=float) if dissipated is not None
            else np.zeros(len(points)))
    if refine and dissipated is not None and len(points) > 1:
        energy = np.array([stored_energy(p.evaluation) for p in points]) + np.asarray(
            dissipated[:len(points)])
        steps = np.diff(work)
        scale = float(np.abs(steps).sum())
        for i in np.flatnonzero([p.fraction < NARROW_FRACTION for p in points[1:]]) + 1:
            released[i] = released_across(energy[i - 1], energy[i], steps[i - 1],
                                          1e-8 * scale)
            if released[i]:
                jumps.append((0.5 * (points[i - 1].t + points[i].t), float(released[i])))
        released = np.cumsum(released)
    return {"work": work, "dissipated": slid, "released": released, "jumps": tuple(jumps),
            "work_quadrature": "trapezoid"}


class EnergyBalance:
    """The energy balance of a study's result, from its per-state arrays ``work`` (done
    on the skin, :func:`work_done` or :func:`path_balance`), ``energy`` (stored),
    ``dissipated`` (by friction) and ``released`` (in the path's jumps, where the work was
    integrated between the states; empty or zeros otherwise), and its ``cycle`` flag."""

    @property
    def energy_balance(self) -> np.ndarray:
        """``W - (U - U_0) - D - R`` at each state (force length): the work done on the
        skin less the energy it stores, the energy friction dissipated and the energy its
        jumps released; zero but for the quadratures' errors in ``W`` and ``D``."""
        if not len(self.energy):
            return np.zeros(0)
        released = self.released if len(self.released) else 0.0
        return self.work - (self.energy - self.energy[0]) - self.dissipated - released

    @property
    def released_column(self) -> np.ndarray:
        """``released`` at each state (zeros where the work is the trapezoid's)."""
        return self.released if len(self.released) else np.zeros(len(self.energy))

    @property
    def released_per_cycle(self) -> float | None:
        """The energy the path's jumps released over the load cycle (force length; None:
        no cycle)."""
        if not (self.cycle and len(self.energy)):
            return None
        return float(self.released[-1]) if len(self.released) else 0.0

    @property
    def dissipated_per_cycle(self) -> float | None:
        """The energy dissipated over the load cycle (force length; None: no cycle)."""
        return float(self.dissipated[-1]) if self.cycle and len(self.dissipated) else None
