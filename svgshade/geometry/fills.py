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

from ..drawing import Drawing
from ..io.layers import DEFAULT_INVISIBLE_LAYER
from .areas import InkKey, InkMap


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
    def of(cls, drawing: Drawing, invisible_layer: str = DEFAULT_INVISIBLE_LAYER) -> FillIndex:
        """The fill index of ``drawing``, built once and kept in ``drawing.derived``."""
        key = invisible_layer.casefold()
        index = drawing.derived.get(FillIndex, key)
        if index is None:
            index = drawing.derived.keep(FillIndex, key, cls._build(drawing, invisible_layer))
        return index

    @classmethod
    def _build(cls, drawing: Drawing, invisible_layer: str) -> FillIndex:
        # The visible map of every layer already holds each shape's whole fill, in order.
        painted = InkMap.of(drawing, InkKey.of(None, invisible_layer)).painted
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


def paint_at(drawing: Drawing, point: Sequence[float], invisible_layer: str = DEFAULT_INVISIBLE_LAYER) -> str | None:
    """The fill of the topmost visible filled shape of ``drawing`` at ``point``, or ``None``."""
    return FillIndex.of(drawing, invisible_layer).paint_at(point)
