"""What a click names, as the command line, a job's ``at:`` and the studio write it.

- ``X,Y`` (a job: ``[X, Y]``): a point in root user units;
- ``area:N``: the point of area N, as ``svgshade areas`` numbers them (an ``int`` here);
- ``area:N+M+...``: areas N, M, ... shaded as one form (an :class:`AreaUnion`);
- ``id:NAME``: the area the element of that id paints or encloses, or for a group every
  area it paints, as one form (a ``str`` here).

Only the text is read here; :func:`svgshade.geometry.catalog.placed` puts a click on a drawing.
This module imports nothing else of the package, so the job loader can use it.
"""

from __future__ import annotations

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
