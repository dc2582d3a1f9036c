"""The paper's experiment design (six scales t = 2.5, L = 7.75, d = 0.5 mm, E_ct = 3 GPa on
one face of the bare strip): P2-P4 of SPEC.md.

Each test prints the paper's number beside the model's and asserts the model's own value
within a stated tolerance. Where the model as specified (perfectly rigid bonded segments)
cannot give the paper's number the assertion is on what the model gives, and
``docs/validation.md`` gives both numbers and the reason (no tuning).
"""

import numpy as np
import pytest

import scaledskin
from scaledskin.design import Bond
from scaledskin.paper.designs import NO_LIMITS, bare_strip, paper_experiment

pytestmark = pytest.mark.validation

STEPS = 120  # delta_L = 0 to 6 mm in 0.05 mm steps


@pytest.fixture(scope="module")
def bare():
    return scaledskin.compress(bare_strip(), to=6.0, steps=STEPS)


@pytest.fixture(scope="module")
def extrados():
    """Mode Ie: kappa* > 0 bows the strip toward +y, away from the top scales; the paper's
    plain model (no limits: the linear membrane strained past 0.2 is not stopped)."""
    return scaledskin.compress(paper_experiment(curvature_star=1e-4, limits=NO_LIMITS),
                               to=6.0, steps=STEPS)


@pytest.fixture(scope="module")
def intrados():
    """Mode Ii: kappa* < 0 bows the strip toward -y, the top scales on the concave side;
    the paper's plain model."""
    return scaledskin.compress(paper_experiment(curvature_star=-1e-4, limits=NO_LIMITS),
                               to=6.0, steps=STEPS)


def test_with_the_default_limits_mode_ii_locks_at_the_strain_limit():
    # the plain model's Ii strains its free gaps past 0.2 at 2.05 mm (issue 19's audit of
    # fig. 4c): with the default limits the compression ends there, jammed, the first
    # state beyond the limit its last
    result = scaledskin.compress(paper_experiment(curvature_star=-1e-4), to=6.0, steps=STEPS)
    assert result.status == "jammed"
    assert result.message.startswith("locked at delta_L* = ")
    assert result.jam["limit"] == "membrane_strain" and result.jam["value"] > 0.2
    assert result.membrane_strain[-1] > 0.2 >= result.membrane_strain[-2]
    assert 1.5 < result.end_shortening[-1] < 2.5


@pytest.fixture(scope="module")
def bonded():
    """The compliant-bond option (membrane's half thickness as an elastic layer), mode Ie."""
    design = paper_experiment(curvature_star=1e-4).model_copy(update={"bond": Bond()})
    return scaledskin.compress(design, to=6.0, steps=60)


def test_both_modes_compress_to_6_mm_with_every_step_converged(extrados, intrados):
    for result, mode in ((extrados, "Ie"), (intrados, "Ii")):
        assert result.status == "converged"
        assert result.cuts == 0
        assert result.end_shortening[-1] == pytest.approx(6.0)
        assert result.mode == mode
        assert np.all(result.stable)


def test_p2_critical_force_ratio(bare, extrados, intrados, bonded):
    """Paper: about 3. Rigid bonded segments leave 3.5 mm of the 50 mm strip to bend; the
    reference is the linear buckling load of that column, from an independent frame model
    (``tests/buckling_reference.py``: seven 0.5 mm gaps of the membrane between six rigid
    7.75 mm segments), which the knee of the nonlinear curve meets as closely as the bare
    strip's knee meets Euler's load (0.4 %)."""
    from buckling_reference import critical_force

    m = paper_experiment().membrane
    ei, ea = m.bending_stiffness, m.axial_stiffness
    column = [(0.5, False)] + [(7.75, True), (0.5, False)] * 6
    reference = critical_force(column, ei, ea, 0.05) / critical_force([(50.0, False)], ei, ea,
                                                                       0.5)
    ratio_e = extrados.critical_force / bare.critical_force
    ratio_i = intrados.critical_force / bare.critical_force
    print(f"P2 F_cr scaled / bare: paper ~3, linear buckling of the rigid-segment column "
          f"{reference:.2f}, rigid bond {ratio_e:.2f} (Ie) {ratio_i:.2f} (Ii), compliant bond "
          f"{bonded.critical_force / bare.critical_force:.2f}")
    assert critical_force([(50.0, False)], ei, ea, 0.5) == pytest.approx(
        m.euler_load, rel=1e-4)  # the reference itself: Euler's clamped load
    assert ratio_e == pytest.approx(ratio_i, rel=1e-3)  # identical until the scales touch
    assert ratio_e == pytest.approx(reference, rel=0.01)
    # the compliant layer lets the membrane under the scales bend: between bare and rigid
    assert 1.0 < bonded.critical_force / bare.critical_force < 0.6 * ratio_e


