"""Whole-area shades (issue 10): the same shade wherever you click, on any shape.

The oracle of the chords construction is independent of the engine: the area cut by
parallel lines along the sun's travel, 0.5 units apart, each piece shaded over its far
(1 - cos theta) / 2. The surface construction (the default) is the same wherever you
click too; how it meets Eq. 1 is tests/test_surface.py's.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

import svgshade
from benchmarks.bench_whole import SHAPES, outline_svg  # the benchmark's areas
from helpers import eq1_fraction, examples, iou
from svgshade.geometry.analysis import Analysis

SUNS = [svgshade.Sun(135, 40), svgshade.Sun(20, 30)]


def oracle(area: Polygon, sun: svgshade.Sun, spacing: float = 0.5) -> np.ndarray:
    """Eq. 1 on every chord: each piece of each line along the light, its far k of it.
    Returned as one strip a shaded run, ``spacing`` wide: the lines are ``spacing`` apart, so
    the strips tile the area's shaded part without overlapping (:func:`cells_iou`)."""
    d = sun.direction
    n = np.array([-d[1], d[0]])
    k = eq1_fraction(sun.elevation)
    coords = np.asarray(area.exterior.coords)
    lo, hi = (coords @ n).min(), (coords @ n).max()
    reach = float(np.ptp(coords @ d)) + 10
    centres = np.arange(lo + spacing / 2, hi, spacing)[:, None] * n
    lines = np.asarray(shapely.linestrings(np.stack([centres - (reach * 2 + 1e4) * d, centres + 1e4 * d], axis=1)))
    a, b = _piece_ends(area, lines)
    forward = ((b - a) @ d > 0)[:, None]
    near, far = np.where(forward, a, b), np.where(forward, b, a)
    return _strips(far + k * (near - far), far, spacing, area)


