"""A surface for every form: the normals of a blob inflated from the form's outline alone.

Where the paper stops short: section 4.2 describes the implicit shape it shades as "a
sinus blob whose height is directly related to the local width of the 2D shape" (after
Johnston's Lumo, 2002), then builds its shade chord by chord. Chords share no surface, so
neighbouring chords of different lengths jump and every island cuts them. Here the blob
is built once per form, as Lumo does it: the normal's in-plane part ``(nx, ny)`` is the
outline's outward unit normal on the silhouette and harmonic inside (Laplace's equation,
solved on a grid over the form), and ``nz = sqrt(1 - nx^2 - ny^2)``.

Why this surface and not another (measured on a disc, a 1.8:1 ellipse and a capsule):

- On a disc the in-plane normal ``p / R`` is linear, hence harmonic: the field is exactly
  the hemisphere's, and the shade is Eq. 1's crescent (``paper-notes.md``: Eq. 1 is the
  sphere's ``n . l < 0`` slice by slice).
- Across a long part (a capsule lit across its length) the harmonic field is linear across
  it: a circular cross-section, so again Eq. 1 on every chord. A Poisson height with a
  square-root profile (Teddy, Monster Mash) gives a disc's hemisphere too, but a tube
  sqrt(2) times too tall, which shades a sixth too much across a limb.
- ``|(nx, ny)| <= 1`` inside, since the squared length of a harmonic vector field is
  subharmonic: ``nz`` is always real.
- Merged parts (a head running into a body) each get their own dome: the silhouette's
  normals turn all the way round each blob.

The surface is a field of normals, not of heights: what a shade needs is ``n . l``, and
a tone is a threshold on it. Only cast shadows need depth, and :func:`heights` gives it,
the same surface on the forms where these normals are a sphere's or a tube's. Nothing but
the form's outline goes in and nothing leaves the engine (the paper's "no 3D model").

The field is solved on a grid of :func:`grid_cells` cells along the form's longer
side. The silhouette condition is met where the outline crosses each grid link (a ghost
value extrapolated linearly through it, after Gibou et al.'s ghost-fluid scheme), not at
the nearest node, so a disc's crescent keeps its area on a coarse grid. The shade region
is the zero set of a smooth quantity (:meth:`Surface.unlit`), contoured with linear
interpolation between nodes, and clipped afterwards to the exact form by the caller.

Units: the form's root user units; grids are ``(rows, columns)`` = ``(y, x)``.
"""

from __future__ import annotations

import itertools
import math
from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property
from typing import cast

import contourpy
import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

from ..light import Light, Sun
from .parts import Parts

#: Grid cells along the longer side of a form's bounds, fewest and most (the shade's
#: resolution before it is clipped to the exact outline)...
GRID_CELLS = (40, 80)
#: ...by this many a unit of the outline's intricacy (see grid_cells).
CELLS_PER_INTRICACY = 11.0
#: Notches in a form's outline narrower than twice this share of the square root of its
#: area do not shape its surface.
NOTCH_FRACTION = 0.03
#: An outline that turns by more than this many degrees at a vertex has a corner there: the
#: normal keeps each side's own up to it (see _Silhouette).
CORNER_TURN = 40.0
#: A form whose area is this share of its convex hull's, or more, is convex: it has no notches.
CONVEX_SHARE = 1.0 - 1e-9
#: Slivers of a form thinner than twice this share of its notches' reach are opened away first...
SLIVER_SHARE = 0.01
#: ...when its outline has one's tip: a turn back of more than this many degrees at a vertex...
SPIKE_TURN = 172.0
#: ...or across an edge shorter than this share of the edges either side of it.
SPIKE_TIP_SHARE = 0.1
#: An outline of more vertices than this is simplified before its notches are closed.
CLOSING_VERTICES = 5000
#: Grid cells the grid reaches past the form on every side.
GRID_MARGIN = 2
#: A link the outline crosses closer than this share of a cell to its inside node takes
#: the silhouette's value at that node (the ghost value's extrapolation blows up there).
NEAREST_CROSSING = 0.05
#: A crossing this share of a link past its far node is taken at that node (a rounding error).
LINK_ROUNDING = 1e-9
#: Halvings of a grid link that place the outline's crossing on it.
CROSSING_HALVINGS = 10
#: The solve starts from the harmonic polynomial of this degree nearest the silhouette's normals.
GUESS_DEGREE = 3
#: The normals' solve stops when its residual is this share of the right-hand side's...
SOLVER_TOLERANCE = 1e-4
#: ...or after this many conjugate-gradient steps.
SOLVER_STEPS = 2000
#: Rings of nodes the field is carried past the silhouette (the contour's reach outside).
CARRY_RINGS = 3
#: Surfaces a :class:`SurfaceMemo` keeps, the most recently used.
MEMO_SURFACES = 64

_LINKS = ((0, 1), (0, -1), (1, 0), (-1, 0))  # (row step, column step) to the 4 neighbours
_LINK_STEPS = np.array(_LINKS)


