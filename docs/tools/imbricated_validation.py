"""Imbricated thin scales on hinges under pure bending against the closed-form kinematics
of the scale-covered-beam literature (issue 20; the derivation is ``docs/imbricated.md``).

    .venv/bin/python docs/tools/imbricated_validation.py [--quick] [--plate L] [--count N]
        [--friction 15:0.1,15:0.2,45:1.0]

A long strip (41 scales at a pitch of 2 mm, plates 16 mm long and 0.1 mm thick, feet of
0.5 mm, hinges of 0.5 N mm / rad, a membrane 1 mm thick of modulus 450 MPa, so that the
hinges are soft against the membrane, ``K p / (E I) = 0.027``) is bent at three
inclinations. For each: the engagement of the mid-span pair against the closed form; the
locking curvature (where the tangent stiffness first exceeds ten times the free skin's)
against the same criterion on the energy law, with the kinematic lock beside it; the turn
of the first scale (the end of the chain where it is periodic) and of the mid-span scale
against the periodic kinematics; and the moment against the energy law. Prints a Markdown
table; about 10 minutes on one core (``--quick``: engagement only, 1). ``--plate 6 --count
17`` runs the shorter plates of the second table of ``docs/imbricated.md`` (2 minutes).

``--friction`` runs, for each ``inclination:mu``, the chain with friction against the
friction lock, the critical coefficient and the moment with friction's work (eqs. 5-9 of
``docs/imbricated.md``), a few minutes a case.

The last column measures the non-periodic engagement: the turn deficit of scale ``i``
against the periodic law, ``1 - turn_i / turn``, falls geometrically from the free end
(the last scale) toward the first; its ratio from one scale to the next is fitted over the
scales whose deficit lies between 2 % and 100 % at a quarter of the way to the lock.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np
from scipy.optimize import brentq

import scaledskin
from scaledskin.studies.bend import bend


def _option(name: str, default: float) -> float:
    return float(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


COUNT, PLATE = int(_option("--count", 41)), _option("--plate", 16.0)
PITCH, FOOT, T, TM, E, K, W = 2.0, 0.5, 0.1, 1.0, 450.0, 0.5, 10.0
LENGTH = COUNT * PITCH + 4.0
EI = E * W * TM**3 / 12.0


def design(inclination: float) -> scaledskin.Design:
    first = (LENGTH - (COUNT - 1) * PITCH - FOOT) / 2.0
    return scaledskin.design_from_dict({
        "name": f"imbricated {inclination:g} deg",
        "membrane": {"length": LENGTH, "thickness": TM, "width": W, "modulus": E},
        "scales": [{"face": "top", "positions": [first + PITCH * i for i in range(COUNT)],
                    "length": FOOT, "thickness": T, "contact_modulus": 3000.0,
                    "shape": "imbricated", "inclination": inclination,
                    "plate_length": PLATE}],
        "bond": {"kind": "hinge", "hinge_stiffness": K},
        "mesh": {"elements_per_segment": 2},
        "limits": {"membrane_strain": math.inf, "bond_stress_star": math.inf}})


def gap(theta: float, kappa: float) -> float:
    """How far the tip of one plate stands off the next (docs/imbricated.md, eq. 1)."""
    psi, radius = kappa * PITCH, 1.0 / kappa - TM / 2.0
    return (radius * (math.sin(psi) * math.sin(theta) + (1.0 - math.cos(psi)) * math.cos(theta))
            - PLATE * math.sin(psi) - T)


def engagement(theta0: float) -> float:
    return brentq(lambda k: gap(theta0, k), 1e-5, 1.0 / (PLATE + TM))


def lock() -> float:
    """The kinematic lock (eq. 3): the largest gap over theta vanishes."""
    def largest(kappa):
        psi, radius = kappa * PITCH, 1.0 / kappa - TM / 2.0
        return 2.0 * math.sin(psi / 2.0) * (radius - PLATE * math.cos(psi / 2.0)) - T
    return brentq(largest, 1e-4, 1.0 / (PLATE * 0.5 + TM))


def inclination_at(theta0: float, kappa: float) -> float:
    """theta(kappa) after engagement (eq. 2)."""
    return brentq(lambda x: gap(x, kappa), theta0, math.pi / 2 - kappa * PITCH / 2)


def moment_law(theta0: float, kappa: float, h: float = 1e-7) -> float:
    """The energy law M = E I kappa + (K / p) (theta - theta0) dtheta/dkappa (eq. 4)."""
    theta = inclination_at(theta0, kappa)
    slope = (inclination_at(theta0, kappa + h) - theta) / h
    return EI * kappa + K / PITCH * (theta - theta0) * slope


def stiffened(theta0: float, ratio: float = 10.0, h: float = 1e-8) -> float:
    """Where the energy law's tangent stiffness reaches ``ratio`` times the free skin's
    ``E I``: the closed form of the model's locking curvature, which uses that criterion
    (:attr:`scaledskin.BendingResult.locking_curvature`)."""
    def excess(kappa):
        slope = (moment_law(theta0, kappa + h) - moment_law(theta0, kappa - h)) / (2 * h)
        return slope - ratio * EI
    k_e, k_l = engagement(theta0), lock()
    return brentq(excess, k_e + 0.01 * (k_l - k_e), k_l * (1 - 1e-4))


def _at(result, kappa):
    return int(np.argmin(np.abs(result.curvature - kappa)))


def _pct(model, closed):
    return f"{closed:.4g} / {model:.4g} ({model / closed - 1:+.1%})"


def _decay(result, theta0: float, kappa: float) -> float:
    """The geometric ratio of the turn deficit from one scale to the next toward the first,
    fitted (least squares on the log) where the deficit lies between 2 % and 100 %."""
    i = _at(result, kappa)
    deficit = 1.0 - result.relative_rotation[i] / (inclination_at(theta0, result.curvature[i])
                                                   - theta0)
    index = np.arange(len(deficit))
    use = (deficit > 0.02) & (deficit < 1.0)
    return float(np.exp(-np.polyfit(index[use], np.log(deficit[use]), 1)[0]))


def main(quick: bool) -> None:
    print("| inclination | engagement, mid-span | lock: 10 x EI stiffness, energy law / "
          "model (kinematic lock) | turn of the first scale at 1/2, 3/4 of the way to the "
          "lock | turn of the mid-span scale at 1/2, 3/4 | M at 1/4, 3/4: energy law / model "
          "| deficit ratio per scale from the free end | states, s |")
    print("|---|---|---|---|---|---|---|---|")
    k_lock = lock()
    mid = COUNT // 2
    for degrees in (10.0, 15.0, 20.0):
        theta0 = math.radians(degrees)
        k_e = engagement(theta0)
        started = time.perf_counter()
        to = 1.05 * k_e if quick else min(1.04 * k_lock, 2 * math.pi / LENGTH)
        result = bend(design(degrees), to=to, steps=60 if quick else 200)
        seconds = time.perf_counter() - started
        onset = next(o["kappa"] for o in result.onsets if o["bodies"] == (mid - 1, mid))
        row = [f"{degrees:g} deg", _pct(onset, k_e)]
        if quick:
            row += ["-"] * 4
        else:
            found = result.locking_curvature
            row.append((_pct(found, stiffened(theta0)) if found else "none")
                       + f" ({k_lock:.4g})")
            for scale in (0, mid):
                cells = []
                for frac in (0.5, 0.75):
                    i = _at(result, k_e + frac * (k_lock - k_e))
                    turn_cf = inclination_at(theta0, result.curvature[i]) - theta0
                    cells.append(_pct(result.relative_rotation[i, scale], turn_cf))
                row.append("; ".join(cells))
            cells = []
            for frac in (0.25, 0.75):
                i = _at(result, k_e + frac * (k_lock - k_e))
                cells.append(_pct(result.moment[i], moment_law(theta0, result.curvature[i])))
            row.append("; ".join(cells))
            row.append(f"{_decay(result, theta0, k_e + 0.25 * (k_lock - k_e)):.3f}")
        row.append(f"{len(result.curvature)}, {seconds:.0f}")
        print("| " + " | ".join(row) + " |", flush=True)




# --------------------------------------------------------------------------- friction
# (docs/imbricated.md, "Friction": the tip sliding on the next plate against mu N)


def _arms(theta: float, kappa: float) -> tuple[float, float]:
    """``(dg/dtheta, ds/dtheta)``: how a common lift of the scales opens the gap and slides
    the contact point along the next plate (eqs. 5, 6)."""
    psi, radius = kappa * PITCH, 1.0 / kappa - TM / 2.0
    return (radius * (math.sin(psi) * math.cos(theta) - (1 - math.cos(psi)) * math.sin(theta)),
            radius * (math.sin(psi) * math.sin(theta) + (1 - math.cos(psi)) * math.cos(theta)))


def critical_friction(theta0: float) -> float:
    """``mu_c``: above it the skin locks at engagement (eq. 8)."""
    g_theta, s_theta = _arms(theta0, engagement(theta0))
    return g_theta / s_theta


def friction_lock(theta0: float, mu: float) -> float:
    """Where the tip's normal force runs away, ``dg/dtheta = mu ds/dtheta`` (eq. 7); the
    engagement above ``mu_c``."""
    k_e = engagement(theta0)
    if mu >= critical_friction(theta0):
        return k_e

    def margin(kappa):
        g_theta, s_theta = _arms(inclination_at(theta0, kappa), kappa)
        return g_theta - mu * s_theta
    return brentq(margin, k_e * (1 + 1e-9), lock() * (1 - 1e-9))


def moment_law_friction(theta0: float, mu: float, kappa: float, h: float = 1e-7) -> float:
    """The moment of the energy law with the work of friction (eq. 9): ``M = E I kappa +
    (K / p) (theta - theta0) theta' + (mu / p) N s'``, ``N = K (theta - theta0) /
    (dg/dtheta - mu ds/dtheta)``, ``s = l cos(psi) - dg/dtheta`` the contact point on the
    next plate."""
    def slide(k):
        return PLATE * math.cos(k * PITCH) - _arms(inclination_at(theta0, k), k)[0]
    theta = inclination_at(theta0, kappa)
    slope = (inclination_at(theta0, kappa + h) - theta) / h
    g_theta, s_theta = _arms(theta, kappa)
    normal = K * (theta - theta0) / (g_theta - mu * s_theta)
    return (EI * kappa + K / PITCH * (theta - theta0) * slope
            + mu / PITCH * normal * (slide(kappa + h) - slide(kappa)) / h)


def stiffened_friction(theta0: float, mu: float, ratio: float = 10.0,
                       h: float = 1e-8) -> float:
    """Where the frictional law's tangent stiffness reaches ``ratio`` times ``E I``."""
    def excess(kappa):
        slope = (moment_law_friction(theta0, mu, kappa + h)
                 - moment_law_friction(theta0, mu, kappa - h)) / (2 * h)
        return slope - ratio * EI
    k_e, k_f = engagement(theta0), friction_lock(theta0, mu)
    return brentq(excess, k_e + 0.01 * (k_f - k_e), k_f * (1 - 1e-5))


