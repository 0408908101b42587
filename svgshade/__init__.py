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
    "Area": "areas",
    "Drawing": "drawing",
    "InputError": "errors",
    "Light": "light",
    "Paint": "paint",
    "PointLight": "light",
    "SeedError": "errors",
    "Shade": "engine",
    "Shadow": "shadow",
    "Shape": "drawing",
    "Sun": "light",
    "build_shade": "engine",
    "build_shadow": "shadow",
    "read_svg": "reader",
    "shaded_document": "writer",
    "sweep": "variations",
    "Variation": "variations",
    "write_svg": "writer",
}

__all__ = [  # noqa: RUF022 (sorted, with the version last)
    "Area",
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
    from .areas import Area as Area
    from .drawing import Drawing as Drawing
    from .drawing import Shape as Shape
    from .engine import Shade as Shade
    from .engine import build_shade as build_shade
    from .errors import InputError as InputError
    from .errors import SeedError as SeedError
    from .light import Light as Light
    from .light import PointLight as PointLight
    from .light import Sun as Sun
    from .paint import Paint as Paint
    from .reader import read_svg as read_svg
    from .shadow import Shadow as Shadow
    from .shadow import build_shadow as build_shadow
    from .variations import Variation as Variation
    from .variations import sweep as sweep
    from .writer import shaded_document as shaded_document
    from .writer import write_svg as write_svg


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'svgshade' has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
