"""The surface construction (issue 23): a form's first shade, a relight, ten relights, a frame.

- The first shade of a form on a 2,000-vertex outline, its surface included (the area is
  made anew each run, so its form is inflated each run). The aim: at most 25 ms.
- A relight of a built form: a new sun on the same area, which only re-thresholds the kept
  normals. The aim: at least 100 times the paper's 148 ms a shade (at most 1.48 ms).
- Ten shades relit, each on its own 400-vertex outline, in one process, each given as path
  data for the page as the studio's view does. The aim: at most 5 ms.
- A relight of the same form with every tone on (a second shadow and a highlight, issue 26):
  the aim is at most twice the plain relight. Given three ways: the cheapest toned relight
  over the cheapest plain one (nine suns each), each sun's toned over its plain, and all nine
  toned together over all nine plain (what a sweep of the light costs); and the same over the
  areas of real drawings (the first listed of each Streamline and Twemoji drawing in fixtures/,
  tens to hundreds of vertices each), where the fixed cost of each contour and clip weighs more.
- A frame of the bundled animation (``svgshade demo``'s job, 12 frames, its clicks carried
  through them), per construction: the surface must cost no more than the chords.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_surface``.
"""

from __future__ import annotations

import dataclasses
import shutil
import sys
import tempfile
from collections.abc import Callable
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Any

from shapely.geometry import Polygon

import svgshade
from svgshade.animation.animate import run_job
from svgshade.animation.job import load_job
from svgshade.constructions import Construction
from svgshade.geometry.areas import Area, make_area
from svgshade.geometry.catalog import list_areas
from svgshade.io.writer import outline_path_data
from svgshade.shading.engine import shade_in_area
from svgshade.shading.tones import ToneSet

from .common import ROOT, best_of, best_of_each, lobed_ring, machine, main_of, measured_on

SIZES = {"smoke": 1, "full": 9}  # runs of each, the best kept
FRAMES = {"smoke": 2, "full": 12}  # of the bundled animation (all of its 12)
REAL = {"smoke": 1, "full": 6}  # areas of each real drawing, the first listed
REAL_DRAWINGS = ("fixtures/streamline", "fixtures/twemoji")
AIM_FIRST_MS = 25.0
AIM_RELIGHT_MS = 1.48  # the paper's 148 ms, a hundred times over
AIM_TEN_MS = 5.0
AIM_TONES = 2.0  # a relight with every tone, over a plain one
PAPER_MS = 148.0


def lobed(vertices: int, cx: float = 0.0, cy: float = 0.0, radius: float = 45.0) -> Polygon:
    """A five-lobed blob of ``vertices`` points (bench_studio's shape)."""
    return Polygon(lobed_ring(vertices, cx, cy, radius))


def _frame_times(frames: int, repeat: int) -> tuple[dict[str, float], int]:
    """Seconds a frame of the bundled job's first ``frames``, carried whole, by
    construction; and how many frames were carried."""
    with tempfile.TemporaryDirectory() as tmp:
        bounce = Path(tmp) / "bounce"
        shutil.copytree(str(resources.files("svgshade.data") / "bounce"), bounce)
        for extra in sorted((bounce / "frames").glob("*.svg"))[frames:]:
            extra.unlink()
        job = load_job(bounce / "job.yaml")
        frames = len(job.frames)  # the animation may have fewer
        methods: tuple[Construction, ...] = ("surface", "chords")
        runs: dict[str, Callable[[], Any]] = {}
        for construction in methods:
            shades = tuple(s.model_copy(update={"construction": construction}) for s in job.shades)
            this = dataclasses.replace(job, shades=shades, output=Path(tmp) / f"out-{construction}")
            runs[construction] = partial(run_job, this)
        found = best_of_each(runs, repeat)
    return {construction: seconds / frames for construction, seconds in found.items()}, frames


def _real_areas(per_drawing: int) -> list[Area]:
    """The first ``per_drawing`` listed areas of each real drawing of :data:`REAL_DRAWINGS`."""
    found = []
    for folder in REAL_DRAWINGS:
        for path in sorted((ROOT / folder).glob("*.svg")):
            analysis = svgshade.Analysis(svgshade.read_svg(path))
            inkmap = analysis.inkmap()
            found += [inkmap.area_at(entry.point) for entry in list_areas(analysis)[:per_drawing]]
    return found


def _real_ratios(areas: list[Area], light: svgshade.Sun, tones: ToneSet, repeat: int) -> list[tuple[float, float]]:
    """Each area's (plain, toned) relight under ``light``, seconds, each built first."""
    found = []
    for area in areas:
        shade_in_area(area, light, tones=tones)
        found.append(
            (
                best_of(partial(shade_in_area, area, light), repeat),
                best_of(partial(shade_in_area, area, light, tones=tones), repeat),
            )
        )
    return found


