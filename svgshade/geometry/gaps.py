"""Gaps in line art: stroke ends, and ends of outlines drawn as filled ribbons, that stop
short of other ink.

Hand-drawn line art has small gaps where strokes don't quite meet, and a paint
bucket pours through them. As the close-gap options of Krita's, Clip Studio's
and Toon Boom's fill tools do, a gap up to a given size is closed by a line
from the stroke's end to the nearest other ink (:func:`gap_closers`), which
then bounds areas like ink. Sizes are in root user units, measured between
the inks (the stroke's width and caps excluded).

Much line art is not strokes: an outline converted to a shape ("Stroke to Path",
"Outline Stroke", traced and vectorised art) is a filled ribbon, and its ends are
the ribbon's tips (:func:`_ribbon_tips`). A tip closes to the nearest other line art as a
stroke's end does, the ribbon's own far part included (a ring drawn as a ribbon with
its ends apart): every stroke and ribbon but its own shape's. A stroke's end closes to
strokes only (:class:`_Obstacles`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from ..drawing import Point
from .ink import WALL, stroke_cap, stroke_join
from .visible import Painted

#: Gaps up to this share of the drawing's diagonal are worth a hint when an area leaks.
HINT_LIMIT = 0.05


@dataclass(frozen=True)
class GapCloser:
    """A line closing one gap: from the ink at a stroke's end to the nearest other ink;
    ``width`` is the gap's width, user units."""

    start: Point
    end: Point
    width: float

    @property
    def middle(self) -> Point:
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
    painted: list[Painted], ink: tuple[BaseGeometry, ...], max_width: float, tolerance: float
) -> list[GapCloser]:
    """The gaps up to ``max_width`` at the ends of the visible open strokes and of the
    visible ribbons (outlines drawn as fills), narrowest first. ``ink`` is the strokes and
    invisible lines that bound areas; the fills are ``painted``'s own.

    For each end, the other line art is every stroke (and, for a ribbon's end, every
    ribbon) but the end's own shape's, plus its own stroke or ribbon away from that end (a
    line curling back on itself leaves a gap too).
    """
    ribbons = [_ribbons(item) for item in painted]  # found once: ends and obstacles both
    obstacles = _Obstacles(painted, ink, ribbons)
    closers = []
    for item, own_ribbons in zip(painted, ribbons, strict=True):
        ends = [(e, False) for e in _stroke_ends(item, max_width, tolerance)]
        ends += [(e, True) for e in _ribbon_ends(own_ribbons, max_width, tolerance)]
        for (tip, far), from_ribbon in ends:
            near = obstacles.near(tip.envelope.buffer(max_width), item, with_ribbons=from_ribbon)
            if near and shapely.dwithin(np.array(near, dtype=object), tip, tolerance).any():
                continue  # the end meets other line art: no gap there
            other = shapely.union_all([g for g in [*near, far] if not g.is_empty]).difference(tip.buffer(tolerance))
            if other.is_empty:
                continue
            width = tip.distance(other)
            if 0 < width <= max_width:
                a, b = nearest_points(tip, other)
                closers.append(GapCloser((a.x, a.y), (b.x, b.y), float(width)))
    closers.sort(key=lambda c: c.width)
    return closers


class _Obstacles:
    """The line art an end may close to, each piece with the shape it belongs to: every
    stroke and invisible line, and for a ribbon's end every ribbon too. Not the other
    fills, and a stroke's end not the ribbons: line art drawn over its colours (OpenMoji's
    strokes over thin coloured fills) closes to its lines, not to the colour under its end."""

    def __init__(
        self, painted: list[Painted], ink: tuple[BaseGeometry, ...], ribbons: list[list[tuple[Polygon, float]]]
    ) -> None:
        strokes = {id(p.visible_stroke): p for p in painted}
        # Identity, not equals(): the ink tuple holds the visible strokes themselves.
        owned: list[tuple[BaseGeometry, Painted | None, bool]] = [(g, strokes.get(id(g)), False) for g in ink]
        owned += [(ribbon, p, True) for p, found in zip(painted, ribbons, strict=True) for ribbon, _ in found]
        self.geometries = [g for g, _, _ in owned]
        self.owners = [o for _, o, _ in owned]
        self.is_ribbon = [r for _, _, r in owned]
        self.tree = shapely.STRtree(self.geometries)

    def near(self, reach: BaseGeometry, item: Painted, *, with_ribbons: bool) -> list[BaseGeometry]:
        """What lies within ``reach`` and is not ``item``'s own (ribbons only ``with_ribbons``)."""
        return [
            self.geometries[i]
            for i in self.tree.query(reach, predicate="intersects").tolist()
            if self.owners[i] is not item and (with_ribbons or not self.is_ribbon[i])
        ]


def _stroke_ends(item: Painted, max_width: float, tolerance: float) -> list[tuple[BaseGeometry, BaseGeometry]]:
    """(the ink at the end, the stroke's own ink away from it) for each visible end of
    ``item``'s open subpaths."""
    if item.visible_stroke.is_empty:
        return []
    half = max(item.shape.stroke_width / 2.0, WALL * tolerance)
    ends = []
    for end, k in _open_ends(item):
        tip = item.visible_stroke.intersection(shapely.Point(end).buffer(half * 1.5 + tolerance))
        if not tip.is_empty:  # else this end is hidden under other paint
            ends.append((tip, _own_far_part(item, k, end, half, max_width)))
    return ends


