"""Cast shadows from the stacking order: 2.5D shadow mapping in the drawing's own units.

Where the paper stops short: its only cast shadows are self-shadows an artist drags
(section 4.3, Eq. 5), one drag per pair of areas and frame. Yet the drawing already says
what lies in front of what: painter's order. A form drawn over another it overlaps or
touches (the head over the neck, the fringe over the face, an arm over the torso) lies in
front of it, and casts a shadow on it. Here every shaded form is raised over the forms
drawn before it by a depth gap, and a point of a receiving form is in shadow where the
ray from it toward the light passes through the raised form's volume.

The model, in the units of the drawing (z toward the viewer):

- The receiver is its plane (z = 0): what a cel artist paints a cast shadow on is the
  part's flat colour, and the receiver's own shade already says how it turns.
- The occluder is its inflated form, raised by the depth gap ``g``: the volume over its
  silhouette from z = g to z = g + h(p). ``h`` is the height of a surface of circular
  cross-sections, ``h = sqrt(d (2 w - d))`` for a point at distance ``d`` from the outline
  whose ridge (reached by steepest ascent of ``d``) is ``w`` from it: a disc's hemisphere
  and a tube's half cylinder, the same surface the shading's normals describe
  (:mod:`svgshade.geometry.surface`) on those forms.
- A ray from a receiver point toward a sun at elevation ``e`` rises by ``tan e`` a unit.
  The shadow is then the union, over heights ``lam`` from 0 to the form's top, of the part
  of the silhouette at least ``lam`` high, moved away from the light by
  ``(g + lam) / tan e``: every height at once, as a running maximum along the light on a
  grid whose rows follow it, contoured once (:func:`shadow_region`).

The gap is a share of the occluder's size (:data:`DEPTH_GAP_SHARE` of its largest
inscribed radius): forms drawn to scale against each other keep their shadows in scale.
A drag for a pair (the paper's Eq. 5) overrides the automatic shadow of that pair. A point
light is taken as a sun from the occluder's centre, and a light from behind the drawing
casts nothing forward.

Within one form too: a part its own lines close off (an arm drawn over the body by two lines
run in from the outline, :func:`svgshade.geometry.parts.lined_parts`) lies one step in front of
the rest of it, and casts on it as a form drawn over it would.

Shadows are clipped to the receiver's area (its details included, as its shade is) less
the occluder itself, and merged into the receiver's shade, so that it stays one clean
path in the receiver's shadow tone.

An area is not always at one place in the painter's order: one paint drawn in several
shapes (hair behind the head, and a lock of it over the face) makes one area of several
strata (:class:`~svgshade.geometry.areas.Stratum`). A form then lies over another by its
strata drawn after some of the other's, and those parts alone cast, each as a volume of its
own, as a lock drawn as a shape of its own would; they fall only on the strata drawn before
them (:func:`_overlap`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from ..geometry import overlay
from ..geometry.areas import Area
from ..geometry.surface import Heights, positive_region, radius_bounds
from ..light import Light, Sun
from .engine import Shade

#: The default depth gap between a form and one drawn over it, as a share of the front
#: form's largest inscribed radius.
DEPTH_GAP_SHARE = 0.25
#: Grid cells along a shadow region's longer side, at least (finer where the heights are).
REGION_CELLS = 40
#: No shadow (one empty polygon for all: shapely builds an empty one from its WKT each time).
_NOTHING = Polygon()
#: A form lies over another when they come this close (a share of the larger one's
#: inscribed radius): touching, across the line drawn between them.
TOUCH_SHARE = 0.2


@dataclass(frozen=True)
class CastSettings:
    """Cast shadows for every shaded form: ``depth_gap`` is the gap between a form and one
    drawn over it, as a share of the front form's inscribed radius, one gap a step; ``pairs``
    set it for a (front, back) pair of shade names, whatever the steps between them.

    ``markings`` name the shades that are markings painted on the form under them (an eye, a
    stripe, a spot): they cast nothing, and are no step in depth. Where the paper and the
    stacking order stop short: a disc drawn on a rectangle is a ball in front of a wall or a
    spot painted on it, and nothing drawn tells which (in the corpus, forms wholly inside the
    one under them come at every share of its size, from under 1%, an eye, to over half), so
    the artist says it, shade by shade."""

    depth_gap: float = DEPTH_GAP_SHARE
    pairs: tuple[tuple[str, str, float], ...] = ()
    markings: frozenset[str] = frozenset()

    def gap_share(self, front: str, back: str, steps: int) -> float:
        """The gap between ``front`` and ``back``, ``steps`` apart, as a share of the front's radius."""
        given = [share for f, b, share in self.pairs if (f, b) == (front, back)]
        return given[-1] if given else steps * self.depth_gap

    def marking_in_front(self, markings: Collection[str]) -> tuple[int, str] | None:
        """The first pair whose front is one of ``markings`` (which cast nothing, so a gap in
        front of them means nothing): its place and that name."""
        for i, (front, _, _) in enumerate(self.pairs):
            if front in markings:
                return i, front
        return None

    def unknown_pair(self, names: Collection[str]) -> tuple[int, str] | None:
        """The first pair naming a shade not among ``names``: its place and that name."""
        for i, (front, back, _) in enumerate(self.pairs):
            for name in (front, back):
                if name not in names:
                    return i, name
        return None


