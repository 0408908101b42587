"""Whole-area shades on non-convex areas: a relight (a new sun on a known area) of each.

The five areas of issue 10, stroked 2 units in a 400-unit drawing: a U, a crescent, a
bent arm, a five-point star and a ghost with a wavy hem. For each, the time of a shade
under a new sun once its area is known, and how many shade lines it has.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_whole``.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from shapely.geometry import LineString, Point, Polygon, box
from shapely.geometry.base import BaseGeometry

import svgshade
from svgshade.constructions import Construction
from svgshade.light import Light

from . import bench_shade
from .common import best_of, machine, main_of, measured_on

REPEAT = {"smoke": 1, "full": 7}
SUNS = (svgshade.Sun(135, 40), svgshade.Sun(20, 30))


def _star() -> Polygon:
    t = np.arange(10) * math.pi / 5 - math.pi / 2
    r = np.where(np.arange(10) % 2 == 0, 150, 60)
    return Polygon(np.c_[200 + r * np.cos(t), 200 + r * np.sin(t)])


def _ghost() -> BaseGeometry:
    top = Point(200, 170).buffer(110, quad_segs=32).intersection(box(0, 0, 400, 170))
    x = np.linspace(310, 90, 200)
    hem = np.c_[x, 300 + 14 * np.sin((x - 90) / 220 * 6 * math.pi)]
    return top.union(Polygon(np.r_[[[90, 170], [310, 170]], hem]))


#: The non-convex areas of issue 10 (the tests use them too).
SHAPES: dict[str, BaseGeometry] = {
    "U": box(100, 100, 300, 320).difference(box(160, 90, 240, 260)),
    "crescent": Point(200, 200).buffer(120, quad_segs=48).difference(Point(250, 170).buffer(110, quad_segs=48)),
    "bent arm": LineString([(80, 120), (220, 120), (300, 300)]).buffer(35, quad_segs=16),
    "star": _star(),
    "ghost": _ghost(),
}


def outline_svg(polygon: BaseGeometry) -> str:
    """The area's outline as a 2-unit stroke."""
    assert isinstance(polygon, Polygon)
    d = "M" + " L".join(f"{x:.3f},{y:.3f}" for x, y in polygon.exterior.coords[:-1]) + " Z"
    return f'<path d="{d}" fill="none" stroke="#000" stroke-width="2"/>'


def measure(size: str) -> dict[str, Any]:
    rows = [_relight(name, shape, REPEAT[size]) for name, shape in SHAPES.items()]
    return {"machine": machine(), "repeat": REPEAT[size], "rows": rows, "against_walk": _against_walk(REPEAT[size])}


def _against_walk(repeat: int) -> dict[str, float]:
    """Relights of the shade benchmark's ellipse, whole-area and walked, under a sun and a lamp."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "ellipse.svg"
        path.write_text(bench_shade.drawing_text(2_000))
        drawing = svgshade.read_svg(path)
        analysis = svgshade.Analysis(drawing)
    x, y = drawing.viewbox[2] / 2, drawing.viewbox[3] / 2
    times = {}
    lights: tuple[tuple[str, Light], ...] = (
        ("sun", bench_shade.LIGHT),
        ("lamp", svgshade.PointLight(x + 300, y - 600, 500)),
    )
    for light_name, light in lights:
        methods: tuple[tuple[str, Construction], ...] = (("surface", "surface"), ("whole", "chords"), ("walk", "walk"))
        for method, construction in methods:

            def relight(light: Light = light, construction: Construction = construction) -> svgshade.Shade:
                return svgshade.build_shade(analysis, light, (x, y), construction=construction)

            relight()  # the area is found once
            times[f"{light_name}_{method}_s"] = best_of(relight, repeat)
    return times


def _relight(name: str, shape: BaseGeometry, repeat: int) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "area.svg"
        path.write_text(
            '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 400 400" width="400" height="400">'
            + outline_svg(shape)
            + "</svg>"
        )
        drawing = svgshade.read_svg(path)
        analysis = svgshade.Analysis(drawing)
    click = shape.buffer(-10).representative_point()
    seed = (click.x, click.y)
    svgshade.build_shade(analysis, SUNS[0], seed)  # the area is found once
    relight = best_of(lambda: svgshade.build_shade(analysis, SUNS[1], seed), repeat)
    return {"name": name, "relight_s": relight, "lines": svgshade.build_shade(analysis, SUNS[1], seed).lines}


def table(result: dict[str, Any]) -> str:
    """The Speed page's table of relights on non-convex areas."""
    lines = [measured_on(result), "", "| area | relight | shade lines |", "| --- | ---: | ---: |"]
    lines += [f"| {r['name']} | {r['relight_s'] * 1e3:.2f} ms | {r['lines']} |" for r in result["rows"]]
    w = result["against_walk"]
    lines += [
        "",
        "A relight of the shade benchmark's ellipse by each construction:",
        "",
        "| light | surface | whole area (chords) | walk |",
        "| --- | ---: | ---: | ---: |",
        f"| sun | {w['sun_surface_s'] * 1e3:.2f} ms | {w['sun_whole_s'] * 1e3:.2f} ms"
        f" | {w['sun_walk_s'] * 1e3:.2f} ms |",
        f"| point light | {w['lamp_surface_s'] * 1e3:.2f} ms | {w['lamp_whole_s'] * 1e3:.2f} ms"
        f" | {w['lamp_walk_s'] * 1e3:.2f} ms |",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
