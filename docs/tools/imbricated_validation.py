"""Imbricated thin scales on hinges under pure bending against the closed-form kinematics
of the scale-covered-beam literature (issue 20; the derivation is ``docs/imbricated.md``).

    .venv/bin/python docs/tools/imbricated_validation.py [--quick] [--plate L] [--count N]
        [--friction 15:0.1,15:0.2,45:1.0] [--periodic]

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

``--periodic`` bends the periodic cell of the same chain instead (``bend(...,
periodic=True)``: one pitch, the next scale its image), the endless chain the closed forms
are written for, and prints its table against them (with ``--friction``, the friction
table for the cell); seconds a case.

The last column measures the non-periodic engagement: the turn deficit of scale ``i``
against the periodic law, ``1 - turn_i / turn``, falls geometrically from the free end
(the last scale) toward the first; its ratio from one scale to the next is fitted over the
scales whose deficit lies between 2 % and 100 % at a quarter of the way to the lock.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np
import scaledskin
from scaledskin.studies.bend import bend
from scaledskin.validation.imbricated import ImbricatedChain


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


REF = ImbricatedChain(PITCH, PLATE, T, TM, EI, K)
gap, engagement, lock, inclination_at = REF.gap, REF.engagement, REF.lock, REF.inclination


def moment_law(theta0: float, kappa: float) -> float:
    """The energy law of the moment (eq. 4)."""
    return REF.moment(theta0, kappa)


def stiffened(theta0: float) -> float:
    """Where the energy law's tangent stiffness reaches ten times the free skin's ``E I``:
    the closed form of the model's locking curvature, which uses that criterion
    (:attr:`scaledskin.BendingResult.locking_curvature`)."""
    return REF.stiffened(theta0)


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


critical_friction, friction_lock = REF.critical_friction, REF.friction_lock


def moment_law_friction(theta0: float, mu: float, kappa: float) -> float:
    """The moment of the energy law with the work of friction (eq. 9)."""
    return REF.moment(theta0, kappa, mu)


def stiffened_friction(theta0: float, mu: float) -> float:
    """Where the frictional law's tangent stiffness reaches ten times ``E I``."""
    return REF.stiffened(theta0, mu)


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


# --------------------------------------------------------------------------- periodic
# (the periodic cell: one pitch of the endless chain, bend(..., periodic=True))


def normal_law(theta0: float, mu: float, kappa: float) -> float:
    """The tip's normal force of the endless chain, ``N = K (theta - theta0) / (dg/dtheta
    - mu ds/dtheta)`` (docs/imbricated.md, eq. 7's line)."""
    theta = inclination_at(theta0, kappa)
    g_theta, s_theta = REF.arms(theta, kappa)
    return K * (theta - theta0) / (g_theta - mu * s_theta)


def _tip_gap(result, q) -> float:
    """The tip of the cell's plate (its underside's end, vertex 2) from the next cell's
    plate's top face (vertices 3 to 4), along that face's outward normal, length."""
    contact = result.model.contact
    packed, qa = contact.packed, contact.image.augment(q)

    def vertex(body, k):
        x, y, th = qa[packed.body_dofs[body]]
        v = packed.poly_ref[packed.body_first_poly[body], k]
        c, s = math.cos(th), math.sin(th)
        return np.array([x + c * v[0] - s * v[1], y + s * v[0] + c * v[1]])
    a, b = vertex(1, 3), vertex(1, 4)
    edge = (b - a) / np.linalg.norm(b - a)
    outward = np.array([edge[1], -edge[0]])  # the polygon is counter-clockwise
    return float(np.dot(vertex(0, 2) - a, outward))


