"""Region geometry: flattened curves, ink, the closed areas a paint bucket sees, ray casts.

Units are the drawing's root user units throughout. Arrays of points are
``(n, 2)`` floats; arrays of segments are ``(m, 4)`` floats ``x0, y0, x1, y1``.

The boundary of an area is what a paint bucket would see: the *ink* of strokes
(their width included, so strokes that merely touch close an area) and the
outlines of filled shapes (walls :data:`WALL` tolerances thick, so Kenney-style
filled silhouettes work too). An :class:`Area` is the connected piece of
ink-free canvas around a click; it must be bounded, or the click was on the
background or in an open area.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Iterable, Sequence

import numpy as np
import shapely
from shapely.geometry import LinearRing, LineString, Polygon, box
from shapely.geometry.base import BaseGeometry

from .drawing import Drawing, Shape
from .errors import SeedError
from .rays import StepGrid

#: Flattening tolerance as a fraction of the drawing's diagonal.
FLATNESS = 1.0 / 4000.0
#: Filled outlines and invisible lines become walls this many tolerances thick.
WALL = 1.0
#: The paper's "pixel" (minimum search interval, bilateral sigma_1) is this
#: fraction of the square root of the clicked area, so shading is scale invariant.
PIXEL_PER_ROOT_AREA = 1.0 / 200.0
#: A hole of the area smaller than this fraction of the area's outline is a
#: detail (an eye, a button): the shade passes under it instead of stopping.
DETAIL_FRACTION = 0.25

#: How many of the nearest touching ink polygons each peeling step cuts away.
_PEEL_BATCH = 16

_CAPS = {"butt": "flat", "round": "round", "square": "square"}
_JOINS = {"miter": "mitre", "miter-clip": "mitre", "round": "round", "bevel": "bevel", "arcs": "round"}


# --------------------------------------------------------------------------- flattening


def cubic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the cubic with control points ``p`` (4, 2), excluding the start.

    The count keeps every chord within ``tolerance`` of the curve (the chord
    error of a polynomial is at most max|B''| h^2 / 8 for parameter step h).
    """
    a = p[0] - 2 * p[1] + p[2]
    b = p[1] - 2 * p[2] + p[3]
    m = 6.0 * max(math.hypot(*a), math.hypot(*b))
    n = int(min(max(math.ceil(math.sqrt(m / (8.0 * tolerance))), 1), 512)) if m > 0 else 1
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    u = 1.0 - t
    return u**3 * p[0] + 3 * u * u * t * p[1] + 3 * u * t * t * p[2] + t**3 * p[3]


