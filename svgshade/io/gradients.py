"""Gradients compared by value: the same gradient under another id is the same paint.

A fill of ``url(#id)`` names an element; what is painted is that element's value:
its kind, geometry attributes, transform, spread and units, and its stops (offset,
colour, opacity), each inherited through ``href`` as SVG says. :func:`paint_value`
turns the reference into that value as a string, so propagation's colour check
(section 5.1) and the visible map compare gradients by what they paint.
"""

from __future__ import annotations

import re

import svgelements as se
from lxml import etree

from .namespaces import XLINK_NS

_GEOMETRY = {
    "linearGradient": ("x1", "y1", "x2", "y2"),
    "radialGradient": ("cx", "cy", "r", "fx", "fy", "fr"),
}
_COMMON = ("gradientUnits", "gradientTransform", "spreadMethod")
_HREFS = ("href", f"{{{XLINK_NS}}}href")
#: href chains longer than this are cut (a loop, or a hostile file).
MAX_CHAIN = 32
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _style(element: etree._Element, name: str) -> str | None:
    """A presentation value from the style attribute, else the attribute itself."""
    for part in (element.get("style") or "").split(";"):
        key, _, value = part.partition(":")
        if key.strip() == name:
            return value.strip()
    return element.get(name)


def _colour(raw: str | None) -> str:
    if raw is None:
        return "#000000"
    try:
        color = se.Color(raw)
    except (ValueError, TypeError):
        return raw.strip().lower()
    return "none" if color.value is None else str(color.hexrgb).lower()


def _number(raw: str | None) -> str:
    """Numbers rounded to 6 significant digits, so 0.5 and .50 agree."""
    if raw is None:
        return ""
    return _NUMBER.sub(lambda m: f"{float(m.group(0)):.6g}", raw.strip())


def _stops(element: etree._Element) -> list[str]:
    stops = []
    for stop in element:
        if not isinstance(stop.tag, str) or etree.QName(stop).localname != "stop":
            continue
        offset = (stop.get("offset") or "0").strip()
        value = float(offset[:-1]) / 100 if offset.endswith("%") else float(_number(offset) or 0)
        opacity = _number(_style(stop, "stop-opacity")) or "1"
        stops.append(f"{value:.6g} {_colour(_style(stop, 'stop-color'))} {opacity}")
    return stops


def paint_value(reference: str, by_id: dict[str, etree._Element]) -> str:
    """The value of a ``url(#id)`` paint, or the reference itself when it names no gradient."""
    target = by_id.get(reference.strip()[len("url(#") : -1])
    if target is None or etree.QName(target).localname not in _GEOMETRY:
        return reference
    kind = etree.QName(target).localname
    values: dict[str, str] = {}
    stops: list[str] = []
    element: etree._Element | None = target
    for _ in range(MAX_CHAIN):  # the referencing gradient wins; stops come from the first that has them
        if element is None:
            break
        for name in _GEOMETRY.get(etree.QName(element).localname, ()) + _COMMON:
            if name not in values and element.get(name) is not None:
                values[name] = _number(element.get(name)) if name != "gradientUnits" else str(element.get(name))
        if not stops:
            stops = _stops(element)
        href = next((element.get(h) for h in _HREFS if element.get(h)), "") or ""
        element = by_id.get(href[1:]) if href.startswith("#") else None
    attributes = ";".join(f"{name}={values[name]}" for name in sorted(values))
    return f"{kind}({attributes};stops={','.join(stops)})"


def paint_family(paint: str | None) -> str | None:
    """A paint without a gradient's placement: its kind and stops only.

    A gradient in user space moves with the shape it fills (Kenney's arms carry
    their own ``gradientTransform``), so frame to frame the same arm's paint value
    differs in its geometry. Area correspondence compares paints by family; the
    paper's exact colour check still compares whole values.
    """
    if paint is None:
        return None
    kind, bracket, rest = paint.partition("(")
    start = rest.find("stops=")
    if not bracket or kind not in _GEOMETRY or start < 0:
        return paint
    return f"{kind}({rest[start:]}"
