"""Job files: the YAML that says which frames to shade, under which light, from which clicks.

Loading validates everything at once and reports every mistake on its own line
as ``job.yaml:12: shades[0].seeds[0].at: expected two numbers``. Paths in the
job are relative to the job file. The result is a :class:`Job`; frames are
resolved (globbed, naturally sorted, checked to exist) but not read.
"""

from __future__ import annotations

import glob
import itertools
import math
import os
import re
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

import yaml
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainSerializer,
    ValidationError,
    field_validator,
    model_validator,
)

from ..clicks import AreaUnion, ClickAt, click_text, named_click, point_check, read_click
from ..colour import Palette
from ..constructions import DEFAULT_CONSTRUCTION, Construction
from ..drawing import Point
from ..errors import InputError
from ..geometry.areas import Bounds
from ..io.files import read_regular, resolved
from ..io.layers import DEFAULT_INVISIBLE_LAYER
from ..io.limits import MAX_COORDINATE, MAX_JOB_BYTES, MAX_VARIATIONS
from ..light import MAX_KEY_LIGHTS, Light, PointLight, Sun
from ..paint import SHADE_PAINT, SHADOW_PAINT, Paint, TraceStyle
from ..shading.cast import DEPTH_GAP_SHARE, CastSettings
from ..shading.tones import NO_TONES, ToneSet
from .shaded import Look

_COUNT_WORDS = {2: "two", 3: "three"}
#: A shade carried into a frame with less confidence than this is ``uncertain``: written,
#: flagged, marked CHECK. At 0.5 a paper-carried shade (confidence 0.5-1, from its Pi/xi)
#: never is, and a matched one is when its area is far off in place, size or shape, or
#: barely ahead of another candidate (see svgshade.animation.correspond).
DEFAULT_REVIEW_BELOW = 0.5
#: Azimuths are degrees; past ten thousand turns one is a mistake (and interpolating
#: between two near the float limit would overflow).
MAX_AZIMUTH = 3.6e6


def _numbers(count: int) -> BeforeValidator:
    """A check that a value is ``count`` finite numbers, with the job's own message."""

    def check(value: object) -> object:
        numbers = list(value) if isinstance(value, list | tuple) else []
        ok = len(numbers) == count and all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in numbers
        )
        if not ok:
            raise ValueError(f"expected {_COUNT_WORDS[count]} numbers")
        if any(abs(v) > MAX_COORDINATE for v in numbers):
            raise ValueError(f"a coordinate beyond {MAX_COORDINATE:g}: no drawing is that large")
        return value

    return BeforeValidator(check)


Pair = Annotated[Point, _numbers(2)]


def _click(value: object) -> object:
    """A click (:mod:`svgshade.clicks`): two numbers (a list, or the command line's ``X,Y``);
    ``area:N``, which becomes the area's number; ``area:N+M+...``, an :class:`AreaUnion`; or
    ``id:NAME``, which becomes the id. Text is read by :func:`svgshade.clicks.read_click`,
    as on the command line."""
    if isinstance(value, str):  # the command line's text, read by the same parser
        if named_click(value) is None and value.count(",") != 1:
            raise ValueError("expected two numbers, area:N, area:N+M or id:NAME")
        return read_click(value, MAX_COORDINATE)
    numbers = list(value) if isinstance(value, list | tuple) else []
    ok = len(numbers) == 2 and all(
        isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in numbers
    )
    if not ok:
        raise ValueError("expected two numbers, area:N, area:N+M or id:NAME")
    point_check((float(numbers[0]), float(numbers[1])), MAX_COORDINATE)
    return value


def _click_out(at: ClickAt) -> object:
    """A click as a job gives it (what :func:`_click` reads back to ``at``)."""
    return list(at) if isinstance(at, tuple) else click_text(at)


#: Where a seed is: a point, the number of an area of the frame, several areas as one form,
#: or an element's id.
Click = Annotated[Point | int | AreaUnion | str, BeforeValidator(_click), PlainSerializer(_click_out)]
Triple = Annotated[tuple[float, float, float], _numbers(3)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Colour = Annotated[str, Field(pattern=r"^#[0-9a-fA-F]{6}$")]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _SunSpec(_Strict):
    # Bounded so that interpolating between keyframes cannot overflow.
    azimuth: Annotated[float, Field(ge=-MAX_AZIMUTH, le=MAX_AZIMUTH, allow_inf_nan=False)]
    elevation: Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False)]


class _LightSpec(_Strict):
    sun: _SunSpec | None = None
    point: Triple | None = None

    @model_validator(mode="after")
    def _one(self) -> _LightSpec:
        if (self.sun is None) == (self.point is None):
            raise ValueError("give exactly one of 'sun: {azimuth, elevation}' or 'point: [x, y, z]'")
        return self

    def light(self) -> Light:
        if self.sun is not None:
            return Sun(self.sun.azimuth, self.sun.elevation)
        assert self.point is not None  # _one() allows nothing else
        return PointLight(*self.point)


class _Keyframe(_LightSpec):
    frame: Annotated[int, Field(ge=1)]


class _LightTrackSpec(_Strict):
    sun: _SunSpec | None = None
    point: Triple | None = None
    keyframes: list[_Keyframe] | None = None

    @model_validator(mode="after")
    def _one(self) -> _LightTrackSpec:
        given = [k for k in ("sun", "point", "keyframes") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give one light: 'sun', 'point', or 'keyframes'")
        if self.keyframes is not None:
            if not self.keyframes:
                raise ValueError("keyframes is empty")
            frames = [k.frame for k in self.keyframes]
            if frames != sorted(set(frames)):
                raise ValueError("keyframes must be in increasing frame order, one per frame")
        return self


class Seed(_Strict):
    """A shade's click on one frame (``{frame: 5, at: [x, y]}``)."""

    frame: Annotated[int, Field(ge=1)] = 1
    at: Click

    @classmethod
    def of(cls, frame: int, at: ClickAt) -> Seed:
        """The seed of a click already read (an area's number, not ``area:N``)."""
        return cls.model_validate({"frame": frame, "at": _click_out(at)})


class Drag(_Strict):
    """A shadow's drag on one frame (``{frame: 5, from: [x, y], to: [x, y]}``)."""

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)
    frame: Annotated[int, Field(ge=1)] = 1
    start: Pair = Field(alias="from")
    end: Pair = Field(alias="to")


Clicked = TypeVar("Clicked", Seed, Drag)


