"""Shade construction, section 4.2 of Hudon et al. (2018), as ``paper-notes.md`` reads it.

Three constructions (:data:`Construction`), each from a click inside a closed
:class:`~svgshade.geometry.areas.Area`:

- ``surface`` (the default): the shade is where the form's inflated surface
  (:mod:`svgshade.geometry.surface`) faces away from the light, ``n . l < 0``, clipped to the
  area; on a disc that is Eq. 1's crescent. The chords of the sweep still give the
  construction points that propagation compares (section 5), but not the shade's shape.
- ``chords``: Eq. 1 on every chord of the area (:mod:`svgshade.shading.chordsweep`), each run of
  chords closed as the paper closes its line, and joined.
- ``walk``: the paper's single walk from the click, steps 1-3 below.

The walk and the chords:

1. the walk (:mod:`svgshade.shading.walk`) builds the shade line from the chords along
   the light, Eq. 1 (Eq. 3 for concave shapes) on each;
2. concave lines are accentuated (Eq. 4), and the points are smoothed by the
   bilateral filter of Eq. 2 (:mod:`svgshade.shading.filter`; end points kept);
3. the shade is closed on the far neighbours (near ones for concave shades),
   clipped to the area so it never leaves it nor paints over ink.

Where this goes past the paper: the closing side is pushed past the outline
and clipped by the exact area (:func:`_close`), so the shade follows the
outline itself rather than the chords between sampled neighbours; a filtered
point that leaves the area near a tip is put back on its own chord
(:func:`on_chords`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Literal

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..constructions import CONSTRUCTIONS, DEFAULT_CONSTRUCTION, Construction
from ..drawing import Drawing, Point
from ..errors import InputError
from ..geometry.analysis import Analysis
from ..geometry.areas import ALL_INK, DETAIL_FRACTION, Area, Bounds, Form
from ..geometry.overlay import as_one, intersection, joined_polygons, polygons_over
from ..geometry.surface import SurfaceMemo
from ..io.flatten import catmull_rom
from ..light import Light, PointLight, Sun
from .chordsweep import Run, point_runs, runs
from .filter import bilateral_filter_lines
from .tones import NO_TONES, Tone, ToneSet, terminator, tone_regions
from .walk import Chord, Stop, Turning, Walker

GAMMA = 0.1  # concave accentuation (Eq. 4)
ZETA = 0.05
#: Rings longer than this are never handed to make_valid (see ring_polygon).
MAX_REPAIR_VERTICES = 4000
#: A repaired ring must keep at least this share of the area it encloses.
REPAIR_KEEPS = 0.5
#: The closing side is pushed past the outline by this share of the chord width...
PUSH_WIDTHS = 0.25
#: ...and at least this many area pixels.
PUSH_PIXELS = 4.0


@dataclass(frozen=True)
class ShadeLine:
    """One shade line's points of section 4.2, each (n, 2): filtered, raw, far and near
    neighbours, and search points."""

    points: np.ndarray
    raw: np.ndarray
    far: np.ndarray
    near: np.ndarray
    search: np.ndarray

    @classmethod
    def empty(cls) -> ShadeLine:
        """No line: a shade with nothing to shade."""
        return cls(*(np.zeros((0, 2)),) * 5).frozen()

    def frozen(self) -> ShadeLine:
        for arr in (self.points, self.raw, self.far, self.near, self.search):
            arr.setflags(write=False)
        return self

    def get(self) -> ShadeLine:
        """The line itself (as :meth:`LineWhenAsked.get` gives its built one)."""
        return self


class LineWhenAsked:
    """A shade line built the first time it is asked for, then kept.

    A surface shade's outline does not need its chords: only propagation (section 5) and
    the report read its line. So a relight, which only re-thresholds the form's normals,
    does not sweep the chords again. Pickled with the line built.
    """

    def __init__(self, build: Callable[[], ShadeLine]) -> None:
        self._build: Callable[[], ShadeLine] | None = build
        self._line: ShadeLine | None = None

    def get(self) -> ShadeLine:
        if self._line is None:
            assert self._build is not None
            self._line = self._build().frozen()
            self._build = None
        return self._line

    def __getstate__(self) -> dict[str, object]:
        return {"_line": self.get(), "_build": None}


@dataclass(frozen=True, eq=False)
class Shade:
    """A shade line and the shade area it closes, in root user units.

    ``points`` (n, 2) are the filtered shade border points in order along the
    line; ``raw_points``, ``far``, ``near`` and ``search`` (each (n, 2)) are
    the construction points of section 4.2 (propagation and shadows use them),
    kept in ``line`` (for a surface shade, built when first asked). ``geometry``
    is the shade area (a shapely Polygon or MultiPolygon, maybe empty), inside
    ``area`` and free of ink. ``stops`` says why each end of the line stopped;
    ``tries`` counts the chord evaluations. ``lines`` counts a whole-area shade's
    shade lines (runs of chords), or a surface shade's pieces; the construction
    points are then its longest run's. ``joined`` are the clicks in the further areas of a
    union of areas shaded as one form (``area:N+M``), in the seed's frame.
    """

    name: str
    seed: Point
    light: Light
    concave: bool
    line: ShadeLine | LineWhenAsked
    geometry: BaseGeometry
    area: Area
    stops: tuple[Stop, Stop]
    tries: int = 0
    lines: int = 1
    joined: tuple[Point, ...] = ()  # clicks in the further areas of a union
    tones: tuple[Tone, ...] = ()  # the tones besides the shade itself (svgshade.shading.tones)
    other_keys: tuple[Light, ...] = ()  # further key lights the shade is also out of (shade_in_area)

    @property
    def kind(self) -> Literal["shade"]:
        """What the writer draws this as (:class:`svgshade.io.writer.Drawn`)."""
        return "shade"

    @property
    def clip(self) -> BaseGeometry:
        """Where a softened shade may spread (:class:`svgshade.io.writer.Drawn`): its area."""
        return self.area.polygon

    def terminators(self) -> list[tuple[str, BaseGeometry]]:
        """Each tone's terminator (the shade's own first, as ``shadow``), inside the form
        and never along its outline: what trace lines draw (:func:`tones.terminator`)."""
        found = [("shadow", terminator(self.geometry, self.area))]
        found += [(tone.name, terminator(tone.geometry, self.area)) for tone in self.tones]
        return [(name, lines) for name, lines in found if not lines.is_empty]

    @property
    def clicks(self) -> tuple[Point, ...]:
        """Every click the shade was built from: the seed, then those of a union's further areas."""
        return (self.seed, *self.joined)

    @property
    def construction(self) -> ShadeLine:
        """The shade line's construction points."""
        return self.line.get()

    @property
    def points(self) -> np.ndarray:
        return self.construction.points

    @property
    def raw_points(self) -> np.ndarray:
        return self.construction.raw

    @property
    def far(self) -> np.ndarray:
        return self.construction.far

    @property
    def near(self) -> np.ndarray:
        return self.construction.near

    @property
    def search(self) -> np.ndarray:
        return self.construction.search

    @property
    def widths(self) -> np.ndarray:
        """Omega of section 5.2: the chord width ||N_f - N_n|| at each point, (n,)."""
        return np.hypot(*(self.far - self.near).T)

    @property
    def fraction(self) -> float:
        """The share of the clicked area the shade covers (0..1)."""
        total = self.area.polygon.area
        return float(self.geometry.area / total) if total > 0 else 0.0


