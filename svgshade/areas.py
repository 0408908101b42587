"""Areas: the closed pieces of canvas a paint bucket sees, around a click.

Units are the drawing's root user units throughout; points are ``(n, 2)``
float arrays. The boundary of an area is the drawing's ink (:mod:`svgshade.ink`).
An :class:`Area` is the connected piece of ink-free canvas around a click;
it must be bounded, or the click was on the background or in an open area.
Holes smaller than :data:`DETAIL_FRACTION` of the area are details (eyes,
buttons): the shade walks under them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from .drawing import Drawing
from .errors import SeedError
from .ink import shape_fill_area, shape_ink
from .layers import DEFAULT_INVISIBLE_LAYER
from .rays import Walls

#: The paper's "pixel" (minimum search interval, bilateral sigma_1) is this
#: fraction of the square root of the clicked area, so shading is scale invariant.
PIXEL_PER_ROOT_AREA = 1.0 / 200.0
#: A hole of the area smaller than this fraction of the area's outline is a
#: detail (an eye, a button): the shade passes under it instead of stopping.
DETAIL_FRACTION = 0.25
#: How many of the nearest touching ink polygons each peeling step cuts away.
_PEEL_BATCH = 16
#: The first window around a click is this share of the drawing's diagonal; it doubles.
_FIRST_WINDOW = 1.0 / 16.0


@dataclass(frozen=True, eq=False)
class Area:
    """A closed area of the drawing, as a paint bucket clicked at ``seed`` sees it.

    ``polygon`` is the ink-free region (its holes are the ink and shapes inside
    it); ``outline`` is the same without holes. ``walls`` are the edges a shade
    walk respects: the outline and the holes that are not details. ``pixel``
    is the paper's pixel for this area, in user units.
    """

    seed: tuple[float, float]
    polygon: Polygon
    outline: Polygon
    walls: Walls
    details: tuple[Polygon, ...]
    pixel: float

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Boolean (n,) mask of ``points`` (n, 2) inside the area."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return shapely.contains_xy(self.polygon, pts[:, 0], pts[:, 1])


@dataclass(frozen=True)
class InkKey:
    """Which ink bounds areas: the bounding layers (``None``: all), casefolded and sorted,
    and the invisible-lines layer."""

    layers: tuple[str, ...] | None
    invisible_layer: str

    @classmethod
    def of(cls, layers: Sequence[str] | None, invisible_layer: str) -> InkKey:
        chosen = tuple(sorted(label.casefold() for label in layers)) if layers else None
        return cls(chosen, invisible_layer.casefold())


class InkMap:
    """The bounding ink of a drawing (for one choice of layers), indexed for area look-ups.

    ``polygons`` are the ink polygons, ``tree`` their STR-tree; ``protect`` is
    ink the shades must not paint over although it does not bound them (the
    strokes and details of layers left out by ``layers``); ``extent`` is
    (xmin, ymin, xmax, ymax) of the ink.

    An ink map keeps the areas it has found (``areas_found``, by detail
    fraction): a click in a known area (the same area under a light change,
    propagation candidates) reuses it. That cache is the one thing that changes.
    """

    def __init__(
        self,
        drawing: Drawing,
        polygons: tuple[BaseGeometry, ...],
        protect: BaseGeometry | None,
        extent: tuple[float, float, float, float],
    ) -> None:
        self.drawing = drawing
        self.polygons = polygons
        self.tree = shapely.STRtree(polygons)
        self.protect = protect
        self.extent = extent
        self.areas_found: dict[float, list[Area]] = {}

    @cached_property
    def boxes(self) -> np.ndarray:
        """(n, 4) bounds xmin, ymin, xmax, ymax of each ink polygon."""
        return shapely.bounds(np.asarray(self.polygons, dtype=object)).reshape(-1, 4)

    @classmethod
    def of(
        cls,
        drawing: Drawing,
        layers: Sequence[str] | None = None,
        invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
    ) -> InkMap:
        """The ink map of ``drawing`` bounded by ``layers`` (all when ``None``), built once
        and kept in ``drawing.derived``."""
        key = InkKey.of(layers, invisible_layer)
        inkmap = drawing.derived.inkmaps.get(key)
        if inkmap is None:
            inkmap = drawing.derived.inkmaps[key] = cls._build(drawing, layers, invisible_layer)
        return inkmap

    @classmethod
    def _build(cls, drawing: Drawing, layers: Sequence[str] | None, invisible_layer: str) -> InkMap:
        tol = drawing.tolerance
        bounding: list[BaseGeometry] = []
        protect: list[BaseGeometry] = []
        for shape in drawing.shapes:
            invisible = shape.in_layer(invisible_layer)
            if invisible:
                # Invisible lines close areas even in a hidden layer, and are never drawn.
                bounding.extend(shape_ink(shape, tol, as_wall=True))
                continue
            if shape.hidden:
                continue
            if layers is None or any(shape.in_layer(name) for name in layers):
                bounding.extend(shape_ink(shape, tol))
            else:
                protect.extend(shape_ink(shape, tol))
                if shape.fill is not None:
                    protect.append(shape_fill_area(shape, tol))
        polygons = tuple(bounding)
        if polygons:
            xs = shapely.bounds(np.array(polygons, dtype=object))
            extent = (float(xs[:, 0].min()), float(xs[:, 1].min()), float(xs[:, 2].max()), float(xs[:, 3].max()))
        else:
            extent = drawing.bounds
        return cls(drawing, polygons, shapely.union_all(protect) if protect else None, extent)

    def _piece(self, window: Polygon, point: shapely.Point) -> BaseGeometry | None:
        """The ink-free piece of ``window`` containing ``point`` (None when on ink).

        Peels ink off the piece nearest first, and only ink that still touches
        it: once the enclosing strokes are cut away, the ink outside (however
        much there is) no longer touches the piece and costs nothing.
        """
        piece: BaseGeometry = window
        px, py = point.x, point.y
        done: set[int] = set()
        while True:
            touching = [i for i in self.tree.query(piece, predicate="intersects").tolist() if i not in done]
            if not touching:
                return piece
            # Nearest first by bounding box: order only affects speed, never the result.
            box_of = self.boxes[touching]
            gap = np.maximum(np.maximum(box_of[:, :2] - (px, py), (px, py) - box_of[:, 2:]), 0.0)
            near = np.asarray(touching)[np.argsort(np.hypot(gap[:, 0], gap[:, 1]))]
            batch = near[:_PEEL_BATCH].tolist()
            done.update(batch)
            rest = piece.difference(shapely.union_all([self.polygons[i] for i in batch]))
            found = next((g for g in getattr(rest, "geoms", [rest]) if g.covers(point)), None)
            if found is None or found.is_empty:
                return None
            piece = found

    def area_at(self, seed: Sequence[float], detail_fraction: float = DETAIL_FRACTION) -> Area:
        """The closed area around ``seed`` (x, y).

        Grows a window around the seed until the ink-free piece containing it
        no longer reaches the window's edge. Raises :class:`SeedError` when the
        seed is on ink, or its piece reaches past the drawing (background, open area).
        """
        sx, sy = float(seed[0]), float(seed[1])
        where = f"seed ({sx:g}, {sy:g})"
        if not (math.isfinite(sx) and math.isfinite(sy)):
            raise SeedError(f"{where} is not a finite point")
        point = shapely.Point(sx, sy)
        known = self.areas_found.setdefault(detail_fraction, [])
        for area in known:
            if area.polygon.contains(point):
                return replace(area, seed=(sx, sy))
        if any(self.polygons[i].covers(point) for i in self.tree.query(point)):
            raise SeedError(f"{where} is on a line of the drawing; click inside an area")
        x0, y0, x1, y1 = self.extent
        diag = max(math.hypot(x1 - x0, y1 - y0), self.drawing.tolerance)
        outside = not (x0 < sx < x1 and y0 < sy < y1)
        # Start small and double: each step unions only the ink near the seed.
        half = diag * _FIRST_WINDOW
        eps = self.drawing.tolerance * 1e-3
        while True:
            window = box(sx - half, sy - half, sx + half, sy + half)
            covers_all = sx - half < x0 and sy - half < y0 and sx + half > x1 and sy + half > y1
            piece = self._piece(window, point)
            if piece is None:
                raise SeedError(f"{where} is on a line of the drawing; click inside an area")
            px0, py0, px1, py1 = piece.bounds
            open_edge = (
                px0 <= sx - half + eps or py0 <= sy - half + eps or px1 >= sx + half - eps or py1 >= sy + half - eps
            )
            if not open_edge:
                break
            if covers_all or outside:
                raise SeedError(
                    f"{where} is not inside a closed area (it is on the background, or the area around it is open)"
                )
            half *= 2.0
        if not isinstance(piece, Polygon):  # a piece of a difference that covers a point
            raise SeedError(f"{where} is on a line of the drawing; click inside an area")
        area = make_area((sx, sy), piece, detail_fraction)
        known.append(area)
        return area


def make_area(seed: tuple[float, float], polygon: Polygon, detail_fraction: float = DETAIL_FRACTION) -> Area:
    """Split a free-space polygon's holes into details and walls, and size its pixel."""
    outline = Polygon(polygon.exterior)
    details, wall_rings = [], [np.asarray(polygon.exterior.coords)]
    for hole in polygon.interiors:
        hole_poly = Polygon(hole)
        if hole_poly.area < detail_fraction * outline.area:
            details.append(hole_poly)
        else:
            wall_rings.append(np.asarray(hole.coords))
    return Area(
        seed=seed,
        polygon=polygon,
        outline=outline,
        walls=Walls.from_rings(wall_rings),
        details=tuple(details),
        pixel=math.sqrt(outline.area) * PIXEL_PER_ROOT_AREA,
    )
