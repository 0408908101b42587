"""The bundled demo: a snowman shaded by a sun from the upper left.

Package data, so ``svgshade demo`` works after a plain ``pip install``.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from .engine import build_shade
from .light import Sun
from .reader import read_svg
from .writer import Paint, write_svg

DRAWING = "snowman.svg"
LIGHT = Sun(azimuth=135.0, elevation=35.0)
#: (name, click) pairs in the drawing's user units: the head and the body.
SEEDS = (("head", (120.0, 60.0)), ("body", (150.0, 200.0)))
PAINT = Paint(color="#3b3f7a", opacity=0.35)


@dataclass(frozen=True)
class DemoResult:
    source: Path
    shaded: Path


def run(folder: str | Path) -> DemoResult:
    """Copy the demo drawing into ``folder`` (created) and write its shaded version there."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    source = folder / DRAWING
    with resources.as_file(resources.files("svgshade") / "data" / DRAWING) as bundled:
        shutil.copyfile(bundled, source)
    drawing = read_svg(source)
    shades = [build_shade(drawing, LIGHT, seed, name=name) for name, seed in SEEDS]
    shaded = write_svg(drawing, shades, folder / "snowman-shaded.svg", PAINT)
    return DemoResult(source=source, shaded=shaded)
