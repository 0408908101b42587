"""A 100-frame job with 5 shades, against the floor of parsing and writing the same frames.

Each frame holds five balls drifting and squashing a little from frame to
frame, one click each on frame 1. The floor is what lxml alone takes to parse
every frame and write it back; the aim is the whole job within 3 times that.

Run: ``make bench`` (or ``python benchmarks/bench_job.py``).
"""

from __future__ import annotations

import math
import sys
import tempfile
import time
from pathlib import Path

from lxml import etree

from svgshade.animate import run_job
from svgshade.job import load_job

FRAMES = 100
BALLS = 5


def frame_svg(f: int) -> str:
    balls = []
    for b in range(BALLS):
        cx = 80 + 160 * b + 20 * math.sin(f / 9 + b)
        cy = 150 + 30 * math.cos(f / 7 + b)
        s = 1 + 0.02 * math.sin(f / 5 + b)
        balls.append(
            f'<ellipse cx="{cx:.2f}" cy="{cy:.2f}" rx="{50 * s:.2f}" ry="{50 / s:.2f}" fill="#e85d4a" stroke="#222" stroke-width="3"/>'
        )
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="860" height="300" viewBox="0 0 860 300">{"".join(balls)}</svg>'
    )


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "frames").mkdir()
        for f in range(1, FRAMES + 1):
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
            f"    - {{frame: {FRAMES}, sun: {{azimuth: 200, elevation: 30}}}}\nshades:\n{seeds}\n"
        )
        t0 = time.perf_counter()
        (folder / "floor").mkdir()
        for path in sorted((folder / "frames").iterdir()):
            tree = etree.parse(str(path))
            (folder / "floor" / path.name).write_bytes(etree.tostring(tree, xml_declaration=True, encoding="UTF-8"))
        floor = time.perf_counter() - t0
        t0 = time.perf_counter()
        result = run_job(load_job(job_path))
        total = time.perf_counter() - t0
        statuses = [e.status for f in result.frames for e in f.shades]
    print(
        f"frames: {FRAMES}, shades: {BALLS}, propagated: {statuses.count('propagated')}, lost: {statuses.count('lost')}"
    )
    print(f"lxml parse + write floor: {floor * 1e3:.1f} ms ({floor / FRAMES * 1e3:.2f} ms a frame)")
    print(
        f"svgshade run: {total:.2f} s ({total / FRAMES * 1e3:.1f} ms a frame, {total / FRAMES / BALLS * 1e3:.1f} ms a shade)"
    )
    print(f"ratio to the floor: {total / floor:.0f}x (aim: 3x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
