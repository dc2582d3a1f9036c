"""Coulomb friction at the contact points (scaledskin.model.friction): the geometry's
derivatives, the consistent tangent against finite differences in stick and in slip, and
a vertex pressed into a block and slid along it (the force reaches mu N and holds there;
unloading sticks), through the real contact kernel."""

from __future__ import annotations

import numpy as np
import pytest

import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.model.contact_kernel import ContactSet
from scaledskin.model.friction import FrictionHistory, FrictionPath, FrictionSet, offset_along

E_CT, WIDTH, C1, C2, REG = 3000.0, 10.0, 1.1, 0.23, 1e-2
S0 = 1e-6  # the pre-sliding slip: STICK_SLIP times the block's length, 1


def _block_and_tip(mu: float, stick_slip: float = S0) -> FrictionSet:
    """Body 0, a triangle whose lowest vertex (its reference point) is a tip; body 1, a
    unit square from (0, 0) to (1, 1). DOFs: (X, Y, Th) of the triangle, then the
    square's."""
    tip = np.array([[0.0, 0.0], [0.5, 0.5], [-0.5, 0.5], [0.0, 0.0]])
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    packed = ContactSet(
        body_dofs=np.array([[0, 1, 2], [3, 4, 5]], dtype=np.int64),
        poly_ref=np.stack([tip, square]), poly_nv=np.array([3, 4], dtype=np.int64),
        poly_body=np.array([0, 1], dtype=np.int64), poly_length=np.array([1.0, 1.0]),
        body_first_poly=np.array([0, 1, 2], dtype=np.int64),
        body_modulus=np.array([E_CT, E_CT]), width=WIDTH, c1=C1, c2=C2, regularization=REG)
    return FrictionSet(packed, np.array([mu, mu]), stick_slip)


def _state(x: float, depth: float, turn: float = 0.0, block=(0.0, 0.0, 0.0)) -> np.ndarray:
    return np.array([x, 1.0 - depth, turn, *block])


def _terms(fs: FrictionSet, q: np.ndarray, history: FrictionHistory):
    _, _, _, _, table = fs.packed.energy_gradient_hessian(q)
    return fs.terms(q, table, history), table


def _internal(fs, q, history) -> np.ndarray:
    """Friction's internal force on the six DOFs at ``q`` (one contact here)."""
    terms, _ = _terms(fs, q, history)
    out = np.zeros(6)
    for dofs, g in zip(terms.dofs, terms.gradient, strict=True):
        out[dofs] += g
    return out


def test_offset_derivatives_match_finite_differences():
    rng = np.random.default_rng(1)
    q6 = rng.standard_normal((4, 6))
    v0, c0 = rng.standard_normal((4, 2)), rng.standard_normal((4, 2))
    u0 = rng.standard_normal((4, 2))
    u0 /= np.linalg.norm(u0, axis=1)[:, None]
    h, grad, hess = offset_along(q6, v0, c0, u0)
    step = 1e-6
    for j in range(6):
        dq = np.zeros((4, 6))
        dq[:, j] = step
        hp, gp, _ = offset_along(q6 + dq, v0, c0, u0)
        hm, gm, _ = offset_along(q6 - dq, v0, c0, u0)
        np.testing.assert_allclose((hp - hm) / (2 * step), grad[:, j], atol=1e-8)
        np.testing.assert_allclose((gp - gm) / (2 * step), hess[:, :, j], atol=1e-8)


@pytest.mark.parametrize("slide", [2e-10, 2e-3], ids=["stick", "slip"])
def test_consistent_tangent_matches_finite_differences(slide):
    """From a history where the tip stuck at x = 0.5, the trial state slid by ``slide``:
    within the stick range (s0 = 1e-6 here) or past it. The tangent, unsymmetric
    in slip (the normal force's gradient), is the derivative of the internal force with
    the history held, every DOF of both bodies moved."""
    fs = _block_and_tip(mu=0.3)
    depth = 2e-3  # in the law's power-law range: the normal force is smooth here
    history = FrictionHistory(_state(0.5, depth), {})
    # both bodies moved and turned a little besides, so that every DOF enters
    q = _state(0.5 + slide, depth, turn=0.1 * slide,
               block=(0.1 * slide, -0.05 * slide, 0.1 * slide))
    terms, _ = _terms(fs, q, history)
    assert len(terms.dofs) == 1
    assert bool(terms.slipping[0]) == (slide > 1e-3)
    tangent = np.zeros((6, 6))  # the consistent tangent: the held limits' and the coupling
    tangent[np.ix_(terms.dofs[0], terms.dofs[0])] = terms.tangent[0] + terms.coupling[0]
    np.testing.assert_allclose(terms.tangent[0], terms.tangent[0].T, atol=1e-12 * np.abs(
        terms.tangent[0]).max())  # the incremental potential's Hessian
    step = 1e-9
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = step
        fd = (_internal(fs, q + dq, history) - _internal(fs, q - dq, history)) / (2 * step)
        np.testing.assert_allclose(fd, tangent[:, j], rtol=1e-4,
                                   atol=1e-6 * np.abs(tangent).max())
    if slide > 1e-3:
        assert np.abs(tangent - tangent.T).max() > 1e-3 * np.abs(tangent).max()


