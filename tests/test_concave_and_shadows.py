"""Concave shades (section 4.3) and self-cast shadows (section 4.4)."""

import numpy as np
import pytest
from shapely.geometry import Point

import svgshade
from helpers import FIXTURES, eq1_fraction, svg_text

ELLIPSE = '<ellipse cx="100" cy="100" rx="70" ry="45" fill="#ffe" stroke="#000" stroke-width="2"/>'
DISC = '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
# A chin (disc) over a neck: a strip whose top is the chin's outline.
CHIN_NECK = (
    '<circle cx="100" cy="80" r="40" fill="#fde" stroke="#000" stroke-width="2"/>'
    '<path d="M80,114.64 L80,200 L120,200 L120,114.64" fill="none" stroke="#000" stroke-width="2"/>'
)
CHIN_INNER_BOTTOM = 119.0  # the chin's lowest far neighbour: its stroke's inner edge


def drawing_of(tmp_path, body):
    path = tmp_path / "d.svg"
    path.write_text(svg_text(body))
    return svgshade.read_svg(path)


def test_concave_shade_faces_the_light_and_convex_faces_away(tmp_path):
    drawing = drawing_of(tmp_path, ELLIPSE)
    light = svgshade.Sun(0, 40)  # from the right
    convex = svgshade.build_shade(drawing, light, (100, 100))
    concave = svgshade.build_shade(drawing, light, (100, 100), concave=True)
    assert convex.geometry.centroid.x < 100 - 20
    assert concave.geometry.centroid.x > 100 + 20
    assert convex.geometry.intersection(concave.geometry).area < 1e-3  # they only meet at the tips


@pytest.mark.parametrize("elevation", [20, 40, 60])
def test_concave_shade_area_follows_eq3_and_eq4_chord_by_chord(tmp_path, elevation):
    """Oracle: on a disc, Eq. 3 puts S a fraction k from the near side; Eq. 4 then moves it
    toward the chord middle by (zeta + gamma (1 - t / M_T)) of the way, t = k w, M_T = k w_max."""
    drawing = drawing_of(tmp_path, DISC)
    shade = svgshade.build_shade(drawing, svgshade.Sun(200, elevation), (100, 100), concave=True, construction="chords")
    k = eq1_fraction(elevation)
    r = 59.0
    y = np.linspace(-r, r, 100001)
    w = 2 * np.sqrt(r * r - y * y)
    per_chord = k + (0.05 + 0.1 * (1 - w / w.max())) * (0.5 - k)
    assert shade.fraction == pytest.approx((w * per_chord).sum() / w.sum(), rel=0.02)
    assert shade.fraction > k  # accentuated beyond Eq. 3 alone


SUN_ABOVE = svgshade.Sun(90, 45)


def chin_shadow(tmp_path, drag, light=SUN_ABOVE):
    drawing = drawing_of(tmp_path, CHIN_NECK)
    return drawing, svgshade.build_shadow(drawing, light, (100, 110), (100, 110 + drag))


@pytest.mark.parametrize("drag", [15, 25, 40])
def test_chin_shadow_is_as_deep_as_the_drag_is_long(tmp_path, drag):
    drawing, shadow = chin_shadow(tmp_path, drag)
    assert shadow.depth == pytest.approx(drag)  # sun at 45 degrees: dz = d / tan 45
    neck = svgshade.build_shade(drawing, svgshade.Sun(90, 45), (100, 190)).area.polygon
    assert shadow.geometry.difference(neck).area < 1e-9  # inside the neck
    # Every border point moves by the drag's length along the light (straight down).
    assert np.allclose(shadow.projected - shadow.border, [0, drag], atol=1e-9)
    bottom = shadow.geometry.bounds[3]
    assert bottom == pytest.approx(CHIN_INNER_BOTTOM + drag, abs=0.3)


def test_chin_shadow_grows_with_the_drag(tmp_path):
    areas = [chin_shadow(tmp_path, d)[1].geometry.area for d in (15, 25, 35)]
    assert areas[0] < areas[1] < areas[2]


