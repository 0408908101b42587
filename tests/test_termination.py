"""Every walk terminates and stays inside its area, whatever the drawing and light."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

import svgshade
from helpers import eq1_fraction, examples
from svgshade.geometry.areas import make_area
from svgshade.shading.engine import shade_in_area
from svgshade.shading.walk import MAX_POINTS, Stop


def spiral(turns=4, samples=400):
    t = np.linspace(0.6, turns * 2 * math.pi, samples)
    r = 6 * t
    outer = np.c_[100 + r * np.cos(t), 100 + r * np.sin(t)]
    inner = np.c_[100 + (r - 9) * np.cos(t), 100 + (r - 9) * np.sin(t)]
    return np.concatenate([outer, inner[::-1]])


LIGHTS = [
    svgshade.Sun(0, 40),
    svgshade.Sun(120, 5),
    svgshade.PointLight(100, 100, 30),
    svgshade.PointLight(100, 100, -30),
]


@pytest.mark.parametrize("light", LIGHTS, ids=["sun", "low-sun", "lamp-inside", "lamp-behind"])
def test_a_spiral_corridor_terminates_inside(light):
    ring = spiral()
    polygon = Polygon(ring).buffer(0)
    seed = polygon.representative_point()
    area = make_area((seed.x, seed.y), polygon)
    shade = shade_in_area(area, light)
    # Something is shaded. (Under a sun the paper's walk shades only the stretch of
    # corridor around the click, under 1% of the spiral: issue 10's whole-area shades.)
    assert shade.fraction > 0.001
    assert len(shade.points) <= 2 * MAX_POINTS + 3
    assert shade.geometry.difference(polygon).area < 1e-9 * polygon.area


@pytest.mark.parametrize("bound", ["MAX_POINTS", "MAX_TRIES"])
def test_a_walk_that_reaches_its_bound_stops_there_and_says_so(monkeypatch, bound):
    """The bounds are what ends a walk that nothing else would end soon: lowered, they must."""
    ring = spiral()
    polygon = Polygon(ring).buffer(0)
    seed = polygon.representative_point()
    area = make_area((seed.x, seed.y), polygon)
    monkeypatch.setattr(f"svgshade.shading.walk.{bound}", 12)
    shade = shade_in_area(area, svgshade.Sun(0, 40), construction="walk")
    assert Stop.LIMIT in shade.stops
    if bound == "MAX_POINTS":
        assert len(shade.points) <= 2 * 12 + 3  # both directions, the start, carried ends
    else:
        assert shade.tries <= 12 + 1  # the start's chord, then one per try
    assert not shade.geometry.is_empty
    assert shade.geometry.difference(polygon).area < 1e-9 * polygon.area


def test_a_point_light_right_above_the_seed():
    """The walk has no chord where the light stands right above the click: no shade. The
    whole area's shade is Eq. 1 on every chord through the light's foot: on a disc, its
    radii, theta at each one's middle, so a ring of 1 - (1 - k)^2 of the disc."""
    t = np.linspace(0, 2 * math.pi, 400, endpoint=False)
    polygon = Polygon(np.c_[100 + 50 * np.cos(t), 100 + 50 * np.sin(t)])
    light = svgshade.PointLight(100, 100, 50)
    walked = shade_in_area(make_area((100.0, 100.0), polygon), light, construction="walk")
    assert walked.geometry.is_empty
    assert walked.stops[0] == "light above the seed"
    whole = shade_in_area(make_area((100.0, 100.0), polygon), light, construction="chords")
    k = (1 - math.cos(math.atan2(25, 50))) / 2
    assert whole.fraction == pytest.approx(1 - (1 - k) ** 2, rel=0.03)


@st.composite
def star(draw):
    """A random star-shaped outline around (0, 0): radii from 30 to 100 at sorted angles."""
    n = draw(st.integers(5, 14))
    angles = np.sort(draw(st.lists(st.floats(0, 2 * math.pi, allow_nan=False), min_size=n, max_size=n, unique=True)))
    radii = np.array(draw(st.lists(st.floats(30, 100), min_size=n, max_size=n)))
    return np.c_[radii * np.cos(angles), radii * np.sin(angles)]


