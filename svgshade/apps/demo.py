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

from ..animation.animate import run_job
from ..animation.job import load_job
from ..errors import InputError
from ..geometry.analysis import Analysis
from ..io.files import make_folder
from ..io.reader import read_svg
from ..io.writer import write_svg
from ..light import Sun
from ..paint import Paint
from ..shading.engine import Shade, build_shade
from ..shading.shadow import Shadow, build_shadow

DRAWING = "snowman.svg"
LIGHT = Sun(azimuth=135.0, elevation=35.0)
#: (name, click) pairs in the drawing's user units: the head and the body.
SEEDS = (("head", (120.0, 60.0)), ("body", (150.0, 200.0)))
#: (name, drag start, drag end): from the casting area (head) to the receiving one (body).
SHADOWS = (("chin", (120.0, 130.0), (126.0, 160.0)),)
PAINT = Paint(color="#3b3f7a", opacity=0.35)
SHADOW_PAINT = Paint(color="#2a2d5c", opacity=0.45)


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
    drawing = read_svg(source)
    analysis = Analysis(drawing)  # every click's areas found on one ink map
    items: list[Shade | Shadow] = [build_shade(analysis, LIGHT, seed, name=name) for name, seed in SEEDS]
    items += [build_shadow(analysis, LIGHT, a, b, name=name) for name, a, b in SHADOWS]
    paints = {name: PAINT for name, _ in SEEDS} | {name: SHADOW_PAINT for name, _, _ in SHADOWS}
    shaded = write_svg(drawing, items, folder / "snowman-shaded.svg", paints)
    # The animation: copy the bundled job and its frames, then run the job there.
    bounce = folder / "bounce"
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled, _copying(bounce):
        shutil.copytree(bundled, bounce, dirs_exist_ok=True)
    job = load_job(bounce / "job.yaml")
    result = run_job(job, preview=True)
    sheet, gif = result.previews
    return DemoResult(source, shaded, bounce / "job.yaml", tuple(result.outputs), result.report, sheet, gif)
