"""Render the README's table of the three constructions on six real drawings: ``make docs``.

Each row is one drawing (the bundled snowman, and fixtures/ drawings: Twemoji, Streamline
Emojis, OpenMoji; see fixtures/CREDITS.md), shaded under the same sun with the same clicks;
each column one construction: ``surface``, ``chords``, ``walk``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

import svgshade
from svgshade.constructions import CONSTRUCTIONS, Construction
from svgshade.geometry.catalog import list_areas
from svgshade.io.render import render

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"  # where the README's pictures live
FIXTURES = ROOT / "fixtures"
SUN = svgshade.Sun(135, 35)
CELL = 220
LABEL = 28

#: (label, file, the paints clicked: the largest area of each)
DRAWINGS = [
    ("snowman (bundled)", ROOT / "svgshade" / "data" / "snowman.svg", None),
    ("Twemoji cat", FIXTURES / "twemoji" / "1f431.svg", ["#ffcc4d"]),
    ("Twemoji lion", FIXTURES / "twemoji" / "1f981.svg", ["#662113", "#ffcc4d"]),
    ("Streamline snail", FIXTURES / "streamline" / "snail.svg", ["#dea47a", "#f7e5c6"]),
    ("Streamline pear", FIXTURES / "streamline" / "pear.svg", ["#9ceb60"]),
    ("OpenMoji penguin", FIXTURES / "openmoji" / "1F427.svg", None),
]
#: Clicks by point where the drawing's own paint says less than a point does.
POINTS = {
    "snowman (bundled)": [(120.0, 60.0), (150.0, 200.0)],
    "OpenMoji penguin": [(36.0, 10.0), (36.0, 50.0)],
}


def clicks(label: str, path: Path, paints: list[str] | None) -> list[tuple[float, float]]:
    if paints is None:
        return POINTS[label]
    areas = list_areas(svgshade.read_svg(path))
    return [next(a.point for a in areas if a.paint == paint) for paint in paints]


def shaded(path: Path, seeds: list[tuple[float, float]], construction: Construction, tmp: Path) -> np.ndarray:
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)
    shades = [svgshade.build_shade(analysis, SUN, seed, construction=construction) for seed in seeds]
    out = svgshade.write_svg(drawing, shades, tmp / f"{path.stem}-{construction}.svg")
    return render(svgshade.read_svg(out).document, CELL)


def main() -> None:
    columns = len(CONSTRUCTIONS)
    sheet = Image.new("RGB", (CELL * (columns + 1), LABEL + CELL * len(DRAWINGS)), "white")
    draw = ImageDraw.Draw(sheet)
    for c, construction in enumerate(CONSTRUCTIONS):
        draw.text((CELL * (c + 1) + 8, 8), construction, fill="black")
    with tempfile.TemporaryDirectory() as tmp:
        for r, (label, path, paints) in enumerate(DRAWINGS):
            top = LABEL + CELL * r
            draw.text((8, top + CELL // 2), label, fill="black")
            seeds = clicks(label, path, paints)
            for c, construction in enumerate(CONSTRUCTIONS):
                image = Image.fromarray(shaded(path, seeds, construction, Path(tmp)))
                tile = Image.new("RGBA", image.size, "white")
                tile.alpha_composite(image)
                tile.thumbnail((CELL, CELL))
                sheet.paste(tile.convert("RGB"), (CELL * (c + 1), top))
    sheet.save(DOCS / "constructions.png", optimize=True)
    print(DOCS / "constructions.png")


if __name__ == "__main__":
    main()
