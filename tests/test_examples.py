"""Every example runs and its numbers are those the README and docs quote."""

import importlib.util
from pathlib import Path

import pytest

pytestmark = pytest.mark.validation

EXAMPLES = Path(__file__).parent.parent / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_bare_strip_example(tmp_path, capsys):
    example = _load("bare_strip")
    result = example.run()
    example.plot(result, tmp_path)
    assert result.critical_force == pytest.approx(result.design.membrane.euler_load, rel=0.01)
    assert (tmp_path / "compression.csv").exists()
    assert "Euler" in capsys.readouterr().out


def test_intrados_example(tmp_path):
    example = _load("intrados_contact")
    result = example.run()
    example.plot(result, tmp_path)
    assert result.mode == "Ii" and result.first_contact_delta_L is not None
    assert (tmp_path / "curvature.csv").exists() and (tmp_path / "contacts.csv").exists()


def test_stable_mode_two_example(tmp_path, capsys):
    example = _load("stable_mode_two")
    result = example.run()
    example.plot(result, tmp_path)
    two = min((m for m in result.modes if m.kind == "II"), key=lambda m: abs(m.delta_T_star))
    assert two.stable and abs(two.delta_T_star) < 0.01
    assert "II at" in capsys.readouterr().out
    assert (tmp_path / "modes.json").exists()


def test_the_fig10_family_sweep_holds_the_papers_designs():
    # the README's map: the figure-10 designs (paper.designs.normalised, both faces) are
    # grid points of examples/sweeps/fig10_family.toml with the same ids, so the map and
    # `scaledskin reproduce` compare at the same designs
    from scaledskin.paper.designs import normalised
    from scaledskin.paper.figures import STEPS
    from scaledskin.sweeps import load_sweep
    from scaledskin.sweeps.spec import design_id

    spec = load_sweep(EXAMPLES / "sweeps" / "fig10_family.toml")
    assert len(spec) >= 200
    assert spec.study.steps == STEPS and spec.study.end_shortening_star == 0.1
    ids = {p.id for p in spec.points()}
    paper = ([normalised(3, t, gap_star=0.05, face="both") for t in (0.02, 0.04, 0.06, 0.09)]
             + [normalised(3, 0.04, gap_star=d, face="both") for d in (0.03, 0.08)]
             + [normalised(n, 0.04, gap_star=0.03, face="both") for n in (2, 4)])
    assert {design_id(d, spec.study) for d in paper} <= ids


def test_the_search_example_is_valid():
    from scaledskin.sweeps.search import load_search

    spec = load_search(EXAMPLES / "sweeps" / "best_mode_ii.toml")
    assert spec.constraints.min_coverage == 0.8  # the best fig. 10 design's, 1 - 4 * 0.05
    assert set(spec.space) == {"t_star", "d_star"}


def test_the_lock_map_example_bends_periodic_chains():
    """examples/sweeps/imbricated_locks.toml: 5 inclinations x 8 coefficients of a chain
    whose cell is one pitch of 2 mm, bent periodically to kappa L_m = 5.8 (1.03 times the
    kinematic lock, 0.1476 1/mm, times L_m = 38: docs/imbricated.md)."""
    from scaledskin.model.cell import chain_pitch
    from scaledskin.sweeps.spec import load_sweep

    spec = load_sweep(EXAMPLES / "sweeps" / "imbricated_locks.toml")
    points = spec.points()
    assert len(points) == 40 and all(p.error is None for p in points)
    assert spec.study.kind == "bend" and spec.study.periodic is True
    assert {chain_pitch(p.design) for p in points} == {2.0}
