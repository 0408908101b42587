"""Run a job: shade every frame of an animation from a few clicks (section 5).

Everything is read and computed before anything is written, so a bad frame or
a bad click stops the run with nothing written. Then every output is written
atomically: each frame's SVG under the output folder (or one SVG for layer
frames, a Shading sub-layer inside each frame layer) and ``report.json``
(:mod:`svgshade.animation.outputs`).

The carry, frame by frame (:class:`Carrying`): each shade and shadow of the job is one
tracked item (:mod:`svgshade.animation.tracked`), seeded where the job clicks, else carried
by the paper's test, else matched by area correspondence with the others still pending
(:mod:`svgshade.animation.match`), or as an earlier run matched it
(:mod:`svgshade.animation.remember`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lxml import etree

from ..drawing import MarkKind
from ..errors import InputError
from ..io.budget import DEFAULT_LIMITS, Limits
from ..io.files import atomic_write
from ..paint import Paint
from .frames import Frame, read_frame_files, read_layer_frames
from .job import Job, ShadeJob, ShadowJob
from .match import match_pending
from .outputs import CarriedJob, FrameResult, frame_outputs, write_outputs
from .remember import Remembered, tracking_of
from .shaded import frame_file
from .tracked import Claim, Entry, Pending, RunState, Tracked, TrackedShade, TrackedShadow, Warn

__all__ = ["CarriedJob", "Carrying", "Entry", "FrameResult", "RunResult", "Warn", "carry_job", "read_job_frames",
           "run_job", "shade_drawing"]  # fmt: skip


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
    report, previews = write_outputs(job, carried, preview)
    return RunResult(carried.frames, report, carried.lost, carried.uncertain, carried.reused, previews)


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
    (:class:`~svgshade.animation.remember.Remembered`)."""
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


def shade_drawing(job: Job, output: Path, *, warn: Warn | None = None, limits: Limits = DEFAULT_LIMITS) -> FrameResult:
    """``svgshade shade``: a job of one drawing (``job.frames``' one file) shaded and written to
    ``output`` (atomically, never over the drawing), by the carry every job takes. Its clicks
    are the job's, or, when it lists none, those drawn in the drawing's svgshade layer."""
    (frame,) = read_frame_files(job.frames, limits)
    listed = bool(job.shades or job.shadows)
    if not listed and not frame.marks:
        raise InputError(
            "no clicks: give --seed X,Y (or --concave-seed, --shadow), or draw circles in a layer labelled 'svgshade'",
            frame.source,
        )
    carrying = Carrying(job, [frame], warn=warn, marks=not listed, targets={frame.number: output})
    carried = carrying.carried(None, [next(carrying)])
    (result,) = carried.frames
    items = [e.item for e in result.shades + result.shadows if e.item is not None]
    data = frame_file(frame.analysis, items, carried.paints, job.invisible_layer, frame.data, output, job.look.at(1))
    atomic_write(output, data, [frame.source])
    return result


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
    frame_outputs(job, dict(enumerate(job.frames, start=1)))
    return None, read_frame_files(job.frames, limits, drawn=drawn)


