"""The findings over the parameters the paper leaves unstated (paper/sensitivity.py): the
two parameters reach the designs, the defaults are the paper's experiment, and the
sentences say where a finding holds."""

import pytest

from scaledskin.paper.designs import (
    CONTACT_MODULUS_RATIO,
    MEMBRANE_THICKNESS_STAR,
    normalised,
)
from scaledskin.paper.figures import fig9
from scaledskin.paper.sensitivity import (
    MODULUS_RATIOS,
    THICKNESS_STARS,
    Sensitivity,
    SensitivityRow,
    findings_at,
)


def test_the_defaults_are_the_experiments_membrane_and_contact_modulus():
    # the paper's experiment: t_m = 1.4 mm on L_m = 50 mm, E_ct = 3 GPa against E = 4.5 MPa
    design = normalised(3, 0.04, gap_star=0.05, face="both")
    assert design.membrane.thickness == 1.4
    assert design.scales[0].contact_modulus == 3000.0
    assert MEMBRANE_THICKNESS_STAR in THICKNESS_STARS
    assert CONTACT_MODULUS_RATIO in MODULUS_RATIOS


def test_the_unstated_parameters_reach_the_design():
    design = normalised(3, 0.04, gap_star=0.05, face="both", membrane_thickness_star=0.02,
                        contact_modulus_ratio=100.0)
    assert design.membrane.thickness == pytest.approx(1.0)  # 0.02 of 50 mm
    assert design.scales[0].contact_modulus == pytest.approx(450.0)  # 100 x 4.5 MPa
    # the scales' own sizes are still fractions of L_m, untouched
    assert design.scales[0].thickness == pytest.approx(2.0)


def test_a_figure_builds_every_design_with_the_values_given():
    figure = fig9(unstated={"membrane_thickness_star": 0.036, "contact_modulus_ratio": 50.0})
    designs = [saved.result.design for saved in figure.saved]
    assert len(designs) == 3  # fig. 9a's two one-face designs and fig. 9b's
    assert [d.membrane.thickness for d in designs] == pytest.approx([1.8] * 3)  # 0.036 x 50
    assert [d.scales[0].contact_modulus for d in designs] == pytest.approx([225.0] * 3)


def test_at_the_defaults_the_findings_are_the_figures_own():
    own = fig9().findings
    at = findings_at("fig9", MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO)
    assert [(f.key, f.agreed, f.tool) for f in at] == [(f.key, f.agreed, f.tool) for f in own]


def test_only_the_normalised_studies_can_be_varied():
    with pytest.raises(KeyError, match="fig4"):
        findings_at("fig4", 0.028, 600.0)


def _grid(held: dict[tuple[float, float], bool]) -> Sensitivity:
    return Sensitivity(tuple(SensitivityRow(t, e, "P9", ok, "") for (t, e), ok in held.items()))


def test_the_sentence_says_where_a_finding_holds():
    d = (MEMBRANE_THICKNESS_STAR, CONTACT_MODULUS_RATIO)
    some = _grid({(0.02, 10.0): True, (0.02, 100.0): True, d: False, (0.04, 10.0): False})
    text = some.sentence("P9")
    assert text.startswith("P9: holds at 2 of 4 points (not at the defaults)")
    assert "t_m/L_m = 0.02 with E_ct/E = 10, 100" in text
    assert "0.04" not in text.split(":", 2)[2].split("(")[0]
    assert "no point of the grid" in _grid({d: False, (0.02, 10.0): False}).sentence("P9")
    assert "every one of the 2 points" in _grid({d: True, (0.02, 10.0): True}).sentence("P9")


def test_the_grid_lists_its_points_and_findings_in_order():
    rows = (SensitivityRow(0.03, 5.0, "P8", True, ""), SensitivityRow(0.01, 5.0, "P7", False, ""),
            SensitivityRow(0.01, 5.0, "P8", False, ""))
    grid = Sensitivity(rows)
    assert grid.keys == ["P8", "P7"]
    assert grid.points == [(0.01, 5.0), (0.03, 5.0)]
    assert grid.held("P8") == {(0.03, 5.0): True, (0.01, 5.0): False}
