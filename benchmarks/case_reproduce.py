"""B4: ``scaledskin reproduce`` as a whole, as a subprocess: wall time and CPU time of the
child (``resource.getrusage(RUSAGE_CHILDREN)``, user + system, all its threads)."""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from timing import Row, ms, verdict

WALL_TARGET = 60.0  # s, on 2 cores
ROOT = Path(__file__).resolve().parent.parent


def _command() -> list[str]:
    """This interpreter running the ``scaledskin`` console script's function as the source
    tree's ``pyproject.toml`` names it now (an installed script can be stale while the CLI
    moves), else the installed script."""
    import tomllib

    try:
        text = (ROOT / "pyproject.toml").read_text()
        target = tomllib.loads(text)["project"]["scripts"]["scaledskin"]
        module, func = target.split(":")
    except (OSError, KeyError, ValueError):
        return [str(Path(sys.executable).with_name("scaledskin"))]
    code = (f"import sys; from {module} import {func} as main; sys.argv[0] = 'scaledskin'; "
            "sys.exit(main())")
    return [sys.executable, "-c", code]


def b4(quick: bool = False, timeout: float = 1800.0) -> tuple[list[Row], list[str], dict]:
    only = ["--only", "fig2b"] if quick else []
    out_dir = Path(tempfile.mkdtemp(prefix="scaledskin-bench-"))
    cmd = [*_command(), "reproduce", "--out", str(out_dir), "--quiet", *only]
    shown = " ".join(["scaledskin", "reproduce", "--out", "<tmpdir>", "--quiet", *only])
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        rc, tail = proc.returncode, (proc.stdout + proc.stderr)[-2000:]
    except subprocess.TimeoutExpired:
        rc, tail = None, f"timed out after {timeout:.0f} s"
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    has_report = (out_dir / "report.md").exists()
    ok = rc == 0 and has_report
    figures = len(list(out_dir.rglob("*.png")))
    shutil.rmtree(out_dir, ignore_errors=True)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    row = Row("B4", shown + (" (quick: one figure)" if quick else ""),
              scaledskin=f"wall {ms(wall)}, CPU {ms(cpu)}", peer="-", ratio="-",
              check=f"exit {rc}, report.md {'written' if has_report else 'missing'}, "
                    f"{figures} PNG",
              target=f"wall < {WALL_TARGET:g} s on 2 cores",
              verdict=("BROKEN" if not ok else "n/a" if quick
                       else verdict(wall < WALL_TARGET)),
              note=f"{cores} usable cores; one run" + ("" if cores == 2 else
                                                       " (the target is for 2 cores)"))
    broken = [] if ok else [f"B4 reproduce failed (exit {rc}, report.md "
                            f"{'written' if has_report else 'missing'}): {tail}"]
    return [row], broken, {"case": "B4", "wall_s": wall, "cpu_s": cpu, "rc": rc,
                           "command": shown}
