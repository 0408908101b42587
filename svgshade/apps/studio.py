"""The studio's session: one drawing or job shaded interactively.

The session's state is a :class:`~svgshade.animation.job.Job`: its clicks (each shade's seeds and
each shadow's drags, by frame), its paints and its light keyframes. Every edit makes a new
job; saving writes that job as YAML (:func:`~svgshade.animation.job.job_text`) and runs it. Nothing
is a studio-only format, so opening the saved job again restores the session.

Propagation is the command line's (:class:`~svgshade.animation.animate.Carrying`), frame by frame,
under the light the job had when the frame was carried. A light change does not carry
again: it rebuilds the shades of the frame on show from their tracked clicks, as a sweep
does (:mod:`svgshade.apps.variations`), which is what keeps a relight live: no carry, no areas found.
Saving runs the job anew under its final light, and its ``report.json`` is the final word.
An edit on frame k carries again from frame 1 when a frame past k is next shown: simple,
and quick on short shots; keeping the carry's state per frame would make it O(1).

Safe mode is the paper's (section 5): frames are carried one at a time, and each waits to
be accepted before the next is shown. A rejected frame is reseeded with a click on it.
"""

from __future__ import annotations

import dataclasses
import re
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from lxml import etree

from ..animation.animate import Carrying, FrameResult, RunResult, read_job_frames, run_job
from ..animation.frames import Frame
from ..animation.job import Job, LightTrack, ShadeJob, ShadowJob, job_text, load_job
from ..animation.report import Method, Status
from ..animation.tracked import Kind, where
from ..clicks import AreaUnion, ClickAt
from ..colour import Palette
from ..drawing import Point
from ..errors import InputError
from ..geometry.catalog import AreaEntry, area_number_at, list_areas, placed
from ..io.budget import DEFAULT_LIMITS, Limits
from ..io.files import read_regular, write_over_own
from ..io.limits import MAX_JOB_BYTES
from ..io.writer import serialize
from ..light import Light, Sun
from ..paint import Paint
from ..shading.cast import CastSettings
from ..shading.tones import NO_TONES, ToneSet
from .relight import RelightPool, RelightSettings, Relit, RelitPiece, build_in_frame, relight
from .variations import PlannedShade, PlannedShadow, plan_of

MarkKind = Literal["seed", "concave", "shadow"]
#: A frame as the frame strip shows it: the worst of its shades' states, or ``pending``
#: (not carried yet: safe mode waits for the frame before it to be accepted).
FrameState = Literal["seeded", "propagated", "matched", "uncertain", "lost", "empty", "pending"]
#: The light a new session starts with: the sun high on the upper left, as in the paper's figures.
DEFAULT_LIGHT = Sun(135.0, 40.0)
JOB_SUFFIXES = (".yaml", ".yml")
_NAME = re.compile(r"(shade|shadow)-(\d+)")


@dataclass(frozen=True)
class ShadeView:
    """One shade or shadow as the page draws it in one frame.

    ``d`` is its outline as path data in root user units ("" when there is none here);
    ``points`` the click (one point) or drag (two) it was built from; ``status`` what
    propagation made of it (``None``: not carried to this frame yet); ``error`` the
    command line's one line when it cannot be built here.
    """

    name: str
    kind: MarkKind
    d: str
    points: tuple[Point, ...]
    paint: Paint
    status: Status | None
    method: Method | None
    confidence: float | None
    seeded_here: bool
    error: str | None = None
    #: A shade's further tones as (tone name, path data) (the job's ``tones:``).
    tones: tuple[tuple[str, str], ...] = ()
    #: In palette paint (the job's ``palette:``), every tone's pieces, each over one paint.
    pieces: tuple[RelitPiece, ...] = ()


