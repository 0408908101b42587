"""What is visible, in painter's order: the drawing as a paint bucket sees it.

Shapes are painted in document order (through groups, layers and ``<use>``),
each its fill and then its stroke:

* opaque paint hides what is below it;
* translucent paint (an alpha below 1, from ``opacity``, ``fill-opacity`` or
  ``stroke-opacity``) hides nothing but changes the colour: its edges bound
  areas, and the edges under it still show through;
* hidden shapes (``display:none``, ``visibility:hidden``, zero opacity) neither
  hide nor bound anything: the reader leaves them out of here.

A stroke is ink whatever its alpha: a line bounds areas. Geometry is shapely,
in root user units.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..drawing import Shape
from .ink import shape_fill_area, shape_ink

#: An alpha at or above this is opaque.
OPAQUE = 0.999
#: Alphas are compared to this many decimals when telling paints apart.
ALPHA_DECIMALS = 3

#: A visible paint, compared by value: the fill and its alpha.
PaintKey = tuple[str, float]

_EMPTY = Polygon()


@dataclass(frozen=True, eq=False)
class Painted:
    """One shape's painted geometry, whole and visible.

    ``order`` is its place in painter's order; ``fill`` and ``stroke`` are its
    whole fill and stroke ink (hidden parts included), ``visible_fill`` and
    ``visible_stroke`` what of them no opaque paint above covers (a shape's own
    stroke covers its own fill).
    """

    order: int
    shape: Shape
    fill: BaseGeometry
    stroke: BaseGeometry
    visible_fill: BaseGeometry
    visible_stroke: BaseGeometry

    @cached_property
    def paint(self) -> PaintKey | None:
        """The fill's paint, or ``None`` for a shape without a visible fill."""
        if self.shape.fill is None or self.fill.is_empty:
            return None
        return (self.shape.fill, round(self.shape.fill_alpha, ALPHA_DECIMALS))

    @property
    def translucent(self) -> bool:
        return self.shape.fill_alpha < OPAQUE

    @cached_property
    def footprint(self) -> BaseGeometry:
        """Everything the shape paints: its fill and its stroke, whole."""
        return _union([g for g in (self.fill, self.stroke) if not g.is_empty])


def _union(parts: list[BaseGeometry]) -> BaseGeometry:
    """The union of a few geometries (the common cases without union_all's overhead)."""
    if not parts:
        return _EMPTY
    if len(parts) == 1:
        return parts[0]
    if len(parts) == 2:
        return parts[0].union(parts[1])
    return shapely.union_all(parts)


def _cover(shape: Shape, fill: BaseGeometry, stroke: BaseGeometry) -> BaseGeometry:
    """What a shape hides of everything painted before it: its opaque parts."""
    parts = []
    if not fill.is_empty and shape.fill_alpha >= OPAQUE:
        parts.append(fill)
    if not stroke.is_empty and shape.stroke_alpha >= OPAQUE:
        parts.append(stroke)
    return _union(parts)


#: The segments of one piece of an outline, as the covers' index boxes them: few, so that
#: a piece's box holds little but its own segments (a ring's neighbours, not its insides).
PIECE_SEGMENTS = 1


#: A shape whose box meets more covers' boxes than this (a ring of a target, holding every
#: ring inside it) has its covers found through the pieces of their outlines.
MANY_COVERS = 64


