"""Run a job: shade every frame of an animation from a few clicks (section 5).

Everything is read and computed before anything is written, so a bad frame or
a bad click stops the run with nothing written. Then every output is written
atomically: each frame's SVG under the output folder (or one SVG for layer
frames, a Shading sub-layer inside each frame layer) and ``report.json``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

from lxml import etree

from .engine import Shade, build_shade
from .errors import InputError
from .frames import Frame, read_frame_files, read_layer_frames
from .geometry import paint_at
from .job import Job, ShadeJob, ShadowJob
from .propagate import propagate
from .safexml import DEFAULT_MAX_BYTES
from .shadow import Shadow, build_shadow
from .writer import (
    SHADOW_PAINT,
    Paint,
    add_shading_layer,
    atomic_write,
    decimals_for,
    output_tree,
    serialize,
    simplify_for,
)


@dataclass
class Entry:
    """One shade's or shadow's outcome in one frame (a row of report.json)."""

    name: str
    status: str  # "seeded" | "propagated" | "lost"
    seed: tuple | None = None
    similarity: float | None = None
    points: int = 0
    item: Shade | Shadow | None = field(default=None, repr=False)

    def as_json(self, key: str) -> dict:
        value = None if self.seed is None else [list(p) for p in self.seed] if key == "drag" else list(self.seed)
        return {"name": self.name, "status": self.status, key: value, "similarity": self.similarity, "points": self.points}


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


def _with_marks(job: Job, frames: list[Frame]) -> tuple[list[ShadeJob], list[ShadowJob]]:
    """The job's shades and shadows plus the clicks drawn in the frames' svgshade layers."""
    shades = {s.name: s for s in job.shades}
    shadows = {s.name: s for s in job.shadows}
    for frame in frames:
        for mark in frame.drawing.marks:
            if mark.kind == "seed":
                spec = shades.get(mark.name) or ShadeJob(mark.name, {}, Paint())
                shades[mark.name] = replace(spec, seeds={**spec.seeds, frame.number: mark.points[0]})
            else:
                spec = shadows.get(mark.name) or ShadowJob(mark.name, {}, SHADOW_PAINT)
                shadows[mark.name] = replace(spec, drags={**spec.drags, frame.number: mark.points})
    return list(shades.values()), list(shadows.values())


def _check_frames_of_clicks(job: Job, shades: list[ShadeJob], shadows: list[ShadowJob], count: int) -> None:
    for kind, specs, clicks in (("shades", shades, "seeds"), ("shadows", shadows, "drags")):
        for spec in specs:
            for number in getattr(spec, clicks):
                if number > count:
                    where = f"{kind}[{spec.name}]" if number not in spec.lines else f"{kind} '{spec.name}'"
                    raise InputError(
                        f"{where}: a click for frame {number}, but there are {count} frames", job.source, spec.lines.get(number)
                    )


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
            raise InputError(f"the output would overwrite the frame {frame.source}; choose another output folder", job.source)
    return targets


def run_job(
    job: Job,
    *,
    progress: Callable[[int, int], None] | None = None,
    warn: Callable[[str], None] | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> RunResult:
    """Shade every frame of ``job``; see the module docstring. ``max_bytes`` limits each frame file."""
    if job.layers_file is not None:
        document, frames = read_layer_frames(job.layers_file, job.invisible_layer, max_bytes)
    else:
        document, frames = None, read_frame_files(job.frames, max_bytes)
    shade_specs, shadow_specs = _with_marks(job, frames)
    if not shade_specs and not shadow_specs:
        raise InputError("the job has no shades or shadows: list them under shades: or draw circles in an 'svgshade' layer", job.source)
    _check_frames_of_clicks(job, shade_specs, shadow_specs, len(frames))
    targets = _outputs(job, frames)
    lost: list[str] = []
    state: dict[str, tuple] = {}  # name -> (shade in frame n-1, shade in frame n) for shades; shadow state likewise
    results: list[FrameResult] = []
    previous_frame: Frame | None = None
    for index, frame in enumerate(frames):
        light = job.light.at(frame.number)
        shade_rows = [
            _shade_entry(job, spec, frame, previous_frame, light, state, lost, warn)
            for spec in shade_specs
        ]
        shadow_rows = [
            _shadow_entry(job, spec, frame, previous_frame, light, state, lost, warn)
            for spec in shadow_specs
        ]
        results.append(
            FrameResult(frame, targets[frame.number], [r for r in shade_rows if r], [r for r in shadow_rows if r])
        )
        previous_frame = frame
        if progress is not None:
            progress(index + 1, len(frames))
    report = _write(job, document, results, shade_specs, shadow_specs)
    return RunResult(results, report, lost)


def _where(job: Job, kind: str, name: str, frame: Frame) -> str:
    return f"{kind} '{name}', frame {frame.number} ({frame.source.name})"


def _shade_entry(job, spec: ShadeJob, frame: Frame, previous_frame, light, state, lost, warn) -> Entry | None:
    key = ("shade", spec.name)
    before, prev = state.get(key, (None, None))

    def build(seed):
        return build_shade(
            frame.drawing, light, seed, name=spec.name, concave=spec.concave,
            layers=list(spec.layers) if spec.layers else None, invisible_layer=job.invisible_layer,
        )

    if frame.number in spec.seeds:
        seed = spec.seeds[frame.number]
        try:
            shade = build(seed)
        except InputError as exc:
            where = _where(job, "shade", spec.name, frame)
            raise InputError(f"{where}: {exc.message}", job.source, spec.lines.get(frame.number)) from None
        state[key] = (prev, shade)
        return Entry(spec.name, "seeded", seed, None, len(shade.points), shade)
    if prev is None:
        if key in state:  # lost earlier and not seeded again
            return Entry(spec.name, "lost")
        return None  # not started yet
    result = propagate(prev, before, previous_frame.drawing, frame.drawing, build, job.invisible_layer)
    if result.shade is None:
        state[key] = (None, None)
        _lose(lost, warn, f"{_where(job, 'shade', spec.name, frame)}: lost (no seed candidate passed); seed it again to restart")
        return Entry(spec.name, "lost")
    state[key] = (prev, result.shade)
    return Entry(spec.name, "propagated", result.shade.seed, result.similarity, len(result.shade.points), result.shade)


def _shadow_entry(job, spec: ShadowJob, frame: Frame, previous_frame, light, state, lost, warn) -> Entry | None:
    """Shadows propagate as their casting shade does; the drag moves with it, unchanged
    in length and direction (so the depth difference it sets is kept)."""
    key = ("shadow", spec.name)
    before, prev = state.get(key, (None, None))
    layers = list(spec.layers) if spec.layers else None

    def build(start, end):
        return build_shadow(frame.drawing, light, start, end, name=spec.name, layers=layers, invisible_layer=job.invisible_layer)

    if frame.number in spec.drags:
        start, end = spec.drags[frame.number]
        try:
            shadow = build(start, end)
        except InputError as exc:
            where = _where(job, "shadow", spec.name, frame)
            raise InputError(f"{where}: {exc.message}", job.source, spec.lines.get(frame.number)) from None
        state[key] = (prev, shadow)
        return Entry(spec.name, "seeded", (start, end), None, len(shadow.border), shadow)
    if prev is None:
        return Entry(spec.name, "lost") if key in state else None
    drag = (prev.end[0] - prev.start[0], prev.end[1] - prev.start[1])
    receiving = paint_at(previous_frame.drawing, prev.end, job.invisible_layer)
    shadow, similarity = None, None

    def build_casting(seed):
        return build_shade(frame.drawing, light, seed, name=spec.name, layers=layers, invisible_layer=job.invisible_layer)

    moved = propagate(prev.casting, before.casting if before else None, previous_frame.drawing, frame.drawing, build_casting, job.invisible_layer)
    if moved.shade is not None:
        start = moved.shade.seed
        end = (start[0] + drag[0], start[1] + drag[1])
        if paint_at(frame.drawing, end, job.invisible_layer) == receiving:
            try:
                shadow, similarity = build(start, end), moved.similarity
            except InputError:
                shadow = None
    if shadow is None:
        state[key] = (None, None)
        _lose(lost, warn, f"{_where(job, 'shadow', spec.name, frame)}: lost (no drag candidate passed); drag it again to restart")
        return Entry(spec.name, "lost")
    state[key] = (prev, shadow)
    return Entry(spec.name, "propagated", (shadow.start, shadow.end), similarity, len(shadow.border), shadow)


def _lose(lost: list[str], warn, message: str) -> None:
    lost.append(message)
    if warn is not None:
        warn(message)


def _paints(shades: list[ShadeJob], shadows: list[ShadowJob]) -> dict[str, Paint]:
    return {s.name: s.paint for s in shades} | {s.name: s.paint for s in shadows}


def _write(job: Job, document, results: list[FrameResult], shades, shadows) -> Path:
    paints = _paints(shades, shadows)
    job.output.mkdir(parents=True, exist_ok=True)
    # _outputs() already refused outputs over inputs; each write re-checks its own frame.
    sources = [results[0].frame.source]
    if document is not None:
        tree = output_tree(document, job.invisible_layer)
        for result in results:
            parent = tree.xpath(result.frame.layer)[0]
            items = [e.item for e in result.shades + result.shadows if e.item is not None]
            drawing = result.frame.drawing
            add_shading_layer(
                parent, items, paints, decimals_for(drawing), f"svgshade-shading-{result.frame.number}", simplify_for(drawing)
            )
        atomic_write(results[0].output, serialize(tree), sources)
    else:
        for result in results:
            items = [e.item for e in result.shades + result.shadows if e.item is not None]
            tree = output_tree(result.frame.drawing.document, job.invisible_layer)
            drawing = result.frame.drawing
            add_shading_layer(tree.getroot(), items, paints, decimals_for(drawing), "svgshade-shading", simplify_for(drawing))
            atomic_write(result.output, serialize(tree), [result.frame.source])
    base = job.source.parent

    def rel(p: Path) -> str:
        return Path(os.path.relpath(p, base)).as_posix()

    report = {
        "job": rel(job.source),
        "frames": [
            {
                "frame": r.frame.number,
                "source": rel(r.frame.source) + (f"#{r.frame.label}" if r.frame.label is not None else ""),
                "output": rel(r.output),
                "shades": [e.as_json("seed") for e in r.shades],
                "shadows": [e.as_json("drag") for e in r.shadows],
            }
            for r in results
        ],
    }
    path = job.output / "report.json"
    atomic_write(path, (json.dumps(report, indent=2) + "\n").encode(), sources)
    return path


def preview_documents(job: Job, result: RunResult) -> tuple[list[etree._ElementTree], list[str], list[bool]]:
    """Each shaded frame as its own document (a layer frame isolated and shown), its label,
    and whether it lost a shade or shadow: what a contact sheet and animation show."""
    from .frames import isolate_frame
    from .safexml import parse_svg_bytes, read_limited

    documents, labels, lost = [], [], []
    cache: dict[Path, etree._ElementTree] = {}
    for r in result.frames:
        if r.output not in cache:
            cache[r.output] = parse_svg_bytes(read_limited(r.output), r.output)
        tree = cache[r.output]
        if job.layers_file is not None:
            tree = isolate_frame(tree, r.frame.number, job.invisible_layer)
        documents.append(tree)
        labels.append(f"{r.frame.number}: " + (r.frame.label if r.frame.label is not None else r.frame.source.name))
        lost.append(any(e.status == "lost" for e in r.shades + r.shadows))
    return documents, labels, lost
