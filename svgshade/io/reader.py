"""Read an SVG file into a :class:`~svgshade.drawing.Drawing`.

lxml (through :mod:`svgshade.io.safexml`) parses the file once, safely; that tree
is kept untouched for the writer. A working copy, annotated with where each
element came from (its line, its Inkscape layer), is handed to svgelements,
which resolves ``<use>``, CSS, transforms and units. Its px output is mapped
back to the root user units with the inverse of the viewBox transform.
"""

from __future__ import annotations

import copy
import io
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, cast

import numpy as np
import svgelements as se
from lxml import etree

from ..drawing import Drawing, Mark, MarkKind, PaintSpace, Shape
from ..errors import InputError
from ..labels import same_label
from .budget import DEFAULT_LIMITS, Limits, check_tree
from .clips import clips_of, is_clipped
from .flatten import drawing_tolerance, flatten_path, half_built
from .gradients import paint_value
from .layers import LABEL, MARKS_LAYER, detach, is_shading_layer, layer_label
from .limits import MAX_COORDINATE
from .namespaces import declared, use_target
from .pathdata import drawable_prefix, with_tiny_arcs_rescaled
from .safexml import parse_svg_bytes, read_limited
from .transforms import TRANSFORM_ATTRIBUTES, readable_transform

# Private attributes on the working copy; svgelements copies attributes down
# to every descendant (and into <use> clones), which is exactly the inheritance we want.
_LINE = "svgshade-line"
_LAYER = "svgshade-layer"
_NAME = "svgshade-name"
_INDEX = "svgshade-index"
#: The ``_INDEX`` of a ``<use>``, marked on it and handed down to what it clones.
_USE = "svgshade-use"
#: On each group with an id, the index of its chain of group ids (outermost first) in the
#: list :func:`_annotate` returns: svgelements hands a group's attributes down to its shapes.
_GROUPS = "svgshade-groups"


def _annotate(
    root: etree._Element, elements: list[etree._Element], group_chains: list[tuple[str, ...]] | None = None
) -> list[tuple[str, ...]]:
    """Mark the working copy for svgelements; return the layer label chains by index.
    ``elements`` collects the copy's elements by the index each is marked with, and
    ``group_chains`` the chains of enclosing group ids, by the index marked on each group."""
    chains: list[tuple[str, ...]] = []
    groups_of: dict[int, tuple[str, ...]] = {}
    # A Shading layer from an earlier run is output, not drawing: it must not bound shades.
    for old in [e for e in root.iter(etree.Element) if is_shading_layer(e)]:
        detach(old)
    _set_aside_unrendered(root)

    def walk(element: etree._Element, chain: tuple[str, ...]) -> None:
        for child in element:
            if not isinstance(child.tag, str):
                continue  # comments, processing instructions
            child.set(_LINE, str(child.sourceline or 0))
            child.set(_INDEX, str(len(elements)))
            if etree.QName(child).localname == "use":
                child.set(_USE, str(len(elements)))
            elements.append(child)
            own_name = child.get(LABEL) or child.get("id")
            if own_name and layer_label(child) is None:
                child.set(_NAME, own_name)
            label = layer_label(child)
            inner = chain
            if label is not None:
                inner = (*chain, label)
                chains.append(inner)
                child.set(_LAYER, str(len(chains) - 1))
            if group_chains is not None:
                _mark_group(child, groups_of.get(id(element), ()), groups_of, group_chains)
            if etree.QName(child).localname == "path":
                _prepare_path(child)
            for attribute in TRANSFORM_ATTRIBUTES:  # one with an error is none, as resvg reads it
                value = child.get(attribute)
                if value is not None and not readable_transform(value):
                    del child.attrib[attribute]
            walk(child, inner)

    walk(root, ())
    return chains


#: What svgelements and the flattening raise on a shape no one can draw (an arc of overflowing
#: radii, a path it cannot reify): refused as the shape's one line, never a traceback.
UNFLATTENABLE = (ValueError, ZeroDivisionError, TypeError, OverflowError)