def _engagement(result) -> float:
    """Where the tip meets the next plate: the tip's gap over the last two states without
    contact, extrapolated to zero (once the tip touches, it rides on the plate and the gap
    stays near zero, so the states after the onset do not bracket a root)."""
    onset = int(np.flatnonzero(result.n_scale_contacts > 0)[0])
    g0, g1 = (_tip_gap(result, result.states[i]) for i in (onset - 2, onset - 1))
    k0, k1 = result.curvature[onset - 2], result.curvature[onset - 1]
    return float(k1 + (k1 - k0) * g1 / (g0 - g1))


def _normals(result) -> np.ndarray:
    return np.array([sum(c.record.force for c in contacts) for contacts in result.contacts])


def main_periodic(cases: list[tuple[float, float]]) -> None:
    print("| inclination, mu | engagement: law / model | lock at 10 x EI: law / model | "
          "lock at 100 x EI: law / model | eq. 3 or 7 lock / model at 100 x EI (mu_c) | turn "
          "at 1/4, 3/4 of the way | M at 1/4, 3/4: law / model (friction's share) | N at 1/2, "
          "9/10 | the run; states, s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for degrees, mu in cases:
        theta0 = math.radians(degrees)
        k_e, k_f, mu_c = engagement(theta0), friction_lock(theta0, mu), critical_friction(theta0)
        started = time.perf_counter()
        result = bend(frictional(degrees, mu) if mu else design(degrees), to=1.04 * lock(),
                      steps=200, periodic=True)
        seconds = time.perf_counter() - started
        found = result.locking_curvature
        stiff = dataclasses.replace(result, lock_stiffening=100.0).locking_curvature
        row = [f"{degrees:g} deg, {mu:g}", _pct(_engagement(result), k_e)]
        immediate = mu >= mu_c
        if immediate:
            row.append(f"{k_e:.4g} (engagement) / {found:.5g} ({found / k_e - 1:+.2%})"
                       if found else "immediate / none")
            row.append(f"{k_e:.4g} (engagement) / {stiff:.5g} ({stiff / k_e - 1:+.2%})"
                       if stiff else "immediate / none")
            row.append(f"immediate ({mu_c:.3g})")
            row += ["-"] * 3
        else:
            row.append(_pct(found, REF.stiffened(theta0, mu)) if found else "none")
            row.append(_pct(stiff, REF.stiffened(theta0, mu, ratio=100.0)) if stiff else "none")
            row.append(f"{_pct(stiff, k_f)} ({mu_c:.3g})" if stiff else f"{k_f:.4g}")
            turns, moments, normals = [], [], []
            normal = _normals(result)
            for frac in (0.25, 0.75):
                i = _at(result, k_e + frac * (k_f - k_e))
                kappa = result.curvature[i]
                turns.append(_pct(result.relative_rotation[i, 0],
                                  inclination_at(theta0, kappa) - theta0))
                law = REF.moment(theta0, kappa, mu)
                share = (law - REF.moment(theta0, kappa)) / law
                moments.append(_pct(result.moment[i], law)
                               + (f" ({share:.1%})" if mu else ""))
            for frac in (0.5, 0.9):
                i = _at(result, k_e + frac * (k_f - k_e))
                normals.append(_pct(normal[i], normal_law(theta0, mu, result.curvature[i])))
            row += ["; ".join(turns), "; ".join(moments), "; ".join(normals)]
        row.append(f"{result.status}, kappa to {result.curvature[-1]:.4g}; "
                   f"{len(result.curvature)}, {seconds:.1f}")
        print("| " + " | ".join(row) + " |", flush=True)


if __name__ == "__main__":
    cases = None
    if "--friction" in sys.argv:  # e.g. --friction 15:0.1,15:0.2,45:1.0
        spec = sys.argv[sys.argv.index("--friction") + 1]
        cases = [tuple(float(x) for x in case.split(":")) for case in spec.split(",")]
    if "--periodic" in sys.argv:
        main_periodic(cases or [(10.0, 0.0), (15.0, 0.0), (20.0, 0.0)])
    elif cases:
        main_friction(cases)
    else:
        main("--quick" in sys.argv)
