"""``svgshade sweep``: one job's frames (or one drawing) under many lights, on every core."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from svgshade.errors import InputError
from svgshade.io.limits import DEFAULT_MAX_BYTES, MAX_VARIATIONS

from . import options
from .output import say, warn

if TYPE_CHECKING:
    from svgshade.animation.job import Job
    from svgshade.apps.variations import NamedPalette, Variation


def sweep(
    input: Annotated[Path, typer.Argument(metavar="JOB.yaml|IN.svg", help="A job file, or one drawing.")],
    output: Annotated[Path, typer.Option("--output", "-o", metavar="DIR", help="The folder for every light.")],
    seed: Annotated[
        list[str] | None, typer.Option("--seed", metavar="X,Y", help="For one drawing: a click. Repeatable.")
    ] = None,
    azimuth: Annotated[
        str | None,
        typer.Option("--azimuth", metavar="FROM:TO:STEP|A,B,...", help="Sun azimuths, degrees (with --elevation)."),
    ] = None,
    elevation: Annotated[
        str | None, typer.Option("--elevation", metavar="FROM:TO:STEP|A,B,...", help="Sun elevations, degrees.")
    ] = None,
    light: Annotated[
        list[str] | None, typer.Option("--light", metavar="X,Y,Z", help="A point light. Repeatable.")
    ] = None,
    palette: Annotated[
        list[Path] | None,
        typer.Option(
            "--palette",
            metavar="FILE.yaml",
            help="Also sweep palettes: every light in each palette's tone colours, into LIGHT-NAME folders "
            "(NAME: the file's stem). Repeatable.",
        ),
    ] = None,
    workers: Annotated[
        int | None, typer.Option("--workers", min=1, help="Processes (default: every core; 1: none).")
    ] = None,
    dask: Annotated[
        str | None,
        typer.Option(
            "--dask",
            metavar="tcp://HOST:8786",
            help="Run on a Dask cluster (default: $DASK_SCHEDULER_ADDRESS, if set).",
        ),
    ] = None,
    resume: Annotated[bool, typer.Option("--resume", help="Skip lights and frames already written.")] = False,
    sheet: Annotated[
        Path | None, typer.Option("--sheet", metavar="FILE.png", help="A sprite sheet: lights by frames.")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar, no warnings.")] = False,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
    limit: options.LimitSettings = None,
) -> None:
    """Shade a job's frames, or one drawing, under every light of a sweep, each into its own folder."""
    from concurrent.futures import Executor, ProcessPoolExecutor

    from svgshade.animation.preview import to_png_bytes
    from svgshade.apps.pools import started_pool, stop_pool
    from svgshade.apps.variations import default_workers, sprite_sheet, with_palettes
    from svgshade.apps.variations import sweep as run_sweep
    from svgshade.io.files import atomic_write

    if sheet is not None and sheet.suffix.lower() != ".png":
        raise typer.BadParameter("a sprite sheet is a .png file", param_hint="--sheet")
    job = _job(input, output, seed)
    lights = with_palettes(_variations(job, azimuth, elevation, light), _palettes(palette or []))
    if len(lights) > MAX_VARIATIONS:
        raise InputError(
            f"{len(lights):,} lights and palettes, over the {MAX_VARIATIONS:,} a sweep may have", "--palette"
        )
    address = dask or os.environ.get("DASK_SCHEDULER_ADDRESS") or None
    cluster = None
    executor: Executor | None = None
    if address is not None:
        from svgshade.apps.cluster import DaskExecutor

        cluster = DaskExecutor(address)
        executor = cluster.executor
    elif (workers or default_workers()) > 1:
        executor = started_pool(workers or default_workers())  # up while the frames are tracked
    warnings = None if quiet else warn
    interrupted = True  # until the sweep returns: an error, Ctrl-C or SIGTERM stops the workers
    try:
        with _bar(not quiet and sys.stderr.isatty()) as progress:
            result = run_sweep(
                job, lights, executor, output=output, resume=resume, warn=warnings,
                limits=options.limits(limit, max_bytes), progress=progress,
            )  # fmt: skip
        interrupted = False
    finally:
        if isinstance(executor, ProcessPoolExecutor):
            stop_pool(executor, interrupted)
        if cluster is not None:
            cluster.close()
    made = sum(len(paths) for paths in result.outputs.values())
    skipped = f", {result.skipped} outputs already there" if result.skipped else ""
    say(f"wrote {len(lights)} lights x {made // max(1, len(lights))} outputs to {output}/ and {result.index}{skipped}")
    if sheet is not None:
        atomic_write(sheet, to_png_bytes(sprite_sheet(result, job)), inputs=[job.source, *job.frames])
        say(f"sprite sheet: {sheet}")


