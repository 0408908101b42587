"""Shade construction, section 4.2 of Hudon et al. (2018), as ``paper-notes.md`` reads it.

From a click P inside a closed :class:`~svgshade.geometry.Area`:

1. The chord through P along the light's travel direction ``d`` meets the
   area's walls at the far neighbour N_f (along +d) and the near neighbour N_n
   (along -d). Eq. 1 puts the shade border point on it:
   ``S = N_f + (1 - cos theta) (N_n - N_f) / 2`` (Eq. 3 swaps N_f and N_n for
   concave shapes, and Eq. 4 then pulls S toward the chord middle).
2. The walk goes both ways from S(0): first perpendicular to ``d``, then along
   the last two accepted points, with the search interval I = local width / 10.
3. A step is refused by the *intersection* criterion (the step crosses a wall,
   or a ray from the new search point escapes), the *discontinuity* criterion
   (consecutive far neighbours jump: per unit of step, more than beta = 3
   times the previous jump, to a part of the walls not close along them)
   and *head to tail* (the new segment crosses the line). A refused step
   halves I; below the area's pixel that direction ends.
4. The points are smoothed by the bilateral filter of Eq. 2 (see
   :func:`bilateral_filter`; end points kept), and the shade is closed on the
   far neighbours (near ones for concave shades), clipped to the area so it
   never leaves it nor paints over ink.

Choices the paper leaves open, fixed here (each is tested against Eq. 1):

* theta is taken at the chord's middle, so S does not depend on where along
  the chord the search point lies (a point light's theta varies across it).
* The area's pixel is 1/200 of the square root of its area (see
  :data:`~svgshade.geometry.PIXEL_PER_ROOT_AREA`): the minimum interval is one
  pixel and sigma_1 eleven, whatever the drawing's units.
* Where a direction ends on the intersection criterion, the line is carried
  the last short way to the outline along its own direction, so the shade
  meets the outline instead of stopping a pixel short of it.
* The discontinuity test's jump must also be far *along the walls*
  (:meth:`_Walker._connected`): without that, corners and walls almost along
  the light read as jumps and stop the line short.
* The first step of each direction is a quarter interval, and a step turning
  the line by more than :data:`MAX_BEND` is retried at half the interval.
* Every walk is bounded: at most :data:`MAX_POINTS` points a direction and
  :data:`MAX_TRIES` chord evaluations a line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from .drawing import Drawing
from .errors import InputError
from .geometry import DETAIL_FRACTION, Area, InkMap, segments_cross
from .light import Light, Sun
from .rays import ChordIndex

BETA = 3.0  # discontinuity ratio (section 4.2.2)
SIGMA_1 = 11.0  # bilateral filter, in area pixels (section 4.2.3)
SIGMA_2 = 7.0  # bilateral filter, in point indices
ETA = 2  # half window of the filter
INTERVAL_DIVISOR = 10.0  # I = local width / 10
GAMMA = 0.1  # concave accentuation (Eq. 4)
ZETA = 0.05
#: Far neighbours this many times farther apart along the walls than straight
#: are not connected: the discontinuity test's jump is real.
CONNECTED = 3.0
#: A jump ratio below this is not trusted as the base of the discontinuity test
#: (a far neighbour moving less than half a step along an almost parallel wall).
JUMP_FLOOR = 0.5
TAUBIN_LAMBDA = 0.5  # bilateral filter as lambda|mu smoothing (see bilateral_filter)
TAUBIN_MU = -0.53
TAUBIN_PASSES = 2
#: A step turning the line by more than this is retried at half the interval, so
#: sharp bends are sampled finely (the paper adapts I "throughout the process").
MAX_BEND = math.radians(10.0)
MAX_POINTS = 1000
#: Rings longer than this are never handed to make_valid (see _valid_polygon).
MAX_REPAIR_VERTICES = 4000
MAX_TRIES = 20000


class Chord:
    """One construction, in plain floats (the walk's hot loop): the search point,
    the far and near neighbours, the shade point and the light's travel direction."""

    __slots__ = ("px", "py", "fx", "fy", "nx", "ny", "sx", "sy", "dx", "dy", "width", "fwall")

    def __init__(self, px, py, fx, fy, nx, ny, sx, sy, dx, dy, fwall=None) -> None:
        self.px, self.py, self.fx, self.fy, self.nx, self.ny = px, py, fx, fy, nx, ny
        self.sx, self.sy, self.dx, self.dy = sx, sy, dx, dy
        self.width = math.hypot(fx - nx, fy - ny)
        self.fwall = fwall  # where the far neighbour is on the walls: (segment, u)


@dataclass(frozen=True, eq=False)
class Shade:
    """A shade line and the shade area it closes, in root user units.

    ``points`` (n, 2) are the filtered shade border points in order along the
    line; ``raw_points``, ``far``, ``near`` and ``search`` (each (n, 2)) are
    the construction points of section 4.2 (propagation and shadows use them).
    ``geometry`` is the shade area (a shapely Polygon or MultiPolygon, maybe
    empty), inside ``area`` and free of ink. ``stops`` says why each end of the
    line stopped.
    """

    name: str
    seed: tuple[float, float]
    light: Light
    concave: bool
    points: np.ndarray
    raw_points: np.ndarray
    far: np.ndarray
    near: np.ndarray
    search: np.ndarray
    geometry: BaseGeometry
    area: Area
    stops: tuple[str, str]
    tries: int = field(default=0)

    @property
    def widths(self) -> np.ndarray:
        """Omega of section 5.2: the chord width ||N_f - N_n|| at each point, (n,)."""
        return np.hypot(*(self.far - self.near).T)

    @property
    def fraction(self) -> float:
        """The share of the clicked area the shade covers (0..1)."""
        total = self.area.polygon.area
        return float(self.geometry.area / total) if total > 0 else 0.0


class _Walker:
    """One shade line's construction state; see the module docstring."""

    def __init__(self, area: Area, light: Light, concave: bool) -> None:
        self.area = area
        self.light = light
        self.concave = concave
        self.tries = 0
        self.grid = area.walls.grid
        if isinstance(light, Sun):
            d = light.direction
            self.sun = (float(d[0]), float(d[1]))
            self.sun_k = (1.0 - math.cos(light.theta)) / 2.0
            self.index = ChordIndex(area.walls.start, area.walls.edge, direction=d)
        else:
            self.sun = None
            self.sun_k = 0.0
            self.index = ChordIndex(area.walls.start, area.walls.edge, foot=(light.x, light.y))

    def chord(self, px: float, py: float) -> Chord | None:
        """The construction at search point (px, py), or None when it is not enclosed."""
        self.tries += 1
        if self.sun is not None:
            dx, dy = self.sun
        else:
            vx, vy = px - self.light.x, py - self.light.y  # from the light toward P
            dist = math.hypot(vx, vy)
            if dist == 0.0:
                return None  # the light stands right above P: no azimuth, no chord
            dx, dy = vx / dist, vy / dist
        hit = self.index.chord(px, py, dx, dy)
        if hit is None:
            return None
        fx, fy = px + hit[0] * dx, py + hit[0] * dy
        nx, ny = px - hit[1] * dx, py - hit[1] * dy
        if self.sun is not None:
            k = self.sun_k
        else:  # theta at the chord's middle
            mx, my = (fx + nx) / 2.0, (fy + ny) / 2.0
            dist = math.hypot(self.light.x - mx, self.light.y - my)
            k = (1.0 - math.cos(math.atan2(dist, self.light.z))) / 2.0
        if self.concave:  # Eq. 3
            sx, sy = nx + k * (fx - nx), ny + k * (fy - ny)
        else:  # Eq. 1
            sx, sy = fx + k * (nx - fx), fy + k * (ny - fy)
        return Chord(px, py, fx, fy, nx, ny, sx, sy, dx, dy, hit[2])

    def walk(self, start: Chord, sign: float, other: list[Chord], turning: float) -> tuple[list[Chord], str, float]:
        """Accepted chords from ``start`` (excluded) in one direction, why it stopped, and
        the whole line's absolute turning so far (radians), ``other`` direction included."""
        pixel = self.area.pixel
        line: list[Chord] = []
        # The first step goes a quarter interval: its direction is only a guess
        # (perpendicular to the light), and a short first segment lets the bend
        # test see how the line really turns at the seed.
        full = start.width / INTERVAL_DIVISOR
        interval = max(full / 4.0, min(full, pixel))  # but never below a pixel if a full step is not
        last_jump: float | None = None
        # The line arrives at start from the other direction's first point; with none
        # yet, along this direction's own first heading (perpendicular to the light).
        if other:
            last_heading = (start.sx - other[0].sx, start.sy - other[0].sy)
        else:
            last_heading = (-sign * start.dy, sign * start.dx)
        reason = "outline"
        while True:
            if len(line) >= MAX_POINTS or self.tries >= MAX_TRIES:
                return line, "limit", turning
            if interval < pixel:
                return line, reason, turning
            prev = line[-1] if line else start
            if not line:
                hx, hy = -sign * start.dy, sign * start.dx  # perpendicular to the light
            else:
                before = line[-2] if len(line) >= 2 else start
                hx, hy = prev.sx - before.sx, prev.sy - before.sy
                norm = math.hypot(hx, hy)
                if norm > 0:
                    hx, hy = hx / norm, hy / norm
                else:
                    hx, hy = -sign * prev.dy, sign * prev.dx
            px, py = prev.sx + interval * hx, prev.sy + interval * hy
            refused = None
            c = None
            if self.grid.crosses(prev.sx, prev.sy, px, py):
                refused = "outline"
            else:
                c = self.chord(px, py)
                if c is None:
                    refused = "outline"
                else:
                    gap = math.hypot(c.fx - prev.fx, c.fy - prev.fy)
                    jump = gap / interval
                    if last_jump is not None and jump > BETA * max(last_jump, JUMP_FLOOR) and not self._connected(prev, c, gap):
                        refused = "discontinuity"
                    else:
                        bend = _turn(last_heading, prev, c)
                        if bend > MAX_BEND and interval / 2.0 >= pixel:
                            # Sample sharp bends finer; a bend alone never ends the line.
                            interval /= 2.0
                            continue
                        # A polyline that turns less than pi in all cannot cross itself; one
                        # that has turned a full circle has closed a loop (a light whose foot
                        # is inside the area), even if it only runs on along itself.
                        if turning + bend > 2.0 * math.pi:
                            refused = "head-to-tail"
                        elif turning + bend >= math.pi and self._head_to_tail(prev, c, start, line, other):
                            refused = "head-to-tail"
            if refused is not None:
                reason = refused
                interval /= 2.0
                continue
            turning += bend
            last_heading = (c.sx - prev.sx, c.sy - prev.sy)
            line.append(c)
            last_jump = jump
            interval = c.width / INTERVAL_DIVISOR
            reason = "outline"

    def _connected(self, prev: Chord, new: Chord, gap: float) -> bool:
        """Whether two far neighbours are joined by a short way along the walls.

        The ratio test of section 4.2.2 also fires where the far neighbour merely
        speeds up (past a corner, onto a wall almost along the light); a true
        discontinuity (the paper's sleeve) is a jump to a part of the outline
        that is far away along the outline itself.
        """
        if prev.fwall is None or new.fwall is None:
            return False
        way = self.area.walls.wall_distance(prev.fwall, new.fwall)
        return way <= CONNECTED * gap + 2.0 * self.area.pixel

    @staticmethod
    def _head_to_tail(prev: Chord, new: Chord, start: Chord, line: list[Chord], other: list[Chord]) -> bool:
        """Whether segment prev-new crosses the line built so far (both directions)."""
        pts = [(c.sx, c.sy) for c in reversed(other)] + [(start.sx, start.sy)] + [(c.sx, c.sy) for c in line]
        if len(pts) < 3:
            return False
        arr = np.array(pts)
        # The last segment ends at prev (it shares that point): leave it out.
        return segments_cross(np.array([prev.sx, prev.sy]), np.array([new.sx, new.sy]), arr[:-2], arr[1:-1])

    def finish(self, line: list[Chord], reason: str, start: Chord) -> list[Chord]:
        """Carry an end that stopped at the outline the last short way onto it."""
        if reason != "outline" or not line:
            return line
        last = line[-1]
        before = line[-2] if len(line) >= 2 else start
        hx, hy = last.sx - before.sx, last.sy - before.sy
        norm = math.hypot(hx, hy)
        if norm == 0:
            return line
        heading = np.array([hx / norm, hy / norm])
        reach = self.area.walls.first_hit(np.array([last.sx, last.sy]), heading)
        if reach is None or reach > 4.0 * max(self.area.pixel, norm):
            return line
        ex, ey = last.sx + reach * heading[0], last.sy + reach * heading[1]
        # The end's neighbours move with it from the last chord's: at a tip that chord
        # is tiny, so they meet at the end; where the outline runs along the light the
        # far side is not dragged back along the line.
        mx, my = ex - last.sx, ey - last.sy
        return line + [Chord(ex, ey, last.fx + mx, last.fy + my, last.nx + mx, last.ny + my, ex, ey, last.dx, last.dy)]


def _turn(last_heading: tuple[float, float] | None, prev: Chord, new: Chord) -> float:
    """The absolute turning angle at prev between the last segment and prev-new."""
    if last_heading is None:
        return 0.0
    ax, ay = last_heading
    bx, by = new.sx - prev.sx, new.sy - prev.sy
    return abs(math.atan2(ax * by - ay * bx, ax * bx + ay * by))


def _weighted_mean(points: np.ndarray, pixel: float) -> np.ndarray:
    """Eq. 2 read as paper-notes.md does: a normalised weighted mean over k = i-eta..i+eta,
    ``w(i,k) = exp(-||S(i)-S(k)|| / sigma_1^2 - |i-k| / sigma_2^2)``, distances in area
    pixels (so the filter is scale invariant); end points kept."""
    n = len(points)
    offsets = np.arange(-ETA, ETA + 1)
    idx = np.arange(n)[:, None] + offsets[None, :]
    valid = (idx >= 0) & (idx < n)
    idx = np.clip(idx, 0, n - 1)
    neighbours = points[idx]  # (n, 2 eta + 1, 2)
    dist = np.hypot(*(neighbours - points[:, None, :]).transpose(2, 0, 1)) / pixel
    w = np.exp(-dist / SIGMA_1**2 - np.abs(offsets)[None, :] / SIGMA_2**2) * valid
    out = (w[:, :, None] * neighbours).sum(axis=1) / w.sum(axis=1)[:, None]
    out[0], out[-1] = points[0], points[-1]
    return out


def bilateral_filter(points: np.ndarray, pixel: float) -> np.ndarray:
    """The light bilateral filter of section 4.2.3 on the shade points (n, 2), ends kept.

    Eq. 2's weighted mean F is applied as Taubin's lambda|mu smoothing
    (lambda = :data:`TAUBIN_LAMBDA`, mu = :data:`TAUBIN_MU`, :data:`TAUBIN_PASSES`
    passes): ``S += lambda (F(S) - S)`` then ``S += mu (F(S) - S)``.

    Why not F itself: a weighted mean pulls every point toward its centre of
    curvature by about s^2 / rho (s the spacing, rho the radius of
    curvature); at the paper's spacing of a tenth of the width a disc's shade
    comes out 10-15% larger than Eq. 1 says. Tukey's twicing still leaves
    2-4% on ellipses. Taubin's pair of steps cancels the shrinkage of smooth
    curves (the shade keeps Eq. 1 within the flattening error) while still
    damping point jitter, the "small discontinuities" the filter is for.
    """
    out = points.copy()
    if len(points) < 3:
        return out
    for _ in range(TAUBIN_PASSES):
        out = out + TAUBIN_LAMBDA * (_weighted_mean(out, pixel) - out)
        out = out + TAUBIN_MU * (_weighted_mean(out, pixel) - out)
    return out


def catmull_rom(points: np.ndarray, per_span: int = 8) -> np.ndarray:
    """Densify an open polyline (n, k) along its uniform Catmull-Rom spline (the curve the
    writer draws as cubic Beziers), ``per_span`` points a span; ends are kept."""
    n = len(points)
    if n < 3:
        return points.copy()
    padded = np.concatenate([2 * points[:1] - points[1:2], points, 2 * points[-1:] - points[-2:-1]])
    p0, p1, p2, p3 = padded[:-3], padded[1:-2], padded[2:-1], padded[3:]
    t = np.linspace(0.0, 1.0, per_span, endpoint=False)[None, :, None]
    c1 = p1 + (p2 - p0) / 6.0
    c2 = p2 - (p3 - p1) / 6.0
    u = 1.0 - t
    a, b, c, d = (x[:, None, :] for x in (p1, c1, c2, p2))
    spans = u**3 * a + 3 * u * u * t * b + 3 * u * t * t * c + t**3 * d
    return np.concatenate([spans.reshape(-1, points.shape[1]), points[-1:]])


def concave_accentuation(shade: np.ndarray, far: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Eq. 4: move each S toward the chord middle by (zeta + gamma (1 - t / M_T)) ||S - B||."""
    middle = (far + near) / 2.0
    thickness = np.hypot(*(near - shade).T)
    top = thickness.max() if len(thickness) else 0.0
    rel = thickness / top if top > 0 else np.zeros_like(thickness)
    pull = ZETA + GAMMA * (1.0 - rel)  # fraction of ||S - B|| to travel
    return shade + pull[:, None] * (middle - shade)


def _close(shade: np.ndarray, side: np.ndarray, dirs: np.ndarray, push: np.ndarray, area: Area) -> BaseGeometry:
    """The area between the shade line and the closing side, clipped to the area.

    The shade line (n, 2) is drawn as its Catmull-Rom curve. The closing side
    (n, 2) is pushed a little past the outline (``push`` (n,) along ``dirs``
    (n, 2)) so that, clipped by the exact area, the shade follows the outline
    itself rather than the chords between sampled neighbours.
    """
    if len(shade) < 2:
        return Polygon()
    curve = catmull_rom(shade)
    pushed = _valid_polygon(np.concatenate([curve, (side + push[:, None] * dirs)[::-1]]))
    clipped = pushed.intersection(area.polygon)
    floor = 1e-9 * area.polygon.area  # drops the zero-area slivers clipping leaves at the ends
    pieces = [g for g in getattr(clipped, "geoms", [clipped]) if g.geom_type == "Polygon" and g.area > floor]
    if len(pieces) <= 1:
        return pieces[0] if pieces else Polygon()
    # Pieces of the pushed strip that crossed a thin wall into another part of the
    # same area are not this shade: keep only pieces overlapping the unpushed one.
    core = _valid_polygon(np.concatenate([curve, side[::-1]]))
    keep = [g for g in pieces if g.intersection(core).area > floor]
    if not keep:
        return Polygon()
    return shapely.union_all(keep) if len(keep) > 1 else keep[0]


def _valid_polygon(ring: np.ndarray) -> BaseGeometry:
    """The polygon a closed ring (n, 2) encloses, repaired where it crosses itself.

    Pushed ends can cross the line near its tips. The ring is turned to run
    counter-clockwise first: GEOS's repairs keep what a ring winds positively
    around, and would take a clockwise main part for a hole.
    """
    x, y = ring[:, 0], ring[:, 1]
    if float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) < 0:  # shoelace sign
        ring = ring[::-1]
    polygon = Polygon(ring)
    if polygon.is_valid:
        return polygon
    # buffer(0) keeps what a counter-clockwise ring winds around, in about n log n;
    # make_valid can take minutes on a long ring that crosses itself often, so it
    # is only the fallback, for short rings that buffer(0) could not mend.
    repaired = polygon.buffer(0)
    if (repaired.is_empty or not repaired.is_valid) and len(ring) <= MAX_REPAIR_VERTICES:
        repaired = shapely.make_valid(polygon, method="structure")
    parts = [g for g in getattr(repaired, "geoms", [repaired]) if g.geom_type == "Polygon" and g.area > 0]
    return shapely.union_all(parts) if len(parts) != 1 else parts[0]


def on_chords(points: np.ndarray, far: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Each point (n, 2) moved to the nearest place on its own chord [near, far] (n, 2).

    Near a tip, where chords are short and the line bends, the filter can move
    a point off its chord and out of the area; back on its chord it is inside
    again, and what the filter did along the chord is kept.
    """
    chord = near - far
    length2 = (chord * chord).sum(axis=1)
    t = np.divide(((points - far) * chord).sum(axis=1), length2, out=np.zeros(len(points)), where=length2 > 0)
    placed = far + np.clip(t, 0.0, 1.0)[:, None] * chord
    return np.where(length2[:, None] > 0, placed, points)


def build_shade(
    drawing: Drawing,
    light: Light,
    seed: Sequence[float],
    *,
    name: str = "shade",
    concave: bool = False,
    layers: Sequence[str] | None = None,
    invisible_layer: str = "invisible",
    detail_fraction: float = DETAIL_FRACTION,
) -> Shade:
    """Build the shade of the closed area around ``seed`` (x, y) under ``light``.

    ``layers`` limits the strokes that bound the shade to those layers (all when
    ``None``). Raises :class:`~svgshade.errors.SeedError` when the seed is not
    inside a closed area.
    """
    if len(seed) != 2:
        raise InputError(f"a seed is two numbers, got {tuple(seed)}")
    for label in layers or ():
        if not drawing.has_layer(label):
            known = ", ".join(repr(l) for l in drawing.layer_labels) or "none"
            raise InputError(f"no layer labelled '{label}' (layers: {known})", drawing.source)
    inkmap = InkMap.of(drawing, layers, invisible_layer)
    area = inkmap.area_at(seed, detail_fraction)
    return shade_in_area(area, light, name=name, concave=concave, protect=inkmap.protect)


def shade_in_area(
    area: Area,
    light: Light,
    *,
    name: str = "shade",
    concave: bool = False,
    protect: BaseGeometry | None = None,
) -> Shade:
    """The shade construction of section 4.2 inside an already found area."""
    walker = _Walker(area, light, concave)
    start = walker.chord(float(area.seed[0]), float(area.seed[1]))
    # No chord: a point light straight above the seed has no azimuth. A sun facing
    # the drawing casts no shade. Either way the shade is empty.
    no_shade = "light above the seed" if start is None else "light faces the drawing"
    if start is None or (isinstance(light, Sun) and light.theta == 0.0):
        empty = np.zeros((0, 2))
        return Shade(name, area.seed, light, concave, empty, empty, empty, empty, empty, Polygon(), area, (no_shade,) * 2)
    plus, plus_reason, turning = walker.walk(start, +1.0, [], 0.0)
    minus, minus_reason, _ = walker.walk(start, -1.0, plus, turning)
    plus = walker.finish(plus, plus_reason, start)
    minus = walker.finish(minus, minus_reason, start)
    chords = minus[::-1] + [start] + plus
    table = np.array([(c.px, c.py, c.fx, c.fy, c.nx, c.ny, c.sx, c.sy, c.dx, c.dy) for c in chords])
    search, far, near, raw, dirs = (table[:, i : i + 2] for i in range(0, 10, 2))
    raw = raw.copy()
    points = raw
    if concave:
        points = concave_accentuation(points, far, near)
    points = bilateral_filter(points, area.pixel)
    outside = ~shapely.contains_xy(area.outline, points[:, 0], points[:, 1])  # details' holes are fine
    if outside.any():  # near a tip the filter can move a point out of the area
        points[outside] = on_chords(points[outside], far[outside], near[outside])
    widths = np.hypot(*(far - near).T)
    push = np.maximum(0.25 * widths, 4 * area.pixel)
    if concave:
        geometry = _close(points, near, -dirs, push, area)
    else:
        geometry = _close(points, far, dirs, push, area)
    if protect is not None and not geometry.is_empty:
        geometry = geometry.difference(protect)
    for arr in (points, raw, far, near, search):
        arr.setflags(write=False)
    return Shade(
        name=name,
        seed=area.seed,
        light=light,
        concave=concave,
        points=points,
        raw_points=raw,
        far=far,
        near=near,
        search=search,
        geometry=geometry,
        area=area,
        stops=(minus_reason, plus_reason),
        tries=walker.tries,
    )
