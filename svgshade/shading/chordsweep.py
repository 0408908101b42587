"""Whole-area shades under a sun: Eq. 1 on every chord of the area, by a sweep.

The paper's walk (:mod:`svgshade.shading.walk`) builds one shade line from the click and
stops at the first discontinuity, so on anything non-convex the shade covers only
the lobe around the click, and it depends on where the click is. Section 4.2 says
what the shade is on each chord: the part between S (Eq. 1, or Eq. 3 for concave
areas) and the far end. The shade of an area is then that, on every chord of it:
the union of every shade a walk could give from any click. Where the area is
convex, it is the walk's.

Under a sun every chord is parallel to the light's travel ``d``. The sweep takes
lines along ``d`` at offsets across it, :data:`SPACING_PIXELS` area pixels apart,
and meets each with the area's walls: each inside interval is a chord, from its
near end to its far end. Chords on neighbouring lines whose intervals overlap
continue one *run*; where the area splits or joins, runs end and begin. Each run's
S points form a shade line, smoothed by the bilateral filter and closed along its
far ends like a walked line. A run is carried half a spacing past its first and
last line (on chords met there), so neighbouring runs meet without a gap.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import shapely

from ..drawing import Point
from ..geometry.areas import Area
from ..light import PointLight, Sun
from .equations import point_light_inclination, shade_point, shaded_share

#: Sweep lines are this many area pixels apart.
SPACING_PIXELS = 3.0
#: At most this many sweep lines across an area.
MAX_LINES = 2000
#: At least this many.
MIN_LINES = 24
#: A run is carried this share of a spacing past its first and last lines.
EXTEND = 0.49
#: Runs of fewer chords than this are slivers at the outline's rough edges: left out.
MIN_RUN = 3


@dataclass(frozen=True)
class Run:
    """One shade line of a sweep: per chord (n of them, in order across the light), its
    search point (the chord's middle), far and near ends and shade point S, each (n, 2).
    ``core`` is the slice of chords on the sweep's own lines: the others carry the run
    half a spacing on, for its geometry only (propagation compares the core's widths,
    which a chord met that close to a tip would jolt)."""

    search: np.ndarray
    far: np.ndarray
    near: np.ndarray
    shade: np.ndarray
    core: slice
    dirs: np.ndarray  # (n, 2): the light's travel along each chord


class SunSweep:
    """The chords of an area along a sun's travel, line by line."""

    def __init__(self, area: Area, sun: Sun) -> None:
        d = sun.direction
        self.d = d
        self.n = np.array([-d[1], d[0]])
        walls = area.walls
        start = walls.start
        a = start @ self.n
        # Each segment's end is the next one's start: project it once, so the two segments
        # at a vertex agree on it to the last bit (start + edge need not).
        b = a[_next_segments(walls.ring, len(start))] if walls.ring is not None else (start + walls.edge) @ self.n
        self.lo, self.hi = np.minimum(a, b), np.maximum(a, b)
        self.sn, self.en = a, b - a
        self.sd, self.ed = start @ d, walls.edge @ d
        self.pixel = area.pixel

    def offsets(self) -> np.ndarray:
        """The sweep lines' offsets across the light, (M,), evenly spaced inside the area."""
        if len(self.lo) == 0:
            return np.zeros(0)
        low, high = float(self.lo.min()), float(self.hi.max())
        # Rounded before ceil: the same drawing at another scale must get as many lines.
        lines = float(f"{(high - low) / (SPACING_PIXELS * self.pixel):.6g}")
        count = int(min(max(math.ceil(lines), MIN_LINES), MAX_LINES))
        return low + (np.arange(count) + 0.5) * (high - low) / count

    def _crossings(self, offsets: np.ndarray, even: bool) -> tuple[np.ndarray, np.ndarray]:
        """(line, segment) index pairs of every line meeting every wall segment. Half-open
        (lo <= c < hi), so a line through a vertex meets one of its two segments."""
        count = len(offsets)
        if even and count >= 2:  # evenly spaced: each segment's lines are a range, found directly
            low, delta = float(offsets[0]), float(offsets[1] - offsets[0])
            # A line more on each side than the ranges say: rounding may put a range's bound
            # one line off, and the exact test below can only take pairs away.
            first = np.clip(np.ceil((self.lo - low) / delta) - 1, 0, count).astype(np.int64)
            stop = np.clip(np.ceil((self.hi - low) / delta) + 1, 0, count).astype(np.int64)
            span = np.maximum(stop - first, 0)
            seg = np.repeat(np.arange(len(span)), span)
            line = np.repeat(first, span) + (np.arange(len(seg)) - np.repeat(np.cumsum(span) - span, span))
            keep = (self.lo[seg] <= offsets[line]) & (offsets[line] < self.hi[seg])  # rounding at range ends
            return line[keep], seg[keep]
        c = offsets[:, None]
        line, seg = np.nonzero((self.lo[None, :] <= c) & (c < self.hi[None, :]))
        return line, seg

    def chords(self, offsets: np.ndarray, even: bool = False) -> list[np.ndarray]:
        """For each offset (``even``: evenly spaced and increasing), its chords as a (k, 2)
        array of (near t, far t) along ``d``."""
        line, seg = self._crossings(offsets, even)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (offsets[line] - self.sn[seg]) / self.en[seg]
        t = self.sd[seg] + u * self.ed[seg]
        owner, pairs = _paired_hits(line, t, len(offsets))
        bounds = np.concatenate([[0], np.cumsum(np.bincount(owner, minlength=len(offsets)))]).tolist()
        return [pairs[a:b] for a, b in itertools.pairwise(bounds)]  # slices: np.split costs 2.5 times this


def _paired_hits(line: np.ndarray, t: np.ndarray, lines: int) -> tuple[np.ndarray, np.ndarray]:
    """The chords of ``lines`` lines from their hits with the walls (line index, t along it):
    sorted along each line and paired in order (even-odd: inside between each pair). A line
    with an odd count is tangent somewhere, numerically: no chord on it is trusted. Returns
    each chord's line (k,) and the chords (k, 2), by line and along it."""
    order = np.lexsort((t, line))
    line, t = line[order], t[order]
    even = (np.bincount(line, minlength=lines) % 2 == 0)[line]
    return line[even][::2], t[even].reshape(-1, 2)


def _next_segments(ring: np.ndarray, count: int) -> np.ndarray:
    """For each wall segment, the index of the one that starts where it ends (rings close)."""
    following = np.arange(1, count + 1)
    last = np.r_[ring[1:] != ring[:-1], True]  # a ring's last segment
    first_of_ring = np.r_[0, np.flatnonzero(last[:-1]) + 1]
    following[last] = first_of_ring
    return following


def _link(lines: list[list[Point]], keys: np.ndarray) -> list[Chain]:
    """Chords linked line to line into runs (each chord with its line's key): a run goes on
    where exactly one chord overlaps on each side."""
    if all(len(chords) <= 1 for chords in lines):  # one chord a line (a convex area): no merging
        runs_found: list[Chain] = []
        current: Chain = []
        for j, chords in enumerate(lines):
            if chords and current and max(current[-1][1][0], chords[0][0]) < min(current[-1][1][1], chords[0][1]):
                current.append((float(keys[j]), chords[0]))
                continue
            if current:
                runs_found.append(current)
            current = [(float(keys[j]), chords[0])] if chords else []
        return [*runs_found, current] if current else runs_found
    open_runs: dict[int, Chain] = {}
    finished: list[Chain] = []
    previous: list[Point] = []
    for j, chords in enumerate(lines):
        pairs = _overlap_pairs(previous, chords)
        backs = [0] * len(previous)
        aheads = [0] * len(chords)
        for a, b in pairs:
            backs[a] += 1
            aheads[b] += 1
        following: dict[int, Chain] = {}
        offset = float(keys[j])
        for a, b in pairs:
            if backs[a] == 1 and aheads[b] == 1 and a in open_runs:
                following[b] = open_runs.pop(a)
                following[b].append((offset, chords[b]))
        for b, chord in enumerate(chords):
            following.setdefault(b, [(offset, chord)])
        finished += list(open_runs.values())
        open_runs, previous = following, chords
    finished += list(open_runs.values())
    return finished


def _overlap_pairs(before: list[Point], after: list[Point]) -> list[tuple[int, int]]:
    """(i, j) for every chord i of one line overlapping chord j of the next, both sorted
    along the light and disjoint within a line: one merge pass."""
    pairs = []
    i = j = 0
    while i < len(before) and j < len(after):
        if max(before[i][0], after[j][0]) < min(before[i][1], after[j][1]):
            pairs.append((i, j))
        if before[i][1] < after[j][1]:
            i += 1
        else:
            j += 1
    return pairs


def runs(area: Area, sun: Sun, concave: bool, extended: bool = True) -> list[Run]:
    """The sweep's shade lines for ``area`` under ``sun``; see the module docstring. Without
    ``extended``, each run is its core chords only: what propagation reads of a line, when
    the line closes no shade (the surface construction's)."""
    sweep = SunSweep(area, sun)
    offsets = sweep.offsets()
    if len(offsets) < 2:
        return []
    step = float(offsets[1] - offsets[0])
    k = shaded_share(sun.theta)
    # Chords narrower than a pixel are the outline's own roughness: no shade to speak of.
    # Plain floats from here: the linking below visits every chord once, and numpy's
    # per-call cost on arrays of one or two chords is what it would spend its time on.
    lines = [[(float(a), float(b)) for a, b in c.tolist() if b - a >= sweep.pixel] for c in sweep.chords(offsets)]
    finished = _link(lines, offsets)
    kept = [chain for chain in finished if len(chain) >= MIN_RUN]
    cores = _extended(sweep, kept, step) if extended else [(chain, slice(0, len(chain))) for chain in kept]
    return [_run(sweep, chain, core, k, concave) for chain, core in cores]


Chain = list[tuple[float, Point]]  # (offset, (near t, far t)) per chord


def _extended(sweep: SunSweep, chains: list[Chain], step: float) -> list[tuple[Chain, slice]]:
    """Each run with a chord just short of half a spacing before its first line and after
    its last (the chord met there that overlaps the run's end chord), so neighbouring runs
    meet; and the slice of its own chords. One query meets every run's end lines."""
    # Just short of half a spacing: half exactly is the area's extreme vertex past the
    # first and last lines, met or missed by rounding (and so by the drawing's scale).
    beyond = np.array([[ch[0][0] - step * EXTEND, ch[-1][0] + step * EXTEND] for ch in chains]).ravel()
    met = sweep.chords(beyond) if len(beyond) else []
    out = []
    for index, chain in enumerate(chains):
        ends: list[Chain] = []
        for side, (_, chord) in enumerate((chain[0], chain[-1])):
            found = [(float(a), float(b)) for a, b in met[2 * index + side].tolist()]
            match = [c for c in found if max(c[0], chord[0]) < min(c[1], chord[1])]
            ends.append([(float(beyond[2 * index + side]), match[0])] if len(match) == 1 else [])
        out.append((ends[0] + chain + ends[1], slice(len(ends[0]), len(ends[0]) + len(chain))))
    return out


def _run(sweep: SunSweep, chain: Chain, core: slice, k: float, concave: bool) -> Run:
    table = np.array([(offset, near, far) for offset, (near, far) in chain])
    c, near_t, far_t = table[:, 0], table[:, 1], table[:, 2]
    shade_t = shade_point(near_t, far_t, k, concave)

    def place(t: np.ndarray) -> np.ndarray:
        return c[:, None] * sweep.n[None, :] + t[:, None] * sweep.d[None, :]

    dirs = np.repeat(sweep.d[None, :], len(c), axis=0)
    return Run(
        search=place((near_t + far_t) / 2.0),
        far=place(far_t),
        near=place(near_t),
        shade=place(shade_t),
        core=core,
        dirs=dirs,
    )


class PointSweep:
    """The chords of an area along a point light's travel: lines through its foot F, by angle.

    A line at angle phi runs through F along u = (cos phi, sin phi); its points are F + t u.
    The light travels away from F, so a chord on the side t > 0 has its near end at the
    smaller t and travels along +u; one on the side t < 0 the other way. A chord that holds
    F (the light stands over the area) is cut there into two, each from F outward. Chords
    narrower than a pixel are the outline's roughness, as under a sun.
    """

    def __init__(self, area: Area, light: PointLight) -> None:
        self.foot = np.array([light.x, light.y])
        self.z = light.z
        walls = area.walls
        self.start = walls.start - self.foot
        self.edge = walls.edge
        self.pixel = area.pixel
        self.inside = bool(shapely.contains_xy(area.outline, light.x, light.y))
        self.ring = walls.ring

    def angles(self) -> np.ndarray:
        """The lines' angles (M,), evenly spaced over the angles the walls take from F
        (mod pi), spaced so that the farthest wall's chords are SPACING_PIXELS apart."""
        if len(self.start) == 0:
            return np.zeros(0)
        ends = self.start + self.edge
        reach = float(np.hypot(*np.concatenate([self.start, ends]).T).max())
        if reach <= 0:
            return np.zeros(0)
        low, span = self._angular_range(ends)
        lines = float(f"{span * reach / (SPACING_PIXELS * self.pixel):.6g}")
        count = int(min(max(math.ceil(lines), MIN_LINES), MAX_LINES))
        return low + (np.arange(count) + 0.5) * span / count

    def _angular_range(self, ends: np.ndarray) -> Point:
        """(first angle, span) of the directions from F that meet the walls. The whole half
        turn when F is inside the walled region; else the angles unwrapped along the walls
        (each segment turns by less than pi as seen from F), whole if they reach pi."""
        if self.inside:
            return 0.0, math.pi
        a = np.arctan2(self.start[:, 1], self.start[:, 0])
        b = np.arctan2(ends[:, 1], ends[:, 0])
        turn = np.mod(b - a + math.pi, 2 * math.pi) - math.pi  # each segment's signed turn
        # A ring's segments follow each other: unwrap their angles along it, from its first.
        ring = self.ring if self.ring is not None else np.zeros(len(a), dtype=int)
        first = np.r_[True, ring[1:] != ring[:-1]]
        before = np.cumsum(turn) - turn  # the turn done before each segment, over all rings
        at_first = np.maximum.accumulate(np.where(first, np.arange(len(a)), 0))
        along = a[at_first] + before - before[at_first]
        unwrapped = np.concatenate([along, along + turn])
        low, high = float(unwrapped.min()), float(unwrapped.max())
        if high - low >= math.pi:
            return 0.0, math.pi
        return low, high - low

    def sides(self, angles: np.ndarray) -> dict[float, list[list[Point]]]:
        """For each side of F (+1, -1) and each angle, the chords there as (near, far)
        distances from F along sign * u, sorted; chords that hold F are cut there."""
        u = np.c_[np.cos(angles), np.sin(angles)]  # (M, 2)
        sx, sy = self.start[:, 0][None, :], self.start[:, 1][None, :]
        ex, ey = self.edge[:, 0][None, :], self.edge[:, 1][None, :]
        ux, uy = u[:, 0][:, None], u[:, 1][:, None]
        denom = ux * ey - uy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (sx * ey - sy * ex) / denom
            s = (sx * uy - sy * ux) / denom
        line, seg = np.nonzero((denom != 0) & (s >= 0) & (s < 1))  # half-open at vertices
        owner, pairs = _paired_hits(line, t[line, seg], len(angles))
        a, b = pairs[:, 0], pairs[:, 1]
        positive = np.c_[np.maximum(a, 0.0), b][b > 0]
        negative = np.c_[np.maximum(-b, 0.0), -a][a < 0]
        out: dict[float, list[list[Point]]] = {}
        for sign, chords, lines in ((1.0, positive, owner[b > 0]), (-1.0, negative, owner[a < 0])):
            per_line: list[list[Point]] = [[] for _ in angles]
            for j, near, far in zip(lines.tolist(), chords[:, 0].tolist(), chords[:, 1].tolist(), strict=True):
                if far - near >= self.pixel:
                    per_line[j].append((near, far))
            out[sign] = [sorted(chords_here) for chords_here in per_line]
        return out


def point_runs(area: Area, light: PointLight, concave: bool) -> list[Run]:
    """The sweep's shade lines for ``area`` under a point light (theta at each chord's middle).

    Chords are kept per side of F (sign) and in distance from F, so that neighbouring lines'
    chords link as under a sun."""
    sweep = PointSweep(area, light)
    angles = sweep.angles()
    if len(angles) < 2:
        return []
    found = []
    for sign, lines in sweep.sides(angles).items():
        if not any(lines):
            continue  # a lamp beside the area lights it from one side of its foot only
        for chain in _link(lines, angles):
            if len(chain) < MIN_RUN:
                continue
            table = np.array([(phi, near, far) for phi, (near, far) in chain])
            phi, near_t, far_t = table[:, 0], table[:, 1], table[:, 2]
            u = sign * np.c_[np.cos(phi), np.sin(phi)]
            middle = (near_t + far_t) / 2.0
            k = shaded_share(point_light_inclination(middle, light.z))  # theta at the chord's middle
            shade_t = shade_point(near_t, far_t, k, concave)

            def place(t: np.ndarray, u: np.ndarray = u) -> np.ndarray:
                return sweep.foot[None, :] + t[:, None] * u

            found.append(
                Run(
                    search=place(middle),
                    far=place(far_t),
                    near=place(near_t),
                    shade=place(shade_t),
                    core=slice(0, len(chain)),
                    dirs=u,
                )
            )
    return found
