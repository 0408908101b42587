"""Curves to polylines: the drawing's Beziers and arcs within a tolerance, and the shade
line's Catmull-Rom spline.

Points are ``(n, 2)`` float arrays. The drawing's tolerance is a fixed share
(:data:`FLATNESS`) of its diagonal, so everything downstream is scale invariant.
"""

from __future__ import annotations

import functools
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
    # A curve of coordinates that are not finite: its points are not either, and the reader
    # refuses them, saying so.
    if not math.isfinite(second_derivative_bound) or second_derivative_bound <= 0:
        return 1
    n = math.ceil(math.sqrt(second_derivative_bound / (8.0 * tolerance)))
    return int(min(max(n, 1), MAX_CHORDS_PER_CURVE))


def _cubic(t: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray, p3: np.ndarray) -> np.ndarray:
    """The cubic Bernstein sum of control points ``p0``-``p3`` at parameters ``t`` (broadcast
    against them), every curve the reader flattens and every shade line densified.

    Cubes as products, never ``**3``: numpy's power is a vector routine on a processor with
    AVX-512 and the C library's elsewhere, a last bit apart, and the points of a drawing must
    not depend on the machine that reads it (where two strokes nearly touch, that bit decides
    what GEOS finds). Products and sums round the same everywhere."""
    u = 1.0 - t
    return u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 + t * t * t * p3


