"""Ending a study early on request: a signal (Ctrl-C, SIGTERM) or a time budget.

Both are flags that the path follower and the stability descent read between Newton
solves, never exceptions raised inside a compiled kernel (which would corrupt the call).
A stop ends the study with status ``interrupted`` and every state converged so far kept.

The signal flag is one per process (a signal handler's job: :func:`request_stop`); a time
budget is one per thread of execution (:func:`time_budget`, a context variable), so studies
run side by side in threads each keep their own.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["clear_stop", "exempt_from_budget", "request_stop", "signalled", "signals_stop",
           "stop_reason", "time_budget"]

_SIGNALLED = threading.Event()
#: (deadline on time.monotonic(), the budget in seconds as given) of the innermost budget
_DEADLINE: ContextVar[tuple[float, float] | None] = ContextVar("scaledskin_deadline",
                                                               default=None)


def request_stop() -> bool:
    """Ask every study running in this process to end at its next step, with status
    ``interrupted`` (a signal handler's job). Returns whether a stop had been asked already."""
    asked = _SIGNALLED.is_set()
    _SIGNALLED.set()
    return asked


def clear_stop() -> None:
    """Forget a stop request (before a new study: a stop ends every study until then)."""
    _SIGNALLED.clear()


def signalled() -> bool:
    """Whether a stop was asked (:func:`request_stop`) and not cleared since."""
    return _SIGNALLED.is_set()


@contextmanager
def signals_stop() -> Iterator[None]:
    """Within the block, SIGINT (Ctrl-C) and SIGTERM ask for a stop (:func:`request_stop`)
    instead of raising where they land (inside a compiled kernel, which corrupts the call:
    ``SystemError: ... returned a result with an exception set``); a second signal raises
    ``KeyboardInterrupt`` at once. The handlers before the block come back after it, and a
    stop asked before the block, or within it, is forgotten as it ends (the block's owner
    has answered it; a study run next is not stopped). Only the main thread can take
    signals: in any other thread the block changes nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        if request_stop():
            raise KeyboardInterrupt

    clear_stop()
    before = {sig: signal.signal(sig, handler) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, previous in before.items():
            signal.signal(sig, previous)
        clear_stop()


@contextmanager
def time_budget(seconds: float | None) -> Iterator[None]:
    """Within the block, studies end ``interrupted`` once ``seconds`` (wall clock) have
    passed. ``None`` adds no budget; nested budgets keep the earlier deadline.

    Parameters
    ----------
    seconds : float or None
        The budget, seconds (> 0).
    """
    if seconds is None:
        yield
        return
    if not (isinstance(seconds, int | float) and seconds > 0 and not math.isnan(seconds)):
        raise ValueError(f"max_seconds = {seconds!r}: give a positive number of seconds")
    deadline = (time.monotonic() + float(seconds), float(seconds))
    outer = _DEADLINE.get()
    token = _DEADLINE.set(deadline if outer is None or deadline[0] < outer[0] else outer)
    try:
        yield
    finally:
        _DEADLINE.reset(token)


@contextmanager
def exempt_from_budget() -> Iterator[None]:
    """Within the block no time budget applies (a signal still stops): for a small study
    whose result a larger one cannot do without."""
    token = _DEADLINE.set(None)
    try:
        yield
    finally:
        _DEADLINE.reset(token)


def stop_reason() -> str | None:
    """Why the running study should end now (``None``: it should not): a signal, or the
    time budget spent."""
    if _SIGNALLED.is_set():
        return "stopped by a signal"
    deadline = _DEADLINE.get()
    if deadline is not None and time.monotonic() >= deadline[0]:
        return f"time budget of {deadline[1]:g} s spent"
    return None
