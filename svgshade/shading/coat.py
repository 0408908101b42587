"""Palette colours: each tone of a shade painted, opaque, in the tone colour of the paint it lies on.

Ink and paint fills each colour's shadow in that colour's own shadow colour, not a translucent
dark overlay that greys the hues and darkens the outlines. A tone that crosses several paints
(a shade across hair and skin, or across a form's colour bands) is split where the paints meet,
and each piece takes its own paint's tone colour from the :class:`~svgshade.colour.Palette`
(or its model). Over unpainted canvas (line art on the page) the base is the page's white.
A flat paint that is translucent and a paint of its own (a faded layer's, a tint's:
``Painted.own_paint``) lies over the page, or over the paints drawn before its faded group
(``Painted.seen_through``), and what lies under it takes the tone with it: each piece is the
paint's tone colour composited at the paint's opacity over the tone colour of what is under it
(:func:`faded`): the page's, or the background's showing through.

Past the paper: the shading lies on top of the drawing, so an opaque piece would hide the
glazes the artist painted over the paint (a gloss, a glow, a blush: flat translucent fills).
Where one lies over a piece, the piece is split there and painted in its tone colour with the
glaze composited over it, as the drawing paints the glaze over the paint: the gloss stays on
the shaded paint. A glaze with a gradient (a blush, a soft light: Noto's and Fluent's) has no
one colour to composite: it is drawn again over the pieces that cover it, with its own gradient
where the shape's lies (:class:`GlazeCopy`). A glaze with a filter (a blur) is known only by its
unfiltered outline, and is covered as before.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..colour import PAGE, Glaze, Palette, faded, glazed
from ..drawing import Shape
from ..geometry import overlay
from ..geometry.areas import InkMap
from ..geometry.overlay import joined_polygons
from ..geometry.visible import Painted, flat_translucent
from ..io.gradients import PlacedGradient
from ..paint import HEX_COLOUR
from .engine import Shade
from .shadow import Shadow

#: Pieces smaller than this share of their tone are the seams between paints' outlines.
PIECE_CRUMB = 1e-4


@dataclass(frozen=True)
class PaintedPiece:
    """One piece of a shade's tone over one paint: the tone, the paint under it (``base``,
    ``#rrggbb``, or the paint's own key for a gradient), the colour it is painted (``None``:
    the shade's translucent overlay, for a paint that is no flat colour) and its region
    (root user units). Over a gradient, ``gradient`` is that gradient placed where the
    shape's own lies, painted with ``stop_colours``: each stop's tone colour. ``glazes`` are
    the flat translucent fills drawn over the paint there, in painter's order: ``colour`` is
    the tone colour with them composited over it. ``alpha`` is the paint's own: below 1 for a
    translucent paint of its own, whose tone colour is composited over ``under``'s (the page's,
    or a background's showing through the paint's faded group); over a gradient, the opacity
    the gradient piece is drawn at, over a piece in ``under``'s tone colour."""

    tone: str
    base: str
    colour: str | None
    geometry: BaseGeometry
    gradient: PlacedGradient | None = None
    stop_colours: tuple[str, ...] = ()
    glazes: tuple[Glaze, ...] = ()
    alpha: float = 1.0
    under: str = PAGE


@dataclass(frozen=True)
class GlazeCopy:
    """A glaze the artist painted with a gradient over a shade's paint, drawn again over the
    pieces that cover it: where (``geometry``, root user units), its ``gradient`` placed where
    the shape's own lies, and its opacity (``alpha``, its groups' included)."""

    geometry: BaseGeometry
    gradient: PlacedGradient
    alpha: float


@dataclass(frozen=True)
class Coat:
    """A shade's or shadow's palette paint, as the writer draws it: its ``pieces``, then the
    gradient glazes drawn again over them, in painter's order."""

    pieces: tuple[PaintedPiece, ...]
    glazes: tuple[GlazeCopy, ...] = ()


def coat_of(shade: Shade | Shadow, inkmap: InkMap, palette: Palette) -> Coat:
    """``shade``'s palette paint: its :func:`painted_pieces`, and the gradient glazes over them."""
    pieces = painted_pieces(shade, inkmap, palette)
    return Coat(tuple(pieces), tuple(_gradient_glazes(pieces, inkmap)))


