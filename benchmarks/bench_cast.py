"""Cast shadows from the stacking order: what they add to a frame of ten shaded forms.

Ten stroked discs of different sizes, each drawn over the one before and touching it, on a
backdrop: eleven shaded forms, ten of them in front of another. For a new frame (its forms'
heights found anew) and for a relight (the heights kept), the time the cast shadows add to
the shades themselves, which are built first and not counted.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_cast``.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import svgshade
from svgshade.shading.cast import CastSettings, with_cast_shadows

from .common import best_of, machine, main_of, measured_on

REPEAT = {"smoke": 1, "full": 7}
FORMS = 10
SUNS = (svgshade.Sun(90, 40), svgshade.Sun(120, 35))


def drawing_text(forms: int = FORMS) -> str:
    """A backdrop and ``forms`` discs, each drawn over and touching the one before."""
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 800 400" width="800" height="400">']
    parts.append('<rect x="10" y="10" width="780" height="380" fill="#88aacc" stroke="#000" stroke-width="2"/>')
    for i in range(forms):
        r = 30 + 6 * (i % 4)
        centre = f'cx="{80 + 60 * i}" cy="{200 + 40 * (i % 2)}"'
        parts.append(f'<circle {centre} r="{r}" fill="#ffcc88" stroke="#000" stroke-width="2"/>')
    parts.append("</svg>")
    return "\n".join(parts)


def _clicks(forms: int = FORMS) -> list[tuple[float, float]]:
    return [(30.0, 30.0), *((80.0 + 60 * i + 12, 200.0 + 40 * (i % 2)) for i in range(forms))]


def measure(size: str) -> dict[str, Any]:
    repeat = REPEAT[size]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "discs.svg"
        path.write_text(drawing_text())

        def shades(light: svgshade.Sun) -> list[svgshade.Shade]:
            analysis = svgshade.Analysis(svgshade.read_svg(path))  # a new frame: new forms
            return [svgshade.build_shade(analysis, light, p, name=f"f{i}") for i, p in enumerate(_clicks())]

        def new_frame() -> float:
            built = shades(SUNS[0])
            start = time.perf_counter()
            with_cast_shadows(built, CastSettings())
            return time.perf_counter() - start

        frame_s = min(new_frame() for _ in range(repeat))
        kept = shades(SUNS[0])
        with_cast_shadows(kept, CastSettings())  # the forms' heights found
        relit = [_relit(s, SUNS[1]) for s in kept]
        relight_s = best_of(lambda: with_cast_shadows(relit, CastSettings()), repeat)
        casts = sum(1 for a, b in zip(kept, with_cast_shadows(kept, CastSettings()), strict=True) if a is not b)
    return {"machine": machine(), "repeat": repeat, "forms": FORMS, "frame_s": frame_s, "relight_s": relight_s,
            "receivers": casts}  # fmt: skip


def _relit(shade: svgshade.Shade, light: svgshade.Sun) -> svgshade.Shade:
    """``shade`` under another light, on the same area (the same form and its heights)."""
    from svgshade.shading.engine import shade_in_area

    return shade_in_area(shade.area, light, name=shade.name)


def table(result: dict[str, Any]) -> str:
    """The Speed page's table of what cast shadows add to a frame."""
    return "\n".join(
        [
            measured_on(result),
            "",
            f"| {result['forms']} forms in front of another | added to a frame | receivers |",
            "| --- | ---: | ---: |",
            f"| a new frame (heights found) | {result['frame_s'] * 1e3:.1f} ms | {result['receivers']} |",
            f"| a relight (heights kept) | {result['relight_s'] * 1e3:.1f} ms | {result['receivers']} |",
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