def _in_frame_order(clicks: tuple[Clicked, ...], given: Clicked) -> tuple[Clicked, ...]:
    """``clicks`` with ``given`` in place of the one of its frame, in frame order."""
    kept: list[Clicked] = [c for c in clicks if c.frame != given.frame]
    kept.append(given)
    return tuple(sorted(kept, key=lambda c: c.frame))


class ShadeJob(_Strict):
    """One shade of the job, as the job file gives it (an entry of ``shades:``) and as a run
    carries it: one declaration, read and written by pydantic. Its :attr:`clicks` by frame
    are what tracking asks for; :meth:`of` makes one from them."""

    name: Annotated[str, Field(min_length=1)]
    seeds: tuple[Seed, ...] = ()
    color: Colour = SHADE_PAINT.color
    opacity: Annotated[float, Field(ge=0, le=1)] = SHADE_PAINT.opacity
    concave: bool = False
    construction: Construction = DEFAULT_CONSTRUCTION  # how the shade is built (svgshade.constructions)
    layers: tuple[str, ...] | None = None
    #: Lines drawn inside the form (a nose, a fold) crease its surface (svgshade.shading.engine).
    creases: bool = False
    #: The form's thin necks part its surface (a head on its neck: svgshade.geometry.parts).
    parts: bool = False
    #: A marking painted on the form under it (an eye, a stripe): shaded, and with cast
    #: shadows on, casting none (svgshade.shading.cast.CastSettings).
    marking: bool = False

    @model_validator(mode="before")
    @classmethod
    def _walk(cls, data: Any) -> Any:
        """``walk: true`` is the short form of ``construction: walk``."""
        if not isinstance(data, dict) or "walk" not in data:
            return data
        data = dict(data)
        walk = data.pop("walk")
        if not isinstance(walk, bool):
            raise ValueError("walk: expected true or false")
        if walk:
            if data.get("construction") not in (None, "walk"):
                raise ValueError(f"walk: true is construction: walk, not {data['construction']}")
            data["construction"] = "walk"
        return data

    @classmethod
    def of(
        cls,
        name: str,
        clicks: Mapping[int, ClickAt],
        paint: Paint = SHADE_PAINT,
        *,
        concave: bool = False,
        layers: Sequence[str] | None = None,
        construction: Construction = DEFAULT_CONSTRUCTION,
        creases: bool = False,
        parts: bool = False,
        marking: bool = False,
    ) -> ShadeJob:
        """A shade clicked at ``clicks`` (frame -> click), in ``paint``; only what differs from
        a default is set, and so written back (:func:`job_text`)."""
        fields: dict[str, Any] = {"name": name, "color": paint.color, "opacity": paint.opacity}
        fields["seeds"] = [Seed.of(f, at) for f, at in sorted(clicks.items())]
        if concave:
            fields["concave"] = True
        if construction != DEFAULT_CONSTRUCTION:
            fields["construction"] = construction
        if layers:
            fields["layers"] = tuple(layers)
        if creases:
            fields["creases"] = True
        if parts:
            fields["parts"] = True
        if marking:
            fields["marking"] = True
        return cls(**fields)

    @property
    def clicks(self) -> dict[int, ClickAt]:
        """Frame -> its click (a point, an area's number or union, or an element's id)."""
        return {seed.frame: seed.at for seed in self.seeds}

    @property
    def paint(self) -> Paint:
        return Paint(self.color, self.opacity)

    def with_click(self, frame: int, at: ClickAt) -> ShadeJob:
        """This shade clicked at ``at`` on ``frame`` too (instead of its click there)."""
        return self.model_copy(update={"seeds": _in_frame_order(self.seeds, Seed.of(frame, at))})

    def with_paint(self, paint: Paint) -> ShadeJob:
        return self.model_copy(update={"color": paint.color, "opacity": paint.opacity})

    def written(self) -> ShadeJob:
        """The same shade with only what :meth:`of` sets set: as :func:`job_text` writes it,
        however its file spelled it (``walk: true``, ``concave: false``)."""
        return ShadeJob.of(
            self.name, self.clicks, self.paint, concave=self.concave, layers=self.layers,
            construction=self.construction, creases=self.creases, parts=self.parts, marking=self.marking,
        )  # fmt: skip


class ShadowJob(_Strict):
    """One shadow of the job (an entry of ``shadows:``), as :class:`ShadeJob` is one shade:
    its :attr:`clicks` are its drags by frame, each (start, end)."""

    name: Annotated[str, Field(min_length=1)]
    drags: tuple[Drag, ...] = ()
    color: Colour = SHADOW_PAINT.color
    opacity: Annotated[float, Field(ge=0, le=1)] = SHADOW_PAINT.opacity
    layers: tuple[str, ...] | None = None

    @classmethod
    def of(
        cls,
        name: str,
        clicks: Mapping[int, tuple[Point, Point]],
        paint: Paint = SHADOW_PAINT,
        *,
        layers: Sequence[str] | None = None,
    ) -> ShadowJob:
        """A shadow dragged as ``clicks`` say (frame -> (start, end)), in ``paint``."""
        fields: dict[str, Any] = {"name": name, "color": paint.color, "opacity": paint.opacity}
        fields["drags"] = [
            Drag.model_validate({"frame": f, "from": a, "to": b}) for f, (a, b) in sorted(clicks.items())
        ]
        if layers:
            fields["layers"] = tuple(layers)
        return cls(**fields)

    @property
    def clicks(self) -> dict[int, tuple[Point, Point]]:
        """Frame -> its drag (start, end)."""
        return {d.frame: (d.start, d.end) for d in self.drags}

    @property
    def paint(self) -> Paint:
        return Paint(self.color, self.opacity)

    def with_click(self, frame: int, drag: tuple[Point, Point]) -> ShadowJob:
        """This shadow dragged as ``drag`` on ``frame`` too (instead of its drag there)."""
        start, end = drag
        given = Drag.model_validate({"frame": frame, "from": start, "to": end})
        return self.model_copy(update={"drags": _in_frame_order(self.drags, given)})

    def with_paint(self, paint: Paint) -> ShadowJob:
        return self.model_copy(update={"color": paint.color, "opacity": paint.opacity})

    def written(self) -> ShadowJob:
        """The same shadow as :func:`job_text` writes it (see :meth:`ShadeJob.written`)."""
        return ShadowJob.of(self.name, self.clicks, self.paint, layers=self.layers)


