"""Areas: the closed pieces of canvas a paint bucket sees, around a click.

Units are the drawing's root user units throughout; points are ``(n, 2)``
float arrays. The boundary of an area is the drawing's ink (:mod:`svgshade.geometry.ink`).
An :class:`Area` is the connected piece of ink-free canvas around a click;
it must be bounded, or the click was on the background or in an open area.
Holes smaller than :data:`DETAIL_FRACTION` of the area are details (eyes,
buttons): the shade walks under them.
"""

from __future__ import annotations

import colorsys
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property, partial

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..colour import oklab, srgb
from ..drawing import Drawing, Point, Shape
from ..errors import InputError, SeedError
from ..io.gradients import opaque_stop_colours
from ..io.layers import DEFAULT_INVISIBLE_LAYER
from ..paint import HEX_COLOUR
from . import overlay
from .canvas import UnpaintedCanvas
from .gaps import HINT_LIMIT, GapCloser, gap_closers, suggested_size
from .ink import clip_region, shape_fill_area, shape_ink
from .parts import InkLine, Parts, lined_parts, parts_of, waist_between
from .rays import Walls
from .surface import Heights, Surface, SurfaceMemo, exact_key, heights, inflate
from .visible import NO_FILL, NO_INK, Painted, PaintKey, computed_or_left_out, paint_in_order

#: The paper's "pixel" (minimum search interval, bilateral sigma_1) is this
#: fraction of the square root of the clicked area, so shading is scale invariant.
PIXEL_PER_ROOT_AREA = 1.0 / 200.0
#: A hole of the area smaller than this fraction of the area's outline is a
#: detail (an eye, a button): the shade passes under it instead of stopping.
DETAIL_FRACTION = 0.25
#: A shape painted over an area with at least this share of its footprint inside the
#: silhouette of the shapes that make the area is a detail of it (eyes, spots, gloss).
DETAIL_INSIDE = 0.9
#: A shape painted over an area that runs along more than this share of the area's rim
#: is its outline, not a detail.
DETAIL_RIM = 0.5
#: A visible piece of one paint: its paint, and its polygon (root user units).
_Piece = tuple[PaintKey, Polygon]

#: In a part one outline encloses, a piece of another paint at least this share of the part
#: is a band of it (the shade crosses it); a smaller one is a detail (cut out).
BAND_FRACTION = 0.1
#: Bands are tones of one colour: their hues lie within this arc (degrees)...
BAND_HUE_DEGREES = 30.0
#: ...or they are all greys, of a saturation (HSV) under this.
BAND_GREY_SATURATION = 0.12
#: In flat art (no outline between them), a band drawn over a piece of another tone of its
#: colour runs along the rim of that piece's shapes for at least this share of its own rim:
#: an artist's shade band on a nose, a lemon, a pear (0.31-0.61 on EmojiOne's). A muzzle
#: (0.03), an eye patch (0) or a pineapple's scale (at most 0.28) is a shape on the part.
BAND_RIM_SHARE = 0.3
#: A shape of a tone of its colour drawn over another that lies within it by this share or
#: more, both along the rim of the two, is the other's upper band and the other its underside
#: (:meth:`InkMap._underside_part`: Twemoji's frog's head over its pale body, 0.87).
UNDERSIDE_INSIDE = 0.75
#: ...and its hue within this many degrees of the other's, or both near greys: a pale underside
#: is its body's hue paled (the frog's: 1 degree; a lion's muzzle: 2), where hair over a face of
#: a near hue is another stuff (Twemoji's blonde hair and skin: 11 to 18).
UNDERSIDE_HUE_DEGREES = 6.0
#: ...and its value (HSV) is at least this share of the part's, or the part's of its: a
#: painted shadow keeps 0.63-0.94 of its colour's (issue 26's hand-painted frame).
BAND_VALUE_RATIO = 0.5
#: A band of flat art smaller than :data:`BAND_FRACTION` of its part, down to this share of
#: it, is a band still when it runs along the part's rim for at least
#: :data:`RIM_BAND_SHARE` of its own: a thin crescent drawn along the rim, as Noto draws an
#: orange one along the lower rim of each face (4.5% of the face, 0.52 of its rim on the
#: face's). A shape that small that only touches the rim (a spot, an ear's tip) is a detail.
RIM_BAND_FRACTION = 0.02
RIM_BAND_SHARE = 0.45
#: Two paints of flat art that meet with no line between, their colours nearer than this in
#: OKLab (about a just noticeable difference), are steps of one gradient drawn in shapes: the
#: eye sees no edge between them. Noto's stepped glows step by 0.005-0.008; an artist's shade
#: band lies 0.045 from its part, a muzzle 0.08.
GRADIENT_STEP = 0.02
#: ...and a gradient is at least this many paints, each a step from the next: two paints that
#: near are two parts the artist told apart (Twemoji's fox's ears and face, 0.010 apart).
GRADIENT_PAINTS = 3
#: Two pieces of paint share an edge when their rims run together for this share of the
#: shorter rim: a band along its part, not pieces meeting at a corner.
EDGE_SHARED = 0.05
#: Bands of other colours in a part one outline encloses, all along its outline, are stripes of
#: colour on one form when there are at least this many paints (:func:`_stripes`).
STRIPE_PAINTS = 3
#: A part one outline encloses is a coloured part when at most this share of it is unpainted.
PART_UNPAINTED = 0.02
#: Another piece of the same paint larger than this share of the area, touching a shape
#: painted over the area, means that shape divides the area: it is no detail.
DIVIDES = 0.01
#: A detail this elongated (:func:`_elongation`: about a line thirteen times as long as it is
#: wide; OpenMoji's frog's smile is 5.7) is a line drawn on the form: a crease, when creases
#: are asked for. A band of teeth (4.5) or a tongue (3) is a shape, not a line.
CREASE_ELONGATION = 5.0
#: A form runs on under the shapes in front of it when that adds more than this share of it.
HIDDEN_FRACTION = 0.01
#: What of an area's form runs on past its outline, in pieces thinner on average (twice the
#: area over the perimeter) than this share of the square root of the part's area, is the
#: fill under the part's own outline line, not under a shape in front (:func:`_run_on_as`).
RUN_ON_WIDTH_FRACTION = 0.05
#: A detail an area walks under that its part does not hold is its form run on under a shape
#: with a line of its own when it is at least this share of the part's square root wide on
#: average (Streamline's penguin's face: 0.75); a strip (the mushroom's spot rim: 0.09) is not.
DETAIL_RUN_ON_WIDTH = 0.25
#: A fill in front that a line's ink parts from an area covers its form out to this many of
#: the line's widths (:meth:`InkMap._in_front_across_ink`): the line between, and a margin.
ACROSS_INK_WIDTHS = 1.5
#: A shape in front whose part over a form is at most this share of the square root of the
#: form's silhouette wide on average (twice its area over its perimeter) is a strip on the
#: form, whatever lies past it: a guide dog's harness strap (0.04), where a shirt over a skin
#: shape hides a part half as wide as the skin shape is tall (0.3).
THIN_COVER = 0.08
#: ...and a shape in front that lies on the form by at least :data:`BAND_INSIDE` of its area
#: and hides a band of it at most this share wide is a band across the form, though what
#: lies past it is more than a strip's end (a thread wound round a spool, its loose end
#: hanging past it: 0.14), where a shirt's part is twice as wide (0.3).
BAND_COVER = 0.18
BAND_INSIDE = 0.5
#: Where the part of a form hidden under the shapes in front joins pieces of it that show
#: elsewhere, pieces of at most this share of the largest are peeks of one form (a chin under
#: a muzzle, a crumb between a stripe and the outline): the form runs on through them.
PEEK_FRACTION = 0.1


class Form:
    """What an artist shades as one thing: the silhouette a surface is inflated from, and
    that surface (:mod:`svgshade.geometry.surface`), built on first use and kept.

    An area's form is its outline with the holes that bound it (a ring's hole) and
    without its details: eyes, spots and gloss painted over it never shape the surface.
    Every copy of an area made for another click in it shares its form, so a relight or
    another click only re-thresholds the kept normals.
    """

    def __init__(
        self, silhouette: BaseGeometry, creases: BaseGeometry | None = None, parts: Parts | None = None
    ) -> None:
        self.silhouette = silhouette
        self.creases = creases  # lines drawn inside it that fold its surface (svgshade.geometry.surface.inflate)
        self.parts = parts  # its necks, which part its surface (svgshade.geometry.parts)
        self._surface: Surface | None = None
        self._heights: Heights | None = None
        self._shaped: dict[tuple[bytes, bool], Form] = {}  # with creases or parts: by the creases' geometry, parted
        self._part_heights: dict[bytes, Heights] = {}  # a part's own heights, by its geometry

    @property
    def heights(self) -> Heights:
        """The form's heights (:func:`svgshade.geometry.surface.heights`), built once."""
        if self._heights is None:
            self._heights = heights(self.silhouette)
        return self._heights

    def part_heights(self, part: BaseGeometry) -> Heights:
        """The heights of ``part`` of the form (a lock of hair drawn over the face, of the hair
        drawn behind it) as a volume of its own, built once for each part."""
        key = exact_key(part)
        found = self._part_heights.get(key)
        if found is None:
            found = self._part_heights[key] = heights(part)
        return found

    @property
    def surface(self) -> Surface:
        """The inflated surface, built once."""
        return self.surface_from(None)

    def surface_from(self, memo: SurfaceMemo | None) -> Surface:
        """The inflated surface, built once; taken from ``memo`` when an earlier frame of
        the same run had this very form."""
        if self._surface is None:
            if memo is None:
                self._surface = inflate(self.silhouette, creases=self.creases, parts=self.parts)
            else:
                self._surface = memo.inflated(self.silhouette, self.creases, self.parts)
        return self._surface

    def shaped(self, lines: Sequence[Polygon] = (), parted: bool = False) -> Form:
        """This form with ``lines`` (polygons inside it) as creases of its surface and, when
        ``parted``, its necks parting it (:func:`svgshade.geometry.parts.parts_of`), kept:
        every copy of an area shares its form, and so its shaped forms. With neither (no lines,
        or no necks to part), the form itself, whose surface may be built already."""
        parts = self.necks if parted else None
        if not lines and parts is None:
            return self
        creases = shapely.union_all(list(lines)) if lines else None
        key = (exact_key(creases), parts is not None)
        if key not in self._shaped:
            self._shaped[key] = Form(self.silhouette, creases, parts)
        return self._shaped[key]

    @cached_property
    def necks(self) -> Parts | None:
        """What the form's thin necks part it into (:func:`svgshade.geometry.parts.parts_of`),
        found once for every set of creases."""
        return parts_of(self.silhouette)

    def __getstate__(self) -> dict[str, object]:
        # The surface is rebuilt where it is needed rather than sent to another process.
        return {"silhouette": self.silhouette, "creases": self.creases, "parts": self.parts, "_surface": None,
                "_heights": None, "_shaped": {}, "_part_heights": {}}  # fmt: skip


