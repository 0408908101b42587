"""What a job carries through its frames: each shade and each shadow as one tracked item.

A :class:`Tracked` item holds its spec (a :class:`~svgshade.animation.job.ShadeJob` or
:class:`~svgshade.animation.job.ShadowJob`) and its :class:`Track` (what it was in the last
two frames). The carry is the same for both kinds (seeded where the job clicks, else carried by
the paper's test, else pending for area correspondence); what differs is a method of the kind:
how it is built from a click, how the paper's test carries it, what its report row says, and
how matched areas place it (:class:`TrackedShade`, :class:`TrackedShadow`).

:class:`RunState` is what every frame's shading shares: the job, the two frames before, what
was lost or is uncertain so far, and the surfaces inflated so far.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic, Literal, TypeVar

import shapely

from ..drawing import Point
from ..errors import InputError, SeedError
from ..geometry.catalog import list_areas, placed
from ..geometry.surface import SurfaceMemo
from ..light import Light
from ..shading.engine import Shade, build_shade, empty_reason
from ..shading.shadow import Shadow, build_shadow
from .correspond import FrameArea, Match
from .frames import Frame
from .job import Job, ShadeJob, ShadowJob
from .propagate import propagate
from .remember import Remembered
from .report import Method, Row, Status

Warn = Callable[[str], None]
#: A tracked item's kind, as the report and the earlier run's choices name it.
Kind = Literal["shade", "shadow"]
#: A matched area in the frame before, with what it matched in this frame.
Pair = tuple[FrameArea, Match]

Spec = TypeVar("Spec", ShadeJob, ShadowJob)
Built = TypeVar("Built", Shade, Shadow)


def where(kind: Kind, name: str, frame: Frame) -> str:
    """A shade or shadow in ``frame``, as every message names it (the command line's, a
    job's, the studio's)."""
    return f"{kind} '{name}', frame {frame.number} ({frame.source.name})"


@dataclass(frozen=True)
class Entry:
    """One shade's or shadow's outcome in one frame: its report row, and what was built."""

    row: Row
    item: Shade | Shadow | None = field(default=None, repr=False)

    @property
    def name(self) -> str:
        return self.row.name

    @property
    def status(self) -> Status:
        return self.row.status


@dataclass
class Track(Generic[Built]):
    """One item's propagation state: what it was in the last two frames (``previous`` in the
    frame before this one, ``before`` in the one before that). ``started`` stays true once
    seeded, so a loss is reported until a new seed."""

    before: Built | None = None
    previous: Built | None = None
    started: bool = False

    def advance(self, built: Built) -> None:
        self.before, self.previous, self.started = self.previous, built, True

    def lose(self) -> None:
        self.before = self.previous = None


@dataclass
class RunState:
    """What every frame's shading needs: the job, the two frames before, what was lost
    and what is uncertain so far (one message each), and the surfaces inflated so far (a
    pose held or drawn again is not inflated again)."""

    job: Job
    warn: Warn | None
    lost: list[str] = field(default_factory=list)
    uncertain: list[str] = field(default_factory=list)
    previous_frame: Frame | None = None
    frame_before: Frame | None = None
    remembered: Remembered | None = None
    reused: int = 0
    surfaces: SurfaceMemo = field(default_factory=SurfaceMemo)

    def lose(self, message: str) -> None:
        self.lost.append(message)
        self._say(message)

    def flag(self, message: str) -> None:
        self.uncertain.append(message)
        self._say(message)

    def say(self, message: str) -> None:
        """A warning that is neither a loss nor a doubt (an empty shade)."""
        self._say(message)

    def _say(self, message: str) -> None:
        if self.warn is not None:
            self.warn(message)

    def step(self, frame: Frame) -> None:
        self.frame_before, self.previous_frame = self.previous_frame, frame


@dataclass(frozen=True)
class Carried:
    """How a shade or shadow came into this frame from the one before."""

    method: Method
    confidence: float
    similarity: float | None = None


@dataclass(frozen=True)
class Claim:
    """An area the paper's test carried an item into: from ``source`` (a point in the frame
    before) to ``target`` (a point in this one), under the item's bounding ``layers``."""

    layers: tuple[str, ...] | None
    source: Point
    target: Point