class _Range(_Strict):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)
    start: Finite = Field(alias="from")
    to: Finite
    step: Annotated[float, Field(gt=0, allow_inf_nan=False)]

    def values(self) -> list[float]:
        steps = (self.to - self.start) / self.step  # infinite from -1e308 to 1e308
        if steps < 0:
            raise ValueError("'to' is before 'from'")
        if not steps < MAX_VARIATIONS:
            raise ValueError(f"over {MAX_VARIATIONS:,} values")
        count = math.floor(steps + 1e-9) + 1
        return [self.start + i * self.step for i in range(count)]


#: A value of a sweep's axis: one number, a list, or {from, to, step}.
_Axis = Finite | list[Finite] | _Range


def _axis_values(axis: float | list[float] | _Range) -> list[float]:
    if isinstance(axis, _Range):
        return axis.values()
    return list(axis) if isinstance(axis, list) else [axis]


class _SunAxes(_Strict):
    azimuth: _Axis
    elevation: _Axis

    @model_validator(mode="after")
    def _sizes(self) -> _SunAxes:
        elevations = _axis_values(self.elevation)
        if any(not -90 <= e <= 90 for e in elevations):
            raise ValueError("an elevation is between -90 and 90")
        if any(abs(a) > MAX_AZIMUTH for a in _axis_values(self.azimuth)):
            raise ValueError(f"an azimuth is within {MAX_AZIMUTH:g}")
        if len(_axis_values(self.azimuth)) * len(elevations) > MAX_VARIATIONS:
            raise ValueError(f"over {MAX_VARIATIONS} lights")
        return self


#: A light's name is its folder's: one short file name (file systems allow 255 bytes).
MAX_LIGHT_NAME = 100


class _NamedLight(_LightSpec):
    name: Annotated[str, Field(min_length=1, max_length=MAX_LIGHT_NAME, pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]*$")]


class _VariationsSpec(_Strict):
    sun: _SunAxes | None = None
    point: Annotated[list[Triple], Field(min_length=1, max_length=MAX_VARIATIONS)] | None = None

    @model_validator(mode="after")
    def _one(self) -> _VariationsSpec:
        if (self.sun is None) == (self.point is None):
            raise ValueError("give one of 'sun: {azimuth, elevation}' or 'point: [[x, y, z], ...]'")
        return self


class _TraceSpec(_Strict):
    shadow: Colour = TraceStyle.shadow
    highlight: Colour = TraceStyle.highlight
    shown: bool = True


Gap = Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)]


class _PairGap(_Strict):
    front: Annotated[str, Field(min_length=1)]
    back: Annotated[str, Field(min_length=1)]
    depth_gap: Gap


class _RoledLightSpec(_LightTrackSpec):
    #: What the light does: a key light shades (a form's shade is where no key light reaches);
    #: a rim light gives the rim tone (svgshade.shading.tones), and is one sun.
    role: Literal["key", "rim"] = "key"

    @model_validator(mode="after")
    def _rim_is_a_sun(self) -> _RoledLightSpec:
        if self.role == "rim" and self.sun is None:
            raise ValueError("a rim light is one sun: {role: rim, sun: {azimuth, elevation}}")
        return self


class _PaletteKey(_Strict):
    frame: Annotated[int, Field(ge=1)]
    #: As ``palette:`` itself: false (the overlay), true (the colour model), a file, or inline.
    palette: bool | str | dict[str, dict[str, str]]


class _PaletteKeysSpec(_Strict):
    #: A palette from each keyframe's frame on (a night scene's from its first frame); the
    #: first holds before it. Palettes do not blend: a colour designer's sheet is swapped.
    keyframes: Annotated[list[_PaletteKey], Field(min_length=1)]

    @field_validator("keyframes")
    @classmethod
    def _in_order(cls, value: list[_PaletteKey]) -> list[_PaletteKey]:
        frames = [k.frame for k in value]
        if frames != sorted(set(frames)):
            raise ValueError("keyframes must be in increasing frame order, one per frame")
        return value


class _CastSpec(_Strict):
    depth_gap: Gap = DEPTH_GAP_SHARE
    #: The gap of a pair of shades ({front: head, back: neck, depth_gap: 0.6}).
    pairs: list[_PairGap] = []


class _JobSpec(_Strict):
    frames: Any
    output: Annotated[str, Field(min_length=1)]
    light: _LightTrackSpec | None = None
    #: Several lights, each a light track with a role: the first key light is the one
    #: propagation follows; further key lights shade with it (svgshade.shading.engine).
    lights: Annotated[list[_RoledLightSpec], Field(min_length=1, max_length=MAX_KEY_LIGHTS + 1)] | None = None
    shades: list[ShadeJob] = []
    shadows: list[ShadowJob] = []
    invisible_layer: Annotated[str, Field(min_length=1)] = DEFAULT_INVISIBLE_LAYER
    close_gaps: Annotated[float, Field(ge=0, allow_inf_nan=False)] = 0.0
    review_below: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = DEFAULT_REVIEW_BELOW
    variations: (
        _VariationsSpec | Annotated[list[_NamedLight], Field(min_length=1, max_length=MAX_VARIATIONS)] | None
    ) = None
    #: The tones every shade carries (svgshade.shading.tones): a list of names, or names with
    #: their thresholds on n . l ({shadow2: -0.4, highlight: 0.85}).
    tones: list[str] | dict[str, Finite] | None = None
    #: Trace lines: true, or their colours ({shadow: "#2a5cff", highlight: "#ff3b30"}).
    trace: bool | _TraceSpec = False
    #: Each tone in its paint's own tone colour (svgshade.colour): true (the default, the tone
    #: model alone), a palette file, or the palette inline ({"#e8c39e": {shadow: "#b98a6e"}});
    #: false for the translucent overlay of each shade's colour and opacity.
    palette: bool | str | dict[str, dict[str, str]] | _PaletteKeysSpec = True
    #: A rim light for the rim tone (svgshade.shading.tones): {sun: {azimuth, elevation}}.
    rim: _SunSpec | None = Field(default=None)
    #: Edges: hard, or soft with a width in user units ({soft: 2.5}).
    edge: Literal["hard"] | dict[Literal["soft"], Annotated[float, Field(gt=0, allow_inf_nan=False)]] = "hard"
    #: Cast shadows from the stacking order: true, or with the depth gap between a form and
    #: one drawn over it, a share of the front form's inscribed radius ({depth_gap: 0.25}).
    cast_shadows: bool | _CastSpec = False

    @model_validator(mode="after")
    def _one_lighting(self) -> _JobSpec:
        if (self.light is None) == (self.lights is None):
            raise ValueError("give the light as 'light:' or as 'lights:', one of them")
        if any(light.role == "rim" for light in self.lights or ()) and self.rim is not None:
            raise ValueError("give one rim light: in 'lights:' or as 'rim:'")
        return self

    @field_validator("lights")
    @classmethod
    def _lights(cls, value: list[_RoledLightSpec] | None) -> list[_RoledLightSpec] | None:
        if value is not None:
            if not any(light.role == "key" for light in value):
                raise ValueError("needs a key light (role: key, the default)")
            if sum(light.role == "rim" for light in value) > 1:
                raise ValueError("give one rim light")
        return value

    @property
    def rim_light(self) -> _SunSpec | None:
        """The rim light, given as ``rim:`` or in ``lights:`` (with ``role: rim``)."""
        rims = [light.sun for light in self.lights or () if light.role == "rim"]
        return rims[0] if rims else self.rim

    @model_validator(mode="after")
    def _tones(self) -> _JobSpec:
        if self.tones is not None or self.rim_light is not None:
            try:
                _tone_set(self.tones or [], self.rim_light)
            except InputError as exc:
                raise ValueError(exc.message) from None
        return self

    @field_validator("frames")
    @classmethod
    def _frames(cls, value: Any) -> Any:
        if isinstance(value, str) and value:
            return value
        if isinstance(value, list) and value and all(isinstance(v, str) and v for v in value):
            return value
        if isinstance(value, dict) and set(value) == {"layers"} and isinstance(value["layers"], str):
            return value
        raise ValueError("expected a glob, a list of SVG files, or {layers: one.svg}")

    @model_validator(mode="after")
    def _unique(self) -> _JobSpec:
        names = [s.name for s in self.shades] + [s.name for s in self.shadows]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"names must be unique: {', '.join(twice)}")
        return self


