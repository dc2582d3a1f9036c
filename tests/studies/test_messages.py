"""Messages in the quantities the user reads (issue 19): the path parameter of each study
said as delta_L (with the design's length unit and delta_L*), F_L, delta_T* or F_T*, never
as the solver's internal ``t``."""

import numpy as np
import pytest

import scaledskin
from scaledskin.model.assembly import build_model
from scaledskin.solve.problem import Problem
from scaledskin.studies.compression import compression_problem, force_problem
from scaledskin.studies.landscape import probe_problem

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def model():
    return build_model(scaledskin.load_design(ROOT / "examples" / "paper_strip.toml"))


def test_a_problem_without_a_description_says_t():
    bare = Problem(evaluate=None, energy=None, prescribe=None, free=np.zeros(0, int),
                   scale=np.ones(1), energy_scale=1.0)
    assert bare.where(0.25) == "t = 0.25"


def test_a_compression_says_its_end_shortening_in_length_units(model):
    # 2 mm of the 50 mm strip: delta_L* = 0.04
    assert compression_problem(model).where(2.0) == "delta_L = 2 mm (delta_L* = 0.04)"
    _, loaded = force_problem(model)
    assert loaded.where(0.3) == "F_L = 0.3 N"


def test_a_probe_says_delta_t_star_from_the_straight_strip(model):
    _, probe = probe_problem(model, 5.0)
    y0 = model.midpoint.position(model.q_ref)[1]
    # the probe's parameter is the mid-point's height: 5 mm above the reference, of 50 mm
    assert probe.where(y0 + 5.0) == "delta_T* = +0.1000"
    _, force = probe_problem(model, 5.0, control="force")
    m = model.design.membrane
    assert force.where(m.bending_stiffness / m.length**2) == "F_T* = +1"
