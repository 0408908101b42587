"""Write shades into a copy of the user's SVG, as a new Inkscape layer of cubic Beziers.

The output keeps every original element, attribute, namespace and id; it adds
(or, on a rerun, replaces) one layer ``<g id="svgshade-shading"
inkscape:label="Shading">`` on top, holding one
``<path class="svgshade-shade" data-name="NAME">`` per shade and one
``<path class="svgshade-shadow" data-name="NAME">`` per shadow. Layers of
invisible lines are hidden. Files are written atomically and never over an input.
"""

from __future__ import annotations

import copy
import dataclasses
import gzip
import math
import re
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Literal, Protocol

import numpy as np
import shapely
from lxml import etree
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from ..colour import PAGE, Glaze
from ..drawing import Drawing
from ..labels import same_label
from ..paint import SHADE_PAINT, SHADOW_PAINT, Paint, TraceStyle, tone_paint
from .clips import placement
from .files import atomic_write
from .gradients import PlacedGradient
from .layers import (
    DEFAULT_INVISIBLE_LAYER,
    GROUPMODE,
    LABEL,
    MARKS_LAYER,
    SHADING_LAYER_ID,
    SHADING_LAYER_LABEL,
    SHADING_MARKER,
    detach,
    hide,
    is_shading_layer,
    layer_label,
)
from .namespaces import INKSCAPE_NS, SVG_NS, XINCLUDE_NS
from .splice import serialized

#: A ring vertex turning more than this (degrees) is drawn as a corner.
CORNER_DEGREES = 40.0
#: Path data keeps about this share of the drawing's diagonal (as a power of ten).
DIAGONAL_DIGITS = 5


def decimals_for(drawing: Drawing) -> int:
    """Decimals for path data: about 1/10000 of the drawing's diagonal, however small the
    drawing (at 1e-14 scale, 8 decimals would write every shade as nothing)."""
    diag = math.hypot(drawing.viewbox[2], drawing.viewbox[3]) or 1.0
    return int(min(max(DIAGONAL_DIGITS - math.ceil(math.log10(diag)), 1), MAX_DECIMALS))


#: Enough for a drawing down to 1e-30 units across; the reader refuses smaller ones.
MAX_DECIMALS = 40


def simplify_for(drawing: Drawing) -> float:
    """How far (user units) written outlines may be simplified: a quarter of the flattening tolerance."""
    return drawing.tolerance / 4.0


#: In numbers printed with a fixed count of decimals: the trailing zeros (and a point left
#: bare), and a negative zero once they are gone. Numbers are followed by "," or " ".
_TRAILING_ZEROS = re.compile(r"\.?0+(?=[ ,]|$)")
_NEGATIVE_ZERO = re.compile(r"-0(?=[ ,]|$)")


def _printed(template: str, numbers: list[float], decimals: int) -> str:
    """``template`` with each ``%f`` filled from ``numbers``, each number with at most
    ``decimals`` decimals and no trailing zeros ("1.5", "2", "0"), in one printf call and two
    regular expressions: several times quicker than formatting the numbers one by one."""
    text = template.replace("%f", f"%.{decimals}f") % tuple(numbers)
    return _NEGATIVE_ZERO.sub("0", _TRAILING_ZEROS.sub("", text))


