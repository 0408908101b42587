"""Process pools whose workers are up from the start and quiet under signals.

A pool's workers are forked (or spawned) here, at once, with Ctrl-C and SIGTERM held: a
signal that lands in a fork raises in the middle of it (in an at-fork hook, with a
traceback) or leaves a worker the pool never registered, and the process then hangs at exit
joining it. Held, the signal arrives once the workers are up. Each worker takes SIGTERM's
default action (not the handler its fork inherited, which would raise in it and print a
traceback) and ignores Ctrl-C, which a terminal sends to the whole process group: stopping
the workers is the caller's to do (:func:`stop_pool`). Used by ``svgshade sweep`` and the
studio's relights.
"""

from __future__ import annotations

import multiprocessing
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


def stop_pool(pool: ProcessPoolExecutor, interrupted: bool) -> None:
    """Shut ``pool`` down: waiting for its workers when the work ended; when it was
    interrupted (an error, Ctrl-C, SIGTERM), cancelling what has not started and terminating
    every worker this process started, so that the command ends at once.

    A worker terminated while it sends a result leaves the pool's result pipe holding part
    of a message. The pool's thread then waits in ``recv()`` for the rest forever: this
    process holds the pipe's writing end too, so the read never sees the end of the pipe,
    and at exit Python joins that thread: the command said it was stopped and never ended
    (seen in CI under load, once a sweep's results outgrew the 64 kB pipe). Closing this
    process's writing end, once the workers are gone, ends the read: the pool counts itself
    broken and its thread ends. The queue is CPython's own (``_result_queue``, as in 3.11),
    read before ``shutdown`` drops it; where it is not, the close is skipped.
    """
    results = getattr(pool, "_result_queue", None)
    pool.shutdown(wait=not interrupted, cancel_futures=True)
    if not interrupted:
        return
    children = multiprocessing.active_children()
    for child in children:
        child.terminate()
    for child in children:
        child.join(timeout=10)
        if child.is_alive():
            child.kill()
    writer = getattr(results, "_writer", None)
    if writer is not None:
        writer.close()
