"""What is visible, in painter's order: the drawing as a paint bucket sees it.

Shapes are painted in document order (through groups, layers and ``<use>``),
each its fill and then its stroke:

* opaque paint hides what is below it;
* translucent paint (an alpha below 1, from ``opacity``, ``fill-opacity`` or
  ``stroke-opacity``, or a gradient with a stop not opaque) hides nothing but changes
  the colour: its edges bound areas, and the edges under it still show through;
* but a gradient fill that fades out before its own outline (a blush, a glow, the soft
  shading layers of Noto's and Fluent's emoji) has no edge to see: it bounds nothing
  (:attr:`Painted.edge_seen`);
* hidden shapes (``display:none``, ``visibility:hidden``, zero opacity) neither
  hide nor bound anything: the reader leaves them out of here.

A stroke is ink whatever its alpha: a line bounds areas. Geometry is shapely,
in root user units.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TypeVar

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..drawing import Shape
from ..errors import InputError
from ..io.gradients import PlacedGradient, stops_opaque
from ..paint import HEX_COLOUR
from . import overlay
from .ink import shape_fill_area, shape_ink
from .outlines import meeting_outlines

#: An alpha at or above this is opaque.
OPAQUE = 0.999
#: A faded group at this opacity or more over other paint is a faded layer: the eye reads its own
#: stacking (its colours outweigh what shows through). Below it, it is a veil over that paint:
#: Noto's shading layers (0.2), Fluent's motion ghosts over a shaking face (0.4-0.5).
FADED_LAYER_ALPHA = 0.55
#: Alphas are compared to this many decimals when telling paints apart.
ALPHA_DECIMALS = 3

#: A visible paint, compared by value: the fill and its alpha.
PaintKey = tuple[str, float]

_EMPTY: BaseGeometry = Polygon()
#: What a shape left out has of a fill, and of ink (never added to: shared).
NO_FILL: BaseGeometry = _EMPTY
NO_INK: list[BaseGeometry] = []

T = TypeVar("T")


@dataclass(frozen=True, eq=False)
class SeenThrough:
    """A flat opaque paint drawn before a faded group, where it shows through a fill of the
    group that is a paint of its own (:attr:`Painted.seen_through`): its colour (``#rrggbb``)
    and where (root user units)."""

    colour: str
    geometry: BaseGeometry


@dataclass(frozen=True, eq=False)
class Painted:
    """One shape's painted geometry, whole and visible.

    ``order`` is its place in painter's order; ``fill`` and ``stroke`` are its
    whole fill and stroke ink (hidden parts included), ``visible_fill`` and
    ``visible_stroke`` what of them no opaque paint above covers (a shape's own
    stroke covers its own fill). ``own_paint``: a translucent flat fill that is a paint of its
    own, not a veil (:func:`_own_paints`): over bare canvas, or a faded group's shape opaque of
    its own. ``seen_through``: for one of the latter over paint drawn before its group, those
    paints where they show through it (what lies outside them is over the page).
    """

    order: int
    shape: Shape
    fill: BaseGeometry
    stroke: BaseGeometry
    visible_fill: BaseGeometry
    visible_stroke: BaseGeometry
    left_out: str | None = None  # GEOS failed on the shape, repairs and all (the line naming it): it paints nothing
    own_paint: bool = False
    seen_through: tuple[SeenThrough, ...] = ()

    @cached_property
    def paint(self) -> PaintKey | None:
        """The fill's paint, or ``None`` for a shape without a visible fill."""
        if self.shape.fill is None or self.fill.is_empty:
            return None
        return (self.shape.fill, round(self.shape.fill_alpha, ALPHA_DECIMALS))

    @property
    def translucent(self) -> bool:
        """Whether the fill is a veil over other paint: translucent, and no paint of its own."""
        return not self.own_paint and not fill_opaque(self.shape)

    @cached_property
    def edge_seen(self) -> bool:
        """Whether the fill's outline shows anywhere: everywhere but a gradient that has faded
        to :data:`UNSEEN_EDGE_ALPHA` or less all along what of its outline is visible (a
        translucent fill's edges bound areas, :mod:`svgshade.geometry.areas`; one no eye can
        see must not). Noto's blush is brightest near its top, which the eyes cover."""
        edge = self._visible_edge
        return edge is None or bool((edge[1] > UNSEEN_EDGE_ALPHA).any())

    def edge_seen_in(self, part: BaseGeometry, reach: float) -> bool:
        """Whether the fill's outline shows where it runs through ``part`` (a paint's piece it
        would cut), farther than ``reach`` from the part's own outline: a fading layer drawn
        on the outline of the face it shades (Fluent's) shows its edge there, along the face's
        edge, and fades out across the face, and the face is not cut where nothing shows."""
        edge = self._visible_edge
        if edge is None:
            return True
        points, alpha = edge
        seen = points[alpha > UNSEEN_EDGE_ALPHA]
        if not len(seen):
            return False
        inside = seen[shapely.contains_xy(part, seen[:, 0], seen[:, 1])]
        return bool(len(inside)) and bool((shapely.distance(part.boundary, shapely.points(inside)) > reach).any())

    @cached_property
    def _visible_edge(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Points (n, 2) along the visible part of a gradient fill's outline and the fill's
        opacity within its groups at each (n,), kept; ``None`` for a fill whose edge always
        shows (a flat one)."""
        placed = PlacedGradient.filling(self.shape)
        if placed is None or self.visible_fill.is_empty:
            return None
        along = _outline_samples(self.fill)
        shown = along[shapely.intersects_xy(self.visible_fill, along[:, 0], along[:, 1])]
        # Its opacity within its groups: a faded group fades the paint under the glaze with it,
        # and the edge shows against that paint as it does unfaded (a faded drawing has the
        # areas of the drawing unfaded).
        own_alpha = self.shape.fill_alpha / self.shape.group_alpha if self.shape.group_alpha > 0 else 0.0
        return shown, own_alpha * placed.opacity_at(shown)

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


#: A fading gradient's outline is unseen where its opacity there is at most this, all along it.
UNSEEN_EDGE_ALPHA = 0.1
#: Points taken along a fill's outline to tell whether it shows (:attr:`Painted.edge_seen`).
EDGE_SAMPLES = 256


def fill_opaque(shape: Shape) -> bool:
    """Whether a shape's fill hides what lies under it: opaque, and no gradient that fades."""
    return shape.fill_alpha >= OPAQUE and (shape.fill is None or stops_opaque(shape.fill))


def flat_translucent(shape: Shape) -> bool:
    """Whether a shape's fill is one flat colour painted translucent, unfiltered: a glaze over
    the paint under it (:mod:`svgshade.shading.coat`), or a paint of its own over bare canvas
    (:func:`_own_paints`). A gradient has no one colour, and a blurred fill no known edge."""
    return (
        shape.fill is not None
        and HEX_COLOUR.fullmatch(shape.fill) is not None
        and 0.0 < shape.fill_alpha < OPAQUE
        and not shape.filtered
    )


def _outline_samples(geometry: BaseGeometry) -> np.ndarray:
    """About :data:`EDGE_SAMPLES` points (n, 2) along ``geometry``'s rings, evenly spaced or
    closer (each ring's own vertices among them)."""
    rings = shapely.boundary([g for g in shapely.get_parts(geometry) if isinstance(g, Polygon)])
    step = float(shapely.length(rings).sum()) / EDGE_SAMPLES
    return shapely.get_coordinates(shapely.segmentize(rings, step) if step > 0 else rings)


def _covers_all(
    shape: Shape, fill: BaseGeometry, stroke: BaseGeometry, own_fill: bool = False, own_stroke: bool = False
) -> bool:
    """Whether a shape's cover (:func:`_cover`) is all it paints: no part of it translucent."""
    return (fill.is_empty or own_fill or fill_opaque(shape)) and (
        stroke.is_empty or own_stroke or shape.stroke_alpha >= OPAQUE
    )


def _cover(
    shape: Shape, fill: BaseGeometry, stroke: BaseGeometry, own_fill: bool = False, own_stroke: bool = False
) -> BaseGeometry:
    """What a shape hides of everything painted before it: its opaque parts, and its fill or
    stroke when that is a paint of its own (:func:`_own_paints`)."""
    parts = []
    if not fill.is_empty and (own_fill or fill_opaque(shape)):
        parts.append(fill)
    if not stroke.is_empty and (own_stroke or shape.stroke_alpha >= OPAQUE):
        parts.append(stroke)
    return _union(parts)


#: The segments of one piece of an outline, as the covers' index boxes them: few, so that
#: a piece's box holds little but its own segments (a ring's neighbours, not its insides).
PIECE_SEGMENTS = 1


#: A shape whose box meets more covers' boxes than this (a ring of a target, holding every
#: ring inside it) has its covers found through their outlines.
MANY_COVERS = 64
#: Once this many shapes have each met :data:`MANY_COVERS`, the drawing nests (a target, tree
#: rings, contour lines): the rest are answered by one sweep over every outline.
NESTED_SHAPES = 8
#: The sweep gives up past this many crossings an outline chain (a tangle of strokes, where
#: the segments' boxes are quick): the boxes answer then.
SWEEP_CROSSINGS = 2


class _Covers:
    """What each shape hides, indexed to find the covers that touch a shape in about the
    time the touching ones take, however the shapes nest.

    Most shapes meet few covers' boxes: those whose geometry meets the shape's box are
    taken (a superset of the touching ones, which cuts nothing more). A bounding-box index
    alone is quadratic on nested shapes, though: the box of a ring of a target holds every
    ring inside it. For a shape whose box meets over :data:`MANY_COVERS` boxes, a cover
    touches it when their outlines meet, when the cover lies inside it (a point of each of
    the cover's polygons inside it, one vectorised test) or when it lies inside the cover
    (a point of each of its polygons inside the cover). Whose outlines meet is found through
    the boxes of the outlines' single segments, which only neighbours share, for the first
    :data:`NESTED_SHAPES` such shapes; past them, by one sweep over every outline
    (:func:`~svgshade.geometry.outlines.meeting_outlines`): on nested rings the segments'
    boxes pair up as the square of the ring count, and the sweep does not.

    ``queries`` are, for each shape, geometries whose union is what it paints (its cover
    itself when that is all of it)."""

    def __init__(self, geometries: list[BaseGeometry], queries: list[list[BaseGeometry]]) -> None:
        self.geometries = geometries
        self.queries = queries
        self.array = np.asarray(geometries, dtype=object)
        self.whole = shapely.STRtree(geometries)
        self.nested = 0  # shapes that have met MANY_COVERS boxes so far

    def touching(self, shape: int) -> list[int]:
        """The indices of the covers that meet what ``shape`` paints (or, when few covers are
        near, its box), in order."""
        parts = self.queries[shape]
        if not parts:
            return []
        boxes = np.array([g.bounds for g in parts])
        bounds = shapely.box(*boxes[:, :2].min(axis=0), *boxes[:, 2:].max(axis=0))
        near_box = self.whole.query(bounds)
        if len(near_box) <= MANY_COVERS:
            return sorted(near_box[shapely.intersects(self.array[near_box], bounds)].tolist())
        self.nested += 1
        meeting = self.meeting if self.nested > NESTED_SHAPES else None
        met = meeting[shape] if meeting is not None else self._meeting_by_segments(parts)
        return sorted(met | self.nesting[shape])

    def _meeting_by_segments(self, parts: list[BaseGeometry]) -> set[int]:
        """The covers whose geometry meets one of ``parts`` and whose outline's segments'
        boxes meet the parts' (the others can only lie inside or around them)."""
        segments, owner = self.segments
        _, hits = segments.query(shapely.box(*_piece_boxes(parts)[0].T))
        near = np.unique(owner[hits])
        candidates = self.array[near]
        found: set[int] = set()
        for part in parts:
            shapely.prepare(part)
            found |= {int(j) for j in near[shapely.intersects(part, candidates)]}
        return found

    @cached_property
    def segments(self) -> tuple[shapely.STRtree, np.ndarray]:
        """The boxes of every cover's outline segments, indexed, and whose each is (k,)."""
        boxes, owner = _piece_boxes(self.geometries)
        return shapely.STRtree(shapely.box(*boxes.T)), owner

    @cached_property
    def meeting(self) -> list[set[int]] | None:
        """For each shape, the covers whose outlines meet those of what it paints: one sweep
        over every cover and every shape's own geometries (a shape's cover, when it is all
        the shape paints, stands for it); ``None`` when the outlines cross too often for a
        sweep (:data:`SWEEP_CROSSINGS`)."""
        covers = len(self.geometries)
        items: list[BaseGeometry] = list(self.geometries)
        asking: dict[int, int] = {}  # an item that stands for what a shape paints: that shape
        for shape, parts in enumerate(self.queries):
            for part in parts:
                if part is self.geometries[shape]:
                    asking[shape] = shape
                else:
                    asking[len(items)] = shape
                    items.append(part)
        pairs = meeting_outlines(items, crossings=SWEEP_CROSSINGS)
        if pairs is None:
            return None
        found: list[set[int]] = [set() for _ in self.geometries]
        for a, b in pairs:
            for item, other in ((a, b), (b, a)):
                if other < covers and item in asking:
                    found[asking[item]].add(other)
        return found

    @cached_property
    def nesting(self) -> list[set[int]]:
        """For each shape, the covers above it that lie inside what it paints or that what it
        paints lies inside, their outlines apart (a polygon's point inside the other), for
        every shape at once: each pair a box holds is tested in one vectorised call, the
        polygons prepared (a point in log time)."""
        found: list[set[int]] = [set() for _ in self.geometries]
        parts = [(shape, part) for shape, own in enumerate(self.queries) for part in own]
        if not parts:
            return found
        part_shape = np.array([shape for shape, _ in parts])
        part_array = np.asarray([part for _, part in parts], dtype=object)
        shapely.prepare(part_array)
        shapely.prepare(self.array)
        points, where, xy = self.points
        # A cover's point inside a part of a shape below it.
        part_index, point_index = points.query(part_array)
        above = where[point_index] > part_shape[part_index]
        part_index, point_index = part_index[above], point_index[above]
        inside = shapely.contains_xy(part_array[part_index], xy[point_index, 0], xy[point_index, 1])
        for shape, cover in zip(
            part_shape[part_index[inside]].tolist(), where[point_index[inside]].tolist(), strict=True
        ):
            found[shape].add(cover)
        # A part's point (one a polygon) inside a cover above its shape.
        polygons, polygon_part = shapely.get_parts(part_array, return_index=True)
        own = shapely.point_on_surface(polygons)
        point_index, cover_index = self.whole.query(own)
        above = cover_index > part_shape[polygon_part[point_index]]
        point_index, cover_index = point_index[above], cover_index[above]
        inside = shapely.intersects(self.array[cover_index], own[point_index])
        shapes = part_shape[polygon_part[point_index[inside]]]
        for shape, cover in zip(shapes.tolist(), cover_index[inside].tolist(), strict=True):
            found[shape].add(cover)
        return found

    @cached_property
    def points(self) -> tuple[shapely.STRtree, np.ndarray, np.ndarray]:
        """A point inside each polygon of each cover, indexed; whose each is (m,); and where
        (m, 2)."""
        polygons, owner = shapely.get_parts(self.array, return_index=True)
        present = ~shapely.is_empty(polygons)
        found = shapely.point_on_surface(polygons[present]) if present.any() else np.zeros(0, dtype=object)
        return shapely.STRtree(found), owner[present], shapely.get_coordinates(found).reshape(-1, 2)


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


def computed_or_left_out(compute: Callable[[], T], nothing: T, left_out: list[str]) -> T:
    """What ``compute`` gives of a shape's geometry (:func:`~svgshade.geometry.ink.shape_ink`,
    :func:`~svgshade.geometry.ink.shape_fill_area`), or ``nothing`` when GEOS fails on the
    shape even after every repair (:mod:`svgshade.geometry.overlay`), the line naming the
    shape (its line in the file included) and the failure added to ``left_out``: a paint
    bucket leaves out the one shape it cannot compute and goes on (the commands warn with
    that line), rather than refuse the whole drawing."""
    try:
        return compute()
    except InputError as error:  # the only one these raise: GEOS failing (ink._computable)
        left_out.append(error.message)
        return nothing


def _painted_geometry(shape: Shape, tolerance: float) -> tuple[BaseGeometry, BaseGeometry, str | None]:
    """A shape's whole fill and stroke, and ``None``; or nothing, and why it is left out."""
    why: list[str] = []
    filled = shape.fill is not None and shape.fill_alpha > 0
    fill = computed_or_left_out(lambda: shape_fill_area(shape, tolerance) if filled else _EMPTY, _EMPTY, why)
    ink = computed_or_left_out(lambda: shape_ink(shape, tolerance), NO_INK, why)
    if why:
        return _EMPTY, _EMPTY, why[0]
    return fill, shapely.union_all(ink) if ink else _EMPTY, None


def paint_in_order(shapes: Sequence[tuple[int, Shape]], tolerance: float) -> list[Painted]:
    """Each shape's whole and visible geometry, for (paint order, shape) pairs in that order.

    The covers of the shapes above one are looked up in an STR-tree by what the shape
    paints (its fill and its stroke, exactly), so a shape is only cut by those that touch
    it: the cost grows with the overlaps, not with the square of the shape count.
    """
    fills: list[BaseGeometry] = []
    strokes: list[BaseGeometry] = []
    left_out: list[str | None] = []
    for _, shape in shapes:
        fill, stroke, why = _painted_geometry(shape, tolerance)
        fills.append(fill)
        strokes.append(stroke)
        left_out.append(why)
    # Before the covers: a paint of its own hides its faded group's shapes under it.
    own = _own_paints([shape for _, shape in shapes], fills, strokes, tolerance)
    geometries, queries = [], []
    for i, ((_, shape), fill, stroke) in enumerate(zip(shapes, fills, strokes, strict=True)):
        own_fill, own_stroke = i in own.fills, i in own.strokes
        cover = _cover(shape, fill, stroke, own_fill, own_stroke)
        whole = [g for g in (fill, stroke) if not g.is_empty]
        geometries.append(cover)
        queries.append([cover] if whole and _covers_all(shape, fill, stroke, own_fill, own_stroke) else whole)
    covers = _Covers(geometries, queries)
    painted = []
    for i, ((order, shape), fill, stroke) in enumerate(zip(shapes, fills, strokes, strict=True)):
        above = [covers.geometries[j] for j in covers.touching(i) if j > i]
        visible_stroke = overlay.without(stroke, above)
        visible_fill = overlay.without(fill, [*above, stroke])
        through = own.fills.get(i, ())
        painted.append(
            Painted(order, shape, fill, stroke, visible_fill, visible_stroke, left_out[i], i in own.fills, through)
        )
    return painted


@dataclass(frozen=True)
class _OwnPaints:
    """What of a drawing's translucent paint is a paint of its own, hiding what lies under it
    (:func:`_own_paints`), by shape index: fills, each with the paints drawn before its faded
    group that show through it, and strokes."""

    fills: dict[int, tuple[SeenThrough, ...]]
    strokes: frozenset[int]


def _own_paints(
    shapes: Sequence[Shape], fills: Sequence[BaseGeometry], strokes: Sequence[BaseGeometry], tolerance: float
) -> _OwnPaints:
    """The translucent fills and strokes that are a paint of their own (:attr:`Painted.own_paint`),
    not a veil; each such fill with the paints drawn before its faded group that show through it
    (:func:`_seen_through`; none over bare canvas or over the group's own shapes only).

    Past the rule that translucent paint is a veil over the paint under it:

    - over nothing it veils nothing, and the eye sees its own colour on the page. A character
      whose layer or group is faded (``opacity="0.9"``, a Lottie fade-in, an Inkscape layer's
      opacity) is all translucent fills, and as veils it had no area to click;
    - a renderer composites a faded group before fading it, so within the group a shape opaque
      of its own hides the ones under it, and the group is one veil over what lies under it.
      A faded layer (a faded character over a background: :data:`FADED_LAYER_ALPHA` or more)
      is what the eye reads there: its shapes are its own paints, with its own stacking (an
      eye over the face is the face's detail, not a second veil over the background), and the
      background is hidden where the layer is. What shows through is kept for their tone
      colours (:attr:`Painted.seen_through`). A fainter group (a shading layer, a motion
      ghost) stays a veil over the paint under it.

    So a fill is a paint of its own when nothing drawn before it lies under it; when it is
    opaque of its own in a faded group and only the group's shapes lie under it; and when it is
    opaque of its own in a faded layer over paint. Only flat translucent fills are, and in a
    faded group what would hide what is under it unfaded (:func:`_may_be_own_paint`): a
    gradient that fades is a glow or a soft shading layer, whose edge :attr:`Painted.edge_seen`
    reads. A stroke opaque of its own in a faded group hides what is under it by the same rule
    (a faded outline hides the fill's edge under it, as it does unfaded); over bare canvas there
    is nothing for it to hide."""
    fill_candidates = [i for i, shape in enumerate(shapes) if not fills[i].is_empty and _may_be_own_paint(shape)]
    stroke_candidates = [
        i
        for i, shape in enumerate(shapes)
        if not strokes[i].is_empty and shape.stroke_alpha < OPAQUE and _opaque_of_its_own(shape.stroke_alpha, shape)
    ]
    if not fill_candidates and not stroke_candidates:
        return _OwnPaints({}, frozenset())
    run_start = _faded_runs(shapes)
    drawn = [(i, g) for i, pair in enumerate(zip(fills, strokes, strict=True)) for g in pair if not g.is_empty]
    tree = shapely.STRtree([g for _, g in drawn])

    def under(i: int, painted: BaseGeometry) -> tuple[list[tuple[int, BaseGeometry]], int | None]:
        """What is drawn under ``painted`` (shape ``i``'s fill or stroke), in painter's order,
        and the lowest of it, by shape index (``None``: nothing). The lowest says all: drawn
        before its group or not (a glaze over a tiled floor is not cut against every tile)."""
        floor = tolerance * painted.length  # an edge shared with a neighbour, flattened apart: no overlap
        near = [drawn[k] for k in sorted(tree.query(painted, predicate="intersects").tolist())]
        lowest = next((j for j, g in near if j < i and overlay.intersection(painted, g).area > floor), None)
        return near, lowest

    found: dict[int, tuple[SeenThrough, ...]] = {}
    for i in fill_candidates:
        shape = shapes[i]
        own_opaque = _opaque_of_its_own(shape.fill_alpha, shape)
        near, lowest = under(i, fills[i])
        if lowest is None or (own_opaque and lowest >= run_start[i]):
            found[i] = ()  # over bare canvas, or over its own group's shapes only
        elif own_opaque and shape.group_alpha >= FADED_LAYER_ALPHA:  # a faded layer over paint
            below = [j for j, g in near if j < run_start[i] and g is fills[j]]
            found[i] = _seen_through(shapes, fills, below, fills[i])
        # else a veil over the paint under it: translucent of its own, or in a faint group
    own_strokes = []
    for i in stroke_candidates:
        if shapes[i].group_alpha >= FADED_LAYER_ALPHA:
            own_strokes.append(i)
        else:
            _, lowest = under(i, strokes[i])
            if lowest is not None and lowest >= run_start[i]:
                own_strokes.append(i)  # over its own group's shapes only
    return _OwnPaints(found, frozenset(own_strokes))


def _may_be_own_paint(shape: Shape) -> bool:
    """Whether a shape's fill may be a paint of its own (:func:`_own_paints`): flat and
    translucent (:func:`flat_translucent`), or in a faded group what would hide what is under
    it unfaded: of no opacity of its own, flat or a gradient whose stops are all opaque, blurred
    or not (a faded Noto or Fluent character's face and its soft shading)."""
    if flat_translucent(shape):
        return True
    return shape.fill is not None and _opaque_of_its_own(shape.fill_alpha, shape) and stops_opaque(shape.fill)


def _opaque_of_its_own(alpha: float, shape: Shape) -> bool:
    """Whether paint of ``alpha`` (the shape's fill's or stroke's, its groups' fade included) is
    opaque but for the faded group it is in: a renderer paints it opaque within the group."""
    return shape.group_alpha < OPAQUE and alpha >= OPAQUE * shape.group_alpha


def _seen_through(
    shapes: Sequence[Shape], fills: Sequence[BaseGeometry], under: Sequence[int], fill: BaseGeometry
) -> tuple[SeenThrough, ...]:
    """The flat opaque paints among the fills ``under`` (indices in painter's order, drawn before
    the faded group of ``fill``) where they lie under ``fill``, the topmost taking its part
    first: what shows through the group there. A veil under it is passed over, and a gradient
    hides what lies under it but is left out (no one colour): the coat takes the page's tone
    colour where nothing is kept (:mod:`svgshade.shading.coat`)."""
    found = []
    rest = fill
    for j in reversed(under):
        if rest.is_empty:
            break
        if not fill_opaque(shapes[j]):
            continue
        part = overlay.intersection(rest, fills[j])
        colour = shapes[j].fill or ""
        if not part.is_empty and HEX_COLOUR.fullmatch(colour) is not None:
            found.append(SeenThrough(colour.lower(), part))
        rest = overlay.difference(rest, fills[j])
    return tuple(found)


def _faded_runs(shapes: Sequence[Shape]) -> list[int]:
    """For each shape, the first of the shapes in its faded group: the run of shapes in a row
    whose groups fade them alike (:attr:`Shape.group_alpha` below 1; a shape not faded by its
    groups is a run of its own). Two faded groups in a row faded alike are taken as one."""
    starts: list[int] = []
    for i, shape in enumerate(shapes):
        faded = shape.group_alpha < OPAQUE
        same = i > 0 and faded and abs(shapes[i - 1].group_alpha - shape.group_alpha) < 10.0**-ALPHA_DECIMALS
        starts.append(starts[-1] if same else i)
    return starts