def ring_to_beziers(ring: np.ndarray, decimals: int) -> str:
    """Path data for a closed ring (n, 2) as cubic Beziers through every vertex.

    Smooth vertices get the tangent of their neighbours (Catmull-Rom, each side
    weighted by its length, and scaled by each segment's own length, so uneven
    spacing does not overshoot);
    vertices that turn by more than :data:`CORNER_DEGREES` stay corners.
    """
    pts = np.asarray(ring, dtype=float)
    if len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    n = len(pts)
    if n < 3:
        return ""
    nxt = np.roll(pts, -1, axis=0)
    prv = np.roll(pts, 1, axis=0)
    out_dir = nxt - pts
    in_dir = pts - prv
    seg_len = np.hypot(*out_dir.T)

    def unit(v: np.ndarray) -> np.ndarray:
        norm = np.hypot(*v.T)[:, None]
        return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)

    u_out, u_in = unit(out_dir), unit(in_dir)
    cos_turn = np.clip((u_out * u_in).sum(axis=1), -1.0, 1.0)
    corner = cos_turn < math.cos(math.radians(CORNER_DEGREES))
    # Each side's direction weighted by its own length: beside a long straight stretch (an
    # outline's edge a shade is clipped to) the tangent follows the stretch, so the curve
    # through a short turn does not bow the long edge out past the outline.
    smooth_tangent = unit(u_in * np.roll(seg_len, 1)[:, None] + u_out * seg_len[:, None])
    leave = np.where(corner[:, None], u_out, smooth_tangent)  # tangent leaving vertex i
    arrive = np.where(corner[:, None], u_in, smooth_tangent)  # tangent arriving at vertex i
    c1 = pts + leave * (seg_len / 3.0)[:, None]
    c2 = nxt - np.roll(arrive, -1, axis=0) * (seg_len / 3.0)[:, None]
    numbers = [*pts[0].tolist(), *np.hstack([c1, c2, nxt]).ravel().tolist()]
    return _printed(" ".join(["M%f,%f", *["C%f,%f %f,%f %f,%f"] * n, "Z"]), numbers, decimals)


def geometry_to_path_data(geometry: BaseGeometry, decimals: int = 3, simplify: float = 0.0) -> str:
    """SVG path data (cubic Beziers, holes wound against their outline) for a shapely (Multi)Polygon.

    ``simplify`` (user units) first drops vertices that lie within that
    distance of the outline through their neighbours: far below a pixel, it
    makes files several times smaller.
    """
    if simplify > 0:
        geometry = geometry.simplify(simplify, preserve_topology=True)
    rings = [ring_to_beziers(ring, decimals) for ring in _rings(geometry)]
    return " ".join(r for r in rings if r)


def outline_path_data(geometry: BaseGeometry, decimals: int = 2) -> str:
    """SVG path data of a shapely (Multi)Polygon as its straight outline (holes wound against it):
    no curve fitting and no simplifying, for a live preview that must be quick (the studio
    relights on every pointer move): an order of magnitude quicker than
    :func:`geometry_to_path_data`, and the two differ by well under a pixel."""
    rings: list[str] = []
    for ring in _rings(geometry):
        points = ring[:-1]
        if len(points) >= 3:
            # printf-style in one call: several times quicker than a str() a number.
            # After M, further pairs are lines: "M x y x y ... Z".
            numbers = (np.round(points.ravel(), decimals) + 0.0).tolist()  # + 0.0: no "-0"
            rings.append("M" + " ".join([f"%.{decimals}f"] * len(numbers)) % tuple(numbers) + "Z")
    return " ".join(rings)


def _rings(geometry: BaseGeometry) -> Iterator[np.ndarray]:
    """Each polygon's outline then its holes, as closed (n, 2) coordinate arrays, wound
    for the non-zero rule: every outline one way round, every hole the other."""
    for polygon in shapely.get_parts(geometry):
        if polygon.is_empty or polygon.geom_type != "Polygon":
            continue
        oriented = orient(polygon, 1.0)
        for ring in (oriented.exterior, *oriented.interiors):
            yield np.asarray(ring.coords)


#: What the writer draws: a shade (away from the light) or a shadow (cast by a drag).
DrawnKind = Literal["shade", "shadow"]


class Drawn(Protocol):
    """What the writer draws, one ``<path>`` each: a shade or a shadow of the shading floor
    (:class:`svgshade.shading.engine.Shade`, :class:`svgshade.shading.shadow.Shadow`), by its
    name, its geometry in root user units and its kind (the path's class and default paint)."""

    @property
    def name(self) -> str: ...

    @property
    def geometry(self) -> BaseGeometry: ...

    @property
    def kind(self) -> DrawnKind: ...

    @property
    def tones(self) -> Sequence[DrawnTone]: ...

    @property
    def clip(self) -> BaseGeometry | None: ...

    def terminators(self) -> Sequence[tuple[str, BaseGeometry]]: ...