def shadow_region(
    silhouette: BaseGeometry,
    height: Heights,
    light: Light,
    gap: float,
    within: tuple[float, float, float, float] | None = None,
) -> BaseGeometry:
    """Where the form over ``silhouette``, raised by ``gap``, shades the plane under it; only
    ``within`` (xmin, ymin, xmax, ymax: a receiver's box), when given.

    A ray from a point of the plane toward the light rises ``1 / run`` a unit of travel. On a
    grid whose rows run along the light's travel ``d`` (``s`` along it), as fine as the
    heights' (at least :data:`REGION_CELLS` along the region), the point at ``s`` is in shadow
    when some point ``v`` of the form upstream, at least the gap's travel ``gap run`` back,
    rises above the ray: ``h(v) >= (s - v) / run - gap``, that is ``max over v <= s - gap run
    of (h(v) + v / run) >= s / run - gap``. The maximum over everything upstream is a running
    maximum along each row (``np.maximum.accumulate``): every height of the form at once, in a
    few grid operations, contoured once.
    """
    if isinstance(light, Sun):  # one direction everywhere: no centroid to ask
        travel, theta = tuple(light.direction.tolist()), light.theta
    else:
        c = silhouette.centroid
        travels, inclination = light.at(np.array([[c.x, c.y]]))
        travel, theta = (float(travels[0][0]), float(travels[0][1])), float(inclination[0])
    if not 0.0 < theta < math.pi / 2:
        return _NOTHING  # a light facing the drawing casts nothing aside; one from behind, nothing forward
    # The set-up in plain floats: numpy's call costs more than the arithmetic on a few numbers.
    length = max(math.hypot(travel[0], travel[1]), 1e-300)
    d = (travel[0] / length, travel[1] / length)
    across = (-d[1], d[0])
    run = math.tan(theta)  # horizontal travel per unit of height: 1 / tan(elevation)
    top = height.top
    reach = (gap + top) * run
    x0, y0, x1, y1 = height.box  # the silhouette's
    box = (
        min(x0, x0 + d[0] * reach),
        min(y0, y0 + d[1] * reach),
        max(x1, x1 + d[0] * reach),
        max(y1, y1 + d[1] * reach),
    )
    if within is not None:
        box = (max(box[0], within[0]), max(box[1], within[1]), min(box[2], within[2]), min(box[3], within[3]))
        if box[0] >= box[2] or box[1] >= box[3]:
            return _NOTHING  # the shadow cannot reach it
    step = max(height.step, max(box[2] - box[0], box[3] - box[1]) / REGION_CELLS)
    corners = ((box[0], box[1]), (box[2], box[1]), (box[0], box[3]), (box[2], box[3]))
    along = [x * d[0] + y * d[1] for x, y in corners]
    side = [x * across[0] + y * across[1] for x, y in corners]
    form_along = min(x * d[0] + y * d[1] for x, y in ((x0, y0), (x1, y0), (x0, y1), (x1, y1)))
    # The rows start upstream of the form, so every point of it that can shade the box is on them.
    start = min(*along, form_along) - 2 * step
    ss = np.arange(start, max(along) + 2 * step, step)
    ws = np.arange(min(side) - 2 * step, max(side) + 2 * step, step)
    rising = np.maximum.accumulate(height.on_lattice(ss, ws, d, across) + ss / run, axis=1)
    # The running maximum a gap's travel back along each row: the same shift on every column,
    # ``back`` columns (whole and a share), linear between the samples; a column with nothing
    # that far upstream is lit. Only the columns over the box are contoured.
    kept = ss[ss >= min(along) - 2 * step]
    first = len(ss) - len(kept)
    back = gap * run / step
    whole, share = math.floor(back), back - math.floor(back)
    reached = max(first, math.ceil(back))  # the first column with a sample ``back`` upstream
    shaded = np.full((len(ws), len(kept)), -top - 1.0)
    if reached < len(ss):
        at = rising[:, reached - whole : len(ss) - whole]  # ``whole`` columns back
        if share:  # and the share of one more, toward the column before
            at = at - share * (at - rising[:, reached - whole - 1 : len(ss) - whole - 1])
        shaded[:, reached - first :] = at - (ss[reached:] / run - gap)
    gx = kept[None, :] * d[0] + ws[:, None] * across[0]
    gy = kept[None, :] * d[1] + ws[:, None] * across[1]
    return positive_region(gx, gy, shaded, np.zeros(gx.shape, dtype=bool))