@dataclass(frozen=True)
class Pending:
    """An item whose candidates all failed the paper's test in this frame: it waits for area
    correspondence (:mod:`svgshade.animation.match`)."""

    item: Tracked[Any, Any]


class Tracked(ABC, Generic[Spec, Built]):
    """One shade or shadow of a job, carried frame to frame: its spec and its track."""

    kind: ClassVar[Kind]

    def __init__(self, spec: Spec) -> None:
        self.spec: Spec = spec
        self.track: Track[Built] = Track()

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def layers(self) -> list[str] | None:
        """The layers whose ink bounds the item's areas (``None``: all)."""
        return list(self.spec.layers) if self.spec.layers else None

    def where(self, frame: Frame) -> str:
        """The item in ``frame``, as messages name it."""
        return where(self.kind, self.name, frame)

    def outcome(self, run: RunState, frame: Frame, light: Light, claims: list[Claim]) -> Entry | Pending | None:
        """The item in one frame: seeded where the job clicks, else carried from the frame
        before by the paper's test (its areas added to ``claims``), else pending for area
        correspondence; ``None`` before its first click."""
        if frame.number in self.clicks:
            try:
                built = self.seeded(run, frame, light)
            except InputError as exc:
                where = self.where(frame)
                line = run.job.lines.get((self.name, frame.number))
                raise InputError(f"{where}: {exc.message}", run.job.source, line) from None
            self.track.advance(built)
            return self.row(run, frame, built, None)
        if self.track.previous is None or run.previous_frame is None:
            return Entry(Row(self.name, Status.LOST)) if self.track.started else None
        carried = self.carry(run, frame, light, self.track.previous, self.track.before)
        if carried is None:
            return Pending(self)
        built, how, claimed = carried
        claims.extend(claimed)
        self.track.advance(built)
        return self.row(run, frame, built, how)

    def remembered(self, run: RunState, frame: Frame, light: Light) -> Entry | None:
        """The entry an earlier run's correspondence gives the item in ``frame``, built under
        this light, or ``None`` (nothing remembered, or it cannot be built here)."""
        assert run.remembered is not None
        known = run.remembered.clicks.get((frame.number, self.kind, self.name))
        if known is None:
            return None
        click, confidence = known
        try:
            built = self.build(run, frame, light, click)
        except InputError:
            return None
        self.track.advance(built)
        run.reused += 1
        return self.row(run, frame, built, Carried(Method.MATCHED, confidence))

    def lost(self, run: RunState, frame: Frame, why: str) -> Entry:
        """The item lost in ``frame``, said with ``why``: its track ends until a new click."""
        self.track.lose()
        run.lose(f"{self.where(frame)}: lost ({why}); {self.restart}")
        return Entry(Row(self.name, Status.LOST))

    def status(self, run: RunState, frame: Frame, carried: Carried) -> Status:
        """PROPAGATED, or UNCERTAIN (said on stderr) below the job's ``review_below``."""
        if carried.confidence >= run.job.review_below:
            return Status.PROPAGATED
        run.flag(
            f"{self.where(frame)}: uncertain ({carried.method} with confidence {carried.confidence:.2f}, "
            f"below review_below {run.job.review_below:g}); check it"
        )
        return Status.UNCERTAIN

    @property
    @abstractmethod
    def clicks(self) -> Mapping[int, object]:
        """The job's clicks for the item, by frame number."""

    @property
    @abstractmethod
    def restart(self) -> str:
        """What the artist does to restart a lost item."""

    @abstractmethod
    def seeded(self, run: RunState, frame: Frame, light: Light) -> Built:
        """The item built from the job's click in ``frame``."""

    @abstractmethod
    def build(self, run: RunState, frame: Frame, light: Light, click: tuple[Point, ...]) -> Built:
        """The item built from ``click`` (a shade's seeds, a shadow's two ends) in ``frame``."""

    @abstractmethod
    def carry(
        self, run: RunState, frame: Frame, light: Light, previous: Built, before: Built | None
    ) -> tuple[Built, Carried, list[Claim]] | None:
        """The item carried into ``frame`` by the paper's test, how, and the areas it claims;
        or ``None``."""

    @abstractmethod
    def row(self, run: RunState, frame: Frame, built: Built, carried: Carried | None) -> Entry:
        """The built item's report row (``carried`` is ``None`` for a seeded one)."""

    @abstractmethod
    def clicks_before(self) -> list[tuple[Point, Point | None]]:
        """The item's clicks in the frame before, each with the same click in the frame before
        that (``None`` where unknown): what area correspondence matches."""

    @abstractmethod
    def matched(self, run: RunState, frame: Frame, light: Light, pairs: list[Pair | None]) -> Entry:
        """The item placed by the areas its clicks' areas matched (one pair a click), or lost."""


