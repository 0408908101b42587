"""Which outlines meet: a sweep line over monotone chains (after Bentley and Ottmann, 1979).

The visible map asks, for each shape, which covers above it touch it. An index of boxes
answers that in about the time the touching ones take, except where shapes nest: the box of
a ring of a target holds every ring inside it, and the boxes of its outline's segments,
each a chord of a large curve, hold scores of neighbouring rings' segments. The box pairs
then grow as the outlines' total length over their spacing, the square of the ring count.

A sweep does not. Every ring of every outline is cut into x-monotone chains (a circle's
ring into its upper and lower halves). A vertical line swept from left to right meets the
chains alive at its x in an order along y, which changes only where two chains cross; two
chains that meet are neighbours in that order just before they do (unless a third passes
through the same point, which then meets both). So only neighbours are ever compared: when
a chain starts, when one between two ends, and when two cross (they swap). Two chains of one
geometry are never compared: the rings of a valid polygon never cross. The cost is the
chains' count times the cost of comparing two, plus the crossings', not the square of
anything.

What this finds is which outlines come within :data:`TOUCHING` of the drawing's size of each
other: every pair whose outlines cross or overlap along a stretch is found. Outlines that
only touch can be missed where a third passes through the same point, which never matters
to what a cover hides: an area is unchanged by a cover it only touches. Containment without
a crossing (a ring inside a disc) is the caller's to find: an outline inside another meets
nothing.
"""

from __future__ import annotations

import bisect
import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

#: Outlines closer than this share of the drawing's size (the largest extent of all the
#: outlines) meet: far below any drawing's precision, far above the sweep's rounding.
TOUCHING = 1e-9


@dataclass(frozen=True, eq=False)
class _Chains:
    """The x-monotone chains of some outlines: for each, its points' x (increasing) and y,
    as lists (the sweep reads them point by point) and as arrays (comparisons read them
    whole); whose outline it is; and the vertical segments, which no chain holds, as
    (x, low y, high y, owner) each."""

    xs: list[np.ndarray]
    ys: list[np.ndarray]
    x_lists: list[list[float]]
    y_lists: list[list[float]]
    owner: list[int]
    verticals: list[tuple[float, float, float, int]]

    @classmethod
    def of(cls, geometries: Sequence[BaseGeometry]) -> _Chains:
        parts, owner_of_part = shapely.get_parts(np.asarray(geometries, dtype=object), return_index=True)
        rings, part_of_ring = shapely.get_rings(parts, return_index=True)
        if len(rings) == 0:
            return cls([], [], [], [], [], [])
        xy, ring_of_point = shapely.get_coordinates(rings, return_index=True)
        same = ring_of_point[:-1] == ring_of_point[1:]  # a segment joins two points of one ring
        a, b = xy[:-1][same], xy[1:][same]
        ring = ring_of_point[:-1][same]
        moving = (a != b).any(axis=1)
        a, b, ring = a[moving], b[moving], ring[moving]
        owner = owner_of_part[part_of_ring[ring]]
        step = np.sign(b[:, 0] - a[:, 0]).astype(np.int64)
        vertical = step == 0
        verticals = [
            (float(x), float(min(y0, y1)), float(max(y0, y1)), int(k))
            for x, y0, y1, k in zip(a[vertical, 0], a[vertical, 1], b[vertical, 1], owner[vertical], strict=True)
        ]
        # A chain runs while the ring and the x direction stay the same; a vertical segment ends one.
        new_chain = np.ones(len(a), dtype=bool)
        new_chain[1:] = (ring[1:] != ring[:-1]) | (step[1:] != step[:-1])
        firsts = np.flatnonzero(new_chain & ~vertical)
        ends = np.append(np.flatnonzero(new_chain)[1:], len(a))  # where the run after each start ends
        lasts = ends[np.searchsorted(ends, firsts, side="right")] - 1
        xs, ys, x_lists, y_lists, owners = [], [], [], [], []
        for first, last in zip(firsts.tolist(), lasts.tolist(), strict=True):
            points = np.vstack([a[first : last + 1], b[last : last + 1]])
            if step[first] < 0:
                points = points[::-1]
            px, py = np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(points[:, 1])
            xs.append(px)
            ys.append(py)
            x_lists.append(px.tolist())
            y_lists.append(py.tolist())
            owners.append(int(owner[first]))
        return cls(xs, ys, x_lists, y_lists, owners, verticals)