@contextmanager
def _bar(shown: bool) -> Iterator[Callable[[int, int], None] | None]:
    """A progress bar on stderr (when ``shown``), updated as the sweep's tasks finish and
    taken down however the sweep ends."""
    if not shown:
        yield None
        return
    from rich.console import Console
    from rich.progress import Progress

    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task("shading lights", total=None)
        yield lambda done, total: progress.update(task, completed=done, total=total)


def _job(input: Path, output: Path, seeds: list[str] | None) -> Job:
    """The job: a job file, or one drawing with its --seed clicks."""
    from svgshade.animation.job import Job, ShadeJob, load_job
    from svgshade.light import Sun
    from svgshade.paint import SHADE_PAINT

    if input.suffix.lower() in (".yaml", ".yml"):
        if seeds:
            raise InputError("--seed is for one drawing; a job lists its own clicks", "--seed")
        return load_job(input, output)
    clicks = [options.click(text) for text in seeds or ()]
    shades = tuple(ShadeJob.of(f"shade-{i}", {1: at}, SHADE_PAINT) for i, at in enumerate(clicks, start=1))
    # The light the clicks are tracked under: one drawing has nothing to track.
    return Job.of_drawing(input, output, Sun(135.0, 40.0), shades=shades)


def _variations(job: Job, azimuth: str | None, elevation: str | None, lights: list[str] | None) -> list[Variation]:
    """The sweep's lights: from the command line when given there, else the job's."""
    from svgshade.apps.variations import Variation, sun_variations, variation_name
    from svgshade.light import PointLight

    chosen: list[Variation] = []
    if (azimuth is None) != (elevation is None):
        raise typer.BadParameter("give both --azimuth and --elevation", param_hint="--azimuth/--elevation")
    if azimuth is not None and elevation is not None:
        azimuths, elevations = _axis(azimuth, "--azimuth"), _axis(elevation, "--elevation")
        count = len(azimuths) * len(elevations) + len(lights or ())
        if count > MAX_VARIATIONS:  # refused before a light is made
            raise InputError(f"{count:,} lights, over the {MAX_VARIATIONS:,} a sweep may have", "--azimuth/--elevation")
        chosen += sun_variations(azimuths, elevations)
    if len(lights or ()) > MAX_VARIATIONS:
        raise InputError(f"{len(lights or ()):,} lights, over the {MAX_VARIATIONS:,} a sweep may have", "--light")
    for text in lights or ():
        point = PointLight(*options.numbers(text, 3, "--light"))
        chosen.append(Variation(variation_name(point), point))
    if chosen:
        return chosen
    if job.variations:
        return [Variation(name or variation_name(light), light) for name, light in job.variations]
    raise InputError("no lights to sweep: give --azimuth and --elevation, --light, or a job's variations:", job.source)


def _palettes(files: list[Path]) -> list[NamedPalette]:
    """The palettes ``--palette`` names, each named after its file's stem (one folder name each)."""
    from svgshade.animation.job import load_palette
    from svgshade.apps.variations import NamedPalette

    stems = [f.stem for f in files]
    twice = sorted({stem for stem in stems if stems.count(stem) > 1})
    if twice:
        raise typer.BadParameter(f"two palettes named {twice[0]!r}: each names its folders", param_hint="--palette")
    return [NamedPalette(f.stem, load_palette(f)) for f in files]


def _axis(text: str, hint: str) -> list[float]:
    """``FROM:TO:STEP`` or ``A,B,...``, of at most :data:`MAX_VARIATIONS` values."""
    if ":" in text:
        start, to, step = options.numbers(text.replace(":", ","), 3, hint)
        if step <= 0 or to < start or (to - start) / step >= MAX_VARIATIONS:
            raise typer.BadParameter(
                f"{hint} FROM:TO:STEP needs FROM <= TO, a positive STEP and at most {MAX_VARIATIONS:,} values",
                param_hint=hint,
            )
        count = int((to - start) / step + 1e-9) + 1
        return [start + i * step for i in range(count)]
    count = text.count(",") + 1
    if count > MAX_VARIATIONS:  # counted, not parsed: 10^8 values are refused at once
        raise InputError(f"{count:,} values, over the {MAX_VARIATIONS:,} a sweep may have", hint)
    return list(options.numbers(text, count, hint))
