"""Parts within one form: where a thin neck joins two blobs, the form is cut (the minima rule).

Past the paper: its areas are closed by lines, and one paint often fills several parts inside
one outline. Skin paints a face, its neck and a hand; one shirt colour paints a torso and its
sleeves. An artist shades each part as a volume of its own. Hoffman and Richards' minima rule
puts part boundaries at the outline's concave extremes. Singh, Seyranian and Hoffman's
short-cut rule pairs them by the shortest cut between them. Here a cut joins two concave
points of the outline across the inside. It is a neck when it is short beside the wider of the
two pieces it leaves, at most :data:`NECK_RATIO` of that piece's inscribed diameter. A head on
its neck is cut at the chin line, and a hand at its wrist. A peanut's shallow waist is not cut.

The cuts fold the form's surface as creases do (:func:`svgshade.geometry.surface.inflate`):
each part is inflated as a blob of its own, its silhouette running along the cut. They are
asked for with ``--parts`` (a shade's ``parts: true``), apart from the creases, and off by
default like them. Two shapes that touch are two areas already; this is for one area that
holds several parts.

Lines drawn in from the outline close parts too (:func:`lined_parts`). Line art often draws a
limb over its body with two strokes that run in from the outline and stop short of each other:
the Streamline monkey's arm is its sleeve's lower edge and its forearm's upper edge, each drawn
from the body's outline into it, the gap between their ends left open where the arm joins the
shoulder. Two such lines whose inner ends nearly meet close off a part, drawn in front of the
rest of its form: cast shadows (:mod:`svgshade.shading.cast`) let it shadow the rest.

Units: root user units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.errors
import shapely.ops
from shapely.geometry import LineString, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

#: A cut is a neck when it is at most this share of the inscribed diameter of the wider of
#: the two pieces it leaves.
NECK_RATIO = 0.5
#: The outline is simplified to this share of the square root of the form's area before its
#: concave points are found (a flattened curve's own wiggles are no concavity).
SIMPLIFY_SHARE = 0.01
#: A cut's ends turn inward by at least this many degrees, summed over the outline within
#: :data:`TURN_REACH` of them.
CONCAVE_DEGREES = 30.0
#: ...that reach, as a share of the square root of the form's area.
TURN_REACH = 0.08
#: A piece a cut leaves is at least this share of the form's area (no sliver is a part).
MIN_PART_SHARE = 0.02
#: The crease a cut becomes: this share of the square root of the form's area wide.
CUT_WIDTH_SHARE = 1e-3


def neck_cuts(silhouette: BaseGeometry) -> tuple[LineString, ...]:
    """The necks of each polygon of ``silhouette``, as segments from outline to outline
    through the inside, none crossing another; empty when it has none."""
    found: list[LineString] = []
    for polygon in shapely.get_parts(silhouette):
        if isinstance(polygon, Polygon) and not polygon.is_empty:
            found.extend(_necks(polygon))
    return tuple(found)


def _necks(polygon: Polygon) -> list[LineString]:
    scale = math.sqrt(polygon.area)
    bends = _bends(polygon)
    # No piece is wider than the form: a cut longer than this is no neck of any.
    longest = NECK_RATIO * 2 * _inscribed_radius(polygon)
    inside = polygon.buffer(1e-6 * scale)  # where a cut may run, its ends on the outline
    shapely.prepare(inside)
    cuts: list[tuple[float, LineString]] = []
    for i, a in enumerate(bends):
        for b in bends[i + 1 :]:
            if math.dist(a, b) <= longest:
                found = _neck(polygon, inside, a, b)
                if found is not None:
                    cuts.append(found)
    chosen: list[LineString] = []
    for _, cut in sorted(cuts, key=lambda pair: pair[0]):
        if not any(cut.intersects(other) for other in chosen):
            chosen.append(cut)
    return chosen


def _bends(polygon: Polygon) -> np.ndarray:
    """The points (k, 2) where ``polygon``'s outline bends inward (:func:`_concave_points`), on
    the outline simplified to :data:`SIMPLIFY_SHARE` of its size; none for an outline of fewer
    than four points so simplified."""
    scale = math.sqrt(polygon.area)
    ring = orient(Polygon(polygon.exterior), 1.0).exterior.simplify(SIMPLIFY_SHARE * scale)
    points = np.asarray(ring.coords)[:-1]
    if len(points) < 4:
        return np.empty((0, 2))
    return points[_concave_points(points, TURN_REACH * scale)]


def _concave_points(points: np.ndarray, reach: float) -> list[int]:
    """The vertices of a counter-clockwise ring (k, 2) where the outline bends inward: the
    turn summed within ``reach`` along the ring past :data:`CONCAVE_DEGREES`, one vertex (the
    most inward, itself a right turn) a bend."""
    ahead = np.roll(points, -1, axis=0) - points
    behind = points - np.roll(points, 1, axis=0)
    turn = np.arctan2(behind[:, 0] * ahead[:, 1] - behind[:, 1] * ahead[:, 0], (behind * ahead).sum(axis=1))
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*ahead.T))])
    total, length = along[-1], along[:-1]
    # Each vertex's summed turn: the vertices within ``reach`` of it along the ring, either way,
    # from running sums over the ring laid out three times (once each side for the wrap).
    if 2 * reach >= total:
        summed = np.full(len(points), turn.sum())
    else:
        laid = np.concatenate([length - total, length, length + total])
        running = np.concatenate([[0.0], np.cumsum(np.tile(turn, 3))])
        first = np.searchsorted(laid, length - reach, side="left")
        past = np.searchsorted(laid, length + reach, side="right")
        summed = running[past] - running[first]
    inward = -summed  # a right turn on a counter-clockwise ring is concave

    def apart(i: int, j: int) -> float:
        gap = abs(float(length[i] - length[j]))
        return min(gap, total - gap)

    # The most inward vertex of each bend: the strongest first, none within ``reach`` of one kept.
    kept: list[int] = []
    for i in np.argsort(-inward).tolist():
        if inward[i] < math.radians(CONCAVE_DEGREES):
            break
        if turn[i] < 0 and not any(apart(i, j) <= reach for j in kept):
            kept.append(i)
    return sorted(kept)


def _neck(polygon: Polygon, inside: BaseGeometry, a: np.ndarray, b: np.ndarray) -> tuple[float, LineString] | None:
    """The cut from ``a`` to ``b`` (outline points) with its score (its length over the wider
    piece's inscribed diameter), when it is a neck of ``polygon`` (``inside``: the polygon a
    hair grown, which a cut lies in); else ``None``."""
    cut = LineString([a, b])
    if cut.length == 0 or not inside.covers(cut):
        return None
    split = shapely.get_parts(_split(polygon, [_extended(cut, 1e-3 * math.sqrt(polygon.area))]))
    pieces = [p for p in split if isinstance(p, Polygon) and p.area > 0]
    if len(pieces) != 2 or min(p.area for p in pieces) < MIN_PART_SHARE * polygon.area:
        return None
    widest = max(_inscribed_radius(p) for p in pieces)
    score = cut.length / (2 * widest)
    return (score, cut) if score <= NECK_RATIO else None


def _inscribed_radius(polygon: Polygon) -> float:
    tolerance = 1e-3 * math.sqrt(polygon.area)
    return float(shapely.maximum_inscribed_circle(polygon, tolerance).length)


@dataclass(frozen=True, eq=False)
class Parts:
    """A form's necks and what they part it into: ``cuts`` (the necks as thin polygons, the
    creases of :func:`svgshade.geometry.surface.inflate`) and ``blended``, the parts that
    stay blended into a wider neighbour (a neck between a head and shoulders, an ear, a hand
    at its wrist), in root user units.

    Each part the cut makes the wider of its two sides (a head above its neck) is a blob of
    its own, its silhouette running along the cut: its dome closes at the chin line. A part
    that is the narrower side of any of its cuts keeps the surface of the form uncut, so an
    ear does not turn a silhouette of its own toward the head, on the lit side as on the far."""

    cuts: BaseGeometry
    blended: BaseGeometry


def parts_of(silhouette: BaseGeometry) -> Parts | None:
    """The :class:`Parts` of ``silhouette``, or ``None`` when it has no neck."""
    cuts = neck_cuts(silhouette)
    if not cuts:
        return None
    scale = math.sqrt(silhouette.area)
    reach = 1e-3 * scale
    extended = [_extended(cut, reach) for cut in cuts]
    pieces = [p for p in shapely.get_parts(_split(silhouette, extended)) if isinstance(p, Polygon) and p.area > 0]
    radius = [_inscribed_radius(p) for p in pieces]
    narrow: set[int] = set()
    for cut in cuts:
        middle = cut.interpolate(0.5, normalized=True).buffer(2 * reach)
        beside = [i for i, p in enumerate(pieces) if p.intersects(middle)]
        if len(beside) == 2:
            narrow.add(min(beside, key=lambda i: radius[i]))
    blended = shapely.union_all([pieces[i] for i in sorted(narrow)]) if narrow else Polygon()
    width = CUT_WIDTH_SHARE * scale
    creases = shapely.union_all([cut.buffer(width / 2, cap_style="flat") for cut in cuts])
    return Parts(creases, blended)


#: A shape spans a waist when it comes within this share of the square root of the form's
#: area of each of the waist's two concave points...
WAIST_REACH = 0.02
#: ...and a waist is at most this many times the inscribed diameter of the narrower of the
#: two halves it parts: both bulge about as wide (Fluent's snowman's waist: 1.21 times what of
#: its head lies above it; a cut across Fluent's medical mask between its straps' joins, 2.5
#: times the strip of mask it leaves or more).
WAIST_RATIO = 1.5


def waist_between(silhouette: BaseGeometry, cover: BaseGeometry, piece: Polygon, others: Sequence[Polygon]) -> bool:
    """Whether ``cover``, lying over ``silhouette`` and dividing what shows of it into
    ``piece`` and ``others``, spans a waist between them: it reaches both concave points of
    the outline (within :data:`WAIST_REACH`) that a cut through the inside joins, the cut
    about as narrow as either half it parts the silhouette into (:data:`WAIST_RATIO`), one
    holding most of ``piece``, the other most of one of ``others``.

    A waist need not be a neck: a snowman's head and body, drawn as one white shape, meet at
    a waist as wide as the head, and the scarf tied there parts two balls. A mask's straps
    across a round face, a glyph across a button or a mask's stripes across it divide pieces
    of one form: no waist, or one far wider than a half it leaves, or none with the pieces on
    either side. Only the concave points the cover reaches are paired, so a silhouette of many
    bends costs what lies there."""
    for polygon in shapely.get_parts(silhouette):
        if not isinstance(polygon, Polygon) or polygon.is_empty or not polygon.intersects(piece):
            continue
        scale = math.sqrt(polygon.area)
        bends = _bends(polygon)
        if len(bends) < 2:
            continue
        reached = bends[shapely.dwithin(cover, shapely.points(bends), WAIST_REACH * scale)]
        inside = polygon.buffer(1e-3 * scale)
        for i in range(len(reached)):
            for j in range(i + 1, len(reached)):
                cut = LineString([reached[i], reached[j]])
                if cut.length > 0 and inside.covers(cut) and _parts_apart(polygon, cut, piece, others):
                    return True
    return False


def _parts_apart(polygon: Polygon, cut: LineString, piece: Polygon, others: Sequence[Polygon]) -> bool:
    """Whether ``cut`` parts ``polygon`` into two halves, each a part (:data:`MIN_PART_SHARE`)
    wider than the cut (:data:`WAIST_RATIO`), one holding most of ``piece`` and the other most
    of one of ``others``."""
    split = shapely.get_parts(_split(polygon, [_extended(cut, 1e-3 * math.sqrt(polygon.area))]))
    halves = [g for g in split if isinstance(g, Polygon) and g.area > 0]
    if len(halves) != 2 or min(g.area for g in halves) < MIN_PART_SHARE * polygon.area:
        return False
    if cut.length > WAIST_RATIO * 2 * min(_inscribed_radius(g) for g in halves):
        return False

    def side(shape: Polygon) -> int | None:
        held = [shapely.intersection(shape, half).area for half in halves]
        return next((k for k, a in enumerate(held) if a > 0.5 * shape.area), None)

    mine = side(piece)
    return mine is not None and any(side(other) == 1 - mine for other in others)


def _extended(cut: LineString, reach: float) -> LineString:
    """``cut`` a little past the outline either way, so that a split sees it cross."""
    a, b = np.asarray(cut.coords[0]), np.asarray(cut.coords[-1])
    d = (b - a) / cut.length * reach
    return LineString([a - d, b + d])


def _split(polygon: BaseGeometry, lines: list[LineString]) -> BaseGeometry:
    return shapely.ops.split(polygon, shapely.MultiLineString(lines))


#: Two lines drawn in from the outline close a part when their inner ends are at most this
#: share of the longer line apart (the monkey's arm: 5.6 units apart, lines of 3.6 and 15).
LINE_GAP_SHARE = 0.5
#: A line runs in from the outline when one end lies within this many line widths of it and
#: the other, inside, farther than twice that.
LINE_END_WIDTHS = 1.0
#: A line drawn on a form lies on it: at most this share of its length past the outline.
LINE_OUTSIDE_SHARE = 0.05
#: The part two lines close off is at most this share of the form: a cut into near halves
#: does not say which of them is in front (a limb is the smaller by far: the monkey's arm, 0.17).
FRONT_PART_SHARE = 0.4
#: More lines than this run in from one outline are hatching, and close no part.
MAX_INLETS = 16


@dataclass(frozen=True)
class InkLine:
    """An open line drawn over a form: a stroke's centre line (root user units) and its width."""

    path: LineString
    width: float