def meeting_outlines(geometries: Sequence[BaseGeometry], crossings: int | None = None) -> set[tuple[int, int]] | None:
    """The pairs ``(i, j)``, ``i < j``, of ``geometries`` (polygons, in one unit) whose outlines
    (every ring of every part) come within :data:`TOUCHING` of the drawing's size of each
    other; see the module docstring for what may be missed (only touching) and why.

    A sweep costs its crossings too: a tangle of strokes crosses itself at every overlap,
    where an index of boxes is quick. With ``crossings``, the sweep gives up (``None``) past
    that many crossings times the chains' count, so a caller can ask the boxes instead."""
    chains = _Chains.of(geometries)
    if not chains.xs and not chains.verticals:
        return set()
    budget = None if crossings is None else crossings * max(len(chains.xs), 1)
    return _Sweep(chains, TOUCHING * _extent(chains), budget).run()


def _extent(chains: _Chains) -> float:
    """The largest extent of the chains' points and the vertical segments, or 1."""
    lows, highs = [], []
    for px, py in zip(chains.xs, chains.ys, strict=True):
        lows.append((px[0], float(py.min())))
        highs.append((px[-1], float(py.max())))
    for x, y0, y1, _ in chains.verticals:
        lows.append((x, y0))
        highs.append((x, y1))
    low, high = np.min(np.array(lows), axis=0), np.max(np.array(highs), axis=0)
    size = float(np.max(high - low))
    return size if size > 0 and math.isfinite(size) else 1.0


class _Event(IntEnum):
    """What happens at an x of the sweep, in the order events at one x are taken: starts
    first and ends last, so that chains meeting at that x are alive together there."""

    START = 0
    VERTICAL = 1
    CROSS = 2
    END = 3


