"""``svgshade run``: shade a whole animation from a job file."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from svgshade.errors import printable
from svgshade.io.limits import DEFAULT_MAX_BYTES

from . import options
from .output import say


def run(
    job_file: Annotated[Path, typer.Argument(metavar="JOB.yaml", help="The job file.")],
    output: Annotated[
        Path | None,
        typer.Option(
            "--output",
            "-o",
            metavar="DIR",
            help="Write here instead of the job's output folder (a job alone writes only inside its own folder).",
        ),
    ] = None,
    strict: Annotated[
        bool,
        typer.Option("--strict", help="Exit with status 3 if any shade or shadow is lost or uncertain in any frame."),
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar, no warnings.")] = False,
    preview: Annotated[
        bool, typer.Option("--preview", help="Also write a contact sheet and an animated GIF beside the frames.")
    ] = False,
    max_bytes: options.MaxBytes = DEFAULT_MAX_BYTES,
    limit: options.LimitSettings = None,
) -> None:
    """Shade every frame of an animation from the clicks in JOB.yaml (and in its frames' svgshade layers)."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    job = load_job(job_file, output)
    console = Console(stderr=True, soft_wrap=True)  # a warning is one line, however long
    warn = (
        None
        if quiet
        else (lambda message: console.print(f"svgshade: warning: {printable(message)}", markup=False, highlight=False))
    )
    if quiet or not sys.stderr.isatty():
        result = run_job(job, warn=warn, limits=options.limits(limit, max_bytes), preview=preview)
    else:
        columns = (
            TextColumn("shading"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("frames"),
            TimeRemainingColumn(),
        )
        with Progress(*columns, console=console, transient=True) as bar:
            task = bar.add_task("frames", total=None)
            result = run_job(
                job,
                warn=warn,
                limits=options.limits(limit, max_bytes),
                preview=preview,
                progress=lambda done, total: bar.update(task, completed=done, total=total),
            )
    outputs = result.outputs
    where = outputs[0].parent if outputs else job.output
    say(f"wrote {len(result.frames)} frames to {where}/ and {result.report}")
    if result.previews:
        say("preview: " + " and ".join(str(p) for p in result.previews))
    if (result.lost or result.uncertain) and strict:
        raise typer.Exit(3)
