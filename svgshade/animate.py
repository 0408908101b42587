"""Run a job: shade every frame of an animation from a few clicks (section 5).

Everything is read and computed before anything is written, so a bad frame or
a bad click stops the run with nothing written. Then every output is written
atomically: each frame's SVG under the output folder (or one SVG for layer
frames, a Shading sub-layer inside each frame layer) and ``report.json``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

from lxml import etree

from .catalog import area_point, list_areas
from .drawing import MarkKind
from .engine import Shade, build_shade, empty_reason
from .errors import InputError
from .fills import paint_at
from .frames import Frame, frame_layers, isolate_frame, read_frame_files, read_layer_frames
from .job import Job, ShadeJob, ShadowJob
from .layers import SHADING_LAYER_ID
from .light import Light
from .limits import DEFAULT_MAX_BYTES
from .paint import SHADE_PAINT, SHADOW_PAINT, Paint
from .propagate import propagate
from .report import REPORT_NAME, FrameReport, Point, Report, Row, Status
from .safexml import parse_svg_bytes, read_limited
from .shadow import Shadow, build_shadow
from .writer import (
    add_shading_layer,
    atomic_write,
    decimals_for,
    output_tree,
    packed_for,
    serialize,
    simplify_for,
)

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

    @property
    def outputs(self) -> list[Path]:
        return sorted({f.output for f in self.frames})


@dataclass
class _Track:
    """One shade's (or shadow's) propagation state: what it was in the last two frames.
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
    """What every frame's shading needs: the job, the frame before, the losses so far."""

    job: Job
    warn: Warn | None
    lost: list[str] = field(default_factory=list)
    previous_frame: Frame | None = None

    def lose(self, message: str) -> None:
        self.lost.append(message)
        if self.warn is not None:
            self.warn(message)


def _with_marks(job: Job, frames: list[Frame]) -> tuple[list[ShadeJob], list[ShadowJob]]:
    """The job's shades and shadows plus the clicks drawn in the frames' svgshade layers."""
    shades = {s.name: s for s in job.shades}
    shadows = {s.name: s for s in job.shadows}
    for frame in frames:
        for mark in frame.drawing.marks:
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


def _outputs(job: Job, frames: list[Frame]) -> dict[int, Path]:
    out = job.output
    if job.layers_file is not None:
        target = out / job.layers_file.name
        if target.resolve() == job.layers_file.resolve():
            raise InputError("the output would overwrite the input frames; choose another output folder", job.source)
        return {f.number: target for f in frames}
    targets = {f.number: out / f.source.name for f in frames}
    names = [t.name for t in targets.values()]
    if len(set(names)) != len(names):
        raise InputError("two frames have the same file name; the outputs would collide", job.source)
    for frame in frames:
        if targets[frame.number].resolve() == frame.source.resolve():
            raise InputError(
                f"the output would overwrite the frame {frame.source}; choose another output folder", job.source
            )
    return targets


