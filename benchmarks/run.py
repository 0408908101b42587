"""Run every benchmark at full size; store the results and write their README tables.

Run: ``make bench`` (or ``python -m benchmarks.run``). ``--smoke`` runs them at
their smallest size and prints the tables without writing anything.
"""

from __future__ import annotations

import argparse
import json
import sys
from types import ModuleType

from . import bench_job, bench_shade, bench_startup, bench_studio, bench_sweep, bench_track, bench_visible, bench_whole
from .common import README, RESULTS, machine, with_section

BENCHMARKS: dict[str, ModuleType] = {
    "shade": bench_shade,
    "job": bench_job,
    "startup": bench_startup,
    "visible": bench_visible,
    "whole": bench_whole,
    "track": bench_track,
    "sweep": bench_sweep,
    "studio": bench_studio,
}


def tables(results: dict[str, dict[str, object]]) -> dict[str, str]:
    """Each benchmark's README table, from stored results."""
    return {name: module.table(results[name]) for name, module in BENCHMARKS.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--smoke", action="store_true", help="smallest sizes; print only")
    args = parser.parse_args(argv)
    size = "smoke" if args.smoke else "full"
    results: dict[str, dict[str, object]] = {"machine": machine()}
    for name, module in BENCHMARKS.items():
        print(f"benchmark {name} ({size})...", file=sys.stderr, flush=True)
        results[name] = module.measure(size)
    for name, text in tables(results).items():
        print(f"## {name}\n{text}")
    if not args.smoke:
        RESULTS.write_text(json.dumps(results, indent=2) + "\n")
        readme = README.read_text()
        for name, text in tables(results).items():
            readme = with_section(readme, name, text)
        README.write_text(readme)
        print(f"wrote {RESULTS.name} and the README's tables", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
