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

from .drawing import Shape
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


def paint_in_order(shapes: Sequence[tuple[int, Shape]], tolerance: float) -> list[Painted]:
    """Each shape's whole and visible geometry, for (paint order, shape) pairs in that order.

    The covers of the shapes above one are looked up in an STR-tree, so a shape is
    only cut by the few that overlap it: the cost grows with the overlaps, not with
    the square of the shape count.
    """
    fills: list[BaseGeometry] = []
    strokes: list[BaseGeometry] = []
    for _, shape in shapes:
        fills.append(shape_fill_area(shape, tolerance) if shape.fill is not None and shape.fill_alpha > 0 else _EMPTY)
        ink = shape_ink(shape, tolerance)
        strokes.append(shapely.union_all(ink) if ink else _EMPTY)
    covers = [_cover(shape, f, s) for (_, shape), f, s in zip(shapes, fills, strokes, strict=True)]
    tree = shapely.STRtree(covers)
    painted = []
    for i, ((order, shape), fill, stroke) in enumerate(zip(shapes, fills, strokes, strict=True)):
        whole = [g for g in (fill, stroke) if not g.is_empty]
        above: list[BaseGeometry] = []
        if whole:
            boxes = np.array([g.bounds for g in whole])
            bounds = shapely.box(*boxes[:, :2].min(axis=0), *boxes[:, 2:].max(axis=0))
            above = [covers[j] for j in tree.query(bounds, predicate="intersects").tolist() if j > i]
        hidden_above = _union(above)
        visible_stroke = stroke.difference(hidden_above) if not stroke.is_empty and above else stroke
        visible_fill = fill
        if not fill.is_empty:
            over_fill = [g for g in (hidden_above, stroke) if not g.is_empty]
            if over_fill:
                visible_fill = fill.difference(_union(over_fill))
        painted.append(Painted(order, shape, fill, stroke, visible_fill, visible_stroke))
    return painted
