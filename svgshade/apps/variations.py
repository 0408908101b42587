"""Scripted light-variation renders: one job's frames shaded under many lights, on every core.

Tracking apart from shading. A job's shades and shadows are carried through its frames
once, under the job's own light (:func:`svgshade.animation.animate.carry_job`: the paper's width test
decides, then area correspondence). What that leaves is light-free: in every frame, the
seed of each shade (a point inside its area) and the drag of each shadow. A frame under
any other light then needs only its own drawing and those seeds, since a whole-area shade
is the same from any click in its area. So a sweep

* reuses: the reading of every frame, the propagation and the tracking, done once (and
  what correspondence found in an earlier ``svgshade run`` of the same frames and clicks);
* recomputes, per light and frame: the shades and shadows from the tracked seeds, and the
  output file.

The work is split into :class:`Task` values, one per (group of lights, chunk of frames),
each holding the frames' own bytes and the frames as tracking left them, flattened and with
their areas found (:class:`svgshade.geometry.analysis.PortableAnalysis`): a worker needs neither the job
file nor a shared folder, only svgshade, and flattens no frame again. A task shades each of
its frames under every light of its group, so a frame is parsed once per task, not once per
light (measured by ``benchmarks/bench_sweep.py`` on 2 cores, when workers still flattened the
frames: with Dask, about 1.2x for one light a task and 1.4x for eight). Tasks run here, with
no executor, take the tracked frames themselves. Tasks run on any ``concurrent.futures``
executor (a process pool by default, a Dask cluster's ``Client.get_executor()``); results
come back as bytes and are written by the caller, atomically, so an interrupted sweep leaves
every output complete or absent. The same tasks give the same bytes whichever executor runs them.
"""

from __future__ import annotations

import contextlib
import functools
import json
import os
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, Future, as_completed
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

from lxml import etree
from PIL import Image

from ..animation.animate import CarriedJob, FrameResult, Warn, carry_job
from ..animation.frames import digest_of, frame_layers, frames_of_document, isolate_frame
from ..animation.job import Job, ShadeJob, ShadowJob
from ..animation.preview import contact_sheet, render_image
from ..animation.report import Review, Status
from ..animation.shaded import Look, frame_file, layer_frames_file
from ..colour import Palette
from ..constructions import DEFAULT_CONSTRUCTION, Construction
from ..drawing import Point
from ..errors import InputError
from ..geometry.analysis import Analysis, PortableAnalysis
from ..geometry.areas import Bounds
from ..io.budget import DEFAULT_LIMITS, Limits
from ..io.files import Inputs, OutputBatch, check_output, make_folder, os_problem, resolved
from ..io.reader import drawing_from_tree
from ..io.safexml import parse_svg_bytes, read_limited
from ..light import Light, PointLight, Sun, light_spec
from ..paint import Paint
from ..shading.engine import Shade, build_shade
from ..shading.shadow import Shadow, build_shadow
from ..shading.tones import NO_TONES, ToneSet

SWEEP_NAME = "sweep.json"
#: Frames in one task: few, so that the first tasks start while tracking goes on and the
#: last one leaves no core idle for long (see :func:`frame_chunks` for the first ones).
CHUNK_FRAMES = 3
#: Lights in one task: each frame read is shaded under all of them. Enough that a task is
#: worth sending (a Dask task costs a few milliseconds), few enough for many tasks.
LIGHTS_PER_TASK = 8


@dataclass(frozen=True)
class Variation:
    """One light of a sweep, and the folder name its frames go to (``az045-el25``); with a
    ``palette`` (a sweep over palettes, ``az045-el25-night``), its frames are painted in that
    palette's tone colours, whatever the job's palette (or its keyframes) says."""

    name: str
    light: Light
    palette: NamedPalette | None = None

    def look(self, look: Look) -> Look:
        """The job's ``look`` in this variation: its palette this variation's, when it has one."""
        return look if self.palette is None else look.with_palette(self.palette.palette)


@dataclass(frozen=True)
class NamedPalette:
    """A palette a sweep varies, and the name its variations' folders take (its file's stem)."""

    name: str
    palette: Palette


def with_palettes(variations: Sequence[Variation], palettes: Sequence[NamedPalette]) -> list[Variation]:
    """Every light of ``variations`` under every one of ``palettes``, light first, each
    folder named after both (``az045-el25-night``); ``variations`` as they are without any."""
    if not palettes:
        return list(variations)
    return [Variation(f"{v.name}-{p.name}", v.light, p) for v in variations for p in palettes]


