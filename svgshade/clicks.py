"""What a click names, as the command line, a job's ``at:`` and the studio write it.

- ``X,Y`` (a job: ``[X, Y]``): a point in root user units;
- ``area:N``: the point of area N, as ``svgshade areas`` numbers them (an ``int`` here);
- ``area:N+M+...``: areas N, M, ... shaded as one form (an :class:`AreaUnion`);
- ``id:NAME``: the area the element of that id paints or encloses, or for a group every
  area it paints, as one form (a ``str`` here).

:func:`read_click` is the one parser of a click's text, for the command line, the job file,
the sweep and the Inkscape extension (which passes its clicks to the command line). Only the
text is read here; :func:`svgshade.geometry.catalog.placed` puts a click on a drawing.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .drawing import Point

# Each is matched whole (fullmatch: "$" would also match before a final newline).
#: An ``area:N`` click.
AREA_CLICK = re.compile(r"area:(\d+)")
#: An ``area:N+M+...`` click.
AREA_UNION_CLICK = re.compile(r"area:(\d+(?:\+\d+)+)")
#: An area number of more digits than this names no area of any drawing.
MAX_AREA_DIGITS = 9
#: An ``id:NAME`` click (no white space in NAME: an XML id has none).
ELEMENT_CLICK = re.compile(r"id:(\S+)")


@dataclass(frozen=True)
class AreaUnion:
    """An ``area:N+M+...`` click: the numbers of the areas (as ``svgshade areas`` numbers
    them, from 1) an artist means as one form, in the order given."""

    numbers: tuple[int, ...]

    def __str__(self) -> str:
        return "area:" + "+".join(str(n) for n in self.numbers)


#: Where a click is: a point, an area's number, a union of areas, or an element's id.
ClickAt = Point | int | AreaUnion | str


def named_click(text: str) -> int | AreaUnion | str | None:
    """The click ``text`` names by area or id (see the module docstring), or ``None`` when
    it is none of those (it may be a point). ``ValueError`` for an area number too long."""
    text = text.strip()
    union = AREA_UNION_CLICK.fullmatch(text)
    if union:
        return AreaUnion(tuple(_number(n) for n in union.group(1).split("+")))
    area = AREA_CLICK.fullmatch(text)
    if area:
        return _number(area.group(1))
    element = ELEMENT_CLICK.fullmatch(text)
    return element.group(1) if element else None


def read_click(text: str, max_coordinate: float) -> ClickAt:
    """The click ``text`` names: ``X,Y`` (two finite numbers within ``max_coordinate`` of 0),
    ``area:N`` (N from 1), ``area:N+M+...`` or ``id:NAME``. ``ValueError`` says what is wrong."""
    named = named_click(text)
    if named is not None:
        if (isinstance(named, int) and named < 1) or (isinstance(named, AreaUnion) and min(named.numbers) < 1):
            raise ValueError(f"areas are numbered from 1 (see svgshade areas), got '{text.strip()}'")
        return named
    return read_point(text, max_coordinate)


def read_point(text: str, max_coordinate: float) -> Point:
    """A point ``X,Y``: two finite numbers within ``max_coordinate`` of 0."""
    parts = text.split(",")
    try:
        x, y = (float(p) for p in parts) if len(parts) == 2 else (math.nan, math.nan)
    except ValueError:
        x = y = math.nan
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"a click is X,Y like 120,80, area:N, area:N+M or id:NAME, got '{text.strip()}'")
    point_check((x, y), max_coordinate)
    return (x, y)


def point_check(point: Point, max_coordinate: float) -> None:
    """``ValueError`` when a point lies beyond ``max_coordinate``: no drawing is that large."""
    if max(abs(point[0]), abs(point[1])) > max_coordinate:
        raise ValueError(f"a coordinate beyond {max_coordinate:g}: no drawing is that large")


def _number(digits: str) -> int:
    """An area's number, refused unread past :data:`MAX_AREA_DIGITS` digits (Python refuses
    to read an integer of over 4300, and no drawing has a billion areas)."""
    if len(digits) > MAX_AREA_DIGITS:
        raise ValueError(f"area:{digits[:12]}...: no drawing has that many areas (see svgshade areas)")
    return int(digits)


def click_text(at: int | AreaUnion | str) -> str:
    """A named click written back as :func:`named_click` reads it."""
    if isinstance(at, int):
        return f"area:{at}"
    if isinstance(at, AreaUnion):
        return str(at)
    return f"id:{at}"