def _gradient_glazes(pieces: list[PaintedPiece], inkmap: InkMap) -> list[GlazeCopy]:
    """The glazes with a gradient (unfiltered, placed) over the opaque ones of ``pieces``, each
    where they cover it, in painter's order."""
    covering = [p.geometry for p in pieces if p.colour is not None or p.gradient is not None]
    if not covering:
        return []
    # The fills the pieces touch, asked of them all at once: most drawings have no glaze, and
    # then no union of the pieces is made.
    touched = np.unique(inkmap.fill_tree.query(np.array(covering, dtype=object), predicate="intersects")[1])
    glazes = []
    for i in touched.tolist():  # in painter's order
        fill = inkmap.fills[i]
        if fill.translucent and not fill.shape.filtered and _flat_glaze(fill) is None:
            placed = PlacedGradient.filling(fill.shape)
            if placed is not None:
                glazes.append((fill, placed))
    if not glazes:
        return []
    covered = overlay.union_all(covering)
    floor = PIECE_CRUMB * covered.area
    found = []
    for fill, placed in glazes:
        region = joined_polygons(overlay.intersection(fill.visible_fill, covered), floor)
        if not region.is_empty:
            found.append(GlazeCopy(region, placed, fill.shape.fill_alpha))
    return found


def painted_pieces(shade: Shade | Shadow, inkmap: InkMap, palette: Palette) -> list[PaintedPiece]:
    """Every tone of ``shade`` (the shade itself as ``shadow``, then its tones) split by the
    visible paints of ``inkmap`` under it, each piece in its paint's tone colour; over a
    gradient, the gradient in its stops' tone colours. A cast shadow (a drag's) is painted as
    a shade is: in the shadow tone of the paint it falls on, as ink and paint paints one."""
    regions = [("shadow", shade.geometry), *((t.name, t.geometry) for t in shade.tones)]
    pieces = []
    for tone, region in regions:
        if region.is_empty:
            continue
        floor = PIECE_CRUMB * region.area
        over, rest = _over_paints(region, inkmap, floor)
        for fill, piece in over:
            assert fill.paint is not None  # _over_paints takes painted fills only
            # The paint is (fill, alpha): opaque, or a flat paint of its own (Painted.own_paint),
            # through which the page's tone, or a background's, shows.
            colour, alpha = fill.paint
            for under, part in _by_what_shows_through(fill, piece, floor):
                if HEX_COLOUR.fullmatch(colour) is not None:
                    pieces += _glazed_pieces(tone, colour.lower(), palette, part, inkmap, floor, alpha, under)
                    continue
                if alpha < 1.0:  # a faded gradient: what is under it in its tone, the gradient over it
                    pieces.append(PaintedPiece(tone, under, palette.colour(under, tone), part))
                pieces.append(_over_gradient(tone, colour, fill.shape, palette, part, alpha))
        if not rest.is_empty:
            pieces += _glazed_pieces(tone, PAGE, palette, rest, inkmap, floor)
    return pieces


def _by_what_shows_through(fill: Painted, piece: BaseGeometry, floor: float) -> list[tuple[str, BaseGeometry]]:
    """``piece`` (over ``fill``) split by what shows through the fill (:attr:`Painted.seen_through`),
    each part with the colour under it (the page's outside them; parts under ``floor``
    dropped): the whole piece over the page for a fill that lets nothing through (an opaque
    one, whose tone colour no page's takes part in)."""
    if not fill.seen_through:
        return [(PAGE, piece)]
    found, rest = [], piece
    for seen in fill.seen_through:
        if not rest.intersects(seen.geometry):
            continue
        part = joined_polygons(overlay.intersection(rest, seen.geometry), floor)
        if not part.is_empty:
            found.append((seen.colour, part))
        rest = overlay.difference(rest, seen.geometry)
    rest = joined_polygons(rest, floor)
    return [*found, (PAGE, rest)] if not rest.is_empty else found