@dataclass(frozen=True)
class _Inlet:
    """A line that runs in from the outline: its points from the outline inward (k, 2), its
    length and its width."""

    points: np.ndarray
    length: float
    width: float

    @property
    def tip(self) -> np.ndarray:
        return self.points[-1]


def lined_parts(outline: BaseGeometry, lines: Sequence[InkLine]) -> tuple[Polygon, ...]:
    """The parts of ``outline`` (a form's fills, whole: their ink not cut out) that pairs of
    ``lines`` close off, each the smaller side of its cut (see the module docstring).

    Beyond the paper, whose areas are closed by lines alone. A pair closes a part when each of
    its lines runs in from the outline (:data:`LINE_END_WIDTHS`), their inner ends are at most
    :data:`LINE_GAP_SHARE` of the longer line apart, and the cut they make with the gap
    bridged, outline to outline, splits the outline in two, the smaller side at least
    :data:`MIN_PART_SHARE` of it and at most :data:`FRONT_PART_SHARE`. The closest pairs are
    taken first, each line in one pair. The smaller side is taken as the part in front: a limb
    drawn over its body, whose contour the lines are. A single line (a fold, a thigh's edge)
    closes nothing, and nor do more than :data:`MAX_INLETS` lines run in from one outline:
    hatching, not contours."""
    inlets = _inlets(outline, lines)
    if len(inlets) < 2:
        return ()
    tips = np.array([i.tip for i in inlets])
    gaps = np.hypot(*(tips[:, None, :] - tips[None, :, :]).transpose(2, 0, 1))  # (k, k)
    lengths = np.array([i.length for i in inlets])
    close = np.triu(gaps <= LINE_GAP_SHARE * np.maximum(lengths[:, None], lengths[None, :]), k=1)
    used: set[int] = set()
    found: list[Polygon] = []
    for i, j in sorted(zip(*np.nonzero(close), strict=True), key=lambda ij: gaps[ij]):
        if i in used or j in used:
            continue
        part = _closed_off(outline, inlets[i], inlets[j])
        if part is not None:
            found.append(part)
            used.update((int(i), int(j)))
    return tuple(found)


