"""Draw the bundled bouncing-ball animation (svgshade/data/bounce/), drawn for this project (CC0).

A ball falls, squashes on the floor and rises again over 12 frames; it
stretches a little while it falls fast. Run once; the frames are committed.
"""

from __future__ import annotations

import math
from pathlib import Path

FOLDER = Path(__file__).resolve().parent.parent / "svgshade" / "data" / "bounce"
FRAMES = 12
BALL_STYLE = 'fill="#e85d4a" stroke="#222" stroke-width="2.5"'


def ball(frame: int) -> tuple[float, float, float]:
    """(cy, rx, ry) of the ball in frame 1..12."""
    u = (frame - (FRAMES + 1) / 2) / ((FRAMES - 1) / 2)
    cy = 70 + 120 * (1 - u * u)
    squash = 0.05 * math.exp(-(((frame - 6.5) / 1.2) ** 2))
    stretch = 0.03 * (math.exp(-(((frame - 3.5) / 1.5) ** 2)) + math.exp(-(((frame - 9.5) / 1.5) ** 2)))
    s = 1 + squash - stretch
    return cy, 40 * s, 40 / s


def frame_svg(frame: int) -> str:
    cy, rx, ry = ball(frame)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- svgshade demo animation, frame {frame} of {FRAMES}: drawn for the svgshade project (CC0). -->
<svg xmlns="http://www.w3.org/2000/svg" width="200" height="260" viewBox="0 0 200 260">
  <ellipse id="ball" cx="100" cy="{cy:.3f}" rx="{rx:.3f}" ry="{ry:.3f}" {BALL_STYLE}/>
  <path id="floor" d="M20,250 H180" stroke="#222" stroke-width="2"/>
</svg>
"""


JOB = """# The bundled demo job: one click on frame 1 shades the whole bounce while the sun sinks.
frames: frames/ball_*.svg
output: out
light:
  keyframes:
    - {frame: 1, sun: {azimuth: 135, elevation: 60}}
    - {frame: 12, sun: {azimuth: 135, elevation: 20}}
shades:
  - name: ball
    seeds:
      - {frame: 1, at: [100, 75]}
    color: "#3a1d2a"
    opacity: 0.45
"""


def main() -> None:
    (FOLDER / "frames").mkdir(parents=True, exist_ok=True)
    for frame in range(1, FRAMES + 1):
        (FOLDER / "frames" / f"ball_{frame:02d}.svg").write_text(frame_svg(frame))
    (FOLDER / "job.yaml").write_text(JOB)
    print(FOLDER)


if __name__ == "__main__":
    main()
