"""Shade-line speed on drawings of about 2k, 10k and 100k stroke segments.

Each drawing is one big stroked ellipse (the clicked area) amid a field of small
stroked circles on a fixed canvas, so only the amount of other ink changes.
Prints, per size, the time of a whole shade (walk, filter, closing, clipping),
the points per line, and the time per point against the paper's
148 ms for a 56-point line (2.64 ms a point). "first" includes finding the
clicked area (the paint bucket); "rebuild" is a shade in a known area, what a
light change costs; time per point is the rebuild's.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_shade``.
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import svgshade

from .common import best_of, machine, main_of, measured_on

#: The paper's reference: 148 ms for a 56-point line.
PAPER_S_PER_POINT = 0.148 / 56.0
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
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {CANVAS:g} {CANVAS:g}" '
        f'width="{CANVAS:g}" height="{CANVAS:g}">',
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


SIZES = {"smoke": (2_000,), "full": (2_000, 10_000, 100_000)}
REPEAT = {"smoke": 1, "full": 7}


def _row(path: Path, repeat: int) -> dict[str, float]:
    start = time.perf_counter()
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)
    read_s = time.perf_counter() - start
    centre = (drawing.viewbox[2] / 2, drawing.viewbox[3] / 2)
    inkmap = analysis.inkmap()

    def first_shade() -> svgshade.Shade:
        inkmap.areas_found.clear()  # forget the area, so it is found again (the paint bucket)
        return svgshade.build_shade(analysis, LIGHT, centre)

    first = best_of(first_shade, repeat)
    points = len(first_shade().points)
    rebuild = best_of(lambda: svgshade.build_shade(analysis, LIGHT, centre), repeat)  # a light change
    return {
        "segments": drawing.segment_count,
        "read_s": read_s,
        "first_s": first,
        "rebuild_s": rebuild,
        "points": points,
    }


def measure(size: str) -> dict[str, Any]:
    """Read, first-shade and rebuild times for each drawing size."""
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        for target in SIZES[size]:
            path = Path(tmp) / f"bench-{target}.svg"
            path.write_text(drawing_text(target))
            rows.append(_row(path, REPEAT[size]))
    return {"machine": machine(), "repeat": REPEAT[size], "rows": rows}


def table(result: dict[str, Any]) -> str:
    """The Speed page's table of shade-line speed."""
    lines = [
        measured_on(result),
        "",
        "| segments | read | first shade (finds the area) | rebuild (a light change) "
        "| points | per point | vs the paper |",
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for row in result["rows"]:
        per_point = row["rebuild_s"] / row["points"]
        lines.append(
            f"| {row['segments']:,} | {row['read_s']:.2f} s | {row['first_s'] * 1e3:.1f} ms "
            f"| {row['rebuild_s'] * 1e3:.2f} ms | {row['points']} | {per_point * 1e6:.1f} µs "
            f"| {PAPER_S_PER_POINT / per_point:.0f}x faster |"
        )
    rows = result["rows"]
    if len(rows) > 1:
        first, last = rows[0], rows[-1]
        rebuild, find = last["rebuild_s"] / first["rebuild_s"], last["first_s"] / first["first_s"]
        lines += [
            "",
            f"From {first['segments']:,} to {last['segments']:,} segments a rebuild grows "
            f"{rebuild:.2f}x and a first shade {find:.2f}x.",
        ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
