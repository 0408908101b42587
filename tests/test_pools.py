"""svgshade.apps.pools: what an interrupted pool's own thread may say at the end."""

from __future__ import annotations

import threading
from concurrent.futures import InvalidStateError

import pytest

from svgshade.apps import pools


@pytest.fixture
def excepthook():
    """threading.excepthook as it was, put back after the test."""
    previous = threading.excepthook
    yield
    threading.excepthook = previous


def _raised_in_a_thread(function) -> None:
    thread = threading.Thread(target=function)
    thread.start()
    thread.join()


def test_a_stopped_pool_thread_marking_cancelled_tasks_broken_prints_nothing(excepthook):
    """CPython 3.11's pool thread, finding its workers gone, raises InvalidStateError on each
    task cancelled meanwhile (from its terminate_broken); once a pool is stopped on an
    interruption, that is not passed on to be printed, and every other thread's exception is."""
    passed_on: list[str] = []
    threading.excepthook = lambda args: passed_on.append(str(args.exc_value))

    def terminate_broken() -> None:  # as CPython's pool thread names it
        raise InvalidStateError("CANCELLED: <Future state=cancelled>")

    def elsewhere() -> None:
        raise InvalidStateError("a future set twice by our own code")

    pools._quiet_about_cancelled_tasks()
    _raised_in_a_thread(terminate_broken)
    _raised_in_a_thread(elsewhere)
    assert passed_on == ["a future set twice by our own code"]
