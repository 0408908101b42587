"""Process pools whose workers are up from the start and quiet under signals.

A pool's workers are forked (or spawned) here, at once, with Ctrl-C and SIGTERM held: a
signal that lands in a fork raises in the middle of it (in an at-fork hook, with a
traceback) or leaves a worker the pool never registered, and the process then hangs at exit
joining it. Held, the signal arrives once the workers are up. Each worker takes SIGTERM's
default action (not the handler its fork inherited, which would raise in it and print a
traceback) and ignores Ctrl-C, which a terminal sends to the whole process group: stopping
the workers is the caller's to do. Used by ``svgshade sweep`` and the studio's relights.
"""

from __future__ import annotations

import signal
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from multiprocessing.context import BaseContext
from typing import Any

_HELD = {signal.SIGINT, signal.SIGTERM}


def started_pool(
    workers: int,
    *,
    context: BaseContext | None = None,
    initializer: Callable[..., None] | None = None,
    initargs: tuple[Any, ...] = (),
) -> ProcessPoolExecutor:
    """A pool of ``workers`` processes, every one started before this returns, each running
    ``initializer(*initargs)`` first (with fork, ``initargs`` are inherited, not pickled)."""
    signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
    try:
        pool = ProcessPoolExecutor(workers, mp_context=context, initializer=_quiet, initargs=(initializer, initargs))
        for started in [pool.submit(int) for _ in range(workers)]:
            started.result()
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _HELD)
    return pool


def _quiet(initializer: Callable[..., None] | None, initargs: tuple[Any, ...]) -> None:
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _HELD)  # held while the pool forked
    if initializer is not None:
        initializer(*initargs)
