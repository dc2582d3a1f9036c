"""The README's periodic-cell figure (``docs/figures/periodic_locks.png``): the endless
imbricated chain of ``examples/imbricated_chain.toml`` bent by its periodic cell, against
the closed forms of ``docs/imbricated.md``: at 15 degrees with mu = 0 to 0.3 (the friction
lock, eq. 7), and at 30 degrees below and above the critical coefficient (the immediate
lock at engagement, eq. 8).

    .venv/bin/python docs/tools/periodic_figure.py      # about a minute on one core
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

import scaledskin
from scaledskin.validation.imbricated import ImbricatedChain


def _chain(base, inclination: float, mu: float):
    data = base.to_dict()
    data["scales"][0].update(inclination=inclination, friction=mu)
    return scaledskin.design_from_dict(data)


def main() -> Path:
    root = Path(__file__).resolve().parents[2]
    base = scaledskin.load_design(root / "examples" / "imbricated_chain.toml")
    membrane, group = base.membrane, base.scales[0]
    law = ImbricatedChain(2.0, group.plate_length, group.thickness, membrane.thickness,
                          membrane.bending_stiffness, base.bond.hinge_stiffness)
    ei = membrane.bending_stiffness
    fig = Figure(figsize=(10, 4), layout="constrained")
    left, right = fig.subplots(1, 2)
    for ax, degrees, coefficients, start in ((left, 15.0, (0.0, 0.1, 0.2, 0.3), 0.11),
                                             (right, 30.0, (0.0, 1.3, 2.0), 0.075)):
        theta0 = math.radians(degrees)
        k_e, mu_c = law.engagement(theta0), law.critical_friction(theta0)
        for i, mu in enumerate(coefficients):
            run = scaledskin.bend(_chain(base, degrees, mu), to=1.04 * law.lock(), steps=200,
                                  periodic=True)
            color = f"C{i}"
            ax.plot(run.curvature[1:], run.moment[1:] / (ei * run.curvature[1:]), "-",
                    color=color, lw=1.6, label=rf"model, $\mu$ = {mu:g} ({run.status})")
            if mu < mu_c:
                k_f = law.friction_lock(theta0, mu)
                kappa = np.linspace(k_e * 1.0001, k_f * 0.9995, 200)
                ax.plot(kappa, [law.moment(theta0, k, mu) / (ei * k) for k in kappa], ":",
                        color="k", lw=1.0)
                ax.axvline(k_f, color=color, ls="--", lw=0.8)
            else:
                ax.axvline(k_e, color=color, ls="--", lw=0.8)
        ax.plot([], [], ":", color="k", lw=1.0, label="energy law (eqs. 4, 9)")
        ax.plot([], [], "--", color="0.5", lw=0.8,
                label="friction lock (eq. 7); above $\\mu_c$: engagement")
        ax.set_ylim(0.95, 3.0)
        ax.set_xlim(start, 1.02 * law.lock())
        ax.set_xlabel(r"curvature $\kappa$ (1/mm)")
        ax.set_ylabel(r"$M / (E I \kappa)$")
        ax.set_title(rf"{degrees:g} degrees, $\mu_c$ = {mu_c:.3g}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=7)
    fig.suptitle("the endless imbricated chain (periodic cell): friction brings the lock "
                 "forward, and above $\\mu_c$ locks it as the plates touch", fontsize=10)
    out = root / "docs" / "figures" / "periodic_locks.png"
    fig.savefig(out, dpi=110)
    return out


if __name__ == "__main__":
    print(main())