class _Covers:
    """What each shape hides, indexed to find the covers that touch a geometry in about the
    time the touching ones take, however the shapes nest.

    Most shapes meet few covers' boxes: those whose geometry meets the shape's box are
    taken (a superset of the touching ones, which cuts nothing more). A bounding-box index
    alone is quadratic on nested shapes, though: the box of a ring of a target holds every
    ring inside it. For a shape whose box meets over :data:`MANY_COVERS` boxes, a cover
    touches it when their outlines meet (found through boxes of the outlines' single
    segments, which only neighbours share; built the first time it is needed), when the
    cover lies inside it (the cover's point inside it, one vectorised test) or when it lies
    inside the cover (its point inside the cover)."""

    def __init__(self, geometries: list[BaseGeometry]) -> None:
        self.geometries = geometries
        self.array = np.asarray(geometries, dtype=object)
        self.whole = shapely.STRtree(geometries)

    def touching(self, parts: list[BaseGeometry]) -> list[int]:
        """The indices of the covers that meet ``parts`` (or, when few covers are near, their
        box), in order."""
        boxes = np.array([g.bounds for g in parts])
        bounds = shapely.box(*boxes[:, :2].min(axis=0), *boxes[:, 2:].max(axis=0))
        near_box = self.whole.query(bounds)
        if len(near_box) <= MANY_COVERS:
            return sorted(near_box[shapely.intersects(self.array[near_box], bounds)].tolist())
        found: set[int] = set()
        segments, owner = self.segments
        points, where, xy = self.points
        _, hits = segments.query(shapely.box(*_piece_boxes(parts)[0].T))
        near = np.unique(owner[hits])
        candidates = self.array[near]
        for part in parts:
            shapely.prepare(part)
            found |= {int(j) for j in near[shapely.intersects(part, candidates)]}
            inside = points.query(shapely.box(*part.bounds))
            found |= {int(where[k]) for k in inside[shapely.contains_xy(part, *xy[inside].T)]}
            found |= set(self.whole.query(shapely.point_on_surface(part), predicate="intersects").tolist())
        return sorted(found)

    @cached_property
    def segments(self) -> tuple[shapely.STRtree, np.ndarray]:
        """The boxes of every cover's outline segments, indexed, and whose each is (k,)."""
        boxes, owner = _piece_boxes(self.geometries)
        return shapely.STRtree(shapely.box(*boxes.T)), owner

    @cached_property
    def points(self) -> tuple[shapely.STRtree, np.ndarray, np.ndarray]:
        """A point inside each cover that has one, indexed; whose each is (m,); and where
        (m, 2)."""
        present = np.array([not g.is_empty for g in self.geometries], dtype=bool)
        found = shapely.point_on_surface(self.array[present]) if present.any() else np.zeros(0, dtype=object)
        return shapely.STRtree(found), np.nonzero(present)[0], shapely.get_coordinates(found).reshape(-1, 2)


def _piece_boxes(geometries: Sequence[BaseGeometry]) -> tuple[np.ndarray, np.ndarray]:
    """Boxes (k, 4: x0, y0, x1, y1) of the pieces of :data:`PIECE_SEGMENTS` segments of every
    ring of ``geometries``, and the index of the geometry each belongs to (k,): all at once,
    in numpy."""
    parts, owner_of_part = shapely.get_parts(np.asarray(geometries, dtype=object), return_index=True)
    rings, part_of_ring = shapely.get_rings(parts, return_index=True)
    if len(rings) == 0:
        return np.zeros((0, 4)), np.zeros(0, dtype=int)
    xy, ring_of_point = shapely.get_coordinates(rings, return_index=True)
    same = ring_of_point[:-1] == ring_of_point[1:]  # a segment joins two points of one ring
    ring = ring_of_point[:-1][same]
    low = np.minimum(xy[:-1], xy[1:])[same]
    high = np.maximum(xy[:-1], xy[1:])[same]
    first = np.searchsorted(ring, ring)  # each segment's ring's first segment
    piece = ring * (len(xy) + 1) + (np.arange(len(ring)) - first) // PIECE_SEGMENTS
    starts = np.concatenate([[0], np.nonzero(np.diff(piece))[0] + 1])
    boxes = np.hstack([np.minimum.reduceat(low, starts), np.maximum.reduceat(high, starts)])
    return boxes, owner_of_part[part_of_ring[ring[starts]]]


def paint_in_order(shapes: Sequence[tuple[int, Shape]], tolerance: float) -> list[Painted]:
    """Each shape's whole and visible geometry, for (paint order, shape) pairs in that order.

    The covers of the shapes above one are looked up in an STR-tree by what the shape
    paints (its fill and its stroke, exactly), so a shape is only cut by those that touch
    it: the cost grows with the overlaps, not with the square of the shape count.
    """
    fills: list[BaseGeometry] = []
    strokes: list[BaseGeometry] = []
    for _, shape in shapes:
        fills.append(shape_fill_area(shape, tolerance) if shape.fill is not None and shape.fill_alpha > 0 else _EMPTY)
        ink = shape_ink(shape, tolerance)
        strokes.append(shapely.union_all(ink) if ink else _EMPTY)
    covers = _Covers([_cover(shape, f, s) for (_, shape), f, s in zip(shapes, fills, strokes, strict=True)])
    painted = []
    for i, ((order, shape), fill, stroke) in enumerate(zip(shapes, fills, strokes, strict=True)):
        whole = [g for g in (fill, stroke) if not g.is_empty]
        above = [covers.geometries[j] for j in covers.touching(whole) if j > i] if whole else []
        hidden_above = _union(above)
        visible_stroke = stroke.difference(hidden_above) if not stroke.is_empty and above else stroke
        visible_fill = fill
        if not fill.is_empty:
            over_fill = [g for g in (hidden_above, stroke) if not g.is_empty]
            if over_fill:
                visible_fill = fill.difference(_union(over_fill))
        painted.append(Painted(order, shape, fill, stroke, visible_fill, visible_stroke))
    return painted