# --------------------------------------------------------------------------- the loaded job


@dataclass(frozen=True)
class LightTrack:
    """The light for every frame: keyframes (frame, light), linearly interpolated.

    Suns interpolate by azimuth and elevation, point lights by position;
    between two keyframes of different kinds the earlier light holds. Before
    the first and after the last keyframe the light holds.
    """

    keys: tuple[tuple[int, Light], ...]

    def keyed(self, frame: int, light: Light) -> LightTrack:
        """This track with ``light`` on ``frame``: on its keyframe there, or on its one keyframe
        when it holds one light for every frame; else on a new keyframe."""
        keys = dict(self.keys)
        if frame not in keys and len(keys) == 1:
            keys = {next(iter(keys)): light}
        else:
            keys[frame] = light
        return LightTrack(tuple(sorted(keys.items())))

    def at(self, frame: int) -> Light:
        keys = self.keys
        if frame <= keys[0][0]:
            return keys[0][1]
        for (f0, a), (f1, b) in itertools.pairwise(keys):
            if f0 <= frame < f1:
                t = (frame - f0) / (f1 - f0)
                if isinstance(a, Sun) and isinstance(b, Sun):
                    return Sun(a.azimuth + t * (b.azimuth - a.azimuth), a.elevation + t * (b.elevation - a.elevation))
                if isinstance(a, PointLight) and isinstance(b, PointLight):
                    return PointLight(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z))
                return a  # keyframes of different kinds: the earlier light holds
        return keys[-1][1]


@dataclass(frozen=True)
class Job:
    """A loaded job. ``frames`` are SVG paths (one per frame), or ``layers_file`` is the one
    SVG whose top-level layers are the frames (``frames`` is then empty)."""

    source: Path
    frames: tuple[Path, ...]
    layers_file: Path | None
    output: Path
    light: LightTrack
    shades: tuple[ShadeJob, ...]
    shadows: tuple[ShadowJob, ...]
    invisible_layer: str
    close_gaps: float = 0.0
    review_below: float = DEFAULT_REVIEW_BELOW  # a carried shade less confident than this is uncertain
    #: Further key lights (``lights:`` after the first key): each frame's shades are where
    #: none of the key lights reaches (svgshade.shading.engine.shade_in_area).
    other_keys: tuple[LightTrack, ...] = ()
    #: A sweep's lights (``variations:``): each a name (``None``: named after the light) and a light.
    variations: tuple[tuple[str | None, Light], ...] = ()
    #: The glob the frames were given as (``frames: walk/*.svg``), kept for writing the job back.
    frames_glob: str | None = None
    #: The tones every shade carries besides itself (``tones:``, svgshade.shading.tones).
    tones: ToneSet = NO_TONES
    #: Trace lines of every tone's terminator (``trace: true``), or ``None``.
    trace: TraceStyle | None = None
    #: Each tone painted in its paint's tone colour (``palette:``; the tone model alone by
    #: default), or ``None``: the overlay; from frame 1 (the first keyframe's, with keyframes).
    palette: Palette | None = field(default_factory=Palette)
    #: The palette's later keyframes (frame, palette or ``None``), each holding from its frame.
    palette_keys: tuple[tuple[int, Palette | None], ...] = ()
    #: Soft edges (``edge: soft=W``): each shade blurred by W user units; ``None``: hard edges.
    soft: float | None = None
    #: Cast shadows from the stacking order (``cast_shadows: true``), or ``None``: none.
    cast: CastSettings | None = None
    #: The job file's line of each click, by (shade or shadow name, frame): not the job's
    #: content, only where messages point.
    lines: Mapping[tuple[str, int], int | None] = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def of_drawing(
        cls,
        drawing: Path,
        output: Path,
        light: Light,
        *,
        source: Path | None = None,
        shades: Sequence[ShadeJob] = (),
        shadows: Sequence[ShadowJob] = (),
        invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
        **settings: Any,
    ) -> Job:
        """A job of one frame, ``drawing``, under ``light``, writing into the folder ``output``:
        what ``svgshade shade``, a sweep of one drawing, the demo and a new studio session run.
        ``source`` is where the job would be saved (the drawing itself by default); ``settings``
        are any other of the job's fields (``other_keys``, ``tones``, ``palette``, ...)."""
        return cls(
            source=source or drawing, frames=(drawing,), layers_file=None, output=output,
            light=LightTrack(((1, light),)), shades=tuple(shades), shadows=tuple(shadows),
            invisible_layer=invisible_layer, **settings,
        )  # fmt: skip

    @property
    def look(self) -> Look:
        """How the job's shades look besides their paint (:class:`~svgshade.animation.shaded.Look`).
        Trace lines with no tones build the shadow alone as a tone, so that its terminator is
        exact, as every tone's is."""
        tones = ToneSet.of("shadow") if self.trace is not None and not self.tones.thresholds else self.tones
        return Look(tones, self.trace, self.palette, self.soft, self.cast_settings, self.palette_keys)

    @property
    def cast_settings(self) -> CastSettings | None:
        """The job's cast shadows (``cast_shadows:``) with its shades' markings, or ``None``."""
        if self.cast is None:
            return None
        return replace(self.cast, markings=frozenset(s.name for s in self.shades if s.marking))

    def other_keys_at(self, number: int) -> tuple[Light, ...]:
        """The further key lights in frame ``number`` (1-based), each from its own track."""
        return tuple(track.at(number) for track in self.other_keys)

    def bounds(self, layers: Sequence[str] | None) -> Bounds:
        """The ink that bounds an item's areas: its own ``layers`` (``None``: all), the job's
        invisible-lines layer and gaps."""
        return Bounds.of(layers, self.invisible_layer, self.close_gaps)