@pytest.mark.property
@settings(max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    outline=star(),
    azimuth=st.floats(0, 360),
    elevation=st.floats(-60, 85),
    construction=st.sampled_from(["surface", "chords"]),
)
def test_random_star_shapes_terminate_and_stay_inside(outline, azimuth, elevation, construction):
    polygon = Polygon(outline).buffer(0)
    assume(polygon.geom_type == "Polygon" and polygon.area >= 100)
    assume(polygon.buffer(-1).contains(Point(0.2, 0.2)))
    area = make_area((0.2, 0.2), polygon)
    shade = shade_in_area(area, svgshade.Sun(azimuth, elevation), construction=construction)
    # A light short of facing the drawing shades something: on every chord (chords), or on
    # the surface wherever the light is 25 degrees or more off the drawing's normal (beside a
    # straight edge or a corner the surface is flatter than a sphere: a near-frontal light's
    # terminator lies within a grid cell of the outline, and a crescent that thin is left out).
    if construction == "chords" or elevation < 65:
        assert shade.geometry.area > 0, shade.stops
    assert shade.geometry.difference(polygon).area <= 1e-9 * polygon.area


@pytest.mark.property
@settings(max_examples=examples(80), deadline=None)
@given(
    rx=st.floats(30, 120),
    ry=st.floats(30, 120),
    tilt=st.floats(0, 180),
    azimuth=st.floats(0, 360),
    elevation=st.floats(10, 70),
)
def test_random_ellipses_match_eq1(rx, ry, tilt, azimuth, elevation):
    t = np.linspace(0, 2 * math.pi, 720, endpoint=False)
    c, s = math.cos(math.radians(tilt)), math.sin(math.radians(tilt))
    x, y = rx * np.cos(t), ry * np.sin(t)
    polygon = Polygon(np.c_[c * x - s * y, s * x + c * y])
    shade = shade_in_area(make_area((0.0, 0.0), polygon), svgshade.Sun(azimuth, elevation), construction="chords")
    # 2% of the shade, or 0.1% of the area for the thinnest shades: over random
    # ellipses the worst case found was 2.06% of a shade covering 5.4% (rx 30,
    # ry 51, light along the long axis at elevation 63).
    assert shade.fraction == pytest.approx(eq1_fraction(elevation), rel=0.02, abs=0.001)


@st.composite
def convex_polygon(draw):
    """A random convex polygon: the hull of 5 to 14 random points, not a sliver.

    Slivers (roundness 4 pi A / P^2 under 0.4) are left out: a long narrow shape lit
    along its length is the failure case the paper itself names (section 8)."""
    from shapely.geometry import MultiPoint

    n = draw(st.integers(5, 14))
    pts = draw(st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=n, max_size=n))
    hull = MultiPoint(pts).convex_hull
    assume(hull.geom_type == "Polygon" and hull.area >= 2000 and 4 * math.pi * hull.area / hull.length**2 >= 0.4)
    return hull


# A kite whose shade line has two kinks between its grazing corners: the worst case found.
KITE = Polygon([(58, -52), (0, -34), (-24, 53), (26, 0)])