class DrawnTone(Protocol):
    """A tone the writer draws beside its shade (:class:`svgshade.shading.tones.Tone`)."""

    @property
    def name(self) -> str: ...

    @property
    def geometry(self) -> BaseGeometry: ...


class DrawnPiece(Protocol):
    """A piece of a tone painted opaque in its paint's tone colour
    (:class:`svgshade.shading.coat.PaintedPiece`; ``colour`` ``None``: the overlay)."""

    @property
    def tone(self) -> str: ...

    @property
    def base(self) -> str: ...

    @property
    def colour(self) -> str | None: ...

    @property
    def geometry(self) -> BaseGeometry: ...

    @property
    def gradient(self) -> PlacedGradient | None: ...

    @property
    def stop_colours(self) -> tuple[str, ...]: ...

    @property
    def glazes(self) -> tuple[Glaze, ...]: ...

    @property
    def alpha(self) -> float: ...

    @property
    def under(self) -> str: ...


class DrawnGlaze(Protocol):
    """A glaze with a gradient drawn again over a shade's pieces
    (:class:`svgshade.shading.coat.GlazeCopy`)."""

    @property
    def geometry(self) -> BaseGeometry: ...

    @property
    def gradient(self) -> PlacedGradient: ...

    @property
    def alpha(self) -> float: ...


class DrawnCoat(Protocol):
    """A shade's palette paint (:class:`svgshade.shading.coat.Coat`): its pieces, then its glazes."""

    @property
    def pieces(self) -> Sequence[DrawnPiece]: ...

    @property
    def glazes(self) -> Sequence[DrawnGlaze]: ...


def _svg(tag: str) -> str:
    return f"{{{SVG_NS}}}{tag}"


def shaded_document(
    drawing: Drawing,
    shades: Sequence[Drawn],
    paint: Paint | Mapping[str, Paint] = SHADE_PAINT,
    *,
    invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
) -> etree._ElementTree:
    """A new tree: the drawing's document plus the Shading layer (the input is not touched).

    ``shades`` holds shades and shadows, drawn in that order; ``paint`` is one
    paint for all, or a paint per name (a missing name gets the default for
    its kind).
    """
    tree = output_tree(drawing.document, invisible_layer)
    add_shading_layer(tree.getroot(), shades, paint, decimals_for(drawing), SHADING_LAYER_ID, simplify_for(drawing))
    return tree


def trace_for(drawing: Drawing, trace: TraceStyle | None) -> TraceStyle | None:
    """``trace`` with its width set for ``drawing`` when it has none: a four-hundredth of the
    drawing's diagonal, so lines look alike at any scale."""
    if trace is None or trace.width is not None:
        return trace
    x0, y0, x1, y1 = drawing.bounds
    return dataclasses.replace(trace, width=math.hypot(x1 - x0, y1 - y0) / 400.0)


def output_tree(document: etree._ElementTree, invisible_layer: str = DEFAULT_INVISIBLE_LAYER) -> etree._ElementTree:
    """A copy of ``document`` ready for new shading: earlier Shading layers and the
    ``svgshade`` clicks layer removed, the invisible-lines layer hidden.

    What the next program to open the file might follow is dropped: the DOCTYPE (an
    external DTD), processing instructions (``<?xml-stylesheet?>``) and ``xi:include``
    elements. svgshade itself never follows them; comments before the root are kept.
    """
    source = document.getroot()
    root = copy.deepcopy(source)  # a new document: no DOCTYPE, no top-level instructions
    tree = etree.ElementTree(root)
    comments = [e for e in source.itersiblings(preceding=True) if isinstance(e, etree._Comment)]
    for comment in reversed(comments):  # nearest first: add them back in document order
        root.addprevious(copy.deepcopy(comment))
    followed = [e for e in root.iter(etree.PI) if e is not root]
    followed += list(root.iter(f"{{{XINCLUDE_NS}}}*"))
    for old in followed + [e for e in root.iter(etree.Element) if is_shading_layer(e)]:
        detach(old)
    for g in list(root.iter(_svg("g"))):
        label = layer_label(g)
        if label is None:
            continue
        if same_label(label, MARKS_LAYER):
            detach(g)
        elif same_label(label, invisible_layer):
            hide(g)
    return tree


