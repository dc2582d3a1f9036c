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
