"""A light sweep: 8 suns x 24 frames of the bundled animation, serial, on 2 processes and on
a local Dask cluster of 2 worker processes (started before the clock, as a cluster is, and
given one sweep before it).

The 24 frames are the bundled 12 twice over. Tracking (reading every frame and carrying the
shade through them) is done once, in the caller; each task (up to 8 lights, 3 frames) shades
its frames from the tracked seeds. Every run starts cold: a new pool, empty frame caches. The
aim: at least 1.7x faster than serial on this 2-core machine.

Beside it, a real animation: the corpus's Lottie "funky chicken" (``lottie-funky-chicken``, 32
frames exported from airbnb/lottie-android's snapshot assets, Apache-2.0; read from
``../shared/corpus``, never copied here), six shades clicked on frame 1, under the same suns,
best of :data:`CHICKEN_RUNS` (a run takes seconds): its frames cost twenty times the bundled
ones to shade, so there the executors' own costs weigh little.

Each executor's *ceiling* is measured beside it, with no svgshade in it: the serial sweep's
time cut into as many equal tasks as the sweep sends, each a busy loop of pure Python
(``sum(range(n))``), all sent at once; the ceiling is their time one after another over their
time on the executor. It is the most any sweep of that many tasks could gain there (nothing
sequential, tasks of equal length, nothing to send back): what the executor itself costs.

The runs are taken in rounds, each of every kind (serial, pool, busy tasks, a new Dask
cluster's): a speed-up is the best of one kind over the best of another, with the same ratio
round by round beside it. This shared machine's Python slows by up to half, for seconds or
minutes at a time, and one kind's runs all taken before another's would compare two machines.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_sweep``.
"""

from __future__ import annotations

import contextlib
import itertools
import shutil
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Any

from svgshade.animation.job import Job, load_job
from svgshade.apps.variations import Variation, sun_variations, sweep, worker_frames

from .common import CORPUS, machine, main_of, measured_on

SIZES = {"smoke": (2, 4, False, 1), "full": (8, 24, True, 8)}  # lights, frames, with Dask and the corpus, rounds
AIM = 1.7
#: The corpus animation and a click on frame 1 inside each of six parts (its body, wings,
#: lenses and hair), as tests/test_tracking.py has them.
CHICKEN = "lottie-funky-chicken"
CHICKEN_RUNS = 2  # a run takes seconds
CHICKEN_CLICKS = {
    "body": (313.5, 392.5), "left_wing": (149.6, 349.0), "right_wing": (409.0, 315.2),
    "left_lens": (255.5, 295.5), "right_lens": (348.8, 282.7), "hair": (179.0, 149.5),
}  # fmt: skip


def _job(folder: Path, frames: int) -> Path:
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled:
        originals = sorted((bundled / "frames").glob("*.svg"))
        (folder / "frames").mkdir()
        for i in range(frames):
            shutil.copy(originals[i % len(originals)], folder / "frames" / f"ball_{i + 1:02d}.svg")
        shutil.copy(bundled / "job.yaml", folder / "job.yaml")
    return folder / "job.yaml"


def _chicken_job(folder: Path) -> Path | None:
    """The corpus animation's job in ``folder``, or ``None`` without the corpus."""
    source = CORPUS / CHICKEN
    if not source.is_dir():
        return None
    shutil.copytree(source, folder / "chicken", ignore=shutil.ignore_patterns("*.txt"))
    seeds = "".join(
        f"  - {{name: {n}, seeds: [{{frame: 1, at: [{x}, {y}]}}]}}\n" for n, (x, y) in CHICKEN_CLICKS.items()
    )
    job = folder / "chicken.yaml"
    job.write_text(
        f"frames: chicken/*.svg\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\nshades:\n{seeds}"
    )
    return job


def _forget_frames() -> None:
    """Empty this worker process's frame cache: every run starts cold, as a new sweep would."""
    worker_frames().clear()


def _busy(loops: int) -> int:
    """A task of pure CPU: ``sum(range(loops))`` (module level, so a process pool can send it)."""
    return sum(range(loops))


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
            _busy(self.loops)

    def on(self, executor: Executor | None) -> None:
        assert executor is not None
        futures = [executor.submit(_busy, self.loops) for _ in range(self.count)]
        for future in as_completed(futures):
            future.result()


@dataclass
class _Sweeps:
    """Sweeps of jobs under ``lights``, each into a new folder; ``tasks`` the last one sent."""

    folder: Path
    lights: list[Variation]
    runs: itertools.count[int] = field(default_factory=itertools.count)
    tasks: int = 0

    def of(self, job: Job) -> Work:
        def work(executor: Executor | None) -> None:
            sweep(job, self.lights, executor, output=self.folder / f"run{next(self.runs)}", progress=self._counted)

        return work

    def _counted(self, done: int, count: int) -> None:
        self.tasks = count


Work = Callable[[Executor | None], None]


def _serially(work: Work) -> None:
    _forget_frames()
    work(None)


