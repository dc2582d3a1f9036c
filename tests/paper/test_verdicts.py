"""Each paper finding's verdict function (paper.verdicts) on hand-made landscapes: one that
shows the paper's claim and must pass, and ones that each break a part of it and must fail,
saying which."""

import numpy as np
import pytest

from scaledskin import Status, design_from_dict
from scaledskin.paper.tolerances import resolved
from scaledskin.paper.verdicts import (
    p6_bare_landscape,
    p7_one_face,
    p8_jams_around_ie,
    p9_stable_mode_ii,
    p10_thickness,
    p11_tuning,
)
from scaledskin.studies.landscape import LandscapeResult, Mode

pytestmark = pytest.mark.unit

TOL = resolved()
DESIGN = design_from_dict({"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0,
                                        "modulus": 4.5}})


def mode(kind, at, u, stable, slope=None, **barriers):
    """A mode; ``slope``: whether F_T*'s slope there says stable (default: as ``stable``,
    the descent's verdict; the two may disagree, and P9 needs both)."""
    slope = stable if slope is None else slope
    return Mode(kind, at, u, stable, slope, 1.0 if slope else -1.0, barriers, refined=True)


def land(*modes, jam_at=None, stopped=False, contacts=0):
    """A landscape with these modes; ``jam_at``: jammed there; ``stopped``: the solver
    stopped the probe before the mirror."""
    jammed = jam_at is not None
    one = np.zeros(1)
    return LandscapeResult(
        design=DESIGN, model=None, end_shortening_star=0.1, delta_T_star=one, F_T_star=one,
        U_star=one, n_contacts=np.array([contacts]), branch=np.zeros(1, dtype=int), states=(),
        contacts=(), modes=tuple(modes), bifurcations=(), jammed=jammed,
        status=Status.JAMMED if jammed else Status.DIVERGED if stopped else Status.CONVERGED,
        message="", U0=1.0, jam={"delta_T_star": jam_at} if jammed else None,
        reached_mirror=not (jammed or stopped))


# --- P6: the bare landscape --------------------------------------------------------------------

BARE = land(mode("I", -0.19, 1.0, True, right=1.0), mode("II", 0.0, 2.0, False),
            mode("I", 0.19, 1.0, True, left=1.0))


def test_p6_passes_on_the_bare_landscape():
    assert p6_bare_landscape(BARE, TOL).agreed


@pytest.mark.parametrize("result, words", [
    (land(mode("I", -0.19, 1.0, True), mode("II", 0.0, 2.0, True), mode("I", 0.19, 1.0, True)),
     "no unstable mode II"),
    (land(mode("I", -0.19, 1.0, True), mode("II", 0.05, 2.0, False),
          mode("I", 0.19, 1.0, True)), "not at 0"),
    (land(mode("I", -0.19, 1.0, True), mode("II", 0.0, 2.0, False)), "1 found"),
    (land(mode("I", -0.19, 1.0, True), mode("II", 0.0, 2.0, False),
          mode("I", 0.19, 1.0, False)), "stable [True, False]"),
    (land(mode("I", -0.19, 1.0, True), mode("II", 0.0, 2.0, False),
          mode("I", -0.05, 1.0, True)), "on one side"),
])
def test_p6_fails_where_the_landscape_is_not_the_bare_strips(result, words):
    verdict = p6_bare_landscape(result, TOL)
    assert not verdict.agreed and words in verdict.why


# --- P7: one face, figure 6 --------------------------------------------------------------------

def fig6(five=None, six=None, three_contacts=0):
    """Ie on the left, the intrados (Ii) on the right, II shifted toward it."""
    shown = land(mode("Ie", -0.18, 3.0, True, right=3.0), mode("II", 0.02, 6.0, False),
                 mode("Ii", 0.19, 3.4, True, left=2.6))
    return {3: land(mode("Ie", -0.18, 1.48, True), mode("II", 0.0, 2.8, False),
                    mode("Ii", 0.18, 1.48, True), contacts=three_contacts),
            5: five or shown, 6: six or shown}


def test_p7_passes_where_the_intrados_rises_and_pushes_ii_toward_it():
    assert p7_one_face(fig6(), TOL).agreed


