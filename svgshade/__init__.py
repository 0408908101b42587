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
    "write_svg": "writer",
}

__all__ = [*sorted(_EXPORTS), "__version__"]

if TYPE_CHECKING:
    from .areas import Area
    from .drawing import Drawing, Shape
    from .engine import Shade, build_shade
    from .errors import InputError, SeedError
    from .light import Light, PointLight, Sun
    from .paint import Paint
    from .reader import read_svg
    from .shadow import Shadow, build_shadow
    from .writer import shaded_document, write_svg


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'svgshade' has no attribute {name!r}")
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
