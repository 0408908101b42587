"""Parsers for the option values the commands share (X,Y pairs, lights, colours).

The library is imported inside the parsers, not here: the CLI loads numpy and
shapely only once a command runs, so ``--version`` and ``--help`` are instant.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from svgshade.constructions import CONSTRUCTIONS, DEFAULT_CONSTRUCTION, Construction
from svgshade.errors import InputError
from svgshade.paint import Paint

if TYPE_CHECKING:
    from svgshade.clicks import ClickAt
    from svgshade.colour import Palette
    from svgshade.drawing import Point
    from svgshade.io.budget import Limits
    from svgshade.light import Light
    from svgshade.shading.cast import CastSettings
    from svgshade.shading.tones import ToneSet


def numbers(text: str, count: int, what: str) -> tuple[float, ...]:
    """Parse ``count`` comma-separated finite numbers, or raise a usage error."""
    parts = [p.strip() for p in text.split(",")]
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != count or not all(math.isfinite(v) for v in values):
        example = ",".join(["10", "20", "300"][:count])
        raise typer.BadParameter(f"{what} is {count} numbers like {example}, got '{text}'")
    return values


def point(text: str) -> Point:
    x, y = numbers(text, 2, "a point")
    return (x, y)


def given_lights(light_texts: list[str] | None, sun_texts: list[str] | None) -> list[Light]:
    """The lights repeated ``--sun AZ,EL`` and ``--light X,Y,Z`` give: the suns, then the
    point lights (maybe none)."""
    from svgshade.light import PointLight, Sun

    found: list[Light] = []
    for text in sun_texts or ():
        try:
            found.append(Sun(*numbers(text, 2, "--sun")))
        except InputError as exc:
            raise typer.BadParameter(str(exc), param_hint="--sun") from None
    for text in light_texts or ():
        try:
            found.append(PointLight(*numbers(text, 3, "--light")))
        except InputError as exc:
            raise typer.BadParameter(str(exc), param_hint="--light") from None
    return found


def key_lights(light_texts: list[str] | None, sun_texts: list[str] | None) -> tuple[Light, ...]:
    """The key lights ``--sun AZ,EL`` and ``--light X,Y,Z`` give (:func:`given_lights`), at
    least one and at most :data:`~svgshade.light.MAX_KEY_LIGHTS`. The first is the one a
    shade's line follows."""
    from svgshade.light import MAX_KEY_LIGHTS

    if not light_texts and not sun_texts:
        raise typer.BadParameter("give a light: --sun AZ,EL or --light X,Y,Z", param_hint="--light/--sun")
    if len(light_texts or ()) + len(sun_texts or ()) > MAX_KEY_LIGHTS:
        raise typer.BadParameter(f"at most {MAX_KEY_LIGHTS} key lights", param_hint="--light/--sun")
    return tuple(given_lights(light_texts, sun_texts))


def construction(name: str, walk: bool) -> Construction:
    """The construction ``--construction NAME`` names, or ``walk`` for ``--walk`` (which
    only ``--construction walk`` or none may go with)."""
    chosen = next((known for known in CONSTRUCTIONS if known == name), None)
    if chosen is None:
        raise typer.BadParameter(f"is one of {', '.join(CONSTRUCTIONS)}, got '{name}'", param_hint="--construction")
    if walk and chosen not in ("walk", DEFAULT_CONSTRUCTION):
        raise typer.BadParameter(f"--walk is --construction walk, not {chosen}", param_hint="--walk")
    return "walk" if walk else chosen


def drag(text: str) -> tuple[Point, Point]:
    """Parse a shadow drag ``X1,Y1:X2,Y2``."""
    parts = text.split(":")
    if len(parts) != 2:
        raise typer.BadParameter(f"a shadow drag is X1,Y1:X2,Y2 like 200,170:200,215, got '{text}'")
    return point(parts[0]), point(parts[1])


def paint(color: str | None, opacity: float | None, hint: str, default: Paint) -> Paint:
    """A validated Paint, ``default``'s colour or opacity where one is not given; or a usage
    error naming the option ``hint``."""
    try:
        return Paint(default.color if color is None else color, default.opacity if opacity is None else opacity)
    except InputError as exc:
        raise typer.BadParameter(exc.message, param_hint=hint) from None


#: How a click is written on the command line (parsed by :func:`click`).
CLICK_METAVAR = "X,Y|area:N|id:NAME"


def clicks(flag: str, help: str) -> Any:
    """A repeatable option of clicks (``--seed``, ``--concave-seed``, ``--marking``)."""
    return typer.Option(flag, metavar=CLICK_METAVAR, help=help)


def click(text: str) -> ClickAt:
    """Parse a click: ``X,Y``, ``area:N`` for the point of area N (``svgshade areas``),
    ``area:N+M+...`` for those areas as one form, or ``id:NAME`` for the area the element of
    that id paints or encloses (returned as NAME); see :mod:`svgshade.clicks`."""
    from svgshade.clicks import named_click, read_click
    from svgshade.io.limits import MAX_COORDINATE

    try:
        named = named_click(text)
    except ValueError as exc:
        raise InputError(str(exc), "--seed") from None
    if named is None:
        point(text)  # the command line's own message for text that is no point
    try:
        return read_click(text, MAX_COORDINATE)
    except ValueError as exc:
        raise InputError(str(exc), "--seed") from None


