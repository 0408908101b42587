"""Real drawings nobody here drew (fixtures/CREDITS.md; the Kenney frames are read from
../shared/corpus): a click in each main area shades it.

OpenMoji closes its areas with open strokes that touch; Kenney draws a dark
filled silhouette under colour shapes. Both must give a shade inside the
clicked area, on the side away from the light.
"""

import numpy as np
import pytest

import svgshade
from helpers import drawing_file

MAIN_AREAS = {
    "openmoji/1F600.svg": [(36, 20)],  # face (the mouth and eyes are details)
    "openmoji/1F95A.svg": [(36, 40)],  # egg
    "openmoji/1F34E.svg": [(36, 45)],  # apple
    "openmoji/1F388.svg": [(36, 25)],  # balloon
    "openmoji/1F438.svg": [(36, 45)],  # frog's face
    "openmoji/1F427.svg": [(36, 30), (36, 50)],  # penguin's head and belly
    "kenney/character_beige_idle.svg": [(64, 60), (64, 100), (80, 110), (45, 110)],
    "kenney/character_beige_jump.svg": [(64, 60), (64, 100)],
    "kenney/character_beige_walk_a.svg": [(64, 60), (64, 100)],
    "kenney/character_beige_walk_b.svg": [(64, 60)],
}
LIGHTS = [svgshade.Sun(135, 40), svgshade.Sun(300, 25)]


@pytest.mark.parametrize("light", LIGHTS, ids=["sun-top-left", "sun-bottom-right"])
@pytest.mark.parametrize("name", sorted(MAIN_AREAS))
def test_a_click_in_each_main_area_shades_that_area(name, light):
    drawing = svgshade.read_svg(drawing_file(name))
    for seed in MAIN_AREAS[name]:
        shade = svgshade.build_shade(drawing, light, seed)
        area = shade.area.polygon
        assert shade.geometry.area > 0.02 * area.area, f"{seed}: no shade"
        assert shade.geometry.difference(area).area < 1e-9 * area.area, f"{seed}: shade leaves its area"
        # Away from the light: the shade's centre lies along the light's travel from the area's.
        shift = np.subtract(shade.geometry.centroid.coords[0], area.centroid.coords[0])
        assert shift @ light.direction > 0, f"{seed}: shade faces the light"