def _piece_ends(area: Polygon, lines: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where each piece of ``area`` cut by each of ``lines`` starts and ends: two (pieces, 2) arrays."""
    pieces = shapely.get_parts(shapely.intersection(area, lines))
    pieces = pieces[(shapely.get_type_id(pieces) == 1) & (shapely.length(pieces) > 0)]  # line strings
    return shapely.get_coordinates(shapely.get_point(pieces, 0)), shapely.get_coordinates(shapely.get_point(pieces, -1))


def _strips(start: np.ndarray, end: np.ndarray, width: float, area: Polygon) -> np.ndarray:
    """Flat-capped strips ``width`` wide from each ``start`` to each ``end`` (two (n, 2)
    arrays), clipped to ``area``."""
    length = np.hypot(*(end - start).T)
    start, end, length = start[length > 0], end[length > 0], length[length > 0]
    side = (end - start) / length[:, None] @ np.array([[0.0, 1.0], [-1.0, 0.0]]) * width / 2
    return np.asarray(
        shapely.intersection(
            shapely.polygons(np.stack([start + side, end + side, end - side, start - side], axis=1)), area
        )
    )


def cells_iou(shade: BaseGeometry, cells: np.ndarray) -> float:
    """IoU of a shade and an oracle given as an array of cells that do not overlap one another.
    The cells are clipped in runs of neighbours, each against the shade cut to the run's box:
    a clip costs what the shade has there, not all of its vertices."""
    common = 0.0
    for run in np.array_split(cells, max(1, len(cells) // 32)):
        near = shapely.clip_by_rect(shade, *shapely.total_bounds(run))
        common += float(shapely.area(shapely.intersection(run, near)).sum())
    return common / (shade.area + float(shapely.area(cells).sum()) - common)


def clicks(area: Polygon, count: int = 5) -> list[tuple[float, float]]:
    """Points spread over the area (deterministic), well inside it."""
    inner = area.buffer(-8)
    x0, y0, x1, y1 = inner.bounds
    found = []
    for u, v in itertools.product(np.linspace(0.1, 0.9, 9), repeat=2):
        p = Point(x0 + u * (x1 - x0), y0 + v * (y1 - y0))
        if inner.contains(p):
            found.append((p.x, p.y))
    picks = np.linspace(0, len(found) - 1, count).round().astype(int)
    return [found[i] for i in picks]


@pytest.mark.parametrize("sun", SUNS, ids=["sun-135-40", "sun-20-30"])
@pytest.mark.parametrize("name", sorted(SHAPES))
def test_a_non_convex_area_gets_one_shade_from_any_click_and_it_is_eq1_on_every_chord(write_svg_file, name, sun):
    drawing = svgshade.read_svg(write_svg_file(outline_svg(SHAPES[name]), viewbox="0 0 400 400"))
    area = Analysis(drawing).inkmap().area_at(clicks(SHAPES[name].buffer(-3))[0]).polygon
    points = clicks(SHAPES[name].buffer(-3))
    shades = [svgshade.build_shade(drawing, sun, p, construction="chords").geometry for p in points]
    for a, b in itertools.combinations(shades, 2):
        assert iou(a, b) >= 0.95
    assert cells_iou(shades[0], oracle(area, sun)) >= 0.85


@pytest.mark.parametrize("sun", SUNS, ids=["sun-135-40", "sun-20-30"])
@pytest.mark.parametrize("name", sorted(SHAPES))
def test_the_surface_shade_is_the_same_from_any_click(write_svg_file, name, sun):
    drawing = svgshade.read_svg(write_svg_file(outline_svg(SHAPES[name]), viewbox="0 0 400 400"))
    shades = [svgshade.build_shade(drawing, sun, p).geometry for p in clicks(SHAPES[name].buffer(-3))]
    assert not shades[0].is_empty
    for a, b in itertools.combinations(shades, 2):
        assert iou(a, b) >= 0.99


@pytest.mark.parametrize("sun", SUNS, ids=["sun-135-40", "sun-20-30"])
@pytest.mark.parametrize("shape", ["disc", "ellipse"])
def test_the_walk_and_the_whole_area_shade_agree_on_convex_areas(shape, sun):
    from svgshade.geometry.areas import make_area
    from svgshade.shading.engine import shade_in_area

    polygon = Point(0, 0).buffer(100, quad_segs=64)
    if shape == "ellipse":
        polygon = shapely.affinity.rotate(shapely.affinity.scale(polygon, 1.6, 0.7), 25)
    area = make_area((0.0, 0.0), polygon)
    walked = shade_in_area(area, sun, construction="walk")
    swept = shade_in_area(area, sun, construction="chords")
    assert swept.fraction == pytest.approx(walked.fraction, rel=0.01)
    assert swept.fraction == pytest.approx(eq1_fraction(sun.elevation), rel=0.02)


def _elongation(polygon: BaseGeometry) -> float:
    """The long side of the polygon's smallest enclosing rectangle over its short side."""
    corners = shapely.get_coordinates(polygon.minimum_rotated_rectangle)[:3]
    sides = np.hypot(*np.diff(corners, axis=0).T)
    return float(sides.max() / max(sides.min(), 1e-9))


@st.composite
def star_or_polygon(draw):
    """A random star-shaped outline around (0, 0), or the hull of random points."""
    n = draw(st.integers(5, 14))
    if draw(st.booleans()):
        angles = np.sort(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n, unique=True)))
        radii = np.array(draw(st.lists(st.floats(30, 100), min_size=n, max_size=n)))
        polygon: BaseGeometry = Polygon(np.c_[radii * np.cos(angles), radii * np.sin(angles)]).buffer(0)
    else:
        pts = draw(st.lists(st.tuples(st.floats(-100, 100), st.floats(-100, 100)), min_size=n, max_size=n))
        polygon = shapely.MultiPoint(pts).convex_hull
    assume(polygon.geom_type == "Polygon" and polygon.area > 2000)
    return polygon