@dataclass(frozen=True)
class Stratum:
    """A part of an area painted at one step of the painter's order: what ``order``'s shape
    (its place in the painter's order) leaves visible of its paint in the area, ``region``
    (root user units). Hair drawn in two shapes of one paint, one behind the head and a lock
    over the face, makes one area of two strata."""

    order: int
    region: BaseGeometry


@dataclass(frozen=True, eq=False)
class Area:
    """A closed area of the drawing, as a paint bucket clicked at ``seed`` sees it.

    ``polygon`` is the ink-free region (its holes are the ink and shapes inside
    it); ``outline`` is the same without holes. ``walls`` are the edges a shade
    walk respects: the outline and the holes that are not details. ``pixel``
    is the paper's pixel for this area, in user units. ``form`` is what the
    surface construction inflates (:class:`Form`). ``order`` is the painter's order of the
    paint it was found on (what is drawn later lies in front), ``None`` on bare canvas;
    ``strata`` its parts at each order, when the shapes of its paint lie at more than one
    (empty when they do not: then ``order`` is where all of it lies).
    """

    seed: Point
    polygon: Polygon
    outline: Polygon
    walls: Walls
    details: tuple[Polygon, ...]
    pixel: float
    form: Form
    order: int | None = None
    strata: tuple[Stratum, ...] = ()
    #: Parts of the area its own lines close off (:func:`svgshade.geometry.parts.lined_parts`:
    #: an arm drawn over the body by two lines run in from the outline), in front of the rest.
    front_parts: tuple[Polygon, ...] = ()

    @cached_property
    def box(self) -> tuple[float, float, float, float]:
        """The area's bounds (xmin, ymin, xmax, ymax), kept: cast shadows ask them of every pair."""
        x0, y0, x1, y1 = self.outline.bounds
        return (x0, y0, x1, y1)

    @property
    def places(self) -> tuple[Stratum, ...] | None:
        """The area's parts by their place in the painter's order: its :attr:`strata`, or all of
        it at :attr:`order` when its paint's shapes lie at one place; ``None`` on bare canvas,
        which has no place."""
        if self.strata:
            return self.strata
        return None if self.order is None else (Stratum(self.order, self.polygon),)

    @property
    def crease_lines(self) -> tuple[Polygon, ...]:
        """The details drawn as open lines (a nose, a fold, a seam: elongated past
        :data:`CREASE_ELONGATION`), which may crease the form's surface (``--creases``). A
        closed outline drawn on the form (a mouth's, its ink a ring) is a feature, not a fold."""
        return tuple(d for d in self.details if not d.interiors and _elongation(d) > CREASE_ELONGATION)

    def contains(self, points: np.ndarray) -> np.ndarray:
        """Boolean (n,) mask of ``points`` (n, 2) inside the area."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return shapely.contains_xy(self.polygon, pts[:, 0], pts[:, 1])


@dataclass(frozen=True)
class _Painting:
    """How a piece of one paint is painted: the fills of the paint that paint it (``makers``),
    their ``silhouette`` (their whole fills, hidden parts included), the shapes painted ``over``
    it after the lowest of them, and for each of those its part within the silhouette when it
    is a detail (:func:`_detail_part`; ``None``: an occluder)."""

    makers: tuple[Painted, ...]
    silhouette: BaseGeometry
    over: tuple[Painted, ...]
    details: tuple[BaseGeometry | None, ...]

    @property
    def under(self) -> BaseGeometry | None:
        """The details' parts as one geometry, what the area walks under; ``None`` for none."""
        given = [g for g in self.details if g is not None]
        return overlay.union_all(given) if given else None

    @property
    def lowest(self) -> int:
        """The painter's place of the lowest of the makers: what is painted after it is over."""
        return min(f.order for f in self.makers)

    @property
    def occluders(self) -> list[Painted]:
        """The shapes over the piece with an opaque fill that are no details: they hide the form."""
        return [
            d
            for d, part in zip(self.over, self.details, strict=True)
            if part is None and d.paint is not None and not d.translucent
        ]

    @property
    def lines(self) -> list[Painted]:
        """The shapes over the piece with no fill that are no details: lines drawn over it."""
        return [d for d, part in zip(self.over, self.details, strict=True) if part is None and d.paint is None]


@dataclass(frozen=True)
class Bounds:
    """Which ink bounds areas: the bounding layers (``None``: all), casefolded and sorted,
    the invisible-lines layer, and the gaps closed (up to this many user units). One value
    from the command line or job to every stage that finds areas, and the key their ink
    maps are kept under (:class:`svgshade.geometry.analysis.Analysis`). ``spelled`` is the
    layers as the user wrote them, for messages; it is not part of the key."""

    layers: tuple[str, ...] | None
    invisible_layer: str
    close_gaps: float = 0.0
    spelled: tuple[str, ...] = field(default=(), compare=False)

    @classmethod
    def of(
        cls,
        layers: Sequence[str] | None = None,
        invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
        close_gaps: float = 0.0,
    ) -> Bounds:
        chosen = tuple(sorted(label.casefold() for label in layers)) if layers else None
        return cls(chosen, invisible_layer.casefold(), float(close_gaps), tuple(layers or ()))

    def check(self, drawing: Drawing) -> None:
        """Raise :class:`InputError` naming the drawing when a bounding layer is not in it,
        or the gap size is not a size."""
        for label in self.spelled:
            if not drawing.has_layer(label):
                known = ", ".join(repr(label) for label in drawing.layer_labels) or "none"
                raise InputError(f"no layer labelled '{label}' (layers: {known})", drawing.source)
        if not (math.isfinite(self.close_gaps) and self.close_gaps >= 0):
            raise InputError(f"a gap size is a number of user units, 0 or more, got {self.close_gaps}")


#: All the drawing's ink bounds areas; the default invisible-lines layer; no gap closed.
ALL_INK = Bounds.of()


