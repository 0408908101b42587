"""Gradients compared by value: the same gradient under another id is the same paint.

A fill of ``url(#id)`` names an element; what is painted is that element's value:
its kind, geometry attributes, transform, spread and units, and its stops (offset,
colour, opacity), each inherited through ``href`` as SVG says. :func:`paint_value`
turns the reference into that value as a string, so propagation's colour check
(section 5.1) and the visible map compare gradients by what they paint.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import svgelements as se
from lxml import etree

from ..drawing import Shape
from .namespaces import SVG_NS, declared, href_of
from .transforms import readable_transform

_GEOMETRY = {
    "linearGradient": ("x1", "y1", "x2", "y2"),
    "radialGradient": ("cx", "cy", "r", "fx", "fy", "fr"),
}
_COMMON = ("gradientUnits", "gradientTransform", "spreadMethod")
#: href chains longer than this are cut (a loop, or a hostile file).
MAX_CHAIN = 32
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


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


_OFFSET = re.compile(rf"\s*({_NUMBER.pattern})(%?)\s*")


def _offset(raw: str | None) -> float:
    """A stop's offset in [0, 1]: a number or a percentage. Anything else is 0, as browsers
    and Inkscape take an offset they cannot read, and the value is clamped as SVG says."""
    match = _OFFSET.fullmatch(raw or "")
    if match is None:
        return 0.0
    value = float(match.group(1)) / (100 if match.group(2) else 1)
    return min(max(value, 0.0), 1.0)


def _stops(element: etree._Element) -> list[str]:
    stops = []
    for stop in element:
        if not isinstance(stop.tag, str) or etree.QName(stop).localname != "stop":
            continue
        value = _offset(stop.get("offset"))
        opacity = _number(declared(stop, "stop-opacity")) or "1"
        stops.append(f"{value:.6g} {_colour(declared(stop, 'stop-color'))} {opacity}")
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
        href = href_of(element)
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


# --------------------------------------------------------------------------- tone gradients

#: A gradient's geometry where the file gives none, in ``objectBoundingBox`` units (SVG's
#: defaults; ``fx``, ``fy`` default to ``cx``, ``cy``).
_DEFAULTS = {
    "linearGradient": {"x1": 0.0, "y1": 0.0, "x2": 1.0, "y2": 0.0},
    "radialGradient": {"cx": 0.5, "cy": 0.5, "r": 0.5, "fr": 0.0},
}
#: A stop at or above this opacity is opaque.
OPAQUE_STOP = 0.999
#: A gradient's placement whose determinant is below this flattens it: it is not placed.
SINGULAR = 1e-12
#: A gradient stop: its offset (0-1), its colour (``#rrggbb``) and its opacity as written.
Stop = tuple[float, str, str]
#: An affine map as SVG writes it, (a, b, c, d, e, f), and a box (x0, y0, x1, y1).
Affine = tuple[float, float, float, float, float, float]
Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class PlacedGradient:
    """A gradient as a paint value gives it (:func:`paint_value`), placed in root user units:
    ``geometry`` its coordinates (``x1`` ... or ``cx`` ...) in the gradient's own space,
    ``matrix`` (a, b, c, d, e, f) from that space to root user units (the shape's transforms,
    its box for ``objectBoundingBox`` units, and the gradient's own transform), ``spread`` its
    ``spreadMethod`` and ``stops`` its stops. So a shade's piece over a gradient-filled shape
    is painted with the same gradient in other colours, lying where the shape's own lies."""

    kind: str
    geometry: tuple[tuple[str, float], ...]
    matrix: Affine
    spread: str | None
    stops: tuple[Stop, ...]

    @classmethod
    def of(cls, value: str, space: Affine, box: Box) -> PlacedGradient | None:
        """The gradient of paint ``value`` filling a shape whose own user space maps to root
        user units by ``space`` and whose box there is ``box``; ``None`` for a value that is no
        gradient, or one this cannot place (a percentage in user space units, a number or a
        transform that cannot be read, a transform that flattens the gradient to a line)."""
        try:
            placed = cls._read(value, space, box)
        except Exception:  # svgelements raises bare errors on an odd transform (an IndexError)
            return None  # a broken or hostile file's value: no renderer places it either
        if placed is None:
            return None
        a, b, c, d, e, f = placed.matrix
        numbers = [a, b, c, d, e, f, *(v for _, v in placed.geometry)]
        if not all(math.isfinite(v) for v in numbers) or abs(a * d - b * c) < SINGULAR:
            return None
        return placed

    @classmethod
    def filling(cls, shape: Shape) -> PlacedGradient | None:
        """The gradient ``shape`` is filled with, placed (:meth:`of`); ``None`` for a flat fill,
        none, or a gradient whose placement was not read."""
        space = shape.paint_space
        return cls.of(shape.fill, space.matrix, space.box) if space is not None and shape.fill else None

    @classmethod
    def _read(cls, value: str, space: Affine, box: Box) -> PlacedGradient | None:
        """:meth:`of`'s reading, raising on what cannot be read."""
        read = _fields(value)
        if read is None:
            return None
        kind, fields = read
        by_box = fields.get("gradientUnits", "objectBoundingBox") != "userSpaceOnUse"
        geometry = dict(_DEFAULTS[kind])
        for name in _GEOMETRY[kind]:
            given = fields.get(name)
            if given is None:
                continue
            if given.endswith("%"):
                if not by_box:
                    return None  # a share of the viewport: not placed here
                geometry[name] = float(given[:-1]) / 100.0
            else:
                geometry[name] = float(given)
        if kind == "radialGradient":
            geometry.setdefault("fx", geometry["cx"])
            geometry.setdefault("fy", geometry["cy"])
        matrix = _matrix(space)
        if by_box:
            x0, y0, x1, y1 = box
            if x1 <= x0 or y1 <= y0:
                return None  # a box of no area paints nothing with its gradient
            matrix = matrix @ np.array([[x1 - x0, 0.0, x0], [0.0, y1 - y0, y0], [0.0, 0.0, 1.0]])
        if fields.get("gradientTransform") and readable_transform(fields["gradientTransform"]):
            own = se.Matrix(fields["gradientTransform"])
            matrix = matrix @ _matrix((own.a, own.b, own.c, own.d, own.e, own.f))
        stops = tuple(_stop(text) for text in fields.get("stops", "").split(",") if text)
        a, c, e, b, d, f = (float(v) for v in matrix[:2].ravel())
        return cls(kind, tuple(sorted(geometry.items())), (a, b, c, d, e, f), fields.get("spreadMethod"), stops)

    @property
    def opaque(self) -> bool:
        """Whether every stop is opaque (what a tone painted opaque over it may take)."""
        return all(_opaque(opacity) for _, _, opacity in self.stops)

    def opacity_at(self, points: np.ndarray) -> np.ndarray:
        """The stops' opacity the gradient paints at ``points`` (n, 2; root user units), (n,):
        each point's place along the gradient (0 at its start, 1 at its end; through its
        ``spreadMethod`` past them) and the stops' opacities interpolated there, as SVG paints."""
        if not self.stops:
            return np.zeros(len(points))  # SVG: a gradient without stops paints nothing
        geometry = dict(self.geometry)
        with np.errstate(all="ignore"):  # a hostile file's huge numbers: a place that is no number is 0
            inverse = np.linalg.inv(_matrix(self.matrix))
            own = points @ inverse[:2, :2].T + inverse[:2, 2]  # in the gradient's own space
            if self.kind == "linearGradient":
                start = np.array([geometry["x1"], geometry["y1"]])
                run = np.array([geometry["x2"], geometry["y2"]]) - start
                length = float(run @ run)
                place = (own - start) @ run / length if length > 0 else np.ones(len(own))
            else:
                place = _conical_place(own, geometry)
            place = np.where(np.isfinite(place), place, 0.0)
        if self.spread == "reflect":
            place = 1.0 - np.abs(np.mod(place, 2.0) - 1.0)
        elif self.spread == "repeat":
            place = np.mod(place, 1.0)
        # Offsets never fall back (SVG takes each as at least the one before).
        offsets = np.maximum.accumulate([offset for offset, _, _ in self.stops])
        return np.interp(place, offsets, [_opacity(opacity) for _, _, opacity in self.stops])

    def element(self, element_id: str, tone: str, colours: Sequence[str]) -> etree._Element:
        """The gradient as an SVG element of id ``element_id``, its stops in ``colours`` (one a
        stop, in order), each recording the ``tone`` and the colour it was painted from
        (``data-tone``, ``data-paint``: what ``svgshade recolor`` repaints)."""
        attributes = {"id": element_id, "gradientUnits": "userSpaceOnUse"}
        attributes |= {name: f"{value:.6g}" for name, value in self.geometry if name != "fr" or value}
        attributes["gradientTransform"] = "matrix({})".format(" ".join(f"{v:.6g}" for v in self.matrix))
        if self.spread:
            attributes["spreadMethod"] = self.spread
        gradient = etree.Element(f"{{{SVG_NS}}}{self.kind}", attributes)
        for (offset, base, opacity), colour in zip(self.stops, colours, strict=True):
            etree.SubElement(
                gradient,
                f"{{{SVG_NS}}}stop",
                {
                    "offset": f"{offset:.6g}",
                    "style": f"stop-color:{colour};stop-opacity:{opacity}",
                    "data-tone": tone,
                    "data-paint": base,
                },
            )
        return gradient


def _conical_place(points: np.ndarray, geometry: dict[str, float]) -> np.ndarray:
    """Each point's place (n,) along a radial gradient, in its own space: the largest ``t`` whose
    circle (centre ``f + t (c - f)``, radius ``fr + t (r - fr)``) passes through the point, as
    SVG 2 paints a two-point conical gradient; 0 where none does."""
    focus = np.array([geometry["fx"], geometry["fy"]])
    toward = np.array([geometry["cx"], geometry["cy"]]) - focus
    fr = geometry.get("fr", 0.0)
    grows = geometry["r"] - fr
    q = points - focus
    quadratic = float(toward @ toward) - grows * grows
    half_linear = q @ toward + fr * grows
    constant = (q * q).sum(axis=1) - fr * fr
    if abs(quadratic) < 1e-12:  # the focus on the circle: one root
        with np.errstate(divide="ignore", invalid="ignore"):
            place = np.where(half_linear != 0, constant / (2.0 * half_linear), 0.0)
    else:
        root = np.sqrt(np.maximum(half_linear * half_linear - quadratic * constant, 0.0))
        place = np.maximum((half_linear + root) / quadratic, (half_linear - root) / quadratic)
    return np.where(fr + place * grows >= 0, place, 0.0)


@functools.lru_cache(maxsize=4096)  # asked of every shape's fill, a few times each; paints repeat
def stops_opaque(value: str) -> bool:
    """Whether paint ``value`` (:func:`paint_value`'s, or a flat colour) is opaque wherever it
    paints: a flat colour, or a gradient whose every stop is opaque. A gradient that fades (a
    blush, a glow, Fluent's and Noto's shading layers: a colour to transparent) is not."""
    read = _fields(value)
    stops = read[1].get("stops", "") if read is not None else ""
    return all(_opaque(text.rsplit(" ", 1)[-1]) for text in stops.split(",") if text)


@functools.lru_cache(maxsize=4096)  # asked of the paints of pieces that meet, a few times each
def opaque_stop_colours(value: str) -> tuple[str, ...]:
    """The colours ('#rrggbb') of the stops of gradient paint ``value`` (:func:`paint_value`'s),
    in order, when every stop is opaque; none for a flat paint or a gradient that fades."""
    read = _fields(value)
    texts = [t for t in (read[1].get("stops", "") if read is not None else "").split(",") if t]
    stops = [_stop(t) for t in texts if t.count(" ") == 2]
    if not stops or len(stops) < len(texts) or not all(_opaque(opacity) for _, _, opacity in stops):
        return ()
    return tuple(colour for _, colour, _ in stops)


def _fields(value: str) -> tuple[str, dict[str, str]] | None:
    """A gradient's paint value (:func:`paint_value`'s) as its kind and its fields by name
    (``cx``, ``gradientTransform``, ``stops``, ...), each as written; ``None`` for a flat paint."""
    kind, bracket, rest = value.partition("(")
    if not bracket or kind not in _GEOMETRY or not rest.endswith(")"):
        return None
    return kind, dict(part.partition("=")[::2] for part in rest[:-1].split(";"))


def _opaque(opacity: str) -> bool:
    """Whether a stop's opacity, as written, is opaque (:data:`OPAQUE_STOP`)."""
    return _opacity(opacity) >= OPAQUE_STOP


def _matrix(m: Affine) -> np.ndarray:
    a, b, c, d, e, f = m
    return np.array([[a, c, e], [b, d, f], [0.0, 0.0, 1.0]])


def _stop(text: str) -> Stop:
    offset, colour, opacity = text.split(" ")
    return float(offset), colour, opacity


def _opacity(text: str) -> float:
    try:
        return float(text[:-1]) / 100.0 if text.endswith("%") else float(text)
    except ValueError:
        return 1.0
