"""Palette colours: each tone of a shade painted, opaque, in the tone colour of the paint it lies on.

Ink and paint fills each colour's shadow in that colour's own shadow colour, not a translucent
dark overlay that greys the hues and darkens the outlines. A tone that crosses several paints
(a shade across hair and skin, or across a form's colour bands) is split where the paints meet,
and each piece takes its own paint's tone colour from the :class:`~svgshade.colour.Palette`
(or its model). Over unpainted canvas (line art on the page) the base is the page's white.
"""

from __future__ import annotations

from dataclasses import dataclass

from shapely.geometry.base import BaseGeometry

from ..colour import Palette
from ..geometry.areas import InkMap
from ..geometry.overlay import joined_polygons
from ..paint import HEX_COLOUR
from .engine import Shade

#: The base of a piece over unpainted canvas: the page.
PAGE = "#ffffff"
#: Pieces smaller than this share of their tone are the seams between paints' outlines.
PIECE_CRUMB = 1e-4


@dataclass(frozen=True)
class PaintedPiece:
    """One piece of a shade's tone over one paint: the tone, the paint under it (``base``,
    ``#rrggbb``, or the paint's own key for a gradient), the colour it is painted (``None``:
    the shade's translucent overlay, for a paint that is no flat colour) and its region
    (root user units)."""

    tone: str
    base: str
    colour: str | None
    geometry: BaseGeometry


def painted_pieces(shade: Shade, inkmap: InkMap, palette: Palette) -> list[PaintedPiece]:
    """Every tone of ``shade`` (the shade itself as ``shadow``, then its tones) split by the
    visible paints of ``inkmap`` under it, each piece in its paint's tone colour. Over a paint
    that is no flat colour (a gradient) the piece keeps the translucent overlay."""
    regions = [("shadow", shade.geometry), *((t.name, t.geometry) for t in shade.tones)]
    pieces = []
    for tone, region in regions:
        if region.is_empty:
            continue
        floor = PIECE_CRUMB * region.area
        rest = region
        for index in sorted(inkmap.fill_tree.query(region, predicate="intersects").tolist()):
            fill = inkmap.fills[index]
            if fill.translucent or fill.paint is None:
                continue
            piece = joined_polygons(region.intersection(fill.visible_fill), floor)
            if piece.is_empty:
                continue
            colour = fill.paint[0]  # the paint is (fill, alpha): opaque here
            flat = HEX_COLOUR.fullmatch(colour) is not None
            base = colour.lower()
            pieces.append(PaintedPiece(tone, base, palette.colour(base, tone) if flat else None, piece))
            rest = rest.difference(fill.visible_fill)
        rest = joined_polygons(rest, floor)
        if not rest.is_empty:
            pieces.append(PaintedPiece(tone, PAGE, palette.colour(PAGE, tone), rest))
    return pieces
