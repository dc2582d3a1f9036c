"""How studies end: the :class:`Status` values, ``raise_on_failure`` and settings checks."""

import numpy as np
import pytest

import scaledskin
from scaledskin.solve.newton import SolverSettings
from scaledskin.solve.status import Status, StudyFailed

pytestmark = pytest.mark.unit


def test_status_values_are_the_documented_strings():
    # the strings files and the CLI show (README, summary.json)
    assert [s.value for s in Status] == ["converged", "step_limit", "jammed", "diverged",
                                         "nonfinite", "interrupted"]
    assert Status("jammed") is Status.JAMMED
    assert Status.CONVERGED == "converged"  # a str
    assert Status.CONVERGED.ok
    assert not any(s.ok for s in Status if s is not Status.CONVERGED)


def test_raise_on_failure_raises_study_failed_with_the_result(paper_strip):
    # one Newton iteration cannot converge a compression step from the previous state
    # (the predictor's residual is far above 1e-8), and one cut does not help: diverged
    settings = SolverSettings(max_iterations=1, max_cuts=1, raise_on_failure=True)
    with pytest.raises(StudyFailed) as caught:
        scaledskin.compress(paper_strip, to=5.0, steps=5, settings=settings)
    result = caught.value.result
    assert isinstance(result, scaledskin.CompressionResult)
    assert result.status is Status.DIVERGED
    assert str(caught.value).startswith("diverged: ")
    # the reference state (delta_L = 0) is an equilibrium and is kept
    assert len(result.states) >= 1
    assert result.end_shortening[0] == 0.0
    assert result.end_shortening[-1] < 5.0


def test_without_raise_on_failure_the_same_failure_is_returned(paper_strip):
    settings = SolverSettings(max_iterations=1, max_cuts=1)
    result = scaledskin.compress(paper_strip, to=5.0, steps=5, settings=settings)
    assert result.status is Status.DIVERGED
    assert result.message


def test_raise_on_failure_returns_normally_on_success(paper_strip):
    settings = SolverSettings(raise_on_failure=True)
    result = scaledskin.compress(paper_strip, to=1.0, steps=5, settings=settings)
    assert result.status is Status.CONVERGED
    np.testing.assert_allclose(result.end_shortening, np.linspace(0.0, 1.0, 6), atol=1e-12)


@pytest.mark.parametrize("predictor", ["cubic", "Parabola", ""])
def test_invalid_predictor_raises(predictor):
    with pytest.raises(ValueError, match="predictor"):
        SolverSettings(predictor=predictor)


def test_one_solve_per_step_is_enough_for_a_path_without_cuts(paper_strip):
    # pre-buckling (delta_L = 0.05 mm, below the Euler shortening ~0.13 mm): every step of
    # the default run converges at once, without cuts
    plain = scaledskin.compress(paper_strip, to=0.05, steps=4)
    assert plain.status is Status.CONVERGED and plain.cuts == 0
    budget = SolverSettings(max_solves_per_step=1)
    result = scaledskin.compress(paper_strip, to=0.05, steps=4, settings=budget)
    assert result.status is Status.CONVERGED
