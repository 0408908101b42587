"""Curves to polylines: the drawing's Beziers and arcs within a tolerance, and the shade
line's Catmull-Rom spline.

Points are ``(n, 2)`` float arrays. The drawing's tolerance is a fixed share
(:data:`FLATNESS`) of its diagonal, so everything downstream is scale invariant.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import svgelements as se

#: Flattening tolerance as a fraction of the drawing's diagonal.
FLATNESS = 1.0 / 4000.0
#: No curve is cut into more than this many chords, whatever its size.
MAX_CHORDS_PER_CURVE = 512


def drawing_tolerance(viewbox: Sequence[float]) -> float:
    """The flattening tolerance for a drawing of this viewBox (x, y, w, h)."""
    return math.hypot(viewbox[2], viewbox[3]) * FLATNESS


def _chord_count(second_derivative_bound: float, tolerance: float) -> int:
    """Chords that keep a polynomial curve within ``tolerance``: the chord error of a
    polynomial is at most max|B''| h^2 / 8 for a parameter step h."""
    if second_derivative_bound <= 0:
        return 1
    n = math.ceil(math.sqrt(second_derivative_bound / (8.0 * tolerance)))
    return int(min(max(n, 1), MAX_CHORDS_PER_CURVE))


def cubic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the cubic with control points ``p`` (4, 2), excluding the start."""
    a = p[0] - 2 * p[1] + p[2]
    b = p[1] - 2 * p[2] + p[3]
    n = _chord_count(6.0 * max(math.hypot(*a), math.hypot(*b)), tolerance)
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    u = 1.0 - t
    return u**3 * p[0] + 3 * u * u * t * p[1] + 3 * u * t * t * p[2] + t**3 * p[3]


def quadratic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the quadratic with control points ``p`` (3, 2), excluding the start."""
    n = _chord_count(2.0 * math.hypot(*(p[0] - 2 * p[1] + p[2])), tolerance)
    t = np.linspace(0.0, 1.0, n + 1)[1:, None]
    u = 1.0 - t
    return u * u * p[0] + 2 * u * t * p[1] + t * t * p[2]


def _xy(point: se.Point) -> list[float]:
    return [point.x, point.y]


def flatten_path(path: se.Path, tolerance: float) -> tuple[list[np.ndarray], list[bool]]:
    """Flatten an svgelements path into subpaths of points and their closed flags.

    Each curve starts where the previous segment ended (svgelements can leave
    ``start`` unset on malformed path data); half-built segments are skipped.
    """
    subpaths: list[list[np.ndarray]] = []
    closed: list[bool] = []
    current: list[np.ndarray] | None = None
    for seg in path:
        if seg.end is None or any(getattr(seg, name, 0) is None for name in ("control", "control1", "control2")):
            continue  # draw what is whole
        end = np.array([_xy(seg.end)])
        if isinstance(seg, se.Move) or current is None:
            first = end if isinstance(seg, se.Move) or seg.start is None else np.array([_xy(seg.start)])
            current = [first]
            subpaths.append(current)
            closed.append(False)
            if isinstance(seg, se.Move):
                continue
        start = current[-1][-1]
        if isinstance(seg, se.Close):
            closed[-1] = True
            current = None
        elif isinstance(seg, se.Line):
            current.append(end)
        elif isinstance(seg, se.CubicBezier):
            current.append(cubic_points(np.array([start, _xy(seg.control1), _xy(seg.control2), end[0]]), tolerance))
        elif isinstance(seg, se.QuadraticBezier):
            current.append(quadratic_points(np.array([start, _xy(seg.control), end[0]]), tolerance))
        elif isinstance(seg, se.Arc):
            for cubic in seg.as_cubic_curves():
                control = [_xy(q) for q in (cubic.start, cubic.control1, cubic.control2, cubic.end)]
                current.append(cubic_points(np.array(control), tolerance))
    return [np.concatenate(parts) for parts in subpaths], closed


def catmull_rom(points: np.ndarray, per_span: int = 8) -> np.ndarray:
    """Densify an open polyline (n, k) along its uniform Catmull-Rom spline, ``per_span``
    points a span; ends are kept.

    Shades and shadows are closed on this densified line, so that their outline
    is smooth between the shade points before it is clipped to the area.
    """
    n = len(points)
    if n < 3:
        return points.copy()
    padded = np.concatenate([2 * points[:1] - points[1:2], points, 2 * points[-1:] - points[-2:-1]])
    p0, p1, p2, p3 = padded[:-3], padded[1:-2], padded[2:-1], padded[3:]
    t = np.linspace(0.0, 1.0, per_span, endpoint=False)[None, :, None]
    c1 = p1 + (p2 - p0) / 6.0
    c2 = p2 - (p3 - p1) / 6.0
    u = 1.0 - t
    a, b, c, d = (x[:, None, :] for x in (p1, c1, c2, p2))
    spans = u**3 * a + 3 * u * u * t * b + 3 * u * t * t * c + t**3 * d
    return np.concatenate([spans.reshape(-1, points.shape[1]), points[-1:]])