def natural_key(path: Path) -> list[int | str]:
    """Sort key that orders walk_2 before walk_10."""
    return [int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", path.name)]


#: Where a value is in a job: mapping keys and sequence indices, outermost first.
Location = tuple[int | str, ...]


def _line_of(root: yaml.Node | None, loc: Location) -> int | None:
    """The 1-based line of the YAML node at ``loc`` (or of its nearest existing parent)."""
    node, line = root, (root.start_mark.line + 1) if root is not None else None
    for key in loc:
        if isinstance(node, yaml.MappingNode):
            pair = next(((k, v) for k, v in node.value if getattr(k, "value", None) == key), None)
            if pair is None:
                return line  # a missing key: the line of the mapping that lacks it
            line = pair[0].start_mark.line + 1  # the key's own line
            node = pair[1]
        elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and key < len(node.value):
            node = node.value[key]
            line = node.start_mark.line + 1
        else:
            return line
    return line


def _path_text(loc: Location) -> str:
    text = ""
    for key in loc:
        if isinstance(key, int):
            text += f"[{key}]"
        elif key in ("function-after", "function-before") or _is_union_tag(key):
            continue
        else:
            text += ("." if text else "") + str(key)
    return text or "(top)"


class _JobLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """libyaml's safe loader where PyYAML was built with it (ten times quicker: a job of
    10,000 named lights took half a minute in pure Python), else PyYAML's own; numbers as
    YAML 1.2 reads them. PyYAML follows YAML 1.1, where ``1e-3`` and ``1.5e6`` (no dot, or no
    sign in the exponent) are text, so ``elevation: 1e1`` would be refused as "not a number"."""


class _JobDumper(getattr(yaml, "CSafeDumper", yaml.SafeDumper)):  # type: ignore[misc]
    """The writer that matches :class:`_JobLoader`: a text it would read as a number (a name
    ``1e3``, which YAML 1.1 calls text) is written quoted, so it reads back as the text."""


for _yaml_class in (_JobLoader, _JobDumper):
    _yaml_class.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?$"),
        list("-+.0123456789"),
    )
_LOADER: Any = _JobLoader
_DUMPER: Any = _JobDumper
#: A job nests a few levels deep; deeper is refused before anything walks it.
MAX_YAML_DEPTH = 64
#: A number in a job with more characters than this is refused (Python refuses to read
#: an integer of over 4300 digits, and no job needs one of 40).
MAX_NUMBER_CHARS = 40
_TOO_DEEP = f"the YAML nests deeper than a job ever does (over {MAX_YAML_DEPTH} levels)"
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


class _SharedNodeError(Exception):
    """A node met twice in a composed document: only an alias (*name) does that."""


def _check_nodes(root: yaml.Node | None, path: Path) -> None:
    """Refuse what YAML allows and a job never means, each with its line: a key given
    twice in one mapping (YAML would keep the last silently), nesting deeper than
    :data:`MAX_YAML_DEPTH`, and numbers longer than :data:`MAX_NUMBER_CHARS`."""
    stack: list[tuple[yaml.Node, int]] = [(root, 1)] if root is not None else []
    met: set[int] = set()
    while stack:  # iterative: the nesting is not trusted yet
        node, depth = stack.pop()
        if id(node) in met:
            raise _SharedNodeError  # an alias: walking on would expand it
        met.add(id(node))
        line = node.start_mark.line + 1
        if depth > MAX_YAML_DEPTH:
            raise InputError(_TOO_DEEP, path, line)
        if isinstance(node, yaml.ScalarNode):
            if node.tag in _NUMBER_TAGS and len(node.value) > MAX_NUMBER_CHARS:
                raise InputError(f"a number of {len(node.value)} characters; no job needs one", path, line)
        elif isinstance(node, yaml.MappingNode):
            seen: dict[object, int] = {}
            for key, value in node.value:
                name = key.value if isinstance(key, yaml.ScalarNode) else None
                if name is not None and name in seen:
                    raise InputError(
                        f"key '{name}' is given twice (first on line {seen[name]})", path, key.start_mark.line + 1
                    )
                if name is not None:
                    seen[name] = key.start_mark.line + 1
                stack += [(key, depth + 1), (value, depth + 1)]
        elif isinstance(node, yaml.SequenceNode):
            stack += [(item, depth + 1) for item in node.value]


def _read_yaml(
    path: Path, what: str, refuse: Callable[[str, Path], None] | None = None
) -> tuple[Any, yaml.Node | None]:
    """A YAML file's content and its root node, read as a job is (its size bounded, no
    aliases, its depth bounded): ``what`` names the file in messages. ``refuse`` is asked of
    the text first, to refuse what would cost too much to compose and build (a job's lights)."""
    data = read_regular(path, MAX_JOB_BYTES, what)
    try:
        text = data.decode("utf-8")
        loader = _LOADER(text)
        try:  # composed once, checked, then built from the same nodes
            try:
                if refuse is not None:
                    refuse(text, path)
                root = loader.get_single_node()
                _check_nodes(root, path)
            except (_SharedNodeError, InputError, yaml.YAMLError, RecursionError):
                _refuse_aliases(text, path, what)  # said first, whatever else is wrong
                raise
            raw = loader.construct_document(root) if root is not None else None
        finally:
            loader.dispose()
    except _SharedNodeError:
        raise InputError(f"YAML aliases are not allowed in {what}s", path) from None
    except UnicodeDecodeError:
        raise InputError(f"the {what} is not UTF-8 text", path) from None
    except RecursionError:
        raise InputError(_TOO_DEEP, path) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        if "nesting depth" in problem:  # libyaml's own limit, said as ours is
            raise InputError(_TOO_DEEP, path) from None
        raise InputError(f"malformed YAML: {problem}", path, mark.line + 1 if mark else None) from None
    return raw, root


