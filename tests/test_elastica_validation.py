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
