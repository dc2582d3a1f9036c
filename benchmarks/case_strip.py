"""B1 (bare-strip compression) and B2 (bare-strip landscape): scaledskin against OpenSeesPy.

Each case is checked before it is timed: both codes on mode I on the imperfection's side,
OpenSees against the clamped elastica (B1), and the two curves against each other. A case
whose check fails is reported BROKEN and not timed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from bench_bare_strip import compare, elastica, on_buckled_branch, run_scaledskin
from opensees_strip import OpenSeesSettings, StripProblem, run_opensees, run_opensees_probe
from timing import Row, fit_exponent, interleaved, ms, ratio, us, verdict

KAPPA_STAR = 1e-2  # the benchmark imperfection (benchmarks/README.md)
TOLERANCE = 1e-8
RTOL = 0.01  # allowed curve difference
POST_FROM = 1.0  # mm: B1 curves compared for delta_L >= this
RATIO_TARGET = 0.5  # scaledskin CPU time / OpenSees CPU time at 40 and 160 elements
EXPONENT_TARGET = 1.2  # cost per Newton iteration ~ elements^p
TARGET_ELEMENTS = (40, 160)

# B2: the landscape of studies/landscape.py at delta_L* = 0.1
LANDSCAPE_STAR = 0.1
LANDSCAPE_STEPS = 120
REACH = 1.4
#: OpenSees's compression before the probe: 40 steps of 0.125 mm. scaledskin's landscape
#: compresses in max(20, 200 delta_L*) = 20 steps (for a bare design that state is also
#: U0's); with 20 steps of 0.25 mm OpenSees's plain Newton stays near the straight path
#: (mid deflection -0.002 L) or fails at 160 elements, with 25-30 it may buckle to the
#: wrong side or into mode 3. 40 is the smallest round count that gives mode I on the
#: imperfection's side at 40 and 160 elements.
OPENSEES_COMPRESSION_STEPS = 40


@dataclass
class StripOutcome:
    rows: list[Row] = field(default_factory=list)
    broken: list[str] = field(default_factory=list)  # failed checks (exit status 1)
    data: list[dict] = field(default_factory=list)


def _settings() -> OpenSeesSettings:
    return OpenSeesSettings(tolerance=TOLERANCE, increment_tolerance=TOLERANCE)


# --------------------------------------------------------------------------------------
# B1
# --------------------------------------------------------------------------------------
def _check_b1(problem: StripProblem, ss, os_raw) -> tuple[list[str], str]:
    """Failed checks and a summary of the agreement, for a converged OpenSees run."""
    from bench_bare_strip import Curve

    os_curve = Curve(os_raw.end_shortening, os_raw.force, os_raw.mid_deflection, os_raw.status,
                     int(os_raw.iterations.sum()))
    fails = []
    if ss.status != "converged":
        fails.append(f"scaledskin did not converge: {ss.status}")
    for name, curve in (("OpenSees", os_curve), ("scaledskin", ss)):
        if not on_buckled_branch(curve, problem):
            fails.append(f"{name} is not on mode I on the imperfection's side (max F_L = "
                         f"{curve.force.max() / problem.euler_load:.2f} F_E, final mid "
                         f"{curve.mid_deflection[-1]:+.2f} mm)")
    sel = os_curve.end_shortening >= POST_FROM - 1e-12
    el = np.array([elastica(problem, d) for d in os_curve.end_shortening[sel]])
    el_df = float(np.max(np.abs(os_curve.force[sel] / el[:, 0] - 1.0)))
    el_dv = float(np.max(np.abs(np.abs(os_raw.mid_y0 + os_curve.mid_deflection[sel])
                                / el[:, 1] - 1.0)))
    if not (el_df < 0.02 and el_dv < 0.02):
        fails.append(f"OpenSees differs from the elastica: F {el_df:.2%}, mid {el_dv:.2%}")
    df, dv = compare(os_curve, ss, POST_FROM)
    if not (df < RTOL and dv < RTOL):
        fails.append(f"curves disagree: F_L {df:.2e}, mid deflection {dv:.2e} (allowed {RTOL})")
    du = math.nan
    if ss.energy is not None:
        os_energy = run_opensees(problem, _settings(), record_energy=True).energy
        u = np.interp(os_curve.end_shortening[sel], ss.end_shortening, ss.energy)
        du = float(np.max(np.abs(u / os_energy[sel] - 1.0)))
        if not du < RTOL:
            fails.append(f"strain energies disagree: {du:.2e}")
    summary = f"dF {df:.1e}, dv {dv:.1e}" + ("" if math.isnan(du) else f", dU {du:.1e}")
    return fails, summary + f"; OpenSees vs elastica {el_df:.2%}"


def b1(elements: list[int], steps: int = 100, end_shortening: float = 10.0,
       budget: float = 20.0, low: int = 5, high: int = 9) -> StripOutcome:
    out = StripOutcome()
    per_iter_ss, per_iter_os = {}, {}
    for n in elements:
        problem = StripProblem(kappa_star=KAPPA_STAR, elements=n,
                               end_shortening=end_shortening, steps=steps)
        what = f"bare strip compression, {n} el., {steps} steps to dL*={end_shortening / 50:g}"
        target = f"ratio <= {RATIO_TARGET}" if n in TARGET_ELEMENTS else "-"
        # untimed runs: the warm-up (numba compiles here) and the curves for the checks
        w_ss, ss = _cpu(lambda p=problem: run_scaledskin(p, TOLERANCE))
        w_os, os_raw = _cpu(lambda p=problem: run_opensees(p, _settings()))
        peer_ok = os_raw.status == "converged"
        if peer_ok:
            fails, summary = _check_b1(problem, ss, os_raw)
        else:
            fails = [] if ss.status == "converged" and on_buckled_branch(ss, problem) else [
                f"scaledskin: {ss.status}, not on mode I"]
            summary = f"OpenSees does not converge ({os_raw.status}); scaledskin on mode I"
        if fails:
            out.broken += [f"B1 {n} el.: {f}" for f in fails]
            out.rows.append(Row("B1", what, check="; ".join(fails), target=target,
                                verdict="BROKEN"))
            continue
        fns = {"scaledskin": lambda p=problem: run_scaledskin(p, TOLERANCE)}
        warmed = {"scaledskin": w_ss}
        if peer_ok:
            fns["OpenSees"] = lambda p=problem: run_opensees(p, _settings())
            warmed["OpenSees"] = w_os
        t = interleaved(fns, budget=budget, low=low, high=high, warmed=warmed)
        t_ss = t["scaledskin"].median
        it_ss = ss.iterations
        per_iter_ss[n] = t_ss / it_ss if it_ss else math.nan
        row = Row("B1", what, scaledskin=f"{ms(t_ss)} ({it_ss} it., {us(per_iter_ss[n])}/it.)",
                  check=summary, target=target)
        entry = {"case": "B1", "elements": n, "steps": steps, "scaledskin_s": t["scaledskin"]
                 .seconds, "scaledskin_iterations": it_ss}
        if peer_ok:
            t_os = t["OpenSees"].median
            it_os = int(os_raw.iterations.sum())
            per_iter_os[n] = t_os / it_os
            r = ratio(t_ss, t_os)
            row.peer = f"OpenSees {ms(t_os)} ({it_os} it., {us(per_iter_os[n])}/it.)"
            row.ratio = f"{r:.2f}"
            row.verdict = verdict(r <= RATIO_TARGET) if n in TARGET_ELEMENTS else "info"
            entry.update(opensees_s=t["OpenSees"].seconds, opensees_iterations=it_os, ratio=r)
        else:
            row.peer = "OpenSees does not converge"
            row.ratio = "-"
            row.verdict = "FAIL" if n in TARGET_ELEMENTS else "info"
        row.note = f"{len(t['scaledskin'].seconds)} interleaved repetitions"
        out.rows.append(row)
        out.data.append(entry)
    _exponent_rows(out, "B1", per_iter_ss, per_iter_os, "elements")
    return out


def _exponent_rows(out: StripOutcome, case: str, per_iter_ss: dict, per_iter_os: dict,
                   unit: str) -> None:
    if len(per_iter_ss) < 2:
        return
    ns = sorted(per_iter_ss)
    p_ss = fit_exponent(ns, [per_iter_ss[n] for n in ns])
    os_ns = sorted(per_iter_os)
    p_os = fit_exponent(os_ns, [per_iter_os[n] for n in os_ns]) if len(os_ns) > 1 else math.nan
    full = ns[0] <= 40 and ns[-1] >= 320
    out.rows.append(Row(
        case, f"cost per Newton iteration ~ {unit}^p, {ns[0]}-{ns[-1]}",
        scaledskin=f"p = {p_ss:.2f}",
        peer="-" if math.isnan(p_os) else f"OpenSees p = {p_os:.2f} ({os_ns[0]}-{os_ns[-1]})",
        ratio="-", target=f"p <= {EXPONENT_TARGET}",
        verdict=verdict(p_ss <= EXPONENT_TARGET) if full else "n/a",
        note="" if full else f"fit over {ns[0]}-{ns[-1]} only (the target is 40-320)"))
    out.data.append({"case": case, "exponent": p_ss, "opensees_exponent": p_os,
                     "per_iteration_s": per_iter_ss})


def _cpu(fn):
    import time

    t0 = time.process_time()
    value = fn()
    return time.process_time() - t0, value


# --------------------------------------------------------------------------------------
# B2
# --------------------------------------------------------------------------------------
def _bare_design(n: int):
    import scaledskin

    return scaledskin.design_from_dict({
        "membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5},
        "imperfection": {"curvature_star": KAPPA_STAR},
        "mesh": {"elements_per_segment": n, "max_element_length": 1e9},
    })


def _ss_settings():
    import dataclasses

    from scaledskin.studies.landscape import PROBE_SETTINGS

    # the landscape's own PROBE_SETTINGS (max_cuts 5, max_iterations 20), at TOLERANCE
    return dataclasses.replace(PROBE_SETTINGS, residual_tolerance=TOLERANCE)


def _run_ss_landscape(design, steps):
    import scaledskin
    from scaledskin.studies import landscape

    # U0 is cached per membrane within a process; every timed run computes its own, as a
    # user's first landscape does
    landscape._bare_mode_energy.cache_clear()
    return scaledskin.landscape(design, end_shortening_star=LANDSCAPE_STAR, steps=steps,
                                settings=_ss_settings())


def _probe_steps(steps: int) -> tuple[int, int]:
    across = int(steps * (1 + REACH) / (2 * REACH))
    outward = max(4, int(steps * (REACH - 1) / (2 * REACH)))
    return across, outward


def _run_os_probe(problem: StripProblem, steps: int, record_energy: bool = False):
    across, outward = _probe_steps(steps)
    return run_opensees_probe(problem, across, outward, REACH, _settings(), record_energy)


def _check_b2(ss, os_probe, problem: StripProblem) -> tuple[list[str], str, dict]:
    """Compare F_T*(delta_T*) and U* where both codes are on the same (symmetric) branch:
    from the start mode I outward, and across up to scaledskin's first bifurcation (where
    scaledskin's follower leaves for the asymmetric S branch and OpenSees's plain Newton
    stays on the symmetric one)."""
    length, ei = problem.length, problem.modulus * problem.inertia
    fails = []
    if ss.status != "converged":
        fails.append(f"scaledskin landscape: {ss.status}")
    if os_probe.status != "converged":
        fails.append(f"OpenSees probe: {os_probe.status}")
    t0 = os_probe.start / length
    if not (t0 * KAPPA_STAR > 0 and abs(t0) > 0.1):
        fails.append(f"OpenSees did not start from mode I (delta_T0* = {t0:+.3f})")
    t_ss = np.asarray(ss.delta_T_star)
    start_ss = t_ss[np.argmin(np.abs(np.asarray(ss.F_T_star)[:]))] if len(t_ss) else math.nan
    sign = math.copysign(1.0, t0)
    bif = [b for b in ss.bifurcations if b * sign < t0 * sign]  # on the way across
    edge = max(bif, key=lambda b: b * sign) if bif else -sign * math.inf
    # the state recorded at the bifurcation has already left the symmetric branch
    step = 2.0 * abs(t0) * (1 + REACH) / max(1, len(t_ss))
    sel = (t_ss - edge) * sign > 0.1 * step
    t_os = os_probe.delta_T / length
    f_os = os_probe.F_T * length**2 / ei
    u_os = os_probe.energy / os_probe.energy_start
    sel &= (t_ss >= t_os.min() - 1e-12) & (t_ss <= t_os.max() + 1e-12)
    n_cmp = int(sel.sum())
    if n_cmp < 5:
        fails.append(f"only {n_cmp} probe states on the shared branch")
        return fails, "", {}
    f_ss, u_ss = np.asarray(ss.F_T_star)[sel], np.asarray(ss.U_star)[sel]
    f_i = np.interp(t_ss[sel], t_os, f_os)
    u_i = np.interp(t_ss[sel], t_os, u_os)
    df = float(np.max(np.abs(f_ss - f_i)) / np.max(np.abs(f_i)))
    du = float(np.max(np.abs(u_ss - u_i) / np.abs(u_i)))
    if not (df < RTOL and du < RTOL):
        fails.append(f"landscapes disagree on the shared branch: F_T* {df:.2e}, U* {du:.2e}")
    lo, hi = sorted((float(t_ss[sel].min()), float(t_ss[sel].max())))
    summary = (f"dF_T* {df:.1e}, dU* {du:.1e} on {n_cmp} states, delta_T* in "
               f"[{lo:.3f}, {hi:.3f}] (before the bifurcation at {edge:+.3f})")
    # what happens past it, for the report (not checked)
    mid_os = float(np.interp(0.0, t_os, u_os))
    two = [m for m in ss.modes if abs(m.delta_T_star) < 0.05]
    info = {"bifurcation": edge, "compared_states": n_cmp, "dF": df, "dU": du,
            "start_ss": float(start_ss), "start_os": t0,
            "U_star_at_0_opensees_symmetric": mid_os,
            "U_star_mode_II_scaledskin": float(two[0].U_star) if two else math.nan}
    return fails, summary, info


def b2(elements: list[int], steps: int = LANDSCAPE_STEPS, budget: float = 20.0,
       low: int = 5, high: int = 9) -> StripOutcome:
    out = StripOutcome()
    per_iter_os: dict = {}
    times_ss: dict = {}
    across, outward = _probe_steps(steps)
    for n in elements:
        problem = StripProblem(kappa_star=KAPPA_STAR, elements=n,
                               end_shortening=LANDSCAPE_STAR * 50.0,
                               steps=OPENSEES_COMPRESSION_STEPS)
        design = _bare_design(n)
        what = (f"bare landscape at dL*={LANDSCAPE_STAR:g}, {n} el., {across}+{outward} "
                "probe steps")
        target = f"ratio <= {RATIO_TARGET}" if n in TARGET_ELEMENTS else "-"
        w_ss, ss = _cpu(lambda d=design: _run_ss_landscape(d, steps))
        w_os, os_probe = _cpu(lambda p=problem: _run_os_probe(p, steps))
        peer_ok = os_probe.status == "converged"
        if peer_ok:
            fails, summary, info = _check_b2(ss, _run_os_probe(problem, steps, True), problem)
        else:
            fails = [] if ss.status == "converged" else [f"scaledskin: {ss.status}"]
            summary, info = f"OpenSees does not converge ({os_probe.status})", {}
        if fails:
            out.broken += [f"B2 {n} el.: {f}" for f in fails]
            out.rows.append(Row("B2", what, check="; ".join(fails), target=target,
                                verdict="BROKEN"))
            continue
        fns = {"scaledskin": lambda d=design: _run_ss_landscape(d, steps)}
        warmed = {"scaledskin": w_ss}
        if peer_ok:
            fns["OpenSees"] = lambda p=problem: _run_os_probe(p, steps)
            warmed["OpenSees"] = w_os
        t = interleaved(fns, budget=budget, low=low, high=high, warmed=warmed)
        t_ss = t["scaledskin"].median
        times_ss[n] = t_ss
        row = Row("B2", what, scaledskin=f"{ms(t_ss)} ({len(ss.delta_T_star)} probe states)",
                  check=summary, target=target)
        entry = {"case": "B2", "elements": n, "scaledskin_s": t["scaledskin"].seconds, **info}
        if peer_ok:
            t_os = t["OpenSees"].median
            it_os = int(os_probe.iterations.sum())
            per_iter_os[n] = t_os / it_os
            r = ratio(t_ss, t_os)
            row.peer = f"OpenSees {ms(t_os)} ({os_probe.steps} steps, {it_os} it.)"
            row.ratio = f"{r:.2f}"
            row.verdict = verdict(r <= RATIO_TARGET) if n in TARGET_ELEMENTS else "info"
            entry.update(opensees_s=t["OpenSees"].seconds, opensees_iterations=it_os, ratio=r)
        else:
            row.peer, row.ratio = "OpenSees does not converge", "-"
            row.verdict = "FAIL" if n in TARGET_ELEMENTS else "info"
        row.note = (f"{len(t['scaledskin'].seconds)} interleaved repetitions; scaledskin "
                    f"compresses in 20 steps (its mode I is U0), OpenSees in "
                    f"{OPENSEES_COMPRESSION_STEPS} and walks back over the {outward} outward "
                    "steps")
        if info:
            row.note += (f"; past the bifurcation scaledskin takes the S branch (U*(II) = "
                         f"{info['U_star_mode_II_scaledskin']:.2f}), OpenSees stays symmetric "
                         f"(U* at 0 = {info['U_star_at_0_opensees_symmetric']:.2f}): not "
                         "compared there")
        out.rows.append(row)
        out.data.append(entry)
    if len(times_ss) > 1:
        ns = sorted(times_ss)
        p = fit_exponent(ns, [times_ss[n] for n in ns])
        out.rows.append(Row("B2", f"landscape CPU time ~ elements^p, {ns[0]}-{ns[-1]}",
                            scaledskin=f"p = {p:.2f}", peer="-", ratio="-", target="-",
                            verdict="info", note="whole-run time (the landscape result has "
                            "no iteration count)"))
    return out