def variation_name(light: Light) -> str:
    """The folder name of a light: ``az045-el25`` for a sun, ``x10-y20-z300`` for a point light."""
    if isinstance(light, Sun):
        return f"az{_number(light.azimuth, 3)}-el{_number(light.elevation, 2)}"
    assert isinstance(light, PointLight)
    return f"x{_number(light.x, 0)}-y{_number(light.y, 0)}-z{_number(light.z, 0)}"


def _number(value: float, width: int) -> str:
    text = f"{value:.10g}".replace("-", "m")
    whole, _, part = text.partition(".")
    return whole.zfill(width) + (f"p{part}" if part else "")


def sun_variations(azimuths: Iterable[float], elevations: Iterable[float]) -> list[Variation]:
    """Every (azimuth, elevation) pair, azimuth first."""
    lights = [Sun(a, e) for a in azimuths for e in elevations]
    return [Variation(variation_name(light), light) for light in lights]


@dataclass(frozen=True)
class PlannedShade:
    """A shade to build from one click (and one in each further area of a union): its name,
    the clicks and how its job says to build it."""

    name: str
    seed: Point
    concave: bool
    layers: tuple[str, ...] | None
    construction: Construction
    joined: tuple[Point, ...] = ()
    creases: bool = False
    parts: bool = False

    @classmethod
    def of(cls, name: str, clicks: tuple[Point, ...], spec: ShadeJob | None) -> PlannedShade:
        """``name`` clicked at ``clicks`` (the seed first), built as ``spec`` says (``None``,
        a click drawn in the frame's svgshade layer: as a plain click)."""
        seed, joined = clicks[0], clicks[1:]
        if spec is None:
            return cls(name, seed, False, None, DEFAULT_CONSTRUCTION, joined)
        return cls(name, seed, spec.concave, spec.layers, spec.construction, joined, spec.creases, spec.parts)


@dataclass(frozen=True)
class PlannedShadow:
    """A shadow to build from one drag: its name, the drag and the layers bounding it."""

    name: str
    start: Point
    end: Point
    layers: tuple[str, ...] | None

    @classmethod
    def of(cls, name: str, drag: tuple[Point, Point], spec: ShadowJob | None) -> PlannedShadow:
        return cls(name, drag[0], drag[1], spec.layers if spec is not None else None)


@dataclass(frozen=True)
class FramePlan:
    """One frame's work but for its key light: its number, the tracked seeds and drags, and
    the job's further key lights in that frame (a variation replaces the first key light
    only, as a fill light stays where it is while the key is swept)."""

    number: int
    shades: tuple[PlannedShade, ...]
    shadows: tuple[PlannedShadow, ...]
    other_keys: tuple[Light, ...] = ()

    @property
    def items(self) -> tuple[PlannedShade | PlannedShadow, ...]:
        """The shades, then the shadows."""
        return (*self.shades, *self.shadows)


@dataclass(frozen=True)
class Task:
    """One (lights, frames) piece of a sweep, with everything a worker needs.

    ``data`` holds the frames' files (``name`` -> bytes); for layer frames, the one
    document, and ``output`` the file name of every plan. ``outputs`` maps each plan's
    frame number to its file name inside each variation's folder. ``analyses`` maps frame
    files' numbers to their analyses as tracking left them (flattened, their areas found),
    so that a worker need not do either again (none for layer frames: their one document
    is read whole).
    """

    variations: tuple[Variation, ...]
    plans: tuple[FramePlan, ...]
    data: tuple[tuple[str, bytes], ...]
    outputs: tuple[tuple[int, str], ...]
    layer_frames: bool
    invisible_layer: str
    close_gaps: float
    paints: tuple[tuple[str, Paint], ...]
    analyses: tuple[tuple[int, PortableAnalysis], ...] = ()
    look: Look = field(default_factory=Look)


