"""A row of the report."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Finding"]


@dataclass(frozen=True)
class Finding:
    """One row of the report: SPEC's number, the paper's statement, the tool's result."""

    key: str
    what: str
    paper: str
    tool: str
    agreed: bool
    reason: str = ""