def _refuse_aliases(text: str, path: Path, what: str) -> None:
    """Refuse the text's first alias (*name), by name and line. Aliases can make a small file
    expand a billion times when walked. Composing shares an alias's node (no expansion), and
    :func:`_check_nodes` stops at the first node it meets twice; only then is the text's event
    stream read, to say which alias it was and where."""
    for event in yaml.parse(text, Loader=_LOADER):
        if isinstance(event, yaml.AliasEvent):
            line = event.start_mark.line + 1 if event.start_mark is not None else None
            raise InputError(f"YAML aliases (*{event.anchor}) are not allowed in {what}s", path, line)


def _refuse_too_many_lights(text: str, path: Path) -> None:
    """Refuse a job's named lights (``variations:`` as a list) past :data:`MAX_VARIATIONS`, by
    their count and the key's line, from the text's event stream, before anything is composed:
    composing the lights costs several times what reading their events does. Text that does
    not parse is left to the composer, which says where and why. A job that never names the key
    is not read for it."""
    if "variations" not in text:
        return
    try:
        for count, key in enumerate(_top_level_list(yaml.parse(text, Loader=_LOADER), "variations"), start=1):
            if count > MAX_VARIATIONS:
                line = key.start_mark.line + 1 if key.start_mark is not None else None
                raise InputError(f"variations: at most {MAX_VARIATIONS:,} lights, not {count:,}", path, line)
    except yaml.YAMLError:
        return


def _top_level_list(events: Iterable[yaml.Event], name: str) -> Iterator[yaml.ScalarEvent]:
    """The key ``name`` of a document's top-level mapping, once for each item of the list it
    holds (nothing when it holds no list), read off the document's ``events``."""
    depth = 0  # of the collection an event lies in: 1 is the top-level mapping
    top_mapping = False
    key_next = False  # the next event at depth 1 is a key of the top-level mapping
    key: yaml.ScalarEvent | None = None  # the key ``name``, while its list runs
    for event in events:
        ends = isinstance(event, yaml.MappingEndEvent | yaml.SequenceEndEvent)
        if key is not None and depth == 2 and not ends:  # an item of the list begins
            yield key
        if depth == 1 and top_mapping and not ends:
            if key_next:
                key = event if isinstance(event, yaml.ScalarEvent) and event.value == name else None
            elif not isinstance(event, yaml.SequenceStartEvent):
                key = None  # the key holds no list (``variations:`` as a grid of suns)
            key_next = not key_next
        if isinstance(event, yaml.MappingStartEvent | yaml.SequenceStartEvent):
            depth += 1
            if depth == 1:
                top_mapping = key_next = isinstance(event, yaml.MappingStartEvent)
        elif ends:
            depth -= 1
            if depth == 1:
                key = None  # a value at depth 1 has ended: the list, if it was the key's


def load_palette(path: str | Path) -> Palette:
    """A palette file (:class:`svgshade.colour.Palette`): paints to their tones' colours."""
    path = Path(path)
    raw, _ = _read_yaml(path, "palette file")
    return Palette.of(raw, str(path))


def load_job(path: str | Path, output: str | Path | None = None) -> Job:
    """Read and validate a job file; raise :class:`InputError` listing every mistake.

    A job is a thing people download and share, so it writes only inside its own folder
    (its ``output:`` resolved, symlinks followed, must lie there); ``output`` (the command
    line's ``-o``) replaces that folder and may be anywhere. Frames may be read from anywhere.
    """
    path = Path(path)
    raw, root = _read_yaml(path, "job file", _refuse_too_many_lights)
    if not isinstance(raw, dict):
        raise InputError("a job is a mapping with frames, output, light and shades", path, 1)
    try:
        spec = _JobSpec.model_validate(raw)
    except ValidationError as exc:
        lines: list[tuple[int, str]] = []
        for err in _most_specific(exc.errors()):
            loc = tuple(err["loc"])
            message = err["msg"].removeprefix("Value error, ")
            if err["type"] == "extra_forbidden":
                message = "unknown key"
            where = _line_of(root, loc)
            lines.append(
                (
                    where or 0,
                    f"{path}:{where}: {_path_text(loc)}: {message}"
                    if where
                    else f"{path}: {_path_text(loc)}: {message}",
                )
            )
        raise InputError.many([text for _, text in sorted(lines, key=lambda pair: pair[0])]) from None
    return _resolve(spec, path, root, None if output is None else Path(output))


def _is_union_tag(part: int | str) -> bool:
    """Whether a part of an error's place names a member of a union, not a key."""
    return isinstance(part, str) and ("[" in part or part.startswith("_") or part in ("float", "int", "str", "bool"))


def _most_specific(errors: list[Any]) -> list[Any]:
    """One error per place where a value may take several forms (a union): pydantic reports
    why each form failed; the one that got furthest says what is wrong."""
    # Of a union's forms, one the value has the shape of (a list for a list) says more than
    # one it is the wrong type for: those come last.
    errors = sorted(errors, key=lambda e: str(e["type"]).endswith("_type"))
    keyed = [(tuple(p for p in e["loc"] if not _is_union_tag(p)), e) for e in errors]
    kept, seen = [], set()
    for place, error in keyed:
        from_union = any(_is_union_tag(p) for p in error["loc"])
        deeper = any(len(other) > len(place) and other[: len(place)] == place for other, _ in keyed)
        if from_union and (deeper or place in seen):
            continue
        seen.add(place)
        kept.append(error)
    return kept