def test_point_light_shadow_widens_with_distance_from_the_light(tmp_path):
    light = svgshade.PointLight(20, -60, 150)  # above, to the left
    _, shadow = chin_shadow(tmp_path, 30, light)
    assert not shadow.geometry.is_empty
    foot = np.array([20.0, -60.0])
    distance = np.hypot(*(shadow.border - foot).T)
    push = np.hypot(*(shadow.projected - shadow.border).T)
    order = np.argsort(distance)
    assert np.all(np.diff(push[order]) > -1e-9)  # farther from the light: pushed farther
    assert push.max() > 1.05 * push.min()
    # So the shadow is deeper on its right (far) side than on its left.
    geometry = shadow.geometry

    def depth_at(x):
        hits = [y for y in np.linspace(100, 200, 2001) if geometry.contains(Point(x, y))]
        return max(hits) if hits else 0

    assert depth_at(115) > depth_at(85)


def test_shadow_on_a_real_drawing(tmp_path):
    """OpenMoji's penguin: the dark head casts a shadow on the white front below it.

    (The white front is one area from neck to feet, as a paint bucket sees it: the dark
    body's outline under it bounds nothing.)"""
    drawing = svgshade.read_svg(FIXTURES / "openmoji/1F427.svg")
    shadow = svgshade.build_shadow(drawing, svgshade.Sun(90, 45), (36, 10), (36, 25))
    belly = shadow.area.polygon
    assert belly.contains(Point(36, 50))
    assert shadow.geometry.area > 0.02 * belly.area
    assert shadow.geometry.difference(belly).area < 1e-9 * belly.area
    out = svgshade.write_svg(drawing, [shadow], tmp_path / "penguin.svg")
    assert 'class="svgshade-shadow" data-name="shadow"' in out.read_text()


@pytest.mark.parametrize(
    ("start", "end", "light", "message"),
    [
        ((100, 100), (100, 60), svgshade.Sun(90, 45), "same area"),
        ((5, 5), (100, 150), svgshade.Sun(90, 45), "not inside a closed area"),
        ((100, 100), (190, 250), svgshade.Sun(90, 45), "not inside a closed area"),
        ((100, 110), (100, 140), svgshade.Sun(90, 90), "faces the crossing point"),
        ((100, 110), (100, 140), svgshade.PointLight(100, 120, 80), "faces the crossing point"),
        ((100, 110), (100, 140), svgshade.Sun(90, 0), "grazes or lights from behind"),
    ],
    ids=["same-area", "starts-outside", "ends-outside", "sun-facing", "lamp-above-crossing", "grazing"],
)
def test_shadow_errors(tmp_path, start, end, light, message):
    drawing = drawing_of(tmp_path, CHIN_NECK)
    with pytest.raises(svgshade.InputError, match=message):
        svgshade.build_shadow(drawing, light, start, end)


def test_cli_concave_seeds_and_shadows(tmp_path, run):
    src = tmp_path / "chin.svg"
    src.write_text(svg_text(CHIN_NECK))
    out = tmp_path / "out.svg"
    code, stdout, err = run(
        "shade",
        src,
        "-o",
        out,
        "--sun",
        "90,45",
        "--seed",
        "100,60",
        "--concave-seed",
        "100,160",
        "--shadow",
        "100,110:100,140",
        "--shadow-color",
        "#102030",
        "--shadow-opacity",
        "0.7",
    )
    assert code == 0, err
    assert "2 shades, 1 shadow" in stdout
    text = out.read_text()
    assert 'class="svgshade-shade" data-name="shade-1"' in text
    assert 'data-name="shade-2"' in text
    assert 'class="svgshade-shadow" data-name="shadow-1"' in text
    assert "fill:#102030;fill-opacity:0.7" in text


@pytest.mark.parametrize(
    ("args", "code", "words"),
    [
        (["--shadow", "100,110-100,140"], 2, ["X1,Y1:X2,Y2"]),
        (["--shadow", "100,110:100"], 2, ["a point"]),
        (["--shadow", "100,100:100,60"], 1, ["same area"]),
        (["--shadow", "100,110:100,140", "--shadow-opacity", "3"], 2, ["shadow-opacity"]),
    ],
)
def test_cli_shadow_errors(tmp_path, run, args, code, words):
    src = tmp_path / "chin.svg"
    src.write_text(svg_text(CHIN_NECK))
    status, _, err = run("shade", src, "-o", tmp_path / "o.svg", "--sun", "90,45", *args)
    assert status == code, err
    assert all(w in err for w in words), err
    assert not (tmp_path / "o.svg").exists()