#: Elements whose shapes are not drawn where they stand: a mask's (drawn only through ``mask=``),
#: a symbol's (through ``<use>``), a marker's (at a path's vertices); and SVG 1.2's flowed text,
#: which Inkscape 0.4x-0.92 wrote and no browser or resvg draws, Inkscape only its text: the
#: frame of its ``<flowRegion>`` is no shape (svgelements drew it, black, over the drawing).
UNRENDERED = frozenset({"mask", "symbol", "marker", "flowRoot"})


#: The language a ``<switch>`` is read in, as resvg reads it by default (and a browser set to English).
SWITCH_LANGUAGE = "en"
#: What a ``<switch>`` does not choose among: no graphics, nothing it would draw.
_NOT_CHOSEN = frozenset({"title", "desc", "metadata"})


def _set_aside_unrendered(root: etree._Element) -> None:
    """Move what is not drawn where it stands out of the working copy's drawing, into a
    ``<defs>`` of its own, where svgelements reads but does not draw it:

    - every :data:`UNRENDERED` element: svgelements draws a ``<mask>``, a ``<symbol>``, a
      ``<marker>`` or a ``<flowRoot>`` written among the shapes as if its content were drawn
      there (DiceBear's avatars and Figma's exports write their masks inline: each white mask
      shape was taken for an opaque white fill over the face it masks);
    - every child of a ``<switch>`` but the one it draws, the first whose conditions hold
      (:func:`_switch_holds`): svgelements drew them all.

    A ``<use>`` still finds its symbol by id; masks are read from the original tree
    (:mod:`svgshade.io.clips`)."""

    def aside_already(e: etree._Element) -> bool:
        return any(etree.QName(a).localname in ("defs", *UNRENDERED) for a in e.iterancestors())

    found = [e for e in root.iter(etree.Element) if etree.QName(e).localname in UNRENDERED and not aside_already(e)]
    for switch in [e for e in root.iter(etree.Element) if etree.QName(e).localname == "switch"]:
        if aside_already(switch):
            continue
        options = [c for c in switch if isinstance(c.tag, str) and etree.QName(c).localname not in _NOT_CHOSEN]
        chosen = next((c for c in options if _switch_holds(c)), None)
        found += [c for c in options if c is not chosen and c not in found]
    if found:
        namespace = etree.QName(root).namespace
        aside = etree.SubElement(root, f"{{{namespace}}}defs" if namespace else "defs")
        for element in found:
            aside.append(element)  # lxml moves it, out of where it stood


def _switch_holds(element: etree._Element) -> bool:
    """Whether a ``<switch>``'s child's conditions hold: no ``requiredExtensions`` (none is
    supported; Illustrator's exports name its own, whose ``<foreignObject>`` is skipped so), and
    a ``systemLanguage`` that names :data:`SWITCH_LANGUAGE` if it has one. ``requiredFeatures``,
    dropped by SVG 2, holds."""
    if element.get("requiredExtensions") is not None:
        return False
    languages = element.get("systemLanguage")
    if languages is None:
        return True
    tags = [t.strip().lower() for t in languages.split(",")]
    return any(t == SWITCH_LANGUAGE or t.startswith(SWITCH_LANGUAGE + "-") for t in tags)


def _prepare_path(path: etree._Element) -> None:
    """A ``<path>`` of the working copy made readable by svgelements 1.9.6, which raises
    TypeError on a path without ``d`` or with an error in it (drawn up to the error instead,
    as SVG says: :func:`drawable_prefix`) and divides by zero on tiny arc radii."""
    d = path.get("d")
    if d is None:
        path.set("d", "")
        return
    cut = drawable_prefix(d)
    if cut is not None:
        path.set("d", cut)
        d = cut
    if "a" in d or "A" in d:
        rescaled = with_tiny_arcs_rescaled(d)
        if rescaled is not None:
            path.set("d", rescaled)