def frictional(inclination: float, mu: float) -> scaledskin.Design:
    data = design(inclination).to_dict()
    data["scales"][0]["friction"] = mu
    data["name"] = f"imbricated {inclination:g} deg, mu = {mu:g}"
    return scaledskin.design_from_dict(data)


def main_friction(cases: list[tuple[float, float]]) -> None:
    print("| inclination, mu | mu_c | engagement | friction lock (eq. 7) | lock: 10 x EI "
          "stiffness, law / model | M halfway to the lock: law / model | the run; states, "
          "s |")
    print("|---|---|---|---|---|---|---|")
    for degrees, mu in cases:
        theta0 = math.radians(degrees)
        k_e, k_f, mu_c = engagement(theta0), friction_lock(theta0, mu), critical_friction(theta0)
        started = time.perf_counter()
        result = bend(frictional(degrees, mu), to=min(1.04 * lock(), 2 * math.pi / LENGTH),
                      steps=200)
        seconds = time.perf_counter() - started
        found = result.locking_curvature
        if mu >= mu_c:
            lock_cell = (f"immediate / {found:.4g} ({found / k_e - 1:+.1%} of engagement)"
                         if found else "immediate / none")
            moment_cell = "-"
        else:
            lock_cell = _pct(found, stiffened_friction(theta0, mu)) if found else "none"
            i = _at(result, k_e + 0.5 * (k_f - k_e))
            moment_cell = _pct(result.moment[i],
                               moment_law_friction(theta0, mu, result.curvature[i]))
        reached = (f"{result.status}, kappa to {result.curvature[-1]:.4g}"
                   if len(result.curvature) else str(result.status))
        print(f"| {degrees:g} deg, {mu:g} | {mu_c:.3f} | {k_e:.4g} | {k_f:.4g} | {lock_cell} "
              f"| {moment_cell} | {reached}; {len(result.curvature)}, {seconds:.0f} |",
              flush=True)


if __name__ == "__main__":
    if "--friction" in sys.argv:  # e.g. --friction 15:0.1,15:0.2,45:1.0
        spec = sys.argv[sys.argv.index("--friction") + 1]
        main_friction([tuple(float(x) for x in case.split(":")) for case in spec.split(",")])
    else:
        main("--quick" in sys.argv)
