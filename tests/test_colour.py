"""The tone-colour model (issue 26) against a real hand-painted frame's figures: each colour's
shadow keeps its hue (within about 3 degrees, 9 for a near white), rises in saturation (skin
0.10 -> 0.36), and drops in value only to 0.63-0.94 of the base, each channel by 0.60-0.94.
Measured in HSV (Python's colorsys), not in the model's own OKLCH."""

from __future__ import annotations

import colorsys
import itertools
import math

import pytest

from svgshade.colour import Palette, ToneModel, oklab
from svgshade.errors import InputError

MODEL = ToneModel()
#: Paints as a colour designer's sheet has them: skins, hair, cloth (none at the gamut's edge).
PAINTS = {
    "pale skin": "#f5e9dd",
    "skin": "#e8c39e",
    "dark skin": "#a8724f",
    "blonde": "#e9c46a",
    "red cloth": "#c8553d",
    "green cloth": "#6a994e",
    "blue cloth": "#4f6d9a",
    "grey": "#9a9a9a",
}


def hsv(colour: str) -> tuple[float, float, float]:
    return colorsys.rgb_to_hsv(*(int(colour[i : i + 2], 16) / 255 for i in (1, 3, 5)))


def hue_gap(a: float, b: float) -> float:
    return abs((a - b + 0.5) % 1.0 - 0.5) * 360.0


@pytest.mark.parametrize("name", list(PAINTS))
def test_a_shadow_keeps_the_hue_and_drops_the_value_as_painted(name):
    base = PAINTS[name]
    shadow = MODEL.colour(base, "shadow")
    (h0, s0, v0), (h1, s1, v1) = hsv(base), hsv(shadow)
    if s0 > 0.05:
        assert hue_gap(h0, h1) <= 3.0
        assert s1 > s0  # more saturated
    assert 0.63 <= v1 / v0 <= 0.94
    channels = [int(shadow[i : i + 2], 16) / max(int(base[i : i + 2], 16), 1) for i in (1, 3, 5)]
    # A saturated cloth's weakest channel falls further (its shadow is more saturated still).
    assert all(0.5 <= c <= 0.94 for c in channels), channels
    # In the model's own space: the OKLCH hue itself is kept.
    (_, a0, b0), (_, a1, b1) = oklab(base), oklab(shadow)
    if math.hypot(a0, b0) > 0.02:
        assert abs(math.degrees(math.atan2(b1, a1) - math.atan2(b0, a0))) < 1.0


def test_skin_rises_in_saturation_as_the_painted_frame():
    s0, s1 = hsv(PAINTS["pale skin"])[1], hsv(MODEL.colour(PAINTS["pale skin"], "shadow"))[1]
    assert s0 == pytest.approx(0.10, abs=0.02)
    assert s1 == pytest.approx(0.36, abs=0.05)
    channels = [
        int(MODEL.colour(PAINTS["pale skin"], "shadow")[i : i + 2], 16) / int(PAINTS["pale skin"][i : i + 2], 16)
        for i in (1, 3, 5)
    ]
    assert all(0.60 <= c <= 0.94 for c in channels)


def test_a_near_white_shadow_keeps_its_hue_within_nine_degrees():
    base = "#fbf7ee"
    assert hue_gap(hsv(base)[0], hsv(MODEL.colour(base, "shadow"))[0]) <= 9.0


@pytest.mark.parametrize("name", list(PAINTS))
def test_tones_order_by_lightness(name):
    base = PAINTS[name]
    lightness = [oklab(MODEL.colour(base, t))[0] for t in ("shadow2", "shadow")] + [oklab(base)[0]]
    lightness.append(oklab(MODEL.colour(base, "highlight"))[0])
    assert lightness == sorted(lightness)


def lift(paint: str, model: ToneModel = MODEL) -> float:
    """The share of the way to white a paint's highlight moves, in OKLab lightness."""
    lightness = oklab(paint)[0]
    return (oklab(model.colour(paint, "highlight"))[0] - lightness) / (1.0 - lightness)


def test_a_pale_paints_highlight_moves_the_full_lift_toward_white():
    assert lift(PAINTS["skin"]) == pytest.approx(MODEL.highlight_lift, abs=0.01)


@pytest.mark.parametrize("paint", ["#7b5549", "#4e342e", "#1b1b1b"])
def test_a_dark_paints_highlight_is_a_lighter_tone_of_it_not_a_pastel(paint):
    """Brown fur, dark hair: the highlight keeps the hue and most of the chroma, and lifts in
    proportion to the paint's lightness (never below half the full lift), where the full lift
    made a pale patch of another material."""
    _, a, b = oklab(paint)
    assert MODEL.highlight_lift * MODEL.highlight_least_share - 0.01 <= lift(paint) <= 0.7 * MODEL.highlight_lift
    high = MODEL.colour(paint, "highlight")
    _, ha, hb = oklab(high)
    chroma = math.hypot(a, b)
    if chroma > 0.02:
        assert math.hypot(ha, hb) >= 0.7 * chroma
        assert hue_gap(hsv(paint)[0], hsv(high)[0]) <= 5.0


def test_black_hair_gets_a_highlight_that_shows():
    assert oklab(MODEL.colour("#000000", "highlight"))[0] > 0.25


def test_the_models_parameters_can_be_set():
    darker = ToneModel(shadow_lightness=0.6)
    assert oklab(darker.colour("#e8c39e", "shadow"))[0] < oklab(MODEL.colour("#e8c39e", "shadow"))[0]


def test_a_palette_gives_its_own_colours_and_the_model_the_rest():
    palette = Palette.of({"#E8C39E": {"shadow": "#b98a6e", "shadow2": "#8c5f4c"}})
    assert palette.colour("#e8c39e", "shadow") == "#b98a6e"
    assert palette.colour("#e8c39e", "highlight") == MODEL.colour("#e8c39e", "highlight")
    assert palette.colour("#123456", "shadow") == MODEL.colour("#123456", "shadow")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ([1, 2], "maps paints"),
        ({"red": {"shadow": "#000000"}}, "no paint"),
        ({"#ffffff": {"dark": "#000000"}}, "a tone is"),
        ({"#ffffff": {"shadow": "black"}}, "no colour"),
    ],
)
def test_a_palette_that_is_none_is_refused(data, message):
    with pytest.raises(InputError, match=message):
        Palette.of(data, "p.yaml")


def test_near_greys_a_hair_apart_in_chroma_take_shadows_alike():
    """The chroma gain comes in smoothly from grey: a cool near-white (Twemoji's #e1e8ed, C
    0.010) no longer takes a sky-blue shadow where a grey a thousandth less chromatic took a
    grey one (a step of 0.07 in the shadow's chroma). Along one hue, paints a hex step apart
    (C about 0.001) take shadows at most 0.01 apart in chroma, never less chromatic than
    the paint."""
    from svgshade.colour import oklch_colour

    paints = [oklch_colour(0.92, c, math.radians(240.0)) for c in [0.002 + 0.0005 * i for i in range(57)]]
    given = [math.hypot(*oklab(p)[1:]) for p in paints]
    chromas = [math.hypot(*oklab(MODEL.colour(p, "shadow"))[1:]) for p in paints]
    steps = [abs(b - a) for a, b in itertools.pairwise(chromas)]
    assert max(steps) <= 0.01, max(steps)
    assert all(c >= g - 0.001 for c, g in zip(chromas, given, strict=True))
