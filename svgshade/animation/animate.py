"""Run a job: shade every frame of an animation from a few clicks (section 5).

Everything is read and computed before anything is written, so a bad frame or
a bad click stops the run with nothing written. Then every output is written
atomically: each frame's SVG under the output folder (or one SVG for layer
frames, a Shading sub-layer inside each frame layer) and ``report.json``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import shapely
from lxml import etree

from ..clicks import AreaUnion, ClickAt
from ..drawing import Drawing, MarkKind, Point
from ..errors import InputError, SeedError
from ..geometry.areas import InkKey, InkMap
from ..geometry.catalog import list_areas, placed
from ..geometry.fills import paint_at
from ..geometry.surface import SurfaceMemo
from ..io.budget import DEFAULT_LIMITS, Limits
from ..io.files import OutputBatch, check_output, make_folder, same_file
from ..io.safexml import parse_svg_bytes
from ..light import Light
from ..paint import SHADE_PAINT, SHADOW_PAINT, Paint
from ..shading.engine import Shade, build_shade, empty_reason
from ..shading.shadow import Shadow, build_shadow
from .correspond import FrameArea, FrameAreas, Match, Source, frame_shift, match
from .frames import Frame, isolate_frame, read_frame_files, read_layer_frames
from .job import Job, ShadeJob, ShadowJob
from .preview import preview_files
from .propagate import propagate
from .report import REPORT_NAME, FrameReport, Method, Report, Review, Row, Status, read_report, review_of
from .shaded import frame_file, layer_frames_file

Warn = Callable[[str], None]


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
class FrameResult:
    frame: Frame
    output: Path
    shades: list[Entry]
    shadows: list[Entry]


@dataclass
class RunResult:
    frames: list[FrameResult]
    report: Path
    lost: list[str]  # one message per loss
    uncertain: list[str] = field(default_factory=list)  # one message per uncertain shade or shadow
    reused: int = 0  # placed where an earlier run's correspondence put them (a relight)
    previews: tuple[Path, ...] = ()  # the contact sheet and the animation, when asked for

    @property
    def outputs(self) -> list[Path]:
        return sorted({f.output for f in self.frames})


@dataclass
class _Track:
    """One shade's (or shadow's) propagation state: what it was in the last two frames
    (``previous`` in the frame before this one, ``before`` in the one before that).
    ``started`` stays true once seeded, so a loss is reported until a new seed."""

    before: Shade | Shadow | None = None
    previous: Shade | Shadow | None = None
    started: bool = False

    def advance(self, item: Shade | Shadow) -> None:
        self.before, self.previous, self.started = self.previous, item, True

    def lose(self) -> None:
        self.before = self.previous = None


@dataclass
class _Run:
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

    def _say(self, message: str) -> None:
        if self.warn is not None:
            self.warn(message)

    def step(self, frame: Frame) -> None:
        self.frame_before, self.previous_frame = self.previous_frame, frame


@dataclass(frozen=True)
class _Carried:
    """How a shade or shadow came into this frame from the one before."""

    method: Method
    confidence: float
    similarity: float | None = None


@dataclass(frozen=True)
class Remembered:
    """What correspondence found in an earlier run of the same job: for (frame, kind, name),
    the click it chose and its confidence. Correspondence does not depend on the light, so a
    rerun with only the light changed takes these instead of matching again; the paper's
    test, which does depend on it, still runs first."""

    clicks: dict[tuple[int, str, str], tuple[tuple[Point, ...], float]] = field(default_factory=dict)

    @classmethod
    def of(
        cls, job: Job, frames: list[Frame], shades: list[ShadeJob], shadows: list[ShadowJob], warn: Warn | None = None
    ) -> Remembered:
        """The earlier run's choices, from ``report.json`` in the output folder, when that run
        had the same frames and the same clicks; else nothing. A report that is not one (a
        stranger's, a damaged one) is never trusted: it is ignored, and ``warn`` says so."""
        report = _earlier_report(job.output / REPORT_NAME, warn)
        if report is None or len(report.frames) != len(frames) or report.tracking != tracking_of(job, shades, shadows):
            return cls()
        base = job.source.parent
        clicks: dict[tuple[str, str, int], object] = {
            ("shade", s.name, n): at for s in shades for n, at in s.seeds.items()
        }
        clicks |= {("shadow", s.name, n): drag for s in shadows for n, drag in s.drags.items()}
        found: dict[tuple[int, str, str], tuple[tuple[Point, ...], float]] = {}
        for earlier, frame in zip(report.frames, frames, strict=True):
            if earlier.source.split("#")[0] != Path(os.path.relpath(frame.source, base)).as_posix():
                return cls()
            if earlier.digest != frame.digest:
                return cls()  # a frame redrawn: correspondence may match it elsewhere now
            for kind, rows in (("shade", earlier.shades), ("shadow", earlier.shadows)):
                for row in rows:
                    given = clicks.get((kind, row.name, frame.number))
                    if row.status is Status.SEEDED and not _same_click(given, row.click):
                        return cls()  # a click changed: track again
                    if row.method is Method.MATCHED and row.click is not None and row.confidence is not None:
                        found[(frame.number, kind, row.name)] = (row.click, row.confidence)
        stored = set()
        for earlier in report.frames:
            for kind, rows in (("shade", earlier.shades), ("shadow", earlier.shadows)):
                stored |= {(kind, row.name, earlier.frame) for row in rows if row.status is Status.SEEDED}
        return cls(found) if set(clicks) == stored else cls()  # no click added or taken away


def _earlier_report(path: Path, warn: Warn | None) -> Report | None:
    """The report an earlier run left at ``path``, or ``None``: none there, or one that is
    not a report (said through ``warn``)."""
    try:
        return read_report(path) if path.is_file() else None
    except InputError as exc:
        if warn is not None:
            warn(f"{exc}; ignored: the frames are tracked anew")
        return None


def tracking_of(job: Job, shades: Sequence[ShadeJob], shadows: Sequence[ShadowJob]) -> str:
    """What besides frames and clicks decides where shades are tracked, as a short string:
    each name's bounding layers, the gap size and the invisible-lines layer."""
    layers = {s.name: list(s.layers or ()) for s in shades} | {s.name: list(s.layers or ()) for s in shadows}
    settings = {"layers": layers, "close_gaps": job.close_gaps, "invisible_layer": job.invisible_layer}
    return json.dumps(settings, sort_keys=True, separators=(",", ":"))


def _same_click(given: object, stored: tuple[Point, ...] | None) -> bool:
    """Whether a job's click (a point, an area number or a drag) is the one a report stored."""
    if isinstance(given, int | str | AreaUnion):
        return stored is not None  # area:N, area:N+M and id:NAME are placed anew each run: the same click
    if not isinstance(given, tuple) or stored is None:
        return False
    points = [p for p in given if isinstance(p, tuple)] if given and isinstance(given[0], tuple) else [given]
    return len(points) == len(stored) and all(
        abs(float(a[0]) - b[0]) < 1e-9 and abs(float(a[1]) - b[1]) < 1e-9 for a, b in zip(points, stored, strict=True)
    )


@dataclass(frozen=True)
class _Pending:
    """A shade or shadow whose candidates all failed the paper's test in this frame: it
    waits for area correspondence (:mod:`svgshade.animation.correspond`)."""

    spec: ShadeJob | ShadowJob
    track: _Track


@dataclass(frozen=True)
class _Claim:
    """An area the paper's test carried a shade into: from ``source`` (a point in the frame
    before) to ``target`` (a point in this one), under the spec's bounding ``layers``."""

    layers: tuple[str, ...] | None
    source: Point
    target: Point


def _with_marks(job: Job, frames: list[Frame]) -> tuple[list[ShadeJob], list[ShadowJob]]:
    """The job's shades and shadows plus the clicks drawn in the frames' svgshade layers."""
    shades = {s.name: s for s in job.shades}
    shadows = {s.name: s for s in job.shadows}
    for frame in frames:
        for mark in frame.marks:
            if mark.kind is MarkKind.SEED:
                spec = shades.get(mark.name) or ShadeJob(mark.name, {}, SHADE_PAINT)
                shades[mark.name] = replace(spec, seeds={**spec.seeds, frame.number: mark.points[0]})
            else:
                shadow = shadows.get(mark.name) or ShadowJob(mark.name, {}, SHADOW_PAINT)
                start, end = mark.points
                shadows[mark.name] = replace(shadow, drags={**shadow.drags, frame.number: (start, end)})
    return list(shades.values()), list(shadows.values())


def _check_frames_of_clicks(job: Job, shades: list[ShadeJob], shadows: list[ShadowJob], count: int) -> None:
    clicked: list[tuple[str, ShadeJob | ShadowJob, list[int]]] = [("shades", s, list(s.seeds)) for s in shades]
    clicked += [("shadows", s, list(s.drags)) for s in shadows]
    for kind, spec, numbers in clicked:
        for number in numbers:
            if number > count:
                where = f"{kind}[{spec.name}]" if number not in spec.lines else f"{kind} '{spec.name}'"
                message = f"{where}: a click for frame {number}, but there are {count} frames"
                raise InputError(message, job.source, spec.lines.get(number))


#: What a job may write: SVG frames (plain or compressed), and report.json and the
#: previews, whose names are fixed.
FRAME_SUFFIXES = (".svg", ".svgz")


def _outputs(job: Job, sources: dict[int, Path]) -> dict[int, Path]:
    """Every frame's output (``sources`` maps frame numbers to the files they are read
    from), checked before anything is shaded or written: named ``*.svg`` (or ``*.svgz``),
    colliding with no other, writing over no input and onto nothing that is not a file
    (:func:`svgshade.io.files.check_output`)."""
    out = job.output
    if job.layers_file is not None:
        target = out / job.layers_file.name
        if same_file(target, job.layers_file):
            raise InputError("the output would overwrite the input frames; choose another output folder", job.source)
        targets = dict.fromkeys(sources, target)
    else:
        targets = _frame_targets(job, sources)
    for number, source in sources.items():
        name = targets[number].name
        if not name.lower().endswith(FRAME_SUFFIXES):
            raise InputError(
                f"frame {number} would be written as '{name}': a job writes only files named *.svg "
                "(or *.svgz), *.png, *.gif and report.json",
                job.source,
            )
        if out.is_dir():
            check_output(targets[number], [source])
    return targets


def _frame_targets(job: Job, sources: dict[int, Path]) -> dict[int, Path]:
    out = job.output
    targets = {number: out / source.name for number, source in sources.items()}
    if len(set(targets.values())) != len(targets):
        raise InputError("two frames have the same file name; the outputs would collide", job.source)
    for number, source in sources.items():
        if same_file(targets[number], source):
            raise InputError(f"the output would overwrite the frame {source}; choose another output folder", job.source)
    return targets


def run_job(
    job: Job,
    *,
    progress: Callable[[int, int], None] | None = None,
    warn: Warn | None = None,
    limits: Limits = DEFAULT_LIMITS,
    preview: bool = False,
) -> RunResult:
    """Shade every frame of ``job``; see the module docstring. ``limits`` bound each frame
    file's size and what it expands into (:mod:`svgshade.io.budget`). With ``preview``, a
    contact sheet and an animated GIF are written beside the report, in the same batch: a
    render that fails leaves every output as it was."""
    carried = carry_job(job, progress=progress, warn=warn, limits=limits, remember=True)
    report, previews = _write(job, carried, preview)
    return RunResult(carried.frames, report, carried.lost, carried.uncertain, carried.reused, previews)


@dataclass(frozen=True)
class CarriedJob:
    """A job's frames read and every shade and shadow carried through them (nothing written):
    the layer-frames ``document`` (``None`` for frame files), each frame's result, the paint
    of each name, and what was lost or is uncertain."""

    document: etree._ElementTree | None
    frames: list[FrameResult]
    paints: dict[str, Paint]
    lost: list[str]
    uncertain: list[str]
    reused: int = 0  # shades and shadows placed where an earlier run's correspondence put them
    tracking: str = ""  # see tracking_of()


def carry_job(
    job: Job,
    *,
    progress: Callable[[int, int], None] | None = None,
    warn: Warn | None = None,
    limits: Limits = DEFAULT_LIMITS,
    on_frame: Callable[[FrameResult], None] | None = None,
    remember: bool = False,
) -> CarriedJob:
    """Read ``job``'s frames and carry its shades and shadows through them under the job's
    own light (the paper's test, then area correspondence): :func:`run_job` without writing.
    The seeds it finds (each row's click) are what a relight needs (:mod:`svgshade.apps.variations`);
    ``on_frame`` hears of each frame as soon as it is carried; with it, each frame file is
    flattened as it is carried rather than all first, so frame 1 is heard of at once (a frame
    that cannot be drawn still stops the carry, later). With ``remember``, what
    correspondence found in an earlier run of the same frames and clicks is reused
    (:class:`Remembered`)."""
    document, frames = read_job_frames(job, limits, drawn=on_frame is None)
    carrying = Carrying(job, frames, warn=warn, remember=remember)
    results: list[FrameResult] = []
    for result in carrying:
        results.append(result)
        if on_frame is not None:
            on_frame(result)
        if progress is not None:
            progress(len(results), len(frames))
    return carrying.carried(document, results)


def read_job_frames(
    job: Job, limits: Limits = DEFAULT_LIMITS, *, drawn: bool = True
) -> tuple[etree._ElementTree | None, list[Frame]]:
    """A job's frames, read: the layer-frames document (``None`` for frame files) and each
    frame. Frame files are flattened as they are first used unless ``drawn``
    (:func:`svgshade.animation.frames.read_frame_files`)."""
    if job.layers_file is not None:
        return read_layer_frames(job.layers_file, job.invisible_layer, limits)
    # Refused before any file is read: a long list of frames must not be read first.
    if len(job.frames) > limits.frames:
        raise limits.refuse("frames", len(job.frames), "frames", job.source, problem="the job is too long")
    _outputs(job, dict(enumerate(job.frames, start=1)))
    return None, read_frame_files(job.frames, limits, drawn=drawn)


class Carrying:
    """A job's shades and shadows carried through already read frames, one frame at a time:
    iterate for each frame's :class:`FrameResult`, in order. The state of the carry (the
    last two frames, each track) lives here between frames, so a caller may stop after
    any frame and go on later (the studio's safe mode approves each frame before the next)."""

    def __init__(self, job: Job, frames: list[Frame], *, warn: Warn | None = None, remember: bool = False) -> None:
        self.job, self.frames = job, frames
        self.shade_specs, self.shadow_specs = _with_marks(job, frames)
        if not self.shade_specs and not self.shadow_specs:
            raise InputError(
                "the job has no shades or shadows: list them under shades: or draw circles in an 'svgshade' layer",
                job.source,
            )
        _check_frames_of_clicks(job, self.shade_specs, self.shadow_specs, len(frames))
        self._targets = _outputs(job, {f.number: f.source for f in frames})
        remembered = Remembered.of(job, frames, self.shade_specs, self.shadow_specs, warn) if remember else None
        self.run = _Run(job, warn, remembered=remembered)
        self._shade_tracks = {spec.name: _Track() for spec in self.shade_specs}
        self._shadow_tracks = {spec.name: _Track() for spec in self.shadow_specs}
        self._next = 0

    def __iter__(self) -> Iterator[FrameResult]:
        return self

    def __next__(self) -> FrameResult:
        if self._next >= len(self.frames):
            raise StopIteration
        frame = self.frames[self._next]
        # Flattened here, if not yet (:class:`Frame`), so that a frame that cannot be drawn
        # stops the carry with its own error, not one a shade's "lost" would swallow.
        frame.draw()
        self._next += 1
        run = self.run
        light = self.job.light.at(frame.number)
        claims: list[_Claim] = []
        shade_rows = [
            _shade_entry(run, spec, frame, light, self._shade_tracks[spec.name], claims) for spec in self.shade_specs
        ]
        shadow_rows = [
            _shadow_entry(run, spec, frame, light, self._shadow_tracks[spec.name], claims) for spec in self.shadow_specs
        ]
        pending = [row for row in shade_rows + shadow_rows if isinstance(row, _Pending)]
        matched = _match_pending(run, frame, light, pending, claims) if pending else {}
        shades = [e for e in (matched.get(id(r), r) for r in shade_rows) if isinstance(e, Entry)]
        shadows = [e for e in (matched.get(id(r), r) for r in shadow_rows) if isinstance(e, Entry)]
        run.step(frame)
        return FrameResult(frame, self._targets[frame.number], shades, shadows)

    def carried(self, document: etree._ElementTree | None, results: list[FrameResult]) -> CarriedJob:
        """What :func:`carry_job` returns, once every frame is carried."""
        paints = _paints(self.shade_specs, self.shadow_specs)
        tracking = tracking_of(self.job, self.shade_specs, self.shadow_specs)
        run = self.run
        return CarriedJob(document, results, paints, run.lost, run.uncertain, run.reused, tracking)


def _where(kind: str, name: str, frame: Frame) -> str:
    return f"{kind} '{name}', frame {frame.number} ({frame.source.name})"


def _layers(spec: ShadeJob | ShadowJob) -> list[str] | None:
    return list(spec.layers) if spec.layers else None


class _ShadeBuilder:
    """Builds one shade spec's shade in one frame under one light, from a seed.

    A whole-area shade is the same from any seed in its area, and the paper's
    candidates often fall in one area, so each area's shade is built once: a seed in
    an area already built returns that shade as it is (its seed is the first click
    that found the area). The paper's single walk (construction ``walk``) depends on its
    seed and is always built.
    """

    def __init__(self, job: Job, spec: ShadeJob, frame: Frame, light: Light, surfaces: SurfaceMemo) -> None:
        self.job, self.spec, self.frame, self.light, self.surfaces = job, spec, frame, light, surfaces
        self.built: dict[int, Shade] = {}  # id() of an area's polygon -> its shade

    def __call__(self, seed: Point, joined: tuple[Point, ...] = ()) -> Shade:
        """The shade from ``seed``; with ``joined``, of the union of its area and theirs."""
        job, spec = self.job, self.spec
        if self.built and not joined:
            inkmap = InkMap.of(self.frame.drawing, _key_of(job, _layers(spec)))
            known = self.built.get(id(inkmap.area_at(seed).polygon))
            if known is not None:
                return known
        shade = build_shade(
            self.frame.drawing, self.light, seed, name=spec.name, concave=spec.concave, layers=_layers(spec),
            invisible_layer=job.invisible_layer, close_gaps=job.close_gaps, construction=spec.construction,
            joined=joined, surfaces=self.surfaces,
        )  # fmt: skip
        if spec.construction != "walk" and not joined:
            self.built[id(shade.area.polygon)] = shade
        return shade


def _shadow_builder(job: Job, spec: ShadowJob, frame: Frame, light: Light) -> Callable[[Point, Point], Shadow]:
    def build(start: Point, end: Point) -> Shadow:
        return build_shadow(
            frame.drawing, light, start, end, name=spec.name, layers=_layers(spec),
            invisible_layer=job.invisible_layer, close_gaps=job.close_gaps,
        )  # fmt: skip

    return build


def _shade_entry(
    run: _Run, spec: ShadeJob, frame: Frame, light: Light, track: _Track, claims: list[_Claim]
) -> Entry | _Pending | None:
    """A shade in one frame: seeded where the job clicks, else carried from the frame before
    by the paper's test, else left pending for area correspondence."""
    job = run.job
    build = _ShadeBuilder(job, spec, frame, light, run.surfaces)
    if frame.number in spec.seeds:
        try:
            seed, *joined = _placed(spec.seeds[frame.number], frame, spec, job)
            shade = build(seed, tuple(joined))
        except InputError as exc:
            where = _where("shade", spec.name, frame)
            raise InputError(f"{where}: {exc.message}", job.source, spec.lines.get(frame.number)) from None
        track.advance(shade)
        return _shade_row(run, spec, frame, shade, None)
    if track.previous is None or run.previous_frame is None:
        return Entry(Row(spec.name, Status.LOST)) if track.started else None
    previous, before = track.previous, track.before
    assert isinstance(previous, Shade)
    assert before is None or isinstance(before, Shade)
    if previous.joined:
        # Beyond the paper: its candidates would each find one member of a union of areas.
        # Area correspondence carries every member instead (_matched_shade).
        return _Pending(spec, track)
    result = propagate(previous, before, run.previous_frame.drawing, frame.drawing, build, job.invisible_layer)
    if result.shade is None or result.confidence is None:
        return _Pending(spec, track)
    claims.append(_Claim(spec.layers, previous.seed, result.shade.seed))
    track.advance(result.shade)
    return _shade_row(run, spec, frame, result.shade, _Carried(Method.PAPER, result.confidence, result.similarity))


def _carried_status(run: _Run, where: str, carried: _Carried) -> Status:
    """PROPAGATED, or UNCERTAIN (said on stderr) below the job's ``review_below``."""
    if carried.confidence >= run.job.review_below:
        return Status.PROPAGATED
    run.flag(
        f"{where}: uncertain ({carried.method} with confidence {carried.confidence:.2f}, "
        f"below review_below {run.job.review_below:g}); check it"
    )
    return Status.UNCERTAIN


def _shade_row(run: _Run, spec: ShadeJob, frame: Frame, shade: Shade, carried: _Carried | None) -> Entry:
    """A built shade's row (``carried`` is ``None`` for a seeded one); one with nothing to
    shade is said on stderr and marked empty, unless it is uncertain."""
    where = _where("shade", spec.name, frame)
    status = Status.SEEDED if carried is None else _carried_status(run, where, carried)
    if shade.geometry.is_empty and status is not Status.UNCERTAIN:
        status = Status.EMPTY
        if run.warn is not None:
            run.warn(f"{where}: empty ({empty_reason(shade)})")
    row = Row(
        spec.name, status, shade.clicks, None if carried is None else carried.similarity, len(shade.points),
        round(shade.fraction, 6), shade.lines, None if carried is None else carried.method,
        None if carried is None else round(carried.confidence, 4),
    )  # fmt: skip
    return Entry(row, shade)


def _placed(at: ClickAt, frame: Frame, spec: ShadeJob, job: Job) -> tuple[Point, ...]:
    """A seed's points in ``frame`` (:func:`svgshade.geometry.catalog.placed`): one, or one in each
    area of a union."""
    if isinstance(at, tuple):
        return (at,)
    entries = list_areas(frame.drawing, _key_of(job, _layers(spec)))
    return placed(at, entries, frame.drawing)


def _shadow_entry(
    run: _Run, spec: ShadowJob, frame: Frame, light: Light, track: _Track, claims: list[_Claim]
) -> Entry | _Pending | None:
    """Shadows propagate as their casting shade does; the drag moves with it, unchanged
    in length and direction (so the depth difference it sets is kept)."""
    job = run.job
    build = _shadow_builder(job, spec, frame, light)
    if frame.number in spec.drags:
        start, end = spec.drags[frame.number]
        try:
            shadow = build(start, end)
        except InputError as exc:
            where = _where("shadow", spec.name, frame)
            raise InputError(f"{where}: {exc.message}", job.source, spec.lines.get(frame.number)) from None
        track.advance(shadow)
        return Entry(Row(spec.name, Status.SEEDED, (start, end), None, len(shadow.border)), shadow)
    if track.previous is None or run.previous_frame is None:
        return Entry(Row(spec.name, Status.LOST)) if track.started else None
    previous, before = track.previous, track.before
    assert isinstance(previous, Shadow)
    assert before is None or isinstance(before, Shadow)
    carried = _carry_shadow(run, previous, before, frame, light, spec, build)
    if carried is None:
        return _Pending(spec, track)
    shadow, how = carried
    claims.append(_Claim(spec.layers, previous.start, shadow.start))
    claims.append(_Claim(spec.layers, previous.end, shadow.end))
    track.advance(shadow)
    return _shadow_row(run, spec, frame, shadow, how)


def _shadow_row(run: _Run, spec: ShadowJob, frame: Frame, shadow: Shadow, carried: _Carried) -> Entry:
    status = _carried_status(run, _where("shadow", spec.name, frame), carried)
    row = Row(
        spec.name, status, (shadow.start, shadow.end), carried.similarity, len(shadow.border),
        method=carried.method, confidence=round(carried.confidence, 4),
    )  # fmt: skip
    return Entry(row, shadow)


def _carry_shadow(
    run: _Run,
    previous: Shadow,
    before: Shadow | None,
    frame: Frame,
    light: Light,
    spec: ShadowJob,
    build: Callable[[Point, Point], Shadow],
) -> tuple[Shadow, _Carried] | None:
    """The shadow carried into ``frame`` with its casting shade by the paper's test, or
    ``None``: the drag's end must land on the paint it ended on before."""
    job = run.job
    assert run.previous_frame is not None
    drag = (previous.end[0] - previous.start[0], previous.end[1] - previous.start[1])
    receiving = paint_at(run.previous_frame.drawing, previous.end, job.invisible_layer)
    # The casting shade is a plain shade of the casting area, bounded by the shadow's layers.
    build_casting = _ShadeBuilder(
        job, ShadeJob(previous.name, {}, SHADE_PAINT, layers=spec.layers), frame, light, run.surfaces
    )
    earlier = before.casting if before is not None else None
    moved = propagate(
        previous.casting, earlier, run.previous_frame.drawing, frame.drawing, build_casting, job.invisible_layer
    )
    if moved.shade is None or moved.confidence is None:
        return None
    start = moved.shade.seed
    end = (start[0] + drag[0], start[1] + drag[1])
    if paint_at(frame.drawing, end, job.invisible_layer) != receiving:
        return None
    try:
        return build(start, end), _Carried(Method.PAPER, moved.confidence, moved.similarity)
    except InputError:
        return None


# ------------------------------------------------------------------ area correspondence


def _match_pending(
    run: _Run, frame: Frame, light: Light, pending: list[_Pending], claims: list[_Claim]
) -> dict[int, Entry]:
    """Area correspondence for what the paper's test could not carry: every pending shade
    and shadow matched jointly (per choice of bounding layers), keyed by ``id()`` of its
    :class:`_Pending`."""
    job = run.job
    entries: dict[int, Entry] = {}
    if run.remembered is not None:
        for item in pending:
            entry = _remembered(run, item, frame, light)
            if entry is not None:
                entries[id(item)] = entry
        pending = [item for item in pending if id(item) not in entries]
    groups: dict[InkKey, list[_Pending]] = {}
    for item in pending:
        groups.setdefault(_key_of(job, item.spec.layers), []).append(item)
    for key, items in groups.items():
        entries |= _match_group(run, frame, light, items, [c for c in claims if _key_of(job, c.layers) == key])
    return entries


def _remembered(run: _Run, item: _Pending, frame: Frame, light: Light) -> Entry | None:
    """The entry an earlier run's correspondence gives ``item`` in ``frame``, built under this
    light, or ``None`` (nothing remembered, or it cannot be built here)."""
    assert run.remembered is not None
    kind = "shade" if isinstance(item.spec, ShadeJob) else "shadow"
    known = run.remembered.clicks.get((frame.number, kind, item.spec.name))
    if known is None:
        return None
    click, confidence = known
    try:
        if isinstance(item.spec, ShadeJob):
            shade = _ShadeBuilder(run.job, item.spec, frame, light, run.surfaces)(click[0], click[1:])
            item.track.advance(shade)
            entry = _shade_row(run, item.spec, frame, shade, _Carried(Method.MATCHED, confidence))
        else:
            shadow = _shadow_builder(run.job, item.spec, frame, light)(click[0], click[1])
            item.track.advance(shadow)
            entry = _shadow_row(run, item.spec, frame, shadow, _Carried(Method.MATCHED, confidence))
    except InputError:
        return None
    run.reused += 1
    return entry


def _key_of(job: Job, layers: Sequence[str] | None) -> InkKey:
    return InkKey.of(layers, job.invisible_layer, job.close_gaps)


@dataclass
class _Sources:
    """The areas of the frame before that pending shades and shadows were in, each once,
    with its own motion from the frame before that (when both are known)."""

    before: FrameAreas
    older: FrameAreas | None
    found: dict[int, Source] = field(default_factory=dict)

    def at(self, point: Point, earlier: Point | None) -> FrameArea | None:
        area = self.before.at(point)
        if area is not None and id(area) not in self.found:
            was = self.older.at(earlier) if self.older is not None and earlier is not None else None
            motion = None if was is None else (area.centroid[0] - was.centroid[0], area.centroid[1] - was.centroid[1])
            self.found[id(area)] = Source(area, motion)
        return area


def _clicks(track: _Track) -> list[tuple[Point, Point | None]]:
    """A track's clicks in the frame before, each with the same click in the frame before
    that: a shade's seed (and those of a union's further areas); a shadow's start and end."""
    now, then = track.previous, track.before
    if isinstance(now, Shade):
        same = isinstance(then, Shade) and len(then.clicks) == len(now.clicks)
        return [
            (click, then.clicks[i] if same and isinstance(then, Shade) else None) for i, click in enumerate(now.clicks)
        ]
    assert isinstance(now, Shadow)
    old = then if isinstance(then, Shadow) else None
    return [(now.start, old.start if old else None), (now.end, old.end if old else None)]


def _match_group(
    run: _Run, frame: Frame, light: Light, items: list[_Pending], claims: list[_Claim]
) -> dict[int, Entry]:
    """:func:`_match_pending` for items of one choice of bounding layers. An area the
    paper's test carried another area's shade into (``claims``) is taken."""
    job, previous = run.job, run.previous_frame
    assert previous is not None
    layers = _layers(items[0].spec)

    def areas_of(drawing: Drawing) -> FrameAreas:
        return FrameAreas.of(drawing, _key_of(job, layers))

    before, after = areas_of(previous.drawing), areas_of(frame.drawing)
    sources = _Sources(before, areas_of(run.frame_before.drawing) if run.frame_before is not None else None)
    wanted = [(item, [sources.at(now, then) for now, then in _clicks(item.track)]) for item in items]
    taken: dict[FrameArea, FrameArea] = {}
    for claim in claims:
        target, source = after.at(claim.target), before.at(claim.source)
        if target is not None and source is not None:
            taken.setdefault(target, source)
    found = match(list(sources.found.values()), after, frame_shift(before, after), taken)
    by_source = {id(s.area): m for s, m in zip(sources.found.values(), found, strict=True)}
    entries: dict[int, Entry] = {}
    for item, areas in wanted:
        pairs = [(a, by_source[id(a)]) if a is not None else None for a in areas]
        if isinstance(item.spec, ShadeJob):
            entries[id(item)] = _matched_shade(run, item, frame, light, pairs)
        else:
            entries[id(item)] = _matched_shadow(run, item, frame, light, pairs[0], pairs[1])
    return entries


def _matched_shade(
    run: _Run, item: _Pending, frame: Frame, light: Light, pairs: list[tuple[FrameArea, Match] | None]
) -> Entry:
    """The shade built in the areas matched to its clicks' areas (one, or each area of a
    union: as sure as its least sure match), or lost."""
    spec = item.spec
    assert isinstance(spec, ShadeJob)
    where = _where("shade", spec.name, frame)
    found = [pair[1] for pair in pairs if pair is not None and pair[1].area is not None]
    if found and len(found) == len(pairs):
        points = [m.area.point for m in found if m.area is not None]
        try:
            shade = _ShadeBuilder(run.job, spec, frame, light, run.surfaces)(points[0], tuple(points[1:]))
        except SeedError:
            pass  # on a line; or a union's areas no longer touch
        else:
            item.track.advance(shade)
            confidence = min(m.confidence for m in found)
            return _shade_row(run, spec, frame, shade, _Carried(Method.MATCHED, confidence))
    item.track.lose()
    why = (
        "an area of its union matches no area, or the matched areas do not touch"
        if len(pairs) > 1
        else "no candidate passed the width test and no area matches"
    )
    run.lose(f"{where}: lost ({why}); seed it again to restart")
    return Entry(Row(spec.name, Status.LOST))


def _matched_shadow(
    run: _Run,
    item: _Pending,
    frame: Frame,
    light: Light,
    cast: tuple[FrameArea, Match] | None,
    receive: tuple[FrameArea, Match] | None,
) -> Entry:
    spec = item.spec
    assert isinstance(spec, ShadowJob)
    previous = item.track.previous
    assert isinstance(previous, Shadow)
    where = _where("shadow", spec.name, frame)
    if cast is not None and receive is not None and cast[1].area is not None and receive[1].area is not None:
        drag = _moved_drag(previous.start, previous.end, (cast[0], cast[1].area), (receive[0], receive[1].area))
        if drag is not None:
            try:
                shadow = _shadow_builder(run.job, spec, frame, light)(*drag)
            except InputError:
                pass
            else:
                item.track.advance(shadow)
                confidence = min(cast[1].confidence, receive[1].confidence)
                return _shadow_row(run, spec, frame, shadow, _Carried(Method.MATCHED, confidence))
    item.track.lose()
    run.lose(f"{where}: lost (no candidate passed the width test and no area matches); drag it again to restart")
    return Entry(Row(spec.name, Status.LOST))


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


def _paints(shades: list[ShadeJob], shadows: list[ShadowJob]) -> dict[str, Paint]:
    return {s.name: s.paint for s in shades} | {s.name: s.paint for s in shadows}


def _items(result: FrameResult) -> list[Shade | Shadow]:
    return [e.item for e in result.shades + result.shadows if e.item is not None]


def _write(job: Job, carried: CarriedJob, preview: bool) -> tuple[Path, tuple[Path, ...]]:
    """Every output, ``report.json`` and (with ``preview``) the previews, all or nothing
    (:class:`svgshade.io.files.OutputBatch`): the report's path and the previews'."""
    make_folder(job.output)
    results, paints = carried.frames, carried.paints
    # _outputs() already refused outputs over inputs; each write re-checks its own frame.
    sources = [r.frame.source for r in results]
    written: dict[Path, bytes] = {}
    with OutputBatch() as batch:
        if carried.document is not None:
            frames = [(r.frame.number, r.frame.drawing, _items(r)) for r in results]
            original = results[0].frame.data or job.layers_file
            data = layer_frames_file(carried.document, frames, paints, job.invisible_layer, original, results[0].output)
            batch.add(results[0].output, data, sources[:1])
            written[results[0].output] = data
        else:
            for result in results:
                original = result.frame.data or result.frame.source
                drawing, items = result.frame.drawing, _items(result)
                data = frame_file(drawing, items, paints, job.invisible_layer, original, result.output)
                batch.add(result.output, data, [result.frame.source])
                written[result.output] = data
        report = batch.add(job.output / REPORT_NAME, _report(job, results, carried.tracking).to_json(), sources[:1])
        previews = preview_files(*_preview_documents(job, results, written), report.parent).items() if preview else ()
        return report, tuple(batch.add(path, data, sources) for path, data in previews)


def _report(job: Job, results: list[FrameResult], tracking: str) -> Report:
    base = job.source.parent

    def rel(p: Path) -> str:
        return Path(os.path.relpath(p, base)).as_posix()

    return Report(
        job=rel(job.source),
        tracking=tracking,
        frames=tuple(
            FrameReport(
                frame=r.frame.number,
                source=rel(r.frame.source) + (f"#{r.frame.label}" if r.frame.label is not None else ""),
                output=rel(r.output),
                shades=tuple(e.row for e in r.shades),
                shadows=tuple(e.row for e in r.shadows),
                digest=r.frame.digest,
            )
            for r in results
        ),
    )


def _preview_documents(
    job: Job, results: list[FrameResult], written: dict[Path, bytes]
) -> tuple[list[etree._ElementTree], list[str], list[Review]]:
    """Each shaded frame as its own document (a layer frame isolated and shown) parsed from
    the bytes ``written`` for its output, its label, and what it asks of a reviewer (a lost
    or an uncertain shade or shadow): what a contact sheet and animation show."""
    documents, labels, reviews = [], [], []
    parsed: dict[Path, etree._ElementTree] = {}
    for r in results:
        if r.output not in parsed:
            parsed[r.output] = parse_svg_bytes(written[r.output], r.output)
        tree = parsed[r.output]
        if job.layers_file is not None:
            tree = isolate_frame(tree, r.frame.number, job.invisible_layer)
        documents.append(tree)
        labels.append(f"{r.frame.number}: " + (r.frame.label if r.frame.label is not None else r.frame.source.name))
        reviews.append(review_of([e.row for e in r.shades + r.shadows]))
    return documents, labels, reviews
