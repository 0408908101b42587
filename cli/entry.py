"""The ``svgshade`` console script: stop quietly if interrupted while starting up.

Importing numpy, shapely and svgelements takes a moment; a Ctrl-C or SIGTERM
then would print a traceback from deep inside an import. Until the real
``main`` takes over the signals, one ends the process at once, quietly
(nothing has been read or written yet).
"""

from __future__ import annotations

import os
import signal
import sys


def _quiet_exit(signum: int, frame: object) -> None:
    os._exit(128 + signum)


def main() -> int:
    previous = {s: signal.signal(s, _quiet_exit) for s in (signal.SIGINT, signal.SIGTERM)}
    from .main import main as run  # the heavy imports

    for s, handler in previous.items():
        signal.signal(s, handler)
    return run(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
