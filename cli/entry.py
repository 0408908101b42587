"""The ``svgshade`` console script: stop in one line if interrupted while starting or ending.

Importing numpy, shapely and svgelements takes a moment; a Ctrl-C, a SIGTERM or a hang-up
then would print a traceback from deep inside an import. Until the real
``main`` takes over the signals, one ends the process at once with one line
saying nothing was read or written yet; and again once it has handed them
back, while the interpreter tears down, saying everything was written: a
signal's default action there would kill the process with what it printed
still in its buffers, and no exit status of its own.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys

#: Where the command is when a signal comes before or after its own handlers: what the one
#: line says.
_PHASE = {"now": "starting"}
#: The signals that stop a run, and what the one line calls each: a closed terminal hangs up,
#: and is a stop like any other (its default action would kill the process with no cleanup).
STOPPED_BY: dict[int, str] = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated", signal.SIGHUP: "hung up"}
_LINES = {
    "starting": "before it started; nothing was read or written",
    "finished": "as it finished; everything was written",
}


def _quiet_exit(signum: int, frame: object) -> None:
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, RuntimeError, ValueError):  # closed, or the signal came mid-write
            stream.flush()
    what = STOPPED_BY.get(signum, "interrupted")
    with contextlib.suppress(OSError):  # one line, every time (a raw write: safe in a handler)
        os.write(2, f"svgshade: {what} {_LINES[_PHASE['now']]}\n".encode())
    os._exit(128 + signum)


def main() -> int:
    for s in STOPPED_BY:
        signal.signal(s, _quiet_exit)
    from .main import main as run  # the heavy imports

    try:
        return run(sys.argv[1:])  # which hands _quiet_exit back when it returns
    finally:
        _PHASE["now"] = "finished"


if __name__ == "__main__":
    sys.exit(main())