class FrameCache:
    """The frames a process has read for earlier tasks, kept for the tasks of other lights.

    A frame's analysis (its drawing, and every area found on it) does not depend on the
    light: a worker
    that shades the same frames under another light reads them once. Keyed by the file's
    name and a digest of its bytes; the least recently used are dropped past ``size``
    (``None``: none are).
    """

    def __init__(self, size: int | None = 64) -> None:
        self.size = size
        self._frames: OrderedDict[tuple[str, str, str], tuple[etree._ElementTree, list[Analysis]]] = OrderedDict()

    def __len__(self) -> int:
        """How many files it holds."""
        return len(self._frames)

    def read(
        self, name: str, data: bytes, layer_frames: bool, invisible_layer: str, portable: PortableAnalysis | None = None
    ) -> tuple[etree._ElementTree, list[Analysis]]:
        """The parsed document and its analysed drawings (one, or one per frame layer); a frame
        file's analysis is ``portable`` with the document, when given, not flattened here."""
        digest = digest_of(data)
        key = self._key(name, digest, layer_frames, invisible_layer)
        found = self._frames.get(key)
        if found is not None:
            self._frames.move_to_end(key)
            return found
        tree = parse_svg_bytes(data, name)
        if layer_frames:
            analyses = [f.analysis for f in frames_of_document(tree, Path(name), invisible_layer)]
        elif portable is not None:
            analyses = [portable.analysis(tree)]
        else:
            analyses = [Analysis(drawing_from_tree(tree, Path(name)))]
        self.keep(name, digest, layer_frames, invisible_layer, tree, analyses)
        return tree, analyses

    def keep(
        self,
        name: str,
        digest: str,
        layer_frames: bool,
        invisible_layer: str,
        tree: etree._ElementTree,
        analyses: list[Analysis],
    ) -> None:
        """Hold a file already read, as :meth:`read` would have read it: ``tree`` parsed
        from the bytes of this ``digest`` (:func:`svgshade.animation.frames.digest_of`), and its
        analysed drawings (one, or one per frame layer)."""
        self._frames[self._key(name, digest, layer_frames, invisible_layer)] = (tree, analyses)
        while self.size is not None and len(self._frames) > self.size:
            self._frames.popitem(last=False)

    @staticmethod
    def _key(name: str, digest: str, layer_frames: bool, invisible_layer: str) -> tuple[str, str, str]:
        return (name, digest, invisible_layer if layer_frames else "")

    def clear(self) -> None:
        """Forget every frame."""
        self._frames.clear()


@functools.cache
def worker_frames() -> FrameCache:
    """The frames of the worker process this runs in: a pool's or a Dask worker's own, made
    on its first task and kept for its life, so that its later tasks of the same frames
    read them once. Only :func:`run_worker_task` uses it; a serial sweep reads through its
    own :class:`FrameCache`, which the tracking filled."""
    return FrameCache()


@dataclass(frozen=True)
class Output:
    """One file a task made: the variation (folder) it belongs to, its name and bytes."""

    variation: str
    name: str
    data: bytes


def run_worker_task(task: Task) -> list[Output]:
    """What an executor runs: :func:`run_task` through the worker's own frames.

    A top-level function of an importable module, so that any executor can send it.
    """
    return run_task(task, worker_frames())


def run_task(task: Task, cache: FrameCache) -> list[Output]:
    """Shade a task's frames under each of its lights, reading them through ``cache``."""
    if task.layer_frames:
        return [_layer_frames_output(task, v, cache) for v in task.variations]
    results = []
    files = dict(task.data)
    names = dict(task.outputs)
    analyses = dict(task.analyses)
    paints = dict(task.paints)
    for plan in task.plans:
        name = names[plan.number]
        data = files[name]
        _, (frame,) = cache.read(name, data, False, task.invisible_layer, analyses.get(plan.number))
        for v in task.variations:
            items = _built(task, v.light, plan, frame)
            file = frame_file(frame, items, paints, task.invisible_layer, data, name, v.look(task.look).at(plan.number))
            results.append(Output(v.name, name, file))
    return results


def _layer_frames_output(task: Task, variation: Variation, frames: FrameCache) -> Output:
    """The one document of layer frames, every frame shaded under ``variation``'s light."""
    ((source, data),) = task.data
    tree, analyses = frames.read(source, data, True, task.invisible_layer)
    shaded = []
    for plan in task.plans:
        frame = analyses[plan.number - 1]
        shaded.append((plan.number, frame, _built(task, variation.light, plan, frame)))
    name = task.outputs[0][1]
    look = variation.look(task.look)  # each frame layer takes it as it is at that frame
    file = layer_frames_file(tree, shaded, dict(task.paints), task.invisible_layer, data, name, look)
    return Output(variation.name, name, file)


def _built(task: Task, light: Light, plan: FramePlan, frame: Analysis) -> list[Shade | Shadow]:
    items: list[Shade | Shadow] = []
    for item in plan.items:
        with contextlib.suppress(InputError):  # this light casts no shadow there (it faces the casting area)
            items.append(
                build_planned(
                    frame, light, item, task.invisible_layer, task.close_gaps, task.look.tones, plan.other_keys
                )
            )
    return items


