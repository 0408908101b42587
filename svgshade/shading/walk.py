"""The shade line's walk, sections 4.2.1 and 4.2.2 of Hudon et al. (2018).

From a search point P inside an :class:`~svgshade.geometry.areas.Area`, the chord
along the light's travel direction ``d`` meets the walls at the far neighbour
N_f (along +d) and the near neighbour N_n (along -d). Eq. 1 puts the shade
point on it: ``S = N_f + (1 - cos theta) (N_n - N_f) / 2`` (Eq. 3 swaps N_f
and N_n for concave shapes).

The walk goes both ways from S(0): first perpendicular to ``d``, then along
the last two accepted points, with the search interval I = local width / 10.
A step is refused by the *intersection* criterion (the step crosses a wall,
or a ray from the new search point escapes), the *discontinuity* criterion
(consecutive far neighbours jump: per unit of step, more than beta = 3 times
the previous jump, to a part of the walls not close along them) and *head to
tail* (the new segment crosses the line). A refused step halves I; below the
area's pixel that direction ends, and :class:`Stop` says why.

Choices the paper leaves open, fixed here (each is tested against Eq. 1):

* theta is taken at the chord's middle, so S does not depend on where along
  the chord the search point lies (a point light's theta varies across it).
* Where a direction ends on the intersection criterion, the line is carried
  the last short way to the outline along its own direction
  (:meth:`Walker.finish`), so the shade meets the outline instead of stopping
  a pixel short of it.
* The discontinuity test's jump must also be far *along the walls*
  (:meth:`Walker.connected`): without that, corners and walls almost along
  the light read as jumps and stop the line short.
* The first step of each direction is a quarter interval, and a step turning
  the line by more than :data:`MAX_BEND` is retried at half the interval (the
  paper adapts I "throughout the iterative process"): a bend never ends a line.
* Every walk is bounded: at most :data:`MAX_POINTS` points a direction and
  :data:`MAX_TRIES` chord evaluations a line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from ..drawing import Point
from ..geometry.areas import Area
from ..geometry.rays import ChordIndex, WallPlace, segments_cross
from ..light import Light, PointLight, Sun
from .equations import point_light_inclination, shade_point, shaded_share

BETA = 3.0  # discontinuity ratio (section 4.2.2)
INTERVAL_DIVISOR = 10.0  # I = local width / 10 (section 4.2.1)
#: Far neighbours this many times farther apart along the walls than straight
#: are not connected: the discontinuity test's jump is real.
CONNECTED = 3.0
#: A jump ratio below this is not trusted as the base of the discontinuity test
#: (a far neighbour moving less than half a step along an almost parallel wall).
JUMP_FLOOR = 0.5
#: A step turning the line by more than this is retried at half the interval, so
#: sharp bends are sampled finely.
MAX_BEND = math.radians(10.0)
#: The first step of a direction is this share of a full interval (its heading is a guess).
FIRST_STEP = 0.25
#: At most this many points a direction.
MAX_POINTS = 1000
#: At most this many chord evaluations a line (both directions).
MAX_TRIES = 20000
#: An end stopped at the outline is carried onto it when the outline is at most this
#: many steps (or pixels) ahead.
FINISH_REACH = 4.0


class Stop(StrEnum):
    """Why one end of a shade line stopped."""

    OUTLINE = "outline"  # the intersection criterion: the next step leaves the area
    DISCONTINUITY = "discontinuity"  # the far neighbours jumped (section 4.2.2)
    HEAD_TO_TAIL = "head-to-tail"  # the line met itself, or turned a full circle
    LIMIT = "limit"  # MAX_POINTS or MAX_TRIES reached
    LIGHT_ABOVE_SEED = "light above the seed"  # a point light right above the click: no chord
    LIGHT_FACES = "light faces the drawing"  # a sun at elevation 90: no shade


@dataclass(slots=True)
class Chord:
    """One construction of the walk, in plain floats (its hot loop): the search point P,
    the far and near neighbours N_f and N_n, the shade point S, the light's travel
    direction d there, and where N_f is on the walls (``None`` when not known)."""

    px: float
    py: float
    fx: float
    fy: float
    nx: float
    ny: float
    sx: float
    sy: float
    dx: float
    dy: float
    far_place: WallPlace | None = None
    width: float = field(init=False)  # ||N_f - N_n||, Omega of section 5.2

    def __post_init__(self) -> None:
        self.width = math.hypot(self.fx - self.nx, self.fy - self.ny)


@dataclass(slots=True)
class _Step:
    """The outcome of trying one step: a new chord, or why not, or "retry finer".
    ``bend`` is the signed turn (radians) the step makes at the previous point."""

    chord: Chord | None = None
    refused: Stop | None = None
    finer: bool = False
    jump: float = 0.0
    bend: float = 0.0


@dataclass(slots=True)
class Turning:
    """How much a line has turned so far, in radians: ``total`` in absolute value (a line
    that has turned less than pi in all cannot cross itself) and ``winding``, signed (a
    line that has wound a full circle has closed a loop). A zigzag adds to the first only."""

    total: float = 0.0
    winding: float = 0.0

    def after(self, bend: float) -> Turning:
        return Turning(self.total + abs(bend), self.winding + bend)


@dataclass(slots=True)
class DirectionWalk:
    """The accepted chords of one direction (the start excluded), why it stopped, and the
    whole line's turning so far, the other direction included."""

    chords: list[Chord]
    stop: Stop
    turning: Turning