class InkMap:
    """What bounds areas in a drawing (for one choice of layers), indexed for area look-ups.

    Built on the drawing's visible map (:mod:`svgshade.geometry.visible`): ``painted``
    are the bounding shapes in painter's order; ``ink`` the visible strokes,
    invisible lines and closed gaps; ``fills`` the visible fills; ``canvas`` the
    unpainted canvas they leave (:mod:`svgshade.geometry.canvas`); ``protect`` is ink the
    shades must not paint over although it does not bound them (the shapes of
    layers left out by ``layers``); ``extent`` is (xmin, ymin, xmax, ymax) of it all.

    An ink map keeps the areas it has found (``areas_found``, by detail
    fraction): a click in a known area (the same area under a light change,
    propagation candidates) reuses it. That cache is the one thing that changes.
    """

    def __init__(
        self,
        drawing: Drawing,
        painted: list[Painted],
        walls: list[BaseGeometry],
        protect: BaseGeometry | None,
        close_gaps: float = 0.0,
        left_out: tuple[str, ...] = (),
    ) -> None:
        self.tolerance = drawing.tolerance  # not the drawing: an ink map is sent to sweeps' workers
        self.left_out = left_out  # a line naming each shape GEOS failed on, repairs and all: it bounds nothing
        self.painted = painted
        strokes = tuple([p.visible_stroke for p in painted if not p.visible_stroke.is_empty] + walls)
        self.close_gaps = close_gaps
        self.closers: list[GapCloser] = []
        if close_gaps > 0:
            self.closers = gap_closers(painted, strokes, close_gaps, drawing.tolerance)
        self.ink = strokes + tuple(c.ink(drawing.tolerance) for c in self.closers)
        self.ink_tree = shapely.STRtree(self.ink)
        self.fills = tuple(p for p in painted if p.paint is not None and not p.visible_fill.is_empty)
        self.fill_tree = shapely.STRtree([p.visible_fill for p in self.fills])
        # Each paint's fills, in painter's order, and the translucent ones: a question about
        # one paint must not walk every fill, since traced art has a paint for nearly every
        # shape (a vectorised logo: 3,683 shapes in 1,978 paints, and listing its areas
        # walked 7 million fills).
        self.fills_by_paint: dict[PaintKey, list[Painted]] = {}
        for f in self.fills:
            assert f.paint is not None
            self.fills_by_paint.setdefault(f.paint, []).append(f)
        # The translucent fills whose edges bound areas (visible's rule): not those that fade
        # out before their outline (a blush over a cheek leaves the face one area).
        self.veils = tuple(f for f in self.fills if f.translucent and f.edge_seen)
        drawn = self.ink + tuple(p.visible_fill for p in self.fills)
        self.protect = protect
        if drawn:
            xs = shapely.bounds(np.array(drawn, dtype=object))
            self.extent = (float(xs[:, 0].min()), float(xs[:, 1].min()), float(xs[:, 2].max()), float(xs[:, 3].max()))
        else:
            self.extent = drawing.bounds
        # Past the rule that every fill bounds the canvas: a veil over it (a translucent
        # gradient, a thermometer's glass within its outline) hides nothing, and the canvas
        # seen through it is the canvas, bounded by the ink and the paint around it. The coat
        # draws such a veil again over a shade there (a gradient glaze), as over a paint.
        obstacles = self.ink + tuple(p.visible_fill for p in self.fills if not p.translucent)
        self.canvas = UnpaintedCanvas(obstacles, self.extent, drawing.tolerance)
        self.areas_found: dict[float, list[Area]] = {}
        self._paint_regions: dict[PaintKey, BaseGeometry] = {}
        self._paint_pieces: dict[PaintKey, list[Polygon]] = {}
        self._unions: dict[tuple[float, ...], Area] = {}
        # The form of each piece of a paint that veils cut into areas, by the paint, the piece's
        # place among its region's pieces and the detail fraction: every area cut from it
        # shares it, and so its surface.
        self._forms_under_veils: dict[tuple[PaintKey, int, float], Form] = {}
        # Every form a piece runs on as, by its silhouette normalized (:meth:`_kept_form`): the
        # pieces of one shape that the shapes over it divide each find the shape's silhouette,
        # and share one form, and so one surface, whichever of them built it.
        self._forms_by_silhouette: dict[bytes, Form] = {}
        # The pieces whose form is being found for another (:meth:`_form_of_piece`): two pieces
        # that each name the other's form must not ask for it without end.
        self._forms_being_found: set[tuple[float, float, float]] = set()
        # The touching tones of each piece asked (:meth:`_touching_tones`), with the piece.
        self._tones_touching: dict[tuple[PaintKey, int], tuple[Polygon, list[_Piece]]] = {}
        # Each clip's region, by what its rings are (:meth:`_clip_of`).
        self._clips: dict[bytes, BaseGeometry | None] = {}
        # The parts a gradient drawn in shapes makes that are being found (:meth:`_stepped_part`):
        # an area asked for inside one meanwhile (a piece's form, shared with a larger piece) is
        # its piece's own, neither joined again nor kept.
        self._stepping: list[Polygon] = []

    @classmethod
    def build(cls, drawing: Drawing, bounds: Bounds = ALL_INK) -> InkMap:
        """The ink map of ``drawing`` bounded by ``bounds`` (its layers, its invisible-lines
        layer, its gaps closed), built now: :meth:`Analysis.inkmap
        <svgshade.geometry.analysis.Analysis.inkmap>` builds each once."""
        tol = drawing.tolerance
        layers, invisible_layer = bounds.layers, bounds.invisible_layer
        bounding: list[tuple[int, Shape]] = []
        walls: list[BaseGeometry] = []
        protect: list[BaseGeometry] = []
        # Paint of another layer drawn under the bounding line art (a colour layer under an
        # ink layer) is what a shade lies on: only paint drawn after the first bounding shape
        # (details over it) is kept free of shade. Other layers' strokes always are.
        first = next(
            (i for i, s in enumerate(drawing.shapes) if layers is None or any(s.in_layer(n) for n in layers)),
            len(drawing.shapes),
        )
        left_out: list[str] = []
        for order, shape in enumerate(drawing.shapes):
            if shape.in_layer(invisible_layer):
                # Invisible lines close areas even in a hidden layer, and are never drawn.
                walls.extend(computed_or_left_out(partial(shape_ink, shape, tol, as_wall=True), NO_INK, left_out))
            elif shape.hidden:
                continue
            elif layers is None or any(shape.in_layer(name) for name in layers):
                bounding.append((order, shape))
            else:
                protect.extend(computed_or_left_out(partial(shape_ink, shape, tol), NO_INK, left_out))
                if shape.fill is not None and order > first:
                    protect.append(computed_or_left_out(partial(shape_fill_area, shape, tol), NO_FILL, left_out))
        painted = paint_in_order(bounding, tol)
        left_out += [p.left_out for p in painted if p.left_out is not None]
        protected = shapely.union_all(protect) if protect else None
        return cls(drawing, painted, walls, protected, bounds.close_gaps, tuple(left_out))

    def area_at(self, seed: Sequence[float], detail_fraction: float = DETAIL_FRACTION) -> Area:
        """The closed area around ``seed`` (x, y), as a paint bucket sees it.

        On a visible fill, the connected piece of that paint (the same paint of
        neighbouring shapes included) free of ink, with the shapes painted over
        it that are details walked under. On unpainted canvas, the piece free of
        ink and fills, which must not reach past the drawing. Raises
        :class:`SeedError` when the seed is on ink, or its piece is open.
        """
        sx, sy = float(seed[0]), float(seed[1])
        where = f"seed ({sx:g}, {sy:g})"
        if not (math.isfinite(sx) and math.isfinite(sy)):
            raise SeedError(f"{where} is not a finite point")
        point = shapely.Point(sx, sy)
        known = self.areas_found.setdefault(detail_fraction, [])
        for area in known:
            if area.polygon.contains(point):
                return replace(area, seed=(sx, sy))
        if any(self.ink[i].covers(point) for i in self.ink_tree.query(point)):
            raise SeedError(f"{where} is on a line of the drawing; click inside an area")
        under = [self.fills[i] for i in self.fill_tree.query(point) if self.fills[i].visible_fill.covers(point)]
        opaque = [f for f in under if not f.translucent]
        stepping = any(p.covers(point) for p in self._stepping)
        if opaque:
            area = self._area_on_paint((sx, sy), point, opaque[0], detail_fraction, stepping)
        else:
            piece = None if self.canvas.surely_open(point) else self.canvas.piece_at(point)
            if piece is None and under:  # translucent paint over open canvas: nothing to shade
                raise SeedError(
                    f"{where} is on translucent paint ({under[-1].shape.describe()}) over no opaque paint: "
                    "a shade lies on an opaque paint or on a closed area of canvas"
                )
            if piece is None:
                raise SeedError(f"{where} {self._leak_hint((sx, sy), point, where)}")
            area = make_area((sx, sy), piece, detail_fraction)
        area = replace(area, form=self._kept_form(area.form))
        if not stepping:
            known.append(area)
        return area

    def _area_on_paint(
        self, seed: Point, point: shapely.Point, top: Painted, detail_fraction: float, stepping: bool
    ) -> Area:
        """The area a click at ``point`` on the opaque paint ``top`` finds: the part its outline
        encloses, its bands or its gradient's steps make, when it is one of those; otherwise
        the painted area, with the form of what it lies across when it is paint on a form."""
        area = self._painted_area(seed, point, top, detail_fraction)
        part = self._outlined_part(area, point, detail_fraction)
        if part is None:
            # The parts that pieces of several paints make, asked in turn; a gradient's steps
            # not while one is being found (:attr:`_stepping`).
            finders = [self._banded_part, self._underside_part, self._clipped_stripes]
            if not stepping:
                finders.append(self._stepped_part)
            joined = next((j for find in finders if (j := find(area, point, top, detail_fraction)) is not None), None)
            if joined is not None:
                part, area = joined  # the part, and the painted area of the piece it runs on as
        if part is None:
            return replace(self._on_the_form_beneath(area, top, detail_fraction), order=top.order)
        return replace(_run_on_as(part, area), order=top.order)

    def _underside_part(
        self, area: Area, point: shapely.Point, top: Painted, detail_fraction: float
    ) -> tuple[Area, Area] | None:
        """The part a shape of a tone of its colour makes with the shape it is drawn over,
        around a painted ``area`` (``top``'s paint at ``point``), with the painted area of the
        clicked piece; ``None`` when the area makes none.

        Past :meth:`_banded_part`, whose band lies within the part: flat art also draws a
        body's pale underside as a shape under the body (Twemoji's frog: a pale ellipse, and
        the green head over it, reaching past it at the eyes, its lower edge the mouth). Each
        domed on its own: the head took a second shadow all along its mouth, a band on the lit
        side of the frog. So two touching pieces of tones of one hue (within
        :data:`UNDERSIDE_HUE_DEGREES`, or greys) are one part when the
        upper shape lies within the lower by :data:`UNDERSIDE_INSIDE` but reaches past it (a
        shape wholly within is a band of it, or paint on it), each piece runs along the
        rim of the two for :data:`BAND_RIM_SHARE` of its own and each is a band of them
        (:data:`BAND_FRACTION`). A face over a mane of its tone is not: the mane shows all
        round it, and the face meets no rim."""
        assert top.paint is not None
        clicked: _Piece = (top.paint, area.polygon)
        for other in self._touching_tones(*clicked):
            if not _flat_tones(top.paint[0], other[0][0], UNDERSIDE_HUE_DEGREES):
                continue
            whole = clicked[1].area + other[1].area
            if min(clicked[1].area, other[1].area) < BAND_FRACTION * whole:
                continue
            makers = {piece: self._makers_of(piece) for piece in (clicked, other)}
            if not all(makers.values()):
                continue
            upper, lower = sorted((clicked, other), key=lambda piece: -max(f.order for f in makers[piece]))
            upper_fill = overlay.union_all([f.fill for f in makers[upper]])
            lower_fill = overlay.union_all([f.fill for f in makers[lower]])
            inside = overlay.intersection(upper_fill, lower_fill).area / upper_fill.area
            if not UNDERSIDE_INSIDE <= inside < DETAIL_INSIDE:
                continue  # apart, or within it: a band of it (_banded_part), or paint on it
            rim = overlay.union(clicked[1], other[1]).boundary.buffer(2.0 * self.tolerance)
            if min(_rim_share(g, rim) for _, g in (clicked, other)) >= BAND_RIM_SHARE:
                return self._joined_part(area.seed, point, [clicked, other], detail_fraction)
        return None

    def _clipped_stripes(
        self, area: Area, point: shapely.Point, top: Painted, detail_fraction: float
    ) -> tuple[Area, Area] | None:
        """The part that stripes of several paints make around a painted ``area`` (``top``'s
        paint at ``point``) where one clip path or mask clips them all and they fill it, with
        the painted area of the clicked stripe; ``None`` otherwise.

        Past :func:`_stripes`, which finds stripes inside an outline: flat art has none, and
        draws a round flag, a badge or a striped ball as bands side by side, each clipped to
        one disc (circle-flags' masks). Each band domed on its own, a shade along its lower
        edge and a highlight at its end (stripes along the light). So the pieces of a clip's
        shapes are one part, the clip's shape, when they fill it (but for
        :data:`PART_UNPAINTED`), two paints or more are bands of it (each at least
        :data:`BAND_FRACTION`) and every band runs along its rim: thinner stripes along the rim
        are of it too, smaller pieces inside (a star, an emblem) are details, and a band inside
        it (a lens in a frame) means parts of their own, as a whole drawing clipped to its
        artboard has (its figure away from the rim)."""
        key = _clip_key(top)
        clip = None if key is None else self._clip_of(key, top)
        if key is None or clip is None or clip.area <= 0 or area.polygon.area < RIM_BAND_FRACTION * clip.area:
            return None  # unclipped, or no stripe of its clip (a tile of a mosaic): asked first, as cheap
        rim = clip.boundary.buffer(self.tolerance)

        def on_rim(g: Polygon) -> bool:
            return _meets(g, rim, self.tolerance)

        if not on_rim(area.polygon):
            return None
        paints = dict.fromkeys(f.paint for f in self._fills_by_clip[key] if not f.translucent and f.paint is not None)
        reach = clip.buffer(self.tolerance)
        shapely.prepare(reach)
        pieces = [(paint, g) for paint in paints for g in self.paint_pieces(paint) if shapely.contains(reach, g)]
        if sum(g.area for _, g in pieces) < (1.0 - PART_UNPAINTED) * clip.area:
            return None
        bands = [(paint, g) for paint, g in pieces if g.area >= BAND_FRACTION * clip.area]
        if len({paint for paint, _ in bands}) < 2 or not all(on_rim(g) for _, g in bands):
            return None
        # Thinner stripes along the rim are of it too (a flag's white fimbriations between its
        # bands, down to RIM_BAND_FRACTION of it): the bands are joined through them.
        stripes = [(paint, g) for paint, g in pieces if g.area >= RIM_BAND_FRACTION * clip.area and on_rim(g)]
        clicked = next(((paint, g) for paint, g in stripes if g.covers(point)), None)
        if clicked is None:
            return None
        joined = [clicked, *(s for s in stripes if s is not clicked)]
        return self._joined_part(area.seed, point, joined, detail_fraction)

    def _clip_of(self, key: bytes, fill: Painted) -> BaseGeometry | None:
        """Where ``fill``'s clip paths and masks (``key``, :func:`_clip_key`) let it paint, kept
        by what they are: shapes under one group's clip share it."""
        if key not in self._clips:
            self._clips[key] = clip_region(fill.shape, self.tolerance)
        return self._clips[key]

    @cached_property
    def _fills_by_clip(self) -> dict[bytes, list[Painted]]:
        """The fills under each clip (by :func:`_clip_key`), in painter's order."""
        found: dict[bytes, list[Painted]] = {}
        for fill in self.fills:
            key = _clip_key(fill)
            if key is not None:
                found.setdefault(key, []).append(fill)
        return found

    def _kept_form(self, form: Form) -> Form:
        """The form kept for ``form``'s silhouette (normalized: the same shape, however its
        union was ordered), ``form`` itself the first time."""
        key = exact_key(shapely.normalize(form.silhouette))
        return self._forms_by_silhouette.setdefault(key, form)

    def _leak_hint(self, seed: Point, point: shapely.Point, where: str) -> str:
        """Why an unpainted area is open, with the narrowest gap whose closing closes it."""
        plain = "is not inside a closed area (it is on the background, or the area around it is open)"
        x0, y0, x1, y1 = self.extent
        if not (x0 < seed[0] < x1 and y0 < seed[1] < y1):
            return plain
        closers = self.hint_closers

        def closed_by(count: int) -> bool:
            walls = shapely.union_all([c.ink(self.tolerance) for c in closers[:count]])
            return self.canvas.piece_at(point, walls) is not None

        if not closers or not closed_by(len(closers)):
            return plain
        low, high = 1, len(closers)  # the fewest narrowest closers that close it
        while low < high:
            middle = (low + high) // 2
            if closed_by(middle):
                high = middle
            else:
                low = middle + 1
        gap = closers[low - 1]
        mx, my = gap.middle
        return (
            f"is in an area that leaks through a gap of about {gap.width:.2g} units near ({mx:.1f}, {my:.1f}); "
            f"try --close-gaps {suggested_size(gap.width):g}"
        )

    def united(self, seeds: Sequence[Sequence[float]], detail_fraction: float = DETAIL_FRACTION) -> Area:
        """The areas around ``seeds`` as one form (``--seed area:2+3+6``), for when the form
        an artist means is not the one found: its surface is inflated from their union, the
        shade crosses all of them. They must touch (ink between them keeps them apart: a
        ``SeedError`` says which). Kept, so another light on the same union re-thresholds it."""
        areas = [self.area_at(seed, detail_fraction) for seed in seeds]
        key = (detail_fraction, *sorted({id(a.form) for a in areas}))
        known = self._unions.get(key)
        if known is not None:
            return replace(known, seed=areas[0].seed)
        union = overlay.union_all([a.polygon for a in areas])
        # Neighbours that share an edge can leave a sliver of rounding between them.
        closed = union.buffer(self.tolerance * 1e-3).buffer(-self.tolerance * 1e-3)
        joined = next((g for g in (union, closed) if isinstance(g, Polygon)), None)
        if joined is None:
            apart = [f"({a.seed[0]:g}, {a.seed[1]:g})" for a in areas]
            raise SeedError(f"the areas at {', '.join(apart)} do not touch: a form of several areas is one piece")
        details = [d for a in areas for d in a.details]
        under = overlay.difference(overlay.union_all(details), joined) if details else None
        area = make_area(areas[0].seed, joined, detail_fraction, under=under if under and not under.is_empty else None)
        self._unions[key] = area
        return area

    @cached_property
    def hint_closers(self) -> list[GapCloser]:
        """Every gap up to :data:`HINT_LIMIT` of the ink's diagonal, narrowest first: what a
        leak's hint picks from, found once (a large drawing's take seconds) and kept."""
        x0, y0, x1, y1 = self.extent
        return gap_closers(self.painted, self.ink, HINT_LIMIT * math.hypot(x1 - x0, y1 - y0), self.tolerance)

    @cached_property
    def line_canvas(self) -> UnpaintedCanvas:
        """The canvas as the line art alone bounds it (strokes, invisible lines, closed
        gaps; no fills): its pieces are what a paint bucket fills on the ink layer."""
        return UnpaintedCanvas(self.ink, self.extent, self.tolerance)

    def _outlined_part(self, area: Area, point: shapely.Point, detail_fraction: float) -> Area | None:
        """The part an outline encloses around a painted ``area``, when the part holds
        bands of other paints: the form an artist shades as one thing. ``None`` otherwise.

        Where the paper stops short: its areas are closed by lines alone, and flat colour
        art often builds one part of nested bands of colour inside one outline (a snail's
        shell of two tones, a pear's darker lower band). A paint bucket on the colour sees
        each band; the line art sees the part. So the part is the piece of canvas the
        strokes alone enclose around the click, when it is painted throughout and some
        pieces of at least two paints in it are bands (each at least :data:`BAND_FRACTION` of
        the part). Smaller pieces in it (a gloss, a spot) stay details: the shade passes
        under them and is cut out, and a click on one shades it alone. A click on any band
        gives the same part.
        """
        if not self.ink:
            return None
        face = self.line_canvas.piece_at(point)
        if face is None or face.area <= area.polygon.area * (1.0 + BAND_FRACTION):
            return None
        near = [self.fills[i] for i in self.fill_tree.query(face, predicate="intersects").tolist()]
        veils = [f for f in near if f.translucent and f.visible_fill.intersects(face)]
        if any(f.edge_seen_in(face, self.tolerance) for f in veils):
            return None  # a veil over it bounds its areas (visible's rule), and so the part
        paints = {f.paint for f in near if f.paint is not None}
        inside = [
            (paint, g) for paint in paints for g in self.paint_pieces(paint) if face.covers(g.representative_point())
        ]
        if sum(g.area for _, g in inside) < (1.0 - PART_UNPAINTED) * face.area:
            return None  # background shows through: no coloured part
        bands = [(p, g) for p, g in inside if g.area >= BAND_FRACTION * face.area]
        if len({p for p, _ in bands}) < 2 or not any(g.covers(point) for _, g in bands):
            return None  # one paint (or a click on a detail): the area is what it is
        if not _tones_of_one_colour({p[0] for p, _ in bands}) and not _stripes(bands, face, self.tolerance):
            return None  # parts of other colours (a lens in its frame): the outline holds several
        details = [g for _, g in inside if g.area < BAND_FRACTION * face.area]
        under = overlay.union_all(details) if details else None
        polygon = overlay.difference(face, under) if under is not None else face
        found = [g for g in shapely.get_parts(polygon) if isinstance(g, Polygon) and g.covers(point)]
        if not found:
            return None
        return make_area(area.seed, found[0], detail_fraction, under=under)

    def _banded_part(
        self, area: Area, point: shapely.Point, top: Painted, detail_fraction: float
    ) -> tuple[Area, Area] | None:
        """The part that flat art's bands make around a painted ``area`` (``top``'s paint at
        ``point``), with the painted area of the part's back piece, whose form the part's runs
        on as; ``None`` when the area is no band and has none.

        Past :meth:`_outlined_part`, which finds the part by its outline: flat art has none,
        and draws an artist's shade band over the part, a shape of another tone of its colour
        within it and along its rim (EmojiOne's nose, lemon, pear, a frog's eyes). A paint
        bucket sees the band and the rest apart; shaded apart, the band domed on its own
        and took a shade along its inner edge, on the lit side of the part. So a piece and the
        bands over it (:meth:`_bands_over`), each at least :data:`BAND_FRACTION` of the part,
        are one part, whichever is clicked, and its tones split where their paints meet.
        """
        assert top.paint is not None
        back: _Piece = (top.paint, area.polygon)  # the painted area is its paint's piece
        touching = self._touching_tones(*back)
        under = [b for b in touching if self._bands_over(b, [back])]
        if under:  # the click is on a band: the part is found from the piece it lies over
            back = max(under, key=lambda b: b[1].area)
            touching = self._touching_tones(*back)
        found = self._bands_over(back, touching)
        whole = back[1].area + sum(g.area for (_, g), _ in found)  # visible pieces of paints: disjoint
        bands = [band for band, rim_share in found if _band_of(band[1].area, whole, rim_share)]
        if not bands or back[1].area < BAND_FRACTION * whole:
            return None
        return self._joined_part(area.seed, point, [back, *bands], detail_fraction)

    def _joined_part(
        self, seed: Point, point: shapely.Point, pieces: list[_Piece], detail_fraction: float, stepping: bool = False
    ) -> tuple[Area, Area] | None:
        """The part the visible ``pieces`` of several paints make together around ``point``, its
        details theirs, with the painted area of the first piece (the one its form runs on as);
        ``None`` when they make none there, or a piece has no fill of its paint at its own point.
        With ``stepping`` the part is kept in :attr:`_stepping` while the pieces' areas are found."""
        polygon = _part_meeting(overlay.union_all([g for _, g in pieces]), pieces[0][1])
        if polygon is None or not polygon.covers(point):
            return None
        found = []
        if stepping:
            self._stepping.append(polygon)
        try:
            for paint, g in pieces:
                top_fill = self._top_at(paint, g)
                if top_fill is None:  # no fill of the paint covers the piece's own point: none is safe
                    return None
                found.append(self._painted_area(seed, g.representative_point(), top_fill, detail_fraction))
        finally:
            if stepping:
                self._stepping.pop()
        details = [d for a in found for d in a.details]
        part = make_area(seed, polygon, detail_fraction, under=overlay.union_all(details) if details else None)
        return part, found[0]

    def _stepped_part(
        self, area: Area, point: shapely.Point, top: Painted, detail_fraction: float
    ) -> tuple[Area, Area] | None:
        """The part a gradient drawn in shapes makes with ``area`` (``top``'s paint at
        ``point``), with the painted area of its largest piece; ``None`` when the paints a step
        of colour away (:data:`GRADIENT_STEP`) that meet it, one after another, are fewer than
        :data:`GRADIENT_PAINTS` with its own.

        Past the paint bucket: flat art draws a glow or a blush as a stack of opaque shapes,
        each a step of colour from the one under it (Noto's angry face: twenty ellipses from
        its yellow to an orange). The eye sees a gradient, with no edge; a paint bucket sees
        a ring of each step, and shaded apart each ring domed on its own (a stripe along each
        ring on the far side). So the pieces that steps of colour join, however many, are one
        part, whichever is clicked, its form the whole, and its tones split where the paints
        meet as a band's are."""
        assert top.paint is not None
        start: _Piece = (top.paint, area.polygon)
        joined, frontier = [start], [start]
        seen = {id(area.polygon)}  # the paint's pieces are kept objects (paint_pieces): met by identity
        while frontier:
            for step in self._touching_pieces(*frontier.pop(), related=_one_step, band_sized=False):
                if id(step[1]) not in seen and not (step[0] == top.paint and step[1].equals(area.polygon)):
                    seen.add(id(step[1]))
                    joined.append(step)
                    frontier.append(step)
        if len({paint for paint, _ in joined}) < GRADIENT_PAINTS:
            return None
        largest_first = sorted(joined, key=lambda piece: -piece[1].area)
        return self._joined_part(area.seed, point, largest_first, detail_fraction, stepping=True)

    def _bands_over(self, back: _Piece, fronts: list[_Piece]) -> list[tuple[_Piece, float]]:
        """Those of the visible pieces ``fronts`` (of other paints) that are bands over the
        piece ``back`` (flat art, :meth:`_banded_part`), each with the share of its rim that
        runs along ``back``'s shapes' rim: painted after the shapes that paint ``back``,
        within their silhouette (:data:`DETAIL_INSIDE`), along its rim for at least
        :data:`BAND_RIM_SHARE` of their own, and large enough to be a band of a part of the
        two (:func:`_band_of`; the least size asked first, as it is the cheapest: most pieces
        that touch a form are its small details)."""
        fronts = [f for f in fronts if _band_sized(f[1].area, back[1].area, RIM_BAND_FRACTION)]
        makers = self._makers_of(back) if fronts else []
        if not makers:
            return []
        lowest = min(f.order for f in makers)
        fronts = [band for f in fronts if (band := self._painted_over_piece(f, lowest)) is not None]
        x0, y0, x1, y1 = shapely.total_bounds([f.fill for f in makers])
        fronts = [f for f in fronts if _within_box(f[1], (x0, y0, x1, y1))]
        if not fronts:
            return []
        silhouette = overlay.union_all([f.fill for f in makers])
        # The union's polygons alone: a collection (a shape that is a line as well) has no boundary.
        rim = shapely.multipolygons([g for g in shapely.get_parts(silhouette) if isinstance(g, Polygon)]).boundary
        near_rim = rim.buffer(2.0 * self.tolerance)
        found = []
        for paint, g in fronts:
            if overlay.intersection(g, silhouette).area < DETAIL_INSIDE * g.area:
                continue
            rim_share = _rim_share(g, near_rim)
            if rim_share >= BAND_RIM_SHARE and _band_of(g.area, g.area + back[1].area, rim_share):
                found.append(((paint, g), rim_share))
        return found

    def _painted_over_piece(self, front: _Piece, lowest: int) -> _Piece | None:
        """What of the visible piece ``front`` the shapes painted after the place ``lowest``
        paint (a band lies over its piece): the whole piece when all of them are, ``None`` when
        none is. Past the paint bucket's piece: one paint often makes a band over a part and a
        part beside it that touches it (EmojiOne's mantel clock: the dark tone of its body's
        left half is its base's too), and only the band lies over the part."""
        paint, piece = front
        painters = self._makers_of(front)
        over = [f for f in painters if f.order > lowest]
        if len(over) == len(painters):
            return front if over else None
        if not over:
            return None
        painted = overlay.intersection(piece, overlay.union_all([f.visible_fill for f in over]))
        largest = max(overlay.polygons_over(painted), key=lambda g: g.area, default=None)
        return None if largest is None else (paint, largest)

    def _makers_of(self, piece: _Piece) -> list[Painted]:
        """The opaque fills of the piece's paint that paint it, found by the fills' index."""
        paint, polygon = piece
        near = (self.fills[i] for i in self.fill_tree.query(polygon).tolist())
        return [f for f in near if f.paint == paint and not f.translucent and f.visible_fill.intersects(polygon)]

    def _touching_tones(self, paint: PaintKey, piece: Polygon) -> list[_Piece]:
        """The visible pieces of other opaque paints, tones of ``paint``'s colour as flat art's
        bands are (:func:`_flat_tones`), that share an edge with ``piece`` (no ink between),
        and large enough to make a part with it, as its band or as the piece it is a band of:
        at least :data:`RIM_BAND_FRACTION` of the two, the least a thin band along the rim may
        be (most pieces that touch a form are its small details, and the shared edge is the
        dearest test). Kept for each piece (:attr:`_tones_touching`): the bands' part and the
        underside's each ask it of the clicked piece."""
        key = (paint, id(piece))
        kept = self._tones_touching.get(key)
        if kept is None or kept[0] is not piece:  # the paint's pieces are kept objects: met by identity
            kept = (piece, self._touching_pieces(paint, piece, related=_flat_tones, band_sized=True))
            self._tones_touching[key] = kept
        return kept[1]

    def _touching_pieces(
        self, paint: PaintKey, piece: Polygon, *, related: Callable[[str, str], bool], band_sized: bool
    ) -> list[_Piece]:
        """The visible pieces of other opaque paints whose colour is ``related`` to ``paint``'s
        that share an edge with ``piece`` (no ink between); with ``band_sized``, only those that
        could be a band of it or the piece it is a band of (:func:`_band_sized`)."""
        # The paints near it first, by the bounds alone: most pieces meet none that is related,
        # and growing a piece of hundreds of vertices costs more than the rest.
        grow = 2.0 * self.tolerance
        x0, y0, x1, y1 = piece.bounds
        near = shapely.box(x0 - grow, y0 - grow, x1 + grow, y1 + grow)
        paints = {self.fills[i].paint for i in self.fill_tree.query(near).tolist()} - {paint}
        tones = [q for q in paints if q is not None and self.opaque_fills(q) and related(paint[0], q[0])]
        if not tones:
            return []
        reach = piece.buffer(grow)
        shapely.prepare(reach)
        shared = EDGE_SHARED * piece.length
        candidates = [
            (q, g)
            for q in tones
            for g in self.paint_pieces(q)
            if not band_sized or _band_sized(g.area, piece.area, RIM_BAND_FRACTION)
        ]
        if not candidates:
            return []
        hit = shapely.intersects(reach, np.asarray([g for _, g in candidates], dtype=object))
        return [
            (q, g)
            for (q, g), touching in zip(candidates, hit.tolist(), strict=True)
            if touching and g.boundary.intersection(reach).length > min(shared, EDGE_SHARED * g.length)
        ]

    def _top_at(self, paint: PaintKey, piece: Polygon) -> Painted | None:
        """The topmost opaque fill of ``paint`` that paints ``piece`` (a piece of it) at the
        piece's own point, as a click there finds it; ``None`` for none."""
        where = piece.representative_point()
        return max(
            (f for f in self._makers_of((paint, piece)) if f.visible_fill.covers(where)),
            key=lambda f: f.order,
            default=None,
        )

    def opaque_fills(self, paint: PaintKey) -> list[Painted]:
        """The opaque fills of one paint, in painter's order."""
        return [f for f in self.fills_by_paint.get(paint, []) if not f.translucent]

    def paint_region(self, paint: PaintKey) -> BaseGeometry:
        """Everything of one paint that is visible, free of ink (cached per paint)."""
        region = self._paint_regions.get(paint)
        if region is None:
            same = overlay.union_all([f.visible_fill for f in self.opaque_fills(paint)])
            near_ink = [self.ink[i] for i in self.ink_tree.query(same, predicate="intersects").tolist()]
            region = overlay.without(same, near_ink)
            self._paint_regions[paint] = region
        return region

    def paint_pieces(self, paint: PaintKey) -> list[Polygon]:
        """The areas of one opaque paint: its visible region free of ink, cut where
        translucent fills over it change the colour (inside each, and outside), in
        connected pieces (cached per paint)."""
        pieces = self._paint_pieces.get(paint)
        if pieces is None:
            region = self.paint_region(paint)
            cuts = [f.visible_fill for f in self.veils]
            seen_in = [partial(f.edge_seen_in, reach=self.tolerance) for f in self.veils]
            pieces = _faces(list(shapely.get_parts(region)), cuts, seen_in)
            pieces = [g for g in pieces if g.area > 0]
            self._paint_pieces[paint] = pieces
        return pieces

    def _painted_area(
        self,
        seed: Point,
        point: shapely.Point,
        top: Painted,
        detail_fraction: float,
    ) -> Area:
        """The area of the visible opaque paint ``top`` around ``point``."""
        assert top.paint is not None
        region = self.paint_region(top.paint)
        piece = next((g for g in self.paint_pieces(top.paint) if g.covers(point)), None)
        if piece is None:
            raise SeedError(f"seed ({point.x:g}, {point.y:g}) is on a line of the drawing; click inside an area")
        # The piece of the paint the veils over it cut this area from (the whole piece when none
        # do), asked of every piece at once: traced art has a paint in thousands of pieces.
        parts = shapely.get_parts(region)
        hit = np.flatnonzero(shapely.covers(parts, piece.representative_point()))
        at = int(hit[0]) if len(hit) else -1
        whole = parts[at] if at >= 0 else piece
        painting = self._painting(top.paint, piece, _other_pieces(parts, at, DIVIDES * piece.area))
        area = make_area(seed, piece, detail_fraction, under=painting.under)
        if whole.area > piece.area * (1.0 + HIDDEN_FRACTION):
            form = self._form_under_veils(seed, top.paint, parts, at, detail_fraction)
            area = replace(area, form=form)
        # Shapes with an opaque fill hide what they cover; a line drawn over the area (an
        # outline path of its own) is ink that bounds it, as the area's own stroke would.
        covers = [o.footprint for o in painting.occluders] + self._in_front_across_ink(piece, painting)
        behind = _hidden_part(area, painting.silhouette, covers, painting.makers, self.tolerance)
        if behind is not None:
            run_on, peeks = behind
            # The form is built from the largest of the pieces it joins, the first by place
            # among pieces as large (an envelope's two flaps), so that each shares it.
            largest = max([piece, *peeks], key=_by_size_then_place)
            shared = None if largest is piece else self._form_of_piece(largest, detail_fraction)
            if shared is not None and not _holds(shared, piece):
                shared = None  # the largest piece's form was found otherwise: it is no form of this one
            area = replace(area, form=Form(run_on) if shared is None else shared)
        front = _front_parts(painting.silhouette, piece, painting.over)
        if front:
            area = replace(area, front_parts=front)
        strata = _strata(piece, painting.makers)
        return replace(area, strata=strata) if strata else area

    def _painting(self, paint: PaintKey, piece: Polygon, others: np.ndarray) -> _Painting:
        """How ``piece`` of ``paint`` is painted (:class:`_Painting`); ``others`` are the paint's
        other pieces (:func:`_other_pieces`), which a detail may not touch."""
        makers = [f for f in self.fills_by_paint[paint] if f.visible_fill.intersects(piece)]
        silhouette = overlay.union_all([f.fill for f in makers])
        over = self._painted_over(piece, min(f.order for f in makers), makers)
        details = tuple(_detail_part(d, silhouette, piece, others, self.tolerance) for d in over)
        return _Painting(tuple(makers), silhouette, tuple(over), details)

    def _form_under_veils(
        self, seed: Point, paint: PaintKey, parts: np.ndarray, at: int, detail_fraction: float
    ) -> Form:
        """The form of an area that translucent fills over its paint cut from ``parts[at]`` (of
        the pieces of ``paint``'s visible region): the whole piece of the paint, its details
        walked under as an area's are.

        Where the paper stops short, and past issue 9's rule: a veil's edge bounds areas (the
        colour a paint bucket sees changes there), but an artist shades the face as one form
        whatever glazes lie on it (Fluent's glows, a blush whose edge shows). As a silhouette
        the veil's edge would dome each piece on its own: a terminator bent along the glaze,
        a lit band beside it. So the surface is inflated from the whole piece, as a neck's is
        from what was drawn of it (:func:`_hidden_part`), and the shade is clipped to the area."""
        key = (paint, at, detail_fraction)
        found = self._forms_under_veils.get(key)
        if found is None:
            whole = parts[at]
            painting = self._painting(paint, whole, _other_pieces(parts, at, DIVIDES * whole.area))
            found = make_area(seed, whole, detail_fraction, under=painting.under).form
            self._forms_under_veils[key] = found
        return found

    def _on_the_form_beneath(self, area: Area, top: Painted, detail_fraction: float) -> Area:
        """``area`` (of ``top``'s paint) with the form of the shape of another paint it lies on,
        when it lies across that shape as a band: within its fill (:data:`DETAIL_INSIDE` of the
        shapes that paint the area), no wider than a band (:data:`BAND_COVER`), and cutting it
        rim to rim. ``area`` as it is otherwise.

        Where the paper stops short: a detail is a form of its own (an eye on a face, a spot on
        a cap: a click on one shades it alone). But a shape across a form is paint on it, not a
        form: a zebra's or a tiger's stripes, a checked flag's squares, a belt, a tie. Each domed
        on its own, a stripe took a shade along its lower edge and a highlight at its end (stripes
        along the light); as the form it lies on, each stripe takes that form's shade where it
        shows, and the stripes and the body between them shade as one thing. A detail inside
        a form divides nothing (the face shows all round an eye), and stays its own."""
        makers = self._makers_of((top.paint, area.polygon)) if top.paint is not None else []
        if not makers:
            return area
        silhouette = overlay.union_all([f.fill for f in makers])
        lowest = min(f.order for f in makers)
        beneath = [
            self.painted[i]
            for i in self._footprint_tree.query(silhouette, predicate="intersects").tolist()
            if self.painted[i].order < lowest
        ]
        inside = DETAIL_INSIDE * silhouette.area
        holding = [
            f
            for f in beneath
            if f.paint is not None and f.paint != top.paint and not f.translucent
            and overlay.intersection(f.fill, silhouette).area >= inside
        ]  # fmt: skip
        if not holding:
            return area
        under = max(holding, key=lambda f: f.order)  # the shape it is painted on
        assert under.paint is not None
        # It lies across the shape, as drawn: a band, cutting its rim in two or more runs (a
        # stripe across a body, rim to rim). A detail leaves the shape one piece round it (an
        # eye in a face; a face within the dark shape drawn under it as its outline), and what
        # a glyph's or a loop's ink encloses of it (a letter's counter on a button, a strap's
        # loop on a disc) meets no rim. The shapes that paint the area are taken whole: a
        # checked flag's squares are one path, the square in the middle met all round by one
        # piece of the flag.
        if not _a_band(overlay.intersection(silhouette, under.fill), under.fill):
            return area  # no band: a thing on it (sunglasses, a lid), a form of its own
        floor = DIVIDES * under.fill.area
        rest = [g for g in shapely.get_parts(overlay.difference(under.fill, silhouette)) if g.area > floor]
        rim = under.fill.boundary
        if len(rest) < 2 or int(np.count_nonzero(shapely.dwithin(rim, rest, self.tolerance))) < 2:
            return area
        touched = [g for g in self.paint_pieces(under.paint) if overlay.intersection(g, under.visible_fill).area > 0]
        if not touched:
            return area
        form = self._form_of_piece(max(touched, key=_by_size_then_place), detail_fraction)
        if form is None or not _holds(form, area.polygon):
            return area
        return replace(area, form=form)

    def _form_of_piece(self, piece: Polygon, detail_fraction: float) -> Form | None:
        """The form of the area of the paint piece ``piece`` (``None`` when no area is found
        there): the form a piece that only peeks out of it shares (:func:`_hidden_part`), built
        from the largest piece as a click there builds it, whichever piece is clicked first, so
        that they share one form (and one surface) and the listing says so."""
        x, y = piece.representative_point().coords[0]
        key = (_ranked(x), _ranked(y), detail_fraction)
        if key in self._forms_being_found:
            return None  # asked again while its own form is found: it keeps its run on
        self._forms_being_found.add(key)
        try:
            return self.area_at((x, y), detail_fraction).form
        except SeedError:
            return None
        finally:
            self._forms_being_found.discard(key)

    def _in_front_across_ink(self, piece: Polygon, painting: _Painting) -> list[BaseGeometry]:
        """What covers the silhouette of the shapes making ``piece`` from the opaque fills
        painted over them that the ink of a line drawn over them parts from the piece: in line
        art a muzzle drawn over a head, with its own outline stroke around it (Streamline's
        bear). Each fill grown by that ink's width, so that it covers the line between too.

        Past issue 9's reading, for the form only: such a fill touches the area at no point
        (the line's ink lies between), so it is no occluder of it, and as the area's outline
        the line would notch the form there: a band along the muzzle's edge. A fill that only
        abuts the silhouette (a neighbour sharing the line) covers too little of it to count."""
        widths = [_width(d.footprint) for d in painting.lines if d.footprint.length > 0]
        if not widths:
            return []
        reach = ACROSS_INK_WIDTHS * max(widths)
        lowest = painting.lowest
        seen = {id(d) for d in (*painting.over, *painting.makers)}
        near = sorted(self._footprint_tree.query(piece.buffer(reach), predicate="intersects").tolist())
        floor = HIDDEN_FRACTION * piece.area
        found = []
        for shape in (self.painted[i] for i in near):
            if shape.order <= lowest or id(shape) in seen or shape.paint is None or shape.translucent:
                continue
            if overlay.intersection(shape.fill, painting.silhouette).area > floor:
                # Grown into the silhouette only: past it the growth covers no line between,
                # and it would make a shape that lies on the form reach past it (a balloon's
                # middle gore, drawn within it and touching its outline top and bottom).
                grown = overlay.intersection(shape.footprint.buffer(reach, quad_segs=4), painting.silhouette)
                found.append(overlay.union(shape.footprint, grown))
        return found

    def _painted_over(self, piece: Polygon, lowest: int, makers: list[Painted]) -> list[Painted]:
        """The shapes painted after the lowest of ``makers`` whose footprint touches ``piece``."""
        grown = piece.buffer(self.tolerance)
        touching = sorted(self._footprint_tree.query(grown, predicate="intersects").tolist())
        return [p for p in (self.painted[i] for i in touching) if p.order > lowest and p not in makers]

    @cached_property
    def _footprint_tree(self) -> shapely.STRtree:
        """The painted shapes' footprints, indexed: a click looks only at the shapes near it."""
        return shapely.STRtree([p.footprint for p in self.painted])