def measure(size: str) -> dict[str, Any]:
    repeat = SIZES[size]
    # The frames first, in a process that has done nothing else yet, as `svgshade run` does.
    frame_s, frames = _frame_times(FRAMES[size], repeat)
    sun, other = svgshade.Sun(100, 35), svgshade.Sun(230, 50)
    outline = lobed(2000, radius=420)

    def first_shade() -> svgshade.Shade:
        return shade_in_area(make_area((0.0, 0.0), outline), sun)

    first = best_of(first_shade, repeat)
    area = make_area((0.0, 0.0), outline)
    shade_in_area(area, sun)
    suns = [svgshade.Sun(azimuth, 40) for azimuth in range(0, 360, 10)]
    every_tone = ToneSet.of("shadow,shadow2,highlight")
    shade_in_area(area, sun, tones=every_tone)
    # Each light plain and toned in turn, so that both see the machine alike.
    plain_each, toned_each = [], []
    for s in suns[::4]:
        plain_each.append(best_of(partial(shade_in_area, area, s), repeat))
        toned_each.append(best_of(partial(shade_in_area, area, s, tones=every_tone), repeat))
    relight, toned = min(plain_each), min(toned_each)
    ten = [make_area((110.0 * i, 0.0), lobed(400, 110.0 * i)) for i in range(10)]
    for a in ten:
        shade_in_area(a, sun)

    def relight_ten() -> list[str]:
        return [outline_path_data(shade_in_area(a, other).geometry) for a in ten]

    real = _real_ratios(_real_areas(REAL[size]), svgshade.Sun(120, 40), every_tone, repeat)
    return {
        "machine": machine(),
        "repeat": repeat,
        "real_plain_s": [p for p, _ in real],
        "real_toned_s": [t for _, t in real],
        "first_s": first,
        "relight_s": relight,
        "toned_s": toned,
        "toned_ratios": [t / p for t, p in zip(toned_each, plain_each, strict=True)],  # light by light
        "toned_over_plain": sum(toned_each) / sum(plain_each),  # over every light together
        "ten_s": best_of(relight_ten, repeat),
        "frame_s": frame_s,
        "frames": frames,
    }


def table(result: dict[str, Any]) -> str:
    """The Speed page's table of the surface construction's costs against its aims."""
    first, relight, ten, toned = (result[k] * 1e3 for k in ("first_s", "relight_s", "ten_s", "toned_s"))
    frame = {k: v * 1e3 for k, v in result["frame_s"].items()}
    ratios, over = result["toned_ratios"], result["toned_over_plain"]
    return "\n".join(
        [
            measured_on(result),
            "",
            "| what | time | aim |",
            "| --- | ---: | ---: |",
            f"| first shade of a form, surface included (2,000 vertices) | {first:.1f} ms | <= {AIM_FIRST_MS:g} ms |",
            f"| relight of a built form (2,000 vertices) | {relight:.2f} ms ({PAPER_MS / relight:.0f}x the paper's"
            f" {PAPER_MS:g} ms) | <= {AIM_RELIGHT_MS:g} ms |",
            f"| ten shades relit, 400 vertices each, as path data | {ten:.1f} ms | <= {AIM_TEN_MS:g} ms |",
            f"| relight with every tone on (2,000 vertices) | {toned:.2f} ms ({toned / relight:.1f}x the plain"
            f" relight; under the same light {min(ratios):.1f}-{max(ratios):.1f}x, {over:.1f}x over the"
            f" {len(ratios)} lights) | <= {AIM_TONES:g}x |",
            _real_row(result),
            f"| a frame of the bundled animation ({result['frames']} frames), surface | {frame['surface']:.1f} ms"
            f" | <= chords |",
            f"| the same, chords | {frame['chords']:.1f} ms | |",
        ]
    )


def _real_row(result: dict[str, Any]) -> str:
    """The table's row of the toned relight over real drawings' areas ("not measured" for results
    stored before it was measured)."""
    plain, toned = result.get("real_plain_s", []), result.get("real_toned_s", [])
    if not plain:
        return f"| relight with every tone on, real drawings' areas | not measured | <= {AIM_TONES:g}x |"
    each = [t / p for t, p in zip(toned, plain, strict=True)]
    return (
        f"| relight with every tone on, {len(plain)} areas of real drawings ({min(plain) * 1e3:.2f}-"
        f"{max(plain) * 1e3:.2f} ms plain) | {sum(toned) / sum(plain):.1f}x the plain relights together; "
        f"{min(each):.1f}-{max(each):.1f}x area by area | <= {AIM_TONES:g}x |"
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
