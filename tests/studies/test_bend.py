"""The pure bending study (``studies/bend.py``) against closed forms.

Expected values and where they come from:

- Bare strip: clamps turned by ``-+ kappa L_m / 2`` with the axial force free bend it into
  a circular arc, ``M = E I kappa`` (Euler-Bernoulli) and a chord ``2 sin(kappa L_m / 2) /
  kappa``.
- Scaled strip before contact (rigid bonds): the ``n`` gaps of length ``d`` (between the
  scales and at each clamp) carry the whole turn ``kappa L_m``, each bent at ``kappa L_m /
  (n d)``; the energy ``n E I (kappa L_m / (n d))^2 d / 2`` gives ``M = (dU/dkappa) / L_m =
  E I L_m kappa / (n d)``.
- Intrados lock (issue 20's closed form): a gap of ``d`` turns about its middle; the top
  corners of its two scales, ``H = t + t_m / 2`` from the centre line, meet when it has
  turned ``d / H``; all ``n`` gaps turn alike, so the strip locks at ``kappa = n d / (H
  L_m)``.
- Parallelogram scales (slant ``a``, tops shifted by ``s = t tan a``): the side faces are
  parallel, ``d cos a`` apart; the leading top corner, at ``x_c = s - d / 2`` from the
  gap's middle and ``H`` above it, moves by ``phi (H, -x_c)`` when the gap turns by
  ``phi``, so its normal approach is ``phi (H cos a + x_c sin a)``, and contact comes at
  ``phi = d / (H + (s - d / 2) tan a)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import scaledskin
from scaledskin.paper.designs import bare_strip
from scaledskin.solve.status import StudyArgumentError
from scaledskin.studies.bend import bend

pytestmark = pytest.mark.unit

OFF = {"membrane_strain": math.inf, "bond_stress_star": math.inf}
T, TM, D, LM, GAPS = 2.5, 1.4, 0.5, 50.0, 7  # the paper's experiment: 6 scales, 7 gaps


def experiment(face="top", limits=None, **shape):
    return scaledskin.design_from_dict({
        "membrane": {"length": LM, "thickness": TM, "width": 10.0, "modulus": 4.5},
        "scales": [{"face": face, "count": 6, "thickness": T, "gap": D,
                    "contact_modulus": 3000.0, **shape}],
        "limits": OFF if limits is None else limits,
    })


def test_a_bare_strip_bends_into_an_arc_with_moment_ei_kappa():
    design = bare_strip(curvature_star=0.0)  # straight at rest: the chord is L_m
    result = bend(design, to=0.06, steps=12)
    assert result.status == "converged" and not result.n_contacts.any()
    ei, k = design.membrane.bending_stiffness, result.curvature
    np.testing.assert_allclose(result.moment, ei * k, rtol=1e-6, atol=1e-9 * ei * 0.06)
    # the mesh's 40 chords of l0 each turn by kappa l0: the polygon inscribed in the arc,
    # chord l0 sin(kappa L_m / 2) / sin(kappa l0 / 2) (2 sin(kappa L_m / 2) / kappa as
    # l0 -> 0)
    l0 = LM / 40
    chord = l0 * np.sin(k[1:] * LM / 2) / np.sin(k[1:] * l0 / 2)
    np.testing.assert_allclose(result.end_shortening[1:], LM - chord, rtol=1e-8)
    # within (kappa l0)^2 / 24 of the continuous arc (2.3e-4 at kappa l0 = 0.075)
    assert chord / (2.0 * np.sin(k[1:] * LM / 2) / k[1:]) == pytest.approx(1.0, abs=3e-4)


def test_the_moment_is_the_work_conjugate_of_the_curvature():
    # dU/dkappa = M L_m: the energy stored equals L_m times the area under M(kappa)
    result = bend(experiment(), to=0.03, steps=300)
    work = LM * np.concatenate([[0.0], np.cumsum(np.diff(result.curvature)
                                                  * 0.5 * (result.moment[1:]
                                                           + result.moment[:-1]))])
    scale = result.energy.max()
    np.testing.assert_allclose(work, result.energy - result.energy[0], atol=2e-3 * scale)


def test_the_intrados_locks_where_every_gap_closes():
    result = bend(experiment(), to=0.03, steps=60)
    closed_form = GAPS * D / (T + TM / 2) / LM  # 0.021875 1/mm
    assert result.locking_curvature == pytest.approx(closed_form, rel=0.02)
    assert result.first_contact_curvature == pytest.approx(closed_form, rel=0.02)
    ei = 4.5 * 10.0 * TM**3 / 12.0
    assert result.initial_stiffness == pytest.approx(ei * LM / (GAPS * D), rel=1e-6)
    # every gap closes at once: the five scale pairs and the two jaws touch in one step
    onsets = {o["kappa"] for o in result.onsets}
    assert len(result.onsets) == GAPS and len(onsets) == 1
    # past the lock the contacts carry the moment: far stiffer than the free skin
    assert result.tangent_stiffness[-1] > 50 * result.initial_stiffness


def test_the_extrados_follows_the_membrane_with_rigid_segments():
    result = bend(experiment(), to=-0.03, steps=30)
    assert result.status == "converged" and result.first_contact_curvature is None
    ei = 4.5 * 10.0 * TM**3 / 12.0
    np.testing.assert_allclose(result.moment, ei * LM / (GAPS * D) * result.curvature,
                               rtol=1e-6, atol=1e-9)
    assert result.scale_rotation.shape == (len(result.curvature), 6)
    # each gap carries kappa L_m / 7 of the turn, so the k-th rigid scale from the left has
    # turned by the left clamp's -kappa L_m / 2 plus k gaps' worth
    k, turn = np.arange(1, 7), result.curvature[:, None] * LM
    np.testing.assert_allclose(result.scale_rotation, -turn / 2 + k * turn / GAPS,
                               rtol=1e-6, atol=1e-9)


def test_the_design_limits_jam_a_locked_bend():
    result = bend(experiment(limits={}), to=0.03, steps=60)
    assert result.status == "jammed" and result.jam["limit"] in ("membrane_strain",
                                                                   "bond_stress_star")
    assert result.message.startswith("locked at kappa L_m")
    assert result.curvature[-1] > result.locking_curvature


@pytest.mark.parametrize("slant", [15.0, 30.0])
def test_parallelogram_scales_touch_at_the_closed_form(slant):
    a = math.radians(slant)
    shift = T * math.tan(a)
    phi = D / (T + TM / 2 + (shift - D / 2) * math.tan(a))
    result = bend(experiment(shape="parallelogram", slant=slant), to=1.3 / LM, steps=260)
    assert result.first_contact_curvature * LM == pytest.approx(GAPS * phi, rel=0.02)


@pytest.mark.parametrize("to, steps", [(0.0, 10), (math.nan, 10), (1.0, 10), (0.01, 0)])
def test_bad_arguments_are_refused(to, steps):
    with pytest.raises(StudyArgumentError):
        bend(experiment(), to=to, steps=steps)


def test_a_bend_saves_and_reads_back(tmp_path):
    result = bend(experiment(), to=0.025, steps=20)
    scaledskin.save(result, tmp_path)
    names = {p.name for p in tmp_path.iterdir()}
    assert {"bending.csv", "bending.json", "rotations.csv", "contacts.csv", "bending.png",
            "shapes.png", "states.npz"} <= names
    back = scaledskin.load_result(tmp_path)
    np.testing.assert_array_equal(back.moment, result.moment)
    np.testing.assert_array_equal(back.scale_rotation, result.scale_rotation)
    assert back.locking_curvature == result.locking_curvature
    assert back.onsets == result.onsets


def test_a_frictionless_cycle_retraces_its_path_and_gives_back_its_work():
    """Before any contact the free skin is linear elastic: unloading retraces loading
    state by state, the work done on it returns to zero (the trapezoid rule is exact on a
    linear M(kappa)) and nothing is dissipated."""
    result = bend(experiment(), to=0.015, steps=6, cycle=True)
    top = int(np.argmax(result.curvature))
    assert result.cycle and result.curvature[top] == 0.015 and result.curvature[-1] == 0.0
    kappa = np.linspace(0.0, 0.015, 7)  # the requested states, on both branches
    up = np.interp(kappa, result.curvature[:top + 1], result.moment[:top + 1])
    down = np.interp(kappa, result.curvature[top:][::-1], result.moment[top:][::-1])
    np.testing.assert_allclose(down, up, atol=1e-9 * up.max())
    assert result.dissipated_per_cycle == 0.0
    assert abs(result.work[-1]) < 1e-9 * result.work.max()
    assert np.abs(result.energy_balance).max() < 1e-9 * result.work.max()


def imbricated_chain(friction: float, count: int = 4):
    """Imbricated plates on hinges (docs/imbricated.md's short plates, 15 degrees): each
    tip slides along the next plate as the chain bends."""
    pitch, foot, length = 2.0, 0.5, count * 2.0 + 4.0
    first = (length - (count - 1) * pitch - foot) / 2.0
    return scaledskin.design_from_dict({
        "membrane": {"length": length, "thickness": 1.0, "width": 10.0, "modulus": 450.0},
        "scales": [{"face": "top", "positions": [first + pitch * i for i in range(count)],
                    "length": foot, "thickness": 0.1, "contact_modulus": 3000.0,
                    "shape": "imbricated", "inclination": 15.0, "plate_length": 6.0,
                    "friction": friction}],
        "bond": {"kind": "hinge", "hinge_stiffness": 0.5},
        "mesh": {"elements_per_segment": 2},
        "limits": OFF})


@pytest.mark.slow
def test_rubbing_scales_make_a_hysteresis_loop_and_dissipate():
    """Imbricated plates bent past engagement and back, rubbing (mu = 0.2): each tip slides
    along the next plate, against friction both ways, so the loading moment stands above
    the unloading one at the same curvature, the cycle dissipates energy and the work done
    on the skin is not given back. The balance W = U - U_0 + D, the work and the
    dissipation integrated step by step on the same sub-states, closes within 1e-6 of the
    work done at every state (issue 21; measured 2e-9 with friction, 1e-10 without; the
    trapezoid rule over the states had given 1.4e-7 and 2.7e-7). The turn reverses the
    friction within a slip of 2 s0: a near jump of the moment, resolved by the cycle's
    short first step back."""
    rubbing = bend(imbricated_chain(0.2), to=0.1, steps=20, cycle=True)
    plain = bend(imbricated_chain(0.0), to=0.1, steps=20, cycle=True)
    assert rubbing.status.value == plain.status.value == "converged"
    assert plain.dissipated_per_cycle == 0.0
    assert rubbing.dissipated_per_cycle > 0.0
    top = int(np.argmax(rubbing.curvature))
    kappa = 0.08  # engaged (from 0.040) on both branches
    up = np.interp(kappa, rubbing.curvature[:top + 1], rubbing.moment[:top + 1])
    down = np.interp(kappa, rubbing.curvature[top:][::-1], rubbing.moment[top:][::-1])
    assert up > down
    # what the cycle kept is what friction dissipated
    assert rubbing.work[-1] == pytest.approx(rubbing.dissipated_per_cycle, rel=0.1)
    assert np.abs(rubbing.energy_balance).max() < 1e-6 * rubbing.work.max()
    assert np.abs(plain.energy_balance).max() < 1e-6 * plain.work.max()