def _clip_key(fill: Painted) -> bytes | None:
    """What ``fill``'s clips are, as bytes (``None`` for none): every ring of every clip."""
    clips = fill.shape.clips
    if not clips:
        return None
    return b"|".join(b";".join(ring.tobytes() for ring in child) for clip in clips for child in clip)


def _stripes(bands: Sequence[_Piece], part: Polygon, tolerance: float) -> bool:
    """Whether ``bands`` (pieces of a ``part`` one outline encloses) are stripes of colour on
    it: of :data:`STRIPE_PAINTS` paints or more, every one running along the part's outline
    somewhere (for more than ``tolerance``), as OpenMoji's rainbow apple is striped in six
    colours from side to side, or a flag in three. A lens inside its frame, or a spot inside a
    cap, meets the outline nowhere; two paints that meet it are two parts (a shirt and its
    collar) as likely as a pattern.

    Past :meth:`InkMap._outlined_part`'s tones of one colour: stripes of other colours are
    paint on one form; each shaded as its own, every stripe took a shade along its lower edge
    and a highlight along its upper (stripes along the light)."""
    if len({paint for paint, _ in bands}) < STRIPE_PAINTS:
        return False
    rim = part.exterior.buffer(tolerance)
    return all(_meets(band, rim, tolerance) for _, band in bands)