def _unlit_by_every_key(
    silhouette: BaseGeometry, height: Heights, keys: Sequence[Light], gap: float, back: Area
) -> BaseGeometry:
    """The front form's shadow on ``back`` where no key light reaches: with several key lights
    (a key and a fill) the intersection of the shadow each one casts, as the shades they
    leave are (:func:`svgshade.shading.engine.shade_in_area`)."""
    return overlay.intersection_of(shadow_region(silhouette, height, light, gap, back.box) for light in keys)


@dataclass(frozen=True)
class _Fall:
    """A shadow falling on a receiver, not yet clipped to it: where the ``caster`` (a front
    form's silhouette, or the part of it that casts) shades the plane, outside itself where it
    lies inside the receiver's area (elsewhere the receiver's clip leaves its footprint out,
    :func:`_meets_inside`), and the part of the receiver it falls on (``part``: ``None`` for
    its whole area)."""

    shadow: BaseGeometry
    caster: BaseGeometry
    part: BaseGeometry | None = None


def _fall(
    back: Area, caster: BaseGeometry, height: Heights, keys: Sequence[Light], gap: float, part: BaseGeometry | None
) -> _Fall | None:
    """The shadow ``caster`` (with its ``height``, raised by ``gap``) casts under the key lights
    ``keys`` toward the area ``back`` (or its ``part``), cut off the caster where it lies
    inside that area (:class:`_Fall`); ``None`` when there is none."""
    region = _unlit_by_every_key(caster, height, keys, gap, back)
    if region.is_empty:
        return None
    shadow = overlay.difference(region, caster) if _meets_inside(caster, back) else region
    return None if shadow.is_empty else _Fall(shadow, caster, part)


def _meets_inside(caster: BaseGeometry, back: Area) -> bool:
    """Whether ``caster`` overlaps the inside of ``back``'s area, not only its edge. A form
    drawn over another is cut out of the other's area already (its fill hides what lies
    under it), so its shadow there is clipped away with the area and need not be cut off
    the caster first: a relate on the area, prepared once for all its casters, costs a
    seventh of the difference. A part of a form its own lines close off (or a stratum of
    it) lies inside the area, and is cut."""
    shapely.prepare(back.polygon)
    return bool(shapely.relate_pattern(back.polygon, caster, "T********"))


def _on_receiver(area: Area, falls: Sequence[_Fall]) -> BaseGeometry | None:
    """The shadows ``falls`` on ``area``, clipped to it; ``None`` when they cover less than a
    pixel of it. The falls on the whole area are clipped together: a backdrop under ten discs
    takes their ten shadows in one clip, where one clip a disc cost more than the shadows."""
    whole = [f for f in falls if f.part is None]
    pieces = []
    if whole:
        pieces.append(_clipped(overlay.united([f.shadow for f in whole]), area, [f.caster for f in whole]))
    pieces += [overlay.intersection(_clipped(f.shadow, area, [f.caster]), f.part) for f in falls if f.part is not None]
    cast = overlay.united(pieces)
    return cast if not cast.is_empty and cast.area > area.pixel**2 else None