def test_a_contact_that_touches_in_the_step_is_marked_and_its_step_not_admissible():
    """From a history where the tip stood above the block, a trial that presses it in: the
    contact touched in the step (its slip counts from where the tip stood, so the
    follower cuts such a step short, FrictionPath.admissible); from one where it already
    pressed in, the same trial is no touch."""
    fs = _block_and_tip(mu=0.3)
    q = _state(0.5 + 1e-3, 2e-3)
    path = FrictionPath.start(_state(0.5, -1e-3))
    terms, _ = _terms(fs, q, path.history)
    assert terms.touched.tolist() == [True]
    assert not path.admissible(type("Trial", (), {"friction": terms})())
    pressed = FrictionPath.start(_state(0.5, 1e-3))
    terms, _ = _terms(fs, q, pressed.history)
    assert terms.touched.tolist() == [False]
    assert pressed.admissible(type("Trial", (), {"friction": terms})())


def test_a_contact_released_in_the_step_makes_its_step_not_admissible():
    """From a state where the tip pressed into the block and slid, a trial that lifts it
    off: the contact is gone, and its slip up to the release dissipated energy that the
    step's end does not count, so the follower cuts the step short; a trial where the tip
    stays pressed in, or where its vertex is handed over to another edge of the same
    block, keeps the contact."""
    fs = _block_and_tip(mu=0.3)
    pressed = _state(0.5, 1e-3)
    terms, _ = _terms(fs, pressed, FrictionPath.start(pressed).history)
    assert len(terms.keys) == 1
    path = FrictionPath.start(pressed)
    path.commit(pressed, type("Accepted", (), {"friction": terms})())
    lifted, _ = _terms(fs, _state(0.5, -1e-3), path.history)
    assert lifted.keys == ()
    assert not path.admissible(type("Trial", (), {"friction": lifted})())
    assert not path.admissible(type("Trial", (), {"friction": None})())  # none at all
    still, _ = _terms(fs, _state(0.5 + 1e-4, 1e-3), path.history)
    assert path.admissible(type("Trial", (), {"friction": still})())
    key = terms.keys[0]
    handed = key[:5] + (key[5] + 1,)  # the same vertex on the block's next edge
    over = still._replace(keys=(handed,), touched=np.zeros(1, dtype=bool))
    assert path.admissible(type("Trial", (), {"friction": over})())


def _slide_cycle(mu: float, depth: float, travel: float, stick_slip: float = S0,
                 steps: int = 10):
    """The tip pressed into the block at a fixed depth and moved by ``travel`` along its
    top face and back past its start by as much: the tangential force on the tip, the
    normal force, the regimes and the friction history at each state."""
    fs = _block_and_tip(mu, stick_slip)
    path = FrictionPath.start(_state(0.5, depth))
    moves = np.concatenate([np.linspace(0.0, travel, steps + 1),
                            np.linspace(travel, -travel, 2 * steps + 1)[1:]])
    forces, normals, slipping = [], [], []
    for x in moves:
        q = _state(0.5 + x, depth)
        terms, table = _terms(fs, q, path.history)
        forces.append(-terms.gradient[0, 0])  # on the tip along +x: minus the internal force
        normals.append(table.force[0])
        slipping.append(bool(terms.slipping[0]))
        path.commit(q, type("Accepted", (), {"friction": terms})())
    return np.array(forces), np.array(normals), slipping, path