def _mark_group(
    child: etree._Element,
    outer: tuple[str, ...],
    groups_of: dict[int, tuple[str, ...]],
    group_chains: list[tuple[str, ...]],
) -> None:
    """Record ``child``'s chain of enclosing group ids (``outer``, its parent's), marking a
    group that has an id with the index of its own chain."""
    if etree.QName(child).localname == "g" and child.get("id"):
        groups_of[id(child)] = (*outer, str(child.get("id")))
        group_chains.append(groups_of[id(child)])
        child.set(_GROUPS, str(len(group_chains) - 1))
    elif outer:
        groups_of[id(child)] = outer


_GEOMETRY_ATTRIBUTES = (
    "d", "points", "x", "y", "cx", "cy", "r", "rx", "ry", "width", "height",
    "x1", "y1", "x2", "y2", "transform", "viewBox",
)  # fmt: skip
_NOT_A_NUMBER = re.compile(r"(?i)(?<![a-z])(nan|inf(inity)?)(?![a-z])")


#: The attributes that could spell a NaN or an infinity, found by libxml2 itself: asking each
#: element for each geometry attribute in Python costs seconds on a large drawing.
_MAYBE_NOT_A_NUMBER = etree.XPath(
    "//@*[contains(translate(., 'NAIF', 'naif'), 'nan') or contains(translate(., 'NAIF', 'naif'), 'inf')]"
)


def _check_numbers(root: etree._Element, source: Path | None) -> None:
    """Refuse NaN and infinite numbers in geometry (svgelements would silently drop them)."""
    for value in cast(list[Any], _MAYBE_NOT_A_NUMBER(root)):
        name = str(value.attrname)
        if name in _GEOMETRY_ATTRIBUTES and _NOT_A_NUMBER.search(value):
            element = value.getparent()
            tag = etree.QName(element).localname
            raise InputError(f'<{tag}> {name}="{value[:40]}" is not a finite number', source, element.sourceline)


def _viewbox(root: etree._Element, svg: se.SVG) -> tuple[float, float, float, float]:
    raw = root.get("viewBox")
    if raw:
        try:
            nums = [float(v) for v in raw.replace(",", " ").split()]
        except ValueError:
            nums = []
        if len(nums) == 4 and all(math.isfinite(v) for v in nums) and nums[2] > 0 and nums[3] > 0:
            return tuple(nums)  # type: ignore[return-value]
    w, h = svg.width, svg.height
    if isinstance(w, (int, float)) and isinstance(h, (int, float)) and w > 0 and h > 0:
        return (0.0, 0.0, float(w), float(h))
    return (0.0, 0.0, 0.0, 0.0)  # sized from the content below


def _paint(raw: str | None, color: se.Color | None, by_id: dict[str, etree._Element]) -> str | None:
    """Normalise a fill or stroke: '#rrggbb', a gradient's value (:mod:`svgshade.io.gradients`),
    'url(#id)' for other references, or None for no paint."""
    if raw is not None and raw.strip().startswith("url("):
        return paint_value(raw.strip().split(")")[0] + ")", by_id)
    if color is None or color.value is None or color.alpha == 0:
        return None
    return color.hexrgb.lower()


#: Coordinates (and stroke widths, viewBox numbers) past this are refused as huge.
#: A viewBox transform with a determinant below this is singular.
MIN_DETERMINANT = 1e-300
#: The canvas a drawing with no size at all is given, for its tolerance.
NOMINAL_VIEWBOX = (0.0, 0.0, 1000.0, 1000.0)


def read_svg(path: str | Path, *, limits: Limits = DEFAULT_LIMITS) -> Drawing:
    """Read and flatten an SVG file; raise :class:`InputError` naming the place on bad input
    (and on a drawing over ``limits``, see :mod:`svgshade.io.budget`)."""
    path = Path(path)
    tree = parse_svg_bytes(read_limited(path, limits.file_bytes), path)
    return drawing_from_tree(tree, path, limits=limits)


