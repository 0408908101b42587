"""Tones: a colour designer's shadow, second shadow and highlight, each a region of the form's
surface (:mod:`svgshade.geometry.surface`) where ``n . l`` crosses a threshold.

Where the paper stops short: it builds one shade, the side away from the light. Cel pipelines
paint each colour in several tones (a first shadow, a second, a highlight), and with a surface
every tone is one more threshold on the same ``n . l``:

- ``shadow``: ``n . l < 0``, the shade itself (the paper's, Eq. 1's crescent on a disc);
- ``shadow2``: ``n . l < -0.5``, the core shadow, inside the shadow;
- ``highlight``: ``n . l > 0.85``, the spot facing the light, touching no shadow;
- ``rim``: ``n . l_rim > 0.2`` under a second light of its own (a rim light, typically behind
  the drawing, elevation below 0): a band along the silhouette on that light's side, its width
  set by the threshold (nijiGPen's rim light is the reference).

Thresholds can be set (:meth:`ToneSet.of`). A tone is clipped to its shade's area as the shade
is, and nested: ``shadow2`` lies inside the shade, the highlight outside it. On a disc each tone
is the sphere's own region of ``n . l`` (``tests/test_tones.py``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal, get_args

import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..errors import InputError
from ..geometry.areas import Area, Form
from ..geometry.overlay import intersection_of, joined_polygons, union_all
from ..geometry.surface import Surface, SurfaceMemo
from ..light import Light

#: The tones a shade can carry beside itself, as the command line and jobs name them.
ToneName = Literal["shadow", "shadow2", "highlight", "rim"]
TONE_NAMES: tuple[ToneName, ...] = get_args(ToneName)
#: Each tone's default threshold on ``n . l`` (below it for shadows, above it for the highlight).
DEFAULT_THRESHOLDS: dict[ToneName, float] = {"shadow": 0.0, "shadow2": -0.5, "highlight": 0.85, "rim": 0.2}
#: The tones that light the form (above their threshold), not shade it.
LIT_TONES = ("highlight", "rim")


@dataclass(frozen=True)
class ToneSet:
    """Which tones to build beside the shade, each with its threshold on ``n . l``, in the
    order given. ``shadow`` (the shade itself) is always built; listing it changes nothing
    but its threshold's place in the order. ``rim`` is the rim tone's own light."""

    thresholds: tuple[tuple[ToneName, float], ...] = ()
    rim: Light | None = None

    @classmethod
    def of(
        cls, names: str | Sequence[str], overrides: Mapping[str, float] | None = None, rim: Light | None = None
    ) -> ToneSet:
        """The tones ``names`` lists (``"shadow,shadow2,highlight"`` or a list), each at its
        default threshold unless ``overrides`` sets it (``{"shadow2": -0.4}``); a ``rim``
        light adds the rim tone."""
        listed = [n.strip() for n in (names.split(",") if isinstance(names, str) else names) if n.strip()]
        if rim is not None and "rim" not in listed:
            listed.append("rim")
        if "rim" in listed and rim is None:
            raise InputError("the rim tone needs a rim light (--rim AZ,EL: a sun behind the drawing)")
        overrides = dict(overrides or {})
        chosen: list[tuple[ToneName, float]] = []
        for name in [*listed, *(n for n in overrides if n not in listed)]:
            tone = next((t for t in TONE_NAMES if t == name), None)
            if tone is None:
                raise InputError(f"a tone is one of {', '.join(TONE_NAMES)}, got '{name}'")
            threshold = float(overrides.get(name, DEFAULT_THRESHOLDS[tone]))
            if not -1.0 <= threshold <= 1.0:
                raise InputError(f"a tone's threshold is n . l, from -1 to 1, got {threshold:g} for {name}")
            if all(t != tone for t, _ in chosen):
                chosen.append((tone, threshold))
        return cls(tuple(chosen), rim)

    @property
    def shadow_threshold(self) -> float:
        return dict(self.thresholds).get("shadow", DEFAULT_THRESHOLDS["shadow"])

    @property
    def extra(self) -> tuple[tuple[ToneName, float], ...]:
        """The tones besides the shade itself."""
        return tuple((t, v) for t, v in self.thresholds if t != "shadow")


#: No tones beside the shade: today's single shade.
NO_TONES = ToneSet()


@dataclass(frozen=True)
class Tone:
    """One tone of a shade: its name, its threshold on ``n . l`` and its region (root user
    units, inside the shade's area; empty when the light gives none)."""

    name: ToneName
    threshold: float
    geometry: BaseGeometry


def tone_regions(
    area: Area,
    light: Light,
    concave: bool,
    shade: BaseGeometry,
    tones: ToneSet,
    protect: BaseGeometry | None = None,
    surfaces: SurfaceMemo | None = None,
    other_keys: tuple[Light, ...] = (),
    form: Form | None = None,
) -> tuple[Tone, ...]:
    """The tones of the shade ``shade`` of ``area`` under ``light``, besides the shade itself,
    read off the area's form's surface and clipped to the area (and clear of ``protect``'s
    ink): a second shadow inside ``shade``, a highlight outside it. With further key lights
    ``other_keys``, a shadow tone is where every key light leaves it (the intersection) and
    the highlight is where any one gives it (the union)."""
    surface = (form or area.form).surface_from(surfaces)  # ``form``: the area's, or shaped
    found = []
    floor = TONE_CRUMB_FRACTION * area.outline.area
    for name, threshold in tones.extra:
        keys = (tones.rim,) if name == "rim" and tones.rim is not None else (light, *other_keys)
        region = _tone_region(surface, keys, name, threshold, concave)
        if region.is_empty:
            clipped: BaseGeometry = Polygon()
        elif name == "rim":  # in the area: a rim light catches the shadow side too
            clipped = _clipped(region, area.polygon)
        elif name == "highlight":  # in the area, off the shade
            clipped = _clipped(region, area.polygon)
            clipped = clipped.difference(shade) if shapely.intersects(clipped, shade) else clipped
        else:  # a shadow inside the shade, which lies in the area already
            clipped = region.intersection(shade)
        if protect is not None and not clipped.is_empty:
            clipped = clipped.difference(protect)
        # ``clipped`` is an overlay's result, or a contour's region that was one already.
        found.append(Tone(name, threshold, joined_polygons(clipped, floor, overlaid=True)))
    return tuple(found)


def _clipped(region: BaseGeometry, within: BaseGeometry) -> BaseGeometry:
    """``region`` clipped to ``within`` (an area's polygon, or a shade): as it is where it lies
    inside already, as a highlight mostly does, with no overlay. The test is a prepared
    geometry's, which an area's polygon keeps for every relight: microseconds, where the
    overlay against an outline of thousands of vertices costs most of a tone."""
    shapely.prepare(within)
    return region if shapely.contains_properly(within, region) else region.intersection(within)


def _tone_region(
    surface: Surface, keys: tuple[Light, ...], name: ToneName, threshold: float, concave: bool
) -> BaseGeometry:
    """Where tone ``name`` lies on ``surface`` under the key lights ``keys``: a lit tone where
    any of them gives it, a shadow tone where all of them do.

    ``surface`` is the form's, on the shade's own grid. Off zero a tone can be a band along the
    rim thinner than a cell; its contour through ``nz^2`` run on past the silhouette
    (:meth:`Surface.below <svgshade.geometry.surface.Surface.below>`) still keeps a second
    shadow's and a highlight's terminator within a quarter of a percent of a disc's radius of
    the sphere's, as the shade's own keeps. A grid twice finer kept a tenth of a percent, at
    twice the toned relight's cost."""

    def under(lit_by: Light) -> BaseGeometry:
        below = surface.below(lit_by, threshold, concave)
        return surface.where_positive(-below if name in LIT_TONES else below)

    if len(keys) == 1:
        return under(keys[0])
    if name in LIT_TONES:
        return union_all([under(lit_by) for lit_by in keys])
    return intersection_of(under(lit_by) for lit_by in keys)


#: Pieces of a tone smaller than this share of its area are the contour's crumbs.
TONE_CRUMB_FRACTION = 1e-4


#: A trace line keeps off the form's outline by this share of the area's pixel.
TRACE_CLEARANCE_PIXELS = 0.75


def terminator(region: BaseGeometry, area: Area) -> BaseGeometry:
    """The tone's terminator: the boundary of its ``region`` inside the form, without the
    parts that run along the area's outline or round its details (what colour-trace lines
    draw, 色トレス), as lines in root user units; empty when the region is."""
    import shapely

    if region.is_empty:
        return shapely.MultiLineString()
    rim = area.polygon.boundary.buffer(TRACE_CLEARANCE_PIXELS * area.pixel, quad_segs=2)
    lines = region.boundary.difference(rim)
    kept = [g for g in shapely.get_parts(shapely.line_merge(lines)) if g.length > area.pixel]
    return shapely.multilinestrings(kept) if kept else shapely.MultiLineString()
