"""The ``svgshade`` console script: stop quietly if interrupted while starting up or ending.

Importing numpy, shapely and svgelements takes a moment; a Ctrl-C or SIGTERM
then would print a traceback from deep inside an import. Until the real
``main`` takes over the signals, one ends the process at once, quietly
(nothing has been read or written yet); and again once it has handed them
back, while the interpreter tears down (everything has been written): a
signal's default action there would kill the process with what it printed
still in its buffers, and no exit status of its own.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys


def _quiet_exit(signum: int, frame: object) -> None:
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, RuntimeError, ValueError):  # closed, or the signal came mid-write
            stream.flush()
    os._exit(128 + signum)


def main() -> int:
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _quiet_exit)
    from .main import main as run  # the heavy imports

    return run(sys.argv[1:])  # which hands _quiet_exit back when it returns


if __name__ == "__main__":
    sys.exit(main())