class _Sweep:
    """One sweep over ``chains``: the order of the chains alive at the sweep's x (``alive``,
    lowest y first), the events still to come (a heap), and the pairs of owners found."""

    def __init__(self, chains: _Chains, reach: float, budget: int | None) -> None:
        self.chains = chains
        self.reach = reach
        self.budget = budget  # crossings past which the sweep gives up, or None
        self.alive: list[int] = []
        self.cursor = [0] * len(chains.xs)  # the segment each chain was last read on
        self.found: set[tuple[int, int]] = set()
        self.events: list[tuple[float, _Event, int, int]] = []  # (x, kind, chain (or -1), other chain (or -1))
        for c, px in enumerate(chains.xs):
            self.events.append((float(px[0]), _Event.START, c, -1))
            self.events.append((float(px[-1]), _Event.END, c, -1))
        self.verticals_at: dict[float, list[int]] = {}  # the vertical segments at each x
        for v, (x, _, _, _) in enumerate(chains.verticals):
            self.verticals_at.setdefault(x, []).append(v)
        for x in self.verticals_at:
            self.events.append((x, _Event.VERTICAL, -1, -1))
        heapq.heapify(self.events)
        self.crossings: set[tuple[int, int, float]] = set()  # scheduled, so none is scheduled twice

    def run(self) -> set[tuple[int, int]] | None:
        while self.events:
            if self.budget is not None and len(self.crossings) > self.budget:
                return None
            x, kind, c, other = heapq.heappop(self.events)
            if kind == _Event.START:
                self._start(c, x)
            elif kind == _Event.END:
                self._end(c, x)
            elif kind == _Event.VERTICAL:
                self._vertical(x)
            else:
                self._cross(c, other, x)
        return self.found

    def _y(self, chain: int, x: float) -> float:
        """The chain's y at ``x``. The sweep's x never goes back, so each chain keeps the
        segment it was last read on (its cursor) and walks on from there; at a vertex the
        segment after it is taken (its slope is the one that orders chains there)."""
        px = self.chains.x_lists[chain]
        i, last = self.cursor[chain], len(px) - 2
        while i < last and px[i + 1] <= x:
            i += 1
        self.cursor[chain] = i
        py = self.chains.y_lists[chain]
        return py[i] + (x - px[i]) / (px[i + 1] - px[i]) * (py[i + 1] - py[i])

    def _slope(self, chain: int) -> float:
        """The slope of the segment a chain was last read on (:meth:`_y`)."""
        px, py, i = self.chains.x_lists[chain], self.chains.y_lists[chain], self.cursor[chain]
        return (py[i + 1] - py[i]) / (px[i + 1] - px[i])

    def _position(self, chain: int) -> int:
        """Where ``chain`` stands in ``alive``, by identity: a search by y could land a place or
        two off (rounding, several chains through one point), and a scan in C is quicker than
        the dozen y's in Python a search reads, at the thousands of chains a sweep holds."""
        return self.alive.index(chain)

    def _start(self, chain: int, x: float) -> None:
        y = self._y(chain, x)
        at = bisect.bisect_left(self.alive, y, key=lambda c: self._y(c, x))
        slope = self._slope(chain)
        # Chains through the same point are in the order they leave it: by slope.
        while at < len(self.alive) and self._y(self.alive[at], x) == y and self._slope(self.alive[at]) < slope:
            at += 1
        self.alive.insert(at, chain)
        if at > 0:
            self._compare(self.alive[at - 1], chain, x)
        if at + 1 < len(self.alive):
            self._compare(chain, self.alive[at + 1], x)

    def _end(self, chain: int, x: float) -> None:
        at = self._position(chain)
        del self.alive[at]
        if 0 < at < len(self.alive):
            self._compare(self.alive[at - 1], self.alive[at], x)

    def _cross(self, below: int, above: int, x: float) -> None:
        """Two neighbours cross at ``x``: they swap, and each meets its new neighbour."""
        at = self._position(below)
        if at + 1 >= len(self.alive) or self.alive[at + 1] != above:
            return  # no longer neighbours: a third came between them, and was compared with both
        self.alive[at], self.alive[at + 1] = above, below
        self._compare(above, below, x)  # chains, unlike segments, may cross again
        if at > 0:
            self._compare(self.alive[at - 1], above, x)
        if at + 2 < len(self.alive):
            self._compare(below, self.alive[at + 2], x)

    def _vertical(self, x: float) -> None:
        """The vertical segments at ``x`` meet every chain alive whose y there lies on them,
        and each other where they overlap."""
        verticals = sorted((self.chains.verticals[v] for v in self.verticals_at[x]), key=lambda v: v[1])

        def key(chain: int) -> float:
            return self._y(chain, x)

        for _, low, high, owner in verticals:
            first = bisect.bisect_left(self.alive, low - self.reach, key=key)
            last = bisect.bisect_right(self.alive, high + self.reach, key=key)
            for chain in self.alive[max(first - 1, 0) : last + 1]:  # a place either side: rounding
                if low - self.reach <= key(chain) <= high + self.reach:
                    self._meet(owner, self.chains.owner[chain])
        open_ones: list[tuple[float, int]] = []  # the segments whose tops reach the next's low end
        for _, low, high, owner in verticals:
            open_ones = [(top, o) for top, o in open_ones if top + self.reach >= low]
            for _, other in open_ones:
                self._meet(owner, other)
            open_ones.append((high, owner))

    def _meet(self, a: int, b: int) -> None:
        if a != b:
            self.found.add((min(a, b), max(a, b)))

    def _compare(self, below: int, above: int, x: float) -> None:
        """Two neighbours from ``x`` on: whether they come within reach (their owners meet),
        and where ``above`` first drops under ``below`` (a crossing, scheduled)."""
        chains = self.chains
        if chains.owner[below] == chains.owner[above]:
            return  # one valid geometry's rings never cross: they only touch, and meet themselves
        ax, ay, bx, by = chains.xs[below], chains.ys[below], chains.xs[above], chains.ys[above]
        lo, hi = max(x, float(ax[0]), float(bx[0])), min(float(ax[-1]), float(bx[-1]))
        if lo > hi:
            return
        # Every point of either chain between lo and hi: both are straight between them.
        i0, i1 = ax.searchsorted((lo, hi), "right")
        j0, j1 = bx.searchsorted((lo, hi), "right")
        at = np.concatenate(((lo,), ax[i0:i1], bx[j0:j1], (hi,)))
        at.sort()
        gap = np.interp(at, bx, by) - np.interp(at, ax, ay)
        if gap.min() <= self.reach:
            self._meet(chains.owner[below], chains.owner[above])
        # A crossing: ``above`` more than reach under ``below`` (within reach they only meet,
        # and a pair just swapped starts at its crossing, a rounding either side of it).
        under = gap < -self.reach
        if not under.any():
            return
        k = int(under.argmax())
        if k == 0 or gap[k - 1] <= 0:
            cross = float(at[max(k - 1, 0)])
        else:
            x0, x1, g0, g1 = float(at[k - 1]), float(at[k]), float(gap[k - 1]), float(gap[k])
            cross = min(max(x0 + (x1 - x0) * g0 / (g0 - g1), x0), x1)
        if (below, above, cross) not in self.crossings:
            self.crossings.add((below, above, cross))
            heapq.heappush(self.events, (cross, _Event.CROSS, below, above))
