"""Shared test configuration: floating-point errors raise, designs of the paper as fixtures."""

import os

import numpy as np
import pytest
from hypothesis import settings

import scaledskin

np.seterr(all="raise")

# CI runs the same hypothesis examples every time (a landing must not hinge on luck);
# local runs keep exploring new ones
settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")

PAPER_STRIP = {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}


@pytest.fixture(autouse=True)
def _no_stop_left_behind():
    """A stop request is per process: one left set by a test (one that failed half way,
    say) would end every later study of the run ``interrupted``."""
    yield
    from scaledskin.solve.interrupt import clear_stop

    clear_stop()


@pytest.fixture
def paper_strip():
    """The bare polyurethane strip of the paper (mm, N, MPa)."""
    return scaledskin.design_from_dict({"membrane": dict(PAPER_STRIP)})


@pytest.fixture
def paper_experiment():
    """Six scales t = 2.5, d = 0.5 mm (L = 7.75 mm) on the top face of the strip."""
    return scaledskin.design_from_dict({
        "membrane": dict(PAPER_STRIP),
        "scales": [{"face": "top", "count": 6, "thickness": 2.5, "gap": 0.5,
                    "contact_modulus": 3000.0}],
    })
