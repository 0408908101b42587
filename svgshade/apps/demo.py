"""The bundled demos: a snowman shaded by a sun from the upper left, its head
casting a shadow on its body; and a 12-frame bouncing ball shaded from one
click on frame 1 by a job, while the sun sinks.

Package data, so ``svgshade demo`` works after a plain ``pip install``.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..animation.animate import run_job, shade_drawing
from ..animation.job import Job, ShadeJob, ShadowJob, load_job
from ..errors import InputError
from ..io.files import make_folder
from ..light import Sun
from ..paint import SHADE_PAINT, SHADOW_PAINT

DRAWING = "snowman.svg"
LIGHT = Sun(azimuth=135.0, elevation=35.0)
#: (name, click) pairs in the drawing's user units: the head and the body.
SEEDS = (("head", (120.0, 60.0)), ("body", (150.0, 200.0)))
#: (name, drag start, drag end): from the casting area (head) to the receiving one (body).
SHADOWS = (("chin", (120.0, 130.0), (126.0, 160.0)),)


@dataclass(frozen=True)
class DemoResult:
    source: Path
    shaded: Path
    job: Path
    frames: tuple[Path, ...]
    report: Path
    sheet: Path
    animation: Path


@contextmanager
def _copying(target: Path) -> Iterator[None]:
    """Copying the demo's files into ``target``: an OS error is one line naming it."""
    try:
        yield
    except (OSError, shutil.Error) as exc:
        raise InputError(f"cannot copy the demo here: {exc}", target) from None


def run(folder: str | Path) -> DemoResult:
    """Copy the demo drawing and animation into ``folder`` (created) and shade them there."""
    folder = Path(folder)
    make_folder(folder)
    source = folder / DRAWING
    with resources.as_file(resources.files("svgshade") / "data" / DRAWING) as bundled, _copying(source):
        shutil.copyfile(bundled, source)
    # The drawing as `svgshade shade` shades it: a job of one frame, painted in the snow's
    # own tone colours (the default palette paint).
    snowman = Job.of_drawing(
        source, folder, LIGHT,
        shades=[ShadeJob.of(name, {1: seed}, SHADE_PAINT) for name, seed in SEEDS],
        shadows=[ShadowJob.of(name, {1: (a, b)}, SHADOW_PAINT) for name, a, b in SHADOWS],
    )  # fmt: skip
    shaded = folder / "snowman-shaded.svg"
    shade_drawing(snowman, shaded)
    # The animation: copy the bundled job and its frames, then run the job there.
    bounce = folder / "bounce"
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled, _copying(bounce):
        shutil.copytree(bundled, bounce, dirs_exist_ok=True)
    job = load_job(bounce / "job.yaml")
    result = run_job(job, preview=True)
    sheet, gif = result.previews
    return DemoResult(source, shaded, bounce / "job.yaml", tuple(result.outputs), result.report, sheet, gif)