class ShadeBuilder:
    """Builds one shade spec's shade in one frame under one light, from a seed.

    A whole-area shade is the same from any seed in its area, and the paper's
    candidates often fall in one area, so each area's shade is built once: a seed in
    an area already built returns that shade as it is (its seed is the first click
    that found the area). The paper's single walk (construction ``walk``) depends on its
    seed and is always built.
    """

    def __init__(self, run: RunState, spec: ShadeJob, frame: Frame, light: Light) -> None:
        self.run, self.spec, self.frame, self.light = run, spec, frame, light
        self.built: dict[shapely.Polygon, Shade] = {}  # by the area's polygon

    def __call__(self, seed: Point, joined: tuple[Point, ...] = ()) -> Shade:
        """The shade from ``seed``; with ``joined``, of the union of its area and theirs."""
        spec, bounds = self.spec, self.run.job.bounds(self.spec.layers)
        if self.built and not joined:
            known = self.built.get(self.frame.analysis.inkmap(bounds).area_at(seed).polygon)
            if known is not None:
                return known
        shade = build_shade(
            self.frame.analysis, self.light, seed, name=spec.name, concave=spec.concave, bounds=bounds,
            construction=spec.construction, joined=joined, surfaces=self.run.surfaces, tones=self.run.job.look.tones,
            other_keys=self.run.job.other_keys_at(self.frame.number), creases=spec.creases, parts=spec.parts,
        )  # fmt: skip
        if spec.construction != "walk" and not joined:
            self.built[shade.area.polygon] = shade
        return shade


