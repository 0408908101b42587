"""How long the installed ``svgshade`` command takes to answer ``--version`` and ``--help``,
and to shade the bundled snowman from one click.

The CLI imports the library inside its commands, so neither loads numpy, shapely
or svgelements; the aim is ``--version`` in under 0.15 s. A shade loads them (not scipy,
which only a large drawing's background click and tracking between frames import).

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_startup``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from importlib import resources
from pathlib import Path
from typing import Any

from .common import best_of, machine, main_of, measured_on

COMMANDS: tuple[list[str], ...] = (["--version"], ["--help"], ["shade", "--help"])
#: A real command: one shade of the bundled drawing, written to OUT.
SHADE = ["shade", "snowman.svg", "--sun", "135,35", "--seed", "120,60", "-o", "OUT.svg"]
REPEAT = {"smoke": 1, "full": 7}
AIM_S = 0.15


def _svgshade() -> str:
    beside = Path(sys.executable).with_name("svgshade")
    return str(beside) if beside.exists() else shutil.which("svgshade") or "svgshade"


def measure(size: str) -> dict[str, Any]:
    """Best-of wall times of each command, run as a new process."""
    exe = _svgshade()

    def timed(args: list[str]) -> float:
        return best_of(lambda: subprocess.run([exe, *args], capture_output=True, check=True), REPEAT[size])

    times = {" ".join(args): timed(args) for args in COMMANDS}
    with tempfile.TemporaryDirectory() as tmp, resources.as_file(resources.files("svgshade") / "data") as data:
        named = {"snowman.svg": str(data / "snowman.svg"), "OUT.svg": str(Path(tmp) / "out.svg")}
        times[" ".join(SHADE)] = timed([named.get(arg, arg) for arg in SHADE])
    return {"machine": machine(), "repeat": REPEAT[size], "seconds": times}


def table(result: dict[str, Any]) -> str:
    """The Speed page's table of start-up times."""
    lines = [
        measured_on(result),
        "",
        "| command | wall time |",
        "| --- | ---: |",
    ]
    lines += [f"| `svgshade {command}` | {seconds:.3f} s |" for command, seconds in result["seconds"].items()]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
