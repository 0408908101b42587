"""Render the README's before/after picture from the demo's real output: ``make docs``."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

from svgshade import read_svg
from svgshade.animation.preview import light_sphere, save_document_or_png, sphere_row
from svgshade.apps import demo
from svgshade.io.render import render
from svgshade.light import Light, PointLight, Sun

DOCS = Path(__file__).resolve().parent.parent / "docs"  # where the README's pictures live


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        result = demo.run(tmp)
        before = render(read_svg(result.source).document, 360)
        after = render(read_svg(result.shaded).document, 360)
    gap = np.full((before.shape[0], 24, 4), 255, dtype=np.uint8)
    strip = np.concatenate([before, gap, after], axis=1)
    canvas = Image.new("RGBA", (strip.shape[1], strip.shape[0]), "white")
    canvas.alpha_composite(Image.fromarray(strip))
    canvas.convert("RGB").save(DOCS / "demo-before-after.png", optimize=True)
    print(DOCS / "demo-before-after.png")
    _tones_picture()
    lights: list[Light] = [Sun(135, 60), Sun(135, 35), Sun(135, 10), Sun(0, 35), PointLight(60, -60, 40)]
    row = sphere_row([light_sphere(light) for light in lights])
    save_document_or_png(row, DOCS / "light-spheres.png", 120 * len(lights))
    print(DOCS / "light-spheres.png")


def _tones_picture() -> None:
    """Twemoji's cat (fixtures/, CC-BY 4.0) shaded with the translucent overlay, beside
    two tones and a highlight in the cat's own tone colours with their trace lines."""
    from svgshade_cli.main import main as cli

    cat = DOCS.parent / "fixtures" / "twemoji" / "1f431.svg"
    with tempfile.TemporaryDirectory() as tmp:
        overlay, toned = Path(tmp) / "overlay.svg", Path(tmp) / "toned.svg"
        common = ["shade", str(cat), "--sun", "135,35", "--seed", "area:1"]
        cli([*common, "-o", str(overlay), "--paint", "overlay"])
        cli([*common, "-o", str(toned), "--tones", "shadow2,highlight", "--trace"])
        images = [render(read_svg(path).document, 300) for path in (overlay, toned)]
    gap = np.full((images[0].shape[0], 24, 4), 255, dtype=np.uint8)
    strip = np.concatenate([images[0], gap, images[1]], axis=1)
    canvas = Image.new("RGBA", (strip.shape[1], strip.shape[0]), "white")
    canvas.alpha_composite(Image.fromarray(strip))
    canvas.convert("RGB").save(DOCS / "tones.png", optimize=True)
    print(DOCS / "tones.png")


if __name__ == "__main__":
    main()
