"""Render the README's before/after picture from the demo's real output: ``make docs``."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

from svgshade import demo, read_svg
from svgshade.render import render

HERE = Path(__file__).resolve().parent


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        result = demo.run(tmp)
        before = render(read_svg(result.source).document, 360)
        after = render(read_svg(result.shaded).document, 360)
    gap = np.full((before.shape[0], 24, 4), 255, dtype=np.uint8)
    strip = np.concatenate([before, gap, after], axis=1)
    canvas = Image.new("RGBA", (strip.shape[1], strip.shape[0]), "white")
    canvas.alpha_composite(Image.fromarray(strip))
    canvas.convert("RGB").save(HERE / "demo-before-after.png", optimize=True)
    print(HERE / "demo-before-after.png")


if __name__ == "__main__":
    main()
