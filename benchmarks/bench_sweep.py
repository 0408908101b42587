"""A light sweep: 8 suns x 24 frames of the bundled animation, serial, on 2 processes and on
a local Dask cluster of 2 worker processes (started before the clock, as a cluster is).

The 24 frames are the bundled 12 twice over. Tracking (reading every frame and carrying the
shade through them) is done once, in the caller; each task (up to 8 lights, 3 frames) shades
its frames from the tracked seeds. Every run starts cold: a new pool, empty frame caches. The
aim: at least 1.7x faster than serial on this 2-core machine.

Each executor's *ceiling* is measured beside it, with no svgshade in it: the serial sweep's
time cut into as many equal tasks as the sweep sends, each a busy loop of pure Python
(``sum(range(n))``), all sent at once; the ceiling is their time one after another over their
time on the executor. It is the most any sweep of that many tasks could gain there (nothing
sequential, tasks of equal length, nothing to send back): what the executor itself costs.

Run: ``make bench`` (all benchmarks, into the README) or ``python -m benchmarks.bench_sweep``.
"""

from __future__ import annotations

import itertools
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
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


@dataclass(frozen=True)
class BusyTasks:
    """``count`` tasks of pure Python busy work, each about ``seconds`` long here."""

    count: int
    loops: int  # sum(range(loops)) takes about the task's seconds

    @classmethod
    def lasting(cls, seconds: float, count: int) -> BusyTasks:
        loops = 200_000
        start = time.perf_counter()
        sum(range(loops))
        return cls(count, max(1, round(loops * seconds / (time.perf_counter() - start))))

    def serial(self) -> None:
        for _ in range(self.count):
            sum(range(self.loops))

    def on(self, executor: Executor) -> None:
        futures = [executor.submit(sum, range(self.loops)) for _ in range(self.count)]
        for future in as_completed(futures):
            future.result()

    def ceiling(self, executor_run: Callable[[Callable[[Executor], None]], None], repeat: int) -> float:
        """Serial time over time on the executor that ``executor_run`` hands the tasks to."""
        return best_of(self.serial, repeat) / best_of(lambda: executor_run(self.on), repeat)


def measure(size: str) -> dict[str, Any]:
    count, frames, with_dask, repeat = SIZES[size]
    lights = sun_variations([i * 360 / count for i in range(count)], [35])
    with tempfile.TemporaryDirectory() as tmp:
        job = load_job(_job(Path(tmp), frames))
        runs = itertools.count()
        tasks: list[int] = []

        def run(executor: Executor | None = None) -> None:
            def counted(done: int, count: int) -> None:
                tasks[:] = [count]

            sweep(job, lights, executor, output=Path(tmp) / f"run{next(runs)}", progress=counted)

        def serial() -> None:
            _forget_frames()
            run()

        def on_new_pool(work: Callable[[Executor], None]) -> None:
            with ProcessPoolExecutor(2) as pool:  # new workers: the pool starts in the clock
                work(pool)

        def pooled() -> None:
            _forget_frames()  # the workers are forked from this process, with new caches
            on_new_pool(run)

        serial_s = best_of(serial, repeat)
        busy = BusyTasks.lasting(serial_s / tasks[0], tasks[0])
        result = {
            "serial_s": serial_s,
            "tasks": tasks[0],
            "pool_s": best_of(pooled, repeat),
            "pool_ceiling": busy.ceiling(on_new_pool, repeat),
            "dask_s": None,
            "dask_ceiling": None,
        }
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

                def on_cluster(work: Callable[[Executor], None]) -> None:
                    work(client.get_executor(pure=False))

                result["dask_s"] = best_of(on_dask, repeat)
                result["dask_ceiling"] = busy.ceiling(on_cluster, repeat)
    return {"machine": machine(), "lights": count, "frames": frames, "repeat": repeat, **result}


def table(result: dict[str, Any]) -> str:
    """The README's lines on a sweep's speed."""

    def row(name: str, seconds: float | None, ceiling: float | None = None) -> str:
        if seconds is None:
            return f"| {name} | not measured | | |"
        most = f"{ceiling:.2f}x" if ceiling else "1.00x"
        return f"| {name} | {seconds:.2f} s | {result['serial_s'] / seconds:.2f}x | {most} |"

    speedups = [result["serial_s"] / s for s in (result["pool_s"], result["dask_s"]) if s]
    verdict = "met" if speedups and min(speedups) >= AIM else "**not met** (see below)"
    return "\n".join(
        [
            measured_on(result),
            "",
            f"{result['lights']} suns x {result['frames']} frames, {result['tasks']} tasks; "
            f"the aim of {AIM}x is {verdict}.",
            "",
            "| run | time | speed-up | the executor's ceiling |",
            "| --- | ---: | ---: | ---: |",
            row("serial", result["serial_s"]),
            row("`--workers 2` (process pool)", result["pool_s"], result["pool_ceiling"]),
            row("local Dask cluster, 2 worker processes", result["dask_s"], result["dask_ceiling"]),
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