@pytest.mark.property
@settings(
    max_examples=examples(80), deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much]
)
@example(hull=KITE, azimuth=235.0, elevation=13.0, u=0.5, v=0.25)
@given(
    hull=convex_polygon(),
    azimuth=st.floats(0, 360),
    elevation=st.floats(10, 50),
    u=st.floats(0.05, 0.95),
    v=st.floats(0.05, 0.95),
)
def test_random_convex_areas_match_eq1_from_any_click(hull, azimuth, elevation, u, v):
    x0, y0, x1, y1 = hull.bounds
    seed = (x0 + u * (x1 - x0), y0 + v * (y1 - y0))
    assume(hull.buffer(-1).contains(Point(seed)))
    shade = shade_in_area(make_area(seed, hull), svgshade.Sun(azimuth, elevation), construction="chords")
    assert shade.geometry.difference(hull).area <= 1e-9 * hull.area
    # 7% of the shade, or 0.3% of the area. The paper's method is for rounded shapes
    # (the ellipse tests hold 2%); on polygons two things cost a few percent. Where a
    # chord's end passes a corner the shade line kinks, and the walk's steps (a tenth
    # of the chord) can step over the kink with each bend under MAX_BEND: the kite
    # above is 5% over Eq. 1 from this click at elevation 13 (6% from others at 20), 0.1% from most (99% of 1500 random
    # cases are within 1.6%). Thin shades fare worse (9% at elevation 68, hence
    # elevations to 50 here). And where an edge runs almost along the light, the
    # shade's sliver along it past the line's tip is left out (4% found).
    assert shade.fraction == pytest.approx(eq1_fraction(elevation), rel=0.07, abs=0.003), (hull.wkt, seed)


def test_a_zigzag_near_an_end_does_not_stop_a_convex_line():
    """Short steps near a line's end may zigzag, and pile up absolute turning past 2 pi
    without winding at all: that is no loop. (It stopped this shade 25% short.)"""
    hull = Polygon([(-70.62, -81.73), (-75.42, -44.98), (-90.56, 75.0), (-34.19, 99.15), (77.77, 96.77),
                    (64.34, 23.2), (54.89, -10.16)])  # fmt: skip
    light = svgshade.Sun(282.88195356982953, 34.78687654597465)
    shade = shade_in_area(make_area((-34.584276251680855, 10.056258638142111), hull), light, construction="chords")
    assert shade.stops == (Stop.OUTLINE, Stop.OUTLINE)
    assert shade.fraction == pytest.approx(eq1_fraction(light.elevation), rel=0.02)


@pytest.mark.parametrize(
    "vertices", [pytest.param(8_000, id="4000-teeth"), pytest.param(40_000, id="20000-teeth", marks=pytest.mark.long)]
)
def test_a_jagged_outline_of_many_thousand_teeth_ends_bounded(vertices):
    """A pathological outline: a circle with thousands of sawteeth (4,000 in ``make test``,
    20,000 in ``make test-slow``, which takes seconds). The walk ends within its bounds."""
    t = np.linspace(0, 2 * math.pi, vertices, endpoint=False)
    r = 80 + 1.5 * (np.arange(vertices) % 2)
    polygon = Polygon(np.c_[r * np.cos(t), r * np.sin(t)])
    # The lamp stands off the seed (a lamp right above it has no chord there: no shade at all).
    for light in (svgshade.Sun(30, 40), svgshade.PointLight(30, -20, 60)):
        shade = shade_in_area(make_area((0.0, 0.0), polygon), light)
        assert shade.fraction > 0.05, (light, shade.stops)
        assert len(shade.points) <= 2 * MAX_POINTS + 3
        assert shade.geometry.difference(polygon).area <= 1e-9 * polygon.area


def test_a_grazing_sun_whose_closing_ring_pinches_still_shades():
    """The line's end is a cusp a hundredth of a unit long that pinches the closing ring;
    GEOS's buffer(0) and structure repair then kept the pinch and dropped the body."""
    outline = np.array([
        [26.764010981009832, 13.553144144750513], [5.050273889207358, 37.66290925624294],
        [-31.627159577582823, 69.10660443875182], [-41.30159111963426, 23.461214183979237],
        [-35.55508831076863, -48.33048411937794], [0.7231513860550973, -39.99346261669332],
        [45.75029188564581, -82.11522874825481],
    ])  # fmt: skip
    polygon = Polygon(outline).buffer(0)
    shade = shade_in_area(make_area((0.2, 0.2), polygon), svgshade.Sun(3.25, 0.0))
    assert shade.fraction > 0.4  # the walk's lobe: 43% (Eq. 1 is 50% on a convex area)
    assert shade.geometry.difference(polygon).area <= 1e-9 * polygon.area
