"""One-at-a-time sensitivity of the fig. 9b landscape verdicts.

The reference design is the paper's figure 9b (scales on both faces, t / L_m = 0.04,
d / L_m = 0.05, N_s = 3, on the paper strip), which the landscape probe finds to have a
stable mode II near ``delta_T* = 0`` and stable mode I at about ``+/-0.175``. This script
varies one parameter at a time (membrane thickness, contact modulus, mesh) and prints a
markdown table of the mode II verdict, its barrier, the mode I verdicts and the run time.

    .venv/bin/python benchmarks/sensitivity.py [--steps 120] [--timeout 60]

A variant that runs past ``--timeout`` seconds is reported as such in the table and the
remaining variants of the same parameter are skipped.
"""

from __future__ import annotations

import argparse
import signal
import time

import scaledskin
from scaledskin.paper.designs import CONTACT_MODULUS, PAPER_MEMBRANE, normalised
from scaledskin.solve.newton import SolverSettings


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout


def reference():
    return normalised(3, 0.04, gap_star=0.05, face="both")


def variants(design):
    """``(parameter, value label, design)`` triples, grouped by parameter."""
    length = design.membrane.length
    groups = []
    rows = []
    for ratio in (0.02, 0.028, 0.036):
        membrane = design.membrane.model_copy(update={"thickness": ratio * length})
        rows.append(("t_m/L_m", f"{ratio:g}", design.model_copy(update={"membrane": membrane})))
    groups.append(rows)
    rows = []
    base = CONTACT_MODULUS / PAPER_MEMBRANE["modulus"]
    for factor in (0.1, 1.0, 10.0):
        scales = tuple(s.model_copy(update={"contact_modulus": s.contact_modulus * factor})
                       for s in design.scales)
        rows.append(("E_ct/E", f"{base * factor:.4g}",
                     design.model_copy(update={"scales": scales})))
    groups.append(rows)
    rows = []
    for n in (4, 8, 16):
        rows.append(("elements_per_segment", str(n),
                     design.model_copy(update={"mesh": scaledskin.Mesh(elements_per_segment=n)})))
    groups.append(rows)
    return groups


def _verdict(mode) -> str:
    return "stable" if mode.stable else "unstable"


def summarise(result) -> tuple[str, str, str]:
    """Mode II verdict, its barrier and the mode I verdicts of a landscape result."""
    modes = result.modes
    second = [m for m in modes if m.kind == "II"]
    if second:
        # the mode II nearest the centre of the sweep
        m2 = min(second, key=lambda m: abs(m.delta_T_star))
        verdict = _verdict(m2)
        if m2.stable != m2.stable_from_slope:
            verdict += " (slope disagrees)"
        barrier = f"{min(m2.barriers.values()):.3f}" if m2.barriers else "-"
    else:
        verdict, barrier = ("jammed" if result.jammed else "none"), "-"
    if result.jammed and second:
        verdict += ", jammed"
    first = [m for m in modes if m.kind in ("I", "Ie", "Ii")]
    ones = ", ".join(f"{_verdict(m)} @ {m.delta_T_star:+.3f}" for m in first) or "none"
    return verdict, barrier, ones


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=120, help="probe steps (default 120)")
    parser.add_argument("--end-shortening", type=float, default=0.1,
                        help="delta_L / L_m held during the probe (default 0.1)")
    parser.add_argument("--timeout", type=int, default=60,
                        help="seconds a variant may run before it is reported and the rest "
                             "of its parameter skipped (default 60)")
    args = parser.parse_args(argv)
    settings = SolverSettings(max_cuts=5, max_iterations=20)
    design = reference()
    print(f"reference: {design.name}; delta_L* = {args.end_shortening:g}, "
          f"steps = {args.steps}\n")
    print("| parameter | value | mode II | II barrier | mode I | time (s) |")
    print("|---|---|---|---|---|---|")
    signal.signal(signal.SIGALRM, _alarm)
    for group in variants(design):
        skip = False
        for parameter, value, variant in group:
            if skip:
                print(f"| {parameter} | {value} | skipped | - | - | - |", flush=True)
                continue
            start = time.perf_counter()
            signal.alarm(args.timeout)
            try:
                result = scaledskin.landscape(variant, end_shortening_star=args.end_shortening,
                                              steps=args.steps, settings=settings)
                signal.alarm(0)
                verdict, barrier, ones = summarise(result)
            except _Timeout:
                verdict, barrier, ones = f"timeout (> {args.timeout} s)", "-", "-"
                skip = True
            except Exception as exc:  # noqa: BLE001 - a benchmark reports and goes on
                signal.alarm(0)
                verdict, barrier, ones = f"error: {type(exc).__name__}: {exc}"[:80], "-", "-"
            elapsed = time.perf_counter() - start
            print(f"| {parameter} | {value} | {verdict} | {barrier} | {ones} | "
                  f"{elapsed:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