class TrackedShade(Tracked[ShadeJob, Shade]):
    """A shade of the job: seeded at a click (a point, an area, a union of areas or an
    element), carried by the paper's test on its shade line."""

    kind = "shade"

    @property
    def clicks(self) -> Mapping[int, object]:
        return self.spec.clicks

    @property
    def restart(self) -> str:
        return "seed it again to restart"

    def seeded(self, run: RunState, frame: Frame, light: Light) -> Shade:
        at = self.spec.clicks[frame.number]
        if isinstance(at, tuple):
            return self.build(run, frame, light, (at,))
        # An area's number, a union or an element id, placed on this frame's areas.
        entries = list_areas(frame.analysis, run.job.bounds(self.layers))
        return self.build(run, frame, light, placed(at, entries, frame.drawing))

    def build(self, run: RunState, frame: Frame, light: Light, click: tuple[Point, ...]) -> Shade:
        return ShadeBuilder(run, self.spec, frame, light)(click[0], tuple(click[1:]))

    def carry(
        self, run: RunState, frame: Frame, light: Light, previous: Shade, before: Shade | None
    ) -> tuple[Shade, Carried, list[Claim]] | None:
        if previous.joined:
            # Beyond the paper: its candidates would each find one member of a union of areas.
            # Area correspondence carries every member instead (matched).
            return None
        assert run.previous_frame is not None
        build = ShadeBuilder(run, self.spec, frame, light)
        before_frame, invisible = run.previous_frame.analysis, run.job.invisible_layer
        result = propagate(previous, before, before_frame, frame.analysis, build, invisible)
        if result.shade is None or result.confidence is None:
            return None
        claims = [Claim(self.spec.layers, previous.seed, result.shade.seed)]
        return result.shade, Carried(Method.PAPER, result.confidence, result.similarity), claims

    def row(self, run: RunState, frame: Frame, built: Shade, carried: Carried | None) -> Entry:
        """One with nothing to shade is said on stderr and marked empty, unless it is uncertain."""
        status = Status.SEEDED if carried is None else self.status(run, frame, carried)
        if built.geometry.is_empty and status is not Status.UNCERTAIN:
            status = Status.EMPTY
            run.say(f"{self.where(frame)}: empty ({empty_reason(built)})")
        row = Row(
            self.name, status, built.clicks, None if carried is None else carried.similarity, len(built.points),
            round(built.fraction, 6), built.lines, None if carried is None else carried.method,
            None if carried is None else round(carried.confidence, 4),
        )  # fmt: skip
        return Entry(row, built)

    def clicks_before(self) -> list[tuple[Point, Point | None]]:
        now, then = self.track.previous, self.track.before
        assert now is not None
        same = then is not None and len(then.clicks) == len(now.clicks)
        return [(click, then.clicks[i] if same and then is not None else None) for i, click in enumerate(now.clicks)]

    def matched(self, run: RunState, frame: Frame, light: Light, pairs: list[Pair | None]) -> Entry:
        """The shade built in the areas matched to its clicks' areas (one, or each area of a
        union: as sure as its least sure match), or lost."""
        found = [pair[1] for pair in pairs if pair is not None and pair[1].area is not None]
        if found and len(found) == len(pairs):
            points = tuple(m.area.point for m in found if m.area is not None)
            try:
                shade = self.build(run, frame, light, points)
            except SeedError:
                pass  # on a line; or a union's areas no longer touch
            else:
                self.track.advance(shade)
                confidence = min(m.confidence for m in found)
                return self.row(run, frame, shade, Carried(Method.MATCHED, confidence))
        why = (
            "an area of its union matches no area, or the matched areas do not touch"
            if len(pairs) > 1
            else "no candidate passed the width test and no area matches"
        )
        return self.lost(run, frame, why)