def build_planned(
    frame: Analysis,
    light: Light,
    item: PlannedShade | PlannedShadow,
    invisible_layer: str,
    close_gaps: float,
    tones: ToneSet = NO_TONES,
    other_keys: tuple[Light, ...] = (),
) -> Shade | Shadow:
    """A tracked shade or shadow built under ``light`` from its click in the analysed
    ``frame`` (a shade with ``tones``, and out of ``other_keys`` too). Raises
    :class:`InputError` as the command line would (a shadow this light does not cast)."""
    bounds = Bounds.of(item.layers, invisible_layer, close_gaps)
    if isinstance(item, PlannedShade):
        return build_shade(
            frame, light, item.seed, name=item.name, concave=item.concave, bounds=bounds,
            construction=item.construction, joined=item.joined, tones=tones, other_keys=other_keys,
            creases=item.creases, parts=item.parts,
        )  # fmt: skip
    return build_shadow(frame, light, item.start, item.end, name=item.name, bounds=bounds)


# --------------------------------------------------------------------------- the sweep


@dataclass
class SweepResult:
    """What a sweep made: each variation's folder and outputs, and how many outputs it
    skipped (``--resume``) because they were already there."""

    folder: Path
    variations: list[Variation]
    outputs: dict[str, list[Path]] = field(default_factory=dict)
    skipped: int = 0
    carried: CarriedJob | None = field(default=None, repr=False)

    @property
    def index(self) -> Path:
        return self.folder / SWEEP_NAME


def plan_of(job: Job, result: FrameResult) -> FramePlan:
    """One frame's tracked seeds and drags (lost ones left out)."""
    specs = {s.name: s for s in job.shades}
    shadow_specs = {s.name: s for s in job.shadows}
    shades = []
    for entry in result.shades:
        if entry.row.click is None or entry.status is Status.LOST:
            continue
        shades.append(PlannedShade.of(entry.name, entry.row.click, specs.get(entry.name)))
    shadows = []
    for entry in result.shadows:
        if entry.row.click is None or entry.status is Status.LOST:
            continue
        start, end = entry.row.click
        shadows.append(PlannedShadow.of(entry.name, (start, end), shadow_specs.get(entry.name)))
    number = result.frame.number
    return FramePlan(number, tuple(shades), tuple(shadows), job.other_keys_at(number))


