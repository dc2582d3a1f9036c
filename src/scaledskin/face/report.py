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
    bond (``bond``: its table) and of the plain model (the rigid bond with every limit
    off), in report order, one per finding key each."""

    rigid: list[Finding]
    calibrated: list[Finding] | None = None
    bond: dict | None = None
    #: the tolerances the findings were judged with (name to value)
    tolerances: dict | None = None
    #: the rigid bond with every limit off: exactly the paper's model
    plain: list[Finding] | None = None
    #: where each of P7-P11 holds over the parameters the paper leaves unstated, a
    #: sentence per finding (:class:`~scaledskin.paper.sensitivity.Sensitivity`), when run
    sensitivity: list[str] | None = None

    @property
    def agreed(self) -> tuple[int, int | None]:
        """Findings agreed by the rigid and the calibrated bond (None: not run)."""
        return (sum(f.agreed for f in self.rigid),
                None if self.calibrated is None else sum(f.agreed for f in self.calibrated))

    @property
    def plain_agreed(self) -> int | None:
        """Findings agreed by the plain model (None: not run)."""
        return None if self.plain is None else sum(f.agreed for f in self.plain)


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
    if report.calibrated is not None:
        modulus = report.bond["modulus"] if report.bond else float("nan")
        lines.append(
            f"- **calibrated bond** (a compliant layer, modulus E_b = {modulus:g} MPa, "
            f"fitted to P2's F_cr ratio of 3 alone; files in `calibrated_bond/`): "
            f"{calibrated}/{n} findings agreed")
    if report.plain is not None:
        lines.append(
            f"- **rigid bond, no limits** (exactly the paper's model: linear elastic, no "
            f"bound on membrane strain or bond stress, so nothing jams; files in "
            f"`no_limits/`): {report.plain_agreed}/{n} findings agreed")
    alone = report.calibrated is None and report.plain is None
    columns = [("scaledskin" if alone else "rigid bond", report.rigid)]
    if report.calibrated is not None:
        columns.append(("calibrated bond", report.calibrated))
    if report.plain is not None:
        columns.append(("rigid bond, no limits", report.plain))
    header = ["#", "what", "paper"]
    for title, _ in columns:
        header += [title, "verdict"]
    header.append("reason" if len(columns) == 1 else "reason (rigid bond)")
    lines += ["", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    tables = [{f.key: f for f in findings} for _, findings in columns]
    for f in report.rigid:
        cells = [f.key, f.what, f.paper]
        for table in tables:
            g = table.get(f.key)
            cells += ([g.tool, "agreed" if g.agreed else "differs"] if g else ["-", "-"])
        cells.append(f.reason)
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    if report.sensitivity:
        lines += ["", "Sensitivity to the parameters the paper leaves unstated for its "
                  "normalised studies (t_m/L_m and E_ct/E; rigid bond; table and map in "
                  "`sensitivity/`):", ""]
        lines += [f"- {sentence}" for sentence in report.sensitivity]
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
