"""A drawing's overall motion between two frames: the shift that best lays one over the other.

Beyond the paper (its section 5 assumes close inbetweens drawn in one place). Sprite
exporters trim every frame to its content, so a figure that stands still moves within
each new viewBox, and a figure that walks moves across the page. Area correspondence
(:mod:`svgshade.animation.correspond`) compares an area with its counterpart after undoing this
motion, so both cases still overlap.

The shift is found by cross-correlating the two frames' paint maps: each frame's areas
are rasterised on one grid, one mask per paint, and the correlations of the masks of
each paint are summed (by FFT). The peak is the shift under which the most area lands
on the same paint; a parabola through the peak and its neighbours refines it below a
cell. Only a translation is estimated: a sprite's scale does not change between frames.

The motion is unclear when another, distinct peak comes close to the best one: a ball
in frame n and two copies of it either side in frame n+1 fit two shifts equally well.
Then there is no overall motion to undo, rather than a guess between the two.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from PIL import Image, ImageDraw
from shapely.geometry import LinearRing, MultiPolygon, Polygon

from ..drawing import Point

#: Cells along the longer side of the two frames' common extent. Coarse on purpose:
#: the shift only has to bring an area near its counterpart (nearness is judged in
#: radii of the area), and 128 cells keep one estimate near a millisecond.
GRID_CELLS = 128
#: At most this many paints, the largest by area, enter the correlation.
MAX_PAINTS = 16
#: A second local peak of the correlation at least this share of the best one, farther
#: than :data:`PEAK_CELLS` from it, makes the motion unclear.
AMBIGUOUS = 0.9
PEAK_CELLS = 3


@dataclass(frozen=True)
class PaintedPiece:
    """One area of a frame as motion sees it: a paint (any hashable label; ``None`` is
    unpainted canvas) and its polygon, in root user units."""

    paint: Hashable
    polygon: Polygon | MultiPolygon


def overall_shift(before: Sequence[PaintedPiece], after: Sequence[PaintedPiece]) -> Point | None:
    """The (dx, dy) in user units that best moves ``before``'s paint onto ``after``'s.

    ``None`` when the frames share no paint, or the motion is unclear (see above).
    """
    common = _paints_by_size(before, after)
    if not common:
        return None
    boxes = np.array([p.polygon.bounds for p in (*before, *after) if p.paint in common and not p.polygon.is_empty])
    x0, y0 = boxes[:, 0].min(), boxes[:, 1].min()
    side = max(boxes[:, 2].max() - x0, boxes[:, 3].max() - y0)
    if not side > 0:
        return None
    cell = side / GRID_CELLS
    size = 2 * GRID_CELLS  # padded: shifts up to the whole extent either way do not wrap
    # The paints' correlations summed as spectra: the transform is linear, so one inverse
    # transform gives the sum of each paint's.
    spectrum = np.zeros((size, size // 2 + 1), dtype=complex)
    for paint in common:
        a = _mask([p.polygon for p in before if p.paint == paint], x0, y0, cell)
        b = _mask([p.polygon for p in after if p.paint == paint], x0, y0, cell)
        spectrum += _spectrum(b, size) * np.conj(_spectrum(a, size))
    total = np.fft.irfft2(spectrum, s=(size, size))
    peak = tuple(int(i) for i in np.unravel_index(int(np.argmax(total)), total.shape))
    if _rival(total, peak) >= AMBIGUOUS * total[peak]:
        return None
    dy, dx = _refined(total, peak, 0), _refined(total, peak, 1)
    dy, dx = (dy + size / 2) % size - size / 2, (dx + size / 2) % size - size / 2  # wrap to signed shifts
    return (float(dx * cell), float(dy * cell))


def _rival(values: np.ndarray, peak: tuple[int, ...]) -> float:
    """The highest local maximum of the (cyclic) correlation farther than
    :data:`PEAK_CELLS` from ``peak``, or 0."""
    from scipy import ndimage  # here: scipy costs every command a quarter second to import

    local = values == ndimage.maximum_filter(values, size=2 * PEAK_CELLS + 1, mode="wrap")
    rows, columns = np.nonzero(local & (values > 0))
    n, m = values.shape
    far_rows = np.minimum(np.abs(rows - peak[0]), n - np.abs(rows - peak[0])) > PEAK_CELLS
    far_columns = np.minimum(np.abs(columns - peak[1]), m - np.abs(columns - peak[1])) > PEAK_CELLS
    far = far_rows | far_columns
    return float(values[rows[far], columns[far]].max()) if far.any() else 0.0


def _paints_by_size(before: Sequence[PaintedPiece], after: Sequence[PaintedPiece]) -> list[Hashable]:
    """The paints both frames have, largest total area first, at most :data:`MAX_PAINTS`."""
    sizes: dict[Hashable, float] = {}
    for piece in before:
        sizes[piece.paint] = sizes.get(piece.paint, 0.0) + piece.polygon.area
    in_after = {p.paint for p in after}
    common = [paint for paint in sizes if paint in in_after]
    return sorted(common, key=lambda paint: -sizes[paint])[:MAX_PAINTS]


def _mask(polygons: list[Polygon | MultiPolygon], x0: float, y0: float, cell: float) -> np.ndarray:
    """The polygons rasterised (1 inside, 0 outside) on the grid of ``cell`` user units from
    (x0, y0) that holds the frames' common extent (:data:`GRID_CELLS` a side, and a cell
    more for the far edge): a float (cells, cells) array, the padding left to :func:`_spectrum`."""
    cells = GRID_CELLS + 2
    image = Image.new("L", (cells, cells), 0)
    draw = ImageDraw.Draw(image)
    for geometry in polygons:
        parts = geometry.geoms if isinstance(geometry, MultiPolygon) else [geometry]
        for polygon in parts:
            draw.polygon(_cells(polygon.exterior, x0, y0, cell), fill=1)
            for hole in polygon.interiors:
                draw.polygon(_cells(hole, x0, y0, cell), fill=0)
    return np.asarray(image, dtype=float)


def _spectrum(mask: np.ndarray, size: int) -> np.ndarray:
    """The real 2D transform of ``mask`` padded with zeros to ``size`` a side, (size, size // 2
    + 1): the rows along the first axis, then the columns, each transform padding as it goes,
    so that the padding's rows are never transformed (they are zero)."""
    return np.fft.fft(np.fft.rfft(mask, n=size, axis=1), n=size, axis=0)


def _cells(ring: LinearRing, x0: float, y0: float, cell: float) -> list[float]:
    """A ring's vertices in cells from (x0, y0), flat (x, y, x, y, ...), as Pillow draws them."""
    xy = (shapely.get_coordinates(ring) - (x0, y0)) / cell
    return xy.ravel().tolist()


def _refined(values: np.ndarray, peak: tuple[int, ...], axis: int) -> float:
    """The peak's position along ``axis``, refined by a parabola through it and its two
    neighbours (cyclic, as the correlation is)."""
    around = []
    for step in (-1, 0, 1):
        at = list(peak)
        at[axis] = (peak[axis] + step) % values.shape[axis]
        around.append(float(values[tuple(at)]))
    left, middle, right = around
    curvature = left - 2 * middle + right
    return peak[axis] + (0.5 * (left - right) / curvature if curvature < 0 else 0.0)