def concave_accentuation(shade: np.ndarray, far: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Eq. 4: move each S toward the chord middle by (zeta + gamma (1 - t / M_T)) ||S - B||."""
    middle = (far + near) / 2.0
    thickness = np.hypot(*(near - shade).T)
    top = thickness.max() if len(thickness) else 0.0
    rel = thickness / top if top > 0 else np.zeros_like(thickness)
    pull = ZETA + GAMMA * (1.0 - rel)  # fraction of ||S - B|| to travel
    return shade + pull[:, None] * (middle - shade)


def _close(shade: np.ndarray, side: np.ndarray, dirs: np.ndarray, push: np.ndarray, area: Area) -> BaseGeometry:
    """The area between the shade line and the closing side, clipped to the area.

    The shade line (n, 2) is drawn as its Catmull-Rom curve. The closing side
    (n, 2) is pushed a little past the outline (``push`` (n,) along ``dirs``
    (n, 2)) so that, clipped by the exact area, the shade follows the outline
    itself rather than the chords between sampled neighbours.
    """
    if len(shade) < 2:
        return Polygon()
    curve = catmull_rom(shade)
    pushed = ring_polygon(np.concatenate([curve, (side + push[:, None] * dirs)[::-1]]))
    clipped = pushed.intersection(area.polygon)
    floor = 1e-9 * area.polygon.area  # drops the zero-area slivers clipping leaves at the ends
    pieces = polygons_over(clipped, floor)
    if len(pieces) <= 1:
        return pieces[0] if pieces else Polygon()
    # Pieces of the pushed strip that crossed a thin wall into another part of the
    # same area are not this shade: keep only pieces overlapping the unpushed one.
    core = ring_polygon(np.concatenate([curve, side[::-1]]))
    keep = [g for g in pieces if g.intersection(core).area > floor]
    if not keep:
        return Polygon()
    return shapely.union_all(keep) if len(keep) > 1 else keep[0]


def ring_polygon(ring: np.ndarray) -> BaseGeometry:
    """The polygon a closed ring (n, 2) encloses, repaired where it crosses itself.

    Pushed ends can cross the line near its tips. The ring is turned to run
    counter-clockwise first: GEOS's repairs keep what a ring winds positively
    around, and would take a clockwise main part for a hole.

    A repair is kept only if it keeps most of what the ring encloses (its
    shoelace area): where a tiny cusp at the line's end pinches the ring, both
    ``buffer(0)`` and ``make_valid``'s structure method can keep the pinch and
    drop the body (a grazing sun's shade came out empty). Then the linework
    method, which keeps every face the ring's lines enclose, decides.
    """
    x, y = ring[:, 0], ring[:, 1]
    signed = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) / 2.0  # shoelace
    if signed < 0:
        ring = ring[::-1]
    polygon = Polygon(ring)
    if polygon.is_valid:
        return polygon

    def polygons(geometry: BaseGeometry) -> BaseGeometry:
        parts = [g for g in shapely.get_parts(geometry) if g.geom_type == "Polygon" and g.area > 0]
        return shapely.union_all(parts) if len(parts) != 1 else parts[0]

    # buffer(0) is about n log n; make_valid can take minutes on a long ring that
    # crosses itself often, so it is only the fallback, for short rings.
    tried = [polygons(polygon.buffer(0))]
    repairs: list[Callable[[], BaseGeometry]] = [
        lambda: shapely.make_valid(polygon, method="structure"),
        lambda: shapely.make_valid(polygon, method="linework"),
    ]
    for repair in repairs if len(ring) <= MAX_REPAIR_VERTICES else []:
        if tried[-1].is_valid and tried[-1].area >= REPAIR_KEEPS * abs(signed):
            break
        tried.append(polygons(repair()))
    return max((g for g in tried if g.is_valid), key=lambda g: g.area, default=Polygon())


def on_chords(points: np.ndarray, far: np.ndarray, near: np.ndarray) -> np.ndarray:
    """Each point (n, 2) moved to the nearest place on its own chord [near, far] (n, 2).

    Near a tip, where chords are short and the line bends, the filter can move
    a point off its chord and out of the area; back on its chord it is inside
    again, and what the filter did along the chord is kept.
    """
    chord = near - far
    length2 = (chord * chord).sum(axis=1)
    t = np.divide(((points - far) * chord).sum(axis=1), length2, out=np.zeros(len(points)), where=length2 > 0)
    placed = far + np.clip(t, 0.0, 1.0)[:, None] * chord
    return np.where(length2[:, None] > 0, placed, points)


def build_shade(
    subject: Drawing | Analysis,
    light: Light,
    seed: Sequence[float],
    *,
    name: str = "shade",
    concave: bool = False,
    bounds: Bounds = ALL_INK,
    detail_fraction: float = DETAIL_FRACTION,
    construction: Construction = DEFAULT_CONSTRUCTION,
    joined: Sequence[Sequence[float]] = (),
    surfaces: SurfaceMemo | None = None,
    tones: ToneSet = NO_TONES,
    other_keys: Sequence[Light] = (),
    creases: bool = False,
    parts: bool = False,
) -> Shade:
    """Build the shade of the closed area around ``seed`` (x, y) under ``light``, by
    ``construction`` (see the module docstring). ``joined`` are clicks in further areas that
    form one form with the seed's (:meth:`InkMap.united`; they must touch it or each other).
    ``other_keys`` are further key lights: the shade is then where none of them reaches
    (:func:`shade_in_area`). With ``creases``, lines drawn inside the form fold its surface;
    with ``parts``, its thin necks part it.

    ``subject`` is the drawing, or an :class:`~svgshade.geometry.analysis.Analysis` of it that
    keeps the areas found for the next call. ``bounds`` says which ink bounds the area: its
    layers (all by default), the invisible-lines layer, and the gaps closed
    (:mod:`svgshade.geometry.gaps`). Raises :class:`~svgshade.errors.SeedError` when the
    seed is not inside a closed area.
    """
    if len(seed) != 2:
        raise InputError(f"a seed is two numbers, got {tuple(seed)}")
    inkmap = Analysis.of(subject).inkmap(bounds)
    area = inkmap.united([seed, *joined], detail_fraction) if joined else inkmap.area_at(seed, detail_fraction)
    shade = shade_in_area(
        area, light, name=name, concave=concave, protect=inkmap.protect, construction=construction, surfaces=surfaces,
        tones=tones, other_keys=other_keys, creases=creases, parts=parts,
    )  # fmt: skip
    if not joined:
        return shade
    return dataclasses.replace(shade, joined=tuple((float(p[0]), float(p[1])) for p in joined))


def shade_in_area(
    area: Area,
    light: Light,
    *,
    name: str = "shade",
    concave: bool = False,
    protect: BaseGeometry | None = None,
    construction: Construction = DEFAULT_CONSTRUCTION,
    surfaces: SurfaceMemo | None = None,
    tones: ToneSet = NO_TONES,
    other_keys: Sequence[Light] = (),
    creases: bool = False,
    parts: bool = False,
) -> Shade:
    """The shade construction of section 4.2 inside an already found area, by
    ``construction`` (see the module docstring); a surface is taken from ``surfaces`` when
    it holds the area's form. With ``tones``, the tones besides the shade are read off the
    form's surface whatever the construction, and kept in :attr:`Shade.tones`.

    Past the paper, which takes one light: with ``other_keys`` (further key lights, as a
    colour designer's sheet lights a character by a key and a fill) the shade is where no key
    light reaches, the intersection of each one's shade by the same construction; each
    shadow tone likewise, and the highlight is wherever any key light gives one, off the
    shade. The shade line (what propagation compares) stays ``light``'s: a form's widths
    along one light are what carry it from frame to frame.

    Past the paper too, and only when asked (by default details never shape the surface):
    with ``creases`` the lines drawn inside the form (:attr:`Area.crease_lines`: a nose, a
    fold, a seam) crease its surface, as Lumo reads interior lines; with ``parts`` its thin
    necks part it (a head on its neck, a hand at its wrist: :mod:`svgshade.geometry.parts`).
    Each is asked for on its own; the surface construction and the tones read the shaped
    surface."""
    # The shade's own threshold moved off 0 is read as the tones are; at 0
    # (the default) the shade is the plain one, so turning tones on never moves the shade.
    threshold = tones.shadow_threshold or None
    form = area.form.shaped(area.crease_lines if creases else (), parted=parts)
    shade = _built(area, light, name, concave, protect, construction, surfaces, threshold, form)
    if other_keys:
        shade = _under_every_key(shade, other_keys, construction, surfaces, threshold, protect, form)
    if not tones.extra:
        return shade
    found = tone_regions(area, light, concave, shade.geometry, tones, protect, surfaces, tuple(other_keys), form)
    return dataclasses.replace(shade, tones=found)


def _under_every_key(
    shade: Shade,
    other_keys: Sequence[Light],
    construction: Construction,
    surfaces: SurfaceMemo | None,
    threshold: float | None,
    protect: BaseGeometry | None,
    form: Form,
) -> Shade:
    """``shade`` (under its own light) cut to where none of ``other_keys`` reaches either:
    the intersection of every key light's shade of the same area, by the same construction."""
    geometry = shade.geometry
    for other in other_keys:
        if geometry.is_empty:
            break
        under = _built(shade.area, other, shade.name, shade.concave, protect, construction, surfaces, threshold, form)
        geometry = joined_polygons(intersection(geometry, under.geometry), CRUMB_FRACTION * shade.area.outline.area)
    pieces = int(shapely.get_num_geometries(geometry)) if not geometry.is_empty else 0
    lines = pieces if construction == "surface" else shade.lines
    return dataclasses.replace(shade, geometry=geometry, lines=lines, other_keys=tuple(other_keys))


def _built(
    area: Area,
    light: Light,
    name: str,
    concave: bool,
    protect: BaseGeometry | None,
    construction: Construction,
    surfaces: SurfaceMemo | None,
    threshold: float | None,
    form: Form,
) -> Shade:
    """:func:`shade_in_area`'s shade itself (``threshold``: the surface's shadow tone's, when
    tones are asked for; ``None``, the plain shade), on ``form``'s surface."""
    if construction not in CONSTRUCTIONS:
        raise InputError(f"a construction is one of {', '.join(CONSTRUCTIONS)}, got {construction!r}")
    if construction != "walk" and (isinstance(light, PointLight) or light.theta > 0.0):
        if construction == "surface":
            return _on_surface(
                area, light, name=name, concave=concave, protect=protect, surfaces=surfaces, threshold=threshold,
                form=form,
            )  # fmt: skip
        return _swept(area, light, name=name, concave=concave, protect=protect)
    walker = Walker(area, light, concave)
    start = walker.chord(float(area.seed[0]), float(area.seed[1]))
    # No chord: a point light straight above the seed has no azimuth. A sun facing
    # the drawing casts no shade. Either way the shade is empty.
    if start is None or (isinstance(light, Sun) and light.theta == 0.0):
        stop = Stop.LIGHT_ABOVE_SEED if start is None else Stop.LIGHT_FACES
        return Shade(
            name=name, seed=area.seed, light=light, concave=concave, line=ShadeLine.empty(),
            geometry=Polygon(), area=area, stops=(stop, stop),
        )  # fmt: skip
    plus = walker.walk(start, +1.0, [], Turning())
    minus = walker.walk(start, -1.0, plus.chords, plus.turning)
    chords = [*walker.finish(minus, start)[::-1], start, *walker.finish(plus, start)]
    search, far, near, raw, dirs = _construction_arrays(chords)
    points, geometry = _line_geometry(raw, far, near, dirs, area, concave)
    line = ShadeLine(points, raw, far, near, search)
    return _result(area, light, name, concave, line, geometry, protect, (minus.stop, plus.stop), walker.tries, 1)


def _result(
    area: Area,
    light: Light,
    name: str,
    concave: bool,
    line: ShadeLine | LineWhenAsked,
    geometry: BaseGeometry,
    protect: BaseGeometry | None,
    stops: tuple[Stop, Stop],
    tries: int,
    lines: int,
) -> Shade:
    """The finished shade: never over protected ink, its construction frozen."""
    if protect is not None and not geometry.is_empty:
        geometry = geometry.difference(protect)
    return Shade(
        name=name,
        seed=area.seed,
        light=light,
        concave=concave,
        line=line.frozen() if isinstance(line, ShadeLine) else line,
        geometry=geometry,
        area=area,
        stops=stops,
        tries=tries,
        lines=lines,
    )


def _line_geometry(
    raw: np.ndarray, far: np.ndarray, near: np.ndarray, dirs: np.ndarray, area: Area, concave: bool
) -> tuple[np.ndarray, BaseGeometry]:
    """One shade line's filtered points and the shade it closes (section 4.2.3)."""
    return _lines_geometry([(raw, far, near, dirs)], area, concave)[0]


def _lines_geometry(
    lines: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]], area: Area, concave: bool
) -> list[tuple[np.ndarray, BaseGeometry]]:
    """Each shade line's filtered points and the shade it closes (section 4.2.3), from its
    (raw, far, near, dirs) arrays. The lines are filtered in one pass (they are independent)."""
    accented = [concave_accentuation(raw, far, near) if concave else raw for raw, far, near, _ in lines]
    found = []
    for points, (_, far, near, dirs) in zip(bilateral_filter_lines(accented, area.pixel), lines, strict=True):
        outside = ~shapely.contains_xy(area.outline, points[:, 0], points[:, 1])  # details' holes are fine
        if outside.any():  # near a tip the filter can move a point out of the area
            points[outside] = on_chords(points[outside], far[outside], near[outside])
        push = np.maximum(PUSH_WIDTHS * np.hypot(*(far - near).T), PUSH_PIXELS * area.pixel)
        if concave:
            found.append((points, _close(points, near, -dirs, push, area)))
        else:
            found.append((points, _close(points, far, dirs, push, area)))
    return found


def _on_surface(
    area: Area,
    light: Light,
    *,
    name: str,
    concave: bool,
    protect: BaseGeometry | None,
    surfaces: SurfaceMemo | None,
    threshold: float | None,
    form: Form,
) -> Shade:
    """The shade read off the form's surface: where it faces away from the light, clipped to
    the area (so it passes under details and is cut out where they are drawn on top).

    The sweep's longest run still gives the shade line's construction points, Eq. 1's S on
    its chords among them: propagation (section 5) compares their widths, which do not
    depend on how the shade's outline is drawn.
    """
    surface = form.surface_from(surfaces)  # the area's form, or that form creased or parted
    if threshold is None:  # n . l < 0, contoured through the smooth quantity without a kink
        region = surface.region(light, concave)
    else:  # a shadow tone's threshold set off 0: n . l < threshold, as the tones are read
        region = surface.where_positive(surface.below(light, threshold, concave))
    geometry = _clean(region.intersection(area.polygon), area) if not region.is_empty else Polygon()
    line = LineWhenAsked(partial(_longest_run_line, area, light, concave))
    pieces = int(shapely.get_num_geometries(geometry)) if not geometry.is_empty else 0
    return _result(area, light, name, concave, line, geometry, protect, (Stop.OUTLINE,) * 2, 0, pieces)


def _longest_run_line(area: Area, light: Light, concave: bool) -> ShadeLine:
    """The shade line of the sweep's longest run of chords in ``area`` (section 4.2: Eq. 1
    or Eq. 3 on each chord, Eq. 4 on the line), as propagation reads it.

    Past the paper: its points are not smoothed by Eq. 2. The paper filters the shade line
    because it is the shade's border; a surface shade's border is the surface's contour, and
    of this line propagation reads only the chords' widths (Eqs. 6-8) and its candidates at
    quarters of its length (section 5.1), which the filter moves by a fraction of a pixel.
    For the same reason the run is not carried past its end lines (that serves a border)."""
    found = _sweep(area, light, concave, extended=False)
    if not found:
        return ShadeLine.empty()
    run = max(found, key=lambda r: len(r.shade))
    points = concave_accentuation(run.shade, run.far, run.near) if concave else run.shade.copy()
    return _run_line(points, run)


def _sweep(area: Area, light: Light, concave: bool, extended: bool = True) -> list[Run]:
    """The sweep's runs of chords in ``area`` that make a line (two chords or more); without
    ``extended``, their core chords only (see :func:`~svgshade.shading.chordsweep.runs`)."""
    swept = runs(area, light, concave, extended) if isinstance(light, Sun) else point_runs(area, light, concave)
    return [r for r in swept if len(r.shade) >= 2]


def _run_line(points: np.ndarray, run: Run) -> ShadeLine:
    """A run's shade line from its filtered ``points`` (n, 2): its core chords only (the
    chords carried past its ends serve its geometry, not propagation)."""
    c = run.core
    return ShadeLine(points[c].copy(), run.shade[c], run.far[c], run.near[c], run.search[c])


#: Pieces of a surface shade smaller than this share of the area are the contour's crumbs
#: at the silhouette, where the surface grazes the light.
CRUMB_FRACTION = 1e-4
#: Pieces of one shade closer than this share of its size (its bounds' diagonal), with no
#: ink between them, are joined: a gap that narrow is a crack, not two shades.
JOIN_FRACTION = 0.01
#: Where only the tips of two pieces come close, the gap is bridged by growing each by this
#: many times its width: a lens about four gap widths across, where growing them by the whole
#: reach left a knob that size on the shade's edge. 1.25 left a neck's crescents apart where
#: the gap lies at the outline's corner (the lens fell outside the area); 1.5 joined them.
BRIDGE_WIDTHS = 2.0


def _clean(geometry: BaseGeometry, area: Area) -> BaseGeometry:
    """The clipped shade as one clean geometry: no crumbs, and no cracks between pieces.

    Two pieces closer than :data:`JOIN_FRACTION` of the shade's size are bridged by what
    lies near both (:func:`_bridge`), clipped to the area again: so pieces are joined only
    across the area itself, never across ink or a detail drawn on top.
    """
    floor = CRUMB_FRACTION * area.outline.area
    pieces = polygons_over(geometry, floor)
    if len(pieces) > 1:
        # The pieces of one overlay's result: a multipolygon as they are, where a union of them
        # would overlay them again (half a relight's cost).
        joined = as_one(pieces)
        x0, y0, x1, y1 = joined.bounds
        reach = JOIN_FRACTION * math.hypot(x1 - x0, y1 - y0)
        tree = shapely.STRtree(pieces)
        pairs = [
            (i, j)
            for i, j in zip(*tree.query(pieces, predicate="dwithin", distance=reach).tolist(), strict=True)
            if i < j
        ]
        bridges = [_bridge(pieces[i], pieces[j], reach, area.polygon) for i, j in pairs]
        bridges = [b for b in bridges if not b.is_empty]
        if bridges:
            pieces = polygons_over(joined.union(shapely.union_all(bridges)), floor)
    return as_one(pieces)


def _bridge(piece: Polygon, other: Polygon, reach: float, within: BaseGeometry) -> BaseGeometry:
    """What joins two pieces of a shade across the crack between them (at most ``reach``
    wide) inside the area's polygon ``within``, never running on past it:

    - where their edges run side by side, the hollow the pair closed by ``reach`` fills
      (grown together, then shrunk back), within ``reach`` of both: the crack itself, ending
      in a fillet. What lies within ``reach`` of both, unclosed, runs on past the crack's
      ends where the pieces meet at a corner (a stripe's tip between them): a knob the size
      of ``reach`` on the shade's edge, over the lit side;
    - where only their tips come close (two crescents at a neck), which closing leaves
      open, what lies within :data:`BRIDGE_WIDTHS` gap widths of both: a lens a few gap
      widths across. Pieces that already touch need none there.
    """
    # Only what lies near both matters: within ``reach`` of both bounds. The closing there
    # reads the pieces up to twice ``reach`` further out, so each is cut to that window
    # first (a rectangle's clip, in one pass): its buffers are then of tens of vertices, not
    # of the whole piece's hundreds.
    (ax0, ay0, ax1, ay1), (bx0, by0, bx1, by1) = piece.bounds, other.bounds
    x0, y0 = max(ax0, bx0) - reach, max(ay0, by0) - reach
    x1, y1 = min(ax1, bx1) + reach, min(ay1, by1) + reach
    if x0 > x1 or y0 > y1:
        return Polygon()
    margin = 3.0 * reach
    window = (x0 - margin, y0 - margin, x1 + margin, y1 + margin)
    near, other_near = shapely.clip_by_rect(piece, *window), shapely.clip_by_rect(other, *window)
    grown, other_grown = near.buffer(reach, quad_segs=4), other_near.buffer(reach, quad_segs=4)
    closed = grown.union(other_grown).buffer(-reach, quad_segs=4)
    found = grown.intersection(other_grown).intersection(closed).intersection(within)
    parts = shapely.get_parts(found)
    if (shapely.intersects(parts, piece) & shapely.intersects(parts, other)).any():
        return found  # one part of it joins them: a lens besides would cap the crack's ends
    width = float(shapely.distance(near, other_near))
    if width > 0.0:
        grow = min(reach, BRIDGE_WIDTHS * width)
        lens = near.buffer(grow, quad_segs=4).intersection(other_near.buffer(grow, quad_segs=4))
        found = found.union(lens.intersection(within))
    return found


def _swept(area: Area, light: Light, *, name: str, concave: bool, protect: BaseGeometry | None) -> Shade:
    """The whole area's shade: every run of the sweep, closed and joined."""
    found = _sweep(area, light, concave)
    pieces, lines = [], []
    built = _lines_geometry([(run.shade.copy(), run.far, run.near, run.dirs) for run in found], area, concave)
    for run, (points, geometry) in zip(found, built, strict=True):
        lines.append((points, run))
        if not geometry.is_empty:
            pieces.append(geometry)
    geometry = shapely.union_all(pieces) if pieces else Polygon()
    main = ShadeLine.empty()
    if lines:  # the longest line stands for the shade's construction (propagation uses it)
        points, run = max(lines, key=lambda line: len(line[0]))
        main = _run_line(points, run)
    return _result(area, light, name, concave, main, geometry, protect, (Stop.OUTLINE,) * 2, 0, len(lines))


def empty_reason(shade: Shade) -> str:
    """Why a shade has nothing to shade, in words for a warning."""
    if Stop.LIGHT_FACES in shade.stops:
        return "the light faces the drawing"
    if Stop.LIGHT_ABOVE_SEED in shade.stops:
        return "the light stands right above the click"
    return "the area is too thin for this light, or the light lights all of it"


def _construction_arrays(chords: list[Chord]) -> tuple[np.ndarray, ...]:
    """The chords' search points, far and near neighbours, shade points and light
    directions, each (n, 2), in line order."""
    table = np.array([(c.px, c.py, c.fx, c.fy, c.nx, c.ny, c.sx, c.sy, c.dx, c.dy) for c in chords])
    return tuple(table[:, i : i + 2].copy() for i in range(0, 10, 2))