def _band_sized(piece: float, beside: float, fraction: float = BAND_FRACTION) -> bool:
    """Whether a piece of ``piece`` square units is at least ``fraction`` of a part it makes
    with one of ``beside``: the least a band, or the piece under bands, may be."""
    return piece >= fraction * (piece + beside)


def _band_of(piece: float, whole: float, rim_share: float) -> bool:
    """Whether a band of flat art of ``piece`` square units, ``rim_share`` of its rim along its
    part's, is large enough to be a band of a part of ``whole``: :data:`BAND_FRACTION` of it,
    or :data:`RIM_BAND_FRACTION` for a thin band along the rim (:data:`RIM_BAND_SHARE`)."""
    return piece >= BAND_FRACTION * whole or (piece >= RIM_BAND_FRACTION * whole and rim_share >= RIM_BAND_SHARE)


def _within_box(piece: Polygon, box: tuple[float, float, float, float]) -> bool:
    """Whether ``piece``'s bounds lie within ``box`` (xmin, ymin, xmax, ymax), a margin of a
    tenth of the box's size allowed: what lies within shapes lies within their box."""
    x0, y0, x1, y1 = box
    margin = 0.1 * max(x1 - x0, y1 - y0)
    px0, py0, px1, py1 = piece.bounds
    return px0 >= x0 - margin and py0 >= y0 - margin and px1 <= x1 + margin and py1 <= y1 + margin