class TrackedShadow(Tracked[ShadowJob, Shadow]):
    """A shadow of the job: cast by a drag from the casting area to the receiving one,
    carried as its casting shade is; the drag moves with it, unchanged in length and
    direction (so the depth difference it sets is kept)."""

    kind = "shadow"

    @property
    def clicks(self) -> Mapping[int, object]:
        return self.spec.clicks

    @property
    def restart(self) -> str:
        return "drag it again to restart"

    def seeded(self, run: RunState, frame: Frame, light: Light) -> Shadow:
        return self.build(run, frame, light, self.spec.clicks[frame.number])

    def build(self, run: RunState, frame: Frame, light: Light, click: tuple[Point, ...]) -> Shadow:
        start, end = click
        return build_shadow(frame.analysis, light, start, end, name=self.name, bounds=run.job.bounds(self.layers))

    def carry(
        self, run: RunState, frame: Frame, light: Light, previous: Shadow, before: Shadow | None
    ) -> tuple[Shadow, Carried, list[Claim]] | None:
        """The drag's end must land on the paint it ended on before."""
        job = run.job
        assert run.previous_frame is not None
        drag = (previous.end[0] - previous.start[0], previous.end[1] - previous.start[1])
        receiving = run.previous_frame.analysis.paint_at(previous.end, job.invisible_layer)
        # The casting shade is a plain shade of the casting area, bounded by the shadow's layers.
        casting = ShadeBuilder(run, ShadeJob.of(previous.name, {}, layers=self.spec.layers), frame, light)
        earlier = before.casting if before is not None else None
        moved = propagate(
            previous.casting, earlier, run.previous_frame.analysis, frame.analysis, casting, job.invisible_layer
        )
        if moved.shade is None or moved.confidence is None:
            return None
        start = moved.shade.seed
        end = (start[0] + drag[0], start[1] + drag[1])
        if frame.analysis.paint_at(end, job.invisible_layer) != receiving:
            return None
        try:
            shadow = self.build(run, frame, light, (start, end))
        except InputError:
            return None
        layers = self.spec.layers
        claims = [Claim(layers, previous.start, shadow.start), Claim(layers, previous.end, shadow.end)]
        return shadow, Carried(Method.PAPER, moved.confidence, moved.similarity), claims

    def row(self, run: RunState, frame: Frame, built: Shadow, carried: Carried | None) -> Entry:
        if carried is None:  # the drag as the job gives it
            start, end = self.spec.clicks[frame.number]
            return Entry(Row(self.name, Status.SEEDED, (start, end), None, len(built.border)), built)
        status = self.status(run, frame, carried)
        row = Row(
            self.name, status, (built.start, built.end), carried.similarity, len(built.border),
            method=carried.method, confidence=round(carried.confidence, 4),
        )  # fmt: skip
        return Entry(row, built)

    def clicks_before(self) -> list[tuple[Point, Point | None]]:
        now, old = self.track.previous, self.track.before
        assert now is not None
        return [(now.start, old.start if old else None), (now.end, old.end if old else None)]

    def matched(self, run: RunState, frame: Frame, light: Light, pairs: list[Pair | None]) -> Entry:
        """The shadow cast by the drag moved with its matched areas, or lost."""
        cast, receive = pairs
        previous = self.track.previous
        assert previous is not None
        if cast is not None and receive is not None and cast[1].area is not None and receive[1].area is not None:
            drag = _moved_drag(previous.start, previous.end, (cast[0], cast[1].area), (receive[0], receive[1].area))
            if drag is not None:
                try:
                    shadow = self.build(run, frame, light, drag)
                except InputError:
                    pass
                else:
                    self.track.advance(shadow)
                    confidence = min(cast[1].confidence, receive[1].confidence)
                    return self.row(run, frame, shadow, Carried(Method.MATCHED, confidence))
        return self.lost(run, frame, "no candidate passed the width test and no area matches")


def _moved_drag(
    start: Point, end: Point, cast: tuple[FrameArea, FrameArea], receive: tuple[FrameArea, FrameArea]
) -> tuple[Point, Point] | None:
    """A drag moved with its matched areas, keeping its length and direction (so the depth
    difference it sets is kept): its start moves with the casting area (or goes to its
    point when it would fall outside), else its end moves with the receiving area.
    ``None`` when neither keeps both ends in their areas. Each pair is (before, after)."""
    drag = (end[0] - start[0], end[1] - start[1])

    def moved(point: Point, pair: tuple[FrameArea, FrameArea]) -> Point:
        (bx, by), (ax, ay) = pair[0].centroid, pair[1].centroid
        return (point[0] + ax - bx, point[1] + ay - by)

    def inside(point: Point, area: FrameArea) -> bool:
        return bool(shapely.contains_xy(area.polygon, *point))

    new_start = moved(start, cast)
    if not inside(new_start, cast[1]):
        new_start = cast[1].point
    new_end = (new_start[0] + drag[0], new_start[1] + drag[1])
    if inside(new_end, receive[1]):
        return new_start, new_end
    new_end = moved(end, receive)
    new_start = (new_end[0] - drag[0], new_end[1] - drag[1])
    if inside(new_end, receive[1]) and inside(new_start, cast[1]):
        return new_start, new_end
    return None
