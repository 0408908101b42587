"""One budget for everything a drawing expands into, checked before anything expands it.

A few kilobytes of SVG can clone themselves into billions of points through ``<use>``,
carry a megabyte ``data:`` image cloned a thousand times, or hold a million empty
groups. The reader's libraries (svgelements, GEOS) would then run for minutes or until
memory runs out. So the raw tree is costed first, following references exactly as the
reader does, and refused at once with the figure and its limit:

* ``<use>`` as svgelements inlines it: its ``href`` (or, without one, ``xlink:href``)
  names the element whose id is the reference *without its first character*, whatever
  that character is, at any depth, each clone counted in full;
* ``clip-path`` and ``mask`` as :mod:`svgshade.io.clips` reads them: once for every shape
  they clip;
* points (numbers in path data, halved; a few for each basic shape), elements, drawn
  shapes, the bytes of ``data:`` URIs and the rules of ``<style>`` sheets.

Then, while reading: flattened points in all and in any one shape, the marks in the
``svgshade`` layer, and a job's frames (files, or layers of one file). Every limit is in
:class:`Limits`, documented in the README, and can be raised with ``--limit NAME=N``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, fields, replace
from os import PathLike

from lxml import etree

from ..errors import InputError
from .limits import DEFAULT_MAX_BYTES
from .namespaces import href_of, use_target

#: Where the drawing came from, for errors.
Source = str | PathLike[str] | None

_NUMBER = re.compile(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_BASIC = frozenset({"rect", "circle", "ellipse", "line"})
_DRAWN = _BASIC | {"path", "polyline", "polygon"}
#: The drawn shapes' tags as lxml's ``iter`` finds them, in any namespace or none.
_DRAWN_TAGS = tuple(sorted({f"{{*}}{name}" for name in _DRAWN} | _DRAWN))
_CLIP_URL = re.compile(r"url\(\s*['\"]?#([^)'\"\s]+)")


#: A limit raised past this is a mistake (a drawing of 10^12 shapes could not be read).
MAX_LIMIT = 10**12
#: A limit's number in more characters than this is refused unread.
MAX_LIMIT_CHARS = 24


@dataclass(frozen=True)
class Limits:
    """How much a drawing may expand into. Each can be raised (``--limit NAME=N``)."""

    points: int = 5_000_000  # flattened points, counting what <use> and clips clone
    shape_points: int = 500_000  # flattened points in any one shape (GEOS on a self-crossing one)
    elements: int = 250_000  # elements, counting what <use> clones
    shapes: int = 50_000  # drawn shapes, counting what <use> clones
    data_bytes: int = 64 * 1024 * 1024  # bytes of data: URIs, counting what <use> clones
    css_rules: int = 10_000  # rules in <style> sheets
    marks: int = 1_000  # clicks drawn in the svgshade layer
    frames: int = 1_000  # frames of a job: frame files, or frame layers of one file
    file_bytes: int = DEFAULT_MAX_BYTES  # bytes of one input file (unpacked, for .svgz): --max-bytes

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))

    def raised(self, setting: str) -> Limits:
        """These limits with one changed: ``setting`` is ``NAME=N``."""
        name, _, number = setting.partition("=")
        name = name.strip().replace("-", "_")
        if name not in self.names():
            raise InputError(f"no limit named '{name}' (limits: {', '.join(self.names())})", "--limit")
        text = number.strip()
        try:
            figure = float(text) if len(text) <= MAX_LIMIT_CHARS else math.nan
        except ValueError:
            figure = math.nan
        if not math.isfinite(figure) or figure != int(figure):
            raise InputError(f"a limit is a whole number, got '{text[:MAX_LIMIT_CHARS]}'", "--limit")
        value = int(figure)
        if not 1 <= value <= MAX_LIMIT:
            raise InputError(f"a limit is from 1 to {MAX_LIMIT:.0e}, got {value:g}", "--limit")
        return replace(self, **{name: value})

    def refuse(
        self,
        name: str,
        figure: int,
        what: str,
        source: Source,
        line: int | None = None,
        problem: str = "the drawing is too complex",
    ) -> InputError:
        """The error for a figure over limit ``name``."""
        limit = getattr(self, name)
        return InputError(
            f"{problem}: {figure:,} {what}, over the limit of {limit:,} (raise it with --limit {name}=N)",
            source,
            line,
        )


DEFAULT_LIMITS = Limits()


@dataclass(frozen=True)
class Cost:
    """What a subtree expands into (see the module docstring)."""

    points: int = 0
    elements: int = 0
    shapes: int = 0
    data_bytes: int = 0

    def __add__(self, other: Cost) -> Cost:
        return Cost(
            self.points + other.points,
            self.elements + other.elements,
            self.shapes + other.shapes,
            self.data_bytes + other.data_bytes,
        )


#: No cost: a subtree being costed, while it is (a reference back into it adds nothing).
_NOTHING = Cost()

_COUNTED = (
    ("points", "points (counting what <use> and clips clone)"),
    ("elements", "elements (counting what <use> clones)"),
    ("shapes", "shapes (counting what <use> clones)"),
    ("data_bytes", "bytes of data: URIs (counting what <use> clones)"),
)


def check_tree(root: etree._Element, limits: Limits, source: Source) -> Cost:
    """Cost the raw tree and refuse it at once when it is over any limit; return the cost."""
    rules = sum((e.text or "").count("{") for e in root.iter("{*}style", "style"))
    if rules > limits.css_rules:
        raise limits.refuse("css_rules", rules, "CSS rules", source)
    # The elements as written, before any is costed: a tree of 300,000 empty groups is
    # refused on its count alone, without costing each subtree in Python.
    written = sum(1 for _ in root.iter(etree.Element))
    if written > limits.elements:
        raise limits.refuse("elements", written, "elements", source)
    # So are the drawn shapes as written (what <use> clones only adds to them): 60,000 circles
    # are refused on their count, before each is costed.
    drawn = sum(1 for _ in root.iter(*_DRAWN_TAGS))
    if drawn > limits.shapes:
        raise limits.refuse("shapes", drawn, "shapes", source)
    try:
        cost = _Costing(root, limits, source).of(root)
    except RecursionError:
        raise InputError(
            "cannot read the SVG: a <use> refers to itself, or references nest too deeply", source
        ) from None
    for name, what in _COUNTED:
        figure = getattr(cost, name)
        if figure > getattr(limits, name):
            raise limits.refuse(name, figure, what, source)
    return cost


class _Costing:
    """The cost of each element's subtree, each referenced subtree costed once (``memo``)."""

    def __init__(self, root: etree._Element, limits: Limits, source: Source) -> None:
        self.by_id = {str(e.get("id")): e for e in root.iter(etree.Element) if e.get("id") is not None}
        # Keyed by the element itself, which keeps its proxy alive: lxml makes a new Python
        # object for a node each time one is asked for, so an id() of a child no longer held
        # is soon another element's, and its cost would be taken for that one's.
        self.memo: dict[etree._Element, Cost] = {}
        self.limits, self.source = limits, source
        self.caps = tuple(getattr(limits, name) for name, _ in _COUNTED)  # read once, asked per element

    def of(self, element: etree._Element) -> Cost:
        key = element
        known = self.memo.get(key)
        if known is not None:
            return known
        self.memo[key] = _NOTHING  # a reference cycle adds nothing more (the reader refuses it)
        tag = element.tag
        name = tag[tag.rfind("}") + 1 :] if isinstance(tag, str) else ""
        points, elements, shapes, data_bytes = self._own(element, name)
        # Summed as plain integers: a drawing of 300,000 elements is costed element by element.
        for child in element:
            if isinstance(child.tag, str):
                cost = self.of(child)
                points += cost.points
                elements += cost.elements
                shapes += cost.shapes
                data_bytes += cost.data_bytes
        target = self._used(element) if name == "use" else None
        if target is not None:
            cost = self.of(target)
            points, elements = points + cost.points, elements + cost.elements
            shapes, data_bytes = shapes + cost.shapes, data_bytes + cost.data_bytes
        for clip in self._clips(element):
            points += self.of(clip).points * max(shapes, 1)
        total = Cost(points, elements, shapes, data_bytes)
        if points > self.caps[0] or elements > self.caps[1] or shapes > self.caps[2] or data_bytes > self.caps[3]:
            self._check_early(total)
        self.memo[key] = total
        return total

    def _own(self, element: etree._Element, name: str) -> tuple[int, int, int, int]:
        """The element's own (points, elements, shapes, data bytes)."""
        data = element.get("d") or element.get("points")
        points = len(_NUMBER.findall(data.encode())) // 2 + 1 if data else (8 if name in _BASIC else 0)
        if points > self.limits.shape_points:  # before svgelements spends minutes on it
            raise self.limits.refuse("shape_points", points, "points in one shape", self.source, element.sourceline)
        href = href_of(element)
        data_bytes = len(href) if href and href.lstrip().startswith("data:") else 0
        return points, 1, 1 if name in _DRAWN else 0, data_bytes

    def _used(self, element: etree._Element) -> etree._Element | None:
        """What a ``<use>`` clones, found as svgelements finds it."""
        target = use_target(element)
        return None if target is None else self.by_id.get(target)

    def _clips(self, element: etree._Element) -> list[etree._Element]:
        """The clip paths and masks of ``element``, from its attributes or its style."""
        raw = element.get("style") or ""
        if element.get("clip-path") is None and element.get("mask") is None and "url(" not in raw:
            return []
        style = {
            key.strip(): value for key, _, value in (p.partition(":") for p in (element.get("style") or "").split(";"))
        }
        found = []
        for attribute in ("clip-path", "mask"):
            for name in _CLIP_URL.findall((element.get(attribute) or "") + " " + style.get(attribute, "")):
                target = self.by_id.get(name)
                if target is not None and target is not element:
                    found.append(target)
        return found

    def _check_early(self, cost: Cost) -> None:
        """Stop costing as soon as any figure passes its limit (a bomb's cost is astronomical)."""
        for name, what in _COUNTED:
            if getattr(cost, name) > getattr(self.limits, name):
                raise self.limits.refuse(name, getattr(cost, name), what, self.source)
