"""Unpainted canvas: the pieces of a drawing no ink or fill covers, found around a click.

An unpainted area (the inside of closed line art) is the piece of canvas around the
click that no obstacle (visible ink, invisible lines, visible fills) covers; it must
not reach the edge of the obstacles' extent, or the click was on the background or
in an area that leaks out. Three ways to find it, cheapest first:

* near the click (:meth:`UnpaintedCanvas._local_piece`), once there are
  :data:`LOCAL_FROM` obstacles: a window grows from the click, peeling off only the
  obstacles that touch the piece, nearest first; most areas close within a small window,
  in milliseconds whatever the drawing's size;
* on large drawings, a raster of the obstacles says at once when the click's free
  cells reach the edge (:meth:`UnpaintedCanvas.surely_open`): the background;
* else the whole canvas in pieces, from one union of the obstacles, once per drawing
  (:meth:`UnpaintedCanvas.pieces`).

Geometry is shapely, in root user units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property

import numpy as np
import shapely
from PIL import Image, ImageDraw, ImageFilter
from shapely.geometry import Polygon, box
from shapely.geometry.base import BaseGeometry

from . import overlay

#: How many of the nearest touching obstacles each peeling step cuts away.
_PEEL_BATCH = 16
#: The first window around a click is this share of the drawing's diagonal; it doubles...
_FIRST_WINDOW = 1.0 / 16.0
#: ...up to this share, peeling at most LOCAL_BUDGET obstacles; an area still open then
#: is found among the whole canvas's pieces.
LOCAL_REACH = 0.25
LOCAL_BUDGET = 256
#: Below this many obstacles, the whole canvas's pieces (one union, kept for every later
#: click) cost less than a window grown for each click: with few obstacles, each window
#: peels nearly all of them again.
LOCAL_FROM = 64
#: Cells across the raster that answers "certainly open" at once (see surely_open)...
RASTER_CELLS = 1024
#: ...drawn for drawings of at least this many obstacles.
RASTER_FROM = 500


class _OverBudgetError(Exception):
    """The local peel touched more obstacles than its budget."""


class UnpaintedCanvas:
    """The obstacles of unpainted areas, indexed: ``polygons`` and their STR-tree ``tree``,
    their ``extent`` (xmin, ymin, xmax, ymax) and the drawing's ``tolerance``. Keeps, once
    computed, the raster and the whole canvas's pieces (it is owned by an ink map, whose
    obstacles never change)."""

    def __init__(
        self, polygons: Sequence[BaseGeometry], extent: tuple[float, float, float, float], tolerance: float
    ) -> None:
        self.polygons = tuple(polygons)
        self.tree = shapely.STRtree(self.polygons)
        self.extent = extent
        self.tolerance = tolerance
        self._pieces_cache: tuple[list[Polygon], list[Polygon]] | None = None

    def __getstate__(self) -> dict[str, object]:
        """Pickled (a sweep sends its workers each frame's ink maps) without what it
        computed from its obstacles: the raster alone is RASTER_CELLS squared labels, 4 MB.
        A worker asks again only for a click in no area found yet (:meth:`InkMap.area_at`)."""
        state = {k: v for k, v in vars(self).items() if k not in ("_raster", "boxes", "obstacles")}
        state["_pieces_cache"] = None
        return state

    @cached_property
    def boxes(self) -> np.ndarray:
        """(n, 4) bounds xmin, ymin, xmax, ymax of each obstacle polygon."""
        return shapely.bounds(np.asarray(self.polygons, dtype=object)).reshape(-1, 4)

    @cached_property
    def _raster(self) -> tuple[np.ndarray, float]:
        """The free cells of a grid of :data:`RASTER_CELLS` across the extent, labelled by
        connected piece (0: a cell touching an obstacle, the obstacles grown by a cell so
        that every cell touching one is marked); and the cell size."""
        x0, y0, x1, y1 = self.extent
        cell = max(x1 - x0, y1 - y0, 1e-300) / RASTER_CELLS
        width, height = int((x1 - x0) / cell) + 3, int((y1 - y0) / cell) + 3
        image = Image.new("L", (width, height), 0)
        draw = ImageDraw.Draw(image)
        for geometry in self.polygons:
            for g in shapely.get_parts(geometry):
                if isinstance(g, Polygon) and not g.is_empty:
                    ring = ((np.asarray(g.exterior.coords) - (x0, y0)) / cell + 1.0).ravel().tolist()
                    draw.polygon(ring, fill=255, outline=255)
        blocked = np.asarray(image.filter(ImageFilter.MaxFilter(3))) > 0
        from scipy import ndimage  # here: scipy costs every command a quarter second to import

        labels, _ = ndimage.label(~blocked)
        return labels, cell

    def surely_open(self, point: shapely.Point) -> bool:
        """Whether the unpainted canvas around ``point`` certainly reaches the drawing's
        edge: a flood from it on the raster of obstacles gets there through cells that
        touch no obstacle. (Where it does not, the exact pieces decide.) This answers a
        click on a large drawing's background in milliseconds."""
        x0, y0, x1, y1 = self.extent
        if not (x0 < point.x < x1 and y0 < point.y < y1):
            return True
        if len(self.polygons) < RASTER_FROM:
            return False  # a small drawing's exact pieces cost less than the raster
        labels, cell = self._raster
        label = labels[int((point.y - y0) / cell + 1.0), int((point.x - x0) / cell + 1.0)]
        if label == 0:
            return False
        border = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
        return bool((border == label).any())

    @cached_property
    def obstacles(self) -> BaseGeometry:
        """Everything an unpainted area is bounded by: visible ink and fills, as one geometry."""
        return overlay.union_all(self.polygons) if self.polygons else Polygon()

    def pieces(self, extra: BaseGeometry | None = None) -> tuple[list[Polygon], list[Polygon]]:
        """The unpainted canvas in pieces: (enclosed ones, open ones), ``extra`` obstacles
        added. The canvas is the ink's extent; an open piece touches its edge: the
        background, or an area that leaks out. Computed once per ink map (without
        ``extra``): one union of the obstacles, so a click on a large drawing's
        background is answered at once instead of peeling every shape."""
        if extra is None and self._pieces_cache is not None:
            return self._pieces_cache
        x0, y0, x1, y1 = self.extent
        frame = box(x0, y0, x1, y1)
        walls = self.obstacles if extra is None else overlay.union(self.obstacles, extra)
        free = overlay.difference(frame, walls) if not walls.is_empty else frame
        edge = frame.exterior
        enclosed: list[Polygon] = []
        open_: list[Polygon] = []
        for g in shapely.get_parts(free):
            if isinstance(g, Polygon) and not g.is_empty:
                (open_ if g.exterior.intersects(edge) else enclosed).append(g)
        if extra is None:
            self._pieces_cache = (enclosed, open_)
        return enclosed, open_

    def piece_at(self, point: shapely.Point, extra: BaseGeometry | None = None) -> Polygon | None:
        """The enclosed piece of unpainted canvas around ``point``, or ``None`` when it is open:
        found near the click when it closes there, else from the whole canvas's pieces."""
        if extra is None and len(self.polygons) >= LOCAL_FROM:
            local = self._local_piece(point)
            if local is not None:
                return local
        enclosed, _ = self.pieces(extra)
        return next((g for g in enclosed if g.covers(point)), None)

    def _piece(
        self, window: Polygon, point: shapely.Point, extra: BaseGeometry | None, budget: int | None = None
    ) -> BaseGeometry | None:
        """The obstacle-free piece of ``window`` containing ``point`` (None when on one);
        ``extra`` obstacles are cut away first.

        Peels obstacles off the piece nearest first, and only those that still touch
        it: once the enclosing ones are cut away, the rest (however much there is)
        no longer touches the piece and costs nothing.
        """
        piece: BaseGeometry = window
        if extra is not None:
            rest = overlay.difference(window, extra)
            found = next((g for g in shapely.get_parts(rest) if g.covers(point)), None)
            if found is None or found.is_empty:
                return None
            piece = found
        px, py = point.x, point.y
        done: set[int] = set()
        while True:
            touching = [i for i in self.tree.query(piece, predicate="intersects").tolist() if i not in done]
            if not touching:
                return piece
            # Nearest first by bounding box: order only affects speed, never the result.
            box_of = self.boxes[touching]
            gap = np.maximum(np.maximum(box_of[:, :2] - (px, py), (px, py) - box_of[:, 2:]), 0.0)
            near = np.asarray(touching)[np.argsort(np.hypot(gap[:, 0], gap[:, 1]))]
            batch = near[:_PEEL_BATCH].tolist()
            done.update(batch)
            if budget is not None and len(done) > budget:
                raise _OverBudgetError
            rest = overlay.difference(piece, overlay.union_all([self.polygons[i] for i in batch]))
            found = next((g for g in shapely.get_parts(rest) if g.covers(point)), None)
            if found is None or found.is_empty:
                return None
            piece = found

    def _local_piece(self, point: shapely.Point) -> Polygon | None:
        """The enclosed piece of unpainted canvas around ``point`` if it closes within a
        window of :data:`LOCAL_REACH` of the drawing's diagonal and :data:`LOCAL_BUDGET`
        obstacles, else ``None``. Growing a window from the click peels only the obstacles
        near it: most areas are found in milliseconds, whatever the drawing's size."""
        sx, sy = point.x, point.y
        x0, y0, x1, y1 = self.extent
        diag = max(math.hypot(x1 - x0, y1 - y0), self.tolerance)
        if not (x0 < sx < x1 and y0 < sy < y1):
            return None
        half = diag * _FIRST_WINDOW
        eps = self.tolerance * 1e-3
        while half <= diag * LOCAL_REACH:
            window = box(sx - half, sy - half, sx + half, sy + half)
            try:
                piece = self._piece(window, point, None, LOCAL_BUDGET)
            except _OverBudgetError:
                return None  # a crowded neighbourhood: the whole canvas's pieces are cheaper
            if piece is None or not isinstance(piece, Polygon):
                return None
            px0, py0, px1, py1 = piece.bounds
            if not (
                px0 <= sx - half + eps or py0 <= sy - half + eps or px1 >= sx + half - eps or py1 >= sy + half - eps
            ):
                return piece
            half *= 2.0
        return None
