"""Coulomb friction at the contact points: stick and slip by a return mapping.

The paper's scales are frictionless. A scale group's ``friction`` (Coulomb's coefficient
``mu``, :class:`scaledskin.design.ScaleGroup`) adds, at every penetrating vertex of the
contact (:mod:`.contact`), a tangential force along the penetrated edge.

Combination rule
    Two polygons touch with the smaller of their coefficients (the rule of the discrete
    element codes, Yade's ``FrictPhys`` among them: a frictionless face makes every contact
    of it frictionless). A clamp's jaw takes the coefficient of the end scale it faces.

Slip and its history
    A contact is one penetrating vertex ``v`` of body A on one edge of body B, its key
    ``(A, B, polygon of A, polygon of B, vertex, edge)``. Its *anchor* is a point ``c`` of
    B, fixed in B's frame: where the vertex sticks. The tangential gap is
    ``g = (x_v - x_c) . t``, ``t`` the edge's unit tangent (turning with B). A contact
    without history (it began in this step) is anchored where its vertex stood, in B's
    frame, at the last converged state, so ``g`` is the relative slip since then.

Law and return mapping (per step, from the last converged state)
    A contact sticks elastically until it has slipped the *pre-sliding slip* ``s0``
    (:data:`STICK_SLIP` times the penetrated scale's length ``L``), then slides: the stick
    spring is ``k_t = mu F_n / s0``, ``F_n`` the contact's normal force, so ``F_t = k_t g``
    while ``|g| <= s0`` (*stick*, its energy ``k_t g**2 / 2`` stored). Beyond, *slip*:
    ``F_t = mu F_n sign(g)``, the anchor follows the vertex to ``g_e = sign(g) s0`` (the
    trial state returned to the Coulomb cone), and the slip ``|g - g_e|`` dissipates
    ``mu F_n |g - g_e|``. ``s0`` is the regularisation, the characteristic slip of Dahl's
    friction model: the force reaches ``mu F_n`` after ``s0`` whatever the load, and a
    cycle's dissipation converges as ``s0`` falls, its error ``mu F_n s0`` at each onset of
    sliding (tested). Why not a stiff constant spring: with the law's first-touch
    stiffness the stick range ``mu F_n / k_t`` of a lightly loaded contact is 1e-9 mm,
    every Newton iterate flipped the contacts between stick and slip and between slip
    directions, and a chain of imbricated scales stalled after engagement; with
    ``s0 = 1e-6 L`` it bends to the end (1e-7 L stalls again).

Consistent tangent and the step's Newton
    With the Coulomb limits ``mu F_n`` held, friction derives from the step's incremental
    potential (stick: ``k_t g**2 / 2``; slip: ``mu F_n (|g| - s0 / 2)``): its Hessian,
    ``k_t (grad g grad g^T + g hess g)`` in stick and ``mu F_n sign(g) hess g`` in slip, is
    symmetric. A path (:class:`FrictionPath`) solves each step with the limits *lagged*:
    held at the last accepted state's while Newton descends that one potential with the
    energy line search, as it does the frictionless one; at convergence the limits the
    state's normal forces give replace them (:meth:`FrictionPath.refine`, through
    :attr:`scaledskin.solve.problem.Problem.refine`) and Newton goes on, until they agree
    to :data:`LIMIT_TOLERANCE` (the lagged iteration of incremental potential contact,
    Li et al., SIGGRAPH 2020). The refinement contracts by about ``mu s_theta /
    g_theta`` for an imbricated tip (``docs/imbricated.md``, eq. 7's ratio): it slows to a
    stop at the friction lock. So every second refinement extrapolates the last two to the
    fixed point (Aitken's, :func:`_aitken`, one ratio for all the contacts; a retried solve
    after a failed one does not). Measured on the periodic cell
    (``docs/imbricated.md``): a step near the lock that plain refinement moved by 0.07 %,
    0.07 %, 0.06 % of a fixed point 0.8 % away is within 3e-5 of it after one
    extrapolation, and the runs below ``mu_c`` that stopped in the solver just past the
    friction lock (15 degrees with ``mu = 0.2, 0.3``; 30 with 1.3; 45 with 0.7) now bend
    to the end. Where the refinements still do not settle (more than :data:`REFINES`),
    the solve lets each iterate hold its own limits and finishes with the consistent
    tangent below. The accepted state
    satisfies Coulomb's law at its own normal forces. The limits' dependence on the state
    adds the *coupling* ``dF_t/d(mu F_n) grad g (mu k_n grad delta)^T`` (``g / s0`` in
    stick, ``sign(g)`` in slip; ``k_n`` the normal law's stiffness, ``delta`` the depth
    along the edge's inward normal; where the
    penetrated edge does not face the vertex, :mod:`.contact`'s blend, the facing depth's
    gradient stands for the blended one), unsymmetric: with ``lagged=False`` each iterate
    holds its own limits and, once two iterates agree on the contacts and their regimes,
    Newton takes the consistent tangent whole by LU
    (:func:`scaledskin.solve.linalg.solve_indefinite`). Both parts are tested against
    finite differences. Measured on a chain of 9 imbricated scales with ``mu = 0.3``: the
    lagged steps bend it to ``kappa = 0.145`` 1/mm in 344 states; the consistent tangent,
    each iterate re-holding its limits, stalls at 0.072 (the merit changes from one
    iterate to the next, and contacts whose sliding rate passes through zero chatter).

Stability of a frictional state
    Friction is not conservative: there is no potential whose minimum is the state. A state
    is called stable when the Hessian of its step's incremental potential (the Coulomb
    limits held, each contact in the regime it is in) is positive definite: the state
    minimises the energy stored plus the energy the step would dissipate, the incremental
    criterion of dissipative systems (Petryk). Sticking contacts count with their stick
    springs, so a frictionally jammed skin is stable. The coupling, which the limits' change
    with the normal forces adds, is left out of the verdict.

Energy
    The stored energy adds the stick springs' ``k_t g_e**2 / 2``; the dissipated energy is
    accumulated over the path (:class:`FrictionPath`), each step's slip weighted by the mean
    of the Coulomb limit ``mu F_n`` at its two ends (the trapezoid rule, as the work done on
    the skin is summed; exact where the normal force holds). A load cycle integrates it
    instead on the sub-states of each step, as it does the work
    (:class:`~scaledskin.solve.quadrature.StepMeter`). The stick spring follows the normal
    force, so its energy changes by ``g_e**2 / (2 s0) dL`` (at most ``s0 dL / 2``) when the
    limit ``L`` does, and no force does that work: the law's share of a cycle's balance,
    which vanishes with ``s0``.

Path
    A frictional path is followed in steps of its parameter only (no arc-length
    continuation: its trial states on copies of the path would need copies of the
    history), and a step in which a contact touches or is released is cut short
    (:meth:`FrictionPath.admissible`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .contact_kernel import ContactSet, ContactTable, _law
from .periodic import PeriodicImage

__all__ = ["STICK_SLIP", "FrictionHistory", "FrictionPath", "FrictionSet",
           "FrictionTerms", "offset_along"]

#: the pre-sliding slip ``s0``, in units of the penetrated scale's length ``L``: a contact
#: sticks elastically until it has slipped this far, then slides (the stick spring
#: ``k_t = mu F_n / s0``)
STICK_SLIP = 1e-6
#: a path's steps hold their contacts' Coulomb limits, refined at convergence
#: (:class:`FrictionPath`); False: each iterate's own, with the consistent tangent
LAGGED = True
#: how closely the held limits must match the converged state's, of the largest
LIMIT_TOLERANCE = 1e-6
#: the same for a sub-state of a step's quadrature (:meth:`FrictionPath.restart`)
SUBSTATE_LIMIT_TOLERANCE = 1e-8
#: refinements of the held limits after which a solve lets each iterate hold its own
#: (the consistent tangent's Newton finishes what a slowly contracting fixed point would)
REFINES = 3
#: the slowest contraction of the lagged limits that :func:`_aitken` extrapolates
AITKEN_RATIO = 0.999


def _perp(v: np.ndarray) -> np.ndarray:
    """``J v``, ``v`` turned by +90 degrees (..., 2)."""
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _rotate(angle: np.ndarray, v: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle)[..., None], np.sin(angle)[..., None]
    return np.concatenate([c * v[..., :1] - s * v[..., 1:], s * v[..., :1] + c * v[..., 1:]],
                          axis=-1)


def offset_along(q6: np.ndarray, v0: np.ndarray, c0: np.ndarray, u0: np.ndarray):
    """``h = (x_v - x_c) . u``, the offset of a point of body A from a point of body B
    along a direction fixed in B, with its gradient and Hessian on the six DOFs
    ``(X_A, Y_A, Th_A, X_B, Y_B, Th_B)``.

    Parameters
    ----------
    q6 : (m, 6) the two bodies' DOFs (length, rad)
    v0 : (m, 2) the point of A in A's frame (length); c0 : (m, 2) the point of B in B's
        frame (length); u0 : (m, 2) the unit direction in B's frame

    Returns
    -------
    h (m,), gradient (m, 6), hessian (m, 6, 6)
    """
    a = _rotate(q6[:, 2], v0)
    c = _rotate(q6[:, 5], c0)
    u = _rotate(q6[:, 5], u0)
    d = q6[:, 0:2] + a - q6[:, 3:5] - c
    ju = _perp(u)
    h = np.einsum("ij,ij->i", d, u)
    m = len(h)
    grad = np.empty((m, 6))
    grad[:, 0:2] = u
    grad[:, 2] = np.einsum("ij,ij->i", _perp(a), u)
    grad[:, 3:5] = -u
    grad[:, 5] = -np.einsum("ij,ij->i", _perp(c), u) + np.einsum("ij,ij->i", d, ju)
    hess = np.zeros((m, 6, 6))
    au = np.einsum("ij,ij->i", a, u)
    hess[:, 0:2, 5] = hess[:, 5, 0:2] = ju
    hess[:, 3:5, 5] = hess[:, 5, 3:5] = -ju
    hess[:, 2, 2] = -au
    hess[:, 2, 5] = hess[:, 5, 2] = au
    hess[:, 5, 5] = -np.einsum("ij,ij->i", c + d, u)
    return h, grad, hess


class FrictionHistory(NamedTuple):
    """What friction remembers of the last converged state: ``q`` (n_dof,), ``anchors``
    ``{key: (anchor (2,) in B's frame, the Coulomb limit mu F_n there)}`` of its
    contacts, and the energy ``dissipated`` so far (force length)."""

    q: np.ndarray
    anchors: dict
    dissipated: float = 0.0


class FrictionTerms(NamedTuple):
    """Friction at one trial state: per frictional contact (``k`` rows) the DOFs (k, 6)
    ``(A, B)``, the internal force (k, 6), the tangent with the Coulomb limits held
    (k, 6, 6, symmetric: the incremental potential's Hessian) and the ``coupling``
    (k, 6, 6) that the limits' dependence on the normal force adds (the consistent tangent
    is their sum, not symmetric; 12 columns instead of 6 with a periodic cell's images,
    :mod:`.periodic`); the stored stick energy ``energy`` and the incremental
    ``potential`` (force length); and the state it would leave if accepted: the returned
    anchors, ``slipping`` (k,) bool, the signed tangential force ``force`` (k,), the
    normal force ``normal`` (k,), the Coulomb limit ``limit`` (k,) and the step's
    ``dissipated`` energy."""

    dofs: np.ndarray
    gradient: np.ndarray
    tangent: np.ndarray
    coupling: np.ndarray
    energy: float
    potential: float
    keys: tuple
    anchors: np.ndarray
    slipping: np.ndarray
    force: np.ndarray
    normal: np.ndarray
    limit: np.ndarray
    dissipated: float
    coulomb: np.ndarray = np.zeros(0)
    #: per contact, whether it touched in the step (apart at the last state)
    touched: np.ndarray = np.zeros(0, dtype=bool)
    #: per contact, the length it slipped in the step (``|g - g_e|``, 0 in stick)
    slips: np.ndarray = np.zeros(0)

    def history(self, q: np.ndarray, before: FrictionHistory) -> FrictionHistory:
        """The history this state leaves when it is accepted."""
        anchors = {key: (self.anchors[i], self.limit[i]) for i, key in enumerate(self.keys)}
        return FrictionHistory(np.array(q, dtype=float), anchors,
                               before.dissipated + self.dissipated)


def _empty_terms() -> FrictionTerms:
    return FrictionTerms(np.zeros((0, 6), dtype=np.int64), np.zeros((0, 6)),
                         np.zeros((0, 6, 6)), np.zeros((0, 6, 6)), 0.0, 0.0, (),
                         np.zeros((0, 2)),
                         np.zeros(0, dtype=bool), np.zeros(0), np.zeros(0), np.zeros(0),
                         0.0)


@dataclass(frozen=True, eq=False)
class FrictionSet:
    """Coulomb friction on a model's contact: the packed bodies (``packed``), each
    polygon's coefficient ``poly_mu`` (n_p,) and the pre-sliding slip ``stick_slip`` (in
    units of the penetrated scale's length); ``image`` a periodic cell's images of its
    bodies (:mod:`.periodic`): the anchors of a contact on an image are in the image's
    frame, and the terms come back on the cell's DOFs (12 columns a contact)."""

    packed: ContactSet
    poly_mu: np.ndarray
    stick_slip: float = STICK_SLIP
    image: PeriodicImage | None = None

    @classmethod
    def from_model(cls, model, packed: ContactSet,
                   stick_slip: float = STICK_SLIP) -> FrictionSet | None:
        """The model's friction, or None where every coefficient is 0 (the paper's model,
        which then runs exactly as without this module)."""
        mu = [m for b in model.contact_bodies
              for m in (b.frictions or (0.0,) * len(b.polygons))]
        poly_mu = np.array(mu, dtype=float)
        if len(poly_mu) != len(packed.poly_ref):
            raise ValueError("one friction coefficient per polygon is needed")
        if not (poly_mu > 0.0).any():
            return None
        if not stick_slip > 0.0:
            raise ValueError(f"the pre-sliding slip must be > 0 (got {stick_slip})")
        return cls(packed, poly_mu, float(stick_slip))

    def _contacts(self, table: ContactTable):
        """Per record with friction: bodies A (the vertex's) and B (the edge's), their
        global polygons, the vertex, the edge, the pair's coefficient and the record's
        floats."""
        p = self.packed
        ints = table.ints
        into_b = ints[:, 5].astype(bool)
        body_a = np.where(into_b, ints[:, 1], ints[:, 2])
        body_b = np.where(into_b, ints[:, 2], ints[:, 1])
        local_a = np.where(into_b, ints[:, 3], ints[:, 4])
        local_b = np.where(into_b, ints[:, 4], ints[:, 3])
        poly_a = p.body_first_poly[body_a] + local_a
        poly_b = p.body_first_poly[body_b] + local_b
        mu = np.minimum(self.poly_mu[poly_a], self.poly_mu[poly_b])
        use = mu > 0.0
        return (body_a[use], body_b[use], poly_a[use], poly_b[use], ints[use, 6],
                ints[use, 7], mu[use], table.floats[use])

    def terms(self, q: np.ndarray, table: ContactTable | None,
              history: FrictionHistory, with_hessian: bool = True,
              frozen: dict | None = None) -> FrictionTerms:
        """Friction of the contacts in ``table`` at the trial state ``q``, stepped from
        ``history`` by the return mapping of the module docstring; ``frozen`` ``{key:
        limit}`` holds the Coulomb limits at given values (a lagged step's, or an
        iterate's for its line search's trials): a contact it lacks has no friction there
        (``coulomb`` still gives the state's own limits)."""
        if table is None or table.n_records == 0:
            return _empty_terms()
        p = self.packed
        body_a, body_b, poly_a, poly_b, vertex, edge, mu, floats = self._contacts(table)
        if len(mu) == 0:
            return _empty_terms()
        dofs = np.concatenate([p.body_dofs[body_a], p.body_dofs[body_b]], axis=1)
        nv = p.poly_nv[poly_b]
        v0 = p.poly_ref[poly_a, vertex]
        e0 = p.poly_ref[poly_b, edge]
        e1 = p.poly_ref[poly_b, (edge + 1) % nv]
        t0 = (e1 - e0) / np.linalg.norm(e1 - e0, axis=1)[:, None]
        n0 = _perp(t0)  # inward: the polygons are counter-clockwise
        keys = tuple(zip(body_a.tolist(), body_b.tolist(), poly_a.tolist(), poly_b.tolist(),
                         vertex.tolist(), edge.tolist(), strict=True))
        anchors = np.empty((len(keys), 2))
        before = np.full(len(keys), np.nan)  # the Coulomb limit at the last state
        q_cell = q
        q_then = history.q
        if self.image is not None:  # the images' poses, from the cell's DOFs
            q, q_then = self.image.augment(q), self.image.augment(q_then)
        fresh = []
        for i, key in enumerate(keys):
            found = history.anchors.get(key)
            if found is None:
                fresh.append(i)
            else:
                anchors[i], before[i] = found
        touched = np.zeros(len(keys), dtype=bool)  # fresh contacts that began in the step
        depth_then = np.zeros(len(keys))
        if fresh:  # where the vertex stood at the last state, in B's frame then
            f = np.array(fresh)
            qa, qb = q_then[dofs[f, :3]], q_then[dofs[f, 3:]]
            x_v = qa[:, :2] + _rotate(qa[:, 2], v0[f])
            anchors[f] = _rotate(-qb[:, 2], x_v - qb[:, :2])
            depth_then[f] = offset_along(np.asarray(q_then, dtype=float)[dofs[f]], v0[f],
                                         e0[f], n0[f])[0]
            touched[f] = depth_then[f] < 0.0
        q6 = np.asarray(q, dtype=float)[dofs]
        g, dg, hg = offset_along(q6, v0, anchors, t0)
        normal = floats[:, 1]
        limit = coulomb = mu * normal
        if frozen is not None:  # a trial: the iterate's limits; a contact it lacked, none
            limit = np.array([frozen.get(key, 0.0) for key in keys])
        reach = self.stick_slip * p.poly_length[poly_b]  # s0, length
        k_t = limit / reach
        slipping = (np.abs(g) > reach) & (limit > 0.0)
        sign = np.sign(g)
        force = np.where(slipping, sign * limit, k_t * g)
        elastic = np.where(slipping, sign * reach, g)
        slip = np.where(slipping, g - elastic, 0.0)
        gradient = force[:, None] * dg
        # the incremental potential: the stick spring's energy, and past the limit its
        # continuation at the constant force (the step's dissipation, held limits)
        potential = np.where(slipping, limit * (np.abs(g) - 0.5 * reach), 0.5 * k_t * g**2)
        tangent = np.zeros((len(g), 6, 6))
        coupling = np.zeros((len(g), 6, 6))
        if with_hessian:
            stick = ~slipping
            tangent[stick] = k_t[stick, None, None] * (
                dg[stick, :, None] * dg[stick, None, :] + g[stick, None, None] * hg[stick])
            if slipping.any():
                s = slipping
                tangent[s] = (limit[s] * sign[s])[:, None, None] * hg[s]
            s = limit > 0.0  # every contact's force scales with its limit
            if s.any() and frozen is None:
                # the normal law's stiffness, the pair's harmonic mean modulus (the kernel's)
                modulus = 2.0 / (1.0 / p.body_modulus[body_a[s]]
                                 + 1.0 / p.body_modulus[body_b[s]])
                k_n = np.array([_law(d, L, p.width, m, p.c1, p.c2, p.regularization)[2]
                                for d, L, m in zip(floats[s, 0], p.poly_length[poly_b[s]],
                                                   modulus, strict=True)])
                _, d_delta, _ = offset_along(q6[s], v0[s], e0[s], n0[s])
                d_limit = (mu[s] * k_n)[:, None] * d_delta
                # d force / d limit: sign(g) in slip, g / s0 in stick
                dforce = np.where(slipping[s], sign[s], g[s] / reach[s])
                coupling[s] = dforce[:, None, None] * dg[s, :, None] * d_limit[:, None, :]
        returned = anchors + slip[:, None] * t0
        # the slip weighted by the mean Coulomb limit of the step's two ends (a contact
        # that began in the step: the end's)
        before = np.where(np.isnan(before), limit, before)
        dissipated = float(np.sum(0.5 * (limit + before) * np.abs(slip)))
        if self.image is not None:
            dofs, gradient, tangent, coupling = self.image.pull_back(
                q_cell, dofs, gradient, tangent if with_hessian else None,
                coupling if with_hessian else None)
            width = dofs.shape[1]
            tangent = tangent if tangent is not None else np.zeros((len(g), width, width))
            coupling = coupling if coupling is not None else np.zeros((len(g), width, width))
        return FrictionTerms(dofs, gradient, tangent, coupling,
                             float(np.sum(0.5 * k_t * elastic**2)), float(np.sum(potential)),
                             keys, returned, slipping, force, normal, limit, dissipated,
                             coulomb, touched, np.abs(slip))

    def potential(self, q: np.ndarray, table: ContactTable | None,
                  history: FrictionHistory, frozen: dict | None) -> float:
        """The incremental potential of :meth:`terms` alone (force length)."""
        return self.terms(q, table, history, False, frozen).potential


def _aitken(before: dict, held: dict, found: dict) -> dict:
    """The fixed point of the lagged limits ``L -> mu N(L)`` by Aitken's extrapolation:
    ``held = f(before)``, ``found = f(held)``; with the ratio ``r = (d1 . d0) / (d0 . d0)``
    of the two moves ``d0 = held - before``, ``d1 = found - held`` over the contacts that
    have both (one ratio for all: the contacts' limits move together, each normal force
    bearing on the others'), the fixed point of a map contracting by ``r`` is ``found + r
    d1 / (1 - r)``. Where ``r`` is not in ``(0, AITKEN_RATIO)`` (no steady contraction)
    the found limits are kept, as a plain step would; so is any limit the extrapolation
    would make negative."""
    keys = [k for k in found if k in before and k in held]
    if not keys:
        return dict(found)
    l0, l1, l2 = (np.array([d[k] for k in keys]) for d in (before, held, found))
    d0, d1 = l1 - l0, l2 - l1
    norm = float(d0 @ d0)
    ratio = float(d1 @ d0) / norm if norm > 0.0 else 0.0
    out = dict(found)
    if 0.0 < ratio < AITKEN_RATIO:
        # a contact that unloads faster than the others would be carried below zero: it
        # keeps its found limit
        ahead = l2 + ratio * d1 / (1.0 - ratio)
        out.update(zip(keys, np.where(ahead >= 0.0, ahead, l2).tolist(), strict=True))
    return out


@dataclass(eq=False)
class FrictionPath:
    """The friction history of one path, committed state by state: the path follower
    calls :meth:`commit` with each state it accepts (:attr:`.solve.problem.Problem.commit`),
    and every trial evaluates from :attr:`history`. ``log`` keeps each accepted state's
    dissipated energy so far, in order. In the lagged mode (the default) each solve holds
    the Coulomb limits of the last accepted state (:meth:`solving`), refined at
    convergence (:meth:`refine`)."""

    history: FrictionHistory
    log: list = field(default_factory=list)
    #: the Coulomb limits of the last state evaluated with derivatives (a Newton iterate),
    #: which the line search's trials from it hold (:meth:`FrictionSet.terms`)
    frozen: dict = field(default_factory=dict)
    #: lagged mode: the limits this solve holds (None: each iterate's own, :meth:`hold`)
    lagged: dict | None = None
    solve_key: bytes = b""
    #: whether solves start lagged, and the refinements this solve has made
    lagging: bool = LAGGED
    refines: int = 0
    #: the limits held before the last plain refinement (None: the held limits were not
    #: reached by one), for the extrapolation of :func:`_aitken`
    before: dict | None = None
    #: solves started since the last commit, and whether this one refines plainly (a
    #: retry after a failed solve: the extrapolation may have been what failed)
    solves_since_commit: int = 0
    plain: bool = False
    #: how closely this solve's held limits must match its state's (:meth:`refine`)
    tolerance: float = LIMIT_TOLERANCE

    @classmethod
    def start(cls, q0: np.ndarray, lagged: bool = LAGGED) -> FrictionPath:
        return cls(FrictionHistory(np.array(q0, dtype=float), {}, 0.0),
                   lagged={} if lagged else None, lagging=bool(lagged))

    @classmethod
    def resume(cls, history: FrictionHistory, lagged: bool = LAGGED) -> FrictionPath:
        """A path that goes on from another's last state, its contacts' anchors and limits
        held there; its ``log`` counts the energy dissipated from there on."""
        return cls(FrictionHistory(np.array(history.q, dtype=float), dict(history.anchors),
                                   0.0),
                   lagged={} if lagged else None, lagging=bool(lagged))

    def hold(self, terms: FrictionTerms | None) -> None:
        """Hold the Coulomb limits of ``terms`` (an iterate's) for the trials from it."""
        if self.lagged is not None:
            return
        self.frozen = ({} if terms is None else
                       dict(zip(terms.keys, terms.limit.tolist(), strict=True)))

    def solving(self, prescribed: np.ndarray) -> None:
        """Note the prescribed DOFs of the state evaluated: a change starts a new solve,
        whose Coulomb limits start from the last accepted state's (lagged mode)."""
        key = prescribed.tobytes()
        if self.lagging and key != self.solve_key:
            # a new solve from the same accepted state: the last one failed (a cut step),
            # so this one refines without extrapolating (:func:`_aitken`)
            self.plain = self.solves_since_commit > 0
            self.solves_since_commit += 1
            self.solve_key, self.refines, self.before = key, 0, None
            self.lagged = {k: limit for k, (_, limit) in self.history.anchors.items()}
            self.frozen = self.lagged

    def admissible(self, evaluation) -> bool:
        """Whether a converged state may end its step: no contact touched in the step (the
        follower cuts a step that is not down to :data:`~scaledskin.solve.path.
        ADMISSIBLE_FLOOR` of it, :attr:`scaledskin.solve.problem.Problem.admissible`). A
        contact that begins in a step is anchored where its vertex stood at the step's
        start, so the step's whole relative motion counts as its slip, the part before the
        touch too: energy dissipated that no work paid for. Measured by the energy
        balance of a compression cycle of six scales with mu = 0.3 (tests/studies/
        test_energy_balance.py), whose contacts only stick: at 20 steps the cycle
        dissipated 1.66e-5 N mm, at 40 steps 6.5e-6, all of it at the onsets' steps; with
        them cut to 1e-3 of a step, nothing (55 states instead of 43), and the balance
        closes to 4e-9 of the work done.

        Nor a contact released in the step: a contact of the last state whose vertex is on
        no edge of the same polygon now (one handed over to the next edge is not
        released). Its slip in the step up to the release dissipated energy that the
        step's end, where it is gone, does not count: measured on the probe loop of three
        scales per face with ``mu = 0.3`` (``tests/studies/test_probe_loop.py``), 0.2 N mm
        at one release inside a whole step, where friction dissipated 4.8 over the loop."""
        terms = getattr(evaluation, "friction", None)
        if terms is not None and bool(np.any(terms.touched)):
            return False
        held = {key[:5] for key in self.history.anchors}  # (A, B, polygons, vertex)
        return held <= {key[:5] for key in (terms.keys if terms is not None else ())}

    def restart(self) -> None:
        """Start the next evaluation's solve anew, at the same prescribed DOFs too, its
        limits refined to :data:`SUBSTATE_LIMIT_TOLERANCE` until the next commit (a
        sub-state of :class:`~scaledskin.solve.quadrature.StepMeter`, tried again from
        another start). Why so close: the state a solve reaches moves with the limits it
        settles for, and where a scale slides, along the soft direction of the skin.
        Measured on the probe loop of three scales per face with ``mu = 0.3``: two
        sub-states 1e-10 of a step apart, settled within ``LIMIT_TOLERANCE``, had slipped
        4.37279e-4 and 4.37241e-4 mm, their energies 2e-8 N mm apart, and the halving of
        the step's quadrature chased that difference down to its narrowest pieces for
        4,300 sub-states; settled to 1e-8 (and 1e-10), the step took 3."""
        self.solve_key, self.tolerance = b"", SUBSTATE_LIMIT_TOLERANCE

    def refine(self, evaluation) -> bool:
        """At a converged state of the lagged potential: the Coulomb limits its normal
        forces give; True (and held for the iterations to come) where they differ from the
        ones it was solved with by more than :data:`LIMIT_TOLERANCE` of the largest."""
        terms = getattr(evaluation, "friction", None)
        if self.lagged is None or terms is None or not len(terms.keys):
            return False
        scale = float(np.max(terms.coulomb, initial=0.0))
        used = np.array([self.lagged.get(k, 0.0) for k in terms.keys])
        if not np.abs(terms.coulomb - used).max() > self.tolerance * scale:
            return False
        self.refines += 1
        if self.refines > REFINES:  # a slow fixed point (strong friction): each iterate
            self.lagged, self.frozen = None, {}  # its own limits, the consistent tangent
            return True
        found = dict(zip(terms.keys, terms.coulomb.tolist(), strict=True))
        held = dict(self.lagged)
        if self.before is None or self.plain:  # a plain step: the limits this state gives
            self.before, self.lagged = held, {**held, **found}
        else:  # the held limits came by a plain step from ``before``: extrapolate
            self.before, self.lagged = None, {**held, **_aitken(self.before, held, found)}
        self.frozen = self.lagged
        return True

    def commit(self, q: np.ndarray, evaluation) -> None:
        self.solves_since_commit, self.solve_key = 0, b""  # the next solve starts anew
        self.tolerance = LIMIT_TOLERANCE
        terms = getattr(evaluation, "friction", None)
        if terms is None:
            self.history = FrictionHistory(np.array(q, dtype=float), {},
                                           self.history.dissipated)
        else:
            self.history = terms.history(q, self.history)
        self.log.append(self.history.dissipated)
