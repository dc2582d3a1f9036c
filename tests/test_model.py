"""Unit tests of the assembled model: element sets, rigid-body map, derivatives, rigid
motions (at the reference and in deformed states with contacts and bonds), the banded
tangent and its layouts, meshing."""

import numpy as np
import pytest

import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.model.energy import dense_hessian, energy, evaluate
from scaledskin.model.probe import with_probe
from scaledskin.solve import linalg

pytestmark = pytest.mark.unit


def _moved_rigidly(model, q, angle, shift):
    """``q`` rotated by ``angle`` about the origin and shifted: positions of nodes and body
    reference points turn and move, every rotation DOF grows by ``angle``."""
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    q = q.copy()
    blocks = q[: 3 * (model.n_dof // 3)].reshape(-1, 3)
    blocks[:, :2] = blocks[:, :2] @ turn.T + shift
    blocks[:, 2] += angle
    return q


def _design(paper_strip, face, bond=None, count=3):
    data = {
        "membrane": paper_strip.membrane.model_dump(exclude_none=True),
        "scales": [{"face": face, "count": count, "thickness": 2.0, "gap": 4.0,
                    "contact_modulus": 3000.0}],
        "imperfection": {"curvature_star": 0.3},
        "mesh": {"elements_per_segment": 3, "max_element_length": 10.0},
    }
    if bond is not None:
        data["bond"] = bond
    return scaledskin.design_from_dict(data)


def _fd_check(model, q, h=1e-6):
    """Central differences of the energy (for the gradient) and of the gradient (for the
    Hessian), against the assembled gradient and :func:`dense_hessian`."""
    grad = evaluate(model, q, False).gradient
    hess = dense_hessian(model, q)
    eye = np.eye(model.n_dof)
    fd_grad = [(energy(model, q + h * e) - energy(model, q - h * e)) / (2 * h) for e in eye]
    fd_hess = np.array([(evaluate(model, q + h * e, False).gradient
                         - evaluate(model, q - h * e, False).gradient) / (2 * h) for e in eye])
    np.testing.assert_allclose(grad, fd_grad, rtol=1e-6, atol=1e-6 * np.abs(grad).max())
    np.testing.assert_allclose(hess, fd_hess, atol=1e-6 * np.abs(hess).max())
    return grad, hess


@pytest.mark.parametrize("face", ["top", "bottom", "both"])
def test_assembled_derivatives_match_finite_differences(paper_strip, face):
    model = build_model(_design(paper_strip, face))
    q = model.q_ref + np.random.default_rng(3).normal(size=model.n_dof) * 0.05
    _fd_check(model, q)


def test_derivatives_with_bonds_and_the_probe_spring(paper_strip):
    model = with_probe(build_model(_design(paper_strip, "top", bond={})), stiffness=50.0)
    q = model.q_ref + np.random.default_rng(5).normal(size=model.n_dof) * 0.05
    grad, _ = _fd_check(model, q)
    assert grad[model.probe_dof] != 0.0  # the spring acts on its ghost DOF


def test_derivatives_with_contacts_active(paper_experiment):
    """Two scales pressed into each other (body 1 pushed 0.3 mm into body 0): the contact
    terms enter the assembled gradient and tangent, exactly."""
    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    second = model.rigid_bodies[1]
    q[second.dofs[0]] -= 0.8  # the gap is 0.5 mm: 0.3 mm of overlap
    q[second.dofs[2]] += 0.02
    ev = evaluate(model, q)
    assert ev.n_contacts > 0 and ev.contact_energy > 0
    _fd_check(model, q, h=1e-7)


def test_banded_tangent_is_the_free_block_of_the_hessian(paper_experiment):
    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    q[model.rigid_bodies[1].dofs[0]] -= 0.8
    free = model.free_dofs
    dense = dense_hessian(model, q)[np.ix_(free, free)]
    np.testing.assert_allclose(evaluate(model, q).tangent.to_dense(), dense, rtol=1e-12,
                               atol=1e-12 * np.abs(dense).max())


def test_distant_contacts_get_a_narrow_band_without_densifying(paper_experiment):
    """Body 2's scale laid over body 0's couples DOFs far apart in the natural numbering;
    the layout's reverse Cuthill-McKee order keeps the band narrower than that distance,
    and the banded tangent is still exactly the free block."""
    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    first, third = model.rigid_bodies[0], model.rigid_bodies[2]
    q[third.dofs[:2]] = q[first.dofs[:2]] + np.array([3.0, 0.3])
    ev = evaluate(model, q)
    natural_span = int(third.dofs[2] - first.dofs[0])
    assert ev.tangent.order is not None
    assert ev.tangent.band.shape[0] - 1 < natural_span
    free = model.free_dofs
    dense = dense_hessian(model, q)[np.ix_(free, free)]
    np.testing.assert_allclose(ev.tangent.to_dense(), dense, atol=1e-12 * np.abs(dense).max())


@pytest.mark.parametrize("angle", [0.0, 0.4, -1.3, 3.0])
def test_rigid_motions_of_the_whole_strip_cost_nothing(paper_experiment, angle):
    model = build_model(paper_experiment)
    q = _moved_rigidly(model, model.q_ref, angle, np.array([3.0, -7.0]))
    ev = evaluate(model, q)
    assert ev.energy == pytest.approx(0.0, abs=1e-18)
    # round-off of 0.06 mm elements (EA/l0 ~ 1e3 N/mm) at 50 mm coordinates is ~1e-9 N;
    # a missing rigid-map term would leave forces of order EA * angle ~ 10 N
    np.testing.assert_allclose(ev.gradient, 0.0, atol=1e-7)


@pytest.mark.parametrize("angle", [0.3, -2.0])
@pytest.mark.parametrize("kind", ["contacts", "bonds"])
def test_rigid_motions_of_deformed_states_keep_energy_and_turn_forces(paper_experiment,
                                                                      paper_strip, kind,
                                                                      angle):
    """A deformed state moved rigidly has the same energy, and its forces turn with it
    (positions' gradients rotate, moments stay): objectivity of every element set, with
    contacts active (a compressed mode Ii state) or compliant bonds (a bent bonded strip)."""
    if kind == "contacts":
        design = paper_experiment.model_copy(update={"imperfection": scaledskin.Imperfection(
            curvature_star=-1e-4)})
        state = scaledskin.compress(design, to=4.0, steps=40)
        model, q = state.model, state.states[-1]
        assert evaluate(model, q).n_contacts > 0
    else:
        model = build_model(_design(paper_strip, "top", bond={}))
        q = model.q_ref + np.random.default_rng(8).normal(size=model.n_dof) * 0.02
    ev = evaluate(model, q, False)
    moved = evaluate(model, _moved_rigidly(model, q, angle, np.array([-2.0, 5.0])), False)
    assert moved.energy == pytest.approx(ev.energy, rel=1e-9)
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    g, g_moved = ev.gradient.reshape(-1, 3), moved.gradient.reshape(-1, 3)
    scale = np.abs(g).max()
    np.testing.assert_allclose(g_moved[:, :2], g[:, :2] @ turn.T, atol=1e-7 * scale)
    np.testing.assert_allclose(g_moved[:, 2], g[:, 2], atol=1e-7 * scale)


def test_cholesky_of_the_band_is_the_stability_test(paper_strip):
    """Positive definite at the stress-free reference; after a shift of minus twice the
    lowest eigenvalue (numpy's dense eigvalsh, an independent check) it is not."""
    model = build_model(paper_strip)
    tangent = evaluate(model, model.q_ref).tangent
    lowest = np.linalg.eigvalsh(tangent.to_dense())[0]
    assert lowest > 0 and linalg.cholesky(tangent) is not None
    assert linalg.cholesky(linalg.shifted(tangent, -2.0 * lowest)) is None
    value, vector = linalg.lowest_mode(tangent)
    assert value == pytest.approx(lowest, rel=1e-10)
    np.testing.assert_allclose(tangent.to_dense() @ vector, lowest * vector,
                               atol=1e-8 * abs(lowest))


def test_mesh_has_a_node_at_mid_length_and_respects_the_element_limit(paper_strip):
    model = build_model(paper_strip)
    assert len(model.l0) == 40
    assert model.midpoint.s == pytest.approx(25.0)
    assert not np.any(model.midpoint.offset)
    assert np.all(model.l0 <= 50.0 / 40 * (1 + 1e-9))


def test_scaled_model_has_one_body_per_bonded_region(paper_experiment):
    model = build_model(paper_experiment)
    assert len(model.rigid_bodies) == 6
    lengths = [b.s_range[1] - b.s_range[0] for b in model.rigid_bodies]
    np.testing.assert_allclose(lengths, 7.75)
    # 7 free segments of 8 elements, the middle one split at mid-length
    assert len(model.l0) == 7 * 8
    assert np.sum(model.l0) == pytest.approx(50.0 - 6 * 7.75, rel=1e-6)


def test_reference_is_stress_free_with_a_large_imperfection(paper_strip):
    design = paper_strip.model_copy(update={"imperfection": scaledskin.Imperfection(
        curvature_star=2.0)})
    model = build_model(design)
    ev = evaluate(model, model.q_ref)
    assert ev.energy == pytest.approx(0.0, abs=1e-20)
    mid = model.midpoint.position(model.q_ref)
    assert mid[1] > 0  # + curvature bows toward +y


def test_contacts_between_non_neighbouring_scales_are_found(paper_experiment):
    """The broad phase checks every pair of bodies whose boxes overlap: lay body 2's scale
    over body 0's."""
    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    first, third = model.rigid_bodies[0], model.rigid_bodies[2]
    q[third.dofs[:2]] = q[first.dofs[:2]] + np.array([3.0, 0.3])  # overlapping, shifted
    ev = evaluate(model, q, False)
    assert ev.contact_energy > 0
    assert {c.bodies for c in ev.contacts} >= {(0, 2)}
    assert np.any(ev.gradient[third.dofs] != 0) and np.any(ev.gradient[first.dofs] != 0)


def test_only_touching_pairs_are_contact_elements(paper_experiment):
    """A state with as many penetrating vertices as candidate pairs, one pair of them only
    boxes that overlap (the review's case: mode Ii at 6 mm, the last body pulled 0.3 mm
    right): the elements are the touching pairs, each with a non-zero gradient."""
    design = paper_experiment.model_copy(update={"imperfection": scaledskin.Imperfection(
        curvature_star=-1e-4)})
    state = scaledskin.compress(design, to=6.0, steps=60)
    model, q = state.model, state.states[-1].copy()
    q[model.rigid_bodies[-1].dofs[0]] += 0.3
    terms = model.contact.terms(q)
    candidates = model.contact.packed.pairs(q)
    touching = np.unique(terms.table.ints[:, 0])
    assert len(terms.dofs) == len(touching) < len(candidates)
    assert np.all(np.abs(terms.gradient).max(axis=1) > 0)


def test_node_positions_are_each_nodes_rigid_map(paper_experiment):
    # all nodes at once equal each MembranePoint's own map, on a moved state in which
    # bonded nodes (offsets from their body's reference point) turn with their body
    model = build_model(paper_experiment)
    rng = np.random.default_rng(3)
    q = model.q_ref + 0.05 * rng.standard_normal(model.n_dof)
    expected = np.array([p.position(q) for p in model.node_points])
    np.testing.assert_allclose(model.node_positions(q), expected, rtol=0, atol=1e-13)
    # a bonded node rides on a body: its offset is not zero
    assert any(np.any(p.offset != 0.0) for p in model.node_points)