@pytest.mark.parametrize("results, words", [
    (fig6(three_contacts=2), "N_s=3 touches"),
    # Ie and Ii at one energy and II at the centre: the rigid-bond N_s = 5 of the report
    (fig6(five=land(mode("Ie", -0.18, 3.2693, True, right=3.0), mode("II", -0.0003, 6.0, False),
                    mode("Ii", 0.18, 3.2701, True, left=3.0))),
     "N_s=5: no energy rise on the intrados side"),
    (fig6(five=land(mode("Ie", -0.18, 3.0, True, right=3.0), mode("II", -0.0003, 6.0, False),
                    mode("Ii", 0.19, 3.4, True, left=2.6))), "II not shifted toward the intrados"),
    (fig6(six=land(mode("Ie", -0.18, 3.0, True, right=3.0), mode("II", 0.02, 6.0, True),
                   mode("Ii", 0.19, 3.4, True, left=2.6))), "N_s=6: II stable"),
    (fig6(six=land(mode("Ie", -0.18, 3.0, True, right=1.0), mode("II", 0.02, 6.0, False),
                   mode("Ii", 0.19, 3.4, True, left=2.6))), "Ie not more stable than Ii"),
    (fig6(six=land(mode("Ie", -0.18, 8.0, True), jam_at=-0.1)), "N_s=6: jammed"),
    # a failed N_s = 3 probe shows nothing, not "no contact"
    ({**fig6(), 3: land(stopped=True)}, "N_s=3: the probe stopped"),
    ({5: fig6()[5], 6: fig6()[6]}, "N_s=3: missing"),
    # the probe reached the mirror but met no Ii (a landscape that never bows that way)
    (fig6(five=land(mode("Ie", -0.18, 3.0, True, right=3.0), mode("II", 0.02, 6.0, False))),
     "N_s=5: Ie, Ii or II not found"),
    # Ie unstable (and Ii too): Ie is not the more stable one
    (fig6(six=land(mode("Ie", -0.18, 3.0, False), mode("II", 0.02, 6.0, False),
                   mode("Ii", 0.19, 3.4, False))), "Ie not more stable than Ii"),
])
def test_p7_fails_on_each_part_of_the_claim(results, words):
    verdict = p7_one_face(results, TOL)
    assert not verdict.agreed and words in verdict.why


# --- P8: figure 7b, the stiffest design jams around Ie ------------------------------------------

def ie(u):
    return mode("Ie", -0.17, u, True)


def test_p8_passes_where_only_the_stiffest_jams_short_of_ii():
    results = {3: land(ie(15.5), jam_at=-0.13), 6: land(ie(11.6), mode("II", 0.0, 20.0, False),
                                                        mode("Ii", 0.17, 14.0, True)),
               9: land(ie(9.0), mode("II", 0.0, 18.0, False), mode("Ii", 0.17, 12.0, True))}
    assert p8_jams_around_ie(results, TOL).agreed


@pytest.mark.parametrize("results, words", [
    # the report's rigid bond before issue 12: all three jam, N_s = 9 past II
    ({3: land(ie(15.5), jam_at=-0.13), 6: land(ie(11.6), jam_at=-0.05),
      9: land(ie(9.0), jam_at=0.10)}, "jammed too: N_s=6, N_s=9"),
    # the stiffest reaches the mirror while a softer one jams
    ({3: land(ie(15.5), mode("II", 0.0, 20.0, False), mode("Ii", 0.17, 14.0, True)),
      9: land(ie(9.0), jam_at=-0.1)}, "the stiffest, N_s=3, is not jammed"),
    # the stiffest jams, but past the centre, on the intrados side
    ({3: land(ie(15.5), jam_at=0.1), 9: land(ie(9.0), mode("II", 0.0, 18.0, False),
                                             mode("Ii", 0.17, 12.0, True))}, "not around Ie"),
    # the others' probes stopped in the solver: no evidence that they do not jam
    ({3: land(ie(15.5), jam_at=-0.13), 9: land(ie(9.0), stopped=True)},
     "the probe stopped: N_s=9"),
    # on Ie's side but at the centre: jammed at mode II, not around Ie
    ({3: land(ie(15.5), jam_at=-0.001), 9: land(ie(9.0), mode("II", 0.0, 18.0, False),
                                                mode("Ii", 0.17, 12.0, True))},
     "not around Ie"),
    ({}, "no design"),
])
def test_p8_fails_unless_the_stiffest_alone_jams_around_ie(results, words):
    verdict = p8_jams_around_ie(results, TOL)
    assert not verdict.agreed and words in verdict.why


# --- P9: figure 9b -----------------------------------------------------------------------------

def fig9b(two_stable=True, right_u=1.6, right_at=0.175, two_at=0.0, two_slope=None,
          right_stable=True):
    return land(mode("I", -0.175, 1.6, True, right=3.0), mode("II", -0.074, 4.6, False),
                mode("II", two_at, 3.3, two_stable, slope=two_slope, left=1.3, right=1.3),
                mode("II", 0.073, 4.6, False),
                mode("I", right_at, right_u, right_stable, left=3.0))


def test_p9_passes_on_a_symmetric_landscape_with_a_stable_ii():
    assert p9_stable_mode_ii(fig9b(), TOL).agreed