def _flat_tones(paint: str, other: str, degrees: float = BAND_HUE_DEGREES) -> bool:
    """Whether two paints of flat art, meeting with no line between, are tones of one colour
    as an artist's band and its part are (:func:`_tones_of_one_colour`, within ``degrees``
    of hue), and near in value
    (:data:`BAND_VALUE_RATIO`): a car's pale glass and its dark frame share a hue, not a form.
    A gradient beside a flat paint is taken as its stop nearest that paint (:func:`_as_flat`)."""
    paint, other = _as_flat(paint, other), _as_flat(other, paint)
    if not _tones_of_one_colour({paint, other}, degrees):
        return False
    values = sorted(max(srgb(p)) for p in (paint, other))
    return values[0] >= BAND_VALUE_RATIO * values[1]


def _as_flat(paint: str, other: str) -> str:
    """``paint`` as a flat colour beside the flat paint ``other``: itself when it is one; for a
    gradient whose stops are all opaque, its stop nearest ``other`` in OKLab.

    Past flat art's bands: Noto draws a face as a radial gradient from yellow out to orange,
    and over its lower rim a crescent of flat orange, the gradient's colour there run on (a
    band of the face, as an artist's shade band is). Compared as a gradient, no paint was a
    tone of the face: the crescent was a form of its own, a thin dome shaded along its rim.
    Two gradients stay unrelated: where they meet, which of their stops meet is not known."""
    if HEX_COLOUR.fullmatch(paint) or not HEX_COLOUR.fullmatch(other):
        return paint
    stops = [s for s in opaque_stop_colours(paint) if HEX_COLOUR.fullmatch(s)]
    return min(stops, key=lambda s: math.dist(oklab(s), oklab(other)), default=paint)


