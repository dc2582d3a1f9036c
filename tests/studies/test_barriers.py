"""Mode energies and barriers refined as equilibria of the free system: the same at every
probe resolution, and equal on mirror-image modes (issue 9, part 4)."""

import numpy as np
import pytest

import scaledskin
from scaledskin.paper.designs import normalised
from scaledskin.solve.newton import SolverSettings, newton
from scaledskin.studies.compression import compression_problem
from scaledskin.studies.landscape import PROBE_SETTINGS

pytestmark = pytest.mark.validation

FIG9B = normalised(3, 0.04, gap_star=0.05, face="both")


@pytest.fixture(scope="module")
def by_steps():
    return {n: scaledskin.landscape(FIG9B, 0.1, steps=n, settings=PROBE_SETTINGS)
            for n in (120, 240, 480)}


def test_the_mode_ii_barrier_converges_with_the_probe_steps(by_steps):
    barriers = {n: r.mode_ii_barrier for n, r in by_steps.items()}
    assert all(r.mode_ii_verdict == "stable" for r in by_steps.values())
    # the issue asks for 2 %; the refined barrier does not depend on the steps at all
    assert max(barriers.values()) - min(barriers.values()) < 0.02 * barriers[480]
    assert max(barriers.values()) - min(barriers.values()) < 1e-8


def test_refined_modes_are_equilibria_of_the_free_system(by_steps):
    # an independent route to the stable modes: Newton on the free system (no probe) from
    # the nearest probe state; its converged energy is the refined mode's (Brent on the
    # probe position until the probe force vanishes)
    result = by_steps[120]
    model = result.model
    problem = compression_problem(model)
    assert all(m.refined for m in result.modes)
    for mode in (m for m in result.modes if m.stable):
        i = int(np.argmin(np.abs(result.delta_T_star - mode.delta_T_star)))
        solved = newton(problem, result.states[i][:model.n_dof], SolverSettings())
        assert solved.converged and solved.definite
        assert solved.evaluation.energy / result.U0 == pytest.approx(mode.U_star, rel=1e-7)
    ii = result.mode_ii
    lo, hi = (m for m in result.modes if m.kind == "II" and not m.stable)
    # the barrier is the difference of the equilibria's energies, both sides
    assert ii.barriers["left"] == pytest.approx(lo.U_star - ii.U_star, abs=1e-12)
    assert ii.barriers["right"] == pytest.approx(hi.U_star - ii.U_star, abs=1e-12)
    assert not lo.barriers and not hi.barriers  # a saddle has none


def test_mirror_modes_without_contact_have_equal_energies():
    # fig. 6 N_s = 3: one face, no contact anywhere, so Ie and Ii are mirror images and
    # their energies equal up to the imperfection's small bias (kappa* = 1e-4); linear
    # interpolation between probe states gave 1.4840 and 1.5168 (issue 12)
    result = scaledskin.landscape(normalised(3, 0.05, length_star=0.15), 0.1, steps=60,
                                  settings=PROBE_SETTINGS)
    ie = next(m for m in result.modes if m.kind == "Ie")
    ii = next(m for m in result.modes if m.kind == "Ii")
    assert ie.refined and ii.refined
    assert ie.U_star == pytest.approx(ii.U_star, rel=2e-3)
    assert ie.delta_T_star == pytest.approx(-ii.delta_T_star, rel=2e-3)
