"""Shared helpers of the benchmark suite: interleaved CPU timing, medians, ratios, log-log
fits, the per-phase profile, the result rows and their table.

Timing rule (all cases): every callable gets one untimed warm-up call (numba compiles on
its first call, imports and lazy set-up happen there), then the callables of one case run
interleaved, A, B, A, B, ..., each call timed with ``time.process_time()`` (CPU time of
this process, all threads), and the median over the repetitions is reported.
"""

from __future__ import annotations

import cProfile
import math
import os
import platform
import pstats
import re
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np


# --------------------------------------------------------------------------------------
# timing
# --------------------------------------------------------------------------------------
@dataclass
class Timing:
    """CPU seconds of each timed repetition and the last return value."""

    seconds: list[float] = field(default_factory=list)
    warmup: float = math.nan
    value: object = None
    warm_only: bool = False  # no timed repetition: the warm-up (with any compilation) only

    @property
    def median(self) -> float:
        return statistics.median(self.seconds) if self.seconds else math.nan

    @property
    def spread(self) -> float:
        """(max - min) / median: how much the repetitions scatter."""
        if len(self.seconds) < 2:
            return 0.0
        return (max(self.seconds) - min(self.seconds)) / self.median


def cpu(fn: Callable[[], object]) -> tuple[float, object]:
    t0 = time.process_time()
    out = fn()
    return time.process_time() - t0, out


def repetitions_for(seconds: float, budget: float, low: int, high: int) -> int:
    """How many timed repetitions fit in ``budget`` CPU seconds, clamped to [low, high]
    (``low = 0``: a case whose warm-up alone exceeds the budget is not repeated)."""
    if not seconds > 0:
        return high
    return max(low, min(high, int(budget / seconds)))


def interleaved(
    fns: dict[str, Callable[[], object]],
    repeats: int | None = None,
    *,
    budget: float = 20.0,
    low: int = 3,
    high: int = 7,
    warmed: dict[str, float] | None = None,
) -> dict[str, Timing]:
    """Warm each callable once (untimed), then run them interleaved ``repeats`` times.

    ``warmed``: CPU seconds of warm-up calls already made by the caller (the untimed
    checking runs), which are then not repeated. ``repeats=None``: as many as fit in
    ``budget`` CPU seconds for the whole case, judged from the warm-up times, between
    ``low`` and ``high``.
    """
    out = {name: Timing() for name in fns}
    for name, fn in fns.items():
        if warmed is not None and name in warmed:
            out[name].warmup = warmed[name]
        else:
            out[name].warmup, out[name].value = cpu(fn)
    if repeats is None:
        per_round = sum(t.warmup for t in out.values() if not math.isnan(t.warmup))
        repeats = repetitions_for(per_round, budget, low, high)
    for _ in range(repeats):
        for name, fn in fns.items():
            seconds, value = cpu(fn)
            out[name].seconds.append(seconds)
            out[name].value = value
    if repeats == 0:  # too long to repeat within the budget: the warm-up is the measurement
        for t in out.values():
            t.seconds, t.warm_only = [t.warmup], True
    return out


def ratio(a: float, b: float) -> float:
    return a / b if b and not math.isnan(a) and not math.isnan(b) else math.nan


