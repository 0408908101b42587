"""How svgshade paints what it builds: a colour and an opacity per shade or shadow."""

from __future__ import annotations

import re
from dataclasses import dataclass

from .errors import InputError

#: A ``#rrggbb`` colour.
HEX_COLOUR = re.compile(r"#[0-9a-fA-F]{6}")  # always fullmatch: "$" would match before a newline


@dataclass(frozen=True)
class Paint:
    """How a shade is filled: a ``#rrggbb`` colour and an opacity in 0..1."""

    color: str = "#1d1a3a"
    opacity: float = 0.4

    def __post_init__(self) -> None:
        if not HEX_COLOUR.fullmatch(self.color):
            raise InputError(f"a colour is '#rrggbb', got {self.color!r}")
        if not (isinstance(self.opacity, int | float) and 0.0 <= self.opacity <= 1.0):
            raise InputError(f"an opacity is a number from 0 to 1, got {self.opacity}")

    def style(self) -> str:
        """The written path's style. Non-zero: the writer winds holes against their outline,
        so no two overlapping pieces of one path could ever leave a hole where they meet."""
        return f"fill:{self.color.lower()};fill-opacity:{self.opacity:g};fill-rule:nonzero;stroke:none"


#: Default paint of shades.
SHADE_PAINT = Paint()
#: Default paint of shadows: a little darker than shades, as a cast shadow usually is.
SHADOW_PAINT = Paint(color="#14122a", opacity=0.5)
#: The highlight tone's default look: a translucent white (svgshade.shading.tones).
HIGHLIGHT_PAINT = Paint("#ffffff", 0.5)


def tone_paint(tone: str, shade: Paint) -> Paint:
    """A tone's overlay paint by default: a second shadow takes its ``shade``'s own paint
    (drawn over the shade, translucent paint darkens it again); a highlight and a rim
    :data:`HIGHLIGHT_PAINT`."""
    return HIGHLIGHT_PAINT if tone in ("highlight", "rim") else shade


@dataclass(frozen=True)
class TraceStyle:
    """How trace lines are drawn (colour-trace lines, 色トレス): each tone's terminator as a
    stroke, blue for shadows and red for highlights by default, ``width`` in root user units
    (``None``: a four-hundredth of the drawing's diagonal), in a ``Trace`` sub-layer of the
    Shading layer that Inkscape can show or hide (``shown``)."""

    shadow: str = "#2a5cff"
    highlight: str = "#ff3b30"
    width: float | None = None
    shown: bool = True

    def colour(self, tone: str) -> str:
        return self.highlight if tone in ("highlight", "rim") else self.shadow
