"""Stopping a study on request: the signal flag and the time budget (solve.interrupt)."""

import pytest

from scaledskin.solve import interrupt
from scaledskin.solve.interrupt import (
    clear_stop,
    exempt_from_budget,
    request_stop,
    stop_reason,
    time_budget,
)


def test_no_request_no_reason():
    clear_stop()
    assert stop_reason() is None


def test_a_signal_request_is_a_reason_until_cleared():
    clear_stop()
    assert request_stop() is False  # the first request
    assert request_stop() is True  # asked already: the handler stops at once
    assert stop_reason() == "stopped by a signal"
    clear_stop()
    assert stop_reason() is None


class FakeClock:
    """``time.monotonic`` as the budget reads it, moved by hand: no test waits on, or
    races, the wall clock."""

    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


@pytest.fixture
def clock(monkeypatch):
    fake = FakeClock()
    monkeypatch.setattr(interrupt.time, "monotonic", fake)
    return fake


def test_a_budget_is_spent_after_its_seconds_and_only_inside_its_block(clock):
    clear_stop()
    with time_budget(0.05):
        clock.now += 0.049
        assert stop_reason() is None
        clock.now += 0.002
        assert stop_reason() == "time budget of 0.05 s spent"
    assert stop_reason() is None


def test_nested_budgets_keep_the_earlier_deadline(clock):
    with time_budget(0.01):
        with time_budget(100.0):
            clock.now += 0.02
            assert "0.01 s" in stop_reason()
        with time_budget(0.001):  # an inner, earlier deadline wins
            clock.now += 0.0005
            assert stop_reason() == "time budget of 0.01 s spent"


def test_an_exempt_block_ignores_the_budget_but_not_a_signal(clock):
    clear_stop()
    with time_budget(0.001):
        clock.now += 0.01
        assert stop_reason() is not None
        with exempt_from_budget():
            assert stop_reason() is None
            request_stop()
            assert stop_reason() == "stopped by a signal"
    clear_stop()


def test_signals_stop_turns_sigint_into_a_request_and_restores_the_handler():
    import os
    import signal

    from scaledskin.solve.interrupt import signalled, signals_stop

    before = signal.getsignal(signal.SIGINT)  # another test's command may have set one
    request_stop()  # a stop asked before the block is forgotten by it
    try:
        with signals_stop():
            assert not signalled()
            os.kill(os.getpid(), signal.SIGINT)
            assert signalled()  # no KeyboardInterrupt: a flag
            with pytest.raises(KeyboardInterrupt):
                os.kill(os.getpid(), signal.SIGINT)  # the second: at once
        assert signal.getsignal(signal.SIGINT) is before
        assert not signalled()  # answered by the block's owner: the next study runs
    finally:
        clear_stop()  # a stop left set would end every later study in this process


@pytest.mark.parametrize("seconds", [0, -1.0, float("nan"), "10"])
def test_a_budget_must_be_a_positive_number(seconds):
    with pytest.raises(ValueError, match="max_seconds"), time_budget(seconds):
        pass
