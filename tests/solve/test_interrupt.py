"""Stopping a study on request: the signal flag and the time budget (solve.interrupt)."""

import time

import pytest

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


def test_a_budget_is_spent_after_its_seconds_and_only_inside_its_block():
    clear_stop()
    with time_budget(0.05):
        assert stop_reason() is None
        time.sleep(0.06)
        assert stop_reason() == "time budget of 0.05 s spent"
    assert stop_reason() is None


def test_nested_budgets_keep_the_earlier_deadline():
    with time_budget(0.01):
        with time_budget(100.0):
            time.sleep(0.02)
            assert "0.01 s" in stop_reason()


def test_an_exempt_block_ignores_the_budget_but_not_a_signal():
    clear_stop()
    with time_budget(0.001):
        time.sleep(0.01)
        with exempt_from_budget():
            assert stop_reason() is None
            request_stop()
            assert stop_reason() == "stopped by a signal"
    clear_stop()


@pytest.mark.parametrize("seconds", [0, -1.0, float("nan"), "10"])
def test_a_budget_must_be_a_positive_number(seconds):
    with pytest.raises(ValueError, match="max_seconds"), time_budget(seconds):
        pass
