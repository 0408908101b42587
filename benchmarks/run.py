"""Run every benchmark at full size; store the results and write their tables into docs/benchmarks.md.

Run: ``make bench`` (or ``python -m benchmarks.run``). ``--smoke`` runs them at
their smallest size and prints the tables without writing anything. ``--update NAME``
measures only that benchmark (repeatable), after a change to it or to what it measures, and
rewrites its results and table, the others as stored: each table names the command,
machine and day of its numbers.

Each benchmark runs in a process of its own, as a command would: one benchmark's imports and
heap would otherwise weigh on the next (a sweep's pool forks its workers from this process,
and after the others it is half as big again, which cost the sweep a tenth of its speed-up).
"""

from __future__ import annotations

import argparse
import datetime
import json
import subprocess
import sys
from types import ModuleType

from . import (
    bench_cast,
    bench_job,
    bench_shade,
    bench_startup,
    bench_studio,
    bench_surface,
    bench_sweep,
    bench_track,
    bench_visible,
    bench_whole,
)
from .common import RESULTS, SPEED_PAGE, machine, with_section

BENCHMARKS: dict[str, ModuleType] = {
    "shade": bench_shade,
    "job": bench_job,
    "startup": bench_startup,
    "visible": bench_visible,
    "whole": bench_whole,
    "surface": bench_surface,
    "track": bench_track,
    "sweep": bench_sweep,
    "studio": bench_studio,
    "cast": bench_cast,
}


def tables(results: dict[str, dict[str, object]]) -> dict[str, str]:
    """Each benchmark's table, from stored results."""
    return {name: module.table(results[name]) for name, module in BENCHMARKS.items()}


def measured_apart(name: str, size: str) -> dict[str, object]:
    """Benchmark ``name``'s measurement, made in a new Python process."""
    args = [sys.executable, "-m", "benchmarks.run", "--only", name, "--size", size]
    done = subprocess.run(args, stdout=subprocess.PIPE, check=True, text=True)
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])  # after anything it printed
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--smoke", action="store_true", help="smallest sizes; print only")
    parser.add_argument("--only", choices=BENCHMARKS, help="measure this one here and print its result as JSON")
    parser.add_argument("--size", choices=("smoke", "full"), default="full", help="with --only")
    parser.add_argument(
        "--update", choices=BENCHMARKS, action="append", help="measure only this one (repeatable) and rewrite its table"
    )
    args = parser.parse_args(argv)
    if args.only:
        print(json.dumps(BENCHMARKS[args.only].measure(args.size)))
        return 0
    size = "smoke" if args.smoke else "full"
    if args.update:
        results = json.loads(RESULTS.read_text())
        names = list(dict.fromkeys(args.update))
        by = " ".join(["python -m benchmarks.run", *(f"--update {n}" for n in names)])
    else:
        results, names, by = {"machine": machine()}, list(BENCHMARKS), "make bench"
    for name in names:
        print(f"benchmark {name} ({size})...", file=sys.stderr, flush=True)
        results[name] = measured_apart(name, size) | {"by": by, "date": datetime.date.today().isoformat()}
    for name, text in tables(results).items():
        if name in names:
            print(f"## {name}\n{text}")
    if not args.smoke:
        RESULTS.write_text(json.dumps(results, indent=2) + "\n")
        readme = SPEED_PAGE.read_text()
        for name, text in tables(results).items():
            readme = with_section(readme, name, text)
        SPEED_PAGE.write_text(readme)
        print(f"wrote {RESULTS.name} and the tables of {SPEED_PAGE.name}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