@pytest.mark.parametrize("result, words", [
    (fig9b(two_stable=False), "mode II not stable"),
    (fig9b(right_u=1.9), "not symmetric"),
    (fig9b(right_at=0.21), "not symmetric"),
    # the descent settles there but F_T*'s slope says unstable: not a stable mode II
    (fig9b(two_slope=False), "mode II not stable"),
    (fig9b(two_at=0.03), "not at the centre"),
    (fig9b(right_stable=False), "the two mode I are not both stable"),
    (land(mode("I", -0.175, 1.6, True), jam_at=-0.1), "jammed"),
])
def test_p9_fails_without_a_stable_ii_or_symmetry(result, words):
    verdict = p9_stable_mode_ii(result, TOL)
    assert not verdict.agreed and words in verdict.why


# --- P10, P11: figure 10 -----------------------------------------------------------------------

def ii(barrier):
    """A landscape whose mode II has this barrier (negative: unstable)."""
    stable = barrier > 0
    two = mode("II", 0.0, 3.0, stable, **({"left": barrier, "right": barrier} if stable else {}))
    return land(mode("I", -0.17, 1.5, True), two, mode("I", 0.17, 1.5, True))


def test_p10_passes_where_the_barrier_rises_to_0_06_and_is_lost_at_0_09():
    assert p10_thickness({0.02: ii(-1), 0.04: ii(1.0), 0.06: ii(1.5), 0.09: ii(-1)}).agreed


@pytest.mark.parametrize("results, words", [
    ({0.02: ii(-1), 0.04: ii(1.7), 0.06: land(stopped=True), 0.09: land(jam_at=0.1)},
     "t*=0.06: the probe stopped"),
    ({0.02: ii(-1), 0.04: ii(1.5), 0.06: ii(1.0), 0.09: ii(-1)}, "does not rise"),
    ({0.02: ii(-1), 0.04: ii(1.0), 0.06: ii(1.5), 0.09: ii(0.5)}, "still stable at t*=0.09"),
    ({0.04: ii(1.0)}, "1 thicknesses"),
    # a mode II unstable at every thickness: not the paper's stable II at 0.06
    ({0.02: ii(-1), 0.04: ii(-1), 0.06: ii(-1), 0.09: ii(-1)}, "II not stable at t*=0.06"),
])
def test_p10_fails_where_the_thickness_does_not_act_as_the_paper_says(results, words):
    verdict = p10_thickness(results)
    assert not verdict.agreed and words in verdict.why


def test_p11_passes_where_both_series_change_iis_barrier():
    gaps = {"d*=0.03": ii(0.5), "d*=0.05": ii(1.7), "d*=0.08": ii(-1)}
    counts = {"N_s=2": ii(-1), "N_s=3": ii(0.8), "N_s=4": ii(1.2)}
    assert p11_tuning(gaps, counts, TOL).agreed


@pytest.mark.parametrize("counts, words", [
    # the report's rigid bond: every design of the count series jams
    ({"N_s=2": land(jam_at=0.1), "N_s=3": land(jam_at=0.1), "N_s=4": land(jam_at=0.1)},
     "count: 0 of 3 designs reach mode II"),
    ({"N_s=2": ii(1.0), "N_s=3": ii(1.05), "N_s=4": ii(1.02)}, "count: the barriers do not"),
])
def test_p11_fails_where_a_series_tunes_nothing(counts, words):
    gaps = {"d*=0.03": land(jam_at=0.1), "d*=0.05": ii(1.7), "d*=0.08": ii(-1)}
    verdict = p11_tuning(gaps, counts, TOL)
    assert not verdict.agreed and words in verdict.why


def test_p11_judges_the_gap_series_too():
    counts = {"N_s=2": ii(-1), "N_s=3": ii(0.8), "N_s=4": ii(1.2)}
    flat = {"d*=0.03": ii(1.0), "d*=0.05": ii(1.05), "d*=0.08": ii(1.02)}
    verdict = p11_tuning(flat, counts, TOL)
    assert not verdict.agreed and "gap: the barriers do not change" in verdict.why
    one = {"d*=0.03": land(jam_at=0.1), "d*=0.05": ii(1.7), "d*=0.08": land(jam_at=0.1)}
    verdict = p11_tuning(one, counts, TOL)
    assert not verdict.agreed and "gap: 1 of 3 designs reach mode II" in verdict.why


@pytest.mark.slow  # 26 mutants, a pytest run each: about a minute
def test_no_check_of_the_verdicts_can_be_deleted_with_these_tests_green():
    import subprocess
    import sys
    from pathlib import Path

    tool = Path(__file__).resolve().parents[2] / "docs" / "tools" / "verdict_mutations.py"
    run = subprocess.run([sys.executable, str(tool)], capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 of the checks can be deleted" in run.stdout
