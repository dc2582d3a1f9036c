"""What the figures say (issue 19): units on the axes and in the marks, the legend naming
the mode a curve reached, the stretch past a limit drawn apart and named, modes written
so that I_i and II differ, map axes with their quantities."""

import numpy as np
import pytest

import scaledskin
from scaledskin.face import plot
from scaledskin.face.maps import axis_label

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def strip():
    return scaledskin.load_design(ROOT / "examples" / "paper_strip.toml")


def _legend(fig):
    return [t.get_text() for ax in fig.axes if ax.get_legend()
            for t in ax.get_legend().get_texts()]


def test_a_curve_labelled_with_another_mode_says_which_it_reached(strip):
    result = scaledskin.compress(strip, to=2.0, steps=10)
    assert result.mode == "I"  # the bare strip bows in mode I
    fig = plot.compression_curves_figure({"mode Ii": result, "bare, mode I": result})
    texts = _legend(fig)
    assert "mode Ii (reached I)" in texts
    assert "bare, mode I" in texts  # the label that names the reached mode is left alone
    ax = fig.axes[0]
    assert "(mm)" in ax.get_xlabel() and "(N)" in ax.get_ylabel()


def test_the_stretch_past_the_strain_limit_is_dashed_and_named(strip):
    # the bare strip carries F_cr / EA = 0.0026 of strain as it buckles: a limit of 0.002
    # is passed on the way, after a few of the 0.05 mm steps
    strict = strip.model_copy(update={"limits": strip.limits.model_copy(
        update={"membrane_strain": 0.002})})
    result = scaledskin.compress(strict, to=2.0, steps=40)
    assert result.status == "jammed" and result.warnings  # it warns, then locks
    fig = plot.compression_curves_figure({"strict": result})
    assert "strict: past the membrane strain limit 0.002" in _legend(fig)
    dashed = [line for line in fig.axes[0].lines if line.get_linestyle() == "--"]
    assert len(dashed) == 1 and len(dashed[0].get_xdata()) >= 2


def test_first_contact_is_marked_with_its_unit():
    experiment = scaledskin.load_design(ROOT / "examples" / "paper_experiment.toml")
    result = scaledskin.compress(experiment, to=1.5, steps=15)
    assert result.first_contact_delta_L is not None
    texts = _legend(plot.compression_curves_figure({"Ie": result}))
    assert any(t.startswith("first contact") and t.endswith(" mm") for t in texts), texts


def test_modes_are_written_apart():
    assert plot.mode_label("Ii") != plot.mode_label("II")
    assert plot.mode_label("Ie") == r"I$_\mathrm{e}$" and plot.mode_label("II") == "II"


def test_map_axes_name_their_quantity_and_unit():
    assert axis_label("t_star") == r"scale thickness $t^* = t / L_m$"
    assert axis_label("gap", "in") == "gap d (in)"
    assert axis_label("mesh.elements_per_segment") == "mesh.elements_per_segment"


def test_shapes_are_drawn_one_state_per_panel(strip):
    # five translucent states overlaid could not be read: one panel per state, each
    # titled with its end shortening and unit, one x label under the stack
    result = scaledskin.compress(strip, to=2.0, steps=8)
    fig = plot.shapes_figure(result, count=5)
    titles = [ax.get_title() for ax in fig.axes]
    assert len(titles) == 5 and all(t.endswith(" mm") for t in titles)
    assert [bool(ax.get_xlabel()) for ax in fig.axes] == [False] * 4 + [True]


def test_every_paper_figure_has_units_modes_and_its_warnings():
    # (every figure of the rigid-bond reproduce: about 3 s, its designs lock early)
    # the figures of `make demo` built as reproduce draws them (rigid bond, default
    # limits), read back: every axis of a compression says its unit, every curve labelled
    # with a mode names the mode it reached, every curve that passes the strain limit has
    # its dashed stretch, every landscape names its modes
    from scaledskin.paper.figures import FIGURES

    for name, build in FIGURES.items():
        figure = build()
        for panel in figure.compression_panels:
            if panel.curvature_at is not None:
                continue
            fig = plot.compression_curves_figure(panel.results, panel.title)
            ax = fig.axes[0]
            assert ax.get_xlabel().endswith("(mm)") and ax.get_ylabel().endswith("(N)"), name
            texts = _legend(fig)
            for label, result in panel.results.items():
                named = plot._named_mode(label)
                if named is not None and result.mode is not None and named != result.mode:
                    assert any("reached" in t for t in texts if t.startswith(label)), label
                passes = np.asarray(result.membrane_strain) > result.design.limits.membrane_strain
                assert passes.any() == any(t.startswith(f"{label}: past the membrane strain")
                                           for t in texts), (name, label)
        for panel in figure.panels:
            fig = plot.landscape_figure(list(panel.results.values()), list(panel.results),
                                        panel.title)
            shown = {t.get_text() for t in fig.axes[0].texts}
            for result in panel.results.values():
                assert {plot.mode_label(m.kind) for m in result.modes} <= shown, name
