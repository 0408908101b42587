"""Self-cast shadows, section 4.4 of Hudon et al. (2018), as ``paper-notes.md`` reads it.

A drag from A, in the casting area (in front), to B, in the receiving area:

1. theta is taken at X, where the drag crosses the stroke between the two areas
   (the middle of the drag's exit from A's area and entry into B's); with d the
   drag's length, Eq. 5 gives the depth difference ``dz = d / tan(theta)``.
2. Every point Q of the casting area's rim moves to ``Q + dz tan(theta_Q) d_Q``
   (theta_Q, d_Q of the light at Q; a sun moves every point by d along its
   direction, a point light's projection widens with distance).
3. The shadow is what of that projected silhouette falls inside B's area and
   is not behind A itself: clipped to B's area, it never leaves it nor paints
   over ink.

Where this goes past the paper: its border is the far neighbours of one shade
walk from A, so the shadow was only as wide as that walk's samples reached (a
strip narrower than the neck under a chin); the whole rim gives a band along
all of it. The shade construction at A (``Shadow.casting``) is still built:
propagation carries the shadow with it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import shapely
from shapely.geometry import LineString, Polygon
from shapely.geometry.base import BaseGeometry

from ..drawing import Drawing, Point
from ..errors import InputError, SeedError
from ..geometry.analysis import Analysis
from ..geometry.areas import ALL_INK, DETAIL_FRACTION, Area, Bounds
from ..light import Light
from .engine import Shade, ring_polygon, shade_in_area

#: The casting rim is sampled at least this many casting-area pixels apart.
RIM_SPACING = 2.0


@dataclass(frozen=True, eq=False)
class Shadow:
    """A self-cast shadow on the receiving area, in root user units.

    ``border`` (k, 2) are the casting rim's points whose projections, ``projected``
    (k, 2), land in the receiving area; ``depth`` is Eq. 5's
    dz; ``crossing`` is X. ``geometry`` is the shadow (shapely, maybe empty),
    inside ``area``, the receiving area.
    """

    name: str
    start: Point
    end: Point
    light: Light
    casting: Shade
    crossing: Point
    depth: float
    border: np.ndarray
    projected: np.ndarray
    geometry: BaseGeometry
    area: Area

    @property
    def kind(self) -> Literal["shadow"]:
        """What the writer draws this as (:class:`svgshade.io.writer.Drawn`)."""
        return "shadow"

    @property
    def tones(self) -> tuple[()]:
        """A shadow has no tones of its own (:class:`svgshade.io.writer.Drawn`)."""
        return ()

    @property
    def clip(self) -> None:
        """A shadow keeps its hard edge (:class:`svgshade.io.writer.Drawn`)."""
        return None

    def terminators(self) -> list[tuple[str, BaseGeometry]]:
        """A cast shadow's edge is the caster's, not a terminator: no trace lines."""
        return []

    @property
    def fraction(self) -> float:
        """The share of the receiving area the shadow covers (0..1)."""
        return float(self.geometry.area / self.area.polygon.area) if self.area.polygon.area > 0 else 0.0


def _crossing(start: np.ndarray, end: np.ndarray, cast: Area, receive: Area) -> np.ndarray:
    """X: the middle of where the drag leaves the casting area and enters the receiving one."""
    drag = LineString([start, end])
    length = drag.length

    def along(area: Area, at_start: bool) -> float:
        part = drag.intersection(area.polygon)
        pieces = [g for g in shapely.get_parts(part) if g.geom_type == "LineString" and not g.is_empty]
        anchor = shapely.Point(start if at_start else end)
        piece = min(pieces, key=lambda g: g.distance(anchor))
        ends = [drag.project(shapely.Point(c)) for c in (piece.coords[0], piece.coords[-1])]
        return max(ends) if at_start else min(ends)

    leave, enter = along(cast, True), along(receive, False)
    middle = (leave + enter) / 2.0 if enter >= leave else leave
    return start + (end - start) * (middle / length)


def build_shadow(
    subject: Drawing | Analysis,
    light: Light,
    start: Sequence[float],
    end: Sequence[float],
    *,
    name: str = "shadow",
    bounds: Bounds = ALL_INK,
    detail_fraction: float = DETAIL_FRACTION,
) -> Shadow:
    """The shadow the area around ``start`` casts on the area around ``end`` (a drag), in a
    drawing or an analysed one; ``bounds`` as for :func:`~svgshade.shading.engine.build_shade`.

    Raises :class:`~svgshade.errors.SeedError` when the drag starts or ends
    outside every closed area or stays in one area, and
    :class:`~svgshade.errors.InputError` when the shadow is undefined for this
    light (it faces the crossing point, grazes it or lights it from behind).
    """
    a = np.asarray(start, dtype=float).reshape(2)
    b = np.asarray(end, dtype=float).reshape(2)
    what = f"shadow drag ({a[0]:g}, {a[1]:g}) to ({b[0]:g}, {b[1]:g})"
    inkmap = Analysis.of(subject).inkmap(bounds)
    try:
        cast = inkmap.area_at((float(a[0]), float(a[1])), detail_fraction)
        receive = inkmap.area_at((float(b[0]), float(b[1])), detail_fraction)
    except SeedError as exc:
        raise SeedError(f"{what}: {exc.message}") from None
    if cast.polygon.equals(receive.polygon) or cast.polygon.contains(shapely.Point(b)):
        raise SeedError(f"{what} starts and ends in the same area; drag from the casting area to the receiving one")
    crossing = _crossing(a, b, cast, receive)
    _, theta_x = light.at(crossing[None, :])
    theta = float(theta_x[0])
    if not 0.0 < theta < math.pi / 2:
        why = "faces the crossing point" if theta == 0.0 else "grazes or lights from behind the crossing point"
        raise InputError(f"{what}: no shadow is defined, the light {why} ({light.describe()})")
    depth = float(np.hypot(*(b - a)) / math.tan(theta))  # Eq. 5
    casting = shade_in_area(cast, light, name=f"{name}-casting")
    rim = _rim(cast)
    d, theta_q = light.at(rim)
    projected = rim + (depth * np.tan(np.minimum(theta_q, math.pi / 2 - 1e-9)))[:, None] * d
    inside = receive.contains(projected)
    geometry = _cast_silhouette(projected, cast, receive)
    if inkmap.protect is not None and not geometry.is_empty:
        geometry = geometry.difference(inkmap.protect)
    kept_border, kept_projected = rim[inside], projected[inside]
    for arr in (kept_border, kept_projected):
        arr.setflags(write=False)
    return Shadow(
        name=name,
        start=(float(a[0]), float(a[1])),
        end=(float(b[0]), float(b[1])),
        light=light,
        casting=casting,
        crossing=(float(crossing[0]), float(crossing[1])),
        depth=depth,
        border=kept_border,
        projected=kept_projected,
        geometry=geometry,
        area=receive,
    )


def _rim(cast: Area) -> np.ndarray:
    """The casting area's outline (k, 2), points no farther apart than two of its pixels."""
    ring = shapely.segmentize(cast.outline.exterior, RIM_SPACING * cast.pixel)
    return np.asarray(ring.coords)[:-1]


def _cast_silhouette(projected: np.ndarray, cast: Area, receive: Area) -> BaseGeometry:
    """What of the casting silhouette, its rim projected (k, 2), falls in the receiving
    area and is not behind the casting area itself."""
    moved = ring_polygon(projected)
    if moved.is_empty:
        return Polygon()
    clipped = moved.intersection(receive.polygon).difference(cast.outline)
    floor = 1e-9 * receive.polygon.area
    keep = [g for g in shapely.get_parts(clipped) if g.geom_type == "Polygon" and g.area > floor]
    if not keep:
        return Polygon()
    return shapely.union_all(keep) if len(keep) > 1 else keep[0]