class Walker:
    """One shade line's construction state: the light, the area's chord index and step grid,
    and the count of chord evaluations (``tries``)."""

    def __init__(self, area: Area, light: Light, concave: bool) -> None:
        self.area = area
        self.light = light
        self.concave = concave
        self.tries = 0
        self.grid = area.walls.grid
        self.point: PointLight | None = None
        if isinstance(light, Sun):
            d = light.direction
            self.sun: Point | None = (float(d[0]), float(d[1]))
            self.sun_k = shaded_share(light.theta)
            self.index = ChordIndex(area.walls.start, area.walls.edge, direction=d)
        else:
            self.sun, self.sun_k, self.point = None, 0.0, light
            self.index = ChordIndex(area.walls.start, area.walls.edge, foot=(light.x, light.y))

    def chord(self, px: float, py: float) -> Chord | None:
        """The construction at search point (px, py), or None when it is not enclosed."""
        self.tries += 1
        if self.sun is not None:
            dx, dy = self.sun
        else:
            assert self.point is not None
            vx, vy = px - self.point.x, py - self.point.y  # from the light toward P
            dist = math.hypot(vx, vy)
            if dist == 0.0:
                return None  # the light stands right above P: no azimuth, no chord
            dx, dy = vx / dist, vy / dist
        hit = self.index.chord(px, py, dx, dy)
        if hit is None:
            return None
        fx, fy = px + hit.far * dx, py + hit.far * dy
        nx, ny = px - hit.near * dx, py - hit.near * dy
        k = self.sun_k if self.point is None else self._point_light_k((fx + nx) / 2.0, (fy + ny) / 2.0)
        sx, sy = shade_point(nx, fx, k, self.concave), shade_point(ny, fy, k, self.concave)
        return Chord(px, py, fx, fy, nx, ny, sx, sy, dx, dy, hit.place)

    def _point_light_k(self, mx: float, my: float) -> float:
        """(1 - cos theta) / 2 for the point light, theta taken at the chord's middle."""
        assert self.point is not None
        dist = math.hypot(self.point.x - mx, self.point.y - my)
        return shaded_share(point_light_inclination(dist, self.point.z))

    def walk(self, start: Chord, sign: float, other: list[Chord], turning: Turning) -> DirectionWalk:
        """Walk from ``start`` in one direction (``sign`` +1 or -1); ``other`` is the other
        direction's line so far, and ``turning`` its turning."""
        pixel = self.area.pixel
        line: list[Chord] = []
        full = start.width / INTERVAL_DIVISOR
        # The first step's direction is only a guess (perpendicular to the light); a short
        # first segment lets the bend test see how the line really turns at the seed.
        interval = max(full * FIRST_STEP, min(full, pixel))  # but never below a pixel if a full step is not
        last_jump: float | None = None
        # The line arrives at start from the other direction's first point; with none
        # yet, along this direction's own first heading (perpendicular to the light).
        if other:
            last_heading = (start.sx - other[0].sx, start.sy - other[0].sy)
        else:
            last_heading = (-sign * start.dy, sign * start.dx)
        reason = Stop.OUTLINE
        while True:
            if len(line) >= MAX_POINTS or self.tries >= MAX_TRIES:
                return DirectionWalk(line, Stop.LIMIT, turning)
            if interval < pixel:
                return DirectionWalk(line, reason, turning)
            prev = line[-1] if line else start
            hx, hy = self._heading(line, start, sign)
            step = self._try(prev, prev.sx + interval * hx, prev.sy + interval * hy, interval, last_jump)
            if step.chord is not None:
                step = self._check_turn(step, last_heading, prev, interval, turning, start, line, other)
            if step.finer:  # sample a sharp bend finer; a bend alone never ends the line
                interval /= 2.0
                continue
            if step.refused is not None or step.chord is None:
                reason = step.refused or Stop.OUTLINE
                interval /= 2.0
                continue
            new = step.chord
            turning = turning.after(step.bend)
            last_heading = (new.sx - prev.sx, new.sy - prev.sy)
            line.append(new)
            last_jump = step.jump
            interval = new.width / INTERVAL_DIVISOR
            reason = Stop.OUTLINE

    @staticmethod
    def _heading(line: list[Chord], start: Chord, sign: float) -> Point:
        """The unit direction of the next step: along the last two points, or, with none
        yet, perpendicular to the light."""
        prev = line[-1] if line else start
        if line:
            before = line[-2] if len(line) >= 2 else start
            hx, hy = prev.sx - before.sx, prev.sy - before.sy
            norm = math.hypot(hx, hy)
            if norm > 0:
                return hx / norm, hy / norm
        return -sign * prev.dy, sign * prev.dx

    def _try(self, prev: Chord, px: float, py: float, interval: float, last_jump: float | None) -> _Step:
        """The intersection and discontinuity criteria for a step from ``prev`` to (px, py)."""
        if self.grid.crosses(prev.sx, prev.sy, px, py):
            return _Step(refused=Stop.OUTLINE)
        new = self.chord(px, py)
        if new is None:
            return _Step(refused=Stop.OUTLINE)
        gap = math.hypot(new.fx - prev.fx, new.fy - prev.fy)
        jump = gap / interval
        if last_jump is not None and jump > BETA * max(last_jump, JUMP_FLOOR) and not self.connected(prev, new, gap):
            return _Step(refused=Stop.DISCONTINUITY)
        return _Step(chord=new, jump=jump)

    def _check_turn(
        self,
        step: _Step,
        last_heading: Point,
        prev: Chord,
        interval: float,
        turning: Turning,
        start: Chord,
        line: list[Chord],
        other: list[Chord],
    ) -> _Step:
        """The bend test and the head-to-tail criterion for an otherwise accepted step."""
        assert step.chord is not None
        bend = _turn(last_heading, prev, step.chord)
        if abs(bend) > MAX_BEND and interval / 2.0 >= self.area.pixel:
            return _Step(finer=True)
        after = turning.after(bend)
        # A line that has wound a full circle has closed a loop (a light whose foot is
        # inside the area), even if it only runs on along itself. Absolute turning would
        # not do here: a zigzag near an end, at steps too short to retry, piles it up
        # without winding, and stopped convex shades up to a quarter short.
        if abs(after.winding) > 2.0 * math.pi:
            return _Step(refused=Stop.HEAD_TO_TAIL)
        # A polyline that turns less than pi in all cannot cross itself: only past that
        # is the crossing test worth its cost.
        if after.total >= math.pi and _crosses_line(prev, step.chord, start, line, other):
            return _Step(refused=Stop.HEAD_TO_TAIL)
        step.bend = bend
        return step

    def connected(self, prev: Chord, new: Chord, gap: float) -> bool:
        """Whether two far neighbours are joined by a short way along the walls.

        The ratio test of section 4.2.2 also fires where the far neighbour merely
        speeds up (past a corner, onto a wall almost along the light); a true
        discontinuity (the paper's sleeve) is a jump to a part of the outline
        that is far away along the outline itself.
        """
        if prev.far_place is None or new.far_place is None:
            return False
        way = self.area.walls.wall_distance(prev.far_place, new.far_place)
        return way <= CONNECTED * gap + 2.0 * self.area.pixel

    def finish(self, walked: DirectionWalk, start: Chord) -> list[Chord]:
        """The direction's chords, an end that stopped at the outline carried the last short
        way onto it."""
        line = walked.chords
        if walked.stop is not Stop.OUTLINE or not line:
            return line
        last = line[-1]
        before = line[-2] if len(line) >= 2 else start
        hx, hy = last.sx - before.sx, last.sy - before.sy
        norm = math.hypot(hx, hy)
        if norm == 0:
            return line
        heading = np.array([hx / norm, hy / norm])
        reach = self.area.walls.first_hit(np.array([last.sx, last.sy]), heading)
        if reach is None or reach > FINISH_REACH * max(self.area.pixel, norm):
            return line
        ex, ey = last.sx + reach * heading[0], last.sy + reach * heading[1]
        # The end's neighbours move with it from the last chord's: at a tip that chord
        # is tiny, so they meet at the end; where the outline runs along the light the
        # far side is not dragged back along the line.
        mx, my = ex - last.sx, ey - last.sy
        end = Chord(ex, ey, last.fx + mx, last.fy + my, last.nx + mx, last.ny + my, ex, ey, last.dx, last.dy)
        return [*line, end]


def _turn(last_heading: Point, prev: Chord, new: Chord) -> float:
    """The signed turning angle at prev between the last segment and prev-new (radians)."""
    ax, ay = last_heading
    bx, by = new.sx - prev.sx, new.sy - prev.sy
    return math.atan2(ax * by - ay * bx, ax * bx + ay * by)


def _crosses_line(prev: Chord, new: Chord, start: Chord, line: list[Chord], other: list[Chord]) -> bool:
    """Whether segment prev-new crosses the line built so far (both directions)."""
    pts = [(c.sx, c.sy) for c in reversed(other)] + [(start.sx, start.sy)] + [(c.sx, c.sy) for c in line]
    if len(pts) < 3:
        return False
    arr = np.array(pts)
    # The last segment ends at prev (it shares that point): leave it out.
    return segments_cross(np.array([prev.sx, prev.sy]), np.array([new.sx, new.sy]), arr[:-2], arr[1:-1])
