"""svgshade: 2D cel shading for SVG line drawings, after Hudon et al. (2018).

The library never imports the command line. Typical use::

    import svgshade
    drawing = svgshade.read_svg("ball.svg")
    shade = svgshade.build_shade(drawing, svgshade.Sun(135, 40), seed=(120, 80))
    svgshade.write_svg(drawing, [shade], "ball-shaded.svg")

The names below are imported on first use (PEP 562), so ``import svgshade``
itself is instant: the command line answers ``--version`` without loading
numpy, shapely or svgelements.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Each public name and the module that defines it.
_EXPORTS = {
    "Analysis": "geometry.analysis",
    "Area": "geometry.areas",
    "Bounds": "geometry.areas",
    "Drawing": "drawing",
    "InputError": "errors",
    "Light": "light",
    "Paint": "paint",
    "PointLight": "light",
    "SeedError": "errors",
    "Shade": "shading.engine",
    "Shadow": "shading.shadow",
    "Shape": "drawing",
    "Sun": "light",
    "build_shade": "shading.engine",
    "build_shadow": "shading.shadow",
    "read_svg": "io.reader",
    "shaded_document": "io.writer",
    "sweep": "apps.variations",
    "Variation": "apps.variations",
    "write_svg": "io.writer",
}

__all__ = [  # noqa: RUF022 (sorted, with the version last)
    "Analysis",
    "Area",
    "Bounds",
    "Drawing",
    "InputError",
    "Light",
    "Paint",
    "PointLight",
    "SeedError",
    "Shade",
    "Shadow",
    "Shape",
    "Sun",
    "build_shade",
    "build_shadow",
    "read_svg",
    "shaded_document",
    "sweep",
    "Variation",
    "write_svg",
    "__version__",
]

if TYPE_CHECKING:
    from .apps.variations import Variation as Variation
    from .apps.variations import sweep as sweep
    from .drawing import Drawing as Drawing
    from .drawing import Shape as Shape
    from .errors import InputError as InputError
    from .errors import SeedError as SeedError
    from .geometry.analysis import Analysis as Analysis
    from .geometry.areas import Area as Area
    from .geometry.areas import Bounds as Bounds
    from .io.reader import read_svg as read_svg
    from .io.writer import shaded_document as shaded_document
    from .io.writer import write_svg as write_svg
    from .light import Light as Light
    from .light import PointLight as PointLight
    from .light import Sun as Sun
    from .paint import Paint as Paint
    from .shading.engine import Shade as Shade
    from .shading.engine import build_shade as build_shade
    from .shading.shadow import Shadow as Shadow
    from .shading.shadow import build_shadow as build_shadow


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'svgshade' has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