@pytest.mark.property
@settings(
    max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much]
)
@given(
    polygon=star_or_polygon(),
    azimuth=st.floats(0, 360),
    elevation=st.floats(5, 80),
    a=st.tuples(st.floats(0, 1), st.floats(0, 1)),
    b=st.tuples(st.floats(0, 1), st.floats(0, 1)),
)
def test_two_clicks_in_one_area_give_the_same_shade(polygon, azimuth, elevation, a, b):
    from svgshade.geometry.areas import make_area
    from svgshade.shading.engine import shade_in_area

    x0, y0, x1, y1 = polygon.bounds
    seeds = [(x0 + u * (x1 - x0), y0 + v * (y1 - y0)) for u, v in (a, b)]
    with np.errstate(divide="ignore", invalid="ignore"):  # GEOS's float warnings on a spiky random star
        inner = polygon.buffer(-1)
    assume(all(inner.contains(Point(s)) for s in seeds))
    sun = svgshade.Sun(azimuth, elevation)
    first, second = (shade_in_area(make_area(s, polygon), sun).geometry for s in seeds)
    # Beside a straight edge the surface is flatter than a sphere: a light within 25 degrees
    # of the drawing's normal may shade nothing there (a triangle whose far side is a corner,
    # at elevation 69), and a thin wedge lit along its length shades only its tip, crumbs or
    # nothing (docs/constructions.md, what the surface gets wrong).
    if elevation < 65 and _elongation(polygon) <= 3.0:  # 65 is 25 degrees from the normal
        assert not first.is_empty
    assert first.is_empty == second.is_empty
    assert first.is_empty or iou(first, second) >= 0.95


def test_the_walk_is_kept_as_an_option_and_differs_on_a_u(write_svg_file, run, tmp_path):
    path = write_svg_file(outline_svg(SHAPES["U"]), viewbox="0 0 400 400")
    whole, walked = tmp_path / "whole.svg", tmp_path / "walked.svg"
    for out, extra in ((whole, []), (walked, ["--walk"])):
        code, _, err = run("shade", path, "-o", out, "--sun", "180,40", "--seed", "130,200", *extra)
        assert code == 0, err
    drawing = svgshade.read_svg(path)
    full = svgshade.build_shade(drawing, svgshade.Sun(180, 40), (130, 200))
    lobe = svgshade.build_shade(drawing, svgshade.Sun(180, 40), (130, 200), construction="walk")
    assert full.geometry.area > 1.5 * lobe.geometry.area  # the walk shades only the clicked arm
    assert whole.read_bytes() != walked.read_bytes()


def test_an_empty_shade_is_said_and_marked_empty(write_svg_file, run, tmp_path):
    import json

    path = write_svg_file(outline_svg(SHAPES["star"]), viewbox="0 0 400 400", name="star.svg")
    code, _, err = run("shade", path, "-o", tmp_path / "o.svg", "--sun", "0,90", "--seed", "200,200")
    assert code == 0
    assert "shade 'shade-1', frame 1 (star.svg): empty (the light faces the drawing)" in err
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [star.svg]\noutput: out\nlight: {sun: {azimuth: 0, elevation: 90}}\n"
        "shades: [{name: star, seeds: [{frame: 1, at: [200, 200]}]}]\n"
    )
    code, _, err = run("run", job)
    assert code == 0, err
    assert "shade 'star', frame 1 (star.svg): empty (the light faces the drawing)" in err
    row = json.loads((tmp_path / "out" / "report.json").read_text())["frames"][0]["shades"][0]
    assert (row["status"], row["fraction"], row["lines"]) == ("empty", 0.0, 1)


def test_a_job_reports_each_shades_fraction_and_lines(write_svg_file, tmp_path):
    import json

    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    write_svg_file(outline_svg(SHAPES["U"]), viewbox="0 0 400 400", name="u.svg")
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [u.svg]\noutput: out\nlight: {sun: {azimuth: 180, elevation: 40}}\n"
        "shades:\n  - {name: u, seeds: [{frame: 1, at: [130, 200]}]}\n"
        "  - {name: w, walk: true, seeds: [{frame: 1, at: [130, 200]}]}\n"
    )
    rows = json.loads(run_job(load_job(job)).report.read_text())["frames"][0]["shades"]
    assert rows[0]["lines"] >= 2  # the U's two arms (and its base)
    assert rows[0]["fraction"] > 1.5 * rows[1]["fraction"]


