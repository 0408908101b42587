"""Ink: the painted geometry of one shape, as shapely polygons in root user units.

The ink of a stroke is the stroke itself, its width, caps and joins included,
so strokes that merely touch close an area. A fill is the polygon its closed
subpaths enclose (even-odd). Invisible lines are thin walls, :data:`WALL`
tolerances thick, whatever their paint. What of all this is *visible*, in
painter's order, is :mod:`svgshade.geometry.visible`'s business.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Literal

import numpy as np
import shapely
import shapely.ops
from shapely.errors import GEOSException
from shapely.geometry import LinearRing, LineString, Polygon
from shapely.geometry.base import BaseGeometry

from ..drawing import Shape
from ..errors import InputError
from . import overlay

Cap = Literal["round", "square", "flat"]
Join = Literal["round", "mitre", "bevel"]

#: Invisible lines become walls this many tolerances thick (half on each side).
WALL = 1.0

_CAPS: dict[str, Cap] = {"butt": "flat", "round": "round", "square": "square"}
_JOINS: dict[str, Join] = {"miter": "mitre", "miter-clip": "mitre", "round": "round", "bevel": "bevel", "arcs": "round"}
#: Consecutive points closer than this many tolerances are one point.
_SAME_POINT = 1e-3


def _dedupe(points: np.ndarray, eps: float) -> np.ndarray:
    """Drop consecutive points closer than ``eps`` (shapely dislikes zero-length edges)."""
    if len(points) < 2:
        return points
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.hypot(*np.diff(points, axis=0).T) > eps
    return points[keep]


def stroke_cap(shape: Shape) -> Cap:
    """The shapely cap style of a shape's stroke."""
    return _CAPS.get(shape.linecap, "flat")


def stroke_join(shape: Shape) -> Join:
    """The shapely join style of a shape's stroke."""
    return _JOINS.get(shape.linejoin, "mitre")


@contextmanager
def _computable(shape: Shape) -> Iterator[None]:
    """GEOS failing on a shape (``bad_alloc`` on a huge self-crossing outline) is that
    shape's fault: one line naming it (the caller adds the file), not a crash."""
    try:
        yield
    except GEOSException as exc:
        raise InputError(
            f"{shape.describe()}: its outline is too complex to compute ({exc})", None, shape.line
        ) from None


def shape_ink(shape: Shape, tolerance: float, *, as_wall: bool = False) -> list[BaseGeometry]:
    """The ink polygons of one shape's stroke (with width, caps and joins).

    ``as_wall`` treats every subpath as a thin wall whatever its paint (invisible lines).
    """
    with _computable(shape):
        return _shape_ink(shape, tolerance, as_wall)


def _shape_ink(shape: Shape, tolerance: float, as_wall: bool) -> list[BaseGeometry]:
    wall = WALL * tolerance
    parts: list[BaseGeometry] = []
    stroked = shape.stroke is not None and shape.stroke_width > 0 and shape.stroke_alpha > 0 and not as_wall
    for subpath, closed in zip(shape.subpaths, shape.closed, strict=True):
        pts = _dedupe(subpath, tolerance * _SAME_POINT)
        if len(pts) == 0:
            continue
        ring_ok = len(pts) >= 3
        if stroked or as_wall:
            if len(pts) == 1:
                line: BaseGeometry = shapely.Point(pts[0])
            elif closed and ring_ok:
                line = LinearRing(pts)
            else:
                line = LineString(pts)
            width = max(shape.stroke_width / 2.0, wall) if stroked else wall
            if stroked and shape.dashes and not isinstance(line, shapely.Point):
                line = _dashed(line, shape.dashes, shape.dash_offset)
                if line.is_empty:
                    continue
            cap: Cap = stroke_cap(shape) if stroked else "round"
            if cap == "flat" and len(pts) == 1:
                continue  # a zero-length butt-capped stroke paints nothing
            join: Join = stroke_join(shape) if stroked else "round"
            parts.append(
                line.buffer(width, quad_segs=8, cap_style=cap, join_style=join, mitre_limit=max(shape.miterlimit, 1.0))
            )
    clip = clip_region(shape, tolerance) if not as_wall else None
    if clip is not None:
        parts = [overlay.intersection(p, clip) for p in parts]
    return [p for p in parts if not p.is_empty]


#: A stroke of more dashes than this is read as solid (a pattern far finer than the drawing).
MAX_DASHES = 100_000


def _dashed(line: BaseGeometry, dashes: tuple[float, ...], offset: float) -> BaseGeometry:
    """The dashes of a stroke along ``line``: the "on" stretches of the pattern ``dashes``
    (even length, user units), starting ``offset`` into it; gaps between them are bare."""
    period = sum(dashes)
    length = line.length
    if length <= 0 or length / period * len(dashes) > MAX_DASHES:
        return line
    ring = line if isinstance(line, LineString) else LineString(line.coords)
    pieces = []
    at = -(offset % period)
    while at < length:
        for k in range(0, len(dashes), 2):
            start, end = at, at + dashes[k]
            if end > 0 and start < length and dashes[k] > 0:
                pieces.append(shapely.ops.substring(ring, max(start, 0.0), min(end, length)))
            at += dashes[k] + dashes[k + 1]
    kept = [p for p in pieces if not p.is_empty]
    return shapely.MultiLineString([p for p in kept if p.geom_type == "LineString"]) if kept else LineString()


def _even_odd(rings: tuple[np.ndarray, ...] | list[np.ndarray], tolerance: float) -> BaseGeometry:
    """The area rings (each (n, 2)) enclose, even-odd."""
    cleaned = [_dedupe(p, tolerance * _SAME_POINT) for p in rings]
    polys = [shapely.make_valid(Polygon(r)) for r in cleaned if len(r) >= 3]
    if not polys:
        return Polygon()
    out = polys[0]
    for p in polys[1:]:
        out = overlay.symmetric_difference(out, p)
    return out


def clip_region(shape: Shape, tolerance: float) -> BaseGeometry | None:
    """Where the shape's clip paths and masks let it paint (``None``: everywhere)."""
    if not shape.clips:
        return None
    region: BaseGeometry | None = None
    for clip in shape.clips:
        inside = overlay.union_all([_even_odd(child, tolerance) for child in clip]) if clip else Polygon()
        region = inside if region is None else overlay.intersection(region, inside)
    return region


def shape_fill_area(shape: Shape, tolerance: float) -> BaseGeometry:
    """The painted fill of a shape as a polygon (even-odd of its closed subpaths), clipped."""
    with _computable(shape):
        out = _even_odd(shape.subpaths, tolerance)
        clip = clip_region(shape, tolerance)
        return out if clip is None or out.is_empty else overlay.intersection(out, clip)
