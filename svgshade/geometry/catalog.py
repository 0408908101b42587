"""Every area of a drawing, numbered, each with a point deep inside it that makes a good click.

This is what ``svgshade areas`` lists and draws, and what ``area:N`` clicks name. The
areas are those :meth:`svgshade.geometry.areas.InkMap.area_at` finds: each connected piece of one
visible paint free of ink, and each enclosed piece of unpainted canvas. They are numbered
from 1 by size, largest first (ties by position), so a drawing's main areas come first.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import shapely
import shapely.ops
from lxml import etree
from shapely.geometry import Polygon

from ..clicks import AreaUnion, ClickAt
from ..drawing import Drawing, Point
from ..errors import InputError
from ..io.layers import GROUPMODE, LABEL
from ..io.namespaces import INKSCAPE_NS, SVG_NS
from ..io.writer import decimals_for, geometry_to_path_data, output_tree
from .analysis import Analysis
from .areas import ALL_INK, Bounds
from .ink import shape_fill_area

#: Areas smaller than this share of the drawing's ink extent are slivers: not listed.
MIN_SHARE = 1e-4
#: A good click is found to this share of the square root of the area.
LABEL_PRECISION = 0.01


@dataclass(frozen=True, eq=False)
class AreaEntry:
    """One area: its ``number`` (from 1), its visible ``paint`` (``None``: unpainted
    canvas), its ``polygon`` and ``size`` (user units squared), and ``point`` (x, y),
    deep inside it: the click that names it."""

    number: int
    paint: str | None
    polygon: Polygon
    point: Point

    @property
    def size(self) -> float:
        return float(self.polygon.area)


def list_areas(subject: Drawing | Analysis, bounds: Bounds = ALL_INK) -> list[AreaEntry]:
    """Every area of a drawing (or of an analysed one) that ``bounds`` bounds, numbered;
    see the module docstring."""
    inkmap = Analysis.of(subject).inkmap(bounds)
    x0, y0, x1, y1 = inkmap.extent
    floor = MIN_SHARE * (x1 - x0) * (y1 - y0)
    found: list[tuple[str | None, Polygon]] = []
    for key in dict.fromkeys(f.paint for f in inkmap.fills if f.paint is not None and not f.translucent):
        # A paint's pieces lie in its visible fills: when those together are too small to be
        # listed, so is every piece, and cutting them out of the ink need not be done (most
        # paints of traced art and of exported scatter plots).
        if sum(f.visible_fill.area for f in inkmap.opaque_fills(key)) <= floor:
            continue
        found += [(key[0], g) for g in inkmap.paint_pieces(key) if g.area > floor]
    # Unpainted canvas: the pieces that no obstacle covers and that do not reach the edge.
    enclosed, _ = inkmap.canvas.pieces()
    found += [(None, g) for g in enclosed if g.area > floor]
    labelled: list[tuple[str | None, Polygon, Point]] = []
    for paint, polygon in found:
        where = shapely.ops.polylabel(polygon, tolerance=max(polygon.area**0.5 * LABEL_PRECISION, 1e-9))
        labelled.append((paint, polygon, (float(where.x), float(where.y))))
    labelled.sort(key=lambda item: (-round(item[1].area, 6), item[2][1], item[2][0]))
    return [AreaEntry(i, paint, polygon, point) for i, (paint, polygon, point) in enumerate(labelled, start=1)]


#: Parts are looked for in drawings of at most this many listed areas (a click's area each).
MAX_PART_AREAS = 300


def parts(
    subject: Drawing | Analysis, entries: Sequence[AreaEntry], bounds: Bounds = ALL_INK
) -> dict[int, tuple[int, ...]]:
    """The areas that are shaded as one form with others (the bands one outline encloses,
    :meth:`InkMap._outlined_part`; the pieces veils cut from one piece of a paint,
    :meth:`InkMap._form_under_veils`): each such area's number, to the numbers of its form's
    areas. Empty for a drawing of more than :data:`MAX_PART_AREAS` areas."""
    if len(entries) > MAX_PART_AREAS:
        return {}
    inkmap = Analysis.of(subject).inkmap(bounds)
    by_form: dict[int, list[int]] = {}
    for entry in entries:
        if entry.paint is None:
            continue
        try:
            form = inkmap.area_at(entry.point).form
        except InputError:
            continue
        by_form.setdefault(id(form), []).append(entry.number)
    return {n: tuple(numbers) for numbers in by_form.values() if len(numbers) > 1 for n in numbers}


def area_point(entries: Sequence[AreaEntry], number: int, source: str | None = None) -> Point:
    """The click of area ``number``, or an error saying how many there are."""
    if not 1 <= number <= len(entries):
        count = f"{len(entries)} area{'' if len(entries) == 1 else 's'}"
        raise InputError(f"area:{number}: the drawing has {count} (see svgshade areas)", source)
    return entries[number - 1].point


def area_number_at(entries: Sequence[AreaEntry], point: Sequence[float], source: str | None = None) -> int:
    """The number of the listed area a click at ``point`` is in (the smallest that covers
    it: a detail, not the part around it), or an error saying there is none there."""
    where = shapely.Point(float(point[0]), float(point[1]))
    found = [e for e in entries if e.polygon.covers(where)]
    if not found:
        raise InputError(f"no listed area at ({point[0]:g}, {point[1]:g}) (see svgshade areas)", source)
    return min(found, key=lambda e: e.size).number


def placed(at: ClickAt, entries: Sequence[AreaEntry], drawing: Drawing, source: str | None = None) -> tuple[Point, ...]:
    """The points a click stands for on ``drawing`` (``entries`` are its areas): a point as
    given; the point of area N; one point in each area of a union or of a group; the point of
    the area an element paints or encloses. More than one point is one form (the first
    point's area and the areas of the rest, :meth:`~svgshade.geometry.areas.InkMap.united`)."""
    if isinstance(at, tuple):
        return (at,)
    if isinstance(at, int):
        return (area_point(entries, at, source),)
    if isinstance(at, AreaUnion):
        return tuple(area_point(entries, n, source) for n in at.numbers)
    return tuple(e.point for e in element_areas(entries, drawing, at, source))


#: An area is a group's when at least this share of it lies in what the group's shapes paint.
GROUP_SHARE = 0.5


def element_areas(
    entries: Sequence[AreaEntry], drawing: Drawing, element_id: str, source: str | None = None
) -> list[AreaEntry]:
    """The areas an ``id:NAME`` click stands for: the one area of the element of that id
    (:func:`element_area`), or, for a group (``<g id="NAME">``), every area that lies mostly
    in what the group's shapes paint, largest first: the group's union, one form."""
    if any(s.element_id == element_id for s in drawing.shapes):
        return [element_area(entries, drawing, element_id, source)]
    members = [s for s in drawing.shapes if element_id in s.groups]
    if not members:
        raise InputError(f"id:{element_id}: no shape or group of the drawing has that id", source)
    painted = shapely.union_all([shape_fill_area(s, drawing.tolerance) for s in members])
    found = [e for e in entries if e.polygon.intersection(painted).area >= GROUP_SHARE * e.polygon.area]
    if not found:
        raise InputError(f"id:{element_id}: the group encloses no area of the drawing", source)
    return found


def element_area(
    entries: Sequence[AreaEntry], drawing: Drawing, element_id: str, source: str | None = None
) -> AreaEntry:
    """The area the element ``element_id`` paints or encloses: of the drawing's areas, the one
    that covers most of the region its outline closes (clones of it included).

    This is the click an object stands for when it is selected (the Inkscape extension):
    its bounding box's centre can fall on a detail or outside a concave shape, its area cannot.
    """
    shapes = [s for s in drawing.shapes if s.element_id == element_id]
    if not shapes:
        raise InputError(f"id:{element_id}: no shape of the drawing has that id", source)
    regions = [shape_fill_area(s, drawing.tolerance) for s in shapes]
    region = shapely.union_all([r for r in regions if not r.is_empty]) if any(not r.is_empty for r in regions) else None
    overlaps = [(e.polygon.intersection(region).area if region is not None else 0.0, e) for e in entries]
    best = max(overlaps, key=lambda pair: pair[0], default=(0.0, None))
    if best[1] is None or best[0] <= 0:
        raise InputError(f"id:{element_id}: the element encloses no area of the drawing", source)
    return best[1]


#: The map's outlines and numbers.
MAP_COLOUR = "#d0208a"
MAP_LAYER_ID = "svgshade-areas"


def map_document(drawing: Drawing, entries: Sequence[AreaEntry]) -> etree._ElementTree:
    """A copy of the drawing with a top layer outlining every area and numbering it at
    its point (the map ``svgshade areas -o MAP.svg`` writes)."""
    tree = output_tree(drawing.document)
    root = tree.getroot()
    nsmap = None if root.nsmap.get("inkscape") == INKSCAPE_NS else {"inkscape": INKSCAPE_NS}
    layer = etree.SubElement(root, f"{{{SVG_NS}}}g", nsmap=nsmap)
    layer.set("id", MAP_LAYER_ID)
    layer.set(GROUPMODE, "layer")
    layer.set(LABEL, "Areas")
    size = map_text_size(drawing)
    decimals = decimals_for(drawing)
    for entry in entries:
        outline = etree.SubElement(layer, f"{{{SVG_NS}}}path")
        outline.set("d", geometry_to_path_data(entry.polygon, decimals))
        outline.set("style", f"fill:none;stroke:{MAP_COLOUR};stroke-width:{size / 12:g};stroke-opacity:0.8")
        label = etree.SubElement(layer, f"{{{SVG_NS}}}text")
        label.set("x", f"{entry.point[0]:.{decimals}f}")
        label.set("y", f"{entry.point[1] + size / 3:.{decimals}f}")
        label.set(
            "style",
            f"font-size:{size:g}px;font-family:sans-serif;font-weight:bold;text-anchor:middle;fill:{MAP_COLOUR};"
            f"stroke:#ffffff;stroke-width:{size / 8:g};paint-order:stroke",
        )
        label.text = str(entry.number)
    return tree


def map_text_size(drawing: Drawing) -> float:
    """The map's number size: a 24th of the drawing's larger side, in user units."""
    return max(drawing.viewbox[2], drawing.viewbox[3]) / 24.0
