"""Bare-strip compression: scaledskin against OpenSeesPy, same problem, one run.

    .venv-bench/bin/python benchmarks/bench_bare_strip.py [--elements 40 --steps 100 --repeat 3]

Both codes solve the same discrete problem: the clamped strip (E = 4.5 MPa, L = 50 mm,
t = 1.4 mm, w = 10 mm) meshed with the same 2-node co-rotational Euler-Bernoulli beams on
the same reference arc (imperfection ``kappa_star``), compressed by ``delta_L`` up to 10 mm
in the same equal steps, with Newton-Raphson to the same residual tolerance. The script

1. checks that OpenSees followed the buckled (mode I) branch and that its curve matches
   the clamped elastica (so the reference is itself right);
2. checks that the scaledskin curve F_L(delta_L) and the mid-point deflection agree with
   OpenSees's over the post-buckling part (``delta_L >= --post-from``);
3. times both (best of ``--repeat``; model construction included, imports excluded) and
   prints the ratio scaledskin / OpenSees.

Exit status: 0 when everything agrees, 1 when a check fails, 2 when openseespy cannot be
imported, 3 when scaledskin cannot run. The suite (``benchmarks/run.py``, ``make bench``)
runs this case as B1 with interleaved CPU timing; this script is the single-case tool.

Default imperfection: ``kappa_star = 1e-2``, not the paper's 1e-4. With 1e-4 and 100 equal
steps OpenSees's plain Newton does not find the buckled branch (it lands on a higher
symmetric mode, F_L ~ 10 F_E); see ``benchmarks/README.md`` and ``--paper-note``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from opensees_strip import (  # noqa: E402
    OpenSeesSettings,
    StripProblem,
    StripResult,
    half_waves,
    opensees_available,
    run_opensees,
)


@dataclass
class Curve:
    end_shortening: np.ndarray
    force: np.ndarray  # F_L, compression positive, N
    mid_deflection: np.ndarray  # transverse displacement of the mid-point from the reference, mm
    status: str
    iterations: int | None = None  # total Newton iterations, when the code reports them
    energy: np.ndarray | None = None  # strain energy U, N mm, when available


# --------------------------------------------------------------------------------------
# scaledskin adaptor: the only place that knows scaledskin's API.
# --------------------------------------------------------------------------------------
def scaledskin_available() -> tuple[bool, str]:
    try:
        import scaledskin
    except Exception as exc:
        return False, f"import scaledskin failed: {type(exc).__name__}: {exc}"
    needed = ("design_from_dict", "compress", "SolverSettings")
    missing = [n for n in needed if not hasattr(scaledskin, n)]
    if missing:
        return False, f"scaledskin has no {', '.join(missing)} (not written yet?)"
    return True, getattr(scaledskin, "__version__", "?")


def run_scaledskin(
    problem: StripProblem, tolerance: float, stability_check: bool | None = None
) -> Curve:
    """Build the bare-strip design and compress it; returns the curve in benchmark units.

    ``stability_check=False`` turns off scaledskin's per-step stability test and branch
    switching (plain Newton, like OpenSees's); ``None`` keeps the package default.
    """
    import scaledskin

    extra = {} if stability_check is None else {"stability_check": stability_check}
    design = scaledskin.design_from_dict(
        {
            "membrane": {
                "length": problem.length,
                "thickness": problem.thickness,
                "width": problem.width,
                "modulus": problem.modulus,
            },
            "imperfection": {"curvature_star": problem.kappa_star},
            # exactly `elements` beams on the single free segment of the bare strip
            "mesh": {"elements_per_segment": problem.elements, "max_element_length": 1e9},
        }
    )
    result = scaledskin.compress(
        design,
        to=problem.end_shortening,
        steps=problem.steps,
        settings=scaledskin.SolverSettings(residual_tolerance=tolerance, **extra),
    )
    mid = np.asarray(result.mid_deflection, dtype=float)
    # Displacement from the reference state, whether the package reports the mid-point's
    # displacement (mid[0] = 0) or its position (mid[0] = reference sagitta).
    mid = mid - mid[0]
    iterations = getattr(result, "iterations", None)
    if iterations is not None:
        iterations = int(np.sum(iterations))
    energy = getattr(result, "energy", None)
    return Curve(
        end_shortening=np.asarray(result.end_shortening, dtype=float),
        force=np.asarray(result.force, dtype=float),
        mid_deflection=mid,
        status=str(result.status),
        iterations=iterations,
        energy=None if energy is None else np.asarray(energy, dtype=float),
    )


# --------------------------------------------------------------------------------------
def opensees_curve(problem: StripProblem, settings: OpenSeesSettings) -> tuple[Curve, StripResult]:
    r = run_opensees(problem, settings)
    curve = Curve(r.end_shortening, r.force, r.mid_deflection, r.status, int(r.iterations.sum()))
    return curve, r


def best_of(fn, repeat: int):
    """(best wall time, last return value); each call includes model construction."""
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def elastica(problem: StripProblem, delta: float) -> tuple[float, float]:
    """Clamped-clamped elastica (mode I): (F_L, mid deflection) at end shortening ``delta``.

    Inextensible solution with modulus k: F = F_E (2K/pi)^2, shortening L (2 - 2E/K),
    mid deflection k L / K; axial shortening F L / EA added (first order).
    """
    from scipy.optimize import brentq
    from scipy.special import ellipe, ellipk

    L, fe, ea = problem.length, problem.euler_load, problem.modulus * problem.area

    def parts(k):
        K, E = ellipk(k * k), ellipe(k * k)
        return fe * (2.0 * K / math.pi) ** 2, L * (2.0 - 2.0 * E / K), k * L / K

    def gap(k):
        f, d_bend, _ = parts(k)
        return d_bend + f * L / ea - delta

    k = brentq(gap, 1e-12, 0.999)
    f, _, w = parts(k)
    return f, w


def on_buckled_branch(curve: Curve, problem: StripProblem) -> bool:
    """Mode I on the imperfection's side: F_L never exceeds 1.5 F_E (straight or
    higher-mode paths reach 4-78 F_E) and the mid-point ends up on the side the reference
    arc bows to (OpenSees sometimes buckles the wrong way, e.g. kappa* = 6e-3, 100 steps)."""
    if not np.max(curve.force) < 1.5 * problem.euler_load:
        return False
    return problem.kappa_star == 0.0 or curve.mid_deflection[-1] * problem.kappa_star > 0.0


def compare(ref: Curve, other: Curve, post_from: float) -> tuple[float, float]:
    """(max relative F_L difference, max mid-deflection difference / max |ref deflection|)
    over ref's steps with delta_L >= post_from; ``other`` is interpolated onto them."""
    sel = ref.end_shortening >= post_from - 1e-12
    d = ref.end_shortening[sel]
    if len(d) == 0 or other.end_shortening[-1] < d[-1] - 1e-9:
        return math.inf, math.inf
    f = np.interp(d, other.end_shortening, other.force)
    v = np.interp(d, other.end_shortening, other.mid_deflection)
    df = np.max(np.abs(f - ref.force[sel]) / np.abs(ref.force[sel]))
    dv = np.max(np.abs(v - ref.mid_deflection[sel])) / np.max(np.abs(ref.mid_deflection[sel]))
    return float(df), float(dv)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--elements", type=int, default=40)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--kappa-star",
        type=float,
        default=1e-2,
        help="imperfection kappa* = kappa L (default 1e-2; the paper's 1e-4 needs "
        "~1000 steps for OpenSees to buckle)",
    )
    ap.add_argument("--end-shortening", type=float, default=10.0, help="final delta_L, mm")
    ap.add_argument(
        "--tolerance",
        type=float,
        default=1e-8,
        help="residual tolerance for both codes (OpenSees: 2-norm of the "
        "unbalanced force, NormUnbalance)",
    )
    ap.add_argument("--rtol", type=float, default=0.01, help="allowed curve difference")
    ap.add_argument(
        "--post-from",
        type=float,
        default=1.0,
        help="compare curves for delta_L >= this, mm (default 1 mm = 0.02 L)",
    )
    ap.add_argument("--opensees-control", choices=["sp", "dispcontrol"], default="sp")
    ap.add_argument("--opensees-system", default="BandGeneral")
    ap.add_argument("--opensees-test", default="NormUnbalance")
    ap.add_argument("--opensees-only", action="store_true", help="skip scaledskin")
    ap.add_argument(
        "--scaledskin-no-stability-check",
        action="store_true",
        help="run scaledskin with SolverSettings(stability_check=False) (plain Newton)",
    )
    ap.add_argument(
        "--paper-note",
        action="store_true",
        help="also run OpenSees with kappa* = 1e-4 and report which branch it takes",
    )
    ap.add_argument("--json", type=Path, help="write the numbers to this file")
    a = ap.parse_args(argv)

    ok, info = opensees_available()
    if not ok:
        print(
            f"ERROR: openseespy is not importable ({info}).\n"
            "  `make bench` builds .venv-bench (Python 3.12, openseespy 3.8); run this script "
            "with .venv-bench/bin/python",
            file=sys.stderr,
        )
        return 2
    opensees_version = info

    problem = StripProblem(
        kappa_star=a.kappa_star, elements=a.elements, end_shortening=a.end_shortening, steps=a.steps
    )
    settings = OpenSeesSettings(
        control=a.opensees_control,
        system=a.opensees_system,
        test=a.opensees_test,
        tolerance=a.tolerance,
        increment_tolerance=a.tolerance,
    )
    failures: list[str] = []
    fe = problem.euler_load

    # ---- OpenSees
    t_os, (os_curve, os_raw) = best_of(lambda: opensees_curve(problem, settings), a.repeat)
    if os_curve.status != "converged":
        failures.append(f"OpenSees did not converge: {os_curve.status}")
    os_buckled = on_buckled_branch(os_curve, problem)
    if not os_buckled:
        failures.append(
            f"OpenSees is not on the buckled branch (max F_L = {os_curve.force.max() / fe:.2f} "
            f"F_E, final mid deflection {os_curve.mid_deflection[-1]:+.2f} mm, "
            f"{half_waves(os_raw)} extrema in the final shape): use a larger --kappa-star or "
            "more --steps"
        )
    # OpenSees against the elastica (validates the reference itself; 2 %: imperfection,
    # mesh and the first-order extensibility of the formula)
    sel = os_curve.end_shortening >= a.post_from - 1e-12
    el = np.array([elastica(problem, d) for d in os_curve.end_shortening[sel]])
    el_df = float(np.max(np.abs(os_curve.force[sel] / el[:, 0] - 1.0))) if len(el) else math.nan
    mid_position = np.abs(os_raw.mid_y0 + os_curve.mid_deflection[sel])  # above the chord
    el_dv = float(np.max(np.abs(mid_position / el[:, 1] - 1.0))) if len(el) else math.nan
    if os_buckled and not (el_df < 0.02 and el_dv < 0.02):
        failures.append(f"OpenSees differs from the elastica: F {el_df:.2%}, mid {el_dv:.2%}")
    # force just after the knee (first step past 2 x the Euler shortening)
    d_euler = fe * problem.length / (problem.modulus * problem.area)
    knee = int(np.searchsorted(os_curve.end_shortening, 2.0 * d_euler))
    knee = min(knee, len(os_curve.force) - 1)

    # ---- scaledskin
    ss_curve, t_ss, df, dv, du = None, math.nan, math.nan, math.nan, math.nan
    ss_note = ""
    if not a.opensees_only:
        ss_ok, ss_info = scaledskin_available()
        if not ss_ok:
            print(
                f"scaledskin cannot run: {ss_info}\n  (use --opensees-only to time OpenSees alone)"
            )
            return 3
        # one untimed call first: imports inside the package and any lazy set-up
        stab = False if a.scaledskin_no_stability_check else None
        run_scaledskin(problem, a.tolerance, stab)
        t_ss, ss_curve = best_of(lambda: run_scaledskin(problem, a.tolerance, stab), a.repeat)
        if ss_curve.status != "converged":
            failures.append(f"scaledskin did not converge: {ss_curve.status}")
        if not on_buckled_branch(ss_curve, problem):
            failures.append(
                f"scaledskin is not on the buckled branch (max F_L = "
                f"{ss_curve.force.max() / fe:.2f} F_E, final mid deflection "
                f"{ss_curve.mid_deflection[-1]:+.2f} mm)"
            )
        df, dv = compare(os_curve, ss_curve, a.post_from)
        if ss_curve.energy is not None:
            # one more, untimed, OpenSees run that records the strain energy
            os_energy = run_opensees(problem, settings, record_energy=True).energy
            sel_u = os_curve.end_shortening >= a.post_from - 1e-12
            u = np.interp(os_curve.end_shortening[sel_u], ss_curve.end_shortening, ss_curve.energy)
            du = float(np.max(np.abs(u / os_energy[sel_u] - 1.0)))
            if not du < a.rtol:
                failures.append(f"strain energies disagree: {du:.3%} (allowed {a.rtol:.1%})")
        if not (df < a.rtol and dv < a.rtol):
            failures.append(
                f"curves disagree: F_L {df:.3%}, mid deflection {dv:.3%} (allowed {a.rtol:.1%})"
            )
        ss_note = f"{ss_curve.iterations}" if ss_curve.iterations is not None else "n/a"

    # ---- report
    print(
        f"bare strip: E={problem.modulus} MPa, L={problem.length} mm, t={problem.thickness} mm, "
        f"w={problem.width} mm, F_E = 4 pi^2 EI/L^2 = {fe:.4f} N, kappa*={problem.kappa_star:g}"
    )
    print(
        f"OpenSees {opensees_version}: elasticBeamColumn + Corotational, "
        f"{settings.control} control, {settings.system}, {settings.constraints}, "
        f"{settings.numberer}, {settings.test} {settings.tolerance:g}, {settings.algorithm}"
    )
    print(
        f"OpenSees: F_L just after buckling (delta_L={os_curve.end_shortening[knee]:.2f} mm) = "
        f"{os_curve.force[knee]:.4f} N = {os_curve.force[knee] / fe:.3f} F_E; "
        f"at {os_curve.end_shortening[-1]:.1f} mm: {os_curve.force[-1]:.4f} N, "
        f"mid deflection {os_curve.mid_deflection[-1]:+.3f} mm; vs elastica "
        f"(delta_L >= {a.post_from:g} mm): F {el_df:.2%}, mid {el_dv:.2%}"
    )
    rows = [
        ("elements", f"{problem.elements}"),
        ("steps", f"{problem.steps}"),
        ("tolerance", f"{a.tolerance:g}"),
        ("kappa*", f"{problem.kappa_star:g}"),
        ("Newton iterations scaledskin / OpenSees", f"{ss_note or 'n/a'} / {os_curve.iterations}"),
        (
            f"time scaledskin (best of {a.repeat})",
            "skipped" if ss_curve is None else f"{t_ss * 1e3:.1f} ms",
        ),
        (f"time OpenSees (best of {a.repeat})", f"{t_os * 1e3:.1f} ms"),
        ("ratio scaledskin / OpenSees", "n/a" if ss_curve is None else f"{t_ss / t_os:.2f}"),
        (
            f"max F_L difference (delta_L >= {a.post_from:g} mm)",
            "n/a" if ss_curve is None else f"{df:.2e}",
        ),
        ("max mid-deflection difference", "n/a" if ss_curve is None else f"{dv:.2e}"),
        ("max strain-energy difference", "n/a" if math.isnan(du) else f"{du:.2e}"),
    ]
    w = max(len(k) for k, _ in rows)
    print()
    for k, v in rows:
        print(f"  {k:<{w}}  {v}")

    paper = None
    if a.paper_note:
        pp = StripProblem(
            kappa_star=1e-4, elements=a.elements, end_shortening=a.end_shortening, steps=a.steps
        )
        tp, (pc, praw) = best_of(lambda: opensees_curve(pp, settings), a.repeat)
        paper = {
            "kappa_star": 1e-4,
            "seconds": tp,
            "max_force_over_euler": pc.force.max() / fe,
            "final_force_over_euler": pc.force[-1] / fe,
            "extrema": half_waves(praw),
            "buckled": on_buckled_branch(pc, pp),
        }
        print(
            f"\nOpenSees, paper imperfection kappa*=1e-4, {a.steps} steps: {tp * 1e3:.1f} ms, "
            f"max F_L = {paper['max_force_over_euler']:.2f} F_E, final shape has "
            f"{paper['extrema']} extrema -> "
            f"{'mode I (buckled)' if paper['buckled'] else 'NOT the buckled branch'}"
        )

    if a.json:
        a.json.write_text(
            json.dumps(
                {
                    "elements": problem.elements,
                    "steps": problem.steps,
                    "tolerance": a.tolerance,
                    "kappa_star": problem.kappa_star,
                    "opensees_seconds": t_os,
                    "scaledskin_seconds": None if ss_curve is None else t_ss,
                    "ratio": None if ss_curve is None else t_ss / t_os,
                    "max_force_difference": None if ss_curve is None else df,
                    "max_mid_deflection_difference": None if ss_curve is None else dv,
                    "max_energy_difference": None if math.isnan(du) else du,
                    "opensees_vs_elastica": {"force": el_df, "mid": el_dv},
                    "opensees_settings": settings.__dict__,
                    "paper_imperfection": paper,
                    "failures": failures,
                },
                indent=2,
            )
        )

    print()
    if failures:
        for f in failures:
            print(f"FAIL: {f}")
        return 1
    print("OK" + (" (OpenSees only)" if ss_curve is None else ": the two curves agree"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