def _one_step(paint: str, other: str) -> bool:
    """Whether two paints ('#rrggbb' each) are steps of one gradient drawn in shapes: nearer
    than :data:`GRADIENT_STEP` in OKLab. A gradient or any other paint is no step."""
    if not (HEX_COLOUR.fullmatch(paint) and HEX_COLOUR.fullmatch(other)):
        return False
    return math.dist(oklab(paint), oklab(other)) < GRADIENT_STEP


def _tones_of_one_colour(paints: set[str], degrees: float = BAND_HUE_DEGREES) -> bool:
    """Whether ``paints`` ('#rrggbb' each) are tones of one colour, as an artist's bands are:
    all of one hue (within ``degrees``, :data:`BAND_HUE_DEGREES` unless told), or all near
    greys. A gradient or any other paint is no tone."""
    found = []
    for paint in paints:
        if not HEX_COLOUR.fullmatch(paint):
            return False
        found.append(colorsys.rgb_to_hsv(*srgb(paint)))
    greys = [s < BAND_GREY_SATURATION for _, s, _ in found]
    if all(greys):
        return True
    if any(greys):
        return False
    hues = sorted(h * 360.0 for h, _, _ in found)
    gaps = [b - a for a, b in itertools.pairwise(hues)] + [hues[0] + 360.0 - hues[-1]]
    return 360.0 - max(gaps) <= degrees  # the smallest arc holding every hue


def _hidden_part(
    area: Area, silhouette: BaseGeometry, covers: Sequence[BaseGeometry], makers: Sequence[Painted], tolerance: float
) -> tuple[Polygon, list[Polygon]] | None:
    """The form of ``area`` run on under the shapes drawn in front of it, as its own shapes
    are drawn (``silhouette``), or ``None`` when nothing of it is hidden; with it, the pieces
    that show of ``makers`` elsewhere that it takes in as peeks (none where it joins none).

    Where the paper stops short: its areas are what is visible. But the edge where a head
    covers a neck, or a fringe a face, is the front shape's outline, not the back one's: as
    a silhouette it would turn the surface there (a lit rim under the chin when the light
    is behind, a terminator bent along the fringe). The artist drew the neck on under the
    head; so its surface is inflated from what was drawn of it, and the shade is clipped to
    what shows. Not where the hidden part joins another piece that shows of the shapes that
    make the area (``makers``: a skin shape under a shirt, showing as face and hands): which
    part it belongs to is then unknown, and the form stays the visible one. Unless all the
    pieces it joins but the largest are peeks of it (:data:`PEEK_FRACTION`: Twemoji's tiger's
    chin under its muzzle, the crumbs of yellow between its stripes and its outline): then
    the form is the whole of what it joins, whichever of them was clicked. Or unless what
    hides it lies on the form, within its silhouette as a detail does, though it divides what
    shows (:func:`_on_the_form`: a mask and its straps across a face, sunglasses, a fox's
    cheek fur, a horn's stripes): then the form is the shapes as drawn, one for every piece;
    but not where what divides them spans a waist of the shapes (:func:`waist_between
    <svgshade.geometry.parts.waist_between>`: a snowman's scarf between its head and body, two
    balls drawn as one shape). ``tolerance`` (user units) is how near a shape must come to a
    piece to touch it.
    """
    if not covers:
        return None
    hidden = overlay.intersection(silhouette, overlay.union_all(covers))
    if hidden.is_empty or hidden.area <= 0:
        return None
    grown = overlay.union(area.form.silhouette, hidden)
    found = _part_meeting(grown, area.polygon)
    if found is None or found.area <= area.form.silhouette.area * (1.0 + HIDDEN_FRACTION):
        return None
    shown = [g for f in makers for g in shapely.get_parts(f.visible_fill) if isinstance(g, Polygon)]
    joined = [g for g in shown if found.intersects(g) and overlay.intersection(g, area.polygon).area <= 0]
    if joined:  # it joins pieces of them that show elsewhere
        sizes = sorted([area.polygon.area, *(g.area for g in joined)])
        if sizes[-2] <= PEEK_FRACTION * sizes[-1]:
            found = _part_meeting(overlay.union_all([found, *joined]), area.polygon)
        elif _on_the_form(_dividing(covers, area.polygon, joined, tolerance), silhouette, area.polygon, joined):
            # What divides the pieces lies on the form: the form is the shapes as drawn, under
            # whatever lies on them between pieces this piece does not touch (a lower strap).
            found = _part_meeting(overlay.union_all([found, *joined, silhouette]), area.polygon)
        else:
            return None  # two of them large: which the hidden part belongs to is unknown
        if found is None:
            return None
    return _small_holes_filled(found), joined


def _holds(form: Form, piece: Polygon) -> bool:
    """Whether ``form``'s silhouette holds ``piece``, but for a share of it under
    :data:`HIDDEN_FRACTION`: a form shared with another piece must be this one's too."""
    return overlay.difference(piece, form.silhouette).area <= HIDDEN_FRACTION * piece.area


#: Significant digits a piece's size and place are ranked to (:func:`_by_size_then_place`).
RANK_DIGITS = 9


def _by_size_then_place(piece: Polygon) -> tuple[float, float, float]:
    """A piece's rank among the pieces one form joins: the largest first, then the leftmost
    and topmost (a strict order, so that every piece of them names the same one). Ranked to
    :data:`RANK_DIGITS`: one piece found two ways (a paint's piece, a shape's visible part)
    differs in its last bits, and two pieces as large (a flag's top and bottom bands) must
    not each name the other by those bits."""
    x0, y0, _, _ = piece.bounds
    return (_ranked(piece.area), _ranked(-x0), _ranked(-y0))


def _ranked(value: float) -> float:
    """``value`` to :data:`RANK_DIGITS` significant digits: the same for one quantity found
    two ways, whatever its last bits."""
    return float(f"{value:.{RANK_DIGITS}g}")


def _dividing(
    covers: Sequence[BaseGeometry], piece: Polygon, others: Sequence[Polygon], tolerance: float
) -> list[BaseGeometry]:
    """The pieces of ``covers`` that come within ``tolerance`` of two or more of ``piece`` and
    its ``others`` (the other pieces a form's hidden part joins): what divides the form's
    pieces, not only hides it. Each cover is taken piece by piece: a compound path is several
    shapes in one (Streamline's spool's caps, which only hide its ends, and the thread wound
    round it, which divides it)."""
    if not others:
        return []
    shown = np.asarray([piece, *others], dtype=object)
    parts = [part for cover in covers for part in shapely.get_parts(cover)]
    return [part for part in parts if int(np.count_nonzero(shapely.dwithin(part, shown, tolerance))) >= 2]


def _on_the_form(
    dividing: Sequence[BaseGeometry], silhouette: BaseGeometry, piece: Polygon, others: Sequence[Polygon]
) -> bool:
    """Whether what divides a form's ``piece`` from its ``others`` (``dividing``, the shapes in
    front that touch them) lies on the form, and, but for strips, spans no waist between them
    (:func:`waist_between <svgshade.geometry.parts.waist_between>`: a snowman's scarf, tied
    between its head and body, parts two balls drawn as one shape).

    A shape lies on the form when it lies within its ``silhouette`` by :data:`DETAIL_INSIDE`, as
    a detail does, though it divides what shows (Noto's medical mask and its straps across a
    face, clipped to the head; a bandana, a belt). A shape that reaches well past it (a shirt
    over a skin shape that shows as a face above and a hand below) is a thing in front, and
    the pieces stay apart. Unless what it hides of the form is a strip (:func:`_a_strip`: a
    harness's straps and handle across a guide dog, a stick held in front): the form runs on
    under a strip, where a shirt hides as much of the skin shape as shows of it. Or unless it
    is a band across the form, mostly on it (:func:`_lies_on`: a thread wound round a spool,
    its loose end hanging past).

    Only the shapes that touch two of the pieces count, those that divide (:func:`_dividing`,
    piece by piece of a compound path): a bow tie over a chin that reaches past the head
    divides nothing (Streamline's nerd's glasses divide its face; its bow tie only hides its
    chin), nor do a spool's caps, drawn in one path with the thread that divides it. Asked of
    every shape, the lower piece's form stopped at the glasses while the upper piece's was the
    whole head, and the upper piece, sharing the larger's form, took one that did not hold it:
    no shade at all."""
    # What of each shape lies on the silhouette, found once: what it hides of the form is that.
    over = [(c, overlay.intersection(c, silhouette)) for c in dividing]
    hiding = [(c, on) for c, on in over if on.area > 0]
    if not hiding or not all(_lies_on(c, on, silhouette) for c, on in hiding):
        return False
    # A strip runs on over a waist too: a harness strap from a dog's nape to its belly.
    bands = [c for c, on in over if not _a_strip(on, silhouette)]
    return not bands or not waist_between(silhouette, overlay.union_all(bands), piece, others)


def _lies_on(cover: BaseGeometry, on: BaseGeometry, silhouette: BaseGeometry) -> bool:
    """Whether ``cover``, a shape in front that hides ``on`` of ``silhouette``, lies on the form:
    within it as a detail does (:data:`DETAIL_INSIDE`), a strip whatever lies past it
    (:func:`_a_strip`), or a band across it mostly on it (:data:`BAND_COVER`)."""
    if on.area >= DETAIL_INSIDE * cover.area or _a_strip(on, silhouette):
        return True
    return on.area >= BAND_INSIDE * cover.area and _a_band(on, silhouette)


def _width(shape: BaseGeometry) -> float:
    """``shape``'s width on average: twice its area over its perimeter (0 for no area)."""
    return 2.0 * shape.area / shape.length if shape.length > 0 else 0.0


def _a_band(on: BaseGeometry, silhouette: BaseGeometry) -> bool:
    """Whether ``on``, what a shape hides of ``silhouette``, is no wider than a band across it:
    at most :data:`BAND_COVER` of the silhouette's square root wide on average."""
    return _width(on) <= BAND_COVER * math.sqrt(silhouette.area)


def _rim_share(piece: Polygon, rim: BaseGeometry) -> float:
    """The share of ``piece``'s outline that runs within ``rim`` (a rim grown to a zone)."""
    return float(piece.exterior.intersection(rim).length / piece.exterior.length)


def _meets(piece: Polygon, rim: BaseGeometry, tolerance: float) -> bool:
    """Whether ``piece``'s outline runs within ``rim`` (a rim grown to a zone) for more than
    ``tolerance``: it meets the rim along a stretch, not at a point."""
    return bool(shapely.intersection(piece.exterior, rim).length > tolerance)


def _a_strip(on: BaseGeometry, silhouette: BaseGeometry) -> bool:
    """Whether ``on``, what a shape in front hides of ``silhouette``, is a strip: at most
    :data:`THIN_COVER` of the silhouette's square root wide on average (twice its area over its
    perimeter)."""
    return on.length > 0 and _width(on) <= THIN_COVER * math.sqrt(silhouette.area)