def add_shading_layer(
    parent: etree._Element,
    items: Sequence[Drawn],
    paint: Paint | Mapping[str, Paint],
    decimals: int,
    layer_id: str,
    simplify: float = 0.0,
    trace: TraceStyle | None = None,
    coats: Mapping[str, DrawnCoat] | None = None,
    soft: float | None = None,
) -> etree._Element:
    """Append a Shading layer with one path per shade or shadow to ``parent`` (and with
    ``trace``, a Trace sub-layer of their terminators, :class:`TraceStyle`). A shade named in
    ``coats`` is drawn as its painted pieces instead: one opaque path each, with ``data-tone``
    and the paint it lies on as ``data-paint``. With ``soft`` (user units), each shade's paths
    are blurred by that much (an SVG Gaussian blur Inkscape renders) inside a clip to their own
    area, so the softened edge never spreads over ink."""
    root = parent.getroottree().getroot()
    # Declare the inkscape prefix on the layer itself when the root lacks it,
    # so lxml does not invent an "ns0:" prefix.
    nsmap = None if root.nsmap.get("inkscape") == INKSCAPE_NS else {"inkscape": INKSCAPE_NS}
    layer = etree.SubElement(parent, _svg("g"), nsmap=nsmap)
    layer.set("id", layer_id)
    layer.set(GROUPMODE, "layer")
    layer.set(LABEL, SHADING_LAYER_LABEL)
    layer.set(*SHADING_MARKER)
    undo = _inverse_placement(parent)
    if undo is not None:  # shades are in root user units; a transformed parent would move them
        layer.set("transform", undo)
    layer.text, layer.tail = "\n", "\n"
    for item in items:
        if item.geometry.is_empty and all(tone.geometry.is_empty for tone in item.tones):
            continue  # nothing to draw: the light faces the area, and it has no highlight either
        is_shadow = item.kind == "shadow"
        default = SHADOW_PAINT if is_shadow else SHADE_PAINT
        style = paint.get(item.name, default) if isinstance(paint, Mapping) else paint
        css = "svgshade-shadow" if is_shadow else "svgshade-shade"
        if coats is not None and item.name in coats:
            _add_pieces(layer, css, item.name, coats[item.name].pieces, style, paint, decimals, simplify)
            _add_glazes(layer, item.name, coats[item.name].glazes, decimals, simplify)
            continue
        d = geometry_to_path_data(item.geometry, decimals, simplify)
        if d:  # a lit area's shade is empty, but its highlight (a tone) is drawn all the same
            el = _path(layer, css, item.name, style, d)
            if item.tones:
                el.set("data-tone", "shadow")
        for tone in item.tones:  # each tone its own path after the shade's, named by data-tone
            tone_d = geometry_to_path_data(tone.geometry, decimals, simplify)
            if tone_d:
                _path(layer, css, item.name, _tone_paint(paint, item.name, tone.name, style), tone_d).set(
                    "data-tone", tone.name
                )
    if soft is not None and soft > 0:
        _soften(layer, items, decimals, simplify, soft)
    if trace is not None:
        _add_trace_layer(layer, items, decimals, trace)
    return layer