def _clipped(region: BaseGeometry, area: Area, casters: Sequence[BaseGeometry]) -> BaseGeometry:
    """``region`` where a receiver's shadow may lie: in its area and the details it is shaded
    under, but those that meet a caster (the front forms themselves, their lines included:
    what falls there lies under them). Clipped to the area and to each detail the region
    meets, apart: joining the area with a backdrop's ten discs would cost more than the shadows."""
    details = np.array(area.details, dtype=object)
    if details.size:  # each question asked of them all at once: a backdrop has a detail a disc
        # A detail under a pixel holds no shadow worth a union (one of no area cost a backdrop's
        # ten shadows a third of their clip), as a shadow under a pixel is none (_on_receiver).
        details = details[(shapely.area(details) > area.pixel**2) & shapely.intersects(details, region)]
        on_caster = shapely.intersects(details[:, None], np.array(casters, dtype=object)[None, :])
        details = details[~np.asarray(on_caster, dtype=bool).any(axis=1)]
    pieces = [overlay.intersection(region, area.polygon), *(overlay.intersection(region, d) for d in details)]
    return overlay.united(pieces)


@dataclass(frozen=True)
class _Overlap:
    """How one form lies over another in the painter's order: the part of the front form that
    casts (``caster``: its whole silhouette, or the strata of it drawn after some of the
    back's) and the part of the back form that receives (``receiver``: ``None`` for its
    whole area, or the strata of it drawn before some of the front's)."""

    caster: BaseGeometry
    whole: bool  # the caster is the front form's whole silhouette
    receiver: BaseGeometry | None


def _overlap(front: Area, back: Area) -> _Overlap | None:
    """What of ``front`` is drawn over what of ``back`` (``None``: nothing).

    An area need not lie at one place in the painter's order: one paint can be drawn in shapes
    at several places, as hair is drawn behind the head with a lock of it over the face. Then
    the lock casts on the face and the rest of the hair does not, and the face casts on the
    hair behind it and not on the lock."""
    if not front.strata and not back.strata:  # each at one place: what most pairs are, asked of every pair
        if front.order is None or back.order is None or front.order <= back.order:
            return None
        return _Overlap(front.form.silhouette, True, None)
    fronts, backs = front.places, back.places
    if fronts is None or backs is None:
        return None
    casting = [f for f in fronts if any(f.order > b.order for b in backs)]
    if not casting:
        return None
    receiving = [b for b in backs if any(f.order > b.order for f in casting)]
    whole = len(casting) == len(fronts)
    caster = front.form.silhouette if whole else overlay.union_all([f.region for f in casting])
    receiver = None if len(receiving) == len(backs) else overlay.union_all([b.region for b in receiving])
    return _Overlap(caster, whole, receiver)


def _lying_over(pairs: Sequence[tuple[Area, Area, _Overlap]]) -> list[bool]:
    """For each (front, back, overlap) pair (``overlap``: what of the front is drawn over the
    back), whether it overlaps or touches the back.

    Across the line drawn between them, however thick: within a share of the larger form's
    size, :data:`TOUCH_SHARE` of its radius. The forms' heights give the radius, but they are
    built only when it decides: forms that overlap or touch are within any reach, and forms
    farther apart than a bound of it are within none (a backdrop under discs that lie in it
    never builds its heights for this). All pairs are asked at once, each question an array
    operation over them: a frame of ten forms asks it of a hundred pairs."""
    if not pairs:
        return []
    casters = np.array([overlap.caster for _, _, overlap in pairs], dtype=object)
    receivers = np.array([b.outline if o.receiver is None else o.receiver for _, b, o in pairs], dtype=object)
    found = np.asarray(shapely.dwithin(casters, receivers, 0.0), dtype=bool)
    apart = np.flatnonzero(~found)
    if apart.size:
        fronts = shapely.bounds(np.array([pairs[i][0].form.silhouette for i in apart.tolist()], dtype=object))
        backs = shapely.bounds(np.array([pairs[i][1].form.silhouette for i in apart.tolist()], dtype=object))
        bound = np.maximum(radius_bounds(fronts), radius_bounds(backs))
        near = np.asarray(shapely.dwithin(casters[apart], receivers[apart], TOUCH_SHARE * bound), dtype=bool)
        for i in apart[near].tolist():
            front, back, _ = pairs[i]
            reach = TOUCH_SHARE * max(front.form.heights.radius, back.form.heights.radius)
            found[i] = bool(shapely.dwithin(casters[i], receivers[i], reach))
    return [bool(f) for f in found]


