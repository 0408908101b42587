"""The visible map agrees with a real render (resvg): the independent oracle for the reader.

Every opaque fill's visible part, painted in its colour in the painter's order, is what the
renderer paints, pixel by pixel away from edges; and what the renderer paints is, away from
edges, some fill, line or glaze of the visible map. A shape the reader drops or misplaces (a
clip it cannot read clipping a shape away, as a clip drawn by ``<use>`` did) shows as pixels
painted in another colour, or painted where the map has nothing.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from PIL import Image, ImageDraw
from shapely.geometry.base import BaseGeometry

import svgshade
from helpers import FIXTURES, corpus, eroded
from svgshade.colour import srgb
from svgshade.io.render import render

WIDTH = 200
#: Pixels of one colour channel apart (0-255) that are another paint, not antialiasing.
COLOUR_APART = 60
#: The share of a drawing's painted pixels allowed to disagree (the edges an erosion leaves).
ALLOWED = 0.01


def _polygons(geometry: BaseGeometry) -> list[shapely.Polygon]:
    parts = shapely.get_parts(geometry)
    found = []
    for part in parts:
        if isinstance(part, shapely.Polygon):
            found.append(part)
        elif not isinstance(part, shapely.LineString | shapely.MultiLineString | shapely.Point):
            found += _polygons(part)  # a multipolygon inside a collection
    return [p for p in found if p.area > 0]


def _paint(image: Image.Image, geometry: BaseGeometry, colour: tuple[int, int, int, int], place) -> None:
    """``geometry`` painted on ``image`` in ``colour``, each polygon's holes left as they were."""
    for polygon in _polygons(geometry):
        stencil = Image.new("L", image.size, 0)
        pen = ImageDraw.Draw(stencil)
        pen.polygon([place(x, y) for x, y in polygon.exterior.coords], fill=255)
        for hole in polygon.interiors:
            pen.polygon([place(x, y) for x, y in hole.coords], fill=0)
        image.paste(Image.new("RGBA", image.size, colour), (0, 0), stencil)


def disagreement(path) -> tuple[float, float]:
    """The shares of the render's painted pixels, away from edges, that the visible map
    paints in another colour, and that it leaves with nothing: (misread, missing)."""
    drawing = svgshade.read_svg(path)
    inkmap = svgshade.Analysis(drawing).inkmap()
    rendered = render(path.read_bytes(), WIDTH).astype(int)
    height, width = rendered.shape[:2]
    x0, y0, w, h = drawing.viewbox

    def place(x: float, y: float) -> tuple[float, float]:
        return (x - x0) * width / w, (y - y0) * height / h

    mapped = Image.new("RGBA", (width, height), (0, 0, 0, 0))
    unknown = Image.new("RGBA", (width, height), (0, 0, 0, 0))  # lines, glazes, gradients
    for fill in inkmap.fills:  # in the painter's order
        paint = fill.paint[0] if fill.paint is not None else ""
        if fill.translucent or not paint.startswith("#"):
            _paint(unknown, fill.visible_fill, (255, 255, 255, 255), place)
        else:
            r, g, b = (round(c * 255) for c in srgb(paint)[:3])
            _paint(mapped, fill.visible_fill, (r, g, b, 255), place)
    for line in inkmap.ink:
        _paint(unknown, line, (255, 255, 255, 255), place)
    want = np.asarray(mapped).astype(int)
    elsewhere = np.asarray(unknown)[..., 3] > 0
    painted = (rendered[..., 3] > 250) & ~elsewhere
    apart = np.abs(want[..., :3] - rendered[..., :3]).max(axis=-1) > COLOUR_APART
    misread = eroded(painted & (want[..., 3] > 0) & apart)
    missing = eroded(painted & (want[..., 3] == 0))
    total = max(int(painted.sum()), 1)
    return misread.sum() / total, missing.sum() / total


FIXTURE_DRAWINGS = sorted(p.relative_to(FIXTURES).as_posix() for p in FIXTURES.glob("*/*.svg"))


@pytest.mark.parametrize("name", FIXTURE_DRAWINGS)
def test_the_visible_map_of_every_fixture_is_what_a_renderer_paints(name):
    misread, missing = disagreement(FIXTURES / name)
    assert misread <= ALLOWED, f"{misread:.1%} of the painted pixels are another paint in the visible map"
    assert missing <= ALLOWED, f"{missing:.1%} of the painted pixels are nothing in the visible map"


@pytest.mark.parametrize("folder", ["twemoji", "streamline-emojis", "kenney-platformer", "tuxpaint-stamps", "openmoji"])
def test_the_visible_map_of_every_corpus_drawing_is_what_a_renderer_paints(folder):
    for path in sorted(corpus(folder).glob("*.svg")):
        misread, missing = disagreement(path)
        assert misread <= ALLOWED, f"{path.name}: {misread:.1%} of the painted pixels misread"
        assert missing <= ALLOWED, f"{path.name}: {missing:.1%} of the painted pixels missing"


def test_the_check_sees_a_shape_the_reader_drops(monkeypatch):
    """The oracle's own check: with every clip read as clipping its shape away (what a clip
    drawn by <use> was read as), Noto's right cherry is missing from the visible map."""
    from svgshade.io import clips

    monkeypatch.setattr(clips, "_used", lambda target, by_id: [])
    misread, missing = disagreement(FIXTURES / "noto-v1" / "cherries.svg")
    assert max(misread, missing) > 10 * ALLOWED
