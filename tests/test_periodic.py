"""The periodic cell (``model/periodic.py``, ``model/cell.py``): the image map's chain rule
against finite differences, the cell a chain design gives, and the cell model's tangent
with its images in contact (with friction: the consistent tangent) against finite
differences of its gradient."""

from __future__ import annotations

import math

import numpy as np
import pytest

import scaledskin
from scaledskin.design import DesignError
from scaledskin.model.cell import cell_design, cell_model, chain_pitch
from scaledskin.model.energy import evaluate
from scaledskin.model.periodic import PeriodicImage
from scaledskin.model.tangent import BandedTangent
from scaledskin.solve.newton import SolverSettings
from scaledskin.studies.bend import bending_problem
from scaledskin.studies.compression import follow_to
from scaledskin.studies.history import friction_path

pytestmark = pytest.mark.unit

# a cell's DOFs: the left end 0-2, a scale 3-5, the right end 6-8, a node 9-11
IMAGE = PeriodicImage(12, np.array([[3, 4, 5]]), np.array([0, 1, 2]), np.array([6, 7, 8]))


def _pair_function(rng):
    """A smooth f of a pair's six DOFs with its exact gradient and Hessian."""
    a = rng.standard_normal((6, 6))
    a = a + a.T
    b = rng.standard_normal(6)

    def f(x):
        return 0.5 * x @ a @ x + b @ np.sin(x)

    def terms(x):
        return a @ x + b * np.cos(x), a - np.diag(b * np.sin(x))
    return f, terms


@pytest.mark.parametrize("pair", [[3, 4, 5, 12, 13, 14], [12, 13, 14, 9, 10, 11],
                                  [9, 10, 11, 3, 4, 5]],
                         ids=["scale-image", "image-node", "no image"])
def test_the_pull_back_is_the_chain_rule_of_the_image_map(pair):
    """``F(q) = f(augment(q)[pair])``: the pulled-back gradient and Hessian are F's, by
    central differences, every DOF of the cell moved (the ends' turns and positions
    included: the image's pose depends on them)."""
    rng = np.random.default_rng(7)
    f, terms = _pair_function(rng)
    q = rng.standard_normal(12)
    dofs = np.array([pair])

    def whole(x):
        return f(IMAGE.augment(x)[pair])

    def pulled(x):
        g6, h6 = terms(IMAGE.augment(x)[pair])
        out, g, h, _ = IMAGE.pull_back(x, dofs, g6[None], h6[None])
        grad, hess = np.zeros(12), np.zeros((12, 12))
        for i, a in enumerate(out[0]):
            grad[a] += g[0, i]
            for j, b in enumerate(out[0]):
                hess[a, b] += h[0, i, j]
        return grad, hess

    grad, hess = pulled(q)
    step = 1e-6
    for j in range(12):
        dq = np.zeros(12)
        dq[j] = step
        assert (whole(q + dq) - whole(q - dq)) / (2 * step) == pytest.approx(grad[j], abs=1e-7)
        np.testing.assert_allclose((pulled(q + dq)[0] - pulled(q - dq)[0]) / (2 * step),
                                   hess[:, j], atol=1e-6)


def test_the_image_is_the_cell_carried_by_the_rigid_motion_of_its_ends():
    """At rest (ends a pitch apart, no turn) the image is the scale moved one pitch on;
    turned and moved, the image keeps its distance from the right end that the scale has
    from the left, and turns with the ends."""
    q = np.zeros(12)
    q[3:6] = (0.7, 0.2, 0.1)
    q[6] = 2.0
    assert IMAGE.augment(q)[12:] == pytest.approx([2.7, 0.2, 0.1])
    q[0:3], q[6:9] = (0.1, -0.3, 0.2), (1.9, 0.4, -0.5)
    x = IMAGE.augment(q)[12:]
    assert math.dist(x[:2], q[6:8]) == pytest.approx(math.dist(q[3:5], q[0:2]))
    assert x[2] - q[5] == pytest.approx(q[8] - q[2])


