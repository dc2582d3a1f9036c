"""Jamming as physics (:class:`scaledskin.design.Limits`): the probe is jammed at the
first state beyond a limit before the mirrored mode I, which limit says ``jam``; the limit
measures themselves (:func:`scaledskin.studies.observables.limit_values`) against closed
forms."""

import math

import numpy as np
import pytest

import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.model.energy import evaluate
from scaledskin.paper.designs import bare_strip, normalised
from scaledskin.studies.observables import limit_values

pytestmark = pytest.mark.validation

STEPS = 40


def _with_limits(design, **limits):
    return scaledskin.design_from_dict({**design.to_dict(), "limits": limits})


def test_the_membrane_strain_is_the_largest_element_stretch(paper_strip):
    # the flat strip shortened by delta: every element of the straight line has l / l0 =
    # (L - delta) / L (the clamps move the ends, the nodes follow uniformly)
    model = build_model(paper_strip)
    q = model.q_ref.copy()
    x = q[model.element_dofs[:, 0]]
    for dof, xi in zip(model.element_dofs[:, 0], x, strict=True):
        q[dof] = xi * (1.0 - 0.01)
    q[model.element_dofs[-1, 3]] *= 1.0 - 0.01
    values = limit_values(model, q, evaluate(model, q, True))
    assert values["membrane_strain"] == pytest.approx(0.01, rel=1e-9)
    assert values["bond_stress_star"] == 0.0  # no scales, no contact


def test_the_bond_stress_is_the_contact_force_per_bonded_area(paper_experiment):
    # push the second scale into the first: the stress is F_ct / (L w E) of the records
    model = build_model(paper_experiment)
    q = model.q_ref.copy()
    q[model.rigid_bodies[1].dofs[0]] -= 0.6  # the gap is 0.5 mm
    ev = evaluate(model, q, True)
    forces = ev.contact_table.floats[:, 1]
    expected = forces.max() / (7.75 * 10.0) / 4.5  # L = 7.75 mm, w = 10 mm, E = 4.5 MPa
    assert limit_values(model, q, ev)["bond_stress_star"] == pytest.approx(expected, rel=1e-12)


def test_a_design_within_its_limits_reaches_the_mirror():
    result = scaledskin.landscape(normalised(3, 0.04, gap_star=0.05, face="both"), 0.1,
                                  steps=STEPS)
    assert result.status == "converged" and result.reached_mirror
    assert not result.jammed and result.jam is None


def test_a_design_jams_by_the_membrane_strain_limit():
    design = _with_limits(bare_strip(), membrane_strain=0.004)
    result = scaledskin.landscape(design, 0.1, steps=STEPS)
    assert result.status == "jammed" and result.jammed and not result.reached_mirror
    assert result.jam["limit"] == "membrane_strain" and result.jam["value"] > 0.004
    assert result.mode_ii_verdict == "jammed" and result.mode_ii_barrier is None
    # the jam state is the last one of the sweep across, where the probe stopped
    assert result.jam["delta_T_star"] == pytest.approx(result.delta_T_star.min(), abs=1e-12)


def test_a_design_jams_by_the_bond_stress_limit_and_not_without_it():
    base = normalised(3, 0.04, gap_star=0.05, face="both")  # contacts on the way across
    strict = scaledskin.landscape(_with_limits(base, bond_stress_star=1e-3), 0.1, steps=STEPS)
    assert strict.jammed and strict.jam["limit"] == "bond_stress_star"
    assert strict.jam["value"] > 1e-3
    free = scaledskin.landscape(_with_limits(base, bond_stress_star=math.inf,
                                             membrane_strain=math.inf), 0.1, steps=STEPS)
    assert free.reached_mirror and not free.jammed
    # the limits only stop the probe: up to the jam both landscapes are the same path
    n = len(strict.delta_T_star)
    common = np.isin(free.delta_T_star, strict.delta_T_star)
    assert common.sum() >= n - 1


def test_the_mode_ii_lobe_is_the_designs_setting():
    # the bare strip's S-shaped middle mode has equal lobes: mode II for any lobe fraction
    # below 1; the stable mode I states have no second lobe at all
    strict = scaledskin.design_from_dict({**bare_strip().to_dict(),
                                          "classification": {"mode_ii_lobe": 0.9}})
    result = scaledskin.landscape(strict, 0.1, steps=STEPS)
    assert [m.kind for m in result.modes] == ["I", "II", "I"]
    # a mode I with a 10 % counter-lobe reads II with the default 5 % and I with 20 %
    model = build_model(bare_strip())
    x = model.node_positions(model.q_ref)[:, 0] / 50.0
    y = np.where(x < 0.5, 1.0, 0.1) * np.sin(2 * np.pi * x)  # lobes 1 and 0.1 (mm)
    q = model.q_ref.copy()
    nodes = [p.dofs[1] for p in model.node_points]
    q[nodes] += y
    from scaledskin.studies.observables import classify_mode

    assert classify_mode(model, q) == "II"
    loose = build_model(scaledskin.design_from_dict({
        **bare_strip().to_dict(), "classification": {"mode_ii_lobe": 0.2}}))
    assert classify_mode(loose, q) == "I"