def run_job(
    job: Job,
    *,
    progress: Callable[[int, int], None] | None = None,
    warn: Warn | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> RunResult:
    """Shade every frame of ``job``; see the module docstring. ``max_bytes`` limits each frame file."""
    document: etree._ElementTree | None = None
    if job.layers_file is not None:
        document, frames = read_layer_frames(job.layers_file, job.invisible_layer, max_bytes)
    else:
        frames = read_frame_files(job.frames, max_bytes)
    shade_specs, shadow_specs = _with_marks(job, frames)
    if not shade_specs and not shadow_specs:
        raise InputError(
            "the job has no shades or shadows: list them under shades: or draw circles in an 'svgshade' layer",
            job.source,
        )
    _check_frames_of_clicks(job, shade_specs, shadow_specs, len(frames))
    targets = _outputs(job, frames)
    run = _Run(job, warn)
    shade_tracks = {spec.name: _Track() for spec in shade_specs}
    shadow_tracks = {spec.name: _Track() for spec in shadow_specs}
    results: list[FrameResult] = []
    for index, frame in enumerate(frames):
        light = job.light.at(frame.number)
        shade_rows = [_shade_entry(run, spec, frame, light, shade_tracks[spec.name]) for spec in shade_specs]
        shadow_rows = [_shadow_entry(run, spec, frame, light, shadow_tracks[spec.name]) for spec in shadow_specs]
        shades = [r for r in shade_rows if r is not None]
        shadows = [r for r in shadow_rows if r is not None]
        results.append(FrameResult(frame, targets[frame.number], shades, shadows))
        run.previous_frame = frame
        if progress is not None:
            progress(index + 1, len(frames))
    report = _write(job, document, results, _paints(shade_specs, shadow_specs))
    return RunResult(results, report, run.lost)


def _where(kind: str, name: str, frame: Frame) -> str:
    return f"{kind} '{name}', frame {frame.number} ({frame.source.name})"


def _shade_entry(run: _Run, spec: ShadeJob, frame: Frame, light: Light, track: _Track) -> Entry | None:
    """A shade in one frame: seeded where the job clicks, else carried from the frame before."""
    job = run.job

    def build(seed: Point) -> Shade:
        return build_shade(
            frame.drawing, light, seed, name=spec.name, concave=spec.concave,
            layers=list(spec.layers) if spec.layers else None, invisible_layer=job.invisible_layer,
            close_gaps=job.close_gaps, walk=spec.walk,
        )  # fmt: skip

    if frame.number in spec.seeds:
        try:
            seed = _placed(spec.seeds[frame.number], frame, spec, job)
            shade = build(seed)
        except InputError as exc:
            where = _where("shade", spec.name, frame)
            raise InputError(f"{where}: {exc.message}", job.source, spec.lines.get(frame.number)) from None
        track.advance(shade)
        return _shade_row(run, spec, frame, Status.SEEDED, seed, None, shade)
    if track.previous is None or run.previous_frame is None:
        return Entry(Row(spec.name, Status.LOST)) if track.started else None
    assert isinstance(track.previous, Shade)
    assert track.before is None or isinstance(track.before, Shade)
    result = propagate(
        track.previous, track.before, run.previous_frame.drawing, frame.drawing, build, job.invisible_layer
    )
    if result.shade is None:
        track.lose()
        where = _where("shade", spec.name, frame)
        run.lose(f"{where}: lost (no seed candidate passed); seed it again to restart")
        return Entry(Row(spec.name, Status.LOST))
    track.advance(result.shade)
    return _shade_row(run, spec, frame, Status.PROPAGATED, result.shade.seed, result.similarity, result.shade)


def _shade_row(
    run: _Run, spec: ShadeJob, frame: Frame, status: Status, seed: Point, similarity: float | None, shade: Shade
) -> Entry:
    """A built shade's row; one with nothing to shade is said on stderr and marked empty."""
    if shade.geometry.is_empty:
        status = Status.EMPTY
        if run.warn is not None:
            run.warn(f"{_where('shade', spec.name, frame)}: empty ({empty_reason(shade)})")
    row = Row(spec.name, status, (seed,), similarity, len(shade.points), round(shade.fraction, 6), shade.lines)
    return Entry(row, shade)


def _placed(at: tuple[float, float] | int, frame: Frame, spec: ShadeJob, job: Job) -> Point:
    """A seed's point: as given, or the point of the frame's area of that number."""
    if isinstance(at, tuple):
        return at
    entries = list_areas(frame.drawing, list(spec.layers) if spec.layers else None, job.invisible_layer, job.close_gaps)
    return area_point(entries, at)


def _shadow_entry(run: _Run, spec: ShadowJob, frame: Frame, light: Light, track: _Track) -> Entry | None:
    """Shadows propagate as their casting shade does; the drag moves with it, unchanged
    in length and direction (so the depth difference it sets is kept)."""
    job = run.job
    layers = list(spec.layers) if spec.layers else None

    def build(start: Point, end: Point) -> Shadow:
        return build_shadow(
            frame.drawing, light, start, end, name=spec.name, layers=layers, invisible_layer=job.invisible_layer,
            close_gaps=job.close_gaps,
        )  # fmt: skip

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
    carried = _carry_shadow(run, previous, before, frame, light, layers, build)
    if carried is None:
        track.lose()
        where = _where("shadow", spec.name, frame)
        run.lose(f"{where}: lost (no drag candidate passed); drag it again to restart")
        return Entry(Row(spec.name, Status.LOST))
    shadow, similarity = carried
    track.advance(shadow)
    row = Row(spec.name, Status.PROPAGATED, (shadow.start, shadow.end), similarity, len(shadow.border))
    return Entry(row, shadow)


def _carry_shadow(
    run: _Run,
    previous: Shadow,
    before: Shadow | None,
    frame: Frame,
    light: Light,
    layers: list[str] | None,
    build: Callable[[Point, Point], Shadow],
) -> tuple[Shadow, float | None] | None:
    """The shadow carried into ``frame`` with its casting shade, or ``None``: the drag's
    end must land on the paint it ended on before."""
    job = run.job
    assert run.previous_frame is not None
    drag = (previous.end[0] - previous.start[0], previous.end[1] - previous.start[1])
    receiving = paint_at(run.previous_frame.drawing, previous.end, job.invisible_layer)

    def build_casting(seed: Point) -> Shade:
        return build_shade(
            frame.drawing, light, seed, name=previous.name, layers=layers, invisible_layer=job.invisible_layer,
            close_gaps=job.close_gaps,
        )  # fmt: skip

    earlier = before.casting if before is not None else None
    moved = propagate(
        previous.casting, earlier, run.previous_frame.drawing, frame.drawing, build_casting, job.invisible_layer
    )
    if moved.shade is None:
        return None
    start = moved.shade.seed
    end = (start[0] + drag[0], start[1] + drag[1])
    if paint_at(frame.drawing, end, job.invisible_layer) != receiving:
        return None
    try:
        return build(start, end), moved.similarity
    except InputError:
        return None


def _paints(shades: list[ShadeJob], shadows: list[ShadowJob]) -> dict[str, Paint]:
    return {s.name: s.paint for s in shades} | {s.name: s.paint for s in shadows}


def _items(result: FrameResult) -> list[Shade | Shadow]:
    return [e.item for e in result.shades + result.shadows if e.item is not None]


def _write(job: Job, document: etree._ElementTree | None, results: list[FrameResult], paints: dict[str, Paint]) -> Path:
    job.output.mkdir(parents=True, exist_ok=True)
    # _outputs() already refused outputs over inputs; each write re-checks its own frame.
    sources = [results[0].frame.source]
    if document is not None:
        tree = output_tree(document, job.invisible_layer)
        layers = frame_layers(tree.getroot(), job.invisible_layer)
        for result in results:
            parent = layers[result.frame.number - 1]
            drawing = result.frame.drawing
            layer_id = f"{SHADING_LAYER_ID}-{result.frame.number}"
            add_shading_layer(parent, _items(result), paints, decimals_for(drawing), layer_id, simplify_for(drawing))
        atomic_write(results[0].output, packed_for(results[0].output, serialize(tree)), sources)
    else:
        for result in results:
            drawing = result.frame.drawing
            tree = output_tree(drawing.document, job.invisible_layer)
            add_shading_layer(
                tree.getroot(), _items(result), paints, decimals_for(drawing), SHADING_LAYER_ID, simplify_for(drawing)
            )
            atomic_write(result.output, packed_for(result.output, serialize(tree)), [result.frame.source])
    base = job.source.parent

    def rel(p: Path) -> str:
        return Path(os.path.relpath(p, base)).as_posix()

    report = Report(
        job=rel(job.source),
        frames=tuple(
            FrameReport(
                frame=r.frame.number,
                source=rel(r.frame.source) + (f"#{r.frame.label}" if r.frame.label is not None else ""),
                output=rel(r.output),
                shades=tuple(e.row for e in r.shades),
                shadows=tuple(e.row for e in r.shadows),
            )
            for r in results
        ),
    )
    path = job.output / REPORT_NAME
    atomic_write(path, report.to_json(), sources)
    return path


def preview_documents(job: Job, result: RunResult) -> tuple[list[etree._ElementTree], list[str], list[bool]]:
    """Each shaded frame as its own document (a layer frame isolated and shown), its label,
    and whether it lost a shade or shadow: what a contact sheet and animation show."""
    documents, labels, lost = [], [], []
    read: dict[Path, etree._ElementTree] = {}
    for r in result.frames:
        if r.output not in read:
            read[r.output] = parse_svg_bytes(read_limited(r.output), r.output)
        tree = read[r.output]
        if job.layers_file is not None:
            tree = isolate_frame(tree, r.frame.number, job.invisible_layer)
        documents.append(tree)
        labels.append(f"{r.frame.number}: " + (r.frame.label if r.frame.label is not None else r.frame.source.name))
        lost.append(any(e.status is Status.LOST for e in r.shades + r.shadows))
    return documents, labels, lost
