"""The benchmark suite: scaledskin against OpenSeesPy, and scaledskin's own contact cases.

    make bench                                   # builds .venv-bench (Python 3.12), runs this
    .venv-bench/bin/python benchmarks/run.py [--quick] [--only B1,B2] [--strict]

Cases (see benchmarks/README.md): B1 bare-strip compression and B2 bare-strip landscape,
each side by side with OpenSeesPy in the same process; B3 designs with scales (timed alone,
with a per-phase profile); B4 ``scaledskin reproduce``; B5 sweep throughput, local against
Dask (designs per minute per core). Every curve is checked against
the peer's before it is timed. Prints a table and writes ``benchmarks/results.md``
(``results-quick.md`` for ``--quick`` or ``--only``).

Exit status: 0 when every check holds (targets missed are reported as FAIL, not an
error, unless ``--strict``), 1 when a check is broken (curves disagree, a run that must
converge does not) or, with ``--strict``, a target is missed, 2 when OpenSeesPy cannot
be imported, 3 when scaledskin cannot.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from timing import PHASE_ORDER, Row, machine, markdown_table, text_table  # noqa: E402

CASES = ("B1", "B2", "B3", "B4", "B5")


def _opensees_or_exit() -> None:
    try:
        import openseespy.opensees as ops
    except Exception as exc:  # ImportError, or OSError for a missing BLAS/LAPACK
        print(
            f"ERROR: openseespy cannot be imported ({type(exc).__name__}: {exc}).\n"
            "  B1 and B2 time scaledskin against OpenSeesPy and do not run without it.\n"
            "  `make bench` builds .venv-bench with Python 3.12 and openseespy 3.8 (3.7 on\n"
            "  Python 3.11 does not load); set BENCH_PYTHON=/path/to/python3.12 if it finds\n"
            "  none. On Debian/Ubuntu the wheel needs: apt-get install -y libblas3 liblapack3.",
            file=sys.stderr,
        )
        raise SystemExit(2) from None
    ops.logFile("/dev/null", "-noEcho")  # its warnings (failed steps) are reported by us


def _scaledskin_or_exit() -> None:
    try:
        import scaledskin

        for name in ("design_from_dict", "compress", "landscape", "SolverSettings"):
            getattr(scaledskin, name)
    except Exception as exc:
        print(f"ERROR: scaledskin cannot run: {type(exc).__name__}: {exc}", file=sys.stderr)
        raise SystemExit(3) from None


def _write(path: Path, info: dict, argv: list[str], rows: list[Row], broken: list[str],
           data: list[dict], quick: bool, seconds: float) -> None:
    lines = ["# Benchmark results", "",
             "Written by `benchmarks/run.py`; see `benchmarks/README.md` for what each case "
             "compares. Times are CPU time (`time.process_time()`, B4: wall and the child's "
             "CPU; B5: wall), medians of interleaved repetitions after one untimed warm-up; "
             "ratio = scaledskin / OpenSees, in the same process and run (B5: Dask wall / "
             "local wall).", ""]
    lines += [f"- {k}: {v}" for k, v in info.items()]
    lines += [f"- command: `{' '.join(['python benchmarks/run.py', *argv])}`"
              + (" (`make bench`)" if not argv else ""),
              "- mode: " + ("quick (smoke run: smaller cases, not comparable with the "
                            "targets)" if quick else "full"),
              f"- suite wall time: {seconds:.0f} s", ""]
    lines += [markdown_table(rows), ""]
    notes = [(r.case, r.what, r.note) for r in rows if r.note]
    if notes:
        lines += ["Notes:", ""] + [f"- {c} {w}: {n}" for c, w, n in notes] + [""]
    profiles = [d for d in data if "fractions" in d]
    if profiles:
        lines += ["Per-phase profile (cProfile, one run each; share of the profiled time, "
                  "grouping in `timing.PHASES`):", "",
                  "| run | profiled | " + " | ".join(PHASE_ORDER) + " |",
                  "|---|---|" + "---|" * len(PHASE_ORDER)]
        for d in profiles:
            lines.append(f"| {d['case'].removeprefix('profile: ')} | {d['seconds']:.2f} s | "
                         + " | ".join(f"{d['fractions'][k]:.0%}" for k in PHASE_ORDER) + " |")
        lines.append("")
    lines += ["Broken checks: " + ("none" if not broken else ""), ""]
    lines += [f"- {b}" for b in broken]
    path.write_text("\n".join(lines).rstrip() + "\n")


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    ap = argparse.ArgumentParser(description="scaledskin benchmark suite")
    ap.add_argument("--quick", action="store_true",
                    help="short smoke run (about a minute): smaller cases, fewer repetitions")
    ap.add_argument("--only", default=",".join(CASES), help="comma-separated cases, e.g. B1,B2")
    ap.add_argument("--strict", action="store_true",
                    help="exit 1 when a target is missed (FAIL), not only on broken checks")
    ap.add_argument("--no-profile", action="store_true", help="skip B3's per-phase profiles")
    ap.add_argument("--out", type=Path, help="markdown file (default benchmarks/results.md, "
                    "benchmarks/results-quick.md for --quick or --only)")
    ap.add_argument("--json", type=Path, help="also write every measurement as JSON")
    a = ap.parse_args(argv)
    only = [c.strip().upper() for c in a.only.split(",") if c.strip()]
    unknown = [c for c in only if c not in CASES]
    if unknown:
        ap.error(f"unknown case(s) {', '.join(unknown)}; choose from {', '.join(CASES)}")
    partial = a.quick or set(only) != set(CASES)
    out_path = a.out or HERE / ("results-quick.md" if partial else "results.md")

    if {"B1", "B2"} & set(only):
        _opensees_or_exit()
    _scaledskin_or_exit()
    info = machine()
    print("\n".join(f"{k}: {v}" for k, v in info.items()), flush=True)

    rows: list[Row] = []
    broken: list[str] = []
    data: list[dict] = []
    start = time.perf_counter()

    def done(case: str, new_rows: list[Row]) -> None:
        print(f"\n[{case}] {time.perf_counter() - start:.0f} s", flush=True)
        print(text_table(new_rows), flush=True)

    if "B1" in only:
        from case_strip import b1

        o = (b1([40, 80, 160], budget=2.0, low=3, high=3) if a.quick
             else b1([40, 80, 160, 320], budget=20.0, low=5, high=9))
        rows += o.rows
        broken += o.broken
        data += o.data
        done("B1", o.rows)
    if "B2" in only:
        from case_strip import b2

        o = (b2([40], budget=2.0, low=3, high=3) if a.quick
             else b2([40, 80, 160, 320], budget=20.0, low=5, high=9))
        rows += o.rows
        broken += o.broken
        data += o.data
        done("B2", o.rows)
    if "B3" in only:
        from case_scales import b3

        o = b3(quick=a.quick, budget=8.0 if a.quick else 30.0, profile=not a.no_profile)
        rows += o.rows
        broken += o.broken
        data += o.data
        done("B3", o.rows)
    if "B4" in only:
        from case_reproduce import b4

        r, b, d = b4(quick=a.quick)
        rows += r
        broken += b
        data.append(d)
        done("B4", r)
    if "B5" in only:
        from case_sweep import b5

        r, b, d = b5(quick=a.quick)
        rows += r
        broken += b
        data.append(d)
        done("B5", r)

    seconds = time.perf_counter() - start
    print("\n" + text_table(rows))
    _write(out_path, info, argv, rows, broken, data, a.quick, seconds)
    if a.json:
        payload = {"machine": info, "argv": argv, "rows": [r.__dict__ for r in rows],
                   "broken": broken, "data": data}
        a.json.write_text(json.dumps(payload, indent=2, default=_jsonable))
    failed = [r for r in rows if r.verdict == "FAIL"]
    print(f"\nwrote {out_path}; {len(rows)} rows, {len(failed)} FAIL, "
          f"{len(broken)} broken checks, {seconds:.0f} s")
    for b in broken:
        print(f"BROKEN: {b}")
    if broken:
        return 1
    if a.strict and failed:
        return 1
    return 0


def _jsonable(x):
    try:
        import numpy as np

        if isinstance(x, np.generic):
            return x.item()
        if isinstance(x, np.ndarray):
            return x.tolist()
    except ImportError:
        pass
    return None if isinstance(x, float) and math.isnan(x) else str(x)


if __name__ == "__main__":
    sys.exit(main())