def sweep(
    job: Job,
    lights: Sequence[Variation | Light],
    executor: Executor | None = None,
    *,
    output: str | Path | None = None,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    warn: Warn | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> SweepResult:
    """Shade ``job``'s frames under every light (a :class:`Variation`, or a light, named
    after itself), into ``output`` (default: the job's output folder), one folder per
    light, and write ``sweep.json`` there.

    ``executor`` runs the tasks (``None``: here, one after another). With ``resume``,
    a light's frames whose outputs all exist are skipped. See the module docstring.
    """
    variations = [v if isinstance(v, Variation) else Variation(variation_name(v), v) for v in lights]
    if not variations:
        raise InputError("a sweep needs at least one light", job.source)
    names = [v.name for v in variations]
    if len(set(names)) != len(names):
        raise InputError("two lights of the sweep have the same name", job.source)
    folder = Path(job.output if output is None else output)  # made once the frames are tracked
    inputs = _check_outputs(job, variations, folder)
    result = SweepResult(folder, list(variations), {v.name: [] for v in variations})
    queue = _Queue(job, variations, executor, folder, resume, result)
    # Frame files: each chunk's tasks start as soon as its frames are tracked, so tracking
    # (which is sequential) runs while the workers shade, and each frame is flattened only
    # when tracking reaches it, so the first tasks start without waiting for the rest to be
    # read. Layer frames are one file: their tasks wait for the whole document.
    pipelined = job.layers_file is None
    try:
        # remember: what correspondence found in an earlier `svgshade run` of the same frames
        # and clicks (its report.json) is taken, not matched again; the paper's test still
        # runs under the job's own light (:class:`svgshade.animation.animate.Remembered`).
        carried = carry_job(
            job, warn=warn, limits=limits, on_frame=queue.frame if pipelined else None,
            remember=True,
        )  # fmt: skip
    except BaseException:
        queue.cancel()  # a frame that cannot be drawn, or an interruption: nothing is written
        raise
    result.carried = carried
    if pipelined:
        queue.flush()
    else:
        queue.layer_frames(carried)
    make_folder(folder)
    for outputs in queue.results():
        with OutputBatch() as batch:
            for made in outputs:
                batch.add(make_folder(folder / made.variation) / made.name, made.data, inputs)
        queue.done += 1
        if progress is not None:
            progress(queue.done, queue.count)
    _write_index(result, job, inputs)
    return result


def _check_outputs(job: Job, variations: Sequence[Variation], folder: Path) -> Inputs:
    """Every output of the sweep checked before anything is tracked or shaded, as ``svgshade
    run`` checks its own: each light's folder lies inside ``folder`` once symlinks are
    followed (a light's folder that is a link elsewhere is refused), and no output, nor
    ``sweep.json``, is an input (a frame, the layer file, the job) or anything but a file.
    Returns the inputs, for the writes to check again."""
    inputs = Inputs.of([job.source, *job.frames, *([job.layers_file] if job.layers_file is not None else [])])
    names = [job.layers_file.name] if job.layers_file is not None else [f.name for f in job.frames]
    root = resolved(folder)
    if folder.is_dir():
        check_output(folder / SWEEP_NAME, inputs)
    for v in variations:
        light_folder = folder / v.name
        try:  # a name from Python may be anything: too long, say
            _check_light_folder(v.name, light_folder, root, names, inputs)
        except OSError as exc:
            raise InputError(f"light '{v.name[:40]}': {os_problem(exc)}", folder) from None
    return inputs


def _check_light_folder(name: str, light_folder: Path, root: Path, names: list[str], inputs: Inputs) -> None:
    where = resolved(light_folder)
    if not where.is_relative_to(root) or where == root:
        raise InputError(
            f"light '{name}': its folder would lie outside the sweep's folder (a link elsewhere?); "
            "svgshade writes only inside it",
            light_folder,
        )
    if light_folder.is_dir():
        for frame_name in names:
            check_output(light_folder / frame_name, inputs)
    elif light_folder.exists():
        raise InputError(f"light '{name}': its folder is a file, not a folder", light_folder)


@dataclass
class _Queue:
    """A sweep's tasks, made as frames are tracked and started on the executor at once."""

    job: Job
    variations: Sequence[Variation]
    executor: Executor | None
    folder: Path
    resume: bool
    result: SweepResult
    chunk: list[FrameResult] = field(default_factory=list)
    serial: list[Task] = field(default_factory=list)
    futures: list[Future[list[Output]]] = field(default_factory=list)
    count: int = 0
    done: int = 0
    #: The tracked frames, for tasks run here (no executor): tracking has flattened each
    #: and found its areas already. An executor's workers are other processes: their tasks
    #: carry the frames instead (``Task.analyses``), and they parse only the documents.
    tracked: FrameCache = field(default_factory=lambda: FrameCache(size=None))

    def frame(self, result: FrameResult) -> None:
        self.chunk.append(result)
        if self.executor is None:
            frame = result.frame
            self.tracked.keep(frame.source.name, frame.digest, False, self.job.invisible_layer, frame.document,
                              [frame.analysis])  # fmt: skip
        if result.frame.number == len(self.job.frames):
            self.flush(last=True)
        elif result.frame.number in self.chunk_ends:
            self.flush()

    @cached_property
    def chunk_ends(self) -> frozenset[int]:
        return frozenset(chunk[-1] for chunk in frame_chunks(len(self.job.frames)))

    def flush(self, last: bool = False) -> None:
        """Make the tasks of the frames tracked since the last flush. The ``last`` chunk's
        tasks take one light each: they end the sweep, and small ones leave no core idle
        while another finishes a big one."""
        if not self.chunk:
            return
        plans = tuple(plan_of(self.job, r) for r in self.chunk)
        data = tuple((r.frame.source.name, r.frame.data) for r in self.chunk)
        outputs = tuple((r.frame.number, r.frame.source.name) for r in self.chunk)
        analyses = (
            () if self.executor is None else tuple((r.frame.number, r.frame.analysis.portable()) for r in self.chunk)
        )
        paints = self.paints
        self.chunk = []
        job = self.job
        for group in _groups(self.variations, 1 if last else LIGHTS_PER_TASK):
            task = Task(group, plans, data, outputs, False, job.invisible_layer, job.close_gaps, paints, analyses)
            self.add(replace(task, look=job.look))

    def layer_frames(self, carried: CarriedJob) -> None:
        assert self.job.layers_file is not None
        plans = tuple(plan_of(self.job, r) for r in carried.frames)
        data = ((str(self.job.layers_file), carried.frames[0].frame.data),)
        outputs = tuple((p.number, self.job.layers_file.name) for p in plans)
        paints = self.paints
        if self.executor is None and carried.document is not None:
            analyses = [r.frame.analysis for r in carried.frames]
            digest = carried.frames[0].frame.digest
            self.tracked.keep(data[0][0], digest, True, self.job.invisible_layer, carried.document, analyses)
        for v in self.variations:  # one light a task: the whole document is one output a light
            task = Task((v,), plans, data, outputs, True, self.job.invisible_layer, self.job.close_gaps, paints)
            self.add(replace(task, look=self.job.look))

    @cached_property
    def paints(self) -> tuple[tuple[str, Paint], ...]:
        """The paint of each name, as every task carries it."""
        paints = {s.name: s.paint for s in self.job.shades} | {s.name: s.paint for s in self.job.shadows}
        return tuple(sorted(paints.items()))

    def add(self, task: Task) -> None:
        """Start ``task``, without the lights whose outputs of these frames all exist
        (``--resume``); a task left with no light is done already."""
        self.count += 1
        names = list(dict.fromkeys(dict(task.outputs).values()))  # layer frames: one file for every frame
        missing = []
        for v in task.variations:
            paths = [self.folder / v.name / name for name in names]
            self.result.outputs[v.name].extend(paths)
            if self.resume and all(p.is_file() for p in paths):
                self.result.skipped += len(paths)
            else:
                missing.append(v)
        if not missing:
            self.done += 1
            return
        task = replace(task, variations=tuple(missing))
        if self.executor is None:
            self.serial.append(task)
        else:
            self.futures.append(self.executor.submit(run_worker_task, task))

    def results(self) -> Iterable[list[Output]]:
        """Each started task's outputs, as they are done."""
        for task in self.serial:
            yield run_task(task, self.tracked)
        try:
            for future in as_completed(self.futures):
                yield future.result()
        finally:
            self.cancel()

    def cancel(self) -> None:
        """Start no more tasks (an interruption, or an error): their outputs are not written."""
        for future in self.futures:
            future.cancel()


def frame_chunks(count: int) -> list[range]:
    """How a sweep groups frames ``1..count`` into tasks: frame 1 alone, then 2 and 3, then
    :data:`CHUNK_FRAMES` at a time. Tracking is sequential and the workers have nothing to
    do until it hands them frames; small first chunks start one worker after frame 1 and the
    other after frame 3, instead of both waiting for the first full chunk."""
    chunks: list[range] = []
    start = 1
    while start <= count:
        size = min(len(chunks) + 1, CHUNK_FRAMES)
        chunks.append(range(start, min(start + size, count + 1)))
        start += size
    return chunks


def _groups(variations: Sequence[Variation], size: int) -> list[tuple[Variation, ...]]:
    """``variations`` in order, ``size`` at a time."""
    return [tuple(variations[i : i + size]) for i in range(0, len(variations), size)]


def _write_index(result: SweepResult, job: Job, inputs: Inputs) -> None:
    index = {
        "job": Path(os.path.relpath(job.source, result.folder)).as_posix(),
        "variations": [
            {
                "name": v.name,
                **light_spec(v.light),
                **({"palette": v.palette.name} if v.palette is not None else {}),
                "outputs": [Path(os.path.relpath(p, result.folder)).as_posix() for p in result.outputs[v.name]],
            }
            for v in result.variations
        ],
    }
    with OutputBatch() as batch:
        batch.add(result.index, (json.dumps(index, indent=2) + "\n").encode(), inputs)


def default_workers() -> int:
    """Every core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def sprite_sheet(result: SweepResult, job: Job, width: int = 96) -> Image.Image:
    """The sweep's frames in a grid, one row per light and one column per frame, each
    labelled with its light and frame number."""
    images, labels = [], []
    for v in result.variations:
        paths = result.outputs[v.name]
        if job.layers_file is not None:
            tree = parse_svg_bytes(read_limited(paths[0]), paths[0])
            count = len(frame_layers(tree.getroot(), job.invisible_layer))
            documents = [isolate_frame(tree, n, job.invisible_layer) for n in range(1, count + 1)]
        else:
            documents = [parse_svg_bytes(read_limited(p), p) for p in paths]
        for number, document in enumerate(documents, start=1):
            images.append(render_image(document, width))
            labels.append(f"{v.name} {number}")
    columns = max(1, len(images) // max(1, len(result.variations)))
    return contact_sheet(images, labels, [Review.OK] * len(images), columns)