def chain(count=5, pitch=2.0, mu=0.0, inclination=15.0, **extra):
    """Imbricated plates (docs/imbricated.md's short plates) repeating at ``pitch``."""
    length = count * pitch + 4.0
    first = (length - (count - 1) * pitch - 0.5) / 2.0
    return scaledskin.design_from_dict({
        "name": "chain",
        "membrane": {"length": length, "thickness": 1.0, "width": 10.0, "modulus": 450.0},
        "scales": [{"face": "top", "positions": [first + pitch * i for i in range(count)],
                    "length": 0.5, "thickness": 0.1, "contact_modulus": 3000.0,
                    "shape": "imbricated", "inclination": inclination,
                    "plate_length": 6.0, "friction": mu, **extra}],
        "bond": {"kind": "hinge", "hinge_stiffness": 0.5},
        "mesh": {"elements_per_segment": 2},
        "limits": {"membrane_strain": math.inf, "bond_stress_star": math.inf}})


def test_a_chain_gives_a_cell_one_pitch_long_with_its_ends_between_the_scales():
    cell = cell_design(chain())
    assert chain_pitch(chain()) == pytest.approx(2.0)
    assert cell.membrane.length == pytest.approx(2.0)
    # the foot (0.5 long) in the middle of the pitch's bare 1.5
    assert cell.scales[0].positions[0] == pytest.approx(0.75)
    assert cell.imperfection.curvature_star == 0.0


def test_a_design_that_is_no_chain_is_refused_naming_why():
    uneven = chain().to_dict()
    uneven["scales"][0]["positions"][1] += 0.1
    with pytest.raises(DesignError, match="not evenly spaced"):
        chain_pitch(scaledskin.design_from_dict(uneven))
    single = chain().to_dict()
    single["scales"][0]["positions"] = single["scales"][0]["positions"][:1]
    with pytest.raises(DesignError, match="at least two scales"):
        chain_pitch(scaledskin.design_from_dict(single))
    two = chain().to_dict()
    two["scales"].append({**two["scales"][0], "face": "bottom",
                          "positions": [1.0, 4.0, 7.0]})
    with pytest.raises(DesignError, match="one pitch for every group"):
        chain_pitch(scaledskin.design_from_dict(two))


def _contact_state(mu, inclination=15.0, to=0.08):
    """A state of the bent cell past engagement (the tip on the next plate) and its path's
    friction history."""
    model = cell_model(chain(mu=mu, inclination=inclination))
    friction = friction_path(model)
    problem = bending_problem(model, friction)
    path, _ = follow_to(model, problem, to, 16, SolverSettings(), None, str)
    assert path.points[-1].contacts > 0
    return model, problem, path.points[-1].q, friction


def _finite_tangent(gradient, q, free, step=1e-7):
    columns = []
    for d in free:
        dq = np.zeros_like(q)
        dq[d] = step
        columns.append((gradient(q + dq)[free] - gradient(q - dq)[free]) / (2 * step))
    return np.array(columns).T


def test_the_cell_tangent_with_its_image_in_contact_matches_finite_differences():
    model, _, q, _ = _contact_state(0.0)
    rng = np.random.default_rng(3)
    q = q + 1e-5 * rng.standard_normal(len(q))  # off equilibrium: every term enters
    free = model.free_dofs
    tangent = evaluate(model, q).tangent.to_dense()
    fd = _finite_tangent(lambda x: evaluate(model, x, False).gradient, q, free)
    np.testing.assert_allclose(tangent, fd, atol=1e-6 * np.abs(tangent).max())


