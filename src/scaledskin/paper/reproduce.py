"""``scaledskin reproduce``: regenerate the paper's studies and a report beside its numbers.

Each study is a function ``(out_dir) -> list[Finding]`` that writes its figure and data and
returns the paper's statements with the tool's numbers; :func:`reproduce` runs them all and
writes ``report.md``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from .._version import __version__
from .figures import FIGURES as STUDIES
from .findings import Finding

__all__ = ["Finding", "STUDIES", "reproduce"]


def write_report(out: Path, findings: list[Finding]) -> Path:
    """``report.md``: one table row per finding."""
    lines = [
        "# scaledskin: the paper reproduced",
        "",
        f"Software: scaledskin {__version__}. Paper: Shafiei, Pro & Barthelat, "
        "*Bioinspired buckling of scaled skins*. Numbers as listed in SPEC.md section 4.",
        "",
        "| # | what | paper | scaledskin | verdict | reason |",
        "|---|---|---|---|---|---|",
    ]
    for f in findings:
        verdict = "agreed" if f.agreed else "differs"
        cells = (f.key, f.what, f.paper, f.tool, verdict, f.reason)
        lines.append("| " + " | ".join(c.replace("|", "/") for c in cells) + " |")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def reproduce(out: str | Path, only: list[str] | None = None,
              progress: Callable[[str], None] | None = None,
              workers: int = max(1, os.cpu_count() or 1)) -> list[Finding]:
    """Run the paper's studies (all, or those named in ``only``) into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = [name for name in STUDIES if not only or name in only]
    results: dict[str, list[Finding]] = {}
    # each study is a pure function of its designs: run them side by side, one per core
    with ProcessPoolExecutor(max_workers=min(workers, len(names)) or 1) as pool:
        futures = {pool.submit(STUDIES[name], out): name for name in names}
        for future in as_completed(futures):
            results[futures[future]] = future.result()
            if progress is not None:
                progress(futures[future])
    findings = [f for name in names for f in results[name]]
    write_report(out, findings)
    return findings