def _quadratic(t: np.ndarray, p0: np.ndarray, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """The quadratic Bernstein sum of ``p0``-``p2`` at parameters ``t``, in products (:func:`_cubic`)."""
    u = 1.0 - t
    return u * u * p0 + 2 * u * t * p1 + t * t * p2


def cubic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the cubic with control points ``p`` (4, 2), excluding the start."""
    a = p[0] - 2 * p[1] + p[2]
    b = p[1] - 2 * p[2] + p[3]
    n = _chord_count(6.0 * max(math.hypot(*a), math.hypot(*b)), tolerance)
    return _cubic(np.linspace(0.0, 1.0, n + 1)[1:, None], *p)


def quadratic_points(p: np.ndarray, tolerance: float) -> np.ndarray:
    """Points on the quadratic with control points ``p`` (3, 2), excluding the start."""
    n = _chord_count(2.0 * math.hypot(*(p[0] - 2 * p[1] + p[2])), tolerance)
    return _quadratic(np.linspace(0.0, 1.0, n + 1)[1:, None], *p)


def _xy(point: se.Point) -> list[float]:
    return [point.x, point.y]


def half_built(seg: se.PathSegment) -> bool:
    """Whether malformed path data left ``seg`` without a point it needs: its end or a control
    point unset, or a point with a coordinate unset (``H`` with no number ends at
    ``Point(None, y)``)."""
    points = [
        seg.end,
        *(getattr(seg, name, None) for name in ("control", "control1", "control2") if hasattr(seg, name)),
    ]
    return any(p is None or p.x is None or p.y is None for p in points)


def flatten_path(path: se.Path, tolerance: float) -> tuple[list[np.ndarray], list[bool]]:
    """Flatten an svgelements path into subpaths of points and their closed flags.

    Each curve starts where the previous segment ended (svgelements can leave
    ``start`` unset on malformed path data); half-built segments are skipped. The path's
    curves are evaluated together (:func:`_curve_points`), the same numbers as one at a time.
    """
    subpaths: list[list[np.ndarray | int]] = []
    closed: list[bool] = []
    current: list[np.ndarray | int] | None = None
    curves = _Curves()
    last: list[float] = []
    for seg in path:
        if half_built(seg):
            continue  # draw what is whole
        if isinstance(seg, se.Move) or current is None:
            last = _xy(seg.end) if isinstance(seg, se.Move) or seg.start is None else _xy(seg.start)
            current = [np.array([last])]
            subpaths.append(current)
            closed.append(False)
            if isinstance(seg, se.Move):
                continue
        if isinstance(seg, se.Close):
            closed[-1] = True
            current = None
        else:
            last = curves.add(seg, last, current)
    return [np.concatenate([curves.points(p, tolerance) for p in parts]) for parts in subpaths], closed


class _Curves:
    """The curves of one path, kept by their place in its subpaths (an index: cubics from 0,
    quadratics from -1 down) and evaluated together when first asked for."""

    def __init__(self) -> None:
        self.cubics: list[list[float]] = []  # control points, x0 y0 ... x3 y3
        self.quadratics: list[list[float]] = []
        self.evaluated: tuple[list[np.ndarray], list[np.ndarray]] | None = None

    def add(self, seg: se.PathSegment, start: list[float], into: list[np.ndarray | int]) -> list[float]:
        """Put ``seg`` (from ``start``) in a subpath's parts; return where it ends."""
        end = _xy(seg.end)
        if isinstance(seg, se.Line):
            into.append(np.array([end]))
        elif isinstance(seg, se.CubicBezier):
            into.append(len(self.cubics))
            self.cubics.append([*start, *_xy(seg.control1), *_xy(seg.control2), *end])
        elif isinstance(seg, se.QuadraticBezier):
            into.append(-1 - len(self.quadratics))
            self.quadratics.append([*start, *_xy(seg.control), *end])
        elif isinstance(seg, se.Arc):
            end = start  # an arc of no curve leaves the pen where it was
            for cubic in _arc_cubics(seg):
                into.append(len(self.cubics))
                self.cubics.append(cubic)
                end = cubic[6:]
        else:
            return start
        return end

    def points(self, part: np.ndarray | int, tolerance: float) -> np.ndarray:
        """A part's points: a line's end, or a curve's points past its start."""
        if isinstance(part, np.ndarray):
            return part
        if self.evaluated is None:
            cubic = _curve_points(np.array(self.cubics).reshape(-1, 4, 2), tolerance) if self.cubics else []
            quadratic = _curve_points(np.array(self.quadratics).reshape(-1, 3, 2), tolerance) if self.quadratics else []
            self.evaluated = (cubic, quadratic)
        return self.evaluated[0][part] if part >= 0 else self.evaluated[1][-1 - part]


#: svgelements cuts an arc into cubics of at most this sweep (radians).
ARC_PIECE_SWEEP = math.tau / 12.0


def _arc_cubics(arc: se.Arc) -> list[list[float]]:
    """The arc's cubics (x0 y0 ... x3 y3 each), as svgelements' ``Arc.as_cubic_curves`` cuts
    and fits them: pieces of at most :data:`ARC_PIECE_SWEEP`, each with tangents of the classic
    length ``sin(s) (sqrt(4 + 3 tan^2(s/2)) - 1) / 3``, the last ending on the arc's own end.

    The same operations in the same order, so the same floats to the bit, but without a
    ``CubicBezier`` and four ``Point`` objects built for each piece: on a drawing of circles
    and rounded corners that building was most of the time spent flattening.
    """
    pieces = math.ceil(abs(arc.sweep) / ARC_PIECE_SWEEP)
    if pieces == 0:
        return []
    step = arc.sweep / float(pieces)
    alpha = math.sin(step) * (math.sqrt(4 + 3 * pow(math.tan(step / 2.0), 2)) - 1) / 3.0
    theta = arc.get_rotation()
    cos_theta, sin_theta = math.cos(theta), math.sin(theta)
    rx, ry, x0, y0 = arc.rx, arc.ry, arc.center.x, arc.center.y
    t = arc.get_start_t()
    sx, sy = arc.start.x, arc.start.y
    cubics = []
    for i in range(pieces):
        next_t = t + step
        cos_t, sin_t = math.cos(t), math.sin(t)
        d1x = -rx * cos_theta * sin_t - ry * sin_theta * cos_t
        d1y = -rx * sin_theta * sin_t + ry * cos_theta * cos_t
        cos_t, sin_t = math.cos(next_t), math.sin(next_t)
        if i == pieces - 1:
            ex, ey = arc.end.x, arc.end.y
        else:
            ex = x0 + rx * cos_t * cos_theta - ry * sin_t * sin_theta
            ey = y0 + rx * cos_t * sin_theta + ry * sin_t * cos_theta
        d2x = -rx * cos_theta * sin_t - ry * sin_theta * cos_t
        d2y = -rx * sin_theta * sin_t + ry * cos_theta * cos_t
        cubics.append([sx, sy, sx + alpha * d1x, sy + alpha * d1y, ex - alpha * d2x, ey - alpha * d2y, ex, ey])
        sx, sy, t = ex, ey, next_t
    return cubics


def _curve_points(controls: np.ndarray, tolerance: float) -> list[np.ndarray]:
    """:func:`cubic_points` (``controls`` (m, 4, 2)) or :func:`quadratic_points` ((m, 3, 2)) of
    m curves at once: each curve's points, excluding its start. The chord counts, parameters
    and sums are the ones those take, term for term, so the points are the same to the bit."""
    if controls.shape[1] == 4:
        a = controls[:, 0] - 2 * controls[:, 1] + controls[:, 2]
        b = controls[:, 1] - 2 * controls[:, 2] + controls[:, 3]
        bounds = [6.0 * max(math.hypot(*x), math.hypot(*y)) for x, y in zip(a.tolist(), b.tolist(), strict=True)]
    else:
        d = controls[:, 0] - 2 * controls[:, 1] + controls[:, 2]
        bounds = [2.0 * math.hypot(*x) for x in d.tolist()]
    counts = [_chord_count(bound, tolerance) for bound in bounds]
    t = np.concatenate([_parameters(n) for n in counts])[:, None]
    each = np.repeat(controls, counts, axis=0)
    terms = (each[:, k] for k in range(controls.shape[1]))
    points = _cubic(t, *terms) if controls.shape[1] == 4 else _quadratic(t, *terms)
    return np.split(points, np.cumsum(counts)[:-1])


@functools.cache
def _parameters(count: int) -> np.ndarray:
    """The parameters of a curve cut into ``count`` chords, excluding 0: (count,), read only."""
    t = np.linspace(0.0, 1.0, count + 1)[1:]
    t.flags.writeable = False
    return t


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
    spans = _cubic(t, *(x[:, None, :] for x in (p1, c1, c2, p2)))
    return np.concatenate([spans.reshape(-1, points.shape[1]), points[-1:]])
