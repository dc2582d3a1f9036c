"""The deformed geometry exported (face/geometry.py, ``scaledskin export``): fig. 9b's
mode II state as SVG parses and holds the membrane and every scale and jaw; the CSV
holds the same vertices, in the design's length unit."""

import csv
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from click.testing import CliRunner

import scaledskin
from scaledskin.face.cli import main
from scaledskin.face.geometry import export_states, state_geometry
from scaledskin.paper.designs import normalised

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def fig9b():
    # the paper's stable mode II (P9): three scales on each face, two jaws per clamp
    return scaledskin.landscape(normalised(3, 0.04, gap_star=0.05, face="both"), steps=60)


def test_the_mode_ii_state_as_svg_holds_the_membrane_and_every_outline(fig9b, tmp_path):
    written = export_states(fig9b, tmp_path)
    names = sorted(p.name for p in written)
    assert "mode_II_+0.000.svg" in names and "mode_II_+0.000.csv" in names
    root = ET.parse(tmp_path / "mode_II_+0.000.svg").getroot()
    assert root.tag == f"{SVG}svg" and root.get("width").endswith("mm")
    scales = root.find(f"{SVG}g[@id='scales']").findall(f"{SVG}polygon")
    jaws = root.find(f"{SVG}g[@id='jaws']").findall(f"{SVG}polygon")
    assert len(scales) == 6 and len(jaws) == 4  # 3 per face; a jaw per face at each clamp
    assert {s.get("id") for s in scales} == {f"scale {f} {k}" for f in ("top", "bottom")
                                             for k in (1, 2, 3)}
    membrane = root.find(f"{SVG}polyline[@id='membrane']")
    assert len(membrane.get("points").split()) == len(fig9b.model.node_positions(
        fig9b.states[0][:fig9b.model.n_dof]))


def test_the_csv_holds_the_state_in_length_units(fig9b, tmp_path):
    i = int(np.argmin(np.abs(fig9b.delta_T_star - fig9b.mode_ii.delta_T_star)))
    geometry = state_geometry(fig9b.model, fig9b.states[i])
    export_states(fig9b, tmp_path)
    with open(tmp_path / "mode_II_+0.000.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    line = np.array([(float(r["x"]), float(r["y"])) for r in rows if r["part"] == "membrane"])
    np.testing.assert_allclose(line, geometry.membrane, rtol=1e-11, atol=1e-9)
    # the clamped ends: x = 0 and x = L_m - delta_L (50 mm shortened by 5 mm), y = 0
    assert line[0] == pytest.approx([0.0, 0.0], abs=1e-6)
    assert line[-1] == pytest.approx([45.0, 0.0], abs=1e-6)
    assert {r["part"] for r in rows} == {"membrane", "scale", "jaw"}
    assert len({r["index"] for r in rows if r["part"] == "scale"}) == 6


def test_the_command_exports_a_saved_compression_and_refuses_a_bad_state(tmp_path):
    strip = scaledskin.design_from_dict({"membrane": {"length": 50.0, "thickness": 1.4,
                                                      "width": 10.0, "modulus": 4.5}})
    scaledskin.save(scaledskin.compress(strip, to=2.0, steps=4), tmp_path / "c")
    run = CliRunner().invoke(main, ["export", str(tmp_path / "c"), "--out",
                                    str(tmp_path / "g"), "--state", "0", "--state", "-1"])
    assert run.exit_code == 0, run.output
    assert sorted(p.name for p in (tmp_path / "g").iterdir()) == [
        "state_0000.csv", "state_0000.svg", "state_0004.csv", "state_0004.svg"]
    bad = CliRunner().invoke(main, ["export", str(tmp_path / "c"), "--out",
                                    str(tmp_path / "h"), "--state", "9"])
    assert bad.exit_code == 2 and "the result has 5 states" in bad.output