#: A fill is a ribbon when its outline is at least this many times its mean width
#: (2 x area / perimeter): a stroke turned into a shape. A disc's is 2 pi.
RIBBON_ELONGATION = 10.0
#: Points tested along a ribbon's outline, one a width apart and at most this many (a long
#: thin ribbon is sampled more coarsely): a tip's run of points is about four widths long.
RIBBON_SAMPLES = 500


def _ribbons(item: Painted) -> list[tuple[Polygon, float]]:
    """The ribbons of ``item``'s visible fill, each with its mean width: its pieces at least
    :data:`RIBBON_ELONGATION` times as long round as wide."""
    if item.shape.fill is None or item.visible_fill.is_empty:
        return []
    ribbons = []
    for polygon in shapely.get_parts(item.visible_fill):
        if isinstance(polygon, Polygon) and polygon.area > 0:
            width = 2.0 * polygon.area / polygon.length
            if polygon.exterior.length >= RIBBON_ELONGATION * width:
                ribbons.append((polygon, width))
    return ribbons


def _ribbon_ends(
    ribbons: list[tuple[Polygon, float]], max_width: float, tolerance: float
) -> list[tuple[BaseGeometry, BaseGeometry]]:
    """(the ribbon's ink at the tip, its own outline away from the tip) for each tip of
    each of ``ribbons`` (with their widths) wider than ``tolerance``: a sliver left between
    paints is no line anyone drew."""
    ends = []
    for polygon, width in ribbons:
        if width <= tolerance:
            continue
        for tip in _ribbon_tips(polygon, width):
            ink = polygon.intersection(shapely.Point(tip).buffer(width + tolerance))
            ends.append((ink, _ribbon_far_part(polygon, tip, width, max_width)))
    return ends


def _ribbon_tips(polygon: Polygon, width: float) -> list[Point]:
    """The tips of a ribbon of mean ``width``: outline points where a circle 1.5 widths
    round crosses the ribbon once and across about its width (the ribbon leaves it one
    way), not twice (along its middle, it leaves ahead and behind) nor along half the
    circle (the edge of a blob). Each run of such points is one tip, at its middle."""
    ring = polygon.exterior
    count = int(min(RIBBON_SAMPLES, max(8, math.ceil(ring.length / width))))
    along = np.linspace(0.0, ring.length, count, endpoint=False)
    points = shapely.line_interpolate_point(ring, along)
    circles = shapely.boundary(shapely.buffer(points, 1.5 * width, quad_segs=8))
    # Merged: a circle's ring starts at its east point, which splits an arc drawn across it.
    crossing = shapely.line_merge(shapely.intersection(circles, polygon))
    # Once, and across a ribbon's width, not along a blob's edge (half the circle).
    once = (shapely.get_num_geometries(crossing) == 1) & (shapely.length(crossing) <= 2.0 * width)
    if once.all() or not once.any():
        return []
    # Runs of True around the ring, started after a False so that no run wraps.
    start = int(np.flatnonzero(~once)[0])
    order = np.roll(np.arange(count), -start)
    tips, run = [], []
    for i in [*order.tolist(), start]:
        if once[i]:
            run.append(i)
        elif run:
            middle = points[run[len(run) // 2]]
            tips.append((float(shapely.get_x(middle)), float(shapely.get_y(middle))))
            run = []
    return tips


def _ribbon_far_part(polygon: Polygon, tip: Point, width: float, max_width: float) -> BaseGeometry:
    """The ribbon's own outline more than a gap's reach from ``tip`` along it (both ways),
    and its holes: what the tip may close to on its own ribbon."""
    ring = LineString(polygon.exterior.coords)
    length = ring.length
    skip = 2.0 * (width + max_width) + width
    lines: list[BaseGeometry] = [LineString(h.coords) for h in polygon.interiors]
    if 2.0 * skip < length:
        at = ring.project(shapely.Point(tip))
        a, b = (at + skip) % length, (at - skip) % length
        pieces = [(a, b)] if a < b else [(a, length), (0.0, b)]
        lines += [shapely.ops.substring(ring, lo, hi) for lo, hi in pieces if hi > lo]
    lines = [g for g in lines if not g.is_empty and g.length > 0]
    return shapely.union_all(lines) if lines else shapely.Point(tip).buffer(0)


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
        return shapely.Point(end).buffer(0)
    # As the stroke paints it: its own caps and joins (round caps would narrow a butt's gap).
    return shapely.union_all(lines).buffer(half, cap_style=stroke_cap(shape), join_style=stroke_join(shape))


def suggested_size(width: float) -> float:
    """A round ``--close-gaps`` value just above a gap's width: 1.8 gives 2, 0.27 gives 0.3."""
    if width <= 0:
        return 0.0
    step = 10.0 ** math.floor(math.log10(width))
    return math.floor(width / step + 1.0) * step