def test_slide_reaches_mu_n_holds_and_unloading_sticks():
    """The tip pressed into the block at a fixed depth (a fixed normal force N) and moved
    along its top face: the tangential reaction rises with the stick spring mu N / s0,
    reaches mu N and holds there while the tip slides; moved back, it first falls with the
    same stick spring (unloading sticks), then slides at -mu N. The dissipated energy is
    mu N times the slip."""
    mu, depth, travel = 0.25, 1e-3, 5e-6  # steps of 5e-7, half the pre-sliding slip
    forces, normals, slipping, path = _slide_cycle(mu, depth, travel)
    n = normals[0]
    np.testing.assert_allclose(normals, n, rtol=1e-12)  # the depth holds N
    limit = mu * n
    # loading: the stick spring, then mu N against the motion
    assert not slipping[1] and forces[1] == pytest.approx(-0.5 * limit, rel=1e-9)
    assert slipping[10] and forces[10] == pytest.approx(-limit, rel=1e-12)
    # reversal: the first step back sticks (the force rises by the stick spring)
    assert not slipping[11]
    assert forces[11] - forces[10] == pytest.approx(0.5 * limit, rel=1e-9)
    assert slipping[-1] and forces[-1] == pytest.approx(limit, rel=1e-12)
    # dissipation: mu N times the slip, the pre-sliding slip taken off at each start
    slip_total = (travel - S0) + (2 * travel - 2 * S0)
    assert path.history.dissipated == pytest.approx(limit * slip_total, rel=1e-9)


def test_the_regularisation_converges_as_the_pre_sliding_slip_shrinks():
    """The pre-sliding slip s0 regularises Coulomb's law: the cycle's dissipation tends to
    mu N times the distance slid (3 travel) as s0 falls, its error 3 mu N s0, and the force
    in the slide is mu N whatever s0."""
    mu, depth, travel = 0.3, 1e-3, 1e-5
    errors = []
    for s0 in (1e-6, 1e-7, 1e-8):
        forces, normals, _, path = _slide_cycle(mu, depth, travel, s0, steps=20)
        limit = mu * normals[0]
        assert forces[20] == pytest.approx(-limit, rel=1e-12)
        errors.append(limit * 3 * travel - path.history.dissipated)
    assert errors[0] == pytest.approx(3 * mu * normals[0] * 1e-6, rel=1e-6)
    assert errors[1] == pytest.approx(errors[0] / 10, rel=1e-6)
    assert errors[2] == pytest.approx(errors[1] / 10, rel=1e-6)


def test_friction_zero_builds_the_frictionless_model(paper_experiment):
    """friction = 0 (the default) leaves the model without a friction set: the paper's
    model runs exactly as before; a coefficient on a group gives each polygon its own."""
    model = build_model(paper_experiment)
    assert model.contact.friction is None
    data = paper_experiment.model_dump()
    data["scales"][0]["friction"] = 0.4
    rubbing = build_model(scaledskin.design_from_dict(data))
    mu = rubbing.contact.friction.poly_mu
    assert len(mu) == len(rubbing.contact.packed.poly_ref)
    np.testing.assert_array_equal(mu, 0.4)  # every scale and both jaws (the end scales')


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_friction_must_be_a_finite_non_negative_number(paper_experiment, bad):
    data = paper_experiment.model_dump()
    data["scales"][0]["friction"] = bad
    with pytest.raises(scaledskin.DesignError, match="friction"):
        scaledskin.design_from_dict(data)


def test_stability_counts_sticking_contacts_with_their_springs_and_sliding_ones_without():
    """A frictional state is stable where the Hessian of its step's incremental potential
    is positive definite (the module docstring). The tip pressed into the flat block has
    no stiffness along the face without friction (the contact energy does not change as
    it slides); sticking, the stick spring mu N / s0 holds it; sliding, the force is the
    constant mu N and the tip is again free along the face (the coupling, which the normal
    force's change adds, is left out of the verdict)."""
    depth, mu = 1e-3, 0.3
    start = FrictionHistory(_state(0.5, depth), {})
    # X of the tip (the face's direction): its diagonal entry, sticking and sliding
    stuck, table = _terms(_block_and_tip(mu), _state(0.5 + 2e-7, depth), start)
    sliding, _ = _terms(_block_and_tip(mu), _state(0.5 + 1e-4, depth), start)
    spring = mu * table.force[0] / S0
    assert not stuck.slipping[0] and sliding.slipping[0]
    assert stuck.tangent[0][0, 0] == pytest.approx(spring, rel=1e-9)
    assert abs(sliding.tangent[0][0, 0]) < 1e-9 * spring
    fs = _block_and_tip(mu)
    _, _, grad, hess, table = fs.packed.energy_gradient_hessian(_state(0.5, depth))
    assert abs(hess[0][0, 0]) < 1e-9 * abs(hess[0][1, 1])  # frictionless: free along X