def tones(names: str | None, thresholds: list[str] | None, rim: str | None = None) -> ToneSet:
    """The tones ``--tones a,b`` lists, with each ``--tone NAME=T``'s threshold, and the rim
    tone of ``--rim AZ,EL``."""
    from svgshade.light import Sun
    from svgshade.shading.tones import NO_TONES, ToneSet

    if not names and not thresholds and rim is None:
        return NO_TONES
    rim_light = None
    if rim is not None:
        try:
            rim_light = Sun(*numbers(rim, 2, "--rim"))
        except InputError as exc:
            raise typer.BadParameter(exc.message, param_hint="--rim") from None
    overrides: dict[str, float] = {}
    for setting in thresholds or ():
        name, _, value = setting.partition("=")
        try:
            overrides[name.strip()] = float(value)
        except ValueError:
            raise typer.BadParameter(f"a tone's threshold is NAME=T like shadow2=-0.4, got '{setting}'") from None
    try:
        return ToneSet.of(names or "", overrides, rim_light)
    except InputError as exc:
        raise typer.BadParameter(exc.message, param_hint="--tones/--tone") from None


def palette(mode: str | None, file: Path | None, overlay_asked: bool = False) -> Palette | None:
    """The palette ``--paint`` and ``--palette FILE`` ask for; ``None`` for the overlay. With
    no ``--paint``, the palette, unless an overlay colour or opacity was given
    (``overlay_asked``): a colour asked for is the colour wanted."""
    if mode is None:
        mode = "overlay" if overlay_asked and file is None else "palette"
    if mode not in ("overlay", "palette"):
        raise typer.BadParameter(f"is overlay or palette, got '{mode}'", param_hint="--paint")
    if file is not None:
        from svgshade.animation.job import load_palette

        return load_palette(file)
    if mode == "palette":
        from svgshade.colour import Palette

        return Palette()
    return None


def soft_edge(text: str, drawing: Path) -> float | None:
    """``--edge hard`` (``None``) or ``soft[=W]``: W user units, by default a hundredth of the
    diagonal of the drawing's viewBox (read when the edge is soft)."""
    kind, _, width = text.partition("=")
    if kind not in ("hard", "soft") or (kind == "hard" and width):
        raise typer.BadParameter(f"is hard or soft[=W], got '{text}'", param_hint="--edge")
    if kind == "hard":
        return None
    if width:
        value = numbers(width, 1, "--edge soft=W")[0]
        if value <= 0:
            raise typer.BadParameter(f"a soft edge is wider than 0, got {value:g}", param_hint="--edge")
        return value
    from svgshade.io.reader import read_svg

    _, _, w, h = read_svg(drawing).viewbox
    return ((w * w + h * h) ** 0.5) / 100.0


def cast(cast_shadows: bool, depth_gaps: list[str] | None) -> CastSettings | None:
    """``--cast-shadows`` with its ``--depth-gap SHARE`` and ``FRONT:BACK=SHARE`` (or the
    default gap), or none."""
    if not cast_shadows:
        if depth_gaps:
            raise typer.BadParameter("is a setting of --cast-shadows", param_hint="--depth-gap")
        return None
    from svgshade.shading.cast import DEPTH_GAP_SHARE, CastSettings

    share, pairs = DEPTH_GAP_SHARE, []
    for text in depth_gaps or []:
        pair, _, value = text.rpartition("=")
        gap = numbers(value, 1, "--depth-gap")[0]
        if not 0.0 <= gap <= 10.0:
            raise typer.BadParameter(f"a depth gap is a share from 0 to 10, got {gap:g}", param_hint="--depth-gap")
        if not pair:
            share = gap
            continue
        front, colon, back = pair.partition(":")
        if not (colon and front and back):
            raise typer.BadParameter(f"is SHARE or FRONT:BACK=SHARE, got '{text}'", param_hint="--depth-gap")
        pairs.append((front, back, gap))
    return CastSettings(share, tuple(pairs))


#: ``--limit NAME=N``, repeated: raises one of svgshade.io.budget.Limits (see the README).
LIMIT_HELP = (
    "Raise a limit on what a drawing may expand into, NAME=N: points, shape_points, elements, shapes, "
    "data_bytes, css_rules, marks, frames, file_bytes (as --max-bytes; see the README). Repeat for several."
)


#: ``--max-bytes N``, shared by every command that reads drawings.
MaxBytes = Annotated[int, typer.Option("--max-bytes", min=1, help="Refuse input files larger than this.")]
#: ``--limit NAME=N``, shared by every command that reads drawings (see :func:`limits`).
LimitSettings = Annotated[list[str] | None, typer.Option("--limit", metavar="NAME=N", help=LIMIT_HELP)]


def limits(settings: list[str] | None, max_bytes: int | None = None) -> Limits:
    """The limits with each ``NAME=N`` of ``--limit`` applied, and ``--max-bytes`` (the
    ``file_bytes`` limit's own option)."""
    from dataclasses import replace

    from svgshade.io.budget import DEFAULT_LIMITS

    chosen = DEFAULT_LIMITS if max_bytes is None else replace(DEFAULT_LIMITS, file_bytes=max_bytes)
    for setting in settings or ():
        chosen = chosen.raised(setting)
    return chosen
