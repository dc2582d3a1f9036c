"""Unit tests of the assembled model: rigid-body map, derivatives, rigid motions, meshing."""

import numpy as np
import pytest

import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.model.energy import _membrane_terms, evaluate, membrane_energy

pytestmark = pytest.mark.unit


def _moved_rigidly(model, angle, shift):
    """DOFs of the reference configuration rotated by ``angle`` and shifted."""
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    q = model.q_ref.copy()
    xy = q.reshape(-1, 3)
    xy[:, :2] = xy[:, :2] @ turn.T + shift
    xy[:, 2] += angle
    return q


@pytest.mark.parametrize("face", ["top", "bottom", "both"])
def test_assembled_derivatives_match_finite_differences(paper_strip, face):
    design = scaledskin.design_from_dict({
        "membrane": paper_strip.membrane.model_dump(exclude_none=True),
        "scales": [{"face": face, "count": 3, "thickness": 2.0, "gap": 4.0,
                    "contact_modulus": 3000.0}],
        "imperfection": {"curvature_star": 0.3},
        "mesh": {"elements_per_segment": 3, "max_element_length": 10.0},
    })
    model = build_model(design)
    q = model.q_ref + np.random.default_rng(3).normal(size=model.n_dof) * 0.05
    _, grad, hess = _membrane_terms(model, q, True)
    h = 1e-6
    eye = np.eye(model.n_dof)
    fd_grad = [(membrane_energy(model, q + h * e) - membrane_energy(model, q - h * e)) / (2 * h)
               for e in eye]
    fd_hess = [(_membrane_terms(model, q + h * e, False)[1]
                - _membrane_terms(model, q - h * e, False)[1]) / (2 * h) for e in eye]
    np.testing.assert_allclose(grad, fd_grad, rtol=1e-6, atol=1e-6 * np.abs(grad).max())
    np.testing.assert_allclose(hess, np.array(fd_hess), atol=1e-6 * np.abs(hess).max())


@pytest.mark.parametrize("angle", [0.0, 0.4, -1.3, 3.0])
def test_rigid_motions_of_the_whole_strip_cost_nothing(paper_experiment, angle):
    model = build_model(paper_experiment)
    q = _moved_rigidly(model, angle, np.array([3.0, -7.0]))
    ev = evaluate(model, q)
    assert ev.energy == pytest.approx(0.0, abs=1e-18)
    # round-off of 0.06 mm elements (EA/l0 ~ 1e3 N/mm) at 50 mm coordinates is ~1e-9 N;
    # a missing rigid-map term would leave forces of order EA * angle ~ 10 N
    np.testing.assert_allclose(ev.gradient, 0.0, atol=1e-7)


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
    """The broad phase checks every pair of bodies: lay body 2's scale over body 0's."""
    from scaledskin.model.contact_assembly import contact_terms

    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    first, third = model.rigid_bodies[0], model.rigid_bodies[2]
    q[third.dofs[:2]] = q[first.dofs[:2]] + np.array([3.0, 0.3])  # overlapping, shifted
    gradient = np.zeros(model.n_dof)
    energy, contacts = contact_terms(model, q, gradient, None)
    assert energy > 0
    assert {c.bodies for c in contacts} >= {(0, 2)}
    assert np.any(gradient[third.dofs] != 0) and np.any(gradient[first.dofs] != 0)