def test_a_lagged_step_refines_its_limits_until_the_state_agrees():
    """A path's step holds the Coulomb limits of the last accepted state (the lagged
    iteration): at a converged state whose normal forces give other limits, refine takes
    them and says so (Newton goes on); once they agree, it does not."""
    fs = _block_and_tip(0.3)
    path = FrictionPath.start(_state(0.5, 1e-3))
    path.solving(np.zeros(1))
    assert path.lagged == {}  # nothing accepted yet: no limits held
    q = _state(0.5 + 1e-4, 1e-3)
    _, _, _, _, table = fs.packed.energy_gradient_hessian(q)
    held = fs.terms(q, table, path.history, True, path.lagged)
    assert held.limit[0] == 0.0 and held.coulomb[0] == pytest.approx(0.3 * table.force[0])
    evaluation = type("Converged", (), {"friction": held})()
    assert path.refine(evaluation)
    assert path.lagged[held.keys[0]] == pytest.approx(0.3 * table.force[0])
    again = fs.terms(q, table, path.history, True, path.lagged)
    assert again.limit[0] == again.coulomb[0]
    assert not path.refine(type("Converged", (), {"friction": again})())


def test_a_pair_rubs_with_the_smaller_coefficient():
    """Two polygons touch with the smaller of their coefficients: a frictionless face
    makes the contact frictionless, whatever the other's."""
    q = _state(0.5 + 1e-4, 1e-3)
    for mus, expected in (((0.4, 0.0), 0), ((0.0, 0.4), 0), ((0.4, 0.2), 1)):
        fs = FrictionSet(_block_and_tip(0.4).packed, np.array(mus), S0)
        terms, table = _terms(fs, q, FrictionHistory(_state(0.5, 1e-3), {}))
        assert len(terms.keys) == expected
    assert terms.limit[0] == pytest.approx(0.2 * table.force[0])  # the last: min(0.4, 0.2)


def test_the_lagged_limits_are_extrapolated_to_the_fixed_point_of_a_steady_contraction():
    """Aitken's extrapolation (friction._aitken): for a map that contracts by r, L -> a +
    r L, two plain steps from L0 give its fixed point a / (1 - r) exactly; where the two
    moves do not contract steadily (a ratio outside (0, AITKEN_RATIO)), the found limit is
    kept."""
    from scaledskin.model.friction import AITKEN_RATIO, _aitken

    a, r = 2.0, 0.9
    l0 = 1.0
    l1 = a + r * l0
    l2 = a + r * l1
    out = _aitken({"c": l0}, {"c": l1}, {"c": l2, "new": 3.0})
    assert out["c"] == pytest.approx(a / (1 - r), rel=1e-12)
    assert out["new"] == 3.0  # a contact without a history of moves: as found
    growing = _aitken({"c": 1.0}, {"c": 2.0}, {"c": 3.0 + AITKEN_RATIO})  # ratio > limit
    assert growing["c"] == 3.0 + AITKEN_RATIO
    flipping = _aitken({"c": 1.0}, {"c": 2.0}, {"c": 1.5})  # ratio -0.5
    assert flipping["c"] == 1.5


def test_a_retried_solve_refines_its_limits_plainly():
    """A solve that starts again from the same accepted state (the last one failed and the
    step was cut) does not extrapolate its limits; the first solve after a commit does."""
    path = FrictionPath.start(np.zeros(6))
    path.solving(np.array([0.0]))
    assert not path.plain
    path.solving(np.array([1.0]))  # no commit between: a retry
    assert path.plain
    path.commit(np.zeros(6), None)
    path.solving(np.array([2.0]))
    assert not path.plain


def test_an_extrapolation_never_carries_a_limit_below_zero():
    """Two contacts contracting together (one ratio, 0.92), the second unloading to 0: the
    extrapolation would carry both below zero (a negative stick spring), so each keeps
    the limit found."""
    from scaledskin.model.friction import _aitken

    out = _aitken({"a": 1.0, "b": 0.1}, {"a": 0.9, "b": 0.05}, {"a": 0.81, "b": 0.0})
    assert out == {"a": 0.81, "b": 0.0}
