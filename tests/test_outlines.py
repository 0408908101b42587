"""Which outlines meet, by a sweep line (issue 24: nested rings must cost near-linearly).

The sweep (:mod:`svgshade.geometry.outlines`) is held to GEOS as an independent oracle: every
pair of shapes whose outlines cross, with interiors overlapping, is found, and every pair it
finds has outlines that touch. The visible map it serves is held to the one the boxes of the
outlines' segments give, on a drawing that nests.
"""

from __future__ import annotations

import random

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.base import BaseGeometry

import svgshade
from svgshade.geometry import visible
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.outlines import meeting_outlines


def outlines_touching(geometries: list[BaseGeometry]) -> set[tuple[int, int]]:
    """The oracle: pairs whose boundaries intersect, by GEOS."""
    boundaries = [g.boundary for g in geometries]
    a, b = shapely.STRtree(boundaries).query(boundaries, predicate="intersects")
    return {(int(i), int(j)) for i, j in zip(a, b, strict=True) if i < j}


def assert_as_geos_finds(shapes: list[BaseGeometry]) -> set[tuple[int, int]]:
    """The sweep holds to the oracle: every pair whose outlines cross with their interiors
    overlapping is found, and every pair found has outlines that touch. Returns what it found."""
    found, touching = meeting_outlines(shapes), outlines_touching(shapes)
    assert found is not None
    overlapping = {p for p in touching if shapely.intersection(shapes[p[0]], shapes[p[1]]).area > 1e-9}
    assert overlapping <= found
    assert all(shapes[i].boundary.distance(shapes[j].boundary) < 1e-6 for i, j in found - touching)
    return found


def random_shape(rng: random.Random) -> BaseGeometry:
    """A disc, an axis-aligned box on whole units (shared and vertical edges), a ring, or a
    random polygon made valid: the kinds of outline a drawing has."""
    kind = rng.random()
    x, y = rng.uniform(0, 100), rng.uniform(0, 100)
    if kind < 0.3:
        return Point(x, y).buffer(rng.uniform(1, 30), quad_segs=rng.choice([2, 4, 8, 16]))
    if kind < 0.5:
        x0, y0 = round(x), round(y)
        return box(x0, y0, x0 + rng.randint(1, 30), y0 + rng.randint(1, 30))
    if kind < 0.7:
        return Point(x, y).buffer(rng.uniform(5, 30)).difference(Point(x, y).buffer(rng.uniform(1, 4)))
    points = [(x + rng.uniform(-20, 20), y + rng.uniform(-20, 20)) for _ in range(rng.randint(3, 12))]
    polygons = [p for p in shapely.get_parts(shapely.make_valid(Polygon(points))) if p.geom_type == "Polygon"]
    return shapely.union_all(polygons) if polygons else box(x, y, x + 1, y + 1)


@pytest.mark.parametrize("seed", range(3))
def test_every_pair_whose_outlines_cross_is_found_and_none_that_do_not_touch(seed):
    rng = random.Random(seed)
    for _ in range(30):
        assert_as_geos_finds([random_shape(rng) for _ in range(rng.randint(2, 25))])


def test_boxes_on_whole_units_sharing_edges_corners_and_spans_are_found_as_geos_finds_them():
    """The sweep's degenerate cases, many at once: vertical edges on one x, edges lying along
    each other, corners meeting corners, identical shapes."""
    rng = random.Random(3)
    for _ in range(100):
        boxes = []
        for _ in range(rng.randint(2, 12)):
            x, y = rng.randint(0, 10), rng.randint(0, 10)
            boxes.append(box(x, y, x + rng.randint(1, 5), y + rng.randint(1, 5)))
        assert_as_geos_finds([*boxes, boxes[0]])  # the first drawn twice: identical outlines


def test_nested_rings_that_never_touch_meet_nothing_and_one_across_them_meets_each():
    rings = [Point(0, 0).buffer(10 + 3 * k, quad_segs=16).difference(Point(0, 0).buffer(9 + 3 * k)) for k in range(30)]
    assert meeting_outlines(rings) == set()
    bar = box(-200, -0.5, 200, 0.5)  # crosses every ring twice, left and right of the centre
    assert meeting_outlines([*rings, bar]) == {(k, len(rings)) for k in range(len(rings))}


def test_shapes_sharing_an_edge_or_a_vertical_side_meet():
    left, right, above = box(0, 0, 10, 10), box(10, 2, 20, 8), box(0, 10, 10, 20)
    apart = box(30, 0, 40, 10)
    assert meeting_outlines([left, right, above, apart]) == {(0, 1), (0, 2)}