@dataclass(frozen=True)
class _UserSpace:
    """How svgelements' px output maps back to root user units: ``points @ matrix.T +
    offset``; ``scale`` is the linear factor (for stroke widths and tolerances)."""

    matrix: np.ndarray
    offset: np.ndarray
    scale: float

    def apply(self, points: np.ndarray) -> np.ndarray:
        with np.errstate(over="ignore", invalid="ignore"):  # non-finite results are refused
            return points @ self.matrix.T + self.offset


def _parse(work: etree._Element, source: Path | None) -> se.SVG:
    """svgelements' reading of the annotated working copy."""
    try:
        # Unreified: each shape keeps its transforms (where its gradient lies, _paint_space);
        # its outline is reified when it is flattened (_subpaths), to the same numbers.
        return se.SVG.parse(io.BytesIO(etree.tostring(work)), reify=False, ppi=96.0, parse_display_none=True)
    except RecursionError:
        raise InputError(
            "cannot read the SVG: a <use> refers to itself, or references nest too deeply", source
        ) from None
    except Exception as exc:  # svgelements raises bare errors on odd input
        raise InputError(f"cannot read the SVG: {type(exc).__name__} {exc}".strip(), source) from None


def _unusable(source: Path | None) -> InputError:
    return InputError("the SVG's size or viewBox is zero or not a number: nothing can be drawn in it", source, 1)


def _user_space(svg: se.SVG, source: Path | None) -> _UserSpace:
    """The inverse of the viewBox transform, refused where it is singular or not finite."""
    unusable = _unusable(source)
    try:
        to_px = se.Matrix(svg.viewbox_transform) if getattr(svg, "viewbox_transform", None) else se.Matrix()
    except (ZeroDivisionError, ValueError, TypeError, OverflowError):
        raise unusable from None
    det = to_px.a * to_px.d - to_px.b * to_px.c
    if not math.isfinite(det) or abs(det) < MIN_DETERMINANT:
        raise unusable
    to_user = ~to_px
    scale = math.sqrt(abs(to_user.a * to_user.d - to_user.b * to_user.c)) or 1.0
    matrix = np.array([[to_user.a, to_user.c], [to_user.b, to_user.d]])
    return _UserSpace(matrix, np.array([to_user.e, to_user.f]), scale)


def _drawing_viewbox(root: etree._Element, svg: se.SVG, source: Path | None) -> tuple[float, float, float, float]:
    viewbox = _viewbox(root, svg)
    if viewbox[2] <= 0:
        viewbox = NOMINAL_VIEWBOX  # no size at all: tolerance from a nominal canvas
    tolerance = drawing_tolerance(viewbox)
    if not (math.isfinite(tolerance) and tolerance > 0) or max(abs(v) for v in viewbox) > MAX_COORDINATE:
        raise _unusable(source)
    return viewbox