@dataclass(frozen=True, eq=False)
class Surface:
    """A form's inflated surface, as its normals on a grid.

    ``xs`` (columns,) and ``ys`` (rows,) are the grid nodes' coordinates; ``nx`` and ``ny``
    (rows, columns) the normal's in-plane part at each node. Nodes outside the form hold
    the field carried on past the silhouette (its ghost values, then a few rings more, each
    node the mean of its carried neighbours), so that a contour crossing the outline meets
    it where the silhouette's own normal says.
    """

    xs: np.ndarray
    ys: np.ndarray
    nx: np.ndarray
    ny: np.ndarray

    @cached_property
    def grid(self) -> tuple[np.ndarray, np.ndarray]:
        """The nodes' x and y (rows, columns each), kept: every relight contours over them."""
        gx, gy = np.meshgrid(self.xs, self.ys)
        return gx, gy

    @cached_property
    def every_node(self) -> np.ndarray:
        """A mask (rows, columns) that masks no node, for contourpy, kept."""
        return np.zeros(self.nx.shape, dtype=bool)

    @cached_property
    def nz_squared(self) -> np.ndarray:
        """``nz^2 = 1 - nx^2 - ny^2`` at each node, 0 outside the silhouette (rows, columns),
        kept: every relight reads it."""
        return np.clip(1.0 - self.nx * self.nx - self.ny * self.ny, 0.0, 1.0)

    @cached_property
    def nz_squared_running(self) -> np.ndarray:
        """``1 - nx^2 - ny^2`` at each node, as it runs on past the silhouette (below 0 there;
        rows, columns), kept: every tone off zero reads it (:meth:`below`)."""
        return 1.0 - self.nx * self.nx - self.ny * self.ny

    def unlit(self, light: Light, concave: bool = False) -> np.ndarray:
        """A smooth quantity with the sign of ``-n . l`` at each node (rows, columns).

        With ``a = -(nx, ny) . l_xy`` and ``b = l_z``: ``n . l < 0`` exactly where
        ``a |a| > nz^2 b |b|``, which needs no square root of ``nz^2`` and so has no kink on
        the silhouette: its zero set contours cleanly with linear interpolation. A sun has
        one ``l``; a point light's is taken from each canvas point, as the paper's
        inclination is (``paper-notes.md``). ``concave`` inverts the surface (a dent,
        section 4.3), shading the side nearer the light.
        """
        return self.below(light, 0.0, concave)

    def below(self, light: Light, threshold: float, concave: bool = False) -> np.ndarray:
        """A smooth quantity positive exactly where ``n . l < threshold`` (rows, columns): as
        :meth:`unlit`, with ``a + threshold`` for ``a`` (``n . l = nz b - a``, and ``x |x|``
        keeps the order of what it squares). A tone is a threshold on it; its negation is
        positive where ``n . l > threshold`` (:mod:`svgshade.shading.tones`)."""
        a, b = self.light_terms(light, concave)
        if not threshold:
            return a * np.abs(a) - self.nz_squared * (b * np.abs(b))
        # Off zero a tone hugs the silhouette in a band thinner than a cell: nz^2 is taken
        # as it runs on past the silhouette (below 0), not clipped there, so that the contour
        # between the last node inside and the first outside follows it without a kink.
        shifted = a + threshold
        shifted *= np.abs(shifted)
        shifted -= self.nz_squared_running * (b * np.abs(b))
        return shifted

    def light_terms(self, light: Light, concave: bool) -> tuple[np.ndarray, np.ndarray | float]:
        """``a = -(nx, ny) . l_xy`` and ``b = l_z`` at each node (see :meth:`unlit`), for the
        last light asked kept (:attr:`_last_light`): a toned relight reads them for the shade
        and again for each tone. Read only: they are shared."""
        key = (light, concave)
        kept = self._last_light.get(key)
        if kept is None:
            gx, gy = self.grid
            kept = _light_terms(self.nx, self.ny, gx, gy, light, concave)
            for terms in kept:
                if isinstance(terms, np.ndarray):
                    terms.setflags(write=False)  # shared by every reader of this light
            self._last_light.clear()
            self._last_light[key] = kept
        return kept

    @cached_property
    def _last_light(self) -> dict[tuple[Light, bool], tuple[np.ndarray, np.ndarray | float]]:
        """The light terms of the last (light, concave) asked, one entry (:meth:`light_terms`)."""
        return {}

    def region(self, light: Light, concave: bool = False) -> BaseGeometry:
        """Where the surface faces away from ``light`` (``n . l < 0``), as polygons over the
        grid's extent, not yet clipped to the form."""
        return self.where_positive(self.unlit(light, concave))

    def where_positive(self, values: np.ndarray) -> BaseGeometry:
        """Where ``values`` (rows, columns, finite) are above 0, contoured with linear
        interpolation between nodes, as polygons over the grid's extent."""
        gx, gy = self.grid
        return positive_region(gx, gy, values, self.every_node)


def positive_region(
    gx: np.ndarray,
    gy: np.ndarray,
    values: np.ndarray,
    every_node: np.ndarray,
) -> BaseGeometry:
    """Where ``values`` (rows, columns, finite) on the nodes ``gx``, ``gy`` are above 0, as
    :meth:`Surface.where_positive` says; ``every_node`` is a mask of no node."""
    if not (values > 0).any():
        return Polygon()
    # The generator's class itself: contourpy.contour_generator() first checks the values
    # for NaNs through a masked array, which cost more than the contouring here (these
    # values are finite by construction).
    generator = contourpy.SerialContourGenerator(
        gx, gy, values, every_node, corner_mask=False, line_type=contourpy.LineType.Separate,
        fill_type=contourpy.FillType.ChunkCombinedOffsetOffset, quad_as_tri=False,
        z_interp=contourpy.ZInterp.Linear,
    )  # fmt: skip
    # One chunk: every point, where each ring starts, and where each polygon's rings start.
    filled = generator.filled(0.0, np.inf)
    points, ring_starts, polygon_starts = (cast(list[np.ndarray], part)[0] for part in filled)
    if points is None or len(polygon_starts) < 2:
        return Polygon()
    if (ring_starts[1:] - ring_starts[:-1]).min() >= 4:  # np.diff's wrapper costs more
        polygons = list(shapely.from_ragged_array(shapely.GeometryType.POLYGON, points, (ring_starts, polygon_starts)))
    else:  # a degenerate ring (none seen): dropped ring by ring, as GEOS refuses it
        polygons = _polygons_one_by_one(points, ring_starts, polygon_starts)
    if not polygons:
        return Polygon()
    if len(polygons) == 1:
        return cast(Polygon, polygons[0])
    # The filled contour's polygons are disjoint by construction: no union to compute.
    joined = shapely.multipolygons(polygons)
    return joined if joined.is_valid else shapely.union_all([shapely.make_valid(p) for p in polygons])


#: Grid cells along a form's longer side, for its heights (:func:`heights`; why: :func:`height_steps`)...
HEIGHT_CELLS = 24
#: ...and fewest across its shorter one: a thin form (a lock of hair, a strap) keeps a few
#: nodes across it, whose heights are all it casts from...
HEIGHT_CELLS_ACROSS = 8
#: ...but never more than this along the longer side: a form thinner than 1:12 (a strand, a
#: stroke drawn as a fill) is given fewer across rather than a grid of tens of thousands of nodes.
HEIGHT_CELLS_MOST = 96
#: The heights measure from the outline simplified within this share of a cell: distances to a
#: curve flattened for drawing cost more than the rest of the heights together.
HEIGHT_EDGE_SHARE = 0.1
#: A node's 8 neighbours, and itself first, as (row step, column step).
_SELF_AND_NEIGHBOURS = ((0, 0), *((dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx))


@dataclass(frozen=True)
class Heights:
    """A form's heights on a grid, for what needs depth and not only normals (cast shadows,
    :mod:`svgshade.shading.cast`): ``xs`` (columns,), ``ys`` (rows,), ``h`` (rows, columns),
    negative outside the form; ``radius`` is its largest inscribed radius; ``box`` the form's
    bounds (xmin, ymin, xmax, ymax), kept: every shadow it casts starts from them. Root user units."""

    xs: np.ndarray
    ys: np.ndarray
    h: np.ndarray
    radius: float
    box: tuple[float, float, float, float]

    def on_lattice(
        self, ss: np.ndarray, ws: np.ndarray, along: tuple[float, float], across: tuple[float, float]
    ) -> np.ndarray:
        """The heights (rows, columns: ``len(ws)``, ``len(ss)``) at the points ``s along + w
        across`` of a lattice (``along`` and ``across`` unit vectors, ``ss`` and ``ws`` their
        steps), bilinear between nodes; off the grid, as outside the form (negative).

        Off the grid a point is held at its edge, whose two outer rings of nodes lie outside
        the form (the grid runs a cell and more past the form's bounds), so it reads their
        height with no mask to build. The lattice's grid coordinates are sums of a row's term
        and a column's: a shadow's grid is a few thousand nodes, asked of once a pair of forms
        and a light, so its arithmetic is what few numpy calls it can be."""
        step, columns, rows = self.step, len(self.xs), len(self.ys)
        x0, y0 = float(self.xs[0]) / step, float(self.ys[0]) / step
        u = (ss * (along[0] / step) - x0)[None, :] + (ws * (across[0] / step))[:, None]
        v = (ss * (along[1] / step) - y0)[None, :] + (ws * (across[1] / step))[:, None]
        np.minimum(np.maximum(u, 0.0, out=u), columns - 1.000001, out=u)
        np.minimum(np.maximum(v, 0.0, out=v), rows - 1.000001, out=v)
        c, r = u.astype(np.intp), v.astype(np.intp)
        u -= c
        v -= r
        cell = r * columns + c
        base, along_x, along_y, twist = self._cells
        found = base[cell]
        found += u * along_x[cell]
        found += v * along_y[cell]
        u *= v
        found += u * twist[cell]
        return found

    @cached_property
    def step(self) -> float:
        """The grid's step (root user units), kept: every shadow it casts is read on a lattice of it."""
        return float(self.xs[1] - self.xs[0])

    @cached_property
    def top(self) -> float:
        """The form's greatest height (root user units), kept: every shadow it casts reaches from it."""
        return float(self.h.max(initial=0.0))

    @cached_property
    def _cells(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Each cell's bilinear terms by its first node's flat index (rows * columns each, the
        last row and column unused), kept: ``h`` at the node, its rise to the next column and to
        the next row, and their twist, so that a point is four reads and four products."""
        h = self.h
        rise_x, rise_y, twist = (np.zeros(h.shape) for _ in range(3))
        rise_x[:, :-1] = h[:, 1:] - h[:, :-1]
        rise_y[:-1, :] = h[1:, :] - h[:-1, :]
        twist[:-1, :-1] = h[1:, 1:] - h[1:, :-1] - h[:-1, 1:] + h[:-1, :-1]
        return h.ravel(), rise_x.ravel(), rise_y.ravel(), twist.ravel()


def height_steps(boxes: np.ndarray) -> np.ndarray:
    """The heights' grid step for forms of bounds ``boxes`` ((n, 4): xmin, ymin, xmax, ymax, as
    ``shapely.bounds`` gives them; (n,), root user units): :data:`HEIGHT_CELLS` along the longer
    side, finer where that leaves fewer than :data:`HEIGHT_CELLS_ACROSS` across the shorter, up
    to :data:`HEIGHT_CELLS_MOST` along the longer.

    Why these counts: on the disc of ``tests/test_cast.py`` the shadow of 24 cells matches a
    raised hemisphere's as well as 32 did (IoU 0.98), and the heights cost half (the distances
    from the outline, node by node, are most of them: a frame of ten forms builds ten). 16
    cells would cost half again and still match the disc within IoU 0.96-0.99, but the stroked
    disc's inscribed radius (which sets the gap) comes out 39.16 for 39.5, and the Streamline
    monkey's arm casts a tenth less on its body, under the share its test asks."""
    return _height_step(boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1])


