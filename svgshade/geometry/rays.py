"""Ray casts against an area's walls: the chords and steps of the shade walk.

:class:`Walls` holds an area's walls as straight segments, with plain numpy
ray casts and distances along the walls. The walk's hot loop asks two things
per step: where the chord line through a search point meets the walls
(:class:`ChordIndex`), and whether the short step to that point crosses a
wall (:class:`StepGrid`). Both answer in pure Python over a
handful of candidate segments instead of numpy passes over every wall
segment: at a few dozen segments numpy's per-call overhead, not arithmetic,
is what a step costs.

Every chord line of one light belongs to a one-parameter family, so the
walls can be sorted once per light by the interval of that parameter each
segment covers, and a chord is a *stabbing query*: bisect to the few
segments whose interval holds the line's parameter.

* a sun: all chords are parallel; the parameter is the offset across the
  light, ``k = P . n`` with ``n`` perpendicular to the travel direction;
* a point light: all chords pass through the light's foot F on the canvas;
  the parameter is the line's angle around F, modulo pi.

Segments are ``(m, 2)`` starts and ``(m, 2)`` edge vectors, in user units.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ..drawing import Point

#: Segments are cut so that no interval is longer than this share of the
#: parameter's whole range: a query then scans only nearby intervals.
_SPLITS = 128
_EPS = 1e-12
_U_SLACK = 1e-9  # a line through a segment's end point hits it


class WallPlace(NamedTuple):
    """A place on an area's walls: wall segment ``segment``, at ``u`` (0..1) along it."""

    segment: int
    u: float


class ChordHit(NamedTuple):
    """Where a chord line through P meets the walls: the distances ``far`` (along +d) and
    ``near`` (along -d), both > 0, and the far neighbour's place on the walls."""

    far: float
    near: float
    place: WallPlace


#: A segment that every chord line meets (it passes through a point light's foot):
#: start x, y, edge x, y, and its origin (wall segment, u0, du).
_Always = tuple[float, float, float, float, tuple[float, float, float]]
#: Sorted-interval data: lo, hi (m,), starts, edges (m, 2), origins (m, 3), always-hit segments.
_Intervals = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[_Always]]


