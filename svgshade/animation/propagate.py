"""Propagation of a shade to the next frame, section 5 of Hudon et al. (2018).

Any click inside an area gives the same shade, so carrying a shade to frame
n+1 only needs one point inside the corresponding area there:

1. Candidates (section 5.1): the shade points at 1/4, 1/2 and 3/4 of the line
   (by arc length); for each, its chord between near and far neighbour split
   in three, one candidate in the middle of each part: nine. Nine more from
   motion, ``c(n) + (c(n) - c(n-1))``, from frame 3 on.
2. Colour check: a candidate is kept only where the paint under it in frame
   n+1 equals the paint under the seed in frame n (exact, as in the paper).
3. Similarity (section 5.2, Eqs. 6-8): the chord widths Omega of both shades,
   resampled at one spacing along the line of the chords' middles, the shorter
   slid over the longer: Pi is the smallest RMSE. The candidate is accepted
   when Pi <= xi = alpha * RMS(Omega), alpha = 0.02. The first that passes wins.

Resampling along the chords' middles (not the shade points) is this project's
reading of "at the same spacing along the line": a chord's middle does not move when
only the light's elevation changes, so such a change does not stretch the series.
(The far neighbours do not move either, but near a line's ends, where the far
neighbour runs fast along a coarse outline, they jump between samples: a whole-area
shade's dense chords then stretched the series differently from frame to frame.)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..drawing import Point
from ..errors import SeedError
from ..geometry.analysis import Analysis
from ..io.layers import DEFAULT_INVISIBLE_LAYER
from ..shading.engine import Shade

ALPHA = 0.02
#: Samples of the width series over the previous shade's line of chord middles. Fine
#: enough that sliding by whole samples resolves the fraction-of-a-step offsets
#: between two walks (at 48 samples a thin shade's steep tips alone exceed xi).
PROFILE_SAMPLES = 192


def _arc(points: np.ndarray) -> np.ndarray:
    """Cumulative arc length (n,) along points (n, 2), from 0."""
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))]) if len(points) else np.zeros(0)


def _middles(shade: Shade) -> np.ndarray:
    """The middle of each chord of a shade's line, (n, 2)."""
    return (shade.far + shade.near) / 2.0


def width_profile(shade: Shade, spacing: float) -> np.ndarray:
    """Omega resampled every ``spacing`` along the chords' middles."""
    along = _arc(_middles(shade))
    if len(along) < 2 or along[-1] <= 0 or spacing <= 0:
        return shade.widths.copy()
    keep = np.concatenate([[True], np.diff(along) > 0])  # np.interp needs increasing x
    grid = np.arange(0.0, along[-1] + 1e-12, spacing)
    return np.interp(grid, along[keep], shade.widths[keep])


def similarity(previous: Shade, candidate: Shade) -> Point:
    """(Pi, xi) of Eqs. 6-8: the best sliding RMSE of the width series, and the threshold."""
    total = _arc(_middles(previous))[-1] if len(previous.far) > 1 else 0.0
    spacing = total / PROFILE_SAMPLES if total > 0 else 1.0
    a, b = width_profile(previous, spacing), width_profile(candidate, spacing)
    xi = ALPHA * math.sqrt(float(np.mean(a * a))) if len(a) else 0.0
    short, long = (a, b) if len(a) <= len(b) else (b, a)
    if len(short) == 0:
        return math.inf, xi
    windows = np.lib.stride_tricks.sliding_window_view(long, len(short))
    pi = float(np.sqrt(np.mean((windows - short) ** 2, axis=1)).min())
    return pi, xi


def candidates(shade: Shade) -> np.ndarray:
    """The nine candidates of section 5.1 (9, 2), in order."""
    if len(shade.points) == 0:
        return np.zeros((0, 2))
    along = _arc(shade.points)
    picks = [int(np.argmin(np.abs(along - f * along[-1]))) for f in (0.25, 0.5, 0.75)]
    thirds = np.array([1 / 6, 1 / 2, 5 / 6])[:, None]  # the middle of each third of a chord
    return np.concatenate([shade.near[i] + thirds * (shade.far[i] - shade.near[i]) for i in picks])


@dataclass(frozen=True)
class Propagated:
    """What propagating one shade to the next frame gave: the shade (``None``: no
    candidate passed), its Pi and xi (Eqs. 6-8), and how many candidates were built."""

    shade: Shade | None
    similarity: float | None
    tried: int
    threshold: float | None = None

    @property
    def confidence(self) -> float | None:
        """``1 - Pi / (2 xi)``: 1 for identical width profiles, 0.5 at the paper's
        threshold. Not the paper's; it puts the paper's own test on the same [0, 1]
        scale as area correspondence's confidence."""
        if self.similarity is None or self.threshold is None:
            return None
        return 1.0 if self.threshold <= 0 else 1.0 - 0.5 * min(self.similarity / self.threshold, 1.0)


def propagate(
    previous: Shade,
    before: Shade | None,
    this_frame: Analysis,
    next_frame: Analysis,
    build: Callable[[Point], Shade],
    invisible_layer: str = DEFAULT_INVISIBLE_LAYER,
) -> Propagated:
    """Carry ``previous`` (frame n, analysed as ``this_frame``; ``before`` is its frame n-1)
    into ``next_frame``.

    ``build(seed)`` builds the shade in frame n+1 (it carries the light, layers
    and concavity); a build that returns a shade already judged (the same object:
    a whole-area shade is the same from every seed in its area) is not judged
    again. Returns the first candidate's shade that passes, or none.
    """
    direct = candidates(previous)
    pool = [direct]
    if before is not None:
        earlier = candidates(before)
        if len(earlier) == len(direct):
            pool.append(direct + (direct - earlier))
    colour = this_frame.paint_at(previous.seed, invisible_layer)
    tried = 0
    judged: set[int] = set()
    for point in np.concatenate(pool):
        if next_frame.paint_at(point, invisible_layer) != colour:
            continue
        tried += 1
        try:
            shade = build((float(point[0]), float(point[1])))
        except SeedError:
            continue  # on a line, or outside every closed area there
        if id(shade) in judged:
            continue  # the shade of an area already judged: the same Pi again
        judged.add(id(shade))
        if not next_frame.drawing.shows(shade.area.polygon):
            continue  # beyond the paper: an area wholly past the viewBox has left the picture
        pi, xi = similarity(previous, shade)
        if pi <= xi:
            return Propagated(shade, pi, tried, xi)
    return Propagated(None, None, tried)