def drawing_from_tree(
    tree: etree._ElementTree, source: Path | None = None, *, limits: Limits = DEFAULT_LIMITS
) -> Drawing:
    """Flatten an already parsed (safe) SVG tree, refused at once when it would expand past
    ``limits`` (:func:`svgshade.io.budget.check_tree`)."""
    check_tree(tree.getroot(), limits, source)  # a bomb first, before any attribute is read
    _check_numbers(tree.getroot(), source)
    work = copy.deepcopy(tree.getroot())
    elements: list[etree._Element] = []
    group_chains: list[tuple[str, ...]] = []
    chains = _annotate(work, elements, group_chains)
    svg = _parse(work, source)
    space = _user_space(svg, source)
    viewbox = _drawing_viewbox(tree.getroot(), svg, source)
    tolerance = drawing_tolerance(viewbox)
    by_id = {str(e.get("id")): e for e in tree.getroot().iter(etree.Element) if e.get("id")}
    shapes: list[Shape] = []
    marks: list[Mark] = []
    points = 0
    opacity_chains: dict[etree._Element, _Chain] = {}  # each group's, for the shapes under it
    for element in svg.elements():
        if not isinstance(element, se.Shape) or isinstance(element, se.Group):
            continue
        line = int(element.values.get(_LINE, 0)) or None
        subpaths, closed = _subpaths(element, space, tolerance, source, line)
        own = sum(len(p) for p in subpaths)
        points += own
        if own > limits.shape_points:
            raise limits.refuse("shape_points", own, "points in one shape once flattened", source, line)
        if points > limits.points:
            raise limits.refuse("points", points, "points once the curves are flattened", source, line)
        layer_index = element.values.get(_LAYER)
        chain = chains[int(layer_index)] if layer_index is not None else ()
        if any(same_label(label, MARKS_LAYER) for label in chain):
            mark = _mark(element, subpaths, element.values.get(_NAME), line, len(marks) + 1)
            if mark is not None:
                marks.append(mark)
                if len(marks) > limits.marks:
                    raise limits.refuse("marks", len(marks), "clicks in the svgshade layer", source, line)
            continue
        index = element.values.get(_INDEX)
        node = elements[int(index)] if index is not None else None
        use_index = element.values.get(_USE)
        use = elements[int(use_index)] if use_index is not None else None
        opacities = _opacities(element.values, node, opacity_chains, use)
        shape = _shape(element, subpaths, closed, chain, space, source, line, by_id, opacities)
        group_index = element.values.get(_GROUPS)
        if group_index is not None:
            shape = replace(shape, groups=group_chains[int(group_index)])
        if node is not None and is_clipped(node):
            clips = _clip_rings(node, by_id, space, tolerance, subpaths, source, line)
            shape = replace(shape, clips=clips)
        shapes.append(shape)
    labels = tuple(dict.fromkeys(label for chain in chains for label in chain))
    return Drawing(
        source=source,
        document=tree,
        viewbox=viewbox,
        tolerance=tolerance,
        shapes=tuple(shapes),
        layer_labels=labels,
        marks=tuple(marks),
    )


def _clip_rings(
    element: etree._Element,
    by_id: dict[str, etree._Element],
    space: _UserSpace,
    tolerance: float,
    subpaths: tuple[np.ndarray, ...],
    source: Path | None = None,
    line: int | None = None,
) -> tuple[tuple[tuple[np.ndarray, ...], ...], ...]:
    """The element's clips in root user units, bounding-box ones placed on its box; a clip's
    shape that cannot be flattened is refused as a drawn one is, naming the clipped element."""

    def flatten(clip_shape: se.Shape) -> tuple[np.ndarray, ...]:
        try:
            flat, _ = _flattened(clip_shape, tolerance)
        except UNFLATTENABLE as exc:
            what = f"<{etree.QName(element).localname}>"
            raise InputError(f"cannot read the clip or mask of {what}: {exc}", source, line) from None
        return tuple(p for p in flat if len(p) >= 3 and np.all(np.isfinite(p)))

    placed = []
    points = [p for p in subpaths if len(p)]
    lo = np.min([p.min(axis=0) for p in points], axis=0) if points else np.zeros(2)
    hi = np.max([p.max(axis=0) for p in points], axis=0) if points else np.ones(2)
    for rings, bounding_box in clips_of(element, by_id, flatten):
        if bounding_box:
            placed.append(tuple(tuple(lo + r * (hi - lo) for r in child) for child in rings))
        else:
            # Clip children come out in px of an svg without a viewBox: user units already.
            placed.append(rings)
    return tuple(placed)


def _flattened(element: se.Shape, tolerance: float) -> tuple[list[np.ndarray], list[bool]]:
    """An svgelements shape as a path, its transform reified, flattened within ``tolerance``
    (its own units): its subpaths and whether each closes. Raises one of :data:`UNFLATTENABLE`
    on a shape no one can draw; the points may not be finite (the callers refuse or drop them)."""
    if type(element) is se.Path and element.transform.is_identity():
        path = element  # nothing to reify: flattened as it is, the same numbers, no copy made
    else:
        path = se.Path(element)
        for i in reversed(range(len(path))):  # as flattening does: what is whole is drawn
            if half_built(path[i]):
                del path[i]
        path.reify()  # shapes svgelements could not reify (a rotated ellipse) keep a transform
    with np.errstate(over="ignore", invalid="ignore"):
        return flatten_path(path, tolerance)


