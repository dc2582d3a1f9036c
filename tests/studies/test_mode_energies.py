"""Mode energies are those of the re-converged equilibria (issue 12), not interpolations
between probe states: a mirror-symmetric design's two mode I states have one energy, to
1e-4 U0, whatever the probe's steps; what differs is the imperfection's own effect, linear
in it."""

import pytest

import scaledskin
from scaledskin.paper.designs import normalised

pytestmark = pytest.mark.validation


def _mode_i_energies(curvature_star, steps):
    # figure 6's N_s = 3 (t* = 0.05, L* = 0.15 on one face): its scales never touch, so the
    # design is its own mirror image but for the imperfection (interpolation gave 1.5168
    # against 1.4840 here)
    design = normalised(3, 0.05, length_star=0.15, curvature_star=curvature_star)
    result = scaledskin.landscape(design, steps=steps)
    ie, ii = (next(m for m in result.modes if m.kind == kind) for kind in ("Ie", "Ii"))
    assert ie.refined and ii.refined
    return ie.U_star, ii.U_star


@pytest.mark.parametrize("steps", [24, 60, 120])
def test_a_mirror_symmetric_design_has_one_mode_i_energy(steps):
    u_e, u_i = _mode_i_energies(1e-6, steps)
    assert abs(u_e - u_i) < 1e-4


def test_the_difference_left_is_the_imperfections_linear_effect():
    # the curved stress-free reference (the imperfection, a shallow arch) is what is not
    # mirror-symmetric: its slope w0' adds w0' v' to the axial strain, and since the ends
    # are clamped int w0' v' = -kappa0 int v, linear in kappa0 and odd in the mode's sign,
    # so the mode bowing with the arch and the one bowing against it differ at first order
    # (interpolation errors would not scale with kappa0): a hundred times the imperfection
    # gives a hundred times the difference, to 10 %
    small = _mode_i_energies(1e-6, 60)
    large = _mode_i_energies(1e-4, 60)
    ratio = (large[1] - large[0]) / (small[1] - small[0])
    assert ratio == pytest.approx(100, rel=0.1)
