"""The size guard (studies.size): estimates from the design alone, refusal beyond the
limits, ``allow_large`` to go on anyway."""

import numpy as np
import pytest

import scaledskin
from scaledskin.studies.size import MEMORY_LIMIT, StudyTooLarge, check_size, estimate_size

STRIP = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}}
SIX = {**STRIP, "scales": [{"face": "top", "count": 6, "thickness": 2.5, "gap": 0.5,
                            "contact_modulus": 3000.0}],
       "mesh": {"elements_per_segment": 8}}


def test_the_bare_strip_counts_what_the_model_builds():
    design = scaledskin.design_from_dict(STRIP)
    size = estimate_size(design, 101)
    model = scaledskin.compress(design, to=1.0, steps=2).model
    assert (size.elements, size.bodies, size.contact_pairs) == (40, 0, 0)  # L_m / 40 default
    assert size.dofs == model.n_dof  # 3 per node of 41 nodes
    assert size.states == 101


def test_the_six_scale_design_counts_its_bodies_and_neighbouring_pairs():
    design = scaledskin.design_from_dict(SIX)
    size = estimate_size(design, 11)
    model = scaledskin.compress(design, to=1.0, steps=2).model
    # six scales on one face: six bodies, five neighbouring pairs; seven free segments of
    # eight elements (each 0.5 mm gap is far below L_m / 40 = 1.25 mm)
    assert (size.bodies, size.contact_pairs, size.elements) == (6, 5, 56)
    assert size.dofs == model.n_dof


@pytest.mark.parametrize("extra", [
    {"mesh": {"max_element_length": 0.1}},
    {"scales": [{"face": "both", "count": 9, "thickness": 2.5, "gap": 0.5,
                 "contact_modulus": 3000.0}]},
    {"scales": SIX["scales"], "bond": {}},
    {"scales": [{"face": "top", "count": 60, "thickness": 0.3, "gap": 0.1,
                 "contact_modulus": 3000.0}]},
])
def test_the_estimate_counts_the_dofs_of_the_model_built(extra):
    design = scaledskin.design_from_dict({**STRIP, **extra})
    model = scaledskin.compress(design, to=0.5, steps=1).model
    size = estimate_size(design, 2)
    assert (size.dofs, size.elements) == (model.n_dof, len(model.l0))


def test_memory_and_time_grow_with_the_states():
    design = scaledskin.design_from_dict(STRIP)
    small, large = estimate_size(design, 100), estimate_size(design, 10_000)
    assert large.memory_bytes == pytest.approx(100 * small.memory_bytes)
    assert large.seconds == pytest.approx(100 * small.seconds)


def test_ten_million_steps_are_refused_with_the_way_to_lift_the_limit():
    design = scaledskin.design_from_dict(STRIP)
    with pytest.raises(StudyTooLarge, match="allow-large") as caught:
        scaledskin.compress(design, to=5.0, steps=10_000_000)
    assert caught.value.estimate.memory_bytes > MEMORY_LIMIT
    assert "123 DOFs" in str(caught.value)
    # allowed, the guard only reports
    assert check_size(design, 10_000_001, allow_large=True).states == 10_000_001


def test_a_landscape_is_guarded_too():
    design = scaledskin.design_from_dict(STRIP)
    with pytest.raises(StudyTooLarge):
        scaledskin.landscape(design, steps=10_000_000)


def test_the_estimate_is_exact_on_random_layouts():
    # one or two faces, uniform layouts of 1-8 scales, either bond, coarse to fine meshes:
    # the estimate counts with the mesher's own code (model.assembly.mesh_size), so it must
    # match what build_model builds on every one (a bonded design with 7 bottom and 2 top
    # scales was 198 estimated against 438 built before)
    from scaledskin.model.assembly import build_model

    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(120):
        groups = [{"face": face, "count": int(rng.integers(1, 9)), "thickness": 1.0,
                   "gap": float(rng.uniform(0.2, 2.0)), "contact_modulus": 3000.0}
                  for face in ("top", "bottom") if rng.random() < 0.7]
        data = {**STRIP, "scales": groups,
                "mesh": {"elements_per_segment": int(rng.integers(1, 10))}}
        if rng.random() < 0.5:
            data["bond"] = {}
        try:
            design = scaledskin.design_from_dict(data)
        except scaledskin.DesignError:
            continue
        model = build_model(design)
        size = estimate_size(design, 2)
        assert (size.dofs, size.elements) == (model.n_dof, len(model.l0)), data
        checked += 1
    assert checked > 50
