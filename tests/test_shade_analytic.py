"""Shade areas against the paper's maths (Eq. 1), scale invariance and the written Beziers.

For a sun, Eq. 1 splits every chord along the light at (1 - cos theta) / 2 of its
length from the far side, so integrating chord by chord the shade of a convex
area covers exactly (1 - cos theta) / 2 of it, whatever its shape.
"""

import math

import numpy as np
import pytest

import svgshade
from helpers import eq1_fraction, svg_text
from svgshade.io.safexml import parse_svg_bytes

DISC = '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
ELLIPSE = (
    '<ellipse cx="100" cy="100" rx="80" ry="45" fill="#ffe" stroke="#000" '
    'stroke-width="2" transform="rotate(25 100 100)"/>'
)


def drawing_of(tmp_path, body, name="d.svg", **kw):
    path = tmp_path / name
    path.write_text(svg_text(body, **kw))
    return svgshade.read_svg(path)


@pytest.mark.parametrize("body", [DISC, ELLIPSE], ids=["disc", "ellipse"])
@pytest.mark.parametrize("azimuth", [0, 70, 135, 200, 290])
@pytest.mark.parametrize("elevation", [5, 15, 30, 45, 60, 75])
def test_sun_shade_covers_eq1_fraction_of_a_convex_area(tmp_path, body, azimuth, elevation):
    """The chords construction: Eq. 1 on every chord (the surface's are test_surface.py's)."""
    drawing = drawing_of(tmp_path, body)
    shade = svgshade.build_shade(drawing, svgshade.Sun(azimuth, elevation), (100, 100), construction="chords")
    expected = eq1_fraction(elevation)
    assert shade.fraction == pytest.approx(expected, rel=0.02)


@pytest.mark.parametrize("seed", [(100, 100), (70, 130), (130, 80)])
def test_the_click_can_be_anywhere_in_the_area(tmp_path, seed):
    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.Sun(135, 40), seed)
    assert shade.fraction == pytest.approx(eq1_fraction(40), rel=0.02)


def test_shade_lies_on_the_side_away_from_the_light(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.Sun(0, 40), (100, 100))  # light from the right
    assert shade.geometry.centroid.x < 100 - 30


def test_light_facing_the_drawing_makes_no_shade(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.Sun(0, 90), (100, 100))
    assert shade.geometry.is_empty


def test_shade_points_lie_on_their_chords_by_eq1(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    sun = svgshade.Sun(60, 35)
    shade = svgshade.build_shade(drawing, sun, (100, 100))
    k = eq1_fraction(35)
    inner = slice(1, -1)  # the end points are carried onto the outline
    expected = shade.far[inner] + k * (shade.near[inner] - shade.far[inner])
    assert np.allclose(shade.raw_points[inner], expected, atol=1e-9)
    # Far neighbours lie along the light's travel from the search points.
    travel = shade.far[inner] - shade.search[inner]
    cos = (travel @ sun.direction) / np.hypot(*travel.T)
    assert np.all(cos > 1 - 1e-9)


def test_point_light_shade_grows_as_the_light_lowers(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    high = svgshade.build_shade(drawing, svgshade.PointLight(300, 100, 400), (100, 100))
    low = svgshade.build_shade(drawing, svgshade.PointLight(300, 100, 100), (100, 100))
    assert 0 < high.fraction < low.fraction < 0.5
    assert low.geometry.centroid.x < 100  # the light is on the right


def test_point_light_behind_shades_more_than_half(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.PointLight(400, 100, -100), (100, 100))
    assert shade.fraction > 0.5


@pytest.mark.parametrize(
    ("viewbox", "size", "k"),
    [
        ("0 0 200 200", 'width="200" height="200"', 1.0),
        ("0 0 52.9167 52.9167", 'width="52.9167mm" height="52.9167mm"', 52.9167 / 200),
        ("0 0 36 36", 'width="36" height="36"', 36 / 200),
    ],
    ids=["px", "mm", "36-box"],
)
def test_scale_invariance(tmp_path, viewbox, size, k):
    """The same drawing in px, in mm and in a 36-unit box: the same shade, scaled by k."""
    body = (
        f'<g transform="scale({k})"><circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="3"/>'
        '<circle cx="80" cy="80" r="6" fill="#000"/></g>'
    )
    reference = svgshade.build_shade(
        drawing_of(tmp_path, body.replace(f"scale({k})", "scale(1)"), "ref.svg"), svgshade.Sun(200, 40), (120, 110)
    )
    drawing = drawing_of(tmp_path, body, viewbox=viewbox, size=size)
    shade = svgshade.build_shade(drawing, svgshade.Sun(200, 40), (120 * k, 110 * k))
    assert len(shade.points) == len(reference.points)
    assert np.allclose(shade.points, reference.points * k, atol=1e-6 * k * 200)
    # The surface's normals are solved to a relative residual of 1e-4: the same to about that.
    assert shade.geometry.area == pytest.approx(reference.geometry.area * k * k, rel=1e-4)


def test_written_beziers_enclose_the_shade_area(tmp_path):
    """An independent oracle (svgpathtools) measures the written cubic Beziers."""
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.Sun(135, 30), (100, 100), name="ball")
    out = svgshade.write_svg(drawing, [shade], tmp_path / "out.svg")
    tree = parse_svg_bytes(out.read_bytes(), out)
    (path,) = tree.getroot().xpath("//*[@class='svgshade-shade']")
    assert path.get("data-name") == "ball"
    parsed = svgpathtools.parse_path(path.get("d"))
    assert all(isinstance(seg, svgpathtools.CubicBezier) for seg in parsed)
    assert abs(parsed.area()) == pytest.approx(math.pi * 59**2 * eq1_fraction(30), rel=0.02)