def _resolve(spec: _JobSpec, path: Path, root: yaml.Node | None, output: Path | None) -> Job:
    base = path.parent
    if output is None:
        output = base / spec.output
        inside = resolved(output).is_relative_to(resolved(base))
        if not inside:
            raise InputError(
                f"output: '{spec.output}' is outside the job's folder; a job writes only inside its own folder "
                "(or where run -o says)",
                path,
                _line_of(root, ("output",)),
            )
    frames: tuple[Path, ...] = ()
    layers_file = None
    line = _line_of(root, ("frames",))
    if isinstance(spec.frames, dict):
        layers_file = base / spec.frames["layers"]
        if not layers_file.is_file():
            raise InputError(f"frames.layers: no such file '{spec.frames['layers']}'", path, line)
    elif isinstance(spec.frames, str):
        found = sorted((Path(p) for p in glob.glob(str(base / spec.frames))), key=natural_key)
        frames = tuple(p for p in found if p.is_file())
        if not frames:
            raise InputError(f"frames: no files match '{spec.frames}'", path, line)
    else:
        frames = tuple(base / f for f in spec.frames)
        missing = [str(f) for f, p in zip(spec.frames, frames, strict=True) if not p.is_file()]
        if missing:
            raise InputError(
                f"frames: no such file '{missing[0]}'"
                + (f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""),
                path,
                line,
            )
    palette, *palette_keys = _palettes(spec.palette, path, root)
    key, *other_keys = [spec.light] if spec.light is not None else [t for t in spec.lights or () if t.role == "key"]
    lines = {(s.name, seed.frame): _line_of(root, ("shades", i, "seeds", j)) for i, s in enumerate(spec.shades)
             for j, seed in enumerate(s.seeds)}  # fmt: skip
    lines |= {(s.name, d.frame): _line_of(root, ("shadows", i, "drags", j)) for i, s in enumerate(spec.shadows)
              for j, d in enumerate(s.drags)}  # fmt: skip
    return Job(
        source=path,
        frames=frames,
        layers_file=layers_file,
        output=output,
        light=_track(key),
        other_keys=tuple(_track(track) for track in other_keys),
        shades=tuple(spec.shades),
        shadows=tuple(spec.shadows),
        invisible_layer=spec.invisible_layer,
        close_gaps=spec.close_gaps,
        review_below=spec.review_below,
        variations=_variations(spec.variations),
        frames_glob=spec.frames if isinstance(spec.frames, str) else None,
        tones=_tone_set(spec.tones or [], spec.rim_light) if spec.tones is not None or spec.rim_light else NO_TONES,
        trace=_trace(spec.trace),
        palette=palette,
        palette_keys=tuple(palette_keys),
        soft=spec.edge["soft"] if isinstance(spec.edge, dict) else None,
        cast=_cast(spec, path, root),
        lines=lines,
    )


def _track(spec: _LightTrackSpec) -> LightTrack:
    """A job file's light track: one light, or keyframes."""
    if spec.keyframes is not None:
        return LightTrack(tuple((k.frame, k.light()) for k in spec.keyframes))
    return LightTrack(((1, _LightSpec(sun=spec.sun, point=spec.point).light()),))


def _variations(spec: _VariationsSpec | list[_NamedLight] | None) -> tuple[tuple[str | None, Light], ...]:
    if spec is None:
        return ()
    if isinstance(spec, list):
        return tuple((named.name, named.light()) for named in spec)
    if spec.sun is not None:
        return tuple(
            (None, Sun(a, e)) for a in _axis_values(spec.sun.azimuth) for e in _axis_values(spec.sun.elevation)
        )
    assert spec.point is not None  # _one() allows nothing else
    return tuple((None, PointLight(*p)) for p in spec.point)


# --------------------------------------------------------------------------- writing a job


def job_text(job: Job, comment: str | None = None) -> str:
    """``job`` as the YAML :func:`load_job` reads back to the same job: paths relative to
    the job file's folder, clicks as points, ``area:N``, ``area:N+M`` or ``id:NAME``, every
    key the job has. The studio saves its sessions so; nothing else is a studio-only format.

    The text is dumped from the same declaration that reads it (the ``_JobSpec`` models,
    built here field by field), and read back before it is returned: a job that would not
    read back as the same spec raises :class:`InputError`, and nothing is written.
    """
    spec = _spec_of(job)
    data = spec.model_dump(by_alias=True, exclude_unset=True)
    head = "".join(f"# {line}\n" for line in comment.splitlines()) if comment else ""
    body = yaml.dump(
        _plain(data), Dumper=_DUMPER, sort_keys=False, default_flow_style=None, width=100, allow_unicode=True
    )
    text = head + body
    try:  # read back as load_job reads it
        again = _JobSpec.model_validate(yaml.load(text, Loader=_LOADER))
    except ValidationError as exc:
        raise InputError(f"the job cannot be written as a job file ({exc.errors()[0]['msg']})", job.source) from None
    if again != spec:
        raise InputError("the job cannot be written as a job file that reads back the same", job.source)
    return text


def _spec_of(job: Job) -> _JobSpec:
    """The declaration :func:`load_job` validates, for ``job``: only what differs from a
    default is set (and so written)."""
    base = job.source.parent

    def relative(path: Path) -> str:
        return Path(os.path.relpath(path, base)).as_posix()

    frames: Any = [relative(f) for f in job.frames]
    if job.layers_file is not None:
        frames = {"layers": relative(job.layers_file)}
    elif job.frames_glob is not None:
        frames = job.frames_glob  # what load_job resolves it to is job.frames
    fields: dict[str, Any] = {"frames": frames, "output": relative(job.output)}
    if job.other_keys:
        fields["lights"] = [_RoledLightSpec(**_track_fields(t)) for t in (job.light, *job.other_keys)]
    else:
        fields["light"] = _LightTrackSpec(**_track_fields(job.light))
    if job.shades:
        fields["shades"] = [s.written() for s in job.shades]
    if job.shadows:
        fields["shadows"] = [s.written() for s in job.shadows]
    if job.invisible_layer != DEFAULT_INVISIBLE_LAYER:
        fields["invisible_layer"] = job.invisible_layer
    if job.close_gaps:
        fields["close_gaps"] = job.close_gaps
    if job.review_below != DEFAULT_REVIEW_BELOW:
        fields["review_below"] = job.review_below
    if job.variations:
        fields["variations"] = _variations_spec(job)
    fields |= _look_fields(job)
    try:
        return _JobSpec(**fields)
    except ValidationError as exc:
        raise InputError(f"the job cannot be written as a job file ({exc.errors()[0]['msg']})", job.source) from None


def _track_fields(track: LightTrack) -> dict[str, Any]:
    """A light track's fields in a job file: its one light, or its keyframes."""
    keys = track.keys
    if len(keys) == 1 and keys[0][0] == 1:
        return _light_fields(keys[0][1])
    return {"keyframes": [_Keyframe(frame=f, **_light_fields(k)) for f, k in keys]}


def _palettes(
    value: bool | str | dict[str, dict[str, str]] | _PaletteKeysSpec, path: Path, root: yaml.Node | None
) -> tuple[Palette | None, *tuple[tuple[int, Palette | None], ...]]:  # the first, then (frame, palette) each
    """A job's ``palette:``: the palette from frame 1, then its later keyframes (frame,
    palette), each read as :func:`_palette` reads one."""
    if not isinstance(value, _PaletteKeysSpec):
        return (_palette(value, path, root, ("palette",)),)
    keys = value.keyframes
    read = [_palette(k.palette, path, root, ("palette", "keyframes", i, "palette")) for i, k in enumerate(keys)]
    return (read[0], *((k.frame, palette) for k, palette in zip(keys[1:], read[1:], strict=True)))


