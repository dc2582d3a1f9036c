"""How each paper design's jam verdict depends on the limits (docs/validation.md).

    .venv/bin/python docs/tools/limits_study.py docs/figures/limits.png

Every landscape design of `scaledskin reproduce` is probed with both limits switched off
(`inf`); along the sweep across, from the start mode I to the mirrored one (or to where the
solver stops), the largest membrane strain and bond stress are recorded (the start compression's
states included). A design jams by a
limit exactly when that largest value exceeds it: the table gives the values at which each
verdict changes, the figure sets them against the defaults.
"""

import math
import sys

import numpy as np

import scaledskin
from scaledskin.design import Limits
from scaledskin.model.energy import evaluate
from scaledskin.paper.designs import normalised
from scaledskin.paper.figures import JAM_STEPS, STEPS
from scaledskin.studies.landscape import PROBE_SETTINGS
from scaledskin.studies.observables import limit_values

DESIGNS = {
    "fig6 N_s=3": (normalised(3, 0.05, length_star=0.15), JAM_STEPS),
    "fig6 N_s=5": (normalised(5, 0.05, length_star=0.15), JAM_STEPS),
    "fig6 N_s=6": (normalised(6, 0.05, length_star=0.15), JAM_STEPS),
    "fig7a t*=0.02": (normalised(3, 0.02, gap_star=0.05), JAM_STEPS),
    "fig7a t*=0.05": (normalised(3, 0.05, gap_star=0.05), JAM_STEPS),
    "fig7a t*=0.08": (normalised(3, 0.08, gap_star=0.05), JAM_STEPS),
    "fig7b N_s=3": (normalised(3, 0.05, gap_star=0.01), JAM_STEPS),
    "fig7b N_s=6": (normalised(6, 0.05, gap_star=0.01), JAM_STEPS),
    "fig7b N_s=9": (normalised(9, 0.05, gap_star=0.01), JAM_STEPS),
    "fig9a top": (normalised(3, 0.04, gap_star=0.05, face="top"), STEPS),
    "fig9b both": (normalised(3, 0.04, gap_star=0.05, face="both"), STEPS),
    "fig10a t*=0.02": (normalised(3, 0.02, gap_star=0.05, face="both"), STEPS),
    "fig10a t*=0.06": (normalised(3, 0.06, gap_star=0.05, face="both"), STEPS),
    "fig10a t*=0.09": (normalised(3, 0.09, gap_star=0.05, face="both"), STEPS),
    "fig10b d*=0.03": (normalised(3, 0.04, gap_star=0.03, face="both"), STEPS),
    "fig10b d*=0.08": (normalised(3, 0.04, gap_star=0.08, face="both"), STEPS),
    "fig10c N_s=2": (normalised(2, 0.04, gap_star=0.03, face="both"), STEPS),
    "fig10c N_s=4": (normalised(4, 0.04, gap_star=0.03, face="both"), STEPS),
}


def largest_to_the_mirror(design, steps):
    """(largest strain, largest bond stress*, reached the mirror, status, II verdict without
    limits) along the start compression and the sweep across, limits off."""
    free = scaledskin.design_from_dict({**design.to_dict(),
                                        "limits": {"membrane_strain": math.inf,
                                                   "bond_stress_star": math.inf}})
    result = scaledskin.landscape(free, 0.1, steps=steps, settings=PROBE_SETTINGS)
    model, n = result.model, result.model.n_dof
    t0 = result.start.mid_deflection[-1] / design.membrane.length
    strain = stress = 0.0
    # the start compression is on the way too (a design whose compression locks, by the
    # crushed-chord guard with the limits off, never starts its probe)
    start = result.start
    for q in start.states:
        values = limit_values(start.model, q, evaluate(start.model, q, True))
        strain = max(strain, values["membrane_strain"])
        stress = max(stress, values["bond_stress_star"])
    for i, t in enumerate(result.delta_T_star):
        on_the_way = result.branch[i] == 1 and (t + t0) * np.sign(t0) >= -1e-9
        if not on_the_way:
            continue
        q = result.states[i][:n]
        values = limit_values(model, q, evaluate(model, q, True))
        strain = max(strain, values["membrane_strain"])
        stress = max(stress, values["bond_stress_star"])
    return strain, stress, result.reached_mirror, str(result.status), result.mode_ii_verdict


def main(figure: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    defaults = Limits()
    rows = []
    print("| design | largest strain to the mirror | largest bond stress* | probe without "
          "limits | verdict with the defaults | mode II without limits |")
    print("|---|---|---|---|---|---|")
    for name, (design, steps) in DESIGNS.items():
        strain, stress, reached, status, ii = largest_to_the_mirror(design, steps)
        jam = ("jammed (strain)" if strain > defaults.membrane_strain else
               "jammed (bond)" if stress > defaults.bond_stress_star else "free")
        probe = "reaches the mirror" if reached else f"stops ({status})"
        rows.append((name, strain, stress))
        print(f"| {name} | {strain:.3f} | {stress:.4f} | {probe} | {jam} | {ii} |")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5), sharey=True)
    y = np.arange(len(rows))
    a.barh(y, [r[1] for r in rows], color="C0")
    a.axvline(defaults.membrane_strain, color="C3", ls="--", label="default limit")
    a.set_xscale("symlog", linthresh=0.1)  # fig. 10c N_s = 2 stretches a gap by 24
    a.set_xlabel("largest membrane strain to the mirrored mode I")
    a.set_yticks(y, [r[0] for r in rows], fontsize=8)
    a.legend(fontsize=8)
    b.barh(y, [r[2] for r in rows], color="C1")
    b.axvline(defaults.bond_stress_star, color="C3", ls="--", label="default limit")
    b.set_xscale("symlog", linthresh=1e-3)
    b.set_xlabel(r"largest bond stress $F_{ct} / (L w E)$ to the mirrored mode I")
    b.legend(fontsize=8)
    for ax in (a, b):
        ax.grid(alpha=0.3, axis="x")
    a.invert_yaxis()  # shared: the first design on top
    fig.suptitle("paper designs, limits off: a design jams where its bar passes the limit",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(figure, dpi=130)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "limits.png")
