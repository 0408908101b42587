"""Real drawings nobody here drew: a click in each main area shades that area.

OpenMoji (fixtures/CREDITS.md) closes its areas with open strokes that touch; Kenney
and Twemoji (read from ../shared/corpus) stack flat fills: a dark silhouette under
colour shapes, details on top. A paint bucket sees only what is painted on top, and
so must svgshade: every shade lies inside its clicked area (so it never paints over
the silhouette, ink or details), on the side away from the light.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely.geometry

import svgshade
from helpers import FIXTURES, assert_a_crescent_under_its_details, assert_one_clean_shade, corpus, eq1_fraction
from svgshade.geometry.areas import HIDDEN_FRACTION
from svgshade.geometry.catalog import list_areas

LIGHTS = [svgshade.Sun(135, 40), svgshade.Sun(300, 25)]
LIGHT_IDS = ["sun-top-left", "sun-bottom-right"]

OPENMOJI = {
    "1F600.svg": [(36, 20)],  # face (the mouth and eyes are details)
    "1F95A.svg": [(36, 40)],  # egg
    "1F34E.svg": [(36, 45)],  # apple
    "1F388.svg": [(36, 25)],  # balloon
    "1F438.svg": [(36, 45)],  # frog's face
    "1F427.svg": [(36, 10), (36, 50)],  # penguin's head and front
}
KENNEY_SKIN = "#e2c3ab"  # the face and the body, the two largest areas of that paint
KENNEY_FRAMES = ["idle", "jump", "walk_a", "walk_b"]
#: Twemoji: each drawing's main areas by paint (the largest area of each).
TWEMOJI = {
    "1f344.svg": ["#dd2e44", "#99aab5"],  # a mushroom's cap, and the stem under it
    "1f34e.svg": ["#dd2e44"],  # apple
    "1f383.svg": ["#f4900c"],  # pumpkin
    "1f42d.svg": ["#99aab5"],  # mouse's face
    "1f42f.svg": ["#ffcc4d", "#ffffff"],  # tiger's face (stripes are details) and muzzle
    "1f431.svg": ["#ffcc4d"],  # cat's face
    "1f436.svg": ["#d99e82", "#f4c7b5"],  # dog's face and muzzle
    "1f43c.svg": ["#eeeeee"],  # panda's face
    "1f916.svg": ["#55acee"],  # robot's head
    "1f984.svg": ["#c1cdd5"],  # unicorn's head
}


#: More flat art found for these tests (fixtures/twemoji, from the npm package @twemoji/svg 15.0.0).
FOUND = {
    "1f424.svg": ["#ffcc4d"],  # chick's body
    "1f437.svg": ["#f4abba", "#ea596e"],  # pig's face and snout
    "1f438.svg": ["#77b255", "#c6e5b3"],  # frog's face and belly
    "1f981.svg": ["#662113", "#ffcc4d", "#ffe8b6"],  # lion's mane, face and muzzle
    "1f98a.svg": ["#f18f26"],  # fox's face
    # The bee's body. Its two wings are one area (one paint, touching in the middle): a
    # non-convex area, which the paper's single walk shades only around the click (#10).
    "1f41d.svg": ["#ffcc4d"],
}


def check_shade(drawing: svgshade.Drawing, light: svgshade.Sun, seed: tuple[float, float]) -> svgshade.Shade:
    shade = svgshade.build_shade(drawing, light, seed)
    area = shade.area.polygon
    assert shade.geometry.difference(area).area < 1e-9 * area.area, f"{seed}: shade leaves its area"
    assert_one_clean_shade(shade)
    return shade


def check_shaded_away_from_light(shade: svgshade.Shade, light: svgshade.Sun) -> None:
    area = shade.area.polygon
    if shade.area.form.silhouette.area > (1.0 + HIDDEN_FRACTION) * shade.area.outline.area:
        # The form runs on under what is drawn in front of it (Twemoji's frog's belly is the
        # bottom of an ellipse under the head): the part that shows may face the light. The
        # shade is the whole form's crescent where the area shows. The crescent oracle holds
        # the cracks' bridges too: where the tiger's stripe 15 parts its crescent, a bridge
        # grown to the whole crack reach left a knob on its edge, over the lit side.
        assert_a_crescent_under_its_details(shade)
        return
    assert shade.geometry.area > 0.02 * area.area, f"{shade.seed}: no shade"
    # Away from the light: the shade's centre lies along the light's travel from the area's.
    shift = np.subtract(shade.geometry.centroid.coords[0], area.centroid.coords[0])
    assert shift @ light.direction > 0, f"{shade.seed}: shade faces the light"


@pytest.mark.parametrize("light", LIGHTS, ids=LIGHT_IDS)
@pytest.mark.parametrize("name", sorted(OPENMOJI))
def test_a_click_in_each_main_area_of_line_art_shades_it(name, light):
    drawing = svgshade.read_svg(FIXTURES / "openmoji" / name)
    for seed in OPENMOJI[name]:
        shade = check_shade(drawing, light, seed)
        if name == "1F388.svg":
            # The artist's own tone shape, a dark crescent, is a band of the balloon (29% of
            # what its outline encloses): the balloon is shaded as one form, across it.
            crescent = next(a for a in list_areas(drawing) if a.paint == "#d22f27")
            assert shade.area.polygon.covers(shapely.geometry.Point(crescent.point))
            assert shade.fraction == pytest.approx(eq1_fraction(light.elevation), rel=0.1)
        check_shaded_away_from_light(shade, light)


def _main_areas(path: Path, paints: list[str], count: int = 1) -> list[tuple[float, float]]:
    areas = list_areas(svgshade.read_svg(path))
    seeds = []
    for paint in paints:
        of_paint = [a for a in areas if a.paint == paint]
        assert len(of_paint) >= count, f"{path.name}: fewer than {count} areas of {paint}"
        seeds += [a.point for a in of_paint[:count]]
    return seeds


@pytest.mark.parametrize("light", LIGHTS, ids=LIGHT_IDS)
@pytest.mark.parametrize("frame", KENNEY_FRAMES)
def test_kenney_face_and_body_shade_inside_the_silhouette(frame, light):
    path = corpus(f"kenney-platformer/character_beige_{frame}.svg")
    drawing = svgshade.read_svg(path)
    for seed in _main_areas(path, [KENNEY_SKIN], count=2):
        check_shaded_away_from_light(check_shade(drawing, light, seed), light)


@pytest.mark.parametrize("light", LIGHTS, ids=LIGHT_IDS)
@pytest.mark.parametrize("name", sorted(TWEMOJI))
def test_twemoji_main_areas_shade_inside_themselves(name, light):
    path = corpus(f"twemoji/{name}")
    drawing = svgshade.read_svg(path)
    for seed in _main_areas(path, TWEMOJI[name]):
        check_shaded_away_from_light(check_shade(drawing, light, seed), light)


@pytest.mark.parametrize("light", LIGHTS, ids=LIGHT_IDS)
@pytest.mark.parametrize("name", sorted(FOUND))
def test_more_flat_art_main_areas_shade_inside_themselves(name, light):
    path = FIXTURES / "twemoji" / name
    drawing = svgshade.read_svg(path)
    for seed in _main_areas(path, FOUND[name]):
        check_shaded_away_from_light(check_shade(drawing, light, seed), light)


def _details_unpainted(drawing: svgshade.Drawing, seed: tuple[float, float]) -> svgshade.Shade:
    shade = check_shade(drawing, svgshade.Sun(135, 40), seed)
    check_shaded_away_from_light(shade, svgshade.Sun(135, 40))
    assert shade.area.details
    for detail in shade.area.details:
        assert shade.geometry.intersection(detail).area < 1e-6 * detail.area  # walked under, never painted
    return shade


def test_tuxpaint_apple_gloss_at_the_rim_is_a_detail():
    """Nicu Buculei's apple (Open Clip Art, public domain): a gloss blob on the body touches its
    rim; it must not cut the apple, and the shade must not paint over it."""
    drawing = svgshade.read_svg(corpus("tuxpaint-stamps/apple.svg"))
    shade = _details_unpainted(drawing, (295.4, 262.3))
    rim = shade.area.outline.exterior
    assert any(d.distance(rim) < 5 * drawing.tolerance for d in shade.area.details)


def test_tuxpaint_ladybug_spots_are_details_of_its_back():
    """vance's ladybug (Open Clip Art, public domain): the spots and the gloss on its back."""
    drawing = svgshade.read_svg(corpus("tuxpaint-stamps/ladybug.svg"))
    shade = _details_unpainted(drawing, (144.1, 212.8))
    assert len(shade.area.details) >= 3


def test_twemoji_mushroom_cap_casts_a_band_along_its_rim_across_the_stem():
    """Section 4.4 from the whole casting rim (issue 10): the cap's straight rim, moved down the
    drag's length by a sun from above, shades the stem across its whole width."""
    drawing = svgshade.read_svg(corpus("twemoji/1f344.svg"))
    shadow = svgshade.build_shadow(drawing, svgshade.Sun(90, 45), (18, 20.5), (18, 26.5))
    stem = shadow.area.polygon
    x0, y0, x1, y1 = shadow.geometry.bounds
    top = stem.intersection(shapely.geometry.box(0, y0, 36, y0 + 1)).bounds
    assert x0 <= top[0] + 0.1  # from one side of the stem...
    assert x1 >= top[2] - 0.1  # ...to the other
    assert y1 - y0 == pytest.approx(6, abs=0.2)  # as deep as the drag is long
    assert shadow.geometry.difference(stem).area < 1e-9 * stem.area