def _on_new_pool(work: Work) -> None:
    _forget_frames()  # the workers are forked from this process, with new caches
    with ProcessPoolExecutor(2) as pool:  # new workers: the pool starts in the clock
        work(pool)


@contextlib.contextmanager
def _local_cluster() -> Iterator[None]:
    """A local Dask cluster of 2 worker processes, and its client the default one, set up
    as the README's commands: ``--preload`` (svgshade is imported when a worker starts, not
    by its first task) and :data:`svgshade.apps.cluster.SWEEP_CONFIG` (Dask's own clocks slowed).
    Started before the clock, and after the other runs (it idles at a cost to everything
    else on the machine)."""
    import dask
    import distributed

    from svgshade.apps.cluster import SWEEP_CONFIG

    options = {"n_workers": 2, "threads_per_worker": 1, "processes": True, "dashboard_address": None,
               "preload": ["svgshade.apps.variations"]}  # fmt: skip
    with (
        dask.config.set(SWEEP_CONFIG),
        distributed.LocalCluster(**options) as cluster,
        distributed.Client(cluster),
    ):
        yield


#: Tasks that do nothing, sent to measure what Dask itself costs a task.
DASK_NOOP_TASKS = 200


def _dask_cpu_a_task(count: int = DASK_NOOP_TASKS) -> float:
    """The CPU seconds Dask itself spends on one task that does nothing, over this process
    (the client, the local scheduler and the nannies) and its children (the workers)."""
    import distributed
    import psutil

    def cpu() -> float:
        here = psutil.Process()
        return sum(sum(p.cpu_times()[:2]) for p in [here, *here.children(recursive=True)])

    executor = distributed.get_client().get_executor(pure=False)
    before = cpu()
    for future in as_completed([executor.submit(int) for _ in range(count)]):
        future.result()
    return (cpu() - before) / count


def _on_cluster(work: Work) -> None:
    import distributed

    client = distributed.get_client()
    client.run(_forget_frames)
    work(client.get_executor(pure=False))


@dataclass
class _Times:
    """Each kind of run's times, in seconds, round after round."""

    seconds: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))

    def time(self, name: str, run: Callable[[], None]) -> None:
        start = time.perf_counter()
        run()
        self.seconds[name].append(time.perf_counter() - start)

    def best(self, name: str) -> float | None:
        """The fastest run of ``name``, or ``None`` if none ran."""
        return min(self.seconds[name]) if name in self.seconds else None

    def speedups(self, serial: str, parallel: str) -> list[float] | None:
        """Round by round, the ``serial`` run's time over the ``parallel`` one's (``None``
        if that did not run): two runs minutes apart would compare two machines."""
        if parallel not in self.seconds:
            return None
        return [a / b for a, b in zip(self.seconds[serial], self.seconds[parallel], strict=False)]


def measure(size: str) -> dict[str, Any]:
    count, frames, with_dask, repeat = SIZES[size]
    lights = sun_variations([i * 360 / count for i in range(count)], [35])
    times = _Times()
    dask_cpu_a_task: float | None = None
    with tempfile.TemporaryDirectory() as tmp:
        sweeps = _Sweeps(Path(tmp), lights)
        bundled = sweeps.of(load_job(_job(Path(tmp), frames)))
        _serially(bundled)  # not timed: this process's first shades (lazy imports, caches)
        times.time("serial", partial(_serially, bundled))
        tasks = sweeps.tasks
        busy = BusyTasks.lasting(times.seconds["serial"][0] / tasks, tasks)
        chicken_job = _chicken_job(Path(tmp)) if with_dask else None
        chicken_loaded = load_job(chicken_job) if chicken_job is not None else None
        chicken = sweeps.of(chicken_loaded) if chicken_loaded is not None else None
        # Rounds, each of every kind of run: this shared machine's Python slows by up to half,
        # for seconds or minutes at a time, and runs measured one kind after another would
        # compare one minute's machine with another's. The cluster is new each round, and only up
        # for its own runs: an idle cluster takes CPU from everything else.
        for round_ in range(repeat):
            if round_:
                times.time("serial", partial(_serially, bundled))
            times.time("pool", partial(_on_new_pool, bundled))
            times.time("busy serial", busy.serial)
            times.time("busy pool", partial(_on_new_pool, busy.on))
            chicken_round = chicken if round_ < CHICKEN_RUNS else None  # a chicken run takes seconds
            if chicken_round is not None:
                times.time("chicken serial", partial(_serially, chicken_round))
                times.time("chicken pool", partial(_on_new_pool, chicken_round))
            if with_dask:
                with _local_cluster():
                    _on_cluster(bundled)  # not timed: the new workers' first tasks
                    times.time("dask", partial(_on_cluster, bundled))
                    times.time("busy dask", partial(_on_cluster, busy.on))
                    if not round_:
                        dask_cpu_a_task = _dask_cpu_a_task()
                    if chicken_round is not None:
                        times.time("chicken dask", partial(_on_cluster, chicken_round))
    result: dict[str, Any] = {
        "serial_s": times.best("serial"),
        "tasks": tasks,
        "busy_serial_s": times.best("busy serial"),
        "busy_pool_s": times.best("busy pool"),
        "busy_dask_s": times.best("busy dask"),
        "pool_s": times.best("pool"),
        "pool_speedups": times.speedups("serial", "pool"),
        "pool_ceilings": times.speedups("busy serial", "busy pool"),
        "dask_s": times.best("dask"),
        "dask_speedups": times.speedups("serial", "dask"),
        "dask_ceilings": times.speedups("busy serial", "busy dask"),
        "dask_cpu_a_task_s": dask_cpu_a_task,
        "chicken": None,
    }
    if chicken_loaded is not None:
        result["chicken"] = {
            "frames": len(chicken_loaded.frames),
            "shades": len(chicken_loaded.shades),
            **{f"{kind}_s": times.best(f"chicken {kind}") for kind in ("serial", "pool", "dask")},
            **{f"{kind}_speedups": times.speedups("chicken serial", f"chicken {kind}") for kind in ("pool", "dask")},
        }
    return {"machine": machine(), "lights": count, "frames": frames, "repeat": repeat, **result}