def _subpaths(
    element: se.Shape, space: _UserSpace, tolerance: float, source: Path | None, line: int | None
) -> tuple[tuple[np.ndarray, ...], tuple[bool, ...]]:
    """The element flattened, in root user units, every coordinate checked finite."""
    try:
        flat, closed = _flattened(element, tolerance / space.scale)
    except UNFLATTENABLE as exc:
        raise InputError(f"cannot read <{element.__class__.__name__.lower()}>: {exc}", source, line) from None
    subpaths = tuple(space.apply(p) for p in flat)
    for p in subpaths:
        if not np.all(np.isfinite(p)) or (len(p) and np.abs(p).max() > MAX_COORDINATE):
            raise InputError(
                f"<{_tag(element)}> has coordinates that are not finite numbers (NaN, infinite or huge)", source, line
            )
    return subpaths, tuple(closed)


def _shape(
    element: se.Shape,
    subpaths: tuple[np.ndarray, ...],
    closed: tuple[bool, ...],
    chain: tuple[str, ...],
    space: _UserSpace,
    source: Path | None,
    line: int | None,
    by_id: dict[str, etree._Element],
    opacities: tuple[float, float],
) -> Shape:
    """A :class:`Shape` of a flattened element, with its paint, stroke and visibility;
    ``opacities`` are its opacity and what of it its groups give (:func:`_opacities`)."""
    values = element.values
    # implicit_stroke_width carries every transform, also through <use>; stroke_width does not.
    stroke_width = float(element.implicit_stroke_width or 0.0) * space.scale if element.stroke is not None else 0.0
    if not math.isfinite(stroke_width) or stroke_width > MAX_COORDINATE:
        raise InputError(f"<{_tag(element)}> has a stroke width that is not a finite number", source, line)
    visibility = str(values.get("visibility", "visible")).strip()
    display = str(values.get("display", "inline")).strip()
    opacity, group_alpha = opacities
    return Shape(
        tag=_tag(element),
        element_id=values.get("id"),
        line=line,
        layer=chain,
        hidden=display == "none" or visibility in ("hidden", "collapse") or opacity <= 0.0,
        fill=_paint(values.get("fill"), element.fill, by_id),
        stroke=_paint(values.get("stroke"), element.stroke, by_id),
        stroke_width=stroke_width,
        linecap=str(values.get("stroke-linecap", "butt")).strip(),
        linejoin=str(values.get("stroke-linejoin", "miter")).strip(),
        miterlimit=_float(values.get("stroke-miterlimit"), 4.0),
        subpaths=subpaths,
        closed=closed,
        fill_alpha=_alpha(element.fill) * opacity,
        stroke_alpha=_alpha(element.stroke) * opacity,
        group_alpha=group_alpha,
        dashes=_dashes(values.get("stroke-dasharray"), space.scale * _stroke_scale(element)),
        dash_offset=_float(values.get("stroke-dashoffset"), 0.0) * space.scale * _stroke_scale(element),
        paint_space=_paint_space(element, space, subpaths)
        if str(values.get("fill", "")).strip().startswith("url(")
        else None,
        filtered=str(values.get("filter", "none")).strip() not in ("", "none"),  # svgelements passes a group's on
    )


