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
import threading
import traceback
from collections.abc import Callable
from concurrent.futures import InvalidStateError, ProcessPoolExecutor
from multiprocessing.context import BaseContext
from typing import Any

from ..io.files import STOP_SIGNALS

_HELD = set(STOP_SIGNALS)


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
    signal.signal(signal.SIGHUP, signal.SIG_DFL)  # a closed terminal's hang-up ends a worker too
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
    broken and its thread ends. The other way round, the thread that feeds tasks to the
    workers can be left writing a task (a sweep's carry their frames, tens of kilobytes)
    into a full pipe nobody reads any more, and at exit multiprocessing joins that thread
    (seen once in 200 stopped sweeps): the task queue is told not to be joined (its
    ``cancel_join_thread``), which loses only tasks no worker will run. (Closing that pipe's
    reading end instead races with the pool's own thread, which closes it too: a file
    descriptor closed twice.) Both queues and the thread are CPython's (``_result_queue``,
    ``_call_queue``, ``_executor_manager_thread``, as in 3.11), read before ``shutdown`` drops
    them; where they are not, this is skipped.
    """
    results, calls = getattr(pool, "_result_queue", None), getattr(pool, "_call_queue", None)
    thread = getattr(pool, "_executor_manager_thread", None)
    if interrupted:
        _quiet_about_cancelled_tasks()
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
    if calls is not None and hasattr(calls, "cancel_join_thread"):
        calls.cancel_join_thread()
    if thread is not None:
        # Let the pool's thread, now free, wind down here rather than while Python exits:
        # there, 3.11 wakes it through a pipe it may be closing (a write on a closed file).
        thread.join(timeout=10)


def _quiet_about_cancelled_tasks() -> None:
    """Keep the pool's thread from printing a traceback when it finds its workers gone.

    CPython 3.11's pool then marks every task it still holds broken, the cancelled ones too,
    and ``set_exception`` on a cancelled future raises ``InvalidStateError`` in that thread
    (later versions catch it there): the traceback would follow the command's one line.
    """
    previous = threading.excepthook

    def hook(args: threading.ExceptHookArgs) -> None:
        frames = traceback.extract_tb(args.exc_traceback) if args.exc_traceback is not None else []
        if args.exc_type is InvalidStateError and any(f.name == "terminate_broken" for f in frames):
            return
        previous(args)

    threading.excepthook = hook