def _inlets(outline: BaseGeometry, lines: Sequence[InkLine]) -> list[_Inlet]:
    """The ``lines`` that run in from ``outline``, each from its end on the outline to its end
    inside: not those with both ends on it (an outline's own stroke) or both inside (a
    detail), nor those that leave the form. Their ends are judged all at once."""
    kept = [line for line in lines if line.width > 0 and line.path.length > 0]
    if not kept:
        return []
    points = [np.asarray(line.path.coords) for line in kept]
    ends = shapely.points(np.array([[p[0], p[-1]] for p in points]))  # (k, 2): each line's first and last
    width = np.array([line.width for line in kept])[:, None]
    rim = outline.boundary
    shapely.prepare([rim, outline])  # a prepared outline is asked with an index, not edge by edge
    near = np.asarray(shapely.dwithin(rim, ends, LINE_END_WIDTHS * width))
    far = ~np.asarray(shapely.dwithin(rim, ends, 2 * LINE_END_WIDTHS * width))
    deep = np.asarray(shapely.covers(outline, ends)) & far
    inward = (near[:, 0] & deep[:, 1]) | (near[:, 1] & deep[:, 0])
    if inward.sum() > MAX_INLETS:
        return []  # hatching: judged on the ends alone, before any line is measured against the form
    grown: dict[float, BaseGeometry] = {}  # the outline grown by each width the lines are drawn in
    found = []
    for k in np.flatnonzero(inward).tolist():
        line = kept[k]
        if line.width not in grown:
            grown[line.width] = outline.buffer(line.width, quad_segs=2)
        if line.path.difference(grown[line.width]).length > LINE_OUTSIDE_SHARE * line.path.length:
            continue
        found.append(_Inlet(points[k] if near[k, 0] else points[k][::-1], line.path.length, line.width))
    return found