@dataclass(frozen=True)
class FrameView:
    """One frame under its light: every shade and shadow, the frame's state, how long
    building its shades took here (seconds), and the job's further key lights in it (the
    studio moves ``light``, the first key light; the others shade with it)."""

    number: int
    light: Light
    shades: tuple[ShadeView, ...]
    state: FrameState
    approved: bool
    rejected: bool
    seconds: float
    other_keys: tuple[Light, ...] = ()


class Session:
    """A job being edited: see the module docstring. Edits raise :class:`InputError` with
    the command line's words (a click on a line, an area that leaks through a gap) and
    leave the session as it was."""

    def __init__(self, job: Job, frames: list[Frame], document: etree._ElementTree | None) -> None:
        self.job = job
        self.frames = frames
        self.document = document
        self.safe_mode = False
        #: Every shade's lines crease its surface (each shade's ``creases:``), and its thin necks
        #: part it (``parts:``), the shades clicked from now on too; each on when the job had it
        #: on every shade.
        self.creases = bool(job.shades) and all(s.creases for s in job.shades)
        self.parts = bool(job.shades) and all(s.parts for s in job.shades)
        self.approved: set[int] = set()
        self.rejected: set[int] = set()
        self._carry: Carrying | None = None
        self._carried: list[FrameResult] = []
        #: Relights on every core when set (:meth:`use_every_core`); else here.
        self.pool: RelightPool | None = None
        #: The job file as this session read or last wrote it (``None``: there was none), so
        #: that Save never replaces a job someone else wrote meanwhile.
        self.saved: bytes | None = None
        #: The palette palette paint last had, while it is off (turned on again, it comes back).
        self._palette_set: Palette | None = None

    def use_every_core(self, workers: int) -> None:
        """Relight on ``workers`` processes, forked now with this session's frames (call it
        before the process starts threads: see :mod:`svgshade.apps.relight`)."""
        if workers > 1 and self.pool is None:
            self.pool = RelightPool(self.frames, workers)

    def close(self) -> None:
        if self.pool is not None:
            self.pool.close()
            self.pool = None

    @classmethod
    def open(
        cls,
        path: str | Path,
        job_path: str | Path | None = None,
        *,
        limits: Limits = DEFAULT_LIMITS,
    ) -> Session:
        """A session on a job file, or on one drawing whose job will be saved to ``job_path``
        (default ``NAME.job.yaml`` beside it, writing into ``NAME-shaded/``). A drawing
        whose job is already there is refused: that job is the session to open."""
        path = Path(path)
        saved = None
        if path.suffix.lower() in JOB_SUFFIXES:
            # Read before it is loaded: a job written over in between is then refused at Save.
            saved = read_regular(path, MAX_JOB_BYTES, "job file")
            job = load_job(path)
        else:
            stem = path.name.split(".")[0] or "drawing"
            target = Path(job_path) if job_path is not None else path.with_name(f"{stem}.job.yaml")
            if target.suffix.lower() not in JOB_SUFFIXES:
                raise InputError("the job is saved as YAML: give --job a name ending in .yaml", target)
            if target.exists():
                raise InputError(
                    f"a job is already there: open it (svgshade studio {target}) or save elsewhere with --job", target
                )
            job = Job.of_drawing(path, target.parent / f"{stem}-shaded", DEFAULT_LIGHT, source=target)
        document, frames = read_job_frames(job, limits)
        session = cls(job, frames, document)
        session.saved = saved
        return session

    # ------------------------------------------------------------------ what there is

    @property
    def count(self) -> int:
        """How many frames."""
        return len(self.frames)

    def frame(self, number: int) -> Frame:
        if not 1 <= number <= self.count:
            raise InputError(f"no frame {number} (the frames are 1 to {self.count})", self.job.source)
        return self.frames[number - 1]

    def frame_svg(self, number: int) -> bytes:
        """The drawing of frame ``number`` as an SVG document (a layer frame alone, shown)."""
        frame = self.frame(number)
        return frame.data if self.document is None else serialize(frame.document)  # a layer frame's: it alone

    def viewbox(self, number: int = 1) -> tuple[float, float, float, float]:
        return self.frame(number).drawing.viewbox

    @property
    def keys(self) -> tuple[int, ...]:
        """The frames with a light keyframe."""
        return tuple(f for f, _ in self.job.light.keys)

    def frontier(self) -> int:
        """In safe mode, the frame waiting to be accepted (frame 1 is seeded, so accepted)."""
        number = 2
        while number in self.approved:
            number += 1
        return min(number, self.count)

    # ------------------------------------------------------------------ edits

    def add(self, number: int, kind: MarkKind, points: tuple[Point, ...]) -> str:
        """A new shade (a seed or concave seed, one point) or shadow (a drag, two points)
        clicked on frame ``number``: its name."""
        self.frame(number)
        name = self._new_name("shadow" if kind == "shadow" else "shade")
        if kind == "shadow":
            start, end = _drag(points)
            shadow = ShadowJob.of(name, {number: (start, end)})
            job = dataclasses.replace(self.job, shadows=(*self.job.shadows, shadow))
        else:
            shade = ShadeJob.of(
                name, {number: _one(points)}, concave=kind == "concave", creases=self.creases, parts=self.parts
            )
            job = dataclasses.replace(self.job, shades=(*self.job.shades, shade))
        self._check(job, name, number)
        self._edit(job, number)
        return name

    def place(self, name: str, number: int, points: tuple[Point, ...]) -> None:
        """Move ``name``'s click on frame ``number`` there: its seed or drag of that frame,
        or a new one (a reseed) where it was carried."""
        self.frame(number)
        spec = self._spec(name)
        if isinstance(spec, ShadeJob):
            # A union's marks: one in each of its areas; one moved moves that member.
            seed = _one(points) if len(points) <= 1 else self._union(spec, number, points)
            shades = tuple(s.with_click(number, seed) if s.name == name else s for s in self.job.shades)
            job = dataclasses.replace(self.job, shades=shades)
        else:
            drag = _drag(points)
            shadows = tuple(s.with_click(number, drag) if s.name == name else s for s in self.job.shadows)
            job = dataclasses.replace(self.job, shadows=shadows)
        self._check(job, name, number)
        self._edit(job, number)

    def join(self, name: str, number: int, point: Point) -> None:
        """Shift+click: the area at ``point`` joins shade ``name``'s form on frame ``number``
        (or leaves it, when it is in already), and the shade is seeded there with the union
        as ``area:N+M`` (as a job writes it). Beyond the paper: a form of several areas,
        for when the form found is not the one the artist means."""
        spec = self._spec(name)
        if not isinstance(spec, ShadeJob):
            raise InputError(f"'{name}' is a shadow: only a shade's form takes more areas", self.job.source)
        entries = self._entries(spec, number)
        numbers = list(_area_numbers(entries, self._clicks_on(spec, number, entries)))
        clicked = area_number_at(entries, _point(point))
        numbers = [n for n in numbers if n != clicked] if clicked in numbers else [*numbers, clicked]
        if not numbers:
            raise InputError("a shade's form keeps one area at least (delete the shade instead)", self.job.source)
        seed: ClickAt = AreaUnion(tuple(numbers)) if len(numbers) > 1 else numbers[0]
        shades = tuple(s.with_click(number, seed) if s.name == name else s for s in self.job.shades)
        job = dataclasses.replace(self.job, shades=shades)
        self._check(job, name, number)
        self._edit(job, number)

    def _entries(self, spec: ShadeJob, number: int) -> list[AreaEntry]:
        """Frame ``number``'s areas as ``spec``'s bounding layers see them (``svgshade areas``)."""
        return list_areas(self.frame(number).analysis, self.job.bounds(spec.layers))

    def _union(self, spec: ShadeJob, number: int, points: tuple[Point, ...]) -> ClickAt:
        """The union of the areas at ``points`` on frame ``number`` (one area: its number)."""
        entries = self._entries(spec, number)
        numbers = _area_numbers(entries, points)
        return AreaUnion(numbers) if len(numbers) > 1 else numbers[0]

    def _clicks_on(self, spec: ShadeJob, number: int, entries: list[AreaEntry]) -> tuple[Point, ...]:
        """A shade's clicks on frame ``number``: as seeded there, or as carried there."""
        given = spec.clicks.get(number)
        if given is not None:
            return placed(given, entries, self.frame(number).drawing)
        results = self.carried_through(number)
        found = [e for e in results[number - 1].shades if e.name == spec.name] if len(results) >= number else []
        if not found or found[0].row.click is None:
            raise InputError(f"'{spec.name}' is not on frame {number}: click it there first", self.job.source)
        return found[0].row.click

    def delete(self, name: str) -> None:
        """Take a shade or shadow away, in every frame."""
        self._spec(name)
        job = dataclasses.replace(
            self.job,
            shades=tuple(s for s in self.job.shades if s.name != name),
            shadows=tuple(s for s in self.job.shadows if s.name != name),
        )
        self._edit(job, 1)

    def set_paint(self, name: str, color: str, opacity: float) -> None:
        """A shade's or shadow's colour (``#rrggbb``) and opacity (0..1), in every frame."""
        self._spec(name)
        if not 0.0 <= opacity <= 1.0:
            raise InputError(f"an opacity is within 0..1, got {opacity:g}", name)
        paint = Paint(color, opacity)
        self.job = dataclasses.replace(
            self.job,
            shades=tuple(s.with_paint(paint) if s.name == name else s for s in self.job.shades),
            shadows=tuple(s.with_paint(paint) if s.name == name else s for s in self.job.shadows),
        )  # a paint changes no click: what was carried stands

    def set_marking(self, name: str, on: bool) -> None:
        """Whether shade ``name`` is a marking painted on the form under it (an eye, a stripe):
        with cast shadows on, it casts none (its ``marking:``). A look, in every frame."""
        spec = self._spec(name)
        if isinstance(spec, ShadowJob):
            raise InputError("a shadow drag is no marking: only a shade can be painted on a form", name)
        self.job = dataclasses.replace(
            self.job,
            shades=tuple(s.model_copy(update={"marking": on}) if s.name == name else s for s in self.job.shades),
        )  # a marking changes no click: what was carried stands

    def set_light(self, number: int, light: Light) -> None:
        """The light of frame ``number``: its keyframe's, when it has one or the light is
        the same in every frame (one keyframe); else a new keyframe there."""
        self.frame(number)
        self.job = dataclasses.replace(self.job, light=self.job.light.keyed(number, light))

    def set_other_key(self, number: int, index: int, light: Light) -> None:
        """Further key light ``index`` (from 0, the job's ``lights:`` after the first key) in
        frame ``number``, keyed as :meth:`set_light` keys the first."""
        self.frame(number)
        tracks = list(self.job.other_keys)
        if not 0 <= index < len(tracks):
            raise InputError(f"the job has {len(tracks)} further key lights, not a number {index + 1}", self.job.source)
        tracks[index] = tracks[index].keyed(number, light)
        self.job = dataclasses.replace(self.job, other_keys=tuple(tracks))

    def add_key(self, number: int) -> None:
        """A keyframe on frame ``number`` holding the light it has now."""
        self._set_keys({**dict(self.job.light.keys), number: self.job.light.at(self.frame(number).number)})

    def remove_key(self, number: int) -> None:
        keys = dict(self.job.light.keys)
        if number not in keys:
            raise InputError(f"frame {number} has no light keyframe", self.job.source)
        if len(keys) == 1:
            raise InputError("the light needs at least one keyframe", self.job.source)
        del keys[number]
        self._set_keys(keys)

    def set_safe_mode(self, on: bool) -> None:
        self.safe_mode = on

    def set_cast_shadows(self, on: bool) -> None:
        """Cast shadows from the stacking order on or off (the job's ``cast_shadows:``); the
        gaps the job set are kept. A look, like a paint: what was carried stands."""
        cast = (self.job.cast or CastSettings()) if on else None
        self.job = dataclasses.replace(self.job, cast=cast)

    def set_creases(self, on: bool) -> None:
        """Lines drawn inside each form crease its surface, for every shade and those clicked
        from now on, or for none (each shade's ``creases:``)."""
        self.creases = on
        self._reshape("creases", on)

    def set_parts(self, on: bool) -> None:
        """Each form's thin necks part its surface, for every shade and those clicked from now
        on, or for none (each shade's ``parts:``)."""
        self.parts = on
        self._reshape("parts", on)

    def _reshape(self, key: Literal["creases", "parts"], on: bool) -> None:
        """Every shade's ``key`` (``creases`` or ``parts``) set to ``on``. Not a look: a
        creased or parted shade has other widths, which the paper's test compares, so the job
        is carried again from frame 1."""
        shades = tuple(s.model_copy(update={key: on}) for s in self.job.shades)
        self._edit(dataclasses.replace(self.job, shades=shades), 1)

    def set_tones(self, names: Sequence[str]) -> None:
        """The tones every shade carries besides itself (the job's ``tones:``): ``names`` of
        ``shadow2``, ``highlight`` and ``rim``, each at the threshold the job had for it (or
        its default), the shade's own as the job had it, and the job's rim light for the rim.
        A look, like a paint: what was carried stands."""
        old = self.job.tones
        kept: dict[str, float] = {n: threshold for n, threshold in old.thresholds if n in names or n == "shadow"}
        if "rim" in names and old.rim is None:
            raise InputError("the rim tone needs a rim light (rim: in the job)", self.job.source)
        tones = ToneSet.of([*names], kept, old.rim if "rim" in names else None)
        self.job = dataclasses.replace(self.job, tones=tones if tones.thresholds else NO_TONES)

    def set_palette(self, on: bool) -> None:
        """Palette paint on (each tone opaque in its paint's tone colour: the job's
        ``palette:``) or off (the translucent overlay). Turned off and on again, the colours
        set here come back. A look, like a paint: what was carried stands."""
        if on:
            palette = self._palette()
        else:
            self._palette_set = self.job.palette or self._palette_set
            palette = None
        self.job = dataclasses.replace(self.job, palette=palette, palette_keys=())

    def set_palette_colour(self, paint: str, tone: str, colour: str) -> None:
        """The colour of ``tone`` over ``paint`` (both ``#rrggbb``) in the palette, set as a
        colour designer's sheet sets it (the job's ``palette:`` lists it); palette paint on."""
        palette = self._palette()
        sheet = {p: dict(tones) for p, tones in palette.colours.items()}
        sheet.setdefault(paint.lower(), {})[tone] = colour
        self.job = dataclasses.replace(
            self.job, palette=Palette.of(sheet, str(self.job.source), palette.model), palette_keys=()
        )

    def _palette(self) -> Palette:
        """The palette palette paint paints in: the job's, else the one it had when last
        turned off here, else the tone model's alone."""
        return self.job.palette or self._palette_set or Palette()

    def accept(self, number: int) -> None:
        """Safe mode: frame ``number`` is right; the next one is carried."""
        self.frame(number)
        self.approved.add(number)
        self.rejected.discard(number)

    def reject(self, number: int) -> None:
        """Safe mode: frame ``number`` is wrong; it waits for a click to reseed it."""
        self.frame(number)
        self.rejected.add(number)
        self.approved.discard(number)

    def accept_rest(self) -> None:
        """Safe mode: every frame from the one waiting on is right, and carried."""
        self.carried_through(self.count)
        self.approved |= set(range(2, self.count + 1))
        self.rejected.clear()

    def _set_keys(self, keys: dict[int, Light]) -> None:
        self.job = dataclasses.replace(self.job, light=LightTrack(tuple(sorted(keys.items()))))

    def _edit(self, job: Job, number: int) -> None:
        """Take ``job``: what was carried from frame ``number`` on is carried again."""
        self.job = job
        self._carry, self._carried = None, []
        self.approved = {f for f in self.approved if f < number}
        self.rejected = {f for f in self.rejected if f < number}

    def _check(self, job: Job, name: str, number: int) -> None:
        """Build ``name`` on frame ``number`` as ``job`` has it: raises what the command line would."""
        frame = self.frame(number)
        try:
            planned = _planned(job, name, number, frame)
            if planned is not None:
                settings = RelightSettings(job.invisible_layer, job.close_gaps, other_keys=job.other_keys_at(number))
                build_in_frame(frame, job.light.at(number), planned, settings)
        except InputError as exc:  # named as a run names it
            kind: Kind = "shadow" if any(d.name == name for d in job.shadows) else "shade"
            message = f"{where(kind, name, frame)}: {exc.message}"
            raise InputError(message, exc.source or frame.source, exc.line, exc.column) from None

    def _new_name(self, kind: str) -> str:
        taken = [int(m.group(2)) for s in self.specs if (m := _NAME.fullmatch(s.name))]
        taken += [0]
        return f"{kind}-{max(taken) + 1}"

    @property
    def specs(self) -> tuple[ShadeJob | ShadowJob, ...]:
        """The job's shades, then its shadows."""
        return (*self.job.shades, *self.job.shadows)

    def _spec(self, name: str) -> ShadeJob | ShadowJob:
        for spec in self.specs:
            if spec.name == name:
                return spec
        raise InputError(f"no shade or shadow named '{name}'", self.job.source)

    # ------------------------------------------------------------------ frames shown

    def carried_through(self, number: int) -> list[FrameResult]:
        """Every frame carried up to ``number`` (fewer when the job has nothing to carry)."""
        if not (self.job.shades or self.job.shadows):
            return []
        if self._carry is None:
            self._carry = Carrying(self.job, self.frames)
            self._carried = []
        while len(self._carried) < number:  # no further: a relight asks on every pointer move
            result = next(self._carry, None)
            if result is None:
                break
            self._carried.append(result)
        return self._carried

    def states(self) -> list[FrameState | None]:
        """Each frame's state for the frame strip, from what is carried so far (``None``:
        not carried yet; ``pending``: waiting in safe mode)."""
        found: list[FrameState | None] = []
        for number in range(1, self.count + 1):
            if self.safe_mode and number > self.frontier():
                found.append("pending")
            elif not self.specs:
                found.append("seeded")
            elif number <= len(self._carried):
                found.append(_state(self._carried[number - 1]))
            else:
                found.append(None)
        return found

    def view(self, number: int) -> FrameView:
        """Frame ``number``'s shades under its light, built from their tracked clicks."""
        start = time.perf_counter()
        frame = self.frame(number)
        light = self.job.light.at(number)
        pending = self.safe_mode and number > self.frontier()
        results = [] if pending else self.carried_through(number)
        result = results[number - 1] if len(results) >= number else None
        views = tuple(self._views(frame, light, result))
        state: FrameState = "seeded" if result is None else _state(result)  # nothing to carry: as states() says
        if pending or (result is None and views):
            state = "pending"
        return FrameView(
            number, light, views, state, number in self.approved or number == 1, number in self.rejected,
            time.perf_counter() - start, self.job.other_keys_at(number),
        )  # fmt: skip

    def _views(self, frame: Frame, light: Light, result: FrameResult | None) -> list[ShadeView]:
        entries = {} if result is None else {e.name: e for e in (*result.shades, *result.shadows)}
        items = [] if result is None else list(plan_of(self.job, result).items)
        look = self.job.look.at(frame.number)
        settings = RelightSettings(
            self.job.invisible_layer, self.job.close_gaps, look.cast, self.job.other_keys_at(frame.number),
            look.tones, look.palette,
        )  # fmt: skip
        if self.pool is not None:
            relit = self.pool.relight(frame.number, light, items, settings)
        else:
            relit = relight(frame, light, items, settings)
        built = {item.name: one for item, one in zip(items, relit, strict=True)}
        views = []
        for spec in self.specs:
            kind: MarkKind = "shadow" if isinstance(spec, ShadowJob) else ("concave" if spec.concave else "seed")
            entry = entries.get(spec.name)
            row = entry.row if entry is not None else None
            here = spec.clicks
            one = built.get(spec.name, Relit(""))
            points: tuple[Point, ...] = () if row is None or row.click is None else tuple(row.click)
            status, method, confidence = (None, None, None) if row is None else (row.status, row.method, row.confidence)
            seeded = frame.number in here
            view = ShadeView(
                spec.name, kind, one.d, points, spec.paint, status, method, confidence, seeded, one.error,
                tones=one.tones, pieces=one.pieces,
            )  # fmt: skip
            views.append(view)
        return views

    # ------------------------------------------------------------------ saving

    def save(self) -> RunResult:
        """Write the job (atomically; never over a frame) and run it: outputs and
        ``report.json`` as ``svgshade run`` writes them."""
        path = self.job.source
        comment = f"Written by svgshade studio. Run it with: svgshade run {path.name}"
        inputs = [*self.job.frames, *([self.job.layers_file] if self.job.layers_file else [])]
        data = job_text(self.job, comment).encode()
        write_over_own(path, data, self.saved, inputs=inputs)
        self.saved = data
        saved = load_job(path)  # as read back: the lines of its clicks, for its messages
        result = run_job(saved)
        self.job = dataclasses.replace(saved, light=self.job.light)
        return result


