"""A light sweep: 8 suns x 24 frames of the bundled animation, serial, on 2 processes and on
a local Dask cluster of 2 worker processes (started before the clock, as a cluster is).

The 24 frames are the bundled 12 twice over. Tracking (reading every frame and carrying the
shade through them) is done once, in the caller; each (light, 6 frames) task shades its
frames from the tracked seeds. The aim: at least 1.7x faster than serial on this 2-core
machine.

Run: ``make bench`` (all benchmarks, into the README) or ``python -m benchmarks.bench_sweep``.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from importlib import resources
from pathlib import Path
from typing import Any

from svgshade.job import load_job
from svgshade.variations import sun_variations, sweep

from .common import machine, main_of, measured_on

SIZES = {"smoke": (2, 4, False), "full": (8, 24, True)}  # lights, frames, with Dask
AIM = 1.7


def _job(folder: Path, frames: int) -> Path:
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled:
        originals = sorted((bundled / "frames").glob("*.svg"))
        (folder / "frames").mkdir()
        for i in range(frames):
            shutil.copy(originals[i % len(originals)], folder / "frames" / f"ball_{i + 1:02d}.svg")
        shutil.copy(bundled / "job.yaml", folder / "job.yaml")
    return folder / "job.yaml"


def measure(size: str) -> dict[str, Any]:
    count, frames, with_dask = SIZES[size]
    lights = sun_variations([i * 360 / count for i in range(count)], [35])
    with tempfile.TemporaryDirectory() as tmp:
        job = load_job(_job(Path(tmp), frames))
        start = time.perf_counter()
        sweep(job, lights, output=Path(tmp) / "serial")
        serial = time.perf_counter() - start
        with ProcessPoolExecutor(2) as pool:
            start = time.perf_counter()
            sweep(job, lights, pool, output=Path(tmp) / "pool")
            pooled = time.perf_counter() - start
        dask = None
        if with_dask:
            import distributed

            options = {"n_workers": 2, "threads_per_worker": 1, "processes": True, "dashboard_address": None}
            with distributed.LocalCluster(**options) as cluster, distributed.Client(cluster) as client:
                start = time.perf_counter()
                sweep(job, lights, client.get_executor(pure=False), output=Path(tmp) / "dask")
                dask = time.perf_counter() - start
    return {"machine": machine(), "lights": count, "frames": frames, "serial_s": serial, "pool_s": pooled,
            "dask_s": dask}  # fmt: skip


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