def _paint_space(element: se.Shape, space: _UserSpace, subpaths: tuple[np.ndarray, ...]) -> PaintSpace | None:
    """Where the element's gradient lies: its own user space in root user units (its
    transforms, parsed unreified, then the viewBox's inverse), and its box there, from its
    flattened outline (``subpaths``, root user units) mapped back."""
    m = element.transform
    own = np.array([[m.a, m.c, m.e], [m.b, m.d, m.f], [0.0, 0.0, 1.0]])
    root = np.array([[*space.matrix[0], space.offset[0]], [*space.matrix[1], space.offset[1]], [0.0, 0.0, 1.0]]) @ own
    points = [p for p in subpaths if len(p)]
    if not points or not np.all(np.isfinite(root)) or abs(np.linalg.det(root[:2, :2])) < MIN_DETERMINANT:
        return None
    back = np.linalg.inv(root)
    local = np.concatenate(points) @ back[:2, :2].T + back[:2, 2]
    (x0, y0), (x1, y1) = local.min(axis=0), local.max(axis=0)
    a, c, e, b, d, f = (float(v) for v in root[:2].ravel())
    return PaintSpace((a, b, c, d, e, f), (float(x0), float(y0), float(x1), float(y1)))


def _mark(
    element: se.SVGElement, subpaths: tuple[np.ndarray, ...], name: str | None, line: int | None, number: int
) -> Mark | None:
    """A click (a circle or ellipse: its centre) or a drag (an open line: first to last point)."""
    points = [p for p in subpaths if len(p)]
    if not points:
        return None
    if isinstance(element, (se.Circle, se.Ellipse)):
        centre = points[0][:-1].mean(axis=0) if len(points[0]) > 1 else points[0][0]
        return Mark(MarkKind.SEED, name or f"mark-{number}", ((float(centre[0]), float(centre[1])),), line)
    first, last = points[0][0], points[-1][-1]
    if isinstance(element, (se.SimpleLine, se.Polyline, se.Path)) and not np.allclose(first, last):
        return Mark(
            MarkKind.DRAG,
            name or f"mark-{number}",
            ((float(first[0]), float(first[1])), (float(last[0]), float(last[1]))),
            line,
        )
    return None


def _stroke_scale(element: se.Shape) -> float:
    """How much the element's transforms scale its stroke (and so its dashes): the width
    svgelements gives (transforms applied) over the width the file writes."""
    written = _float(element.values.get("stroke-width"), 1.0)
    scaled = float(element.implicit_stroke_width or 0.0)
    ratio = scaled / written if written > 0 else 1.0
    return ratio if math.isfinite(ratio) and ratio > 0 else 1.0


def _dashes(raw: object, scale: float) -> tuple[float, ...]:
    """A dash pattern in user units: lengths, repeated once if odd (as SVG says); empty
    for ``none``, a bad list, negative lengths or all zeros (a solid stroke)."""
    if raw is None or str(raw).strip() in ("", "none"):
        return ()
    try:
        lengths = [float(v) * scale for v in str(raw).replace(",", " ").split()]
    except ValueError:
        return ()
    if not lengths or any(v < 0 or not math.isfinite(v) for v in lengths) or sum(lengths) <= 0:
        return ()
    return tuple(lengths * 2 if len(lengths) % 2 else lengths)


def _alpha(color: se.Color | None) -> float:
    """A paint's own opacity (svgelements folds fill-opacity and stroke-opacity into it)."""
    if color is None or color.value is None:
        return 0.0
    return float(color.alpha) / 255.0


#: Elements whose shapes are drawn where a ``<use>`` or a reference puts them, not where they lie.
_REFERENCED = frozenset({"defs", "symbol", "clipPath", "mask", "pattern", "marker"})


@dataclass(frozen=True)
class _Chain:
    """What an element and its ancestors declare of ``opacity``: whether one of them is
    referenced (:data:`_REFERENCED`), the nearest declared (``None``: none is), and the
    product of all of them."""

    referenced: bool = False
    nearest: float | None = None
    product: float = 1.0

    def around(self, own: float | None, referenced: bool = False) -> _Chain:
        """The chain of an element inside this one that declares ``own`` (``None``: nothing)
        and is ``referenced`` or not."""
        referenced = self.referenced or referenced
        if own is None:
            return replace(self, referenced=referenced)
        return _Chain(referenced, own, self.product * own)