def _subdivide(
    start: np.ndarray, edge: np.ndarray, origin: np.ndarray, pieces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cut segment k into ``pieces[k]`` equal parts.

    ``origin`` is (m, 3): for each segment, the wall segment it is part of and
    the span (u0, du) of that wall segment's parameter it covers. Returns the
    new starts, edges and origins.
    """
    if np.all(pieces == 1):
        return start, edge, origin
    which = np.repeat(np.arange(len(start)), pieces)
    first = np.cumsum(pieces) - pieces
    part = np.arange(len(which)) - np.repeat(first, pieces)
    frac = 1.0 / pieces[which]
    sub = origin[which].copy()
    sub[:, 1] += sub[:, 2] * part * frac
    sub[:, 2] *= frac
    return start[which] + edge[which] * (part * frac)[:, None], edge[which] * frac[:, None], sub


class ChordIndex:
    """Chords along one light, answered by a stabbing query on the sorted walls."""

    def __init__(
        self,
        start: np.ndarray,
        edge: np.ndarray,
        direction: np.ndarray | Point | None = None,
        foot: Point | None = None,
    ) -> None:
        if (direction is None) == (foot is None):
            raise ValueError("give a direction (sun) or a foot point (point light)")
        self.direction = None if direction is None else (float(direction[0]), float(direction[1]))
        self.foot = None if foot is None else (float(foot[0]), float(foot[1]))
        start, edge = np.asarray(start, float), np.asarray(edge, float)
        origin = np.c_[np.arange(len(start)), np.zeros(len(start)), np.ones(len(start))]
        lo, hi, start, edge, origin, always = self._intervals(start, edge, origin)
        order = np.argsort(lo, kind="stable")
        self.lo = lo[order].tolist()
        self.hi = hi[order].tolist()
        self.sx, self.sy = start[order, 0].tolist(), start[order, 1].tolist()
        self.ex, self.ey = edge[order, 0].tolist(), edge[order, 1].tolist()
        self.origin = origin[order].tolist()  # (wall segment, u0, du) of each piece
        self.reach = float((hi - lo).max()) if len(lo) else 0.0
        # Slack for lines through a vertex exactly: rounding must not drop both segments.
        self.slack = 1e-9 * (float(np.ptp(np.r_[lo, hi])) if len(lo) else 1.0)
        self.always = always  # (sx, sy, ex, ey) tuples checked on every query

    def _key_of(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        if self.direction is not None:
            dx, dy = self.direction
            return x * -dy + y * dx
        assert self.foot is not None
        fx, fy = self.foot
        return np.mod(np.arctan2(y - fy, x - fx), math.pi)

    def _intervals(self, start: np.ndarray, edge: np.ndarray, origin: np.ndarray) -> _Intervals:
        always: list[_Always] = []
        if len(start) == 0:
            empty = np.zeros(0)
            return empty, empty, start, edge, origin, always
        if self.direction is not None:
            dx, dy = self.direction
            extent = np.abs(edge[:, 0] * -dy + edge[:, 1] * dx)
            ka = self._key_of(start[:, 0], start[:, 1])
            span = max(float(np.ptp(np.r_[ka, ka + extent])), 1e-300)
            pieces = np.maximum(np.ceil(extent / (span / _SPLITS)), 1).astype(int)
            start, edge, origin = _subdivide(start, edge, origin, pieces)
            ka = self._key_of(start[:, 0], start[:, 1])
            kb = self._key_of(start[:, 0] + edge[:, 0], start[:, 1] + edge[:, 1])
            return np.minimum(ka, kb), np.maximum(ka, kb), start, edge, origin, always
        assert self.foot is not None
        fx, fy = self.foot
        ax, ay = start[:, 0] - fx, start[:, 1] - fy
        bx, by = ax + edge[:, 0], ay + edge[:, 1]
        sweep = np.abs(np.arctan2(ax * by - ay * bx, ax * bx + ay * by))  # angle the segment subtends at F
        through = sweep > math.pi - 1e-9  # passes through the foot: every line through F meets it
        for s, e, o in zip(start[through], edge[through], origin[through], strict=True):
            always.append((float(s[0]), float(s[1]), float(e[0]), float(e[1]), (float(o[0]), float(o[1]), float(o[2]))))
        start, edge, sweep, origin = start[~through], edge[~through], sweep[~through], origin[~through]
        start, edge, origin = _subdivide(
            start, edge, origin, np.maximum(np.ceil(sweep / (math.pi / _SPLITS)), 1).astype(int)
        )
        ax, ay = start[:, 0] - fx, start[:, 1] - fy
        bx, by = ax + edge[:, 0], ay + edge[:, 1]
        ka = np.mod(np.arctan2(ay, ax), math.pi)
        delta = np.arctan2(ax * by - ay * bx, ax * bx + ay * by)  # signed sweep from a to b
        lo, hi = ka + np.minimum(delta, 0.0), ka + np.maximum(delta, 0.0)
        # An interval running past 0 or pi wraps around: split it at the seam.
        low, high = lo < 0.0, hi >= math.pi
        wraps = low | high
        main_lo = np.where(low, lo + math.pi, lo)
        main_hi = np.where(wraps, math.pi, hi)
        extra_hi = np.where(low, hi, hi - math.pi)[wraps]
        return (
            np.r_[main_lo, np.zeros(int(wraps.sum()))],
            np.r_[main_hi, extra_hi],
            np.concatenate([start, start[wraps]]),
            np.concatenate([edge, edge[wraps]]),
            np.concatenate([origin, origin[wraps]]),
            always,
        )

    def chord(self, px: float, py: float, dx: float, dy: float) -> ChordHit | None:
        """The first walls along +d and -d from P; None when a ray escapes."""
        if self.direction is not None:
            key = px * -self.direction[1] + py * self.direction[0]
        else:
            assert self.foot is not None
            key = math.atan2(py - self.foot[1], px - self.foot[0]) % math.pi
        lo, hi = self.lo, self.hi
        slack = self.slack
        first = bisect_left(lo, key - self.reach - slack)
        last = bisect_right(lo, key + slack)
        far, near = math.inf, -math.inf
        where: tuple[tuple[float, float, float], float] | None = None
        sx, sy, ex, ey = self.sx, self.sy, self.ex, self.ey
        for j in range(first, last):
            if hi[j] < key - slack:
                continue
            t, u = _hit(px, py, dx, dy, sx[j], sy[j], ex[j], ey[j])
            if _EPS < t < far:
                far, where = t, (self.origin[j], u)
            elif near < t < -_EPS:
                near = t
        for s0, s1, e0, e1, origin in self.always:
            t, u = _hit(px, py, dx, dy, s0, s1, e0, e1)
            if _EPS < t < far:
                far, where = t, (origin, u)
            elif near < t < -_EPS:
                near = t
        if far == math.inf or near == -math.inf or where is None:
            return None
        (segment, u0, du), u = where
        return ChordHit(far, -near, WallPlace(int(segment), u0 + du * min(max(u, 0.0), 1.0)))


def _hit(px: float, py: float, dx: float, dy: float, sx: float, sy: float, ex: float, ey: float) -> Point:
    """(t, u): the line P + t d meets segment s + u e; t is 0 when it misses."""
    denom = dx * ey - dy * ex
    if denom == 0.0:
        return 0.0, 0.0
    wx, wy = sx - px, sy - py
    u = (wx * dy - wy * dx) / denom
    if u < -_U_SLACK or u > 1.0 + _U_SLACK:
        return 0.0, 0.0
    return (wx * ey - wy * ex) / denom, u


class StepGrid:
    """Wall segments bucketed in a uniform grid, for "does this short step cross a wall"."""

    def __init__(self, start: np.ndarray, edge: np.ndarray, cells: int | None = None) -> None:
        start = np.asarray(start, float)
        # About two cells per sqrt(segment): a few segments a cell along the walls.
        cells = cells or int(min(max(2 * math.sqrt(len(start)), 4), 64))
        edge = np.asarray(edge, float)
        end = start + edge
        lo = np.minimum(start, end)
        hi = np.maximum(start, end)
        self.origin = lo.min(axis=0) if len(lo) else np.zeros(2)
        size = (hi.max(axis=0) - self.origin).max() if len(lo) else 1.0
        self.cell = max(float(size) / cells, 1e-300)
        self.ox, self.oy = float(self.origin[0]), float(self.origin[1])
        i0 = np.floor((lo - self.origin) / self.cell).astype(np.int64)
        i1 = np.floor((hi - self.origin) / self.cell).astype(np.int64)
        # Every (segment, cell) pair of each segment's bounding box, in numpy.
        nx, ny = i1[:, 0] - i0[:, 0] + 1, i1[:, 1] - i0[:, 1] + 1
        seg = np.repeat(np.arange(len(start)), nx * ny)
        k = np.arange(len(seg)) - np.repeat(np.cumsum(nx * ny) - nx * ny, nx * ny)
        cx, cy = i0[seg, 0] + k % nx[seg], i0[seg, 1] + k // nx[seg]
        order = np.lexsort((seg, cy, cx))
        cx, cy, seg = cx[order], cy[order], seg[order]
        edges = np.flatnonzero((np.diff(cx) != 0) | (np.diff(cy) != 0)) + 1
        bounds = np.r_[0, edges, len(seg)].tolist()
        filled = list(zip(cx[bounds[:-1]].tolist(), cy[bounds[:-1]].tolist(), strict=True)) if len(seg) else []
        segs = seg.tolist()
        self.buckets: dict[tuple[int, int], list[int]] = {
            cell: segs[a:b] for cell, a, b in zip(filled, bounds[:-1], bounds[1:], strict=True)
        }
        self.sx, self.sy = start[:, 0].tolist(), start[:, 1].tolist()
        self.ex, self.ey = edge[:, 0].tolist(), edge[:, 1].tolist()

    def crosses(self, ax: float, ay: float, bx: float, by: float) -> bool:
        """Whether the segment from a to b crosses (or touches past a) any wall."""
        c = self.cell
        ix0, ix1 = sorted((math.floor((ax - self.ox) / c), math.floor((bx - self.ox) / c)))
        iy0, iy1 = sorted((math.floor((ay - self.oy) / c), math.floor((by - self.oy) / c)))
        dx, dy = bx - ax, by - ay
        seen: set[int] = set()
        buckets = self.buckets
        for ix in range(ix0, ix1 + 1):
            for iy in range(iy0, iy1 + 1):
                for k in buckets.get((ix, iy), ()):
                    if k in seen:
                        continue
                    seen.add(k)
                    ex, ey = self.ex[k], self.ey[k]
                    denom = dx * ey - dy * ex
                    if denom == 0.0:
                        continue
                    wx, wy = self.sx[k] - ax, self.sy[k] - ay
                    u = (wx * dy - wy * dx) / denom
                    if u < 0.0 or u > 1.0:
                        continue
                    t = (wx * ey - wy * ex) / denom
                    if _EPS < t <= 1.0:
                        return True
        return False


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
    def from_rings(cls, rings: Iterable[np.ndarray]) -> Walls:
        starts: list[np.ndarray] = []
        edges: list[np.ndarray] = []
        ring_ids: list[np.ndarray] = []
        alongs: list[np.ndarray] = []
        lengths: list[float] = []
        for points in rings:
            ring = np.asarray(points, dtype=float)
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
            np.concatenate(starts),
            np.concatenate(edges),
            np.concatenate(ring_ids),
            np.concatenate(alongs),
            np.array(lengths),
        )

    def wall_distance(self, a: WallPlace, b: WallPlace) -> float:
        """The shorter way along the walls between two places; infinite when they lie on
        different rings."""
        ring, along, ring_length = self.ring, self.along, self.ring_length
        if ring is None or along is None or ring_length is None or ring[a.segment] != ring[b.segment]:
            return math.inf
        length = np.hypot(*self.edge[[a.segment, b.segment]].T)
        sa = along[a.segment] + a.u * length[0]
        sb = along[b.segment] + b.u * length[1]
        gap = abs(sa - sb)
        return float(min(gap, ring_length[ring[a.segment]] - gap))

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

    def chord(self, point: np.ndarray, direction: np.ndarray) -> Point | None:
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