def test_chains_that_cross_again_and_again_keep_the_order_for_the_next():
    """A wave over a bar crosses its top edge many times (the two chains swap at each
    crossing); a disc that only the wave's last crest reaches is still found."""
    xs = np.linspace(0, 100, 400)
    wave = LineString(np.c_[xs, 5 * np.sin(xs / 3)]).buffer(0.5)
    bar = box(-5, -2, 105, 2)
    crest = Point(99.0, 7.0).buffer(1.8)
    found = meeting_outlines([bar, wave, crest])
    assert found == outlines_touching([bar, wave, crest])
    assert {(0, 1), (1, 2)} <= found


def tangle() -> list[BaseGeometry]:
    rng = random.Random(7)
    return [
        LineString([(rng.uniform(0, 100), rng.uniform(0, 100)) for _ in range(4)]).buffer(rng.uniform(0.2, 2))
        for _ in range(16)
    ]


def test_a_tangle_of_strokes_is_found_as_geos_finds_it():
    assert len(assert_as_geos_finds(tangle())) > 16  # each stroke crosses others


def test_the_sweep_gives_up_on_a_tangle_past_its_crossings_budget():
    """Strokes cross at every overlap: a sweep pays for each, the boxes do not. Past the
    budget it answers None (the visible map then asks the boxes), and not on nested rings."""
    assert meeting_outlines(tangle(), crossings=1) is None
    rings = [Point(0, 0).buffer(10 + 3 * k, quad_segs=16).difference(Point(0, 0).buffer(9 + 3 * k)) for k in range(30)]
    assert meeting_outlines(rings, crossings=1) == set()


def target_with_covers(write_svg_file) -> svgshade.Drawing:
    """Nested stroked rings (drawn largest first) under a translucent glaze and an opaque
    disc across a dozen of them, and a filled dot inside the innermost: a drawing that nests
    (every ring's box holds every ring inside it) and overlaps."""
    rings = "".join(
        f'<circle cx="200" cy="200" r="{12 + 1.5 * i:.2f}" fill="none" stroke="#000" stroke-width="0.5"/>'
        for i in reversed(range(120))
    )
    covers = (
        '<rect x="150" y="40" width="60" height="120" fill="#36c" fill-opacity="0.5"/>'
        '<circle cx="300" cy="230" r="25" fill="#c33" stroke="#000" stroke-width="1"/>'
        '<circle cx="200" cy="200" r="4" fill="#fc3"/>'
    )
    return svgshade.read_svg(write_svg_file(rings + covers, viewbox="0 0 400 400"))


def painted(drawing: svgshade.Drawing) -> list[visible.Painted]:
    return visible.paint_in_order(list(enumerate(drawing.shapes)), drawing.tolerance)


@pytest.mark.parametrize("crossings", [visible.SWEEP_CROSSINGS, 0])
def test_a_nested_drawings_visible_map_is_the_one_the_segments_boxes_give(write_svg_file, monkeypatch, crossings):
    """The sweep answers every nested shape (NESTED_SHAPES 0), or gives up on the disc's
    crossings (a budget of none) and leaves them to the boxes; the boxes of the outlines'
    segments answer all of them (NESTED_SHAPES past the shape count): what each shape shows
    is the same area every way, and the disc drawn over the rings hides a part of each ring
    it crosses."""
    drawing = target_with_covers(write_svg_file)
    monkeypatch.setattr(visible, "NESTED_SHAPES", 0)
    monkeypatch.setattr(visible, "SWEEP_CROSSINGS", crossings)
    swept = painted(drawing)
    monkeypatch.setattr(visible, "NESTED_SHAPES", 10**6)
    boxed = painted(drawing)
    assert len(swept) == len(boxed) == 123
    for a, b in zip(swept, boxed, strict=True):
        assert a.visible_fill.symmetric_difference(b.visible_fill).area < 1e-9
        assert a.visible_stroke.symmetric_difference(b.visible_stroke).area < 1e-9
    disc = Point(300, 230).buffer(25.5)
    crossed = [p for p in swept[:120] if p.stroke.intersection(disc).area > 1e-6]
    assert len(crossed) >= 10
    for ring in crossed:
        assert ring.visible_stroke.intersection(disc.buffer(-1.0)).area < 1e-9
        assert ring.visible_stroke.area < ring.stroke.area


def test_a_click_in_the_innermost_ring_under_the_sweep_is_the_ring_inside_it(write_svg_file, monkeypatch):
    monkeypatch.setattr(visible, "NESTED_SHAPES", 0)
    drawing = target_with_covers(write_svg_file)
    area = Analysis(drawing).inkmap().area_at((200.0, 209.0))  # between the dot and the innermost ring
    inner = Point(200, 200).buffer(12 - 0.25, quad_segs=64).difference(Point(200, 200).buffer(4, quad_segs=64))
    assert area.polygon.symmetric_difference(inner).area < 0.02 * inner.area