def point_oracle(area: Polygon, light: svgshade.PointLight, spacing: float = 0.5) -> np.ndarray:
    """Eq. 1 on every chord through the light's foot: each piece of each line through it
    (0.5 apart at the farthest wall), its far k of it, theta at the piece's middle. Returned
    as the cell of the fan each shaded run stands for (half a line's angle either side of
    it): the cells tile the fan without overlapping (:func:`cells_iou`)."""
    foot = np.array([light.x, light.y])
    coords = np.asarray(area.exterior.coords)
    reach = float(np.hypot(*(coords - foot).T).max()) + 10
    u = np.array([[math.cos(phi), math.sin(phi)] for phi in np.arange(0, math.pi, spacing / reach)])
    a, b = _piece_ends(area, np.asarray(shapely.linestrings(np.stack([foot - reach * u, foot + reach * u], axis=1))))
    across = ((a - foot) * (b - foot)).sum(axis=1) < 0  # the foot is on this piece (all three on one line)
    a_nearer = (np.hypot(*(a - foot).T) <= np.hypot(*(b - foot).T))[:, None]
    # A piece through the foot is two halves, each from the foot to one of its ends.
    near = np.concatenate([np.where(across[:, None], foot, np.where(a_nearer, a, b)), np.tile(foot, (across.sum(), 1))])
    far = np.concatenate([np.where(across[:, None], a, np.where(a_nearer, b, a)), b[across]])
    middle = np.hypot(*((near + far) / 2 - foot).T)
    k = (1 - np.cos(np.arctan2(middle, light.z))) / 2
    start = far + k[:, None] * (near - far)
    inner, outer = np.hypot(*(start - foot).T), np.hypot(*(far - foot).T)
    angle = np.arctan2(far[:, 1] - foot[1], far[:, 0] - foot[0])
    half = spacing / reach / 2
    left = np.c_[np.cos(angle - half), np.sin(angle - half)]
    right = np.c_[np.cos(angle + half), np.sin(angle + half)]
    corners = foot + np.stack(
        [inner[:, None] * left, outer[:, None] * left, outer[:, None] * right, inner[:, None] * right], axis=1
    )
    return shapely.intersection(shapely.polygons(corners[outer > inner]), area)


LAMPS = [svgshade.PointLight(450, -100, 300), svgshade.PointLight(130, 200, 150)]


@pytest.mark.parametrize("construction", ["chords", "surface"])
@pytest.mark.parametrize("lamp", LAMPS, ids=["lamp-outside", "lamp-over-the-u"])
@pytest.mark.parametrize("name", ["U", "crescent", "star"])
def test_under_a_point_light_too_the_click_only_picks_the_area(write_svg_file, name, lamp, construction):
    drawing = svgshade.read_svg(write_svg_file(outline_svg(SHAPES[name]), viewbox="0 0 400 400"))
    points = clicks(SHAPES[name].buffer(-3))
    area = Analysis(drawing).inkmap().area_at(points[0]).polygon
    shades = [svgshade.build_shade(drawing, lamp, p, construction=construction).geometry for p in points]
    assert not shades[0].is_empty
    for a, b in itertools.combinations(shades, 2):
        assert iou(a, b) >= (0.95 if construction == "chords" else 0.99)
    if construction == "chords":
        assert cells_iou(shades[0], point_oracle(area, lamp)) >= 0.85


def test_a_thin_wedge_lit_along_its_length_shades_only_its_tip():
    """The README's "thin wedges": the surface shades the far tip alone, the chords every chord."""
    from svgshade.geometry.areas import make_area
    from svgshade.shading.engine import shade_in_area

    wedge = Polygon([(-98, 0), (0, 23), (76, 0)])
    sun = svgshade.Sun(0, 52)  # from the right: the far tip is the left one
    surface = shade_in_area(make_area((-11.0, 11.5), wedge), sun).geometry
    chords = shade_in_area(make_area((-11.0, 11.5), wedge), sun, construction="chords")
    assert surface.area < 0.01 * wedge.area
    assert surface.is_empty or surface.centroid.x < -60
    assert chords.fraction == pytest.approx(eq1_fraction(52), rel=0.05)
