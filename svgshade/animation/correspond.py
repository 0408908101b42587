"""Area correspondence: which area of frame n+1 is the area a shade was in at frame n.

Beyond the paper. Section 5's width test (:mod:`svgshade.animation.propagate`) holds for close
inbetweens. Animators draw pose to pose and sprite exporters trim every frame; then the
widths change although the area does not change what it is. This is the path for
whatever that test rejects. It looks only at the two frames' areas (those
``svgshade areas`` lists), never at a shade, so it does not depend on the light: once
the seeds of a job are tracked, a relight needs no new tracking.

A source area (frame n) and a candidate area (frame n+1) of the same paint family
(:func:`svgshade.io.gradients.paint_family`) are scored, each part in [0, 1]:

- locality ``L``: the larger of their overlap (intersection over union) and their
  nearness ``exp(-d / (NEAR_RADII * R))``, ``d`` between centroids and ``R`` the
  radius of a disc of the larger area; both under the best of three guesses of the
  area's motion: none (a background), the drawing's overall motion
  (:mod:`svgshade.animation.motion`), and the area's own motion in the frame before;
- size ``S``: the smaller area over the larger;
- shape ``H``: their overlap once each is moved to its centroid and scaled to unit area;
- neighbours ``B``: the Jaccard index of the paint families of the areas each touches.

``score = sqrt(L) * (0.4 S + 0.4 H + 0.2 B)``. Locality multiplies: an area of the
right paint, size and shape far from where the shade was is another object (the case
of an object that leaves the picture while another of its colour stays).

The sources of a frame are matched jointly (``scipy.optimize.linear_sum_assignment``
maximising the total score), each with a "no match" choice worth :data:`MIN_SCORE`, so
two sources never land on one area: two arms of one colour neither swap nor merge.
A match's confidence is the product of two shares, each capped at 1: how far its score
rises above no match (``(score - MIN_SCORE) / (GOOD_SCORE - MIN_SCORE)``), and its lead
over the source's next best candidate (``lead / MARGIN_FULL``). A part that changed its
pose but has no rival is matched with confidence; two look-alikes equally near are not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry import Polygon

from ..drawing import Point
from ..geometry.analysis import Analysis
from ..geometry.areas import ALL_INK, Bounds
from ..geometry.catalog import list_areas
from ..io.gradients import paint_family
from .motion import PaintedPiece, overall_shift

Vector = Point

#: Nearness falls to 1/e at this many radii of the area between the centroids. At 1,
#: an area as big 4 radii away scores below MIN_SCORE: another object, not this one.
NEAR_RADII = 1.0
#: Below this size ratio a candidate is not the same area (it split or merged).
MIN_SIZE_RATIO = 0.25
#: What "no match" is worth: a candidate must score above it to be matched.
MIN_SCORE = 0.2
#: A score this high is fully trusted, as far as the score goes.
GOOD_SCORE = 0.5
#: A lead over the next best candidate this large is fully trusted.
MARGIN_FULL = 0.2
#: Areas closer than this share of the drawing's size (the square root of its extent's
#: area) are neighbours: in line art, areas are a stroke's width apart.
NEIGHBOUR_GAP = 0.03
#: The appearance terms' weights: size, shape, neighbours.
SIZE_WEIGHT, SHAPE_WEIGHT, NEIGHBOUR_WEIGHT = 0.4, 0.4, 0.2


@dataclass(frozen=True, eq=False)
class FrameArea:
    """One area of a frame as correspondence sees it: its paint family (``None``:
    unpainted canvas), polygon, the click deep inside it (shapely's ``polylabel``), and
    the families of the areas it touches. User units."""

    paint: str | None
    polygon: Polygon
    point: Vector
    neighbours: frozenset[str | None]

    @cached_property
    def size(self) -> float:
        return float(self.polygon.area)

    @cached_property
    def centroid(self) -> Vector:
        c = self.polygon.centroid
        return (float(c.x), float(c.y))

    @cached_property
    def normalised(self) -> Polygon:
        """The polygon moved to its centroid and scaled to unit area: its shape alone."""
        scale = 1.0 / math.sqrt(self.size) if self.size > 0 else 1.0
        moved = affinity.translate(self.polygon, -self.centroid[0], -self.centroid[1])
        return affinity.scale(moved, scale, scale, origin=(0, 0))


@dataclass(frozen=True, eq=False)
class FrameAreas:
    """Every area of one frame (for one choice of bounding layers), indexed."""

    areas: tuple[FrameArea, ...]
    tree: shapely.STRtree

    @classmethod
    def build(cls, analysis: Analysis, bounds: Bounds = ALL_INK) -> FrameAreas:
        """The areas of an analysed drawing that ``bounds`` bounds (:attr:`Frame.areas
        <svgshade.animation.frames.Frame.areas>` keeps them)."""
        drawing = analysis.drawing
        # An area wholly outside the viewBox has left the picture: it matches nothing.
        entries = [e for e in list_areas(analysis, bounds) if drawing.shows(e.polygon)]
        polygons = [e.polygon for e in entries]
        tree = shapely.STRtree(polygons)
        families = [paint_family(e.paint) for e in entries]
        touching: list[set[str | None]] = [set() for _ in entries]
        if entries:
            x0, y0, x1, y1 = shapely.total_bounds(np.array(polygons, dtype=object))
            gap = NEIGHBOUR_GAP * math.sqrt(max((x1 - x0) * (y1 - y0), 0.0))
            for i, j in tree.query(polygons, predicate="dwithin", distance=gap).T.tolist():
                if i != j:
                    touching[i].add(families[j])
        areas = tuple(
            FrameArea(family, e.polygon, e.point, frozenset(near))
            for e, family, near in zip(entries, families, touching, strict=True)
        )
        return cls(areas, tree)

    def at(self, point: Sequence[float]) -> FrameArea | None:
        """The area holding ``point`` (x, y), or ``None``."""
        hits = self.tree.query(shapely.Point(float(point[0]), float(point[1])), predicate="intersects")
        return self.areas[int(hits[0])] if len(hits) else None

    @cached_property
    def by_paint(self) -> dict[str | None, np.ndarray]:
        """The indices of the areas of each paint family."""
        groups: dict[str | None, list[int]] = {}
        for i, area in enumerate(self.areas):
            groups.setdefault(area.paint, []).append(i)
        return {paint: np.array(indices) for paint, indices in groups.items()}


def frame_shift(before: FrameAreas, after: FrameAreas) -> Vector | None:
    """The drawing's overall motion from ``before`` to ``after``, ``None`` when unclear
    (see :mod:`svgshade.animation.motion`)."""

    def pieces(frame: FrameAreas) -> list[PaintedPiece]:
        return [PaintedPiece(a.paint, a.polygon) for a in frame.areas]

    return overall_shift(pieces(before), pieces(after))


@dataclass(frozen=True)
class Source:
    """An area to find in the next frame, and its own motion over the frame before
    (``None`` when unknown: it was seeded, or matched for the first time)."""

    area: FrameArea
    motion: Vector | None = None


@dataclass(frozen=True)
class Match:
    """Where a source went: the matched ``area`` (``None``: no match), its ``score`` and
    ``confidence``, both in [0, 1]."""

    area: FrameArea | None
    score: float
    confidence: float


def scores(source: Source, after: FrameAreas, shift: Vector | None) -> np.ndarray:
    """The score (see the module docstring) of every area of ``after`` as the counterpart
    of ``source``: (len(after.areas),), zero where the paint differs or the size is far off."""
    result = np.zeros(len(after.areas))
    pool = after.by_paint.get(source.area.paint)
    if pool is None:
        return result
    src = source.area
    sizes = np.array([after.areas[i].size for i in pool])
    ratio = np.minimum(sizes, src.size) / np.maximum(np.maximum(sizes, src.size), 1e-300)
    pool, sizes, ratio = pool[ratio >= MIN_SIZE_RATIO], sizes[ratio >= MIN_SIZE_RATIO], ratio[ratio >= MIN_SIZE_RATIO]
    if len(pool) == 0:
        return result
    candidates = [after.areas[i] for i in pool]
    polygons = np.array([c.polygon for c in candidates], dtype=object)
    centroids = np.array([c.centroid for c in candidates])
    guesses = {(0.0, 0.0)}
    if shift is not None:
        guesses.add((round(shift[0], 9), round(shift[1], 9)))
    if source.motion is not None:
        guesses.add((round(source.motion[0], 9), round(source.motion[1], 9)))
    radius = np.sqrt(np.maximum(sizes, src.size) / math.pi)
    overlap = np.zeros(len(pool))
    nearness = np.zeros(len(pool))
    for dx, dy in guesses:
        moved = affinity.translate(src.polygon, dx, dy)
        common = shapely.area(shapely.intersection(moved, polygons))
        overlap = np.maximum(overlap, common / np.maximum(src.size + sizes - common, 1e-300))
        distance = np.hypot(*(centroids - (src.centroid[0] + dx, src.centroid[1] + dy)).T)
        nearness = np.maximum(nearness, np.exp(-distance / (NEAR_RADII * radius)))
    locality = np.maximum(overlap, nearness)
    common_shape = shapely.area(shapely.intersection(src.normalised, np.array([c.normalised for c in candidates])))
    shape = common_shape / np.maximum(2.0 - common_shape, 1e-300)
    neighbours = np.array([_jaccard(src.neighbours, c.neighbours) for c in candidates])
    appearance = SIZE_WEIGHT * ratio + SHAPE_WEIGHT * shape + NEIGHBOUR_WEIGHT * neighbours
    result[pool] = np.sqrt(locality) * appearance
    return result


def _jaccard(a: frozenset[str | None], b: frozenset[str | None]) -> float:
    return 1.0 if not a and not b else len(a & b) / len(a | b)


def match(
    sources: Sequence[Source],
    after: FrameAreas,
    shift: Vector | None,
    taken: Mapping[FrameArea, FrameArea] | None = None,
) -> list[Match]:
    """Each source's counterpart in ``after``, matched jointly (see the module docstring).

    ``taken`` maps areas of ``after`` already claimed (by the paper's test) to the
    source area that claimed them: such an area goes to no other source.
    """
    if not sources:
        return []
    count = len(after.areas)
    table = np.array([scores(s, after, shift) for s in sources]).reshape(len(sources), count)
    index = {id(area): i for i, area in enumerate(after.areas)}
    for target, claimer in (taken or {}).items():
        column = index.get(id(target))
        if column is not None:
            table[[i for i, s in enumerate(sources) if s.area is not claimer], column] = 0.0
    # Columns: the areas, then one "no match" per source (only its own is open to it).
    forbidden = -1.0
    full = np.full((len(sources), count + len(sources)), forbidden)
    full[:, :count] = np.where(table > MIN_SCORE, table, forbidden)
    full[np.arange(len(sources)), count + np.arange(len(sources))] = MIN_SCORE
    from scipy.optimize import linear_sum_assignment  # here: scipy.optimize costs a quarter second to import

    rows, columns = linear_sum_assignment(full, maximize=True)
    matches = []
    for row, column in zip(rows.tolist(), columns.tolist(), strict=True):
        if column >= count:
            matches.append(Match(None, float(table[row].max(initial=0.0)), 0.0))
            continue
        score = float(table[row, column])
        runner_up = float(np.delete(table[row], column).max(initial=0.0))
        above = min(1.0, (score - MIN_SCORE) / (GOOD_SCORE - MIN_SCORE))
        lead = min(1.0, max(score - runner_up, 0.0) / MARGIN_FULL)
        matches.append(Match(after.areas[column], score, above * lead))
    return matches