def with_cast_shadows(
    shades: Sequence[Shade], settings: CastSettings, dragged: frozenset[tuple[str, str]] = frozenset()
) -> list[Shade]:
    """``shades`` with the shadows each casts on the shaded forms it lies over merged into
    theirs (see the module docstring). A form lies over the forms it is drawn over and
    touches, and over what those lie over: one depth gap a step, so that a toadstool's cap
    over its collar over its stem shades the stem from twice the gap. ``dragged`` are the
    (casting, receiving) shade names a drag already shadows: the drag's shadow is theirs."""
    by_name = {s.name: s for s in shades}
    found: dict[str, list[_Fall]] = {}
    place = {s.name: i for i, s in enumerate(shades)}
    fronts = [f for f in shades if f.name not in settings.markings]  # a marking casts nothing
    overlaps = {(f.name, b.name): _overlap(f.area, b.area) for f in fronts for b in shades if b is not f}
    steps = _steps_behind(shades, overlaps)
    pairs = sorted(steps.items(), key=lambda pair: (place[pair[0][0]], place[pair[0][1]]))
    for (front_name, back_name), count in pairs:  # in the shades' order, fronts then backs
        if (front_name, back_name) in dragged:
            continue
        front, back = by_name[front_name], by_name[back_name]
        overlap = overlaps[(front_name, back_name)]
        if overlap is None:  # through others, but nothing of it is drawn over this one
            continue
        form = front.area.form
        # A part of a form that casts (a lock of hair over the face, of hair drawn behind the
        # head) casts as a shape of its own drawn there would: its own volume, its own gap.
        height = form.heights if overlap.whole else form.part_heights(overlap.caster)
        gap = settings.gap_share(front_name, back_name, count) * height.radius
        fall = _fall(back.area, overlap.caster, height, (front.light, *front.other_keys), gap, overlap.receiver)
        if fall is not None:
            found.setdefault(back_name, []).append(fall)
    for shade in shades:  # a part of a form its own lines close off casts on the rest of it
        if shade.name in settings.markings:
            continue
        for part in shade.area.front_parts:
            height = shade.area.form.part_heights(part)
            gap = settings.depth_gap * height.radius  # one step in front
            fall = _fall(shade.area, part, height, (shade.light, *shade.other_keys), gap, None)
            if fall is not None:
                found.setdefault(shade.name, []).append(fall)
    casts = {name: _on_receiver(by_name[name].area, falls) for name, falls in found.items()}
    return [_merged(shade, cast) if (cast := casts.get(shade.name)) is not None else shade for shade in shades]


def _steps_behind(
    shades: Sequence[Shade], overlaps: dict[tuple[str, str], _Overlap | None]
) -> dict[tuple[str, str], int]:
    """For each (front, back) pair of shade names where the front form lies over the back
    one, directly or through others, the fewest steps between them; ``overlaps`` says what of
    each front is drawn over each back (:func:`_overlap`), for the fronts that cast. A marking
    is no front of any pair: it lies over nothing, painted on the form under it, so it is no
    step in depth between the forms over it and that form."""
    by_name = {s.name: s for s in shades}
    asked = [(names, overlap) for names, overlap in overlaps.items() if overlap is not None]
    lying = _lying_over([(by_name[f].area, by_name[b].area, overlap) for (f, b), overlap in asked])
    over: dict[str, list[str]] = {shade.name: [] for shade in shades}
    for ((front, back), _), lies in zip(asked, lying, strict=True):
        if lies:
            over[front].append(back)
    found: dict[tuple[str, str], int] = {}
    for start in over:
        reached, frontier, step = {start}, [start], 0
        while frontier:
            step += 1
            frontier = list(dict.fromkeys(b for name in frontier for b in over[name] if b not in reached))
            for name in frontier:
                reached.add(name)
                found[(start, name)] = step
    return found


def _merged(shade: Shade, cast: BaseGeometry) -> Shade:
    """``shade`` with the shadows cast on its area: one region, in its shadow tone."""
    geometry = overlay.joined_polygons(overlay.union(shade.geometry, cast), shade.area.pixel**2, overlaid=True)
    return dataclasses.replace(shade, geometry=geometry)
