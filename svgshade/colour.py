"""Tone colours: each paint's own shadow, second shadow and highlight, as ink and paint does it.

Cel pipelines do not darken a colour with a translucent overlay: a colour designer gives every
paint its tones. In a real hand-painted frame each shadow keeps its paint's hue (within about
3 degrees), rises in saturation (skin from 0.10 to 0.36) and falls in value only to 0.63-0.94
of the paint, its channels by 0.60-0.94 each: not one multiply. :class:`ToneModel` does that in
OKLCH (Björn Ottosson's OKLab in polar form, a perceptual space): the hue kept, the lightness
scaled, the chroma raised most where the paint has least (a pale skin gains more than a
saturated red), then brought into the sRGB gamut at the same lightness and hue. A
:class:`Palette` overrides it paint by paint with the colour designer's own sheet.

Colours are ``#rrggbb`` strings; OKLab values are (L, a, b) floats, L from 0 to 1.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from .errors import InputError
from .paint import HEX_COLOUR

#: Bisection steps that bring a colour into the sRGB gamut at its lightness and hue.
GAMUT_STEPS = 30
#: A paint's chroma below this is grey: its hue is noise, and no chroma is added to it...
GREY_CHROMA = 0.01
#: ...and the gain comes in over this much more chroma, so that two near-whites a hair apart
#: in chroma shade alike: at one step from grey, Twemoji's cool greys (C 0.010-0.015) took a
#: sky blue shadow where a grey a thousandth less chromatic took a grey one. A pale skin
#: (C 0.021) gains in full.
GREY_CHROMA_RAMP = 0.01


@dataclass(frozen=True)
class Glaze:
    """A flat translucent fill painted over a paint (a gloss, a glow, a blush): its colour
    (``#rrggbb``) and its opacity (0..1, its groups' included)."""

    colour: str
    alpha: float

    @property
    def recorded(self) -> str:
        """How an output records it (``data-glaze``, :func:`glazes_of` reads it back)."""
        return f"{self.colour} {self.alpha:g}"


def glazed(colour: str, glazes: tuple[Glaze, ...]) -> str:
    """``colour`` (``#rrggbb``) with each of ``glazes`` painted over it in turn, as a renderer
    composites a translucent fill: in sRGB, each channel ``alpha * glaze + (1 - alpha) * under``."""
    if not glazes:
        return colour
    channels = srgb(colour)
    for glaze in glazes:
        over = srgb(glaze.colour)
        channels = tuple(glaze.alpha * g + (1.0 - glaze.alpha) * c for g, c in zip(over, channels, strict=True))
    return hex_colour(channels)


def srgb(colour: str) -> tuple[float, ...]:
    """``#rrggbb`` as its sRGB channels (red, green, blue), each 0..1."""
    return tuple(int(colour[i : i + 2], 16) / 255.0 for i in (1, 3, 5))


def hex_colour(channels: tuple[float, ...]) -> str:
    """sRGB channels (red, green, blue; clipped to 0..1) as ``#rrggbb``."""
    return "#" + "".join(f"{round(min(max(c, 0.0), 1.0) * 255):02x}" for c in channels)


#: The page under bare canvas, as the tones of what lies over it take it: white.
PAGE = "#ffffff"


def faded(tone: str, page_tone: str, alpha: float) -> str:
    """The tone colour ``tone`` of a paint painted at ``alpha`` over bare canvas (a faded layer's,
    a tint's), where the page under it takes the same tone (``page_tone``): the paint's tone
    over the page's, composited as the paint is over the page. A faded character's shade is as
    faded as its paint, and a faint tint's is the page's shade, tinted."""
    return glazed(page_tone, (Glaze(tone, alpha),))


def glazes_of(recorded: str) -> tuple[Glaze, ...]:
    """The glazes an output recorded (``"#ffffff 0.3,#000000 0.2"``, :attr:`Glaze.recorded`)."""
    found = []
    for item in recorded.split(","):
        colour, alpha = item.split()
        found.append(Glaze(colour, float(alpha)))
    return tuple(found)


def _to_linear(c: float) -> float:
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def _to_srgb(c: float) -> float:
    return 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055


def oklab(colour: str) -> tuple[float, float, float]:
    """``#rrggbb`` in OKLab (L, a, b)."""
    r, g, b = (_to_linear(c) for c in srgb(colour))
    cone = (
        0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b,
        0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b,
        0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b,
    )
    l_, m_, s_ = (math.copysign(abs(x) ** (1 / 3), x) for x in cone)
    return (
        0.2104542553 * l_ + 0.7936177850 * m_ - 0.0040720468 * s_,
        1.9779984951 * l_ - 2.4285922050 * m_ + 0.4505937099 * s_,
        0.0259040371 * l_ + 0.7827717662 * m_ - 0.8086757660 * s_,
    )


def _linear_rgb(lightness: float, a: float, b: float) -> tuple[float, float, float]:
    l_ = lightness + 0.3963377774 * a + 0.2158037573 * b
    m_ = lightness - 0.1055613458 * a - 0.0638541728 * b
    s_ = lightness - 0.0894841775 * a - 1.2914855480 * b
    long, medium, short = l_**3, m_**3, s_**3  # the cone responses
    return (
        4.0767416621 * long - 3.3077115913 * medium + 0.2309699292 * short,
        -1.2684380046 * long + 2.6097574011 * medium - 0.3413193965 * short,
        -0.0041960863 * long - 0.7034186147 * medium + 1.7076147010 * short,
    )


def oklch_colour(lightness: float, chroma: float, hue: float) -> str:
    """``#rrggbb`` of OKLCH (L, C, hue in radians), its chroma lowered (at the same lightness
    and hue) until it is inside the sRGB gamut."""
    lightness = min(max(lightness, 0.0), 1.0)

    def fits(c: float) -> bool:
        return all(-1e-7 <= v <= 1 + 1e-7 for v in _linear_rgb(lightness, c * math.cos(hue), c * math.sin(hue)))

    if not fits(chroma):
        low, high = 0.0, chroma
        for _ in range(GAMUT_STEPS):
            middle = (low + high) / 2
            low, high = (middle, high) if fits(middle) else (low, middle)
        chroma = low
    rgb = _linear_rgb(lightness, chroma * math.cos(hue), chroma * math.sin(hue))
    return hex_colour(tuple(_to_srgb(max(v, 0.0)) for v in rgb))


@dataclass(frozen=True)
class ToneModel:
    """A paint's tone colours when no palette gives them, in OKLCH: each tone's lightness is
    the paint's times ``*_lightness``, and its chroma gains ``chroma_gain`` times
    ``exp(-C / chroma_reference)``: a pale paint (a skin, C about 0.02) gains most, a saturated
    one almost nothing, as it already gains saturation from its lower lightness; a grey none,
    and a near-grey (:data:`GREY_CHROMA` to :data:`GREY_CHROMA_RAMP` more) part of it. The shadows'
    defaults follow the hand-painted frame's figures (see the module docstring and
    ``tests/test_colour.py``).

    A highlight moves ``highlight_lift`` of the way to white, and keeps ``highlight_chroma`` of
    the chroma, on a paint as light as ``highlight_full_lightness`` or lighter: a skin's is near
    white. A darker paint's moves less, and keeps more of its chroma, in proportion to its
    lightness, but never less than ``highlight_least_share`` of the full lift (black hair's
    highlight is a dark grey): on brown fur or black hair a colour designer's highlight is a
    lighter tone of the paint, where the full lift gave a pale patch of another material
    (Noto's bear, DiceBear's black hair). No real frame's figures back this part: a sheet's own
    highlight colours (:class:`Palette`) replace it."""

    shadow_lightness: float = 0.84
    shadow2_lightness: float = 0.66
    chroma_gain: float = 0.12
    chroma_reference: float = 0.022
    highlight_lift: float = 0.6
    highlight_chroma: float = 0.6
    highlight_full_lightness: float = 0.85
    highlight_least_share: float = 0.5

    def colour(self, paint: str, tone: str) -> str:
        """The colour of ``tone`` (shadow, shadow2 or highlight) for the paint ``paint``."""
        lightness, a, b = oklab(paint)
        chroma, hue = math.hypot(a, b), math.atan2(b, a)
        if tone in ("highlight", "rim"):  # a rim light's band is painted as a highlight
            share = min(1.0, max(self.highlight_least_share, lightness / self.highlight_full_lightness))
            return oklch_colour(
                lightness + (1.0 - lightness) * self.highlight_lift * share,
                chroma * (1.0 - (1.0 - self.highlight_chroma) * share),
                hue,
            )
        scale = self.shadow2_lightness if tone == "shadow2" else self.shadow_lightness
        ramp = min(1.0, max(0.0, (chroma - GREY_CHROMA) / GREY_CHROMA_RAMP))
        gained = chroma + ramp * self.chroma_gain * math.exp(-chroma / self.chroma_reference)
        return oklch_colour(lightness * scale, gained, hue)


@dataclass(frozen=True)
class Palette:
    """A colour designer's sheet: for a paint (``#rrggbb``, lower case), its tones' colours;
    a paint or tone it does not list takes the :class:`ToneModel`'s."""

    colours: Mapping[str, Mapping[str, str]] = field(default_factory=dict)
    model: ToneModel = ToneModel()

    @classmethod
    def of(cls, data: object, source: str | None = None, model: ToneModel | None = None) -> Palette:
        """A palette from its mapping (a palette file's content): ``{"#e8c39e": {shadow:
        "#b98a6e", shadow2: "#8c5f4c", highlight: "#fff2e0"}}``."""
        if not isinstance(data, Mapping):
            raise InputError("a palette maps paints (#rrggbb) to their tones' colours", source)
        colours: dict[str, dict[str, str]] = {}
        for paint, tones in data.items():
            if not (isinstance(paint, str) and HEX_COLOUR.fullmatch(paint) and isinstance(tones, Mapping)):
                raise InputError(f"palette: '{paint}' is no paint (#rrggbb) with its tones", source)
            for tone, colour in tones.items():
                if tone not in ("shadow", "shadow2", "highlight", "rim"):
                    raise InputError(
                        f"palette: {paint}: a tone is shadow, shadow2, highlight or rim, got '{tone}'", source
                    )
                if not (isinstance(colour, str) and HEX_COLOUR.fullmatch(colour)):
                    raise InputError(f"palette: {paint}: {tone} is no colour (#rrggbb): '{colour}'", source)
            colours[paint.lower()] = {str(t): str(c).lower() for t, c in tones.items()}
        return cls(colours, model or ToneModel())

    def colour(self, paint: str, tone: str) -> str:
        """``tone``'s colour for ``paint``: the sheet's, else the model's."""
        sheet = self.colours.get(paint.lower(), {})
        listed = sheet.get(tone, sheet.get("highlight") if tone == "rim" else None)
        return listed if listed is not None else self.model.colour(paint.lower(), tone)
