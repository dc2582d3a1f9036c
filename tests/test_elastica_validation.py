"""The discrete solver against the exact extensible elastica (independent shooting solution)."""

import numpy as np
import pytest

import scaledskin
from scaledskin.validation import elastica

pytestmark = pytest.mark.validation

E, LENGTH, AREA, SECOND = 4.5, 50.0, 14.0, 10 * 1.4**3 / 12


def _strip(elements=None):
    data = {"membrane": {"length": LENGTH, "thickness": 1.4, "width": 10.0, "modulus": E}}
    if elements:
        data["mesh"] = {"elements_per_segment": elements, "max_element_length": LENGTH}
    return scaledskin.design_from_dict(data)


def _errors(result, delta_star):
    i = int(np.argmin(np.abs(result.end_shortening_star - delta_star)))
    assert result.end_shortening_star[i] == pytest.approx(delta_star)
    exact = elastica.clamped_compression(E, AREA, SECOND, LENGTH, delta_star * LENGTH)
    return (result.force[i] / exact.force - 1, result.mid_deflection[i] / exact.mid_deflection - 1,
            result.energy[i] / exact.energy - 1)


@pytest.fixture(scope="module")
def default_run():
    return scaledskin.compress(_strip(), to=0.2 * LENGTH, steps=100)


@pytest.mark.parametrize("delta_star", [0.05, 0.1, 0.2])
def test_post_buckling_matches_the_exact_elastica(default_run, delta_star):
    force_err, deflection_err, energy_err = _errors(default_run, delta_star)
    assert abs(force_err) < 5e-3
    assert abs(deflection_err) < 5e-3
    assert abs(energy_err) < 5e-3


def test_critical_force_matches_the_extensible_threshold(default_run):
    exact = elastica.critical_force(E, AREA, SECOND, LENGTH)
    assert default_run.critical_force == pytest.approx(exact, rel=5e-3)


@pytest.mark.slow
def test_mesh_convergence_is_second_order():
    counts = np.array([10, 20, 40, 80])
    errors = []
    for n in counts:
        result = scaledskin.compress(_strip(n), to=0.1 * LENGTH, steps=20)
        errors.append([abs(e) for e in _errors(result, 0.1)])
    errors = np.array(errors)
    assert np.all(np.diff(errors, axis=0) < 0)  # falls with every refinement
    # slope of log(error) against log(element length): the expected rate is 2
    slopes = [np.polyfit(np.log(LENGTH / counts), np.log(c), 1)[0] for c in errors.T]
    np.testing.assert_allclose(slopes, 2.0, atol=0.3)


def test_force_controlled_probe_snaps_at_the_exact_limit_force():
    # the buckled strip (delta_L = 0.1 L_m, mode I bowed to +y) under a dead transverse
    # force at its mid-point, pushed toward -y (arc length's force control, a dead load on
    # the probe's ghost): along the exact elastica's symmetric branch |F_T| grows to the
    # C-to-S bifurcation, where the antisymmetric branch (whose |F_T| only falls from there)
    # takes over, so the largest force the strip resists is the bifurcation's F_T; past it
    # the strip snaps through to the mirrored side
    from scaledskin.solve.newton import SolverSettings
    from scaledskin.solve.path import follow_path
    from scaledskin.studies.landscape import probe_problem

    delta = 0.1 * LENGTH
    exact = elastica.bifurcation_point(E, AREA, SECOND, LENGTH, delta, sign=1)
    assert exact.mid_displacement > 0  # on the side of the start mode
    start = scaledskin.compress(_strip(), to=delta, steps=20)
    model = start.model
    _, problem = probe_problem(model, delta, control="force")
    y_mid = model.midpoint.position(start.states[-1])[1]
    q0 = np.concatenate([start.states[-1], [y_mid, 0.0]])  # the ghost, then the load DOF
    step = 1e-3  # 0.6 % of the limit force
    targets = np.arange(0.0, 1.2 * exact.transverse_force, -step)
    path = follow_path(problem, q0, targets, SolverSettings(max_cuts=5, max_iterations=20))
    assert path.status == "converged"
    heights = model.midpoint.heights(np.array([p.q[:model.n_dof] for p in path.points]))
    flipped = np.flatnonzero(heights < 0)
    assert len(flipped) > 0  # it snapped through
    last_held, first_beyond = path.points[flipped[0] - 1].t, path.points[flipped[0]].t
    # the snap lies within one load step of the exact limit force, to 1 %
    assert first_beyond <= exact.transverse_force * (1 - 1e-2) + step
    assert last_held >= exact.transverse_force * (1 + 1e-2)
    assert path.bifurcations  # the follower records where the state jumped