def _glazed_pieces(
    tone: str,
    base: str,
    palette: Palette,
    piece: BaseGeometry,
    inkmap: InkMap,
    floor: float,
    alpha: float = 1.0,
    under: str = PAGE,
) -> list[PaintedPiece]:
    """``piece`` of ``tone`` over the flat paint ``base`` (of opacity ``alpha``, over ``under``),
    split where flat glazes lie over it, each part in the tone colour with its glazes
    composited over it (pieces under ``floor`` dropped): one piece where none does, the
    common case."""
    candidates = sorted(inkmap.fill_tree.query(piece, predicate="intersects").tolist())  # painter's order
    over = [(inkmap.fills[i], glaze) for i in candidates if (glaze := _flat_glaze(inkmap.fills[i])) is not None]
    parts: list[tuple[tuple[Glaze, ...], BaseGeometry]] = [((), piece)]
    for fill, glaze in over:
        cut = fill.visible_fill
        split: list[tuple[tuple[Glaze, ...], BaseGeometry]] = []
        for glazes, part in parts:
            if not part.intersects(cut):
                split.append((glazes, part))
                continue
            inside = joined_polygons(overlay.intersection(part, cut), floor)
            outside = joined_polygons(overlay.difference(part, cut), floor)
            split += [(g, p) for g, p in (((*glazes, glaze), inside), (glazes, outside)) if not p.is_empty]
        parts = split
    colour = palette.colour(base, tone)
    if alpha < 1.0:
        colour = faded(colour, palette.colour(under, tone), alpha)
    return [
        PaintedPiece(tone, base, glazed(colour, glazes), part, glazes=glazes, alpha=alpha, under=under)
        for glazes, part in parts
    ]


def _flat_glaze(fill: Painted) -> Glaze | None:
    """``fill`` as a glaze, when it is one of one colour: translucent, flat, unfiltered."""
    if not fill.translucent or fill.paint is None or not flat_translucent(fill.shape):
        return None  # opaque, or a gradient (one that fades is translucent at alpha 1): no one colour
    colour, alpha = fill.paint
    return Glaze(colour.lower(), alpha) if alpha > 0.0 else None  # alphas are kept to 3 decimals


def _over_paints(
    region: BaseGeometry, inkmap: InkMap, floor: float
) -> tuple[list[tuple[Painted, BaseGeometry]], BaseGeometry]:
    """``region`` split by the opaque visible paints under it, in painter's order (pieces
    under ``floor`` dropped), and what lies over no paint.

    Visible fills never overlap, so when what lies outside the first fill under the region is
    a crumb (a shade on one paint, the common case), that fill is the region's one piece:
    the others merely touch it, and the cut that tells so is the only one made."""
    candidates = sorted(inkmap.fill_tree.query(region, predicate="intersects").tolist())
    under = [f for f in (inkmap.fills[i] for i in candidates) if not f.translucent and f.paint is not None]
    pieces: list[tuple[Painted, BaseGeometry]] = []
    rest = region
    for fill in under:
        outside = rest.difference(fill.visible_fill) if rest is region else None  # no piece taken yet
        if outside is not None and outside.area <= floor:
            return [(fill, region)], Polygon()
        piece = joined_polygons(region.intersection(fill.visible_fill), floor)
        if not piece.is_empty:  # what is left is cut only by the fills that take a piece
            pieces.append((fill, piece))
            rest = outside if outside is not None else rest.difference(fill.visible_fill)
    return pieces, joined_polygons(rest, floor)


def _over_gradient(
    tone: str, value: str, shape: Shape, palette: Palette, piece: BaseGeometry, alpha: float = 1.0
) -> PaintedPiece:
    """A piece of ``tone`` over ``shape``, filled with gradient ``value``: the same gradient where
    the shape's lies, each stop in its colour's tone colour (a colour designer's sheet gives
    every stop's colour its tones, as it gives a flat paint's). A gradient that cannot be
    placed (no paint space read, a share of the viewport) keeps the translucent overlay.

    A faded gradient (``alpha`` below 1, a faded group's) is painted at its opacity over a piece
    in the tone colour of what is under it, as the drawing paints the gradient over the page:
    the two composite as a flat faded paint's one colour does (:func:`faded`), stop by stop.

    The gradient is opaque: one that fades out (Fluent's and Noto's shading layers: a colour to
    transparent) is translucent in the visible map, so the piece over it is over the paint
    that shows through it."""
    placed = PlacedGradient.filling(shape)
    if placed is None:
        return PaintedPiece(tone, value, None, piece)
    colours = tuple(palette.colour(c, tone) if HEX_COLOUR.fullmatch(c) else c for _, c, _ in placed.stops)
    return PaintedPiece(tone, value, None, piece, placed, colours, alpha=alpha)