def quadratic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the quadratic with control points ``p`` (3, 2), excluding the start."""
    m = 2.0 * math.hypot(*(p[0] - 2 * p[1] + p[2]))
    n = int(min(max(math.ceil(math.sqrt(m / (8.0 * tolerance))), 1), 512)) if m > 0 else 1
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    u = 1.0 - t
    return u * u * p[0] + 2 * u * t * p[1] + t * t * p[2]


def drawing_tolerance(viewbox: Sequence[float]) -> float:
    """The flattening tolerance for a drawing of this viewBox (x, y, w, h)."""
    return math.hypot(viewbox[2], viewbox[3]) * FLATNESS


# --------------------------------------------------------------------------- ink


def _dedupe(points: np.ndarray, eps: float) -> np.ndarray:
    """Drop consecutive points closer than ``eps`` (shapely dislikes zero-length edges)."""
    if len(points) < 2:
        return points
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.hypot(*np.diff(points, axis=0).T) > eps
    return points[keep]


def shape_ink(shape: Shape, tolerance: float, *, as_wall: bool = False) -> list[BaseGeometry]:
    """The ink polygons of one shape: its stroke (with width) and the walls of its fill outline.

    ``as_wall`` treats every subpath as a thin wall whatever its paint (invisible lines).
    """
    wall = WALL * tolerance
    parts: list[BaseGeometry] = []
    stroked = shape.stroke is not None and shape.stroke_width > 0 and not as_wall
    filled = shape.fill is not None and not as_wall
    for pts, closed in zip(shape.subpaths, shape.closed):
        pts = _dedupe(pts, tolerance * 1e-3)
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
            cap = _CAPS.get(shape.linecap, "flat") if stroked else "round"
            if cap == "flat" and len(pts) == 1:
                continue  # a zero-length butt-capped stroke paints nothing
            join = _JOINS.get(shape.linejoin, "mitre") if stroked else "round"
            parts.append(
                line.buffer(width, quad_segs=8, cap_style=cap, join_style=join, mitre_limit=max(shape.miterlimit, 1.0))
            )
        if filled and ring_ok and not as_wall:
            parts.append(LinearRing(pts).buffer(wall, quad_segs=2))
    return [p for p in parts if not p.is_empty]


def shape_fill_area(shape: Shape, tolerance: float) -> BaseGeometry:
    """The painted fill of a shape as a polygon (even-odd of its closed subpaths)."""
    rings = [_dedupe(p, tolerance * 1e-3) for p in shape.subpaths]
    polys = [shapely.make_valid(Polygon(r)) for r in rings if len(r) >= 3]
    if not polys:
        return Polygon()
    out = polys[0]
    for p in polys[1:]:
        out = out.symmetric_difference(p)
    return out


# --------------------------------------------------------------------------- walls and ray casts


@dataclass(frozen=True, eq=False)
class Walls:
    """Straight segments a shade walk may not cross, with vectorised ray casts.

    ``start`` and ``edge`` are ``(m, 2)``: segment ``k`` runs from ``start[k]``
    to ``start[k] + edge[k]``. Walls made from rings also know, per segment,
    its ring (``ring``, (m,) ints), the arc length of its start along that
    ring (``along``, (m,)), and each ring's length (``ring_length``).
    """

    start: np.ndarray
    edge: np.ndarray
    ring: np.ndarray | None = None
    along: np.ndarray | None = None
    ring_length: np.ndarray | None = None

    @classmethod
    def from_rings(cls, rings: Iterable[np.ndarray]) -> "Walls":
        starts, edges, ring_ids, alongs, lengths = [], [], [], [], []
        for ring in rings:
            ring = np.asarray(ring, dtype=float)
            if len(ring) < 2:
                continue
            edge = np.diff(ring, axis=0)
            length = np.hypot(edge[:, 0], edge[:, 1])
            starts.append(ring[:-1])
            edges.append(edge)
            ring_ids.append(np.full(len(edge), len(lengths)))
            alongs.append(np.concatenate([[0.0], np.cumsum(length)[:-1]]))
            lengths.append(float(length.sum()))
        if not starts:
            return cls(np.zeros((0, 2)), np.zeros((0, 2)))
        return cls(
            np.concatenate(starts), np.concatenate(edges), np.concatenate(ring_ids), np.concatenate(alongs), np.array(lengths)
        )

    def wall_distance(self, a: tuple[int, float], b: tuple[int, float]) -> float:
        """The shorter way along the walls between two points given as (segment, u);
        infinite when they lie on different rings."""
        if self.ring is None or self.ring[a[0]] != self.ring[b[0]]:
            return math.inf
        length = np.hypot(*self.edge[[a[0], b[0]]].T)
        sa = self.along[a[0]] + a[1] * length[0]
        sb = self.along[b[0]] + b[1] * length[1]
        gap = abs(sa - sb)
        return float(min(gap, self.ring_length[self.ring[a[0]]] - gap))

    def __len__(self) -> int:
        return len(self.start)

    @cached_property
    def grid(self) -> StepGrid:
        """The walls bucketed for fast step-crossing tests (built once per area)."""
        return StepGrid(self.start, self.edge)

    def _line_hits(self, px: float, py: float, dx: float, dy: float) -> np.ndarray:
        """Parameters t of every crossing of the line P + t d with a wall segment."""
        ex, ey = self.edge[:, 0], self.edge[:, 1]
        wx = self.start[:, 0] - px
        wy = self.start[:, 1] - py
        denom = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (wx * ey - wy * ex) / denom
            u = (wx * dy - wy * dx) / denom
        ok = (u >= 0.0) & (u <= 1.0) & (denom != 0.0)
        return t[ok]

    def chord(self, point: np.ndarray, direction: np.ndarray) -> tuple[float, float] | None:
        """Distances to the first wall along ``+direction`` and ``-direction`` (both > 0).

        ``None`` when either ray escapes (the point is not enclosed).
        """
        t = self._line_hits(point[0], point[1], direction[0], direction[1])
        ahead = t[t > 1e-12]
        behind = t[t < -1e-12]
        if len(ahead) == 0 or len(behind) == 0:
            return None
        return float(ahead.min()), float(-behind.max())

    def first_hit(self, point: np.ndarray, direction: np.ndarray) -> float | None:
        """Distance to the first wall along ``+direction``, or ``None``."""
        t = self._line_hits(point[0], point[1], direction[0], direction[1])
        ahead = t[t > 1e-12]
        return float(ahead.min()) if len(ahead) else None

    def crosses(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the segment from ``a`` to ``b`` crosses any wall."""
        d = b - a
        t = self._line_hits(a[0], a[1], d[0], d[1])
        return bool(np.any((t > 1e-12) & (t <= 1.0)))


