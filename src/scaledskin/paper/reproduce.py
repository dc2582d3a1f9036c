"""``scaledskin reproduce``: regenerate the paper's studies and a report beside its numbers.

Each study is a function ``(out_dir) -> list[Finding]`` that writes its figure and data and
returns the paper's statements with the tool's numbers; :func:`reproduce` runs them all and
writes ``report.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .. import __version__
from ..studies.compression import compress
from .designs import bare_strip

__all__ = ["Finding", "STUDIES", "reproduce"]


@dataclass(frozen=True)
class Finding:
    """One row of the report: SPEC's number, the paper's statement, the tool's result."""

    key: str
    what: str
    paper: str
    tool: str
    agreed: bool
    reason: str = ""


def fig2b(out: Path) -> list[Finding]:
    """Figure 2b: force against end shortening of the bare strip, and P1."""
    design = bare_strip()
    result = compress(design, to=0.2 * design.membrane.length, steps=100)
    result.save(out / "fig2b_bare_compression")
    euler = design.membrane.euler_load
    f_cr = result.critical_force
    ok = f_cr is not None and abs(f_cr / euler - 1) < 0.01
    return [Finding("P1", "bare strip critical force F_cr (N)",
                    f"4 pi^2 EI / L_m^2 = {euler:.3f}", f"{f_cr:.4f} ({f_cr / euler - 1:+.2%})",
                    ok, "" if ok else "knee of the computed curve differs by more than 1 %")]


STUDIES: dict[str, Callable[[Path], list[Finding]]] = {"fig2b": fig2b}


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
        lines.append(f"| {f.key} | {f.what} | {f.paper} | {f.tool} | {verdict} | {f.reason} |")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def reproduce(out: str | Path, only: list[str] | None = None,
              progress: Callable[[str], None] | None = None) -> list[Finding]:
    """Run the paper's studies (all, or those named in ``only``) into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    findings: list[Finding] = []
    for name, study in STUDIES.items():
        if only and name not in only:
            continue
        findings.extend(study(out))
        if progress is not None:
            progress(name)
    write_report(out, findings)
    return findings