def test_p3_contact_onsets_in_mode_ii(intrados):
    """Paper (experiment; DEM agrees): first contact at 1.2 mm, all gaps closed at 4.2 mm.
    The rigid-segment model closes its gaps earlier (0.55 and 1.8 mm, docs/validation.md);
    the reference is geometry: two scales t = 2.5 mm tall on a membrane of half thickness
    0.7 mm, d = 0.5 mm apart, touch when the gap has turned them by
    ``phi = d (1 - eps) / (t + t_m / 2)`` (the gap shortened by its strain ``eps = F / EA``)."""
    fine = scaledskin.compress(paper_experiment(curvature_star=-1e-4), to=1.0, steps=200)
    first = int(np.flatnonzero(fine.n_contacts > 0)[0])
    bodies = sorted(fine.model.rigid_bodies, key=lambda b: b.s_range[0])

    def turn(q):  # the largest rotation across a gap between two scales
        return np.abs(np.diff([q[b.dofs[2]] for b in bodies])).max()

    m = fine.design.membrane
    onset = 0.5 * (1 - fine.force[first] / m.axial_stiffness) / (2.5 + m.thickness / 2)
    print(f"P3 mode Ii onsets: paper 1.2 / 4.2 mm, model {intrados.first_contact_delta_L} / "
          f"{intrados.all_closed_delta_L} mm; touching rotation {turn(fine.states[first]):.5f}"
          f" rad against the geometry's {onset:.5f}")
    assert turn(fine.states[first]) == pytest.approx(onset, rel=2e-3)
    assert turn(fine.states[first - 1]) < turn(fine.states[first])
    first_coarse, closed = intrados.first_contact_delta_L, intrados.all_closed_delta_L
    # the 120-step run touches at the first of its states past the fine run's onset
    assert fine.end_shortening[first] <= first_coarse < fine.end_shortening[first] + 0.05
    assert first_coarse < closed
    # contact stiffens: the force at 6 mm is many times the extrados one
    assert intrados.force[-1] > 10 * intrados.critical_force


def test_p3_in_mode_ie_the_end_scales_meet_the_clamps_first(extrados):
    """Paper: no contact in mode Ie. Its gaps open, but near the clamps the strip bends the
    other way and turns each end scale into its clamp: the scale's outer corner,
    ``t + t_m / 2`` above the membrane, meets the clamp's jaw when the free membrane of the
    clamp gap has turned it by ``d (1 - eps) / (t + t_m / 2)`` (as two scales meet across a
    gap, above; ``eps = F / EA``). Both end scales meet their jaws together (symmetry),
    before any two scales touch."""
    n = len(extrados.model.rigid_bodies)
    on_jaws = [sum(c.bodies[1] >= n for c in cs) for cs in extrados.contacts]
    between_scales = [sum(c.bodies[1] < n for c in cs) for cs in extrados.contacts]
    first = int(np.flatnonzero(on_jaws)[0])
    assert on_jaws[first] == 2 and not any(between_scales[:first + 1])
    end = min(extrados.model.rigid_bodies, key=lambda b: b.s_range[0])
    m = extrados.design.membrane
    onset = 0.5 * (1 - extrados.force[first] / m.axial_stiffness) / (2.5 + m.thickness / 2)
    turn = [q[end.dofs[2]] for q in extrados.states]  # the left clamp does not turn
    print(f"P3 mode Ie: the end scales meet the clamps at {extrados.end_shortening[first]} mm, "
          f"turned {turn[first]:.5f} rad against the geometry's {onset:.5f}")
    assert turn[first - 1] < onset <= turn[first] * (1 + 1e-3)


def _interior_hinges(result):
    kappa = result.hinge_curvatures_at(6.0)["kappa_smeared"]
    return kappa[1:-1]  # the two clamp hinges bend the other way in both modes


def test_p4_curvature_uniform_in_ii_and_localised_in_ie(extrados, intrados):
    """Paper fig. 4d: Ii near-uniform (an arc), Ie localised at the ends and the middle.
    In Ie the end scales bear on the clamps' jaws (P3 above), so the middle gap bends
    most; the clamp hinges still bend more than the other interior gaps."""
    ii, ie = _interior_hinges(intrados), _interior_hinges(extrados)
    ends = extrados.hinge_curvatures_at(6.0)["kappa_smeared"][[0, -1]]
    print(f"P4 interior hinge curvatures at 6 mm: Ii {np.round(ii, 4)}, Ie {np.round(ie, 4)}, "
          f"Ie clamp hinges {np.round(ends, 4)}")
    assert np.all(ii > 0)  # one sign: an arc
    assert ii.max() / ii.min() < 2.0
    assert np.sign(ie.min()) != np.sign(ie.max())  # Ie bends back and forth
    middle = len(ie) // 2
    assert np.argmax(np.abs(ie)) == middle  # its largest bend is the middle gap
    assert np.all(np.abs(ends) > np.abs(np.delete(ie, middle)).max())  # then the ends


def test_curvature_profile_covers_the_free_membrane(intrados):
    profile = intrados.curvature_at(6.0)
    assert len(profile["x"]) == len(intrados.model.l0)
    assert np.all((profile["x"] > 0) & (profile["x"] < 50))
    assert np.all(np.isfinite(profile["kappa"]))


def test_results_do_not_depend_on_the_contact_regularisation():
    """A factor of 100 on the regularisation changes the force by far less than 1 %."""
    runs = [scaledskin.compress(paper_experiment(curvature_star=-1e-4).model_copy(
        update={"contact": scaledskin.Contact(regularization=r)}), to=3.0, steps=60)
        for r in (1e-2, 1e-4)]
    grid = np.linspace(0.05, 3.0, 60)
    forces = [np.array([r.force[r.state_index(g)] for g in grid]) for r in runs]
    assert np.max(np.abs(forces[0] / forces[1] - 1)) < 0.01
    assert runs[0].energy[-1] == pytest.approx(runs[1].energy[-1], rel=0.01)
    assert runs[0].first_contact_delta_L == pytest.approx(runs[1].first_contact_delta_L,
                                                          abs=0.051)


@pytest.mark.slow
def test_mesh_convergence_of_the_scaled_compression():
    """Elements per free segment 4, 8, 16 against 32: the differences fall."""
    def run(n):
        design = paper_experiment(curvature_star=-1e-4).model_copy(
            update={"mesh": scaledskin.Mesh(elements_per_segment=n)})
        return scaledskin.compress(design, to=1.5, steps=30)

    reference = run(32)
    errors = [abs(run(n).force[-1] / reference.force[-1] - 1) for n in (4, 8, 16)]
    print(f"scaled mesh convergence, F_L at 1.5 mm: relative differences {errors}")
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] < 1e-3
