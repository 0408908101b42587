"""The visible map (painter's order) and area look-ups on flat art and on a large drawing.

* A flat-art character of about 200 stacked shapes: a dark silhouette, a body, a head
  and four limbs in colour on it, eyes, and spots (details) on the body: how long the
  visible map takes, a first click on the body (finding its area, details and all) and
  a rebuild under a new light.
* The 81k-segment drawing of the shade benchmark: its visible map, and a click on its
  background, refused (the first one draws the raster of obstacles).
* A mosaic of tiles each in a paint of its own, as a tracer writes a bitmap (a vectorised
  logo of 3,683 shapes had 1,978 paints): its visible map, and every area listed
  (``svgshade areas``), which must not ask each paint about every fill.
* The same mosaic's grid in three paints under translucent glazes (as Inkscape's own
  tiling examples are drawn): every area listed, each glaze cutting only the pieces of
  paint it crosses.
* A target of nested stroked rings (tree rings, contour lines): a click in the innermost,
  visible map included, at :data:`RINGS` rings. The aim: 16 times the rings cost at most
  32 times as much (near-linear).

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_visible``.
"""

from __future__ import annotations

import math
import random
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import svgshade
from svgshade.errors import SeedError
from svgshade.geometry.areas import InkMap
from svgshade.geometry.catalog import list_areas

from . import bench_shade
from .common import best_of, best_of_each, machine, main_of, measured_on

SIZES = {"smoke": (40, 2_000), "full": (200, 100_000)}
BLOBS = {"smoke": 50, "full": 5200}
MOSAIC = {"smoke": 6, "full": 60}  # tiles a side
GLAZED = {"smoke": (6, 6), "full": (40, 160)}  # tiles a side, translucent glazes
RINGS = {"smoke": (10, 40), "full": (100, 1600)}
AIM_RINGS_RATIO = 32.0
REPEAT = {"smoke": 1, "full": 5}
LIGHTS = (svgshade.Sun(135, 40), svgshade.Sun(60, 30))
BODY = (200.0, 260.0)


def character(shapes: int) -> str:
    """A flat-art character of about ``shapes`` shapes, no strokes, in a 400-unit box."""
    rng = random.Random(7)
    parts = [
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 400 400" width="400" height="400">',
        '<ellipse cx="200" cy="260" rx="98" ry="118" fill="#2b2b3a"/>',  # the silhouette under it all
        '<circle cx="200" cy="120" r="82" fill="#2b2b3a"/>',
    ]
    for x, y, a in ((110, 250, -30), (290, 250, 30), (160, 370, 0), (240, 370, 0)):  # limbs
        parts.append(f'<ellipse cx="{x}" cy="{y}" rx="22" ry="50" fill="#e0b89a" transform="rotate({a} {x} {y})"/>')
    parts.append('<ellipse cx="200" cy="260" rx="90" ry="110" fill="#7fb8e6"/>')  # the body
    parts.append('<circle cx="200" cy="120" r="74" fill="#e0b89a"/>')  # the head
    parts.append('<circle cx="175" cy="110" r="9" fill="#fff"/><circle cx="225" cy="110" r="9" fill="#fff"/>')
    # Spots on the body, apart from each other and from the click: its details.
    spots = max(shapes - 11, 0)
    step = 9.0
    sites = [
        (200 + step * i + rng.uniform(-2, 2), 260 + step * j + rng.uniform(-2, 2))
        for j in range(-11, 12)
        for i in range(-9, 10)
        if ((i * step) / 78) ** 2 + ((j * step) / 98) ** 2 < 1 and abs(i) + abs(j) > 1
    ]
    for sx, sy in rng.sample(sites, min(spots, len(sites))):
        parts.append(f'<circle cx="{sx:.1f}" cy="{sy:.1f}" r="{rng.uniform(1.5, 3):.1f}" fill="#4a86c0"/>')
    parts.append("</svg>")
    return "\n".join(parts)


def _flat_art(path: Path, repeat: int) -> dict[str, float]:
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)

    def visible_map() -> InkMap:
        analysis.forget_inkmaps()
        return analysis.inkmap()

    build = best_of(visible_map, repeat)
    inkmap = visible_map()

    def first_click() -> svgshade.Shade:
        inkmap.areas_found.clear()
        return svgshade.build_shade(analysis, LIGHTS[0], BODY)

    first = best_of(first_click, repeat)
    shade = first_click()
    rebuild = best_of(lambda: svgshade.build_shade(analysis, LIGHTS[1], BODY), repeat)
    return {
        "shapes": len(drawing.shapes),
        "details": len(shade.area.details),
        "visible_map_s": build,
        "first_s": first,
        "rebuild_s": rebuild,
    }


