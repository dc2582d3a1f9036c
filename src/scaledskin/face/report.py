"""``report.md``: the paper's findings beside the tool's numbers, one table row each."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from .._version import __version__
from ..paper.findings import Finding

__all__ = ["Report", "write_report"]


@dataclass(frozen=True)
class Report:
    """The findings of the paper's model (rigid bond) and, when run, of the calibrated
    bond (``bond``: its table), in report order, one per finding key each."""

    rigid: list[Finding]
    calibrated: list[Finding] | None = None
    bond: dict | None = None
    #: the tolerances the findings were judged with (name to value)
    tolerances: dict | None = None

    @property
    def agreed(self) -> tuple[int, int | None]:
        """Findings agreed by each model (None: not run)."""
        return (sum(f.agreed for f in self.rigid),
                None if self.calibrated is None else sum(f.agreed for f in self.calibrated))


def _cell(text: str) -> str:
    return text.replace("|", "/")


def write_report(out: Path, report: Report) -> Path:
    """Write ``out/report.md``: one table row per finding, with each model's result and
    verdict.

    Parameters
    ----------
    out : Path
        Existing output directory.
    report : Report

    Returns
    -------
    Path
        The report's path.
    """
    rigid, calibrated = report.agreed
    n = len(report.rigid)
    lines = [
        "# scaledskin: the paper reproduced",
        "",
        f"Software: scaledskin {__version__}. Paper: Shafiei, Pro & Barthelat, "
        "*Bioinspired buckling of scaled skins*. The findings as docs/paper_findings.md "
        "lists them.",
        "",
        f"- **rigid bond** (the paper's model: the membrane under each scale is rigid): "
        f"{rigid}/{n} findings agreed",
    ]
    if report.calibrated is None:
        lines += ["", "| # | what | paper | scaledskin | verdict | reason |",
                  "|---|---|---|---|---|---|"]
        for f in report.rigid:
            cells = (f.key, f.what, f.paper, f.tool, "agreed" if f.agreed else "differs",
                     f.reason)
            lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    else:
        modulus = report.bond["modulus"] if report.bond else float("nan")
        lines += [
            f"- **calibrated bond** (a compliant layer, modulus E_b = {modulus:g} MPa, "
            f"fitted to P2's F_cr ratio of 3 alone; files in `calibrated_bond/`): "
            f"{calibrated}/{n} findings agreed",
            "",
            "| # | what | paper | rigid bond | verdict | calibrated bond | verdict | reason "
            "(rigid bond) |",
            "|---|---|---|---|---|---|---|---|",
        ]
        by_key = {f.key: f for f in report.calibrated}
        for f in report.rigid:
            g = by_key.get(f.key)
            cells = (f.key, f.what, f.paper, f.tool, "agreed" if f.agreed else "differs",
                     g.tool if g else "-",
                     ("agreed" if g.agreed else "differs") if g else "-", f.reason)
            lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    if report.tolerances:
        from ..paper.tolerances import TOLERANCES

        lines += ["", "Agreement tolerances (`scaledskin reproduce --tolerance NAME=VALUE`):", ""]
        for key, value in report.tolerances.items():
            meaning = TOLERANCES[key].meaning if key in TOLERANCES else ""
            default = TOLERANCES[key].value if key in TOLERANCES else value
            lines.append(f"- `{key}` = {value:g}" + ("" if value == default else
                                                     f" (default {default:g})")
                         + f": {meaning}")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
