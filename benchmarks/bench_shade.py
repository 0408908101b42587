"""Shade-line speed on drawings of about 2k, 10k and 100k stroke segments.

Each drawing is one big stroked ellipse (the clicked area) amid a field of small
stroked circles on a fixed canvas, so only the amount of other ink changes.
Prints, per size, the time of a whole shade (walk, filter, closing, clipping),
the points per line, and the time per point against the paper's
148 ms for a 56-point line (2.64 ms a point). "first" includes finding the
clicked area (the paint bucket); "rebuild" is a shade in a known area, what a
light change costs; time per point is the rebuild's.

Run: ``make bench`` (or ``python benchmarks/bench_shade.py``).
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

import svgshade
from svgshade.geometry import InkMap

PAPER_MS_PER_POINT = 148.0 / 56.0
LIGHT = svgshade.Sun(100, 35)


CANVAS = 4000.0
PER_CIRCLE = 16  # a small circle flattens to about this many segments on this canvas


def drawing_text(segments: int) -> str:
    """A fixed 4000-unit canvas: an 840 x 220 ellipse in the middle, and ~``segments``
    segments of small circles around it (only their number changes)."""
    count = max(segments // PER_CIRCLE, 1)
    side = math.ceil(math.sqrt(count * 1.1))
    cell = CANVAS / side
    mid = CANVAS / 2
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {CANVAS:g} {CANVAS:g}" width="{CANVAS:g}" height="{CANVAS:g}">',
        # The clicked area: long enough across the light for a line of about 56 points,
        # the paper's reference size.
        f'<ellipse cx="{mid:g}" cy="{mid:g}" rx="420" ry="110" fill="none" stroke="#000" stroke-width="4"/>',
    ]
    placed = 0
    for i in range(side * side):
        x = (i % side + 0.5) * cell
        y = (i // side + 0.5) * cell
        if ((x - mid) / (420 + cell)) ** 2 + ((y - mid) / (110 + cell)) ** 2 < 1 or placed >= count:
            continue  # keep the clicked disc clear
        parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{min(6.0, cell / 3):.2f}" fill="none" stroke="#000"/>')
        placed += 1
    parts.append("</svg>")
    return "\n".join(parts)


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for target in (2_000, 10_000, 100_000):
            path = Path(tmp) / f"bench-{target}.svg"
            path.write_text(drawing_text(target))
            t0 = time.perf_counter()
            drawing = svgshade.read_svg(path)
            read_s = time.perf_counter() - t0
            centre = (drawing.viewbox[2] / 2, drawing.viewbox[3] / 2)
            t0 = time.perf_counter()
            inkmap = InkMap.of(drawing)
            index_s = time.perf_counter() - t0

            def first_shade():
                inkmap.known.clear()  # forget the area, so it is found again (the paint bucket)
                return svgshade.build_shade(drawing, LIGHT, centre)

            cold = best_of(first_shade, 7)
            shade = first_shade()
            whole = best_of(lambda: svgshade.build_shade(drawing, LIGHT, centre), 7)  # a light change
            n = len(shade.points)
            rows.append((drawing.segment_count, read_s, index_s, cold, whole, n))
    print(
        f"{'segments':>9} {'read s':>7} {'index s':>8} {'first ms':>9} {'rebuild ms':>10}"
        f" {'points':>7} {'us/point':>9} {'vs paper':>9}"
    )
    for segs, read_s, index_s, cold, whole, n in rows:
        per_point = whole / n * 1e6
        print(
            f"{segs:>9} {read_s:>7.2f} {index_s:>8.2f} {cold * 1e3:>9.2f} {whole * 1e3:>10.2f}"
            f" {n:>7} {per_point:>9.1f} {PAPER_MS_PER_POINT * 1e3 / per_point:>8.0f}x"
        )
    print(
        f"growth from {rows[0][0]} to {rows[-1][0]} segments: first shade {rows[-1][3] / rows[0][3]:.2f}x,"
        f" rebuild {rows[-1][4] / rows[0][4]:.2f}x"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
