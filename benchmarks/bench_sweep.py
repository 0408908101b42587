"""A light sweep: 8 suns x 24 frames of the bundled animation, serial, on 2 processes and on
a local Dask cluster of 2 worker processes (started before the clock, as a cluster is).

The 24 frames are the bundled 12 twice over. Tracking (reading every frame and carrying the
shade through them) is done once, in the caller; each task (up to 8 lights, 3 frames) shades
its frames from the tracked seeds. Every run starts cold: a new pool, empty frame caches. The
aim: at least 1.7x faster than serial on this 2-core machine.

Run: ``make bench`` (all benchmarks, into the README) or ``python -m benchmarks.bench_sweep``.
"""

from __future__ import annotations

import itertools
import shutil
import sys
import tempfile
from concurrent.futures import Executor, ProcessPoolExecutor
from importlib import resources
from pathlib import Path
from typing import Any

from svgshade.job import load_job
from svgshade.variations import FRAMES, sun_variations, sweep

from .common import best_of, machine, main_of, measured_on

SIZES = {"smoke": (2, 4, False, 1), "full": (8, 24, True, 5)}  # lights, frames, with Dask, runs
AIM = 1.7


def _job(folder: Path, frames: int) -> Path:
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled:
        originals = sorted((bundled / "frames").glob("*.svg"))
        (folder / "frames").mkdir()
        for i in range(frames):
            shutil.copy(originals[i % len(originals)], folder / "frames" / f"ball_{i + 1:02d}.svg")
        shutil.copy(bundled / "job.yaml", folder / "job.yaml")
    return folder / "job.yaml"


def _forget_frames() -> None:
    """Empty this process's frame cache: every run starts cold, as a new sweep would."""
    FRAMES.clear()


def measure(size: str) -> dict[str, Any]:
    count, frames, with_dask, repeat = SIZES[size]
    lights = sun_variations([i * 360 / count for i in range(count)], [35])
    with tempfile.TemporaryDirectory() as tmp:
        job = load_job(_job(Path(tmp), frames))
        runs = itertools.count()

        def run(executor: Executor | None = None) -> None:
            sweep(job, lights, executor, output=Path(tmp) / f"run{next(runs)}")

        def serial() -> None:
            _forget_frames()
            run()

        def pooled() -> None:
            _forget_frames()  # the workers are forked from this process
            with ProcessPoolExecutor(2) as pool:  # new workers, new caches: the pool starts in the clock
                run(pool)

        result = {"serial_s": best_of(serial, repeat), "pool_s": best_of(pooled, repeat), "dask_s": None}
        if with_dask:
            import distributed

            # --preload, as the README's `dask worker` has it: svgshade is imported when a
            # worker starts, not by its first task. The cluster is started before the clock.
            options = {"n_workers": 2, "threads_per_worker": 1, "processes": True, "dashboard_address": None,
                       "preload": ["svgshade.variations"]}  # fmt: skip
            with distributed.LocalCluster(**options) as cluster, distributed.Client(cluster) as client:

                def on_dask() -> None:
                    client.run(_forget_frames)
                    run(client.get_executor(pure=False))

                result["dask_s"] = best_of(on_dask, repeat)
    return {"machine": machine(), "lights": count, "frames": frames, "repeat": repeat, **result}


def table(result: dict[str, Any]) -> str:
    """The README's lines on a sweep's speed."""

    def row(name: str, seconds: float | None) -> str:
        if seconds is None:
            return f"| {name} | not measured | |"
        return f"| {name} | {seconds:.2f} s | {result['serial_s'] / seconds:.2f}x |"

    speedups = [result["serial_s"] / s for s in (result["pool_s"], result["dask_s"]) if s]
    verdict = "met" if speedups and min(speedups) >= AIM else "**not met** (see below)"
    return "\n".join(
        [
            measured_on(result),
            "",
            f"{result['lights']} suns x {result['frames']} frames; the aim of {AIM}x is {verdict}.",
            "",
            "| run | time | speed-up |",
            "| --- | ---: | ---: |",
            row("serial", result["serial_s"]),
            row("`--workers 2` (process pool)", result["pool_s"]),
            row("local Dask cluster, 2 worker processes", result["dask_s"]),
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