def _soften(layer: etree._Element, items: Sequence[Drawn], decimals: int, simplify: float, width: float) -> None:
    """Blur each shade's paths by ``width`` inside a clip to its area (:func:`add_shading_layer`)."""
    layer_id = layer.get("id")
    defs = etree.Element(_svg("defs"))
    layer.insert(0, defs)
    blur = etree.SubElement(
        defs, _svg("filter"), id=f"{layer_id}-soft", x="-50%", y="-50%", width="200%", height="200%"
    )
    etree.SubElement(blur, _svg("feGaussianBlur"), stdDeviation=f"{width:.{decimals}f}")
    for index, item in enumerate((i for i in items if i.clip is not None), start=1):
        region = item.clip
        assert region is not None
        clip_id = f"{layer_id}-clip-{index}"
        clip = etree.SubElement(defs, _svg("clipPath"), id=clip_id)
        etree.SubElement(clip, _svg("path"), d=geometry_to_path_data(region, decimals, simplify))
        group = etree.Element(_svg("g"), {"clip-path": f"url(#{clip_id})"})
        paths = [e for e in layer if e.get("data-name") == item.name and e.tag == _svg("path")]
        if not paths:
            continue
        paths[0].addprevious(group)
        regions = {None: item.geometry, "shadow": item.geometry} | {t.name: t.geometry for t in item.tones}
        for path in paths:
            # Run on past the area's outline before the blur, so that only the terminator
            # softens: the clip gives the outline (and every detail's edge) back, sharp.
            tone = path.get("data-tone")
            if path.get("data-paint") is None and path.get("class") != "svgshade-glaze" and tone in regions:
                grown = regions[tone].buffer(3.0 * width, quad_segs=4).difference(region)
                path.set("d", geometry_to_path_data(regions[tone].union(grown), decimals, simplify))
            path.set("filter", f"url(#{layer_id}-soft)")
            group.append(path)
        group.tail = "\n"


def _add_trace_layer(layer: etree._Element, items: Sequence[Drawn], decimals: int, trace: TraceStyle) -> None:
    """The Trace sub-layer: one stroked ``<path class="svgshade-trace">`` a tone's terminator."""
    sub = etree.SubElement(layer, _svg("g"))
    sub.set("id", f"{layer.get('id')}-trace")
    sub.set(GROUPMODE, "layer")
    sub.set(LABEL, "Trace")
    if not trace.shown:
        sub.set("style", "display:none")
    sub.text, sub.tail = "\n", "\n"
    width = trace.width if trace.width is not None else 1.0
    for item in items:
        for tone, lines in item.terminators():
            d = lines_path_data(lines, decimals)
            if not d:
                continue
            el = etree.SubElement(sub, _svg("path"))
            el.set("class", "svgshade-trace")
            el.set("data-name", item.name)
            el.set("data-tone", tone)
            el.set(
                "style", f"fill:none;stroke:{trace.colour(tone)};stroke-width:{width:.{decimals}f};stroke-linecap:round"
            )
            el.set("d", d)
            el.tail = "\n"


def lines_path_data(geometry: BaseGeometry, decimals: int = 2) -> str:
    """SVG path data of shapely lines (a LineString or MultiLineString), straight segments."""
    parts = []
    for line in shapely.get_parts(geometry):
        xy = shapely.get_coordinates(line)
        if len(xy) >= 2:
            parts.append("M" + " L".join(f"{x:.{decimals}f},{y:.{decimals}f}" for x, y in xy))
    return " ".join(parts)


def _add_pieces(
    layer: etree._Element,
    css: str,
    name: str,
    pieces: Sequence[DrawnPiece],
    overlay: Paint,
    paint: Paint | Mapping[str, Paint],
    decimals: int,
    simplify: float,
) -> None:
    """A shade's painted pieces, each opaque in its colour; over a gradient, in the gradient
    recoloured (written just before it, in the layer) or, where it cannot be placed, the overlay."""
    for piece in pieces:
        d = geometry_to_path_data(piece.geometry, decimals, simplify)
        if not d:
            continue
        look: Paint | str
        if piece.gradient is not None:  # at a faded gradient's opacity, over the piece under it
            look = _gradient_fill(layer, piece.gradient, piece.tone, piece.stop_colours, piece.alpha)
        elif piece.colour is not None:
            look = Paint(piece.colour, 1.0)
        else:
            look = _tone_paint(paint, name, piece.tone, overlay)
        el = _path(layer, css, name, look, d)
        el.set("data-tone", piece.tone)
        el.set("data-paint", piece.base)
        if piece.alpha < 1.0 and piece.gradient is None:  # a faded paint's tone over the page's (recolor's to redo)
            el.set("data-alpha", f"{piece.alpha:g}")
            if piece.under != PAGE:  # ...or over the background's that shows through its group
                el.set("data-under", piece.under)
        if piece.glazes:  # what svgshade recolor composites over a new palette's tone colour
            el.set("data-glaze", ",".join(g.recorded for g in piece.glazes))