def segments_cross(a: np.ndarray, b: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> bool:
    """Whether segment a-b properly crosses any of the segments ``starts[k]``-``ends[k]``."""
    if len(starts) == 0:
        return False
    d = b - a
    e = ends - starts
    w = starts - a
    denom = d[0] * e[:, 1] - d[1] * e[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / denom
        u = (w[:, 0] * d[1] - w[:, 1] * d[0]) / denom
    eps = 1e-9
    return bool(np.any((denom != 0) & (t > eps) & (t < 1 - eps) & (u > eps) & (u < 1 - eps)))


# --------------------------------------------------------------------------- areas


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


@dataclass(frozen=True, eq=False)
class InkMap:
    """The bounding ink of a drawing (for one choice of layers), indexed for area look-ups.

    ``protect`` is ink the shades must not paint over although it does not
    bound them (the strokes and details of layers left out by ``layers``).
    """

    drawing: Drawing
    polygons: tuple[BaseGeometry, ...]
    tree: shapely.STRtree
    protect: BaseGeometry | None
    extent: tuple[float, float, float, float]
    # Areas found so far, by detail fraction: a click in a known area (the same
    # area in a light change, propagation candidates) reuses it.
    known: dict[float, list[Area]] = field(default_factory=dict, repr=False)

    @cached_property
    def boxes(self) -> np.ndarray:
        """(n, 4) bounds xmin, ymin, xmax, ymax of each ink polygon."""
        return shapely.bounds(np.asarray(self.polygons, dtype=object)).reshape(-1, 4)

    @classmethod
    def of(
        cls,
        drawing: Drawing,
        layers: Sequence[str] | None = None,
        invisible_layer: str = "invisible",
    ) -> "InkMap":
        """The (cached) ink map of ``drawing`` bounded by ``layers`` (all when ``None``)."""
        key = ("inkmap", tuple(sorted(l.casefold() for l in layers)) if layers else None, invisible_layer.casefold())
        cached = drawing.cache.get(key)
        if cached is None:
            cached = drawing.cache[key] = cls._build(drawing, layers, invisible_layer)
        return cached

    @classmethod
    def _build(cls, drawing: Drawing, layers: Sequence[str] | None, invisible_layer: str) -> "InkMap":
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
            extent = (xs[:, 0].min(), xs[:, 1].min(), xs[:, 2].max(), xs[:, 3].max())
        else:
            extent = drawing.bounds
        return cls(
            drawing=drawing,
            polygons=polygons,
            tree=shapely.STRtree(polygons),
            protect=shapely.union_all(protect) if protect else None,
            extent=tuple(float(v) for v in extent),
        )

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
            piece = next((g for g in getattr(rest, "geoms", [rest]) if g.covers(point)), None)
            if piece is None or piece.is_empty:
                return None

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
        known = self.known.setdefault(detail_fraction, [])
        for area in known:
            if area.polygon.contains(point):
                return replace(area, seed=(sx, sy))
        if any(self.polygons[i].covers(point) for i in self.tree.query(point)):
            raise SeedError(f"{where} is on a line of the drawing; click inside an area")
        x0, y0, x1, y1 = self.extent
        diag = max(math.hypot(x1 - x0, y1 - y0), self.drawing.tolerance)
        outside = not (x0 < sx < x1 and y0 < sy < y1)
        # Start small and double: each step unions only the ink near the seed.
        half = diag / 16.0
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


# --------------------------------------------------------------------------- colour under a point


def paint_at(drawing: Drawing, point: Sequence[float], invisible_layer: str = "invisible") -> str:
    """The fill of the topmost visible filled shape containing ``point``, or ``"none"``.

    This is the colour check of section 5.1 (an exact match, as in the paper).
    """
    key = ("fills", invisible_layer.casefold())
    cached = drawing.cache.get(key)
    if cached is None:
        fills = [
            (order, shape.fill, shape_fill_area(shape, drawing.tolerance))
            for order, shape in enumerate(drawing.shapes)
            if shape.fill is not None and not shape.hidden and not shape.in_layer(invisible_layer)
        ]
        fills = [f for f in fills if not f[2].is_empty]
        tree = shapely.STRtree([f[2] for f in fills]) if fills else None
        cached = drawing.cache[key] = (fills, tree)
    fills, tree = cached
    if tree is None:
        return "none"
    where = shapely.Point(float(point[0]), float(point[1]))
    hits = [fills[i] for i in tree.query(where, predicate="intersects")]
    return max(hits, key=lambda f: f[0])[1] if hits else "none"
