"""Set operations on a drawing's geometry that GEOS's robustness failures never stop.

GEOS's overlay can fail on ordinary drawings: nearly coincident edges (an Inkscape 0.92
highlight drawn over its base with gradients), chained clones that land a hair apart, a
ring that touches itself at one corner (an Illustrator blend step). It raises
``Unable to determine overlay result geometry dimension`` or ``TopologyException``, and
a paint bucket must not stop there. Each operation here is tried as it is; on such a
failure it is repaired and tried again, in this order:

1. each input made valid (``make_valid``, keeping its polygons);
2. the operation snap-rounded to a grid (GEOS's OverlayNG with a fixed precision), of
   :data:`SNAP_SHARES` of the inputs' extent, finest first: far below a pixel, so what
   it changes is never seen;
3. each input cleaned by ``buffer(0)`` as well, on the coarsest grid.

Only when all of these fail is the original error raised. A shape whose own geometry
fails so (its fill, stroke or clip) is left out of the visible map, as if not drawn, with
a warning naming it (:func:`svgshade.geometry.visible.computed_or_left_out`): a paint
bucket goes on without the one shape rather than refuse the drawing. tests/test_overlay.py
holds each stage to an operation that fails as GEOS does until that stage's repair.

Used where a drawing's own geometry meets: fills, clips and even-odd rings (:mod:`ink`),
paints, translucent cuts and details (:mod:`areas`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

import shapely
from shapely.errors import GEOSException
from shapely.geometry import GeometryCollection, MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

#: The snapping grids tried, as shares of the inputs' larger extent.
SNAP_SHARES = (1e-12, 1e-9, 1e-6)


def intersection(a: BaseGeometry, b: BaseGeometry) -> BaseGeometry:
    return _robust(shapely.intersection, [a, b])


def difference(a: BaseGeometry, b: BaseGeometry) -> BaseGeometry:
    return _robust(shapely.difference, [a, b])


def union(a: BaseGeometry, b: BaseGeometry) -> BaseGeometry:
    return _robust(shapely.union, [a, b])


def symmetric_difference(a: BaseGeometry, b: BaseGeometry) -> BaseGeometry:
    return _robust(shapely.symmetric_difference, [a, b])


def intersection_of(geometries: Iterable[BaseGeometry]) -> BaseGeometry:
    """What all of ``geometries`` (at least one) cover, one pair at a time; once that is empty
    the rest are not taken, so that a generator of them is not built further (each key
    light's shadow, when the first leaves none)."""
    items = iter(geometries)
    common = next(items)
    for geometry in items:
        if common.is_empty:
            break
        common = intersection(common, geometry)
    return common


#: More cutters than this that meet the geometry are joined first (:func:`without`): each
#: difference costs the size of what is left, so one at a time is quadratic where a paint's
#: region spans a whole tiling under hundreds of lines (Inkscape's tesselation-P3: three
#: minutes, against one second for the union).
ONE_BY_ONE = 32


def without(geometry: BaseGeometry, cutters: Iterable[BaseGeometry]) -> BaseGeometry:
    """``geometry`` less each of ``cutters``, one at a time, each that still meets what is left.

    The same region as ``geometry`` less their union, for less where many cutters touch it
    and overlap each other mostly outside it (a body under twenty parts, a paint's fills
    under the ink): their union nodes each cutter against all the others; one at a time,
    only what crosses ``geometry`` is noded, and a cutter that meets nothing left is skipped.
    Past :data:`ONE_BY_ONE` cutters that meet it, it is cut once by their union."""
    meeting = [c for c in cutters if not c.is_empty and shapely.intersects(geometry, c)]
    if len(meeting) > ONE_BY_ONE:
        return difference(geometry, union_all(meeting))
    for i, cutter in enumerate(meeting):
        if geometry.is_empty:
            break
        if i == 0 or shapely.intersects(geometry, cutter):  # the first meets it: it was just asked
            geometry = difference(geometry, cutter)
    return geometry


def union_all(geometries: Sequence[BaseGeometry]) -> BaseGeometry:
    """The union of ``geometries`` (an empty polygon for none)."""
    if not geometries:
        return Polygon()
    return _robust(lambda *parts, **grid: shapely.union_all(list(parts), **grid), list(geometries))


def united(pieces: Sequence[BaseGeometry]) -> BaseGeometry:
    """The union of ``pieces`` (at least one, each an overlay's result, valid): the one piece as
    it is, with no overlay. :func:`union_all` of one geometry still overlays it (it cleans what
    is given), which on a receiver's clipped shadows cost as much as the clip."""
    return pieces[0] if len(pieces) == 1 else union_all(pieces)


def polygons_over(geometry: BaseGeometry, floor: float = 0.0) -> list[Polygon]:
    """The polygons of ``geometry`` larger than ``floor`` (square user units): what a clip
    leaves once its lines, points and crumbs are dropped."""
    if isinstance(geometry, Polygon):  # the usual clip: get_parts would copy its every vertex
        return [geometry] if not geometry.is_empty and geometry.area > floor else []
    return [g for g in shapely.get_parts(geometry) if isinstance(g, Polygon) and g.area > floor]


def joined_polygons(geometry: BaseGeometry, floor: float = 0.0, overlaid: bool = False) -> BaseGeometry:
    """:func:`polygons_over` as one geometry: a multipolygon of them, the one polygon, or an
    empty one. The polygons of one valid geometry (what an overlay returns) already meet at
    points at most, so they make a valid multipolygon as they are, without a union's overlay;
    an invalid geometry's are joined by a union. With ``overlaid`` (``geometry`` is what an
    overlay just returned, valid by construction) that is not asked: on a tone of a thousand
    vertices the question costs a tenth of a relight."""
    kept = polygons_over(geometry, floor)
    if overlaid and isinstance(geometry, MultiPolygon) and len(kept) == shapely.get_num_geometries(geometry):
        return geometry  # nothing dropped: the overlay's own multipolygon, not a copy of it
    joined = as_one(kept)
    return joined if len(kept) < 2 or overlaid or joined.is_valid else shapely.union_all(kept)


def as_one(polygons: Sequence[Polygon]) -> BaseGeometry:
    """``polygons`` (the pieces of one overlay's result, meeting at points at most) as one
    geometry, with no overlay: an empty polygon for none, the one polygon, or their multipolygon."""
    if len(polygons) < 2:
        return polygons[0] if polygons else Polygon()
    return shapely.multipolygons(polygons)


def _robust(operation: Callable[..., BaseGeometry], inputs: list[BaseGeometry]) -> BaseGeometry:
    try:
        return operation(*inputs)
    except GEOSException as failure:
        error = failure
    valid = [_valid(g) for g in inputs]
    try:
        return operation(*valid)
    except GEOSException:
        pass
    extent = max((_extent(g) for g in valid), default=0.0) or 1.0
    for share in SNAP_SHARES:
        try:
            return operation(*valid, grid_size=extent * share)
        except GEOSException:
            continue
    try:
        return operation(*[g.buffer(0) for g in valid], grid_size=extent * SNAP_SHARES[-1])
    except GEOSException:
        raise error from None


def _valid(geometry: BaseGeometry) -> BaseGeometry:
    """``geometry`` made valid, keeping only its polygons (a repair can leave lines)."""
    if geometry.is_empty or geometry.is_valid:
        return geometry
    repaired = shapely.make_valid(geometry)
    if isinstance(repaired, Polygon | MultiPolygon):
        return repaired
    if isinstance(repaired, GeometryCollection):
        polygons = [g for g in repaired.geoms if isinstance(g, Polygon | MultiPolygon) and not g.is_empty]
        return shapely.union_all(polygons) if polygons else Polygon()
    return Polygon()


def _extent(geometry: BaseGeometry) -> float:
    if geometry.is_empty:
        return 0.0
    x0, y0, x1, y1 = geometry.bounds
    return max(x1 - x0, y1 - y0, abs(x0), abs(y0), abs(x1), abs(y1))