class Carrying:
    """A job's shades and shadows carried through already read frames, one frame at a time:
    iterate for each frame's :class:`FrameResult`, in order. The state of the carry (the
    last two frames, each item's track) lives here between frames, so a caller may stop after
    any frame and go on later (the studio's safe mode approves each frame before the next)."""

    def __init__(
        self,
        job: Job,
        frames: list[Frame],
        *,
        warn: Warn | None = None,
        remember: bool = False,
        marks: bool = True,
        targets: dict[int, Path] | None = None,
    ) -> None:
        """``marks``: the clicks drawn in the frames' svgshade layers join the job's.
        ``targets``: where each frame is written, when not the job's output folder (checked
        by :func:`~svgshade.animation.outputs.frame_outputs`)."""
        self.job, self.frames = job, frames
        self.shade_specs, self.shadow_specs = (
            _with_marks(job, frames) if marks else (list(job.shades), list(job.shadows))
        )
        if not self.shade_specs and not self.shadow_specs:
            raise InputError(
                "the job has no shades or shadows: list them under shades: or draw circles in an 'svgshade' layer",
                job.source,
            )
        _check_frames_of_clicks(job, self.shade_specs, self.shadow_specs, len(frames))
        self._targets = targets if targets is not None else frame_outputs(job, {f.number: f.source for f in frames})
        remembered = Remembered.of(job, frames, self.shade_specs, self.shadow_specs, warn) if remember else None
        self.run = RunState(job, warn, remembered=remembered)
        # Shades first, then shadows, each in the job's order: claims and matching go by it.
        self._items: list[Tracked[Any, Any]] = [TrackedShade(spec) for spec in self.shade_specs]
        self._items += [TrackedShadow(spec) for spec in self.shadow_specs]
        self._next = 0
        self._left_out: set[str] = set()  # the warnings of shapes left out, said so far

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
        claims: list[Claim] = []
        try:
            outcomes = [(item, item.outcome(run, frame, light, claims)) for item in self._items]
            pending = [item for item, outcome in outcomes if isinstance(outcome, Pending)]
            matched = match_pending(run, frame, light, pending, claims) if pending else {}
        finally:  # said even when a click is refused: a shape left out may be why
            self._say_left_out(frame)
        entries = {item: matched.get(item, outcome) for item, outcome in outcomes}
        shades = [e for item, e in entries.items() if item.kind == "shade" and isinstance(e, Entry)]
        shadows = [e for item, e in entries.items() if item.kind == "shadow" and isinstance(e, Entry)]
        run.step(frame)
        return FrameResult(frame, self._targets[frame.number], shades, shadows)

    def _say_left_out(self, frame: Frame) -> None:
        """Warn of each shape the frame's ink maps left out (GEOS failed on it), once a run: a
        layer frame's file holds every frame's shapes."""
        for line in frame.analysis.left_out():
            if line not in self._left_out:
                self._left_out.add(line)
                self.run.say(line)

    def carried(self, document: etree._ElementTree | None, results: list[FrameResult]) -> CarriedJob:
        """What :func:`carry_job` returns, once every frame is carried."""
        paints = _paints(self.shade_specs, self.shadow_specs)
        tracking = tracking_of(self.job, self.shade_specs, self.shadow_specs)
        run = self.run
        return CarriedJob(document, results, paints, run.lost, run.uncertain, run.reused, tracking)


def _with_marks(job: Job, frames: list[Frame]) -> tuple[list[ShadeJob], list[ShadowJob]]:
    """The job's shades and shadows plus the clicks drawn in the frames' svgshade layers."""
    shades = {s.name: s for s in job.shades}
    shadows = {s.name: s for s in job.shadows}
    for frame in frames:
        for mark in frame.marks:
            if mark.kind is MarkKind.SEED:
                spec = shades.get(mark.name) or ShadeJob.of(mark.name, {})
                shades[mark.name] = spec.with_click(frame.number, mark.points[0])
            else:
                shadow = shadows.get(mark.name) or ShadowJob.of(mark.name, {})
                start, end = mark.points
                shadows[mark.name] = shadow.with_click(frame.number, (start, end))
    return list(shades.values()), list(shadows.values())


def _check_frames_of_clicks(job: Job, shades: list[ShadeJob], shadows: list[ShadowJob], count: int) -> None:
    clicked: list[tuple[str, ShadeJob | ShadowJob, list[int]]] = [("shades", s, list(s.clicks)) for s in shades]
    clicked += [("shadows", s, list(s.clicks)) for s in shadows]
    for kind, spec, numbers in clicked:
        for number in numbers:
            if number > count:
                key = (spec.name, number)
                where = f"{kind}[{spec.name}]" if key not in job.lines else f"{kind} '{spec.name}'"
                message = f"{where}: a click for frame {number}, but there are {count} frames"
                raise InputError(message, job.source, job.lines.get(key))


def _paints(shades: list[ShadeJob], shadows: list[ShadowJob]) -> dict[str, Paint]:
    return {s.name: s.paint for s in shades} | {s.name: s.paint for s in shadows}