def _large(path: Path, repeat: int) -> dict[str, float]:
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)
    start = time.perf_counter()
    inkmap = analysis.inkmap()
    build = time.perf_counter() - start

    def background() -> None:
        try:
            inkmap.area_at((1000.7, 1000.3))  # between the small circles
        except SeedError:
            return
        raise AssertionError("a background click was not refused")

    start = time.perf_counter()
    background()
    first = time.perf_counter() - start
    return {
        "segments": drawing.segment_count,
        "bytes": path.stat().st_size,
        "visible_map_s": build,
        "background_first_s": first,
        "background_s": best_of(background, repeat),
    }


def blobs(count: int) -> str:
    """About 3 MB of ``count`` filled, stroked 17-sided blobs with long coordinates (88k
    segments at 5200): a large drawing as an exporter writes one."""
    rng = random.Random(3)
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 4000 4000" width="4000" height="4000">']
    for _ in range(count):
        cx, cy = rng.uniform(50, 3950), rng.uniform(50, 3950)
        ring = [
            (cx + 12 * math.cos(t) * rng.uniform(0.8, 1.2), cy + 12 * math.sin(t) * rng.uniform(0.8, 1.2))
            for t in (i * 2 * math.pi / 17 for i in range(17))
        ]
        d = "M" + " L".join(f"{x:.9f},{y:.9f}" for x, y in ring) + " Z"
        parts.append(f'<path d="{d}" fill="#{rng.randrange(16**6):06x}" stroke="#000000" stroke-width="1.5"/>')
    parts.append("</svg>")
    return "\n".join(parts)


def _exported(path: Path) -> dict[str, float]:
    """Read, visible map and a first background click (the raster, then the canvas's pieces)."""
    start = time.perf_counter()
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)
    read = time.perf_counter() - start
    start = time.perf_counter()
    inkmap = analysis.inkmap()
    build = time.perf_counter() - start
    start = time.perf_counter()
    try:
        inkmap.area_at((2000.3, 2000.7))
    except SeedError:
        pass
    else:
        raise AssertionError("a background click was not refused")
    return {
        "segments": drawing.segment_count,
        "bytes": path.stat().st_size,
        "read_s": read,
        "visible_map_s": build,
        "background_first_s": time.perf_counter() - start,
    }


def mosaic(side: int) -> str:
    """``side`` x ``side`` square tiles, slightly jittered, each filled with a paint of its own."""
    rng = random.Random(5)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {side * 10} {side * 10}">']
    for row in range(side):
        for column in range(side):
            x, y = column * 10 + rng.uniform(-0.5, 0.5), row * 10 + rng.uniform(-0.5, 0.5)
            parts.append(f'<rect x="{x:.2f}" y="{y:.2f}" width="11" height="11" fill="#{rng.randrange(16**6):06x}"/>')
    parts.append("</svg>")
    return "\n".join(parts)


def glazed(side: int, glazes: int) -> str:
    """``side`` x ``side`` square tiles in three paints, under ``glazes`` translucent
    rectangles about three tiles a side."""
    rng = random.Random(7)
    paints = ("#d9a441", "#3f6e8c", "#a33b2f")
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {side * 10} {side * 10}">']
    parts += [
        f'<rect x="{column * 10}" y="{row * 10}" width="10" height="10" fill="{paints[(row + column) % 3]}"/>'
        for row in range(side)
        for column in range(side)
    ]
    for _ in range(glazes):
        x, y = rng.uniform(0, side * 10 - 30), rng.uniform(0, side * 10 - 30)
        w, h = rng.uniform(20, 40), rng.uniform(20, 40)
        parts.append(
            f'<rect x="{x:.2f}" y="{y:.2f}" width="{w:.2f}" height="{h:.2f}" fill="#fff" fill-opacity="0.35"/>'
        )
    parts.append("</svg>")
    return "\n".join(parts)


def _mosaic(path: Path) -> dict[str, float]:
    drawing = svgshade.read_svg(path)
    analysis = svgshade.Analysis(drawing)
    start = time.perf_counter()
    analysis.inkmap()
    build = time.perf_counter() - start
    start = time.perf_counter()
    listed = len(list_areas(analysis))
    return {
        "shapes": len(drawing.shapes),
        "visible_map_s": build,
        "list_s": time.perf_counter() - start,
        "listed": listed,
    }


def target(rings: int) -> str:
    """``rings`` concentric stroked circles, 1.2 units apart, drawn largest first."""
    circles = "".join(
        f'<circle cx="2000" cy="2000" r="{10 + 1.2 * i:.2f}" fill="none" stroke="#000" stroke-width="0.4"/>'
        for i in reversed(range(rings))
    )
    return f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 4000 4000">{circles}</svg>'