def _palette(
    value: bool | str | dict[str, dict[str, str]], path: Path, root: yaml.Node | None, where: tuple[str | int, ...]
) -> Palette | None:
    """One palette of a job: none, the model alone, a palette file (beside the job) or inline
    (at ``where`` in the job file, for messages)."""
    if value is False:
        return None
    if value is True:
        return Palette()
    if isinstance(value, str):
        return load_palette(path.parent / value)
    try:
        return Palette.of(value, str(path))
    except InputError as exc:
        raise InputError(exc.message, path, _line_of(root, where)) from None


def _look_fields(job: Job) -> dict[str, Any]:
    """The job file's ``tones:``, ``trace:`` and ``palette:``, where the job sets them."""
    fields: dict[str, Any] = {}
    if job.palette_keys:
        keys = [(1, job.palette), *job.palette_keys]
        fields["palette"] = _PaletteKeysSpec(
            keyframes=[_PaletteKey(frame=f, palette=_palette_field(p)) for f, p in keys]
        )
    elif job.palette != Palette():  # the default: the tone model alone
        fields["palette"] = _palette_field(job.palette)
    if job.tones.rim is not None:
        if not isinstance(job.tones.rim, Sun):
            raise InputError("a rim light is a sun in a job file", job.source)
        fields["rim"] = _SunSpec(azimuth=job.tones.rim.azimuth, elevation=job.tones.rim.elevation)
    if job.soft is not None:
        fields["edge"] = {"soft": job.soft}
    if job.cast is not None:
        plain = job.cast == CastSettings()
        pairs = [_PairGap(front=f, back=b, depth_gap=g) for f, b, g in job.cast.pairs]
        fields["cast_shadows"] = True if plain else _CastSpec(depth_gap=job.cast.depth_gap, pairs=pairs)
    if job.tones.thresholds:
        fields["tones"] = dict(job.tones.thresholds)
    if job.trace is not None:
        colours = {k: getattr(job.trace, k) for k in ("shadow", "highlight", "shown")}
        fields["trace"] = True if job.trace == TraceStyle() else _TraceSpec(**colours)
    return fields


def _palette_field(palette: Palette | None) -> bool | dict[str, dict[str, str]]:
    """One palette as a job file writes it: inline, true for the colour model alone, false
    for the overlay."""
    if palette is None:
        return False
    return {paint: dict(tones) for paint, tones in palette.colours.items()} or True


def _cast(spec: _JobSpec, path: Path, root: yaml.Node | None) -> CastSettings | None:
    """A job's ``cast_shadows:``: none, the default gap, or gaps of its own (a pair's shades
    must be the job's)."""
    value = spec.cast_shadows
    if value is False:
        return None
    if value is True:
        return CastSettings()
    settings = CastSettings(value.depth_gap, tuple((p.front, p.back, p.depth_gap) for p in value.pairs))
    names = {s.name for s in spec.shades}
    unknown = settings.unknown_pair(names)
    if unknown is not None:
        i, name = unknown
        message = f"cast_shadows.pairs[{i}]: no shade named '{name}' (shades: {', '.join(sorted(names)) or 'none'})"
        raise InputError(message, path, _line_of(root, ("cast_shadows", "pairs", i)))
    in_front = settings.marking_in_front({s.name for s in spec.shades if s.marking})
    if in_front is not None:
        i, name = in_front
        message = f"cast_shadows.pairs[{i}]: '{name}' is a marking (marking: true) and casts nothing, so has no gap"
        raise InputError(message, path, _line_of(root, ("cast_shadows", "pairs", i)))
    return settings


def _trace(value: bool | _TraceSpec) -> TraceStyle | None:
    """A job's ``trace:``: ``true`` for the default lines, or their colours; ``None`` for none."""
    if value is False:
        return None
    if value is True:
        return TraceStyle()
    return TraceStyle(shadow=value.shadow, highlight=value.highlight, shown=value.shown)


def _tone_set(value: list[str] | dict[str, float], rim: _SunSpec | None = None) -> ToneSet:
    """A job's ``tones:``: names, or names and thresholds (:meth:`ToneSet.of`), with the rim
    tone of ``rim:``'s light."""
    light = Sun(rim.azimuth, rim.elevation) if rim is not None else None
    if isinstance(value, dict):
        return ToneSet.of(list(value), value, light)
    return ToneSet.of(value, None, light)


def _light_fields(light: Light) -> dict[str, Any]:
    if isinstance(light, Sun):
        return {"sun": _SunSpec(azimuth=light.azimuth, elevation=light.elevation)}
    return {"point": (light.x, light.y, light.z)}


def _variations_spec(job: Job) -> _VariationsSpec | list[_NamedLight]:
    """A job's sweep lights as ``variations:`` gives them: named lights as a list; unnamed
    point lights as ``point:``; unnamed suns as the azimuths and elevations they are every
    pairing of (as they were read)."""
    lights = job.variations
    named = [(name, light) for name, light in lights if name is not None]
    if len(named) == len(lights):
        return [_NamedLight(name=name, **_light_fields(light)) for name, light in named]
    if all(name is None and isinstance(light, PointLight) for name, light in lights):
        return _VariationsSpec(point=[(p.x, p.y, p.z) for _, p in lights if isinstance(p, PointLight)])
    suns = [light for name, light in lights if name is None and isinstance(light, Sun)]
    azimuths = list(dict.fromkeys(sun.azimuth for sun in suns))
    elevations = list(dict.fromkeys(sun.elevation for sun in suns))
    if len(suns) != len(lights) or [(s.azimuth, s.elevation) for s in suns] != [
        (a, e) for a in azimuths for e in elevations
    ]:
        raise InputError("the job's variations cannot be written as a job file's variations", job.source)
    return _VariationsSpec(sun=_SunAxes(azimuth=azimuths, elevation=elevations))


def _plain(value: Any) -> Any:
    """A dumped spec as YAML writes it plainly: tuples as lists, whole numbers as integers."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, float):
        return _number(value)
    return value


def _number(value: float) -> float | int:
    """A number as a person would write it, 135, not 135.0, and exactly (YAML writes a float's
    shortest repr, which reads back to the same float)."""
    return int(value) if value.is_integer() and abs(value) < 2**53 else value
