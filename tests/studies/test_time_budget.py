"""``max_seconds``: a study past its time budget ends ``interrupted`` with every state
converged so far; study arguments out of range are refused naming the argument."""

import pytest

import scaledskin
from scaledskin import Status, StudyArgumentError

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def strip():
    return scaledskin.load_design(ROOT / "examples" / "paper_strip.toml")


def test_a_compression_past_its_budget_is_interrupted_with_its_states(strip):
    # a million steps of the bare strip take minutes; the budget ends it in a fraction of
    # a second, keeping what converged
    result = scaledskin.compress(strip, to=5.0, steps=1_000_000, max_seconds=0.3,
                                 allow_large=True)
    assert result.status is Status.INTERRUPTED
    assert "time budget of 0.3 s spent" in result.message
    assert 1 <= len(result.end_shortening) < 1_000_001
    assert len(result.states) == len(result.end_shortening)


def test_a_generous_budget_changes_nothing(strip):
    free = scaledskin.compress(strip, to=2.0, steps=20)
    bounded = scaledskin.compress(strip, to=2.0, steps=20, max_seconds=600)
    assert bounded.status is Status.CONVERGED
    assert (bounded.force == free.force).all()


def test_a_landscape_past_its_budget_is_interrupted(strip):
    # the bare strip: its path never locks (the paper experiment's start compression
    # locks by its membrane strain at delta_L* = 0.065, which a warm run reaches within
    # the budget), and 100,000 probe steps take some 8 s on 2 cores
    result = scaledskin.landscape(strip, steps=100_000, max_seconds=0.5, allow_large=True)
    assert result.status is Status.INTERRUPTED
    assert "time budget" in result.message


@pytest.mark.parametrize("seconds", [0, -1, float("nan"), "5", True])
def test_a_budget_must_be_positive(strip, seconds):
    with pytest.raises(StudyArgumentError, match="max_seconds") as caught:
        scaledskin.compress(strip, to=1.0, steps=2, max_seconds=seconds)
    assert caught.value.argument == "max_seconds"


def test_a_shortening_lost_to_round_off_is_refused(strip):
    # 1e-19 of the membrane: far below the 1e-16 relative round-off of a node's position
    long = strip.model_copy(update={"membrane": strip.membrane.model_copy(
        update={"length": 1e19})})
    with pytest.raises(StudyArgumentError, match="round-off") as caught:
        scaledskin.compress(long, to=1.0, steps=2)
    assert caught.value.argument == "to"
    with pytest.raises(StudyArgumentError, match="round-off") as caught:
        scaledskin.landscape(strip, end_shortening_star=1e-300)
    assert caught.value.argument == "end_shortening_star"


@pytest.mark.parametrize("steps", [0, 2.5, "10", True])
def test_steps_must_be_a_whole_number(strip, steps):
    with pytest.raises(StudyArgumentError, match="steps") as caught:
        scaledskin.compress(strip, to=1.0, steps=steps)
    assert caught.value.argument == "steps"


@pytest.mark.slow
def test_a_design_of_a_thousand_scales_ends_by_its_budget():
    # 1,000 scales on a 2 m membrane: 24,000 DOFs whose path bifurcates again and again
    # (90 s to its first two steps on a 2-core machine); the budget of 5 s ends it with the
    # states it reached, the stability descent included
    design = scaledskin.design_from_dict({
        "membrane": {"length": 2000.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": "top", "count": 1000, "thickness": 0.5, "gap": 0.5,
                    "contact_modulus": 3000.0}]})
    result = scaledskin.compress(design, to=20.0, steps=10, max_seconds=5)
    assert result.status is Status.INTERRUPTED
    assert "time budget of 5 s spent" in result.message
    assert len(result.end_shortening) >= 1
    print(f"\n1,000 scales: {len(result.end_shortening)} states of {result.model.n_dof} DOFs "
          "in the budget")
