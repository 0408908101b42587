"""svgshade: 2D cel shading for SVG line drawings, after Hudon et al. (2018).

The library never imports the command line. Typical use::

    import svgshade
    drawing = svgshade.read_svg("ball.svg")
    shade = svgshade.build_shade(drawing, svgshade.Sun(135, 40), seed=(120, 80))
    svgshade.write_svg(drawing, [shade], "ball-shaded.svg")
"""

from .drawing import Drawing, Shape
from .engine import Shade, build_shade
from .errors import InputError, SeedError
from .geometry import Area
from .light import Light, PointLight, Sun
from .reader import read_svg
from .shadow import Shadow, build_shadow
from .writer import Paint, shaded_document, write_svg

__version__ = "0.1.0"

__all__ = [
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
    "write_svg",
    "__version__",
]