def _height_step(width: np.ndarray | float, height: np.ndarray | float) -> np.ndarray:
    """:func:`height_steps` for boxes of ``width`` and ``height`` (arrays of one shape, or numbers)."""
    longer, shorter = np.maximum(width, height), np.minimum(width, height)
    step = np.maximum(np.minimum(longer / HEIGHT_CELLS, shorter / HEIGHT_CELLS_ACROSS), longer / HEIGHT_CELLS_MOST)
    return np.where(step > 0, step, 1.0)  # a point: any step


def heights(silhouette: BaseGeometry) -> Heights:
    """The heights of a surface of circular cross-sections over ``silhouette``:
    ``h = sqrt(d (2 w - d))`` at a point ``d`` from the outline whose ridge (where steepest
    ascent of ``d`` ends) is ``w`` from it. On a disc it is the hemisphere, across a tube a
    half cylinder: the surfaces whose normals :func:`inflate` finds on those forms."""
    x0, y0, x1, y1 = silhouette.bounds
    step = float(_height_step(x1 - x0, y1 - y0))
    xs = np.arange(x0 - step, x1 + 2 * step, step)
    ys = np.arange(y0 - step, y1 + 2 * step, step)
    gx, gy = np.broadcast_to(xs, (len(ys), len(xs))), np.broadcast_to(ys[:, None], (len(ys), len(xs)))  # views
    inside = shapely.contains_xy(silhouette, gx, gy)
    d = np.full(gx.shape, -1.0)
    # Douglas-Peucker without keeping topology: only distances are asked of it.
    edge = silhouette.boundary.simplify(HEIGHT_EDGE_SHARE * step, preserve_topology=False)
    d[inside] = distances_to(gx[inside], gy[inside], edge)
    w = _ridge(d)
    h = np.where(inside, np.sqrt(np.maximum(d * (2.0 * w - d), 0.0)), -step)  # np.clip's wrapper costs more
    return Heights(xs, ys, h, float(d.max(initial=0.0)), (x0, y0, x1, y1))


#: Point-segment pairs :func:`distances_to` takes at once (its arrays' size, kept to a few MB).
DISTANCE_PAIRS = 250_000


