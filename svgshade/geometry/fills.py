"""The paint under a point: the fill of the topmost visible filled shape there.

This is the colour check of section 5.1 (an exact match, as in the paper):
a propagation candidate is kept only where the paint under it in frame n+1
is the paint under the seed in frame n.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import shapely
from shapely.geometry.base import BaseGeometry

from .visible import Painted


@dataclass(frozen=True, eq=False)
class FillIndex:
    """The visible filled shapes of a drawing, in paint order, indexed by an STR-tree.

    ``fills`` are (paint order, fill, fill polygon) for every visible filled
    shape outside the invisible-lines layer; ``tree`` indexes their polygons
    (``None`` when there are none).
    """

    fills: tuple[tuple[int, str, BaseGeometry], ...]
    tree: shapely.STRtree | None

    @classmethod
    def build(cls, painted: Sequence[Painted]) -> FillIndex:
        """The index of the fills of ``painted``: an ink map's visible map of every layer
        (:attr:`InkMap.painted <svgshade.geometry.areas.InkMap.painted>`), which already
        holds each shape's whole fill, in order."""
        fills = tuple(
            (p.order, p.shape.fill, p.fill) for p in painted if p.shape.fill is not None and not p.fill.is_empty
        )
        return cls(fills, shapely.STRtree([f[2] for f in fills]) if fills else None)

    def paint_at(self, point: Sequence[float]) -> str | None:
        """The fill of the topmost shape containing ``point`` (x, y), or ``None`` (no paint)."""
        if self.tree is None:
            return None
        where = shapely.Point(float(point[0]), float(point[1]))
        hits = [self.fills[i] for i in self.tree.query(where, predicate="intersects")]
        return max(hits, key=lambda f: f[0])[1] if hits else None