def _planned(job: Job, name: str, number: int, frame: Frame) -> PlannedShade | PlannedShadow | None:
    """``name``'s click given on ``frame`` (numbered ``number``), placed there."""
    for s in job.shades:
        seed = s.clicks.get(number)
        if s.name == name and seed is not None:
            if isinstance(seed, tuple):
                return PlannedShade.of(name, (seed,), s)
            entries = list_areas(frame.analysis, job.bounds(s.layers))
            return PlannedShade.of(name, placed(seed, entries, frame.drawing), s)
    for d in job.shadows:
        if d.name == name and number in d.clicks:
            return PlannedShadow.of(name, d.clicks[number], d)
    return None


def _area_numbers(entries: list[AreaEntry], points: tuple[Point, ...]) -> tuple[int, ...]:
    """The numbers of the areas at ``points``, each once, in the order of the points."""
    return tuple(dict.fromkeys(area_number_at(entries, _point(p)) for p in points))


def _state(result: FrameResult) -> FrameState:
    """A carried frame's state: the worst of its shades' and shadows'."""
    rows = [(e.row.status, e.row.method) for e in (*result.shades, *result.shadows)]
    statuses = {status for status, _ in rows}
    if Status.LOST in statuses:
        return "lost"
    if Status.UNCERTAIN in statuses:
        return "uncertain"
    if any(method is Method.MATCHED for _, method in rows):
        return "matched"
    if statuses <= {Status.SEEDED}:
        return "seeded"
    if statuses <= {Status.EMPTY}:
        return "empty"
    return "propagated"


def _one(points: tuple[Point, ...]) -> Point:
    if len(points) != 1:
        raise InputError(f"a seed is one point, got {len(points)}")
    return _point(points[0])


def _drag(points: tuple[Point, ...]) -> tuple[Point, Point]:
    if len(points) != 2:
        raise InputError(f"a shadow is a drag of two points, got {len(points)}")
    return _point(points[0]), _point(points[1])


def _point(point: Point) -> Point:
    x, y = (float(v) for v in point)
    if not (abs(x) < 1e9 and abs(y) < 1e9):
        raise InputError(f"a click at ({x:g}, {y:g}) is outside any drawing")
    return (x, y)
