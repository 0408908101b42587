"""The unpainted canvas: the piece of canvas around a click that no obstacle covers.

Oracle: the piece computed independently, as the polygon of ``box - union(obstacles)``
that holds the click (one GEOS difference, none of the canvas's windows or caches). Both
of the canvas's ways (a window grown from the click, and the whole canvas in pieces) must
give that piece, and a click on the background (a piece that reaches the canvas's edge)
none.
"""

from __future__ import annotations

import random

import pytest
import shapely
from shapely.geometry import Point, Polygon, box
from shapely.geometry.base import BaseGeometry

import svgshade.geometry.canvas as canvas_module
from svgshade.geometry.canvas import LOCAL_FROM, UnpaintedCanvas

EXTENT = (0.0, 0.0, 200.0, 200.0)


def rings(count: int, seed: int) -> list[BaseGeometry]:
    """``count`` ring outlines (a stroke drawn around a disc) at random places."""
    chooser = random.Random(seed)
    found = []
    for _ in range(count):
        x, y, r = chooser.uniform(25, 175), chooser.uniform(25, 175), chooser.uniform(5, 20)
        found.append(Point(x, y).buffer(r + 1).difference(Point(x, y).buffer(r - 1)))
    return found


def oracle_pieces(obstacles: list[BaseGeometry]) -> list[shapely.Polygon]:
    """The pieces of the extent that no obstacle covers, by one difference, and whether
    each is enclosed (touches not the extent's edge)."""
    frame = box(*EXTENT)
    free = shapely.get_parts(frame.difference(shapely.union_all(obstacles)))
    polygons = [p for p in free if isinstance(p, Polygon)]
    return [p for p in polygons if not p.exterior.intersects(frame.exterior)]


def oracle_piece(enclosed: list[shapely.Polygon], click: Point) -> shapely.Polygon | None:
    """The enclosed piece around ``click``: ``None`` on an obstacle or on the background."""
    return next((p for p in enclosed if p.covers(click)), None)


@pytest.mark.parametrize(("count", "seed"), [(6, 1), (20, 2), (LOCAL_FROM + 20, 3)])
@pytest.mark.parametrize("local_from", [0, 10**9])  # windows grown from the click / the whole canvas
def test_the_piece_around_a_click_is_the_oracles_either_way(count, seed, local_from, monkeypatch):
    monkeypatch.setattr(canvas_module, "LOCAL_FROM", local_from)
    obstacles = rings(count, seed)
    canvas = UnpaintedCanvas(obstacles, EXTENT, 0.01)
    chooser = random.Random(seed + 100)
    clicks = [Point(chooser.uniform(1, 199), chooser.uniform(1, 199)) for _ in range(20)]
    # and the centre of every ring: inside it, an enclosed piece
    clicks += [shapely.centroid(o) for o in obstacles[:10]]
    pieces = oracle_pieces(obstacles)
    enclosed = 0
    for click in clicks:
        found, expected = canvas.piece_at(click), oracle_piece(pieces, click)
        if expected is None:
            assert found is None, click
            continue
        enclosed += 1
        assert found is not None, click
        assert found.symmetric_difference(expected).area <= 1e-6 * expected.area, click
    assert enclosed >= 5


def test_a_small_canvas_is_cut_once_for_every_click_and_a_large_one_near_each(monkeypatch):
    """Below LOCAL_FROM obstacles every click takes its piece from the whole canvas's pieces,
    cut once; from there on each click grows its own window."""
    calls: list[str] = []
    grown = UnpaintedCanvas._local_piece

    def counted(self: UnpaintedCanvas, point: Point) -> shapely.Polygon | None:
        calls.append("window")
        return grown(self, point)

    monkeypatch.setattr(UnpaintedCanvas, "_local_piece", counted)
    for count, windows in ((LOCAL_FROM - 1, 0), (LOCAL_FROM, 10)):
        calls.clear()
        obstacles = rings(count, 7)
        canvas = UnpaintedCanvas(obstacles, EXTENT, 0.01)
        for ring in obstacles[:10]:
            canvas.piece_at(shapely.centroid(ring))
        assert len(calls) == windows
