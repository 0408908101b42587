"""A 100-frame job with 5 shades, against the floor of parsing and writing the same frames.

Each frame holds five balls drifting and squashing a little from frame to
frame, one click each on frame 1. The floor is what lxml alone takes to parse
every frame and write it back; the aim is the whole job within 3 times that.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_job``.
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from lxml import etree

from svgshade.animation.animate import run_job
from svgshade.animation.job import load_job
from svgshade.animation.report import Status

from .common import machine, main_of, measured_on

FRAMES = 100
BALLS = 5


def frame_svg(f: int) -> str:
    balls = []
    for b in range(BALLS):
        cx = 80 + 160 * b + 20 * math.sin(f / 9 + b)
        cy = 150 + 30 * math.cos(f / 7 + b)
        s = 1 + 0.02 * math.sin(f / 5 + b)
        balls.append(
            f'<ellipse cx="{cx:.2f}" cy="{cy:.2f}" rx="{50 * s:.2f}" ry="{50 / s:.2f}" '
            'fill="#e85d4a" stroke="#222" stroke-width="3"/>'
        )
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="860" height="300" viewBox="0 0 860 300">{"".join(balls)}</svg>'
    )


SIZES = {"smoke": 6, "full": 100}


def measure(size: str) -> dict[str, Any]:
    """A job of ``SIZES[size]`` frames: its time, the floor's, and what it carried."""
    frames = SIZES[size]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "frames").mkdir()
        for f in range(1, frames + 1):
            (folder / "frames" / f"f_{f:03d}.svg").write_text(frame_svg(f))
        seeds = "\n".join(
            f"  - {{name: ball{b + 1}, seeds: [{{frame: 1, at: [{80 + 160 * b + 20 * math.sin(1 / 9 + b):.2f}, "
            f"{150 + 30 * math.cos(1 / 7 + b):.2f}]}}]}}"
            for b in range(BALLS)
        )
        job_path = folder / "job.yaml"
        job_path.write_text(
            "frames: frames/f_*.svg\noutput: out\nlight:\n  keyframes:\n"
            "    - {frame: 1, sun: {azimuth: 135, elevation: 60}}\n"
            # The light reaches its last keyframe at the full run's last frame, so every size
            # moves it as fast a frame.
            f"    - {{frame: {SIZES['full']}, sun: {{azimuth: 200, elevation: 30}}}}\nshades:\n{seeds}\n"
        )
        start = time.perf_counter()
        (folder / "floor").mkdir()
        for path in sorted((folder / "frames").iterdir()):
            tree = etree.parse(str(path))
            (folder / "floor" / path.name).write_bytes(etree.tostring(tree, xml_declaration=True, encoding="UTF-8"))
        floor = time.perf_counter() - start
        start = time.perf_counter()
        result = run_job(load_job(job_path))
        total = time.perf_counter() - start
        statuses = [e.status for f in result.frames for e in f.shades]
    return {
        "machine": machine(),
        "frames": frames,
        "shades": BALLS,
        "propagated": statuses.count(Status.PROPAGATED),
        "lost": statuses.count(Status.LOST),
        "floor_s": floor,
        "run_s": total,
    }


def table(result: dict[str, Any]) -> str:
    """The Speed page's lines on the job's speed."""
    frames, shades = result["frames"], result["shades"]
    per_frame = result["run_s"] / frames
    floor_per_frame = result["floor_s"] / frames
    return "\n".join(
        [
            measured_on(result),
            "",
            "| frames | shades | propagated | lost | run | a frame | a shade | lxml floor a frame | run / floor |",
            "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
            f"| {frames} | {shades} | {result['propagated']} | {result['lost']} | {result['run_s']:.2f} s "
            f"| {per_frame * 1e3:.1f} ms | {per_frame / shades * 1e3:.1f} ms | {floor_per_frame * 1e3:.2f} ms "
            f"| {result['run_s'] / result['floor_s']:.0f}x |",
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