def _speedup(serial: float | None, parallel: float | None) -> float | None:
    return None if serial is None or parallel is None else serial / parallel


def _rounds(values: list[float] | None) -> str:
    """The lowest and highest of a speed-up taken round by round."""
    return f"{min(values):.2f} to {max(values):.2f}" if values else ""


def table(result: dict[str, Any]) -> str:
    """The Speed page's lines on a sweep's speed: each run's best time; each speed-up and ceiling
    as the ratio of the best times, and round by round (its lowest and highest)."""

    def row(name: str, kind: str) -> str:
        seconds = result[f"{kind}_s"]
        if seconds is None:
            return f"| {name} | not measured | | | |"
        speedup = _speedup(result["serial_s"], seconds)
        ceiling = _speedup(result["busy_serial_s"], result[f"busy_{kind}_s"])
        return (
            f"| {name} | {seconds:.2f} s | {speedup:.2f}x | {_rounds(result[f'{kind}_speedups'])} "
            f"| {ceiling:.2f}x ({_rounds(result[f'{kind}_ceilings'])}) |"
        )

    speedups = [_speedup(result["serial_s"], result[f"{k}_s"]) for k in ("pool", "dask")]
    verdict = "met" if all(s is not None and s >= AIM for s in speedups) else "**not met** (see below)"
    return "\n".join(
        [
            measured_on(result),
            "",
            f"{result['lights']} suns x {result['frames']} frames, {result['tasks']} tasks, {result['repeat']} rounds; "
            f"the aim of {AIM}x is {verdict}.",
            "",
            "| run | best time | speed-up (best over best) | round by round | the executor's ceiling (rounds) |",
            "| --- | ---: | ---: | ---: | ---: |",
            f"| serial | {result['serial_s']:.2f} s | | | |",
            row("`--workers 2` (process pool)", "pool"),
            row("local Dask cluster, 2 worker processes", "dask"),
            "",
            _dask_cost(result),
            "",
            *_chicken_lines(result),
        ]
    )


def _dask_cost(result: dict[str, Any]) -> str:
    cost = result.get("dask_cpu_a_task_s")
    if cost is None:
        return "Dask's own cost a task: not measured."
    return (
        f"Dask's own cost a task here: {cost * 1e3:.1f} ms of CPU (client, scheduler and workers together, "
        f"over {DASK_NOOP_TASKS} tasks that do nothing)."
    )


def _chicken_lines(result: dict[str, Any]) -> list[str]:
    chicken = result.get("chicken")
    if not chicken:
        return [f"The corpus animation ({CHICKEN}): not measured (no ../shared/corpus here)."]

    def row(name: str, kind: str) -> str:
        seconds = chicken[f"{kind}_s"]
        speedup = chicken["serial_s"] / seconds
        return f"| {name} | {seconds:.1f} s | {speedup:.2f}x | {_rounds(chicken[f'{kind}_speedups'])} |"

    speedups = [chicken["serial_s"] / chicken[f"{k}_s"] for k in ("pool", "dask")]
    verdict = "met" if min(speedups) >= AIM else "not met"
    return [
        f"The corpus's Lottie chicken ({CHICKEN}), {chicken['frames']} frames, {chicken['shades']} shades, "
        f"under the same {result['lights']} suns, {CHICKEN_RUNS} rounds; the aim of {AIM}x is {verdict} here:",
        "",
        "| run | best time | speed-up (best over best) | round by round |",
        "| --- | ---: | ---: | ---: |",
        f"| serial | {chicken['serial_s']:.1f} s | | |",
        row("`--workers 2` (process pool)", "pool"),
        row("local Dask cluster, 2 worker processes", "dask"),
    ]


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