def fit_exponent(x, y) -> float:
    """Least-squares slope of log y against log x (the exponent p of y ~ x^p)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


# --------------------------------------------------------------------------------------
# per-phase profile
# --------------------------------------------------------------------------------------
#: (module prefix inside the package, function-name pattern or None, phase). First match
#: wins; adjust it when the core's modules move. Modules of the package that match nothing
#: count as "Python overhead"; time that cannot be traced to the package is "other".
PHASES: list[tuple[str, str | None, str]] = [
    ("model.contact", None, "contact"),  # contact, contact_kernel, contact_element, ...
    ("model.tangent", None, "assembly"),
    ("model.assembly", None, "assembly"),
    ("model.energy", None, "assembly"),
    ("model.rigid", None, "assembly"),
    ("model.probe", None, "assembly"),
    ("model.element", None, "element kernels"),  # element, elements
    ("model.beam", None, "element kernels"),
    ("model.bond", None, "element kernels"),
    ("model.kernel", None, "element kernels"),
    ("solve.linalg", r"lowest|eig", "eigenvalues"),
    ("solve.linalg", None, "factorisation"),  # cholesky, solve, shifted, scaled, ...
    ("solve", r"lowest|eig", "eigenvalues"),
    ("solve", r"factori[sz]e|cholesky|cho_|shifted_step", "factorisation"),
]
#: functions outside the package that are linear algebra in their own right (numpy,
#: scipy, LAPACK wrappers): classified by name before their time is handed to a caller
EXTERNAL_PHASES: list[tuple[str, str]] = [
    (r"eig|lobpcg|arpack|eigsh|sbev|syev", "eigenvalues"),
    (r"cho_factor|cho_solve|cholesky|potrf|potrs|pbtrf|pbtrs|gbsv|lu_factor|lu_solve|"
     r"\bsolve\b|splu|spsolve|solve_banded|solveh_banded|factorized", "factorisation"),
]
PHASE_ORDER = ["element kernels", "assembly", "contact", "factorisation", "eigenvalues",
               "Python overhead", "other"]
_PACKAGE = "scaledskin"


def _package_module(filename: str) -> str | None:
    """``model.contact`` for ``.../scaledskin/model/contact.py``; None outside the package."""
    parts = re.split(r"[\\/]", filename)
    if _PACKAGE not in parts:
        return None
    i = len(parts) - 1 - parts[::-1].index(_PACKAGE)
    rest = parts[i + 1:]
    if not rest:
        return ""
    rest[-1] = rest[-1].removesuffix(".py")
    if rest[-1] == "__init__":
        rest = rest[:-1]
    return ".".join(rest)


def _phase_of_package(module: str, function: str) -> str:
    for prefix, pattern, phase in PHASES:
        if module.startswith(prefix) and (
            pattern is None or re.search(pattern, function)
        ):
            return phase
    return "Python overhead"


def _phase_of_external(filename: str, function: str) -> str | None:
    text = f"{filename}:{function}"
    for pattern, phase in EXTERNAL_PHASES:
        if re.search(pattern, text):
            return phase
    return None


def phase_profile(fn: Callable[[], object]) -> tuple[dict[str, float], float, object]:
    """Run ``fn`` under cProfile; (fraction of time per phase, profiled seconds, value).

    Self time of a package function goes to its phase (``PHASES``). Self time of a
    function outside the package goes to its phase if its name is linear algebra
    (``EXTERNAL_PHASES``), else to its callers in proportion to their calls' cumulative
    time, up the stack until a package function (or "other" where none is found).
    """
    profiler = cProfile.Profile()
    profiler.enable()
    try:
        value = fn()
    finally:
        profiler.disable()
    stats = pstats.Stats(profiler).stats  # {(file, line, name): (cc, nc, tt, ct, callers)}
    totals = dict.fromkeys(PHASE_ORDER, 0.0)
    memo: dict[tuple, dict[str, float]] = {}

    def share(key, depth=0) -> dict[str, float]:
        """Where one second of ``key``'s self time goes (phase -> fraction)."""
        if key in memo:
            return memo[key]
        filename, _, name = key
        module = _package_module(filename)
        if module is not None:
            result = {_phase_of_package(module, name): 1.0}
        elif (phase := _phase_of_external(filename, name)) is not None:
            result = {phase: 1.0}
        else:
            callers = stats.get(key, (0, 0, 0, 0, {}))[4]
            weights = {c: v[3] for c, v in callers.items() if c != key}
            total = sum(weights.values())
            if depth > 30 or not weights or total <= 0:
                result = {"other": 1.0}
            else:
                result = {}
                memo[key] = {"other": 1.0}  # breaks recursion cycles
                for caller, w in weights.items():
                    for phase, f in share(caller, depth + 1).items():
                        result[phase] = result.get(phase, 0.0) + f * w / total
        memo[key] = result
        return result

    for key, (_, _, tt, _, _) in stats.items():
        for phase, f in share(key).items():
            totals[phase] += tt * f
    seconds = sum(totals.values())
    return {k: (v / seconds if seconds else math.nan) for k, v in totals.items()}, seconds, value