def _run_on_as(part: Area, painted: Area) -> Area:
    """The part an outline encloses (``part``, its bands one form), its form run on where the
    form of the ``painted`` area it was found from runs on past that area's outline, or into a
    hole of it (:func:`_run_on_past`): under the shapes in front of it, or the veils over it (a
    bear's face of two bands under its muzzle, Fxemoji's button under the glyph that divides
    it); and under the details it walks under that the part does not (:func:`_run_on_under`:
    a penguin's body under its face)."""
    kept = _run_on_past(part, painted) + _run_on_under(part, painted)
    if not kept:
        return part
    grown = _part_meeting(overlay.union_all([part.form.silhouette, *kept]), part.polygon)
    return part if grown is None else replace(part, form=Form(_small_holes_filled(grown)))


def _run_on_past(part: Area, painted: Area) -> list[Polygon]:
    """What of the ``painted`` area's form runs on past its outline and the holes that bound
    it, outside the ``part``'s form, in pieces thicker than a line."""
    drawn = _outline_and_bounding_holes(painted)
    if painted.form.silhouette.area <= (1.0 + HIDDEN_FRACTION) * drawn.area:
        return []  # the painted area's form is its own outline and holes: nothing runs on
    beyond = overlay.union(drawn, part.form.silhouette)
    run_on = overlay.difference(painted.form.silhouette, beyond)
    # Pieces thinner than a line are the paint's fill run on under the part's own outline
    # (OpenMoji draws its fills out to the outline's middle): as the form they would turn
    # its rim a line's width outside what shows, and leave a lit strip along the far side.
    thinnest = RUN_ON_WIDTH_FRACTION * math.sqrt(part.polygon.area)
    return [g for g in shapely.get_parts(run_on) if _width(g) > thinnest]


def _run_on_under(part: Area, painted: Area) -> list[Polygon]:
    """The details the ``painted`` area walks under that the ``part``'s form does not hold, in
    pieces a body's worth wide (:data:`DETAIL_RUN_ON_WIDTH`).

    In line art a shape over the area with a line of its own is a region of its own, outside
    the part the line art encloses, though the area's form runs on under it: Streamline's
    penguin's dark body is a disc, its white face drawn over it with an outline, and the part
    (the dark crescent and its lighter band) was shaded as a crescent, a shade along its inner
    edge. What of a detail the part does not hold in a strip (a spot's rim under the cap's
    outline, Streamline's mushroom) is the fill under a line, not the form."""
    if not painted.details:
        return []
    under = overlay.intersection(overlay.union_all(list(painted.details)), painted.form.silhouette)
    run_on = overlay.difference(under, part.form.silhouette)
    widest = DETAIL_RUN_ON_WIDTH * math.sqrt(part.polygon.area)
    return [g for g in shapely.get_parts(run_on) if _width(g) >= widest]


def _outline_and_bounding_holes(area: Area) -> Polygon:
    """``area``'s outline with the holes of its polygon that bound it, not its details' (at
    least :data:`DETAIL_FRACTION` of the outline, as :func:`make_area` tells them): its form
    as drawn, before any running on."""
    least = DETAIL_FRACTION * area.outline.area
    return Polygon(area.outline.exterior, [h for h in area.polygon.interiors if Polygon(h).area >= least])


def _small_holes_filled(form: Polygon) -> Polygon:
    """``form`` with its holes smaller than :data:`DETAIL_FRACTION` of it filled in, as an
    area's form fills its details' holes (:func:`make_area`)."""
    return Polygon(form.exterior, [h for h in form.interiors if Polygon(h).area >= DETAIL_FRACTION * form.area])


def _part_meeting(geometry: BaseGeometry, piece: Polygon) -> Polygon | None:
    """The first polygon of ``geometry`` that meets ``piece``, or ``None``."""
    return next((g for g in shapely.get_parts(geometry) if isinstance(g, Polygon) and g.intersects(piece)), None)


def _other_pieces(parts: np.ndarray, at: int, floor: float) -> np.ndarray:
    """The pieces of a paint's region (``parts``) but its ``at``-th, larger than ``floor``
    (square user units): those a shape touching the area and one of them divides it from."""
    keep = shapely.area(parts) > floor
    if at >= 0:
        keep[at] = False
    return parts[keep]


def _elongation(polygon: Polygon) -> float:
    """How far ``polygon`` is from a disc: its perimeter squared over 4 pi its area (1 for a
    disc, about 3 for a line eight times as long as it is wide, 5 for one of thirteen)."""
    return polygon.length**2 / (4.0 * math.pi * polygon.area) if polygon.area > 0 else math.inf


def _detail_part(
    shape: Painted, silhouette: BaseGeometry, piece: Polygon, others: np.ndarray, tolerance: float
) -> BaseGeometry | None:
    """The part of a shape painted over an area within the silhouette of the shapes that
    make it (``silhouette``) when the shape is a detail of it (the shade passes under it);
    ``None`` when it is an occluder (it bounds the area).

    A detail lies almost entirely (:data:`DETAIL_INSIDE`) within that silhouette, hidden
    parts included: eyes, spots, a gloss blob even where it touches the rim. A shape that
    reaches well beyond it (a head over a neck) is an occluder. So is one that runs along
    most of the area's rim (:data:`DETAIL_RIM`: an outline stroke drawn on a fill that
    reaches under all of it), and one that divides the area, joining it to another piece of
    the same paint (``others``, an array of them: a stroke across a face).
    """
    footprint = shape.footprint
    if footprint.area <= 0:
        return None
    inside = overlay.intersection(footprint, silhouette)
    if inside.area < DETAIL_INSIDE * footprint.area:
        return None
    rim = piece.exterior
    if rim.intersection(footprint.buffer(tolerance)).length > DETAIL_RIM * rim.length:
        return None
    # Within the drawing's tolerance, not exactly: whether two flattened outlines touch, or
    # miss by a rounding error, must not depend on the scale they are drawn at.
    if others.size and shapely.dwithin(others, footprint, tolerance).any():
        return None
    return inside


def _strata(piece: Polygon, makers: Sequence[Painted]) -> tuple[Stratum, ...]:
    """The parts of ``piece`` each of the shapes that paint it leaves visible, by their place in
    the painter's order; none when those shapes lie at one place (one shape, most often)."""
    if len({f.order for f in makers}) < 2:
        return ()
    # Polygons only: where a shape's fill meets the piece at a corner alone, GEOS gives the point
    # too, and a stratum that casts (cast shadows) is a volume over its region.
    parts = [(f.order, overlay.intersection(f.visible_fill, piece)) for f in makers]
    parts = [(order, overlay.joined_polygons(region, overlaid=True)) for order, region in parts]
    found = tuple(Stratum(order, region) for order, region in parts if region.area > 0)
    return found if len({s.order for s in found}) > 1 else ()


def _front_parts(silhouette: BaseGeometry, piece: Polygon, over: Sequence[Painted]) -> tuple[Polygon, ...]:
    """The parts of an area (``piece``, of the fills ``silhouette``) that the open lines drawn
    over it close off (:func:`svgshade.geometry.parts.lined_parts`): of the fills whole, the
    volume a part casts from, its lines' ink in it."""
    lines = [
        InkLine(shapely.LineString(points), d.shape.stroke_width)
        for d in over
        if d.shape.stroke is not None and d.shape.stroke_width > 0 and not d.visible_stroke.is_empty
        for points, closed in zip(d.shape.subpaths, d.shape.closed, strict=True)
        if not closed and len(points) >= 2
    ]
    if len(lines) < 2:
        return ()
    return tuple(part for part in lined_parts(silhouette, lines) if part.intersects(piece))


def make_area(
    seed: Point,
    polygon: Polygon,
    detail_fraction: float = DETAIL_FRACTION,
    under: BaseGeometry | None = None,
) -> Area:
    """An area from its free-space polygon: holes into details and walls, and its pixel.

    ``under`` are details painted over the area, which the shade walks under: the
    walls follow ``polygon`` with them filled in, and the shade is clipped to
    ``polygon`` itself, so it never paints over them.
    """
    walked = polygon
    extra: list[Polygon] = []
    if under is not None and not under.is_empty:
        joined = overlay.union(polygon, under)
        walked = next(
            (g for g in shapely.get_parts(joined) if isinstance(g, Polygon) and g.intersects(polygon)), polygon
        )
        extra = [g for g in shapely.get_parts(under) if isinstance(g, Polygon) and g.area > 0]
    outline = Polygon(walked.exterior)
    details, wall_rings, wall_holes = list(extra), [np.asarray(walked.exterior.coords)], []
    for hole in walked.interiors:
        hole_poly = Polygon(hole)
        if hole_poly.area < detail_fraction * outline.area:
            details.append(hole_poly)
        else:
            wall_rings.append(np.asarray(hole.coords))
            wall_holes.append(hole)
    return Area(
        seed=seed,
        polygon=polygon,
        outline=outline,
        walls=Walls.from_rings(wall_rings),
        details=tuple(details),
        pixel=math.sqrt(outline.area) * PIXEL_PER_ROOT_AREA,
        form=Form(Polygon(walked.exterior, wall_holes)),
    )


def _faces(
    given: list[BaseGeometry], cuts: list[BaseGeometry], seen_in: Sequence[Callable[[Polygon], bool]] = ()
) -> list[Polygon]:
    """The polygons of ``given`` cut by each of ``cuts`` in turn into the faces they make: a cut
    splits only the parts it overlaps (found by their boxes first, then exactly), inside it
    and outside, and empty halves are dropped, so the parts are the faces the cuts make, not
    two to the power of the cuts. Part by part, so that a cut costs what it crosses, not the
    whole paint (a tiling of many translucent tiles). With ``seen_in`` (one predicate a cut),
    a part is split only by a cut whose edge shows in it (:meth:`Painted.edge_seen_in`)."""
    parts = [g for g in given if isinstance(g, Polygon)]
    for k, cut in enumerate(cuts):
        if not parts:
            break
        array = np.asarray(parts, dtype=object)
        boxes = shapely.bounds(array)
        x0, y0, x1, y1 = cut.bounds
        near = np.flatnonzero((boxes[:, 0] <= x1) & (boxes[:, 2] >= x0) & (boxes[:, 1] <= y1) & (boxes[:, 3] >= y0))
        if len(near) == 0:
            continue
        shapely.prepare(cut)  # tested against every part near it
        # A part wholly inside the cut is one face already: only those it crosses are split.
        near = near[shapely.intersects(cut, array[near]) & ~shapely.contains(cut, array[near])]
        if seen_in:
            near = np.array([i for i in near.tolist() if seen_in[k](parts[i])], dtype=int)
        split = set(near.tolist())
        halves = [h for i in near for h in (overlay.intersection(parts[i], cut), overlay.difference(parts[i], cut))]
        parts = [g for i, g in enumerate(parts) if i not in split]
        parts += [
            piece for h in halves for piece in shapely.get_parts(h) if isinstance(piece, Polygon) and not piece.is_empty
        ]
    return parts
