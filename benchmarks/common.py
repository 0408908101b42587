"""What the benchmarks share: timing, the machine they ran on, and the Speed page's tables.

Every benchmark module has ``SIZES`` (``"smoke"``, the smallest, run by the
tests; ``"full"``, for the Speed page), ``measure(size) -> dict`` and
``table(result) -> str`` (the markdown it puts in the Speed page). ``python -m
benchmarks.run`` measures them all at full size, stores the results in
``benchmarks/results.json`` and writes each table into the Speed page (``docs/benchmarks.md``) between
``<!-- bench:NAME -->`` and ``<!-- end -->``: the page's numbers are always
the output of that command.
"""

from __future__ import annotations

import os
import platform
import re
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
#: The shared corpus of real drawings (../shared/corpus), read where it is and never copied.
CORPUS = Path(os.environ.get("SVGSHADE_CORPUS", ROOT.parent / "shared" / "corpus"))
#: The documentation page the benchmarks' tables live in (the site's "Speed").
SPEED_PAGE = ROOT / "docs" / "benchmarks.md"
RESULTS = Path(__file__).resolve().parent / "results.json"


def lobed_ring(vertices: int, cx: float = 0.0, cy: float = 0.0, radius: float = 45.0) -> np.ndarray:
    """A five-lobed blob's outline, (vertices, 2): the studio's and the surface's benchmark shape."""
    t = 2 * np.pi * np.arange(vertices) / vertices
    r = radius * (1 + 0.12 * np.sin(5 * t))
    return np.c_[cx + r * np.cos(t), cy + r * np.sin(t)]


def best_of(fn: Callable[[], Any], repeat: int) -> float:
    """The fastest of ``repeat`` runs of ``fn``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def best_of_each(fns: dict[str, Callable[[], Any]], repeat: int) -> dict[str, float]:
    """The fastest of ``repeat`` runs of each of ``fns``, in seconds, by name: each run once
    first (unmeasured, so the first named does not pay for what all of them warm), then
    their runs interleaved, so a slow spell of the machine falls on all of them alike."""
    for fn in fns.values():
        fn()
    times: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            start = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - start)
    return {name: min(found) for name, found in times.items()}


def machine() -> dict[str, Any]:
    """What the numbers were measured on."""
    cpu = platform.processor() or platform.machine()
    try:
        names = [line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                 if line.startswith("model name")]  # fmt: skip
        cpu = names[0] if names else cpu
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version()}


def main_of(measure: Callable[[str], dict[str, Any]], table: Callable[[dict[str, Any]], str]) -> int:
    """A benchmark run on its own: measure at full size and print its table."""
    print(table(measure("full")))
    return 0


def measured_on(result: dict[str, Any]) -> str:
    """The line above a Speed table: by what command, where, when and how its numbers were
    measured (results stored before commands and days were: by ``make bench``, no day)."""
    m = result["machine"]
    day = f", on {result['date']}" if "date" in result else ""
    how = f"; best of {result['repeat']} runs each" if "repeat" in result else ""
    by = result.get("by", "make bench")
    return f"Measured by `{by}` on {m['cpu']}, {m['cores']} cores, Python {m['python']}{day}{how}."


def marked_section(text: str, name: str) -> re.Match[str] | None:
    """The Speed page's section for benchmark ``name``, between its markers."""
    return re.search(rf"(<!-- bench:{re.escape(name)} -->\n)(.*?)(<!-- end -->)", text, flags=re.S)


def with_section(text: str, name: str, body: str) -> str:
    """``text`` with benchmark ``name``'s section replaced by ``body``."""
    found = marked_section(text, name)
    if found is None:
        raise ValueError(f"{SPEED_PAGE.name} has no <!-- bench:{name} --> ... <!-- end --> section")
    return text[: found.start(2)] + body.rstrip("\n") + "\n" + text[found.end(2) :]
