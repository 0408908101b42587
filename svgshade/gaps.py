"""Gaps in line art: stroke ends that stop short of other ink.

Hand-drawn line art has small gaps where strokes don't quite meet, and a paint
bucket pours through them. As the close-gap options of Krita's, Clip Studio's
and Toon Boom's fill tools do, a gap up to a given size is closed by a line
from the stroke's end to the nearest other ink (:func:`gap_closers`), which
then bounds areas like ink. Sizes are in root user units, measured between
the inks (the stroke's width and caps excluded).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from .ink import WALL, stroke_cap, stroke_join
from .visible import Painted

#: Gaps up to this share of the drawing's diagonal are worth a hint when an area leaks.
HINT_LIMIT = 0.05


@dataclass(frozen=True)
class GapCloser:
    """A line closing one gap: from the ink at a stroke's end to the nearest other ink;
    ``width`` is the gap's width, user units."""

    start: tuple[float, float]
    end: tuple[float, float]
    width: float

    @property
    def middle(self) -> tuple[float, float]:
        return ((self.start[0] + self.end[0]) / 2.0, (self.start[1] + self.end[1]) / 2.0)

    def ink(self, tolerance: float) -> BaseGeometry:
        """The closing line as ink, a wall as thin as invisible lines."""
        return LineString([self.start, self.end]).buffer(WALL * tolerance, cap_style="round")


def _open_ends(shape_painted: Painted) -> list[tuple[np.ndarray, int]]:
    """(end point, subpath index) for both ends of each open subpath."""
    shape = shape_painted.shape
    ends = []
    for k, (points, closed) in enumerate(zip(shape.subpaths, shape.closed, strict=True)):
        if closed or len(points) < 2 or np.allclose(points[0], points[-1]):
            continue
        ends += [(points[0], k), (points[-1], k)]
    return ends


def gap_closers(
    painted: list[Painted], ink: tuple[BaseGeometry, ...], tree: shapely.STRtree, max_width: float, tolerance: float
) -> list[GapCloser]:
    """The gaps up to ``max_width`` at the ends of the visible open strokes, narrowest first.

    For each end, the other ink is every ink polygon but the stroke's own, plus the
    stroke's own subpaths away from that end (a stroke curling back on itself leaves
    a gap too).
    """
    closers = []
    for item in painted:
        if item.visible_stroke.is_empty:
            continue
        half = max(item.shape.stroke_width / 2.0, WALL * tolerance)
        own = item.visible_stroke
        for end, k in _open_ends(item):
            reach = Point(end).buffer(half + max_width)
            tip = own.intersection(Point(end).buffer(half * 1.5 + tolerance))
            if tip.is_empty:
                continue  # this end is hidden under other paint
            # Identity, not equals(): the ink tuple holds the visible strokes themselves.
            others = [ink[i] for i in tree.query(reach, predicate="intersects").tolist() if ink[i] is not own]
            others.append(_own_far_part(item, k, end, half, max_width))
            other = shapely.union_all([g for g in others if not g.is_empty]).difference(tip.buffer(tolerance))
            if other.is_empty:
                continue
            width = tip.distance(other)
            if 0 < width <= max_width:
                a, b = nearest_points(tip, other)
                closers.append(GapCloser((a.x, a.y), (b.x, b.y), float(width)))
    closers.sort(key=lambda c: c.width)
    return closers


def _own_far_part(item: Painted, k: int, end: np.ndarray, half: float, max_width: float) -> BaseGeometry:
    """The shape's own stroke away from one end: its other subpaths, and the part of this
    one more than a gap's reach from the end along it."""
    shape = item.shape
    parts: list[BaseGeometry] = [LineString(p) for i, p in enumerate(shape.subpaths) if i != k and len(p) >= 2]
    points = shape.subpaths[k]
    line = LineString(points)
    skip = 2.0 * (half + max_width) + half
    at_start = np.allclose(points[0], end)
    length = line.length
    if length > skip:
        lo, hi = (skip, length) if at_start else (0.0, length - skip)
        parts.append(shapely.ops.substring(line, lo, hi))
    lines = [p for p in parts if not p.is_empty and p.length > 0]
    if not lines:
        return Point(end).buffer(0)
    # As the stroke paints it: its own caps and joins (round caps would narrow a butt's gap).
    return shapely.union_all(lines).buffer(half, cap_style=stroke_cap(shape), join_style=stroke_join(shape))


def suggested_size(width: float) -> float:
    """A round ``--close-gaps`` value just above a gap's width: 1.8 gives 2, 0.27 gives 0.3."""
    if width <= 0:
        return 0.0
    step = 10.0 ** math.floor(math.log10(width))
    return math.floor(width / step + 1.0) * step