def _chain(element: etree._Element | None, chains: dict[etree._Element, _Chain]) -> _Chain:
    """``element``'s :class:`_Chain`, kept in ``chains`` (the read's, one entry a group): the
    shapes of a group share their groups' chain."""
    if element is None:
        return _Chain()
    found = chains.get(element)
    if found is None:
        referenced = etree.QName(element).localname in _REFERENCED
        found = _chain(element.getparent(), chains).around(_declared_opacity(element), referenced)
        chains[element] = found
    return found


def _opacities(
    values: dict[str, object],
    node: etree._Element | None,
    chains: dict[etree._Element, _Chain],
    use: etree._Element | None = None,
) -> tuple[float, float]:
    """A shape's opacity, and what of it its groups give (a faded layer's), 0..1.

    ``opacity`` is no inherited property: a group's composites the group, and nested ones
    multiply. svgelements hands the nearest one declared down instead (``values``), so that a
    shape of its own opacity in a faded group lost the group's. So the product is read off the
    element ``node`` (the working copy's) and its ancestors (their :class:`_Chain`, kept in
    ``chains``). A shape a ``<use>`` clones is drawn as if in a group where the ``<use>``
    stands (SVG 2's ``use`` element shadow tree): its chain runs from it up to the element the
    ``<use>`` names, then on from the ``<use>`` itself (the nearest one, ``use``). svgelements'
    reading stands for what these chains do not explain: a shape in ``<defs>`` drawn by no
    ``<use>``, an opacity not the chain's own (a stylesheet's), a ``<use>`` itself cloned by
    another."""
    handed = min(max(_float(values.get("opacity"), 1.0), 0.0), 1.0)
    if node is None:
        return handed, 1.0
    # A clone (what a <use> draws, svgelements handing the <use>'s mark down to it) is drawn
    # where the <use> stands, whether its element lies in <defs> or is drawn elsewhere too.
    groups: _Chain | None = _chain(node.getparent(), chains) if use is None else _cloned_chain(node, use, chains)
    if groups is None or groups.referenced:
        return handed, 1.0
    own = _declared_opacity(node)
    nearest = own if own is not None else (groups.nearest if groups.nearest is not None else 1.0)
    if abs(nearest - handed) > 1e-9:  # not the opacity its chain hands down: a stylesheet's
        return handed, 1.0
    return (1.0 if own is None else own) * groups.product, groups.product


def _cloned_chain(node: etree._Element, use: etree._Element, chains: dict[etree._Element, _Chain]) -> _Chain | None:
    """The :class:`_Chain` of the groups over ``node`` as the ``<use>`` ``use`` draws it: the
    elements from ``node``'s parent up to the one ``use`` names, inside the ``<use>``'s own
    chain (their being in ``<defs>`` or a ``<symbol>`` is what a ``<use>`` is for); None where
    that is not what draws it (a ``<use>`` that names no ancestor of ``node``, or one that is
    itself in ``<defs>``)."""
    outer = _chain(use, chains)
    target = use_target(use)
    if outer.referenced or not target:
        return None
    inner = []
    element: etree._Element | None = node
    while element is not None and element.get("id") != target:
        element = element.getparent()
        if element is not None:
            inner.append(element)
    if element is None:
        return None  # the <use> names no ancestor of it
    found = outer
    for group in reversed(inner):  # outermost first: the one named, then down to node's parent
        found = found.around(_declared_opacity(group))
    return found


def _declared_opacity(element: etree._Element) -> float | None:
    """The ``opacity`` an element declares, 0..1 (None: it declares none)."""
    raw = declared(element, "opacity")
    return None if raw is None else min(max(_float(raw, 1.0), 0.0), 1.0)


def _tag(element: se.SVGElement) -> str:
    return {"SimpleLine": "line", "Polyline": "polyline", "Polygon": "polygon"}.get(
        type(element).__name__, type(element).__name__.lower()
    )


def _float(raw: object, default: float) -> float:
    try:
        value = float(str(raw).strip()) if raw is not None else default
    except ValueError:
        return default
    return value if math.isfinite(value) else default