def distances_to(x: np.ndarray, y: np.ndarray, lines: BaseGeometry) -> np.ndarray:
    """The distance from each point ``x``, ``y`` ((n,) each) to the nearest segment of
    ``lines`` (a line or lines; (n,)), in the points' units.

    Every point against every segment, in chunks of :data:`DISTANCE_PAIRS`: on a form's
    heights (a few hundred nodes, a few dozen segments once simplified) five times faster than
    GEOS's distance point by point, which pays for a point geometry and a call each."""
    if lines.geom_type in ("LineString", "LinearRing"):  # one line, the outline of a form without holes
        coords = shapely.get_coordinates(lines)
        a, b = coords[:-1], coords[1:]
    else:
        coords, part = shapely.get_coordinates(shapely.get_parts(lines), return_index=True)
        same = part[1:] == part[:-1]  # a segment joins two points of one line
        a, b = coords[:-1][same], coords[1:][same]
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    length2[length2 == 0] = 1.0  # a point as a segment: its first end is its nearest point
    ux, uy = ab[:, 0] / length2, ab[:, 1] / length2
    found = np.empty(len(x))
    chunk = max(1, DISTANCE_PAIRS // max(len(a), 1))
    for i in range(0, len(x), chunk):
        dx = x[i : i + chunk, None] - a[:, 0]
        dy = y[i : i + chunk, None] - a[:, 1]
        t = dx * ux
        t += dy * uy
        np.minimum(np.maximum(t, 0.0, out=t), 1.0, out=t)  # the nearest point's share along each segment
        dx -= t * ab[:, 0]
        dy -= t * ab[:, 1]
        dx *= dx
        dy *= dy
        dx += dy
        found[i : i + chunk] = np.sqrt(dx.min(axis=1))
    return found


def radius_bounds(boxes: np.ndarray) -> np.ndarray:
    """At least the ``radius`` :func:`heights` gives each silhouette, found from its box alone
    (``boxes`` (n, 4): xmin, ymin, xmax, ymax, as ``shapely.bounds`` gives them; (n,)): half the
    box's smaller side (no inscribed circle is wider), and a cell of the heights' grid more for
    the outline they measure from, simplified within :data:`HEIGHT_EDGE_SHARE` of one."""
    width, height = boxes[:, 2] - boxes[:, 0], boxes[:, 3] - boxes[:, 1]
    return np.minimum(width, height) / 2 + height_steps(boxes)


def _ridge(d: np.ndarray) -> np.ndarray:
    """For each node, ``d`` at the ridge its steepest ascent ends on (rows, columns): each node
    steps to its highest neighbour above it (the first of equals, itself when none is), and
    pointer doubling follows every path to its end at once.

    The grid's outer ring of nodes lies outside the form (:func:`heights` runs it a cell past
    the form's bounds, below every node inside it): those nodes stay where they are, and no
    node inside ever steps onto them, so the inner nodes' neighbours are read without padding."""
    rows, cols = d.shape
    around = np.stack([d[1 + dy : rows - 1 + dy, 1 + dx : cols - 1 + dx] for dy, dx in _SELF_AND_NEIGHBOURS])
    offsets = np.array([dy * cols + dx for dy, dx in _SELF_AND_NEIGHBOURS])
    steps = np.arange(rows * cols).reshape(rows, cols)
    steps[1:-1, 1:-1] += offsets[around.argmax(axis=0)]
    flat = steps.ravel()
    for _ in range(int(math.log2(rows * cols)) + 2):  # pointer doubling: every path ends on its ridge
        flat = flat[flat]
    return d.ravel()[flat].reshape(rows, cols)


def exact_key(geometry: BaseGeometry | None) -> bytes:
    """A key for what is built from ``geometry``: its coordinates to the last bit (its 2D WKB;
    empty for none), so that what is found under it is what the geometry would build."""
    return b"" if geometry is None else shapely.to_wkb(geometry, hex=False, output_dimension=2, include_srid=False)


class SurfaceMemo:
    """The surfaces one run has inflated, by their form's exact outline: a pose an animation
    holds, or draws again (a bounce's way down and up, a cycle's frames), is inflated once.

    Owned by whatever shades many frames (a job's carry); :meth:`Form.surface_from
    <svgshade.geometry.areas.Form.surface_from>` asks it. The key is the form's coordinates to the
    last bit, so a surface taken from the memo is the one :func:`inflate` would build: the
    result never depends on which frames came first. It keeps :data:`MEMO_SURFACES`.
    """

    def __init__(self, size: int = MEMO_SURFACES) -> None:
        self.size = size
        self._kept: OrderedDict[bytes, Surface] = OrderedDict()
        self.inflations = 0  # surfaces built, not found (for tests and benchmarks)

    def inflated(self, form: BaseGeometry, creases: BaseGeometry | None = None, parts: Parts | None = None) -> Surface:
        """``inflate(form, creases=creases, parts=parts)``, built only if this memo has not built
        it already."""
        key = b"|".join(exact_key(g) for g in (form, creases, None if parts is None else parts.cuts))
        found = self._kept.get(key)
        if found is not None:
            self._kept.move_to_end(key)
            return found
        built = self._kept[key] = inflate(form, creases=creases, parts=parts)
        self.inflations += 1
        if len(self._kept) > self.size:
            self._kept.popitem(last=False)
        return built


def _light_terms(
    nx: np.ndarray, ny: np.ndarray, x: np.ndarray, y: np.ndarray, light: Light, concave: bool
) -> tuple[np.ndarray, np.ndarray | float]:
    """``a = -(nx, ny) . l_xy`` and ``b = l_z`` for normals ``nx``, ``ny`` at points ``x``,
    ``y`` (arrays of one shape): a sun has one ``l``, so its ``b`` is one number; a point
    light's is taken from each point, as the paper's inclination is. ``concave`` inverts
    the surface."""
    sign = -1.0 if concave else 1.0
    if isinstance(light, Sun):
        cx, cy, b = _sun_terms(light, concave)
        a = nx * cx
        a += ny * cy
        return a, b
    tx, ty, tz = light.x - x, light.y - y, np.full(x.shape, light.z)
    length = np.sqrt(tx * tx + ty * ty + tz * tz)
    length[length == 0] = 1.0
    return -sign * (nx * tx + ny * ty) / length, tz / length


def _sun_terms(sun: Sun, concave: bool) -> tuple[float, float, float]:
    """A sun's ``a = cx nx + cy ny`` coefficients and its ``b = l_z`` (see :func:`_light_terms`):
    the light travels along d with inclination theta, l = (-d sin theta, cos theta)."""
    along = (-1.0 if concave else 1.0) * math.sin(sun.theta)
    return sun.direction[0] * along, sun.direction[1] * along, math.cos(sun.theta)


def _polygons_one_by_one(points: np.ndarray, ring_starts: np.ndarray, polygon_starts: np.ndarray) -> list[Polygon]:
    """The polygons of a filled contour (``points`` (n, 2); each ring's first point's index;
    each polygon's first ring's index), leaving out rings of fewer than 4 points."""
    rings = [points[ring_starts[i] : ring_starts[i + 1]] for i in range(len(ring_starts) - 1)]
    found = []
    for first, last in itertools.pairwise(polygon_starts):
        if len(rings[first]) >= 4:
            found.append(Polygon(rings[first], [r for r in rings[first + 1 : last] if len(r) >= 4]))
    return found


def inflate(
    form: BaseGeometry, cells: int | None = None, creases: BaseGeometry | None = None, parts: Parts | None = None
) -> Surface:
    """The surface inflated from ``form`` (a Polygon or MultiPolygon in user units), its
    silhouette the form's boundary: outline and holes alike; on a grid of ``cells`` along
    its longer side (by default, :func:`grid_cells` of it).

    ``creases`` (polygons inside the form: the ink of a nose line, a fold, a seam) are cut out
    of it after its notches are closed, so that the surface folds along each as along a
    silhouette of either side, as Johnston's Lumo reads interior lines (past the paper). A
    crease thinner than a cell leaves the nodes either side of it inside: the links between
    them that cross it are found too (:func:`_crease_links`), and each side meets it.

    ``parts`` (:mod:`svgshade.geometry.parts`) cut the form at its necks too: the surface is
    the cut one over the parts that are the wider side of their cuts, and the uncut one over
    the parts blended into a wider neighbour (each node takes the nearer part's)."""
    shape = _oriented(_without_notches(form))
    if shape.is_empty:
        raise ValueError("a surface needs a form with area")
    cells = cells or grid_cells(shape)
    if parts is None:
        return _inflated(shape, cells, creases)
    necks = parts.cuts if creases is None else shapely.union_all([creases, parts.cuts])
    parted, whole = _inflated(shape, cells, necks), _inflated(shape, cells, creases)
    if parts.blended.is_empty or parted.nx.shape != whole.nx.shape:
        return parted
    gx, gy = whole.grid
    nodes = shapely.points(gx, gy)
    wider = shapely.difference(shape, parts.blended)
    near = shapely.distance(nodes, parts.blended) < shapely.distance(nodes, wider)
    return Surface(whole.xs, whole.ys, np.where(near, whole.nx, parted.nx), np.where(near, whole.ny, parted.ny))


def _inflated(shape: BaseGeometry, cells: int, creases: BaseGeometry | None) -> Surface:
    """:func:`inflate` of ``shape`` (its notches closed and oriented) with ``creases``, on a
    grid of ``cells``."""
    folds = None
    if creases is not None and not creases.is_empty:
        cut = _oriented(shape.difference(creases))
        if not cut.is_empty:
            shape, folds = cut, creases
    x0, y0, x1, y1 = shape.bounds
    h = max(x1 - x0, y1 - y0) / cells
    # Cells a side, rounded so that the same form at another scale gets the same grid (the
    # longer side is exactly ``cells`` but for the last bit).
    xs = x0 + h * np.arange(-GRID_MARGIN, math.ceil((x1 - x0) / h - 1e-9) + GRID_MARGIN + 1)
    ys = y0 + h * np.arange(-GRID_MARGIN, math.ceil((y1 - y0) / h - 1e-9) + GRID_MARGIN + 1)
    gx, gy = np.meshgrid(xs, ys)
    shapely.prepare(shape)
    inside = np.asarray(shapely.contains_xy(shape, gx, gy), dtype=bool)
    inside[[0, -1], :] = False  # the margin keeps every neighbour of an inside node on the grid
    inside[:, [0, -1]] = False
    nx, ny = _harmonic_normals(shape, gx, gy, inside, folds)
    return Surface(xs=xs, ys=ys, nx=nx, ny=ny)


def grid_cells(shape: BaseGeometry) -> int:
    """Cells along a form's longer side, as many as its outline's intricacy needs: its
    perimeter over the square root of its area (3.5 for a disc, more for lobes, ears and
    limbs) times :data:`CELLS_PER_INTRICACY`, within :data:`GRID_CELLS`. A round blob needs
    few cells; a character's outline gets cells enough for its ears and fingers."""
    lo, hi = GRID_CELLS
    intricacy = shape.length / math.sqrt(shape.area)
    return int(min(max(round(CELLS_PER_INTRICACY * intricacy), lo), hi))


def _without_notches(form: BaseGeometry) -> BaseGeometry:
    """``form`` closed (grown, then shrunk) by :data:`NOTCH_FRACTION` of its size: a notch
    where a stroke crosses the outline (an arm's line entering a snowman's body) would turn
    the silhouette's normals and leave a lit nick in the shade. Only gaps narrower than
    twice that are bridged; the shade is clipped to the exact area afterwards."""
    reach = NOTCH_FRACTION * math.sqrt(form.area)
    if reach <= 0 or form.area >= form.convex_hull.area * CONVEX_SHARE:
        return form  # a convex form (a ball, an egg) has no notch: its closing is itself
    # GEOS's buffer of an outline of many thousand fine teeth runs out of memory: such an
    # outline is simplified to half the reach first (its rims then move by up to that much).
    if shapely.get_num_coordinates(form) > CLOSING_VERTICES:
        form = form.simplify(reach / 2.0, preserve_topology=True)
    # An overlay's sliver (a spike a thousandth of a unit wide, where pieces of a part were
    # joined) has no area but grows by the whole reach, and the closing keeps a bump of it:
    # the same form read at another scale, its slivers elsewhere, took a shade 1.5% apart
    # (Streamline's snail). Opened away first, by a share of the reach too small to move an edge,
    # with mitred joins, which keep the outline's own vertices (round ones add an arc at each).
    if _has_spikes(form):  # most forms have none, and the opening costs as much as the closing
        sliver = SLIVER_SHARE * reach
        with np.errstate(divide="ignore", invalid="ignore"):  # GEOS's float flags at a spike's tip
            opened = form.buffer(-sliver, join_style="mitre").buffer(sliver, join_style="mitre")
        if not opened.is_empty and opened.is_valid and np.isfinite(shapely.get_coordinates(opened)).all():
            form = opened
    closed = form.buffer(reach, quad_segs=8).buffer(-reach, quad_segs=8)
    return closed if not closed.is_empty else form


def _has_spikes(form: BaseGeometry) -> bool:
    """Whether an outline of ``form`` turns back on itself (by more than :data:`SPIKE_TURN`
    degrees) at a vertex, or across an edge far shorter than the two beside it: the tip of
    a sliver (a spike), which a closing would grow into a bump."""
    rings = shapely.get_rings(np.asarray(shapely.get_parts(form)))
    coords, ring = shapely.get_coordinates(rings, return_index=True)
    edges = coords[1:] - coords[:-1]
    length = np.hypot(edges[:, 0], edges[:, 1])
    keep = (ring[1:] == ring[:-1]) & (length > 0)  # a ring's own edges, none of no length
    edges, length, ring = edges[keep], length[keep], ring[1:][keep]
    # Each edge with the next one of its ring, the last with the first (a ring is closed).
    after = np.arange(1, len(edges) + 1)
    last = np.flatnonzero(np.r_[ring[1:] != ring[:-1], True])
    first = np.r_[0, last[:-1] + 1]
    after[last] = first
    unit = edges / length[:, None]
    back = math.cos(math.radians(SPIKE_TURN))  # the cosine of a turn back: near -1
    turned = np.einsum("ij,ij->i", unit, unit[after]) < back
    two = after[after]  # across the next edge: a tip of two vertices
    short = length[after] < SPIKE_TIP_SHARE * np.minimum(length, length[two])
    return bool(turned.any() or (short & (np.einsum("ij,ij->i", unit, unit[two]) < back)).any())


def _oriented(geometry: BaseGeometry) -> BaseGeometry:
    """``geometry``'s polygons with every outline counter-clockwise and every hole clockwise
    (the form left of every ring), as one Polygon or MultiPolygon; empty if it has none."""
    parts = [orient(p, 1.0) for p in shapely.get_parts(geometry) if isinstance(p, Polygon)]
    parts = [p for p in parts if not p.is_empty]
    if not parts:
        return Polygon()
    return MultiPolygon(parts) if len(parts) > 1 else parts[0]


@dataclass(frozen=True, eq=False)
class _Silhouette:
    """The form's boundary as segments, for the outward normal at any point near it:
    ``start`` and ``end`` (m, 2) of each segment, and the outward unit normal it has at
    each end, ``normal_in`` and ``normal_out`` (m, 2): the normal turns linearly between them.

    Where the outline bends gently (a curve flattened into segments), both segments meeting
    at a vertex take the vertex's normal there (theirs weighted by length), so the normal
    turns smoothly along the curve. Where it turns by more than :data:`CORNER_TURN` (a
    wedge's tip, a box's corner), each keeps its own normal up to the corner: averaged, the
    corner's normal would be smeared along the whole of both edges, bending a straight
    side's shade.
    """

    start: np.ndarray
    end: np.ndarray
    normal_in: np.ndarray
    normal_out: np.ndarray

    @cached_property
    def tree(self) -> shapely.STRtree:
        """The segments' index, kept: built only if a link's crossing is not found exactly."""
        return shapely.STRtree(np.asarray(shapely.linestrings(np.stack([self.start, self.end], axis=1))))

    @classmethod
    def of(cls, shape: BaseGeometry) -> _Silhouette:
        starts, ends, ins, outs = [], [], [], []
        corner = math.cos(math.radians(CORNER_TURN))
        for part in shapely.get_parts(shape):
            for ring in (part.exterior, *part.interiors):
                xy = np.asarray(ring.coords)[:-1]  # oriented: the form lies left of every ring
                if len(xy) < 3:
                    continue
                following = np.concatenate([xy[1:], xy[:1]])
                edge = following - xy
                length = np.hypot(*edge.T)
                keep = length > 0
                xy, following, edge, length = xy[keep], following[keep], edge[keep], length[keep]
                outward = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / length[:, None]
                before = np.concatenate([outward[-1:], outward[:-1]])  # the segment ending at each start
                # Weighted by length: a notch far shorter than its neighbours barely turns them.
                weighted = outward * length[:, None]
                at_vertex = weighted + np.concatenate([weighted[-1:], weighted[:-1]])
                at_vertex /= np.maximum(np.hypot(*at_vertex.T), 1e-300)[:, None]
                sharp = (outward * before).sum(axis=1) < corner  # a corner at each segment's start
                normal_in = np.where(sharp[:, None], outward, at_vertex)
                sharp_out = np.concatenate([sharp[1:], sharp[:1]])  # a corner at each segment's end
                normal_out = np.where(sharp_out[:, None], outward, np.concatenate([at_vertex[1:], at_vertex[:1]]))
                starts.append(xy)
                ends.append(following)
                ins.append(normal_in)
                outs.append(normal_out)
        return cls(np.concatenate(starts), np.concatenate(ends), np.concatenate(ins), np.concatenate(outs))

    def normal_at(self, index: np.ndarray, share: np.ndarray) -> np.ndarray:
        """The outward unit normal (k, 2) at ``share`` (k,) of the way along each segment
        ``index`` (k,), turning linearly between its ends' normals."""
        mixed = (1 - share)[:, None] * self.normal_in[index] + share[:, None] * self.normal_out[index]
        return mixed / np.maximum(np.hypot(*mixed.T), 1e-300)[:, None]

    def link_crossings(
        self, xs: np.ndarray, ys: np.ndarray, rows: np.ndarray, cols: np.ndarray, dr: np.ndarray, dc: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Where each grid link from node (``rows``, ``cols``) one step (``dr``, ``dc``) along
        a grid line first meets the boundary, from the node, as a share of the link (k,) in
        (0, 1], NaN where it meets none (the links and the grid: see :func:`inflate`); and
        the boundary's outward normal there (k, 2), NaN with it.

        Exact, as a scanline finds it: each segment's crossings with the grid's rows (and
        columns), half-open so a vertex on a grid line is met once, sorted along each line;
        a link takes the first crossing past its node.
        """
        theta = np.full(len(rows), np.nan)
        normal = np.full((len(rows), 2), np.nan)
        met_links, met_segments, met_shares = [], [], []  # both axes' crossings, their normals taken at once
        for axis, lines, along_lines, link_line, link_from, step in (
            (1, ys, xs, rows, cols, dc),  # links along rows: crossings of the row lines, x along them
            (0, xs, ys, cols, rows, dr),
        ):
            here = np.flatnonzero(step)
            if len(here) == 0:
                continue
            line, segment, share = _scanline_hits(self.start[:, axis], self.end[:, axis], lines)
            if len(line) == 0:
                continue
            across = 1 - axis
            along = self.start[segment, across] + share * (self.end[segment, across] - self.start[segment, across])
            # One sorted key for (line, position along it): lines are a whole span apart.
            span = float(along_lines[-1] - along_lines[0]) * 2.0 + 1.0
            keys = line * span + (along - along_lines[0])
            order = np.argsort(keys, kind="stable")
            keys, along, segment, share, line = keys[order], along[order], segment[order], share[order], line[order]
            origin = along_lines[link_from[here]]
            forward = step[here] > 0
            key = link_line[here] * span + (origin - along_lines[0])
            found = np.where(
                forward, np.searchsorted(keys, key, side="right"), np.searchsorted(keys, key, side="left") - 1
            )
            valid = (found >= 0) & (found < len(keys))
            found = np.minimum(np.maximum(found, 0), len(keys) - 1)  # np.clip's wrapper costs more
            h = float(along_lines[1] - along_lines[0])
            reach = (along[found] - origin) * np.where(forward, 1.0, -1.0) / h
            # A crossing a rounding error past the link's far node is that node (the outline's
            # extreme vertex on a grid line): kept, not left to halving.
            valid &= (line[found] == link_line[here]) & (reach > 0) & (reach <= 1.0 + LINK_ROUNDING)
            chosen = here[valid]
            theta[chosen] = np.minimum(reach[valid], 1.0)
            met_links.append(chosen)
            met_segments.append(segment[found[valid]])
            met_shares.append(share[found[valid]])
        if met_links:
            chosen = np.concatenate(met_links)
            normal[chosen] = self.normal_at(np.concatenate(met_segments), np.concatenate(met_shares))
        return theta, normal

    def normal_near(self, points: np.ndarray) -> np.ndarray:
        """The outward unit normal (k, 2) of the boundary at its nearest point to each of
        ``points`` (k, 2), interpolated between the vertex normals so it turns smoothly."""
        _, index = self.tree.query_nearest(shapely.points(points), all_matches=False)
        a, b = self.start[index], self.end[index]
        edge = b - a
        t = np.clip(((points - a) * edge).sum(axis=1) / np.maximum((edge * edge).sum(axis=1), 1e-300), 0.0, 1.0)
        return self.normal_at(index, t)


def _scanline_hits(a: np.ndarray, b: np.ndarray, lines: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every segment's crossings with the grid ``lines`` (sorted coordinates): the segments'
    ends' coordinates across the lines are ``a`` and ``b`` (m,). A segment meets the lines
    at ``min <= line < max`` (half-open). Returns each crossing's line index, segment index
    and share along the segment from ``a``."""
    first = np.searchsorted(lines, np.minimum(a, b), side="left")
    span = np.searchsorted(lines, np.maximum(a, b), side="left") - first
    segment = np.repeat(np.arange(len(a)), span)
    # The k-th crossing of a segment meets line first + k: k counts on from the segment's own first crossing.
    line = np.arange(len(segment)) + np.repeat(first - (np.cumsum(span) - span), span)
    share = (lines[line] - a[segment]) / (b[segment] - a[segment])
    return line, segment, share


def _outward_links(inside: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every link from an ``inside`` node (rows, columns) to an outside neighbour, in the
    four directions at once (one batch of crossings, not four): each link's node's row and
    column, and its step's rows and columns (k,) each."""
    return _links(inside, ~inside)


def _links(start: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Every link from a ``start`` node to a neighbour that is an ``end`` node (both masks,
    rows by columns), in the four directions at once: each link's node's row and column, and
    its step's rows and columns (k,) each, by step, then row, then column."""
    links = np.zeros((len(_LINKS), *start.shape), dtype=bool)  # by step, a start node whose neighbour ends it
    for which, (row_step, column_step) in enumerate(_LINKS):
        rows = slice(max(-row_step, 0), start.shape[0] - max(row_step, 0))
        cols = slice(max(-column_step, 0), start.shape[1] - max(column_step, 0))
        rows_there = slice(max(row_step, 0), start.shape[0] + min(row_step, 0))
        cols_there = slice(max(column_step, 0), start.shape[1] + min(column_step, 0))
        np.logical_and(start[rows, cols], end[rows_there, cols_there], out=links[which, rows, cols])
    step, r, c = np.nonzero(links)
    return r, c, _LINK_STEPS[step, 0], _LINK_STEPS[step, 1]


def _harmonic_normals(
    shape: BaseGeometry, gx: np.ndarray, gy: np.ndarray, inside: np.ndarray, folds: BaseGeometry | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Laplace's equation for ``nx`` and ``ny`` on the inside nodes, the outline's outward
    normal on the silhouette; both (rows, columns), carried past the silhouette outside.
    ``folds`` are the creases cut out of ``shape``: the links between inside nodes that cross
    them are boundary links too, of the node either side (:func:`_crease_links`)."""
    h = float(gx[0, 1] - gx[0, 0])
    r, c, dr, dc = _outward_links(inside)
    start = np.stack([gx[r, c], gy[r, c]], axis=1)
    step = np.stack([dc * h, dr * h], axis=1).astype(float)
    silhouette = _Silhouette.of(shape)
    theta, normal = silhouette.link_crossings(gx[0], gy[:, 0], r, c, dr, dc)
    missed = np.isnan(theta)
    if missed.any():  # a link the scanline missed by rounding (a node on the outline): found by halving
        theta[missed] = _crossing(shape, start[missed], step[missed])
        normal[missed] = silhouette.normal_near(start[missed] + theta[missed, None] * step[missed])
    crossing = start + theta[:, None] * step
    # Ghost value g on the link's outer node, extrapolated through the silhouette value at
    # theta: g = u + (n - u) / theta, so the stencil's -g moves (1/theta - 1) onto the
    # diagonal and n / theta onto the right-hand side.
    theta = np.maximum(theta, NEAREST_CROSSING)
    diagonal = np.where(inside, 4.0, 1.0)
    rhs = np.zeros((2, *inside.shape))
    _add_boundary(diagonal, rhs, r, c, theta, normal)
    cut = None
    folded = _crease_links(silhouette, folds, gx, gy, inside) if folds is not None else None
    if folded is not None:  # the same terms a side; the node over the crease is no neighbour
        fr, fc, fdr, fdc, ftheta, fnormal = folded
        _add_boundary(diagonal, rhs, fr, fc, np.maximum(ftheta, NEAREST_CROSSING), fnormal)
        width = inside.shape[1]
        cut = (fr * width + fc, (fr + fdr) * width + (fc + fdc))
    # The cubic guess reads the silhouette's crossings only: a crease breaks the field.
    solved = _solve(diagonal, rhs, inside, _harmonic_guess(crossing, normal, gx, gy, inside), cut)
    # Outside: each ghost node the mean of its extrapolations, then the field carried on outwards.
    ghost_at = (r + dr) * inside.shape[1] + (c + dc)  # flat indices of the links' outer nodes
    u = solved[:, r, c]  # (2, k)
    extrapolated = u + (normal.T - u) / theta
    total = np.stack([np.bincount(ghost_at, weights=e, minlength=inside.size) for e in extrapolated])
    seen = np.bincount(ghost_at, minlength=inside.size).reshape(inside.shape)
    ghost = seen > 0
    field = np.where(ghost, total.reshape(rhs.shape) / np.maximum(seen, 1), solved)
    return _carried_out(field, inside | ghost)


def _add_boundary(
    diagonal: np.ndarray, rhs: np.ndarray, r: np.ndarray, c: np.ndarray, theta: np.ndarray, normal: np.ndarray
) -> None:
    """The boundary terms of links from nodes ``r``, ``c`` (k,) meeting the silhouette at share
    ``theta`` (k,) with ``normal`` (k, 2) there, added into ``diagonal`` and ``rhs`` in place."""
    np.add.at(diagonal, (r, c), 1.0 / theta - 1.0)
    for k in range(2):
        np.add.at(rhs[k], (r, c), normal[:, k] / theta)


#: Candidate links for a crease lie within this many cells of its rings.
CREASE_REACH = 1.5


def _crease_links(
    silhouette: _Silhouette, folds: BaseGeometry, gx: np.ndarray, gy: np.ndarray, inside: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The links between two inside nodes that cross the silhouette by the creases ``folds``
    (a crease thinner than a cell has a node either side of it): each one's node (rows,
    columns), step (rows, columns), share to the crossing and outward normal there, as
    :meth:`_Silhouette.link_crossings` gives them; ``None`` when there is none. Only the
    nodes within :data:`CREASE_REACH` cells of a crease are tried."""
    h = float(gx[0, 1] - gx[0, 0])
    near = inside & shapely.contains_xy(folds.buffer(CREASE_REACH * h, quad_segs=2), gx, gy)
    r, c, dr, dc = _links(near, inside)
    if len(r) == 0:
        return None
    theta, normal = silhouette.link_crossings(gx[0], gy[:, 0], r, c, dr, dc)
    crossed = ~np.isnan(theta)
    if not crossed.any():
        return None
    return r[crossed], c[crossed], dr[crossed], dc[crossed], theta[crossed], normal[crossed]


def _harmonic_guess(
    points: np.ndarray, normal: np.ndarray, gx: np.ndarray, gy: np.ndarray, inside: np.ndarray
) -> np.ndarray:
    """Where the solve starts (2, rows, columns): the harmonic polynomial of degree
    :data:`GUESS_DEGREE` nearest, in least squares, to the silhouette's ``normal`` (k, 2) at
    ``points`` (k, 2), on the inside nodes.

    The real and imaginary parts of ``z**k`` are harmonic, and the 5-point stencil is exact
    on polynomials up to degree 3, so on a disc (whose normals are ``p / R``, degree 1) this
    is the answer, and on an ellipse or a squashed ball nearly: the solve then only corrects
    what the form adds to it, in about 20 steps where a linear start takes 33. Built from the
    form alone, so the surface is the same whatever was inflated before it.
    """
    if len(points) == 0:  # a form thinner than the grid's cells holds no node: a flat start
        return np.zeros((2, *gx.shape))
    # Each step below is one numpy call on small arrays, its cost the call's, not the work:
    # sums, not mean and ptp (which are Python wrappers around them), one design matrix
    # filled in place, and both fields' polynomials in one (2, rows, columns) Horner pass.
    centre = points.sum(axis=0) / len(points)
    scale = max(float((points.max(axis=0) - points.min(axis=0)).max()) / 2.0, 1e-300)  # keeps z's powers near 1
    z = ((points[:, 0] - centre[0]) + 1j * (points[:, 1] - centre[1])) / scale
    powers = np.cumprod(np.repeat(z[:, None], GUESS_DEGREE, axis=1), axis=1)  # z, z^2, ... (k, degree)
    design = np.empty((len(z), 1 + 2 * GUESS_DEGREE))  # 1, then Re z^k, then Im z^k
    design[:, 0] = 1.0
    design[:, 1 : 1 + GUESS_DEGREE] = powers.real
    design[:, 1 + GUESS_DEGREE :] = powers.imag
    # The normal equations of a few columns, their |z| <= 1: far cheaper than lstsq's SVD, and
    # a billionth of the diagonal's mean added keeps a form with few crossings solvable.
    gram = design.T @ design
    gram.flat[:: len(gram) + 1] += 1e-9 * float(np.trace(gram)) / len(gram)
    coefficients = np.linalg.solve(gram, design.T @ normal)  # (1 + 2 degree, 2)
    # Each field is c + Re(sum_k (a_k - i b_k) z^k): Horner's rule on the nodes' z, both fields at once.
    z_nodes = ((gx - centre[0]) + 1j * (gy - centre[1])) / scale
    terms = (coefficients[1 : 1 + GUESS_DEGREE] - 1j * coefficients[1 + GUESS_DEGREE :])[:, :, None, None]
    value = np.broadcast_to(terms[-1], (2, *z_nodes.shape)) * z_nodes
    for j in range(GUESS_DEGREE - 2, -1, -1):
        value += terms[j]
        value *= z_nodes
    fields = value.real + coefficients[0][:, None, None]
    fields *= inside
    return fields


def _solve(
    diagonal: np.ndarray,
    rhs: np.ndarray,
    inside: np.ndarray,
    guess: np.ndarray,
    cut: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """The 5-point system ``diagonal u - (sum of inside neighbours) = rhs`` on the inside
    nodes, for both right-hand sides ``rhs`` (2, rows, columns) at once, from ``guess`` (2,
    rows, columns; 0 outside); 0 elsewhere. ``cut`` are links (node, neighbour: flat indices
    of one grid, both ways round) a crease crosses: there the neighbour is no neighbour, its
    term in the sum taken out (the crease's boundary terms are in ``diagonal`` and ``rhs``).

    Conjugate gradients on the stencil itself, preconditioned by the diagonal: the system is
    symmetric and diagonally dominant, and numpy does each step on the whole grid. (A sparse
    direct solver would need scipy, whose import costs a command a third of a second.)

    On these grids (a few thousand nodes) the cost is the number of array operations, and
    how contiguous their operands are, not their size. So both fields lie end to end in one
    flat array, where a node's neighbours are ``-1``, ``+1``, ``-columns`` and ``+columns``
    away: every operand of a step is a contiguous run of it, and each field's part is one
    row of a (2, m) view. (Slices of the (2, rows, columns) grids cost three times as much.)
    The grids' first and last rows are outside the form (its margin), so an inside node's
    neighbours are always of its own field. The search direction and the solution stay 0
    outside (the preconditioner is 0 there), so the stencil needs no mask: its values on
    outside nodes only ever meet a 0. The stop is on the preconditioned residual's norm, a
    share of the right-hand side's: the same answer to within it from any guess.
    """
    columns = inside.shape[1]
    size = inside.size  # nodes a field
    span = slice(columns, 2 * size - columns)  # every node with four neighbours in the flat array
    fields = 2, size - columns  # the view of a run over ``span`` as one row a field

    def flat(grids: np.ndarray) -> np.ndarray:
        """``grids`` (2, rows, columns) over ``span``, as one contiguous run."""
        return np.ascontiguousarray(grids).reshape(-1)[span].copy()

    def both(grid: np.ndarray) -> np.ndarray:
        """One (rows, columns) grid for both fields, over ``span``."""
        once = grid.reshape(-1)
        return np.concatenate([once[columns:], once[: size - columns]])

    mask = both(inside).astype(float)
    inverse = both(1.0 / diagonal) * mask
    centre = both(diagonal)
    n = 2 * size

    around = _neighbours(n, columns)

    if cut is not None:  # both fields: the second lies ``size`` further along
        node = np.concatenate([cut[0], cut[0] + size]) - columns  # in a run over ``span``
        neighbour_of = np.concatenate([cut[1], cut[1] + size])

    def apply(u: np.ndarray) -> np.ndarray:
        """The stencil over ``span`` of ``u`` (2 * rows * columns,)."""
        out = centre * u[span]
        for neighbour in around:
            out -= u[neighbour]
        if cut is not None:
            np.add.at(out, node, u[neighbour_of])
        return out

    def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Each field's dot product (2,) of two runs over ``span``."""
        return np.einsum("km,km->k", a.reshape(fields), b.reshape(fields))

    def per_field(values: np.ndarray) -> np.ndarray:
        """A (2,) of one value a field, to scale a (2, m) view of a run."""
        return values[:, None]

    given = flat(rhs) * mask
    stop = (SOLVER_TOLERANCE**2) * np.maximum(dot(given, given * inverse), 1e-300)
    u = np.ascontiguousarray(guess, dtype=float).reshape(-1).copy()
    residual = (given - apply(u)) * mask
    z = residual * inverse
    p = np.zeros(n)
    inner_p = p[span]  # a view: the search direction over ``span``, updated in place
    inner_p[:] = z
    inner_u = u[span]
    rz = dot(residual, z)
    for _ in range(SOLVER_STEPS):
        if rz[0] <= stop[0] and rz[1] <= stop[1]:  # two floats: cheaper than an array's all()
            break
        ap = apply(p)
        alpha = per_field(rz / np.maximum(dot(inner_p, ap), 1e-300))
        inner_u.reshape(fields)[...] += alpha * inner_p.reshape(fields)
        ap.reshape(fields)[...] *= alpha
        residual -= ap
        np.multiply(residual, inverse, out=z)
        rz_next = dot(residual, z)
        inner_p.reshape(fields)[...] *= per_field(rz_next / np.maximum(rz, 1e-300))
        inner_p += z
        rz = rz_next
    return u.reshape(rhs.shape)


def _neighbours(length: int, columns: int) -> tuple[slice, slice, slice, slice]:
    """The four neighbours of every node but the first and last row's, on grids of
    ``columns`` laid end to end along an axis of ``length``: the runs ``-1``, ``+1``,
    ``-columns`` and ``+columns`` away from the run ``columns : length - columns``."""
    return (
        slice(columns - 1, length - columns - 1),
        slice(columns + 1, length - columns + 1),
        slice(0, length - 2 * columns),
        slice(2 * columns, length),
    )


def _neighbour_sum(flat: np.ndarray, columns: int) -> np.ndarray:
    """The sum of each node's four neighbours (:func:`_neighbours`) along the last axis of ``flat``."""
    left, right, up, down = _neighbours(flat.shape[-1], columns)
    total = flat[..., left] + flat[..., right]
    total += flat[..., up]
    total += flat[..., down]
    return total


def _carried_out(field: np.ndarray, known: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``field`` (2, rows, columns) carried from the ``known`` nodes to their neighbours, ring
    by ring (each new node the mean of its known neighbours), :data:`CARRY_RINGS` rings out;
    nodes further out take a flat normal. A contour between such nodes lies outside the form
    and is clipped away with it. The grid's edge nodes are never carried to (its margin).

    On flat arrays, as :func:`_solve` is and for the same reason: a node's neighbours are
    ``-1``, ``+1``, ``-columns`` and ``+columns`` away; a node of the grid's first or last
    column sees the next row's, but such nodes are never carried to."""
    rows, columns = known.shape
    size = known.size
    span = slice(columns, size - columns)
    open_to = np.ones(known.shape, dtype=bool)  # the nodes a ring may carry to: not the edge columns
    open_to[:, 0] = open_to[:, -1] = False
    open_to = open_to.reshape(-1)[span] & ~known.reshape(-1)[span]
    # Unknown nodes hold 0 and weigh 0, carried ones their mean and 1: so the sum of a node's
    # neighbours' values is the sum over its known ones, with no weighting to multiply in.
    values = np.where(known, field, 0.0).reshape(2, size)
    weight = known.reshape(size).astype(float)
    inner_values, inner_weight = values[:, span], weight[span]  # views, carried into in place
    for _ in range(CARRY_RINGS):
        count = _neighbour_sum(weight, columns)
        new = open_to & (count > 0)
        if not new.any():
            break
        count = np.maximum(count, 1.0, out=count)
        mean = _neighbour_sum(values, columns)
        mean /= count
        np.copyto(inner_values, mean, where=new)
        np.copyto(inner_weight, 1.0, where=new)
        open_to &= ~new
    carried = values.reshape(2, rows, columns)
    return carried[0], carried[1]


def _crossing(shape: BaseGeometry, start: np.ndarray, step: np.ndarray) -> np.ndarray:
    """Where each link from an inside node ``start`` (k, 2) by ``step`` (2,) to an outside
    node leaves the form, as a share of the link (k,) in (0, 1], by halving."""
    lo = np.zeros(len(start))
    hi = np.ones(len(start))
    for _ in range(CROSSING_HALVINGS):
        mid = (lo + hi) / 2.0
        probe = start + mid[:, None] * step
        inner = shapely.contains_xy(shape, probe[:, 0], probe[:, 1])
        lo = np.where(inner, mid, lo)
        hi = np.where(inner, hi, mid)
    return (lo + hi) / 2.0
