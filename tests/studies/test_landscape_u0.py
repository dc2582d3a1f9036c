"""``U0``, the landscape's energy unit: the bare membrane's mode I energy, computed once per
membrane (:func:`scaledskin.studies.landscape.bare_mode_energy`)."""

import pytest

import scaledskin
from scaledskin.solve.newton import SolverSettings
from scaledskin.solve.status import Status
from scaledskin.studies import landscape as landscape_module
from scaledskin.studies.landscape import PROBE_SETTINGS, _compression_steps, bare_mode_energy

pytestmark = pytest.mark.unit

# end shortenings no other test uses, so the first landscape at ONCE_STAR cannot find its
# U0 cached, whatever the order the tests run in
ONCE_STAR = 0.0437
STAR = 0.0441
STEPS = 6


def _with_scales(design, count, gap):
    """The design's membrane and imperfection with other scales."""
    return scaledskin.design_from_dict({
        "membrane": design.membrane.model_dump(),
        "imperfection": design.imperfection.model_dump(),
        "scales": [{"face": "top", "count": count, "thickness": 2.5, "gap": gap,
                    "contact_modulus": 3000.0}]})


def test_u0_is_computed_once_per_membrane(paper_experiment):
    other = _with_scales(paper_experiment, 4, 1.0)
    assert other.membrane == paper_experiment.membrane
    assert other.scales != paper_experiment.scales
    info = landscape_module._bare_mode_energy.cache_info
    before = info()
    first = scaledskin.landscape(paper_experiment, end_shortening_star=ONCE_STAR, steps=STEPS)
    middle = info()
    second = scaledskin.landscape(other, end_shortening_star=ONCE_STAR, steps=STEPS)
    after = info()
    assert middle.misses == before.misses + 1  # computed for the first design
    assert after.misses == middle.misses  # not again for the second
    assert after.hits == middle.hits + 1  # reused
    assert first.U0 == second.U0


def test_u0_is_the_energy_of_the_bare_compression(paper_experiment, paper_strip):
    result = scaledskin.landscape(paper_experiment, end_shortening_star=STAR, steps=STEPS)
    # the bare strip of the same membrane compressed to the same shortening, explicitly,
    # with the landscape's own settings and its documented number of steps
    assert paper_strip.membrane == paper_experiment.membrane
    assert paper_strip.imperfection == paper_experiment.imperfection
    assert paper_strip.mesh == paper_experiment.mesh
    bare = scaledskin.compress(paper_strip, to=STAR * paper_strip.membrane.length,
                               steps=_compression_steps(STAR), settings=PROBE_SETTINGS)
    assert bare.status == "converged"
    assert result.U0 == pytest.approx(float(bare.energy[-1]), rel=1e-12)
    # and the function itself agrees, for the scaled and the bare design alike
    assert bare_mode_energy(paper_experiment, STAR, PROBE_SETTINGS) == result.U0
    assert bare_mode_energy(paper_strip, STAR, PROBE_SETTINGS) == result.U0


def test_u0_of_a_bare_landscape_is_its_own_compression(paper_strip):
    result = scaledskin.landscape(paper_strip, end_shortening_star=STAR, steps=STEPS)
    bare = scaledskin.compress(paper_strip, to=STAR * paper_strip.membrane.length,
                               steps=_compression_steps(STAR), settings=PROBE_SETTINGS)
    assert result.U0 == pytest.approx(float(bare.energy[-1]), rel=1e-12)
    # U0 against an independent number: the exact extensible elastica's mode I energy at
    # delta_L* = 0.1 (scaledskin.validation.elastica, shooting with solve_ivp), which the
    # 40-element mesh meets to its discretisation error (2e-3 at this shortening,
    # docs/validation.md)
    from scaledskin.validation import elastica

    m = paper_strip.membrane
    exact = elastica.clamped_compression(m.modulus, m.width * m.thickness,
                                         m.width * m.thickness**3 / 12, m.length,
                                         STAR * m.length)
    assert result.U0 == pytest.approx(exact.energy, rel=3e-3)


def test_a_landscape_whose_start_compression_fails_reports_it(paper_strip):
    """One Newton iteration and one cut cannot compress the strip: the landscape says so
    with the compression's own status, and no probe state (before, it probed from wherever
    the compression stopped, or raised IndexError)."""
    settings = SolverSettings(max_iterations=1, max_cuts=1)
    result = scaledskin.landscape(paper_strip, end_shortening_star=0.1, steps=16,
                                  settings=settings)
    assert result.status is Status.DIVERGED
    assert result.message.startswith("start compression")
    assert len(result.delta_T_star) == 0 and not result.modes and not result.jammed
