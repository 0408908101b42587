"""Light conventions of section 4.1 and the design card."""

import math

import numpy as np
import pytest

from svgshade import InputError, PointLight, Sun


@pytest.mark.parametrize(
    ("azimuth", "travel"),
    [(0, (-1, 0)), (90, (0, 1)), (180, (1, 0)), (270, (0, -1))],
)
def test_sun_azimuth_names_where_the_light_comes_from(azimuth, travel):
    # Light from the right travels left; from the top of the screen (y down) it travels down.
    assert np.allclose(Sun(azimuth, 30).direction, travel, atol=1e-12)


@pytest.mark.parametrize(
    ("elevation", "theta"), [(90, 0.0), (0, math.pi / 2), (45, math.pi / 4), (-30, 2 * math.pi / 3)]
)
def test_sun_elevation_is_the_complement_of_inclination(elevation, theta):
    assert Sun(0, elevation).theta == pytest.approx(theta)


def test_point_light_direction_and_inclination_per_point():
    light = PointLight(100, 0, 100)
    d, theta = light.at(np.array([[0.0, 0.0], [100.0, 100.0], [100.0, 0.0]]))
    assert np.allclose(d[0], (-1, 0))  # the light is to the right: it travels left
    assert np.allclose(d[1], (0, 1))  # the light is above on screen: it travels down
    assert np.allclose(d[2], (0, 0))  # straight above: no azimuth
    assert theta == pytest.approx([math.pi / 4, math.pi / 4, 0.0])


def test_point_light_behind_the_drawing_inclines_past_ninety_degrees():
    _, theta = PointLight(100, 0, -100).at(np.array([[0.0, 0.0]]))
    assert theta[0] == pytest.approx(3 * math.pi / 4)


@pytest.mark.parametrize(
    "make", [lambda: Sun(float("nan"), 10), lambda: Sun(0, 95), lambda: PointLight(0, float("inf"), 1)]
)
def test_bad_lights_are_input_errors(make):
    with pytest.raises(InputError):
        make()