def format_profile(fractions: dict[str, float]) -> str:
    return ", ".join(f"{k} {v:.0%}" for k, v in fractions.items() if v >= 0.005)


# --------------------------------------------------------------------------------------
# rows, table, machine
# --------------------------------------------------------------------------------------
@dataclass
class Row:
    case: str  # "B1"
    what: str  # "bare strip, 40 el., 100 steps"
    scaledskin: str = ""  # "12.3 ms (303 it.)"
    peer: str = ""  # "OpenSees 15.8 ms (311 it.)" or "-"
    ratio: str = ""  # "0.78" or "-"
    check: str = ""  # curve agreement
    target: str = ""  # "ratio <= 0.5"
    verdict: str = ""  # PASS | FAIL | n/a | BROKEN
    note: str = ""


def verdict(ok: bool | None) -> str:
    return "n/a" if ok is None else ("PASS" if ok else "FAIL")


def ms(seconds: float) -> str:
    if math.isnan(seconds):
        return "-"
    if seconds >= 10:
        return f"{seconds:.1f} s"
    if seconds >= 1:
        return f"{seconds:.2f} s"
    return f"{seconds * 1e3:.3g} ms"


def us(seconds: float) -> str:
    return "-" if math.isnan(seconds) else f"{seconds * 1e6:.3g} us"


COLUMNS = [("case", "case"), ("what", "what"), ("scaledskin", "scaledskin (median CPU)"),
           ("peer", "peer (median CPU)"), ("ratio", "ratio"), ("check", "curve check"),
           ("target", "target"), ("verdict", "verdict"), ("note", "note")]


def markdown_table(rows: list[Row]) -> str:
    head = "| " + " | ".join(title for _, title in COLUMNS) + " |"
    sep = "|" + "|".join("---" for _ in COLUMNS) + "|"
    body = ["| " + " | ".join(str(getattr(r, k)).replace("|", "/") for k, _ in COLUMNS) + " |"
            for r in rows]
    return "\n".join([head, sep, *body])


def text_table(rows: list[Row]) -> str:
    keys = [k for k, _ in COLUMNS if k != "note"]
    titles = dict(COLUMNS)
    width = {k: max(len(titles[k]), *(len(str(getattr(r, k))) for r in rows)) for k in keys}
    lines = ["  ".join(f"{titles[k]:<{width[k]}}" for k in keys)]
    lines.append("  ".join("-" * width[k] for k in keys))
    for r in rows:
        lines.append("  ".join(f"{str(getattr(r, k)):<{width[k]}}" for k in keys))
        if r.note:
            lines.append(f"      note: {r.note}")
    return "\n".join(lines)


def machine() -> dict[str, str]:
    cpu_name = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu_name = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info = {
        "date": time.strftime("%Y-%m-%d %H:%M %Z"),
        "machine": f"{cpu_name}, {os.cpu_count()} logical CPUs "
                   f"({len(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else '?'}"
                   " usable), " + platform.platform(),
        "python": sys.version.split()[0] + f" ({sys.executable})",
        "numpy": np.__version__,
    }
    for name in ("scipy", "numba", "scaledskin"):
        try:
            mod = __import__(name)
            info[name] = getattr(mod, "__version__", "?")
        except Exception as exc:  # reported, not fatal
            info[name] = f"not importable ({type(exc).__name__})"
    try:
        import openseespy.opensees as ops

        info["openseespy"] = f"OpenSees {ops.version()}"
    except Exception as exc:
        info["openseespy"] = f"not importable ({type(exc).__name__})"
    for var in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        if var in os.environ:
            info[var] = os.environ[var]
    return info
