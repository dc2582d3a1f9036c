"""Checks of the arguments the studies share (not of the design: :mod:`..design`)."""

from __future__ import annotations

import numpy as np

from ..solve.status import StudyArgumentError

__all__ = ["ROUNDOFF", "check_max_seconds", "number_argument", "steps_argument"]

#: the smallest end shortening a study takes, times ``L_m``: node positions carry some
#: 1e-16 ``L_m`` of round-off, so a smaller one is mostly noise
ROUNDOFF = 1e-9


def number_argument(value, name: str) -> float:
    """``value`` as a float, or a :class:`StudyArgumentError` naming argument ``name``."""
    if isinstance(value, bool):
        raise StudyArgumentError(f"`{name}` = {value!r} must be a number", name)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise StudyArgumentError(f"`{name}` = {value!r} must be a number", name) from None


def steps_argument(steps, minimum: int, why: str = "") -> int:
    """``steps`` as an int, or a :class:`StudyArgumentError`: a whole number (not a bool),
    at least ``minimum`` (``why`` says what for)."""
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < minimum:
        raise StudyArgumentError(f"`steps` = {steps!r} must be a whole number, at least "
                                 f"{minimum}{why}", "steps")
    return int(steps)


def check_max_seconds(max_seconds: float | None) -> None:
    """Raise :class:`StudyArgumentError` unless ``max_seconds`` is None or positive."""
    if max_seconds is None:
        return
    if (isinstance(max_seconds, bool) or not isinstance(max_seconds, int | float)
            or not max_seconds > 0):
        raise StudyArgumentError(f"`max_seconds` = {max_seconds!r} must be a positive number "
                                 "of seconds", "max_seconds")