def _click_innermost(drawing: svgshade.Drawing) -> None:
    svgshade.build_shade(svgshade.Analysis(drawing), LIGHTS[0], (2000.0, 2000.0))


def _rings(folder: Path, counts: tuple[int, int], repeat: int) -> dict[str, float]:
    """Seconds for a first click in the innermost ring (the visible map built), by count:
    the best of ``repeat`` clicks, each on the drawing analysed anew, the counts' clicks
    interleaved (so that a slow spell of the machine does not fall on one count alone)."""
    clicks: dict[str, Callable[[], None]] = {}
    for count in counts:
        path = folder / f"target-{count}.svg"
        path.write_text(target(count))
        drawing = svgshade.read_svg(path)

        clicks[str(count)] = partial(_click_innermost, drawing)
    return best_of_each(clicks, repeat)


def measure(size: str) -> dict[str, Any]:
    shapes, segments = SIZES[size]
    with tempfile.TemporaryDirectory() as tmp:
        flat, large = Path(tmp) / "character.svg", Path(tmp) / "large.svg"
        flat.write_text(character(shapes))
        large.write_text(bench_shade.drawing_text(segments))
        exported, tiles = Path(tmp) / "exported.svg", Path(tmp) / "mosaic.svg"
        exported.write_text(blobs(BLOBS[size]))
        tiles.write_text(mosaic(MOSAIC[size]))
        glazes = Path(tmp) / "glazed.svg"
        glazes.write_text(glazed(*GLAZED[size]))
        return {
            "machine": machine(),
            "repeat": REPEAT[size],
            "flat_art": _flat_art(flat, REPEAT[size]),
            "large": _large(large, REPEAT[size]),
            "exported": _exported(exported),
            "mosaic": _mosaic(tiles),
            "glazed": {**_mosaic(glazes), "glazes": GLAZED[size][1]},
            "rings": _rings(Path(tmp), RINGS[size], REPEAT[size]),
        }


def table(result: dict[str, Any]) -> str:
    """The Speed page's lines on the visible map's speed."""
    flat, large, exported, tiles = result["flat_art"], result["large"], result["exported"], result["mosaic"]
    glazes = result["glazed"]
    (few, few_s), (many, many_s) = ((int(k), v) for k, v in result["rings"].items())
    ratio = many_s / few_s
    return "\n".join(
        [
            measured_on(result),
            "",
            "| drawing | visible map | first click (finds the area) | rebuild (a light change) | background click |",
            "| --- | ---: | ---: | ---: | ---: |",
            f"| flat-art character, {flat['shapes']} shapes ({flat['details']} details on the body) "
            f"| {flat['visible_map_s'] * 1e3:.0f} ms | {flat['first_s'] * 1e3:.1f} ms "
            f"| {flat['rebuild_s'] * 1e3:.2f} ms | |",
            f"| {large['segments']:,} segments, {large['bytes'] / 1e6:.1f} MB "
            f"| {large['visible_map_s']:.2f} s | | | {large['background_s'] * 1e3:.0f} ms "
            f"({large['background_first_s'] * 1e3:.0f} ms the first, drawing the raster) |",
            f"| {exported['segments']:,} segments, {exported['bytes'] / 1e6:.1f} MB of overlapping blobs "
            f"| {exported['visible_map_s']:.2f} s | | | {exported['background_first_s']:.2f} s the first "
            f"(reading the file: {exported['read_s']:.2f} s) |",
            "",
            "| drawing | visible map | every area listed (`svgshade areas`) |",
            "| --- | ---: | ---: |",
            f"| mosaic of {tiles['shapes']:,} tiles, a paint each | {tiles['visible_map_s']:.2f} s "
            f"| {tiles['list_s']:.2f} s ({tiles['listed']:,} areas) |",
            f"| {glazes['shapes'] - glazes['glazes']:,} tiles in 3 paints under {glazes['glazes']:,} "
            f"translucent glazes | {glazes['visible_map_s']:.2f} s | {glazes['list_s']:.2f} s "
            f"({glazes['listed']:,} areas) |",
            "",
            "| nested stroked rings | a click in the innermost (visible map included) |",
            "| --- | ---: |",
            f"| {few:,} | {few_s:.2f} s |",
            f"| {many:,} | {many_s:.2f} s: {ratio:.0f}x the {few:,} rings' for {many // few}x the rings "
            f"(aim: at most {AIM_RINGS_RATIO:g}x, {'met' if ratio <= AIM_RINGS_RATIO else 'not met'}) |",
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