def _closed_off(outline: BaseGeometry, a: _Inlet, b: _Inlet) -> Polygon | None:
    """The smaller side of ``outline`` that inlets ``a`` and ``b`` cut off with the gap between
    their tips bridged, or ``None`` when the cut does not split it in two."""
    bridge = LineString([a.tip, b.tip])
    if not outline.covers(bridge):
        return None
    reach = 2 * LINE_END_WIDTHS * max(a.width, b.width)  # on past the outline, so that the split sees it cross

    def past(points: np.ndarray) -> np.ndarray:
        step = points[0] - points[1]
        return points[0] + step / max(float(np.hypot(*step)), 1e-300) * reach

    cut = LineString(np.concatenate([[past(a.points)], a.points, b.points[::-1], [past(b.points)]]))
    try:
        split = _split(outline, [cut])
    except (shapely.errors.GEOSException, ValueError):
        return None  # GEOS cannot node the cut (it folds back over itself): no part
    pieces = sorted(
        (p for p in shapely.get_parts(split) if isinstance(p, Polygon) and p.area > 0), key=lambda p: -p.area
    )
    if len(pieces) < 2 or sum(p.area for p in pieces[2:]) > MIN_PART_SHARE * outline.area:
        return None  # the cut crosses the outline elsewhere too, or does not reach it
    part = pieces[1]
    return part if MIN_PART_SHARE * outline.area <= part.area <= FRONT_PART_SHARE * outline.area else None