@pytest.mark.parametrize("regime", ["stick", "slip"])
def test_the_cell_consistent_tangent_with_friction_matches_finite_differences(regime):
    """The history of the last converged state held, each evaluation at its own Coulomb
    limits (``frozen`` None): the symmetric band and the unsymmetric coupling together are
    the derivative of the internal force, through the image."""
    # sliding: mu = 0.3 at 15 degrees, below mu_c = 3.2; sticking: mu = 2 at 30 degrees,
    # above mu_c = 1.44 (docs/imbricated.md, eq. 8), where the tip cannot slide
    model, _, q, friction = (_contact_state(0.3) if regime == "slip" else
                             _contact_state(2.0, 30.0, 0.0835))
    history = friction.history
    right = model.bodies[-1].dofs
    trial = q.copy()
    trial[right[2]] += 1e-9 if regime == "stick" else 2e-4  # bend on a little
    ev = evaluate(model, trial, True, history, None)
    assert ev.friction.slipping.all() == (regime == "slip")
    free = model.free_dofs
    fd = _finite_tangent(lambda x: evaluate(model, x, False, history, None).gradient,
                         trial, free, step=1e-10 if regime == "stick" else 1e-8)
    # the symmetric band, and friction's coupling scattered here (the solve takes it only
    # where a contact slips; in stick it is the regularisation's k_t = mu F_n / s0)
    tangent = BandedTangent(ev.tangent.band, ev.tangent.order).to_dense()
    where = {int(d): i for i, d in enumerate(free)}
    for dofs, c in zip(ev.friction.dofs, ev.friction.coupling, strict=True):
        for a, da in enumerate(dofs):
            for b, db in enumerate(dofs):
                if da in where and db in where:
                    tangent[where[da], where[db]] += c[a, b]
    np.testing.assert_allclose(tangent, fd, atol=1e-5 * np.abs(tangent).max())


def _two_faces(bottom_offset, length=2.0):
    """Rectangles ``length`` long at a pitch of 4 mm on the top face from x = 1, and on the
    bottom face the same pitch shifted by ``bottom_offset``."""
    return scaledskin.design_from_dict({
        "membrane": {"length": 42.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [
            {"face": "top", "positions": [1.0 + 4.0 * i for i in range(10)],
             "length": length, "thickness": 1.0, "contact_modulus": 3000.0},
            {"face": "bottom", "positions": [1.0 + bottom_offset + 4.0 * i
                                             for i in range(9)],
             "length": length, "thickness": 1.0, "contact_modulus": 3000.0}]})


def test_the_cell_ends_in_the_widest_bare_stretch_so_no_scale_straddles_them():
    """Top bases on [1, 2] mod 4, bottom ones on [2.5, 3.5]: bare on [2, 2.5] and on
    [3.5, 5], the wider, so the cell's ends lie at 4.25 (0.25 mod 4) and each scale lies
    inside it."""
    cell = cell_design(_two_faces(1.5, length=1.0))
    top, bottom = (g.positions[0] for g in cell.scales)
    assert (top, bottom) == pytest.approx((0.75, 2.25))
    assert all(g.positions[0] + g.length < cell.membrane.length for g in cell.scales)


def test_bases_that_cover_the_whole_pitch_leave_no_place_for_the_cell_to_end():
    chain = _two_faces(2.0)  # top on [1, 3], bottom on [3, 5]: a valid strip
    with pytest.raises(DesignError, match="cover the whole pitch"):
        cell_design(chain)


def test_a_base_running_past_the_pitch_covers_the_start_of_the_next():
    """(x0 mod p, length): a base on [3.5, 6.5] at a pitch of 4 covers [0, 2.5] too, so
    beside a base on [0.5, 1] the bare stretch is [2.5, 3.5], its middle 3.0; a base on
    [9, 17] at a pitch of 10 leaves only [7, 9] bare."""
    from scaledskin.model.cell import _widest_gap

    design = chain()
    assert _widest_gap([(3.5, 3.0), (0.5, 0.5)], 4.0, design) == pytest.approx(3.0)
    assert _widest_gap([(9.0, 8.0), (1.0, 1.0)], 10.0, design) == pytest.approx(8.0)


def test_a_periodic_bend_refuses_a_chain_without_a_place_to_end_before_it_runs():
    from scaledskin.studies.bend import check_arguments

    with pytest.raises(DesignError, match="cover the whole pitch"):
        check_arguments(_two_faces(2.0), 0.01, 5, allow_large=True, periodic=True)
