"""How a study ends: one status per way, and the opt-in exception for callers who prefer one.

Failure is a result, not an exception buried in a loop: every study returns its converged
states and a :class:`Status`; ``raise_on_failure=True`` turns anything but ``converged``
into a :class:`StudyFailed` carrying that result.
"""

from __future__ import annotations

from enum import StrEnum

__all__ = ["Status", "StudyArgumentError", "StudyFailed"]


class Status(StrEnum):
    """The ways a path or a study ends (the value is what files and the CLI show)."""

    CONVERGED = "converged"
    """every requested state was reached"""
    STEP_LIMIT = "step_limit"
    """the path used up its budget of steps (or step cuts) before the end"""
    JAMMED = "jammed"
    """a landscape's probe could not carry the strip to the mirrored mode I without crossing
    one of the design's limits: a verdict on the design, not a failure"""
    DIVERGED = "diverged"
    """Newton found no equilibrium even after the step was cut ``max_cuts`` times"""
    NONFINITE = "nonfinite"
    """the energy, the gradient or the tangent stopped being finite"""
    INTERRUPTED = "interrupted"
    """the user stopped the run (Ctrl-C); the states reached are kept"""

    @property
    def ok(self) -> bool:
        return self is Status.CONVERGED


class StudyArgumentError(ValueError):
    """An argument of a study (not of the design) out of its range, e.g. ``to`` beyond the
    membrane length; the message names the argument, and ``argument`` is its Python name
    (None where the study as a whole is at fault, not one argument)."""

    def __init__(self, message: str, argument: str | None = None):
        super().__init__(message)
        self.argument = argument


class StudyFailed(RuntimeError):
    """A study that did not converge, raised on request; ``result`` holds what was reached."""

    def __init__(self, result):
        super().__init__(f"{result.status}: {result.message}")
        self.result = result