def _add_glazes(layer: etree._Element, name: str, glazes: Sequence[DrawnGlaze], decimals: int, simplify: float) -> None:
    """The artist's gradient glazes over a shade's pieces, drawn again where the pieces cover
    them, each in its own gradient (its stops as drawn: ``svgshade recolor`` leaves them) and
    opacity, class ``svgshade-glaze``."""
    for glaze in glazes:
        d = geometry_to_path_data(glaze.geometry, decimals, simplify)
        if not d:
            continue
        colours = [colour for _, colour, _ in glaze.gradient.stops]
        _path(layer, "svgshade-glaze", name, _gradient_fill(layer, glaze.gradient, "glaze", colours, glaze.alpha), d)


def _gradient_fill(
    layer: etree._Element, gradient: PlacedGradient, tone: str, colours: Sequence[str], opacity: float
) -> str:
    """The style of a path filled with ``gradient`` in ``colours`` (its stops recording
    ``tone``) at ``opacity``, the gradient written into the Shading layer ``layer`` just before it."""
    number = sum(1 for g in layer if g.tag in (_svg("linearGradient"), _svg("radialGradient")))
    gradient_id = f"{layer.get('id') or 'svgshade-shading'}-gradient-{number + 1}"
    layer.append(gradient.element(gradient_id, tone, colours))
    return f"fill:url(#{gradient_id});fill-opacity:{opacity:.4g};fill-rule:nonzero;stroke:none"


def _path(layer: etree._Element, css: str, name: str, style: Paint | str, d: str) -> etree._Element:
    """One ``<path>`` of the Shading layer, in a paint or a style of its own."""
    el = etree.SubElement(layer, _svg("path"))
    el.set("class", css)
    el.set("data-name", name)
    el.set("style", style.style() if isinstance(style, Paint) else style)
    el.set("d", d)
    el.tail = "\n"
    return el


def _tone_paint(paint: Paint | Mapping[str, Paint], name: str, tone: str, shade: Paint) -> Paint:
    """A tone's paint: ``NAME.TONE`` in a mapping of paints; else its overlay paint
    (:func:`~svgshade.paint.tone_paint`)."""
    default = tone_paint(tone, shade)
    return paint.get(f"{name}.{tone}", default) if isinstance(paint, Mapping) else default


def _inverse_placement(parent: etree._Element) -> str | None:
    """The ``transform`` that undoes every transform from the root down to ``parent``
    (an Inkscape layer frame moved, or inside a moved layer), or ``None`` when there is none."""
    placed = placement(parent)
    if placed.is_identity():
        return None
    inverse = ~placed
    return "matrix({})".format(
        " ".join(f"{v:.12g}" for v in (inverse.a, inverse.b, inverse.c, inverse.d, inverse.e, inverse.f))
    )


def serialize(tree: etree._ElementTree) -> bytes:
    """The document as UTF-8 bytes with an XML declaration."""
    return etree.tostring(tree, xml_declaration=True, encoding="UTF-8")


def packed_for(path: str | Path, data: bytes) -> bytes:
    """``data`` as a file named ``path`` holds it: gzip for ``.svgz`` (compressed SVG, as
    Inkscape saves it; no time stamp, so reruns give the same bytes), else as it is."""
    if Path(path).suffix.lower() == ".svgz":
        return gzip.compress(data, mtime=0)
    return data


def write_svg(
    drawing: Drawing,
    shades: Sequence[Drawn],
    path: str | Path,
    paint: Paint | Mapping[str, Paint] = SHADE_PAINT,
    *,
    invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
) -> Path:
    """Write the drawing with its shades and shadows to ``path`` (atomically, never over the input)."""
    tree = shaded_document(drawing, shades, paint, invisible_layer=invisible_layer)
    inputs = [drawing.source] if drawing.source is not None else []
    layers = [e for e in tree.getroot() if e.get("id") == SHADING_LAYER_ID]
    return atomic_write(path, packed_for(path, serialized(tree, drawing.source, layers)), inputs)
