"""``report.md``: the paper's findings beside the tool's numbers, one table row each."""

from __future__ import annotations

from pathlib import Path

from .._version import __version__
from ..paper.findings import Finding

__all__ = ["write_report"]


def write_report(out: Path, findings: list[Finding]) -> Path:
    """Write ``out/report.md``: one table row per finding, with its verdict.

    Parameters
    ----------
    out : Path
        Existing output directory.
    findings : list of Finding
        In report order.

    Returns
    -------
    Path
        The report's path.
    """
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
