"""Tracking one frame pair: 100 areas, 10 of them carrying shades, matched into the next frame.

Frame n is a sprite of 100 stroked blobs in six paints (so every paint has many
look-alikes); frame n+1 is the same sprite trimmed anew (every blob moved by one offset)
and posed a little (each blob drifts and squashes). Timed: the areas of the new frame
(its area list, as ``svgshade areas`` finds it, with neighbours), the overall motion,
and the joint matching of the 10 sources. This is what a frame costs when the paper's
width test rejects every candidate; a frame the paper's test carries costs none of it.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_track``.
"""

from __future__ import annotations

import math
import random
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import shapely

import svgshade
from svgshade.animation.correspond import FrameAreas, Source, frame_shift, match

from .common import best_of, machine, main_of, measured_on

SIZES = {"smoke": (25, 5), "full": (100, 10)}
REPEAT = {"smoke": 1, "full": 5}
PAINTS = ("#e85d4a", "#4a86c0", "#f2c14e", "#6bbf59", "#b07cc6", "#f29e4c")
#: The sprite's offset in frame n+1 (a new trim) and how far each blob drifts.
TRIM = (-23.0, 11.0)
DRIFT = 4.0


def sprite(count: int, posed: bool) -> tuple[str, list[tuple[float, float]]]:
    """The frame's SVG and each blob's centre: ``count`` blobs on a jittered grid."""
    rng = random.Random(5)
    side = math.ceil(math.sqrt(count))
    pose = random.Random(9)
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1000 1000" width="1000" height="1000">']
    centres = []
    for i in range(count):
        cx = 60 + (i % side) * 880 / max(side - 1, 1) + rng.uniform(-8, 8)
        cy = 60 + (i // side) * 880 / max(side - 1, 1) + rng.uniform(-8, 8)
        rx, ry = rng.uniform(22, 34), rng.uniform(22, 34)
        if posed:
            cx += TRIM[0] + pose.uniform(-DRIFT, DRIFT)
            cy += TRIM[1] + pose.uniform(-DRIFT, DRIFT)
            squash = pose.uniform(0.9, 1.1)
            rx, ry = rx * squash, ry / squash
        centres.append((cx, cy))
        paint = PAINTS[i % len(PAINTS)]
        parts.append(
            f'<ellipse cx="{cx:.2f}" cy="{cy:.2f}" rx="{rx:.2f}" ry="{ry:.2f}" fill="{paint}" '
            'stroke="#222" stroke-width="3"/>'
        )
    parts.append("</svg>")
    return "\n".join(parts), centres


def measure(size: str) -> dict[str, Any]:
    count, shades = SIZES[size]
    repeat = REPEAT[size]
    with tempfile.TemporaryDirectory() as tmp:
        paths = [Path(tmp) / "n.svg", Path(tmp) / "n1.svg"]
        (text_n, centres), (text_n1, moved) = sprite(count, False), sprite(count, True)
        paths[0].write_text(text_n)
        paths[1].write_text(text_n1)
        before = FrameAreas.build(svgshade.Analysis(svgshade.read_svg(paths[0])))
        after_drawing = svgshade.read_svg(paths[1])
        picked = list(range(0, count, count // shades))[:shades]
        sources = [Source(area) for area in (before.at(centres[i]) for i in picked) if area is not None]

        def areas() -> FrameAreas:
            return FrameAreas.build(svgshade.Analysis(after_drawing))  # nothing found yet

        areas_s = best_of(areas, repeat)
        after = areas()
        shift_s = best_of(lambda: frame_shift(before, after), repeat)
        shift = frame_shift(before, after)
        match_s = best_of(lambda: match(sources, after, shift), repeat)
        found = match(sources, after, shift)
        start = time.perf_counter()
        areas()
        frame_shift(before, after)
        match(sources, after, shift)
        whole = time.perf_counter() - start
        right = sum(
            m.area is not None and m.area.polygon.contains(shapely.Point(*moved[i]))
            for m, i in zip(found, picked, strict=True)
        )
    return {
        "machine": machine(),
        "repeat": repeat,
        "areas": len(after.areas),
        "shades": len(sources),
        "right": right,
        "shift": shift,
        "areas_s": areas_s,
        "shift_s": shift_s,
        "match_s": match_s,
        "whole_s": whole,
    }


def table(result: dict[str, Any]) -> str:
    """The Speed page's lines on tracking's speed."""
    return "\n".join(
        [
            measured_on(result),
            "",
            "| areas | shades | matched right | areas of the new frame | overall motion | joint matching "
            "| a frame pair |",
            "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
            f"| {result['areas']} | {result['shades']} | {result['right']} of {result['shades']} "
            f"| {result['areas_s'] * 1e3:.0f} ms | {result['shift_s'] * 1e3:.1f} ms "
            f"| {result['match_s'] * 1e3:.1f} ms | {result['whole_s'] * 1e3:.0f} ms |",
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
