"""The surface construction (issue 23) against the sphere's maths and chord-by-chord Eq. 1.

Oracles, none of them the engine's:
- on a disc, the hemisphere's ``n . l < 0`` in closed form: the far half of the disc
  outside the ellipse of semi-axes ``R cos(theta)`` along the light and ``R`` across it;
  that is Eq. 1 on every chord (``paper-notes.md``);
- on other forms, Eq. 1 chord by chord: lines along the light cut by shapely, each chord's
  shaded length measured on the shade as built;
- a lamp over a disc's centre: the sphere's terminator under the paper's light model (the
  inclination taken at the canvas point), ``r^2 = Z sqrt(R^2 - r^2)``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.base import BaseGeometry

import svgshade
from benchmarks.common import lobed_ring
from helpers import eq1_fraction, iou, svg_text
from svgshade.geometry.areas import make_area
from svgshade.shading.engine import JOIN_FRACTION, shade_in_area

R = 59.0  # the disc's inner radius: r 60, stroke 2
DISC = '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
EYE = '<circle cx="118" cy="92" r="9" fill="#222"/>'


def drawing_of(tmp_path, body, name="d.svg"):
    path = tmp_path / name
    path.write_text(svg_text(body))
    return svgshade.read_svg(path)


def sphere_crescent(sun: svgshade.Sun, centre=(100.0, 100.0), radius=R) -> BaseGeometry:
    """The hemisphere's n . l < 0, in closed form."""
    d = sun.direction
    angle = math.degrees(math.atan2(d[1], d[0]))
    far_half = (
        Point(0, 0).buffer(radius, quad_segs=256).intersection(shapely.box(0, -2 * radius, 2 * radius, 2 * radius))
    )
    lit_core = affinity.scale(Point(0, 0).buffer(1, quad_segs=256), radius * math.cos(sun.theta), radius)
    return affinity.translate(affinity.rotate(far_half.difference(lit_core), angle, origin=(0, 0)), *centre)


def chord_errors(form: Polygon, shade: BaseGeometry, sun: svgshade.Sun, lines: int = 200) -> np.ndarray:
    """On each chord of ``form`` along the light, |shaded share - Eq. 1's share|, (m,)."""
    d = sun.direction
    n = np.array([-d[1], d[0]])
    coords = np.asarray(form.exterior.coords)
    lo, hi = (coords @ n).min(), (coords @ n).max()
    reach = 4 * float(np.ptp(coords @ d)) + 1
    errors = []
    for offset in np.linspace(lo, hi, lines + 2)[1:-1]:
        chord = form.intersection(LineString([offset * n - reach * d, offset * n + reach * d]))
        if chord.is_empty or chord.length <= 0:
            continue
        errors.append(abs(chord.intersection(shade).length / chord.length - eq1_fraction(sun.elevation)))
    return np.array(errors)


@pytest.mark.parametrize("azimuth", [0, 70, 135, 200, 290])
@pytest.mark.parametrize("elevation", [25, 40, 60])
def test_on_a_disc_the_shade_is_the_spheres_crescent(tmp_path, azimuth, elevation):
    sun = svgshade.Sun(azimuth, elevation)
    shade = svgshade.build_shade(drawing_of(tmp_path, DISC), sun, (100, 100))
    oracle = sphere_crescent(sun)
    assert shade.fraction == pytest.approx(eq1_fraction(elevation), rel=0.03)
    assert iou(shade.geometry, oracle) >= 0.97
    assert shade.geometry.geom_type == "Polygon"  # one piece


@pytest.mark.parametrize(
    "sun", [svgshade.Sun(0, 25), svgshade.Sun(90, 40), svgshade.Sun(135, 40), svgshade.Sun(200, 60)]
)
def test_on_an_ellipse_the_shade_is_eq1_chord_by_chord_within_5_percent(sun):
    """A 3:2 ellipse. Eq. 1 takes every chord's cross-section for a circle, which no one
    surface can give in every direction of an elongated form: the median chord is within
    5% of the chord's length, the worst within 10%."""
    form = affinity.scale(Point(0, 0).buffer(1, quad_segs=256), 60, 40)
    shade = shade_in_area(make_area((0.0, 0.0), form), sun)
    errors = chord_errors(form, shade.geometry, sun)
    assert np.median(errors) <= 0.05
    assert np.percentile(errors, 90) <= 0.10


@pytest.mark.parametrize("elevation", [25, 40, 60])
@pytest.mark.parametrize("azimuth", [90, 270, 60])
def test_a_capsule_lit_across_is_eq1_on_every_chord(azimuth, elevation):
    """Across a long part the surface's cross-section is a circle: Eq. 1 exactly, chord by
    chord: within 5% of each chord's length on nine chords in ten, the caps' included."""
    form = LineString([(-50, 0), (50, 0)]).buffer(30, quad_segs=64)
    sun = svgshade.Sun(azimuth, elevation)
    shade = shade_in_area(make_area((0.0, 0.0), form), sun)
    errors = chord_errors(form, shade.geometry, sun)
    assert np.median(errors) <= 0.035
    assert np.percentile(errors, 90) <= 0.05


def test_the_chords_construction_keeps_eq1_exactly_where_the_surface_does_not():
    """Along its length a capsule's cross-section is no circle: the surface shades its far
    cap only, Eq. 1 on every chord shades every chord's far share. Both are kept."""
    form = LineString([(-50, 0), (50, 0)]).buffer(30, quad_segs=64)
    sun = svgshade.Sun(0, 40)
    surface = shade_in_area(make_area((0.0, 0.0), form), sun)
    chords = shade_in_area(make_area((0.0, 0.0), form), sun, construction="chords")
    assert chords.fraction == pytest.approx(eq1_fraction(40), rel=0.02)
    assert surface.fraction < 0.8 * chords.fraction
    assert surface.geometry.centroid.x < -30  # the far cap (the light comes from the right)


def test_a_surface_shades_line_is_eq1_on_the_sweeps_own_chords_unsmoothed():
    """A surface shade's line is what propagation reads, not its border: Eq. 1's S on each
    chord of the sweep's longest run, as computed (no Eq. 2 filter, which would move them off
    their chords), its chords the sweep's own lines only (none carried past its ends, which
    lie a fraction of a spacing outside the first and last)."""
    form = Point(0, 0).buffer(40, quad_segs=64)
    sun = svgshade.Sun(30, 50)
    surface = shade_in_area(make_area((0.0, 0.0), form), sun)
    chords = shade_in_area(make_area((0.0, 0.0), form), sun, construction="chords")
    assert np.array_equal(surface.points, surface.raw_points)
    k = (1 - math.cos(math.radians(90 - 50))) / 2  # Eq. 1's share, the inclination 40 degrees
    np.testing.assert_allclose(surface.raw_points, surface.far + k * (surface.near - surface.far), atol=1e-9)
    np.testing.assert_allclose(surface.far, chords.far)  # the chords' own core: the same chords
    assert not np.allclose(chords.points, chords.raw_points)  # the chords' border is filtered


def test_a_lamp_over_the_centre_shades_the_spheres_ring(tmp_path):
    z = 60.0
    shade = svgshade.build_shade(drawing_of(tmp_path, DISC), svgshade.PointLight(100, 100, z), (120, 100))
    inner = math.sqrt((-(z**2) + math.sqrt(z**4 + 4 * z**2 * R**2)) / 2)  # r^2 = Z sqrt(R^2 - r^2)
    ring = Point(100, 100).buffer(R, quad_segs=256).difference(Point(100, 100).buffer(inner, quad_segs=256))
    assert iou(shade.geometry, ring) >= 0.95
    assert isinstance(shade.geometry, Polygon)
    assert len(shade.geometry.interiors) == 1  # one ring round the rim


def test_a_lamp_beside_the_disc_shades_its_far_side_more_as_it_lowers(tmp_path):
    drawing = drawing_of(tmp_path, DISC)
    high = svgshade.build_shade(drawing, svgshade.PointLight(300, 100, 400), (100, 100))
    low = svgshade.build_shade(drawing, svgshade.PointLight(300, 100, 100), (100, 100))
    behind = svgshade.build_shade(drawing, svgshade.PointLight(400, 100, -100), (100, 100))
    assert 0 < high.fraction < low.fraction < 0.5 < behind.fraction
    assert low.geometry.centroid.x < 100


@pytest.mark.parametrize("elevation", [25, 40, 60])
def test_a_concave_shade_is_the_inverted_surfaces_crescent_on_the_near_side(tmp_path, elevation):
    sun = svgshade.Sun(200, elevation)
    shade = svgshade.build_shade(drawing_of(tmp_path, DISC), sun, (100, 100), concave=True)
    mirrored = affinity.rotate(sphere_crescent(sun), 180, origin=(100, 100))
    assert iou(shade.geometry, mirrored) >= 0.97


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(0, 30), svgshade.Sun(250, 55)])
def test_a_detail_never_shapes_the_surface_the_shade_passes_under_it(tmp_path, sun):
    """An eye on the disc: the shade is the plain disc's, with the eye cut out where it is
    drawn on top: no band on the eye's lit side, no patch beside it."""
    plain = svgshade.build_shade(drawing_of(tmp_path, DISC, "plain.svg"), sun, (80, 120))
    with_eye = svgshade.build_shade(drawing_of(tmp_path, DISC + EYE, "eye.svg"), sun, (80, 120))
    eye = Point(118, 92).buffer(9)
    expected = plain.geometry.difference(eye)
    assert with_eye.geometry.symmetric_difference(expected).area <= 0.01 * plain.geometry.area


def test_the_shade_is_the_same_wherever_the_click_is(tmp_path):
    drawing = drawing_of(tmp_path, DISC + EYE)
    sun = svgshade.Sun(135, 40)
    shades = [svgshade.build_shade(drawing, sun, seed).geometry for seed in [(100, 100), (70, 130), (130, 70)]]
    assert all(iou(shades[0], other) >= 0.99 for other in shades[1:])


def test_a_form_is_inflated_once_and_a_relight_only_rethresholds_it(tmp_path, monkeypatch):
    import svgshade.geometry.areas
    import svgshade.geometry.surface

    drawing = svgshade.Analysis(drawing_of(tmp_path, DISC))  # what is found on it, kept
    inflated = []

    def counted(form, creases=None, parts=None):
        inflated.append(form)
        return svgshade.geometry.surface.inflate(form, creases=creases, parts=parts)

    monkeypatch.setattr(svgshade.geometry.areas, "inflate", counted)
    first = svgshade.build_shade(drawing, svgshade.Sun(135, 40), (100, 100))
    again = svgshade.build_shade(drawing, svgshade.Sun(20, 55), (70, 130))
    lamp = svgshade.build_shade(drawing, svgshade.PointLight(300, 0, 100), (110, 90))
    assert len(inflated) == 1
    assert first.area.form is again.area.form is lamp.area.form
    assert iou(again.geometry, sphere_crescent(svgshade.Sun(20, 55))) >= 0.97


def test_a_ring_shaped_form_is_a_torus_not_a_disc():
    """A hole that bounds the form (a ring's, not a detail's) is silhouette too: the shade
    runs along both its rims."""
    ring = Point(0, 0).buffer(80, quad_segs=64).difference(Point(0, 0).buffer(50, quad_segs=64))
    assert isinstance(ring, Polygon)
    shade = shade_in_area(make_area((65.0, 0.0), ring, detail_fraction=0.1), svgshade.Sun(0, 40))  # from the right
    # Shaded: the outer rim's far side, and the hole's rim on the light's side (it faces the hole).
    assert shade.geometry.distance(Point(-78, 0)) < 2.0
    assert shade.geometry.distance(Point(52, 0)) < 2.0
    # Lit: the outer rim facing the light, and the hole's rim across from it.
    assert not shade.geometry.intersects(Point(78, 0).buffer(2))
    assert not shade.geometry.intersects(Point(-52, 0).buffer(2))


def test_scale_invariance(tmp_path):
    """The same drawing in a 36-unit box: the same shade, scaled."""
    k = 36 / 200
    body = f'<g transform="scale({k})">{DISC}{EYE}</g>'
    reference = svgshade.build_shade(drawing_of(tmp_path, DISC + EYE, "ref.svg"), svgshade.Sun(200, 40), (80, 120))
    path = tmp_path / "small.svg"
    path.write_text(svg_text(body, viewbox="0 0 36 36"))
    small = svgshade.build_shade(svgshade.read_svg(path), svgshade.Sun(200, 40), (80 * k, 120 * k))
    scaled = affinity.scale(reference.geometry, k, k, origin=(0, 0))
    assert iou(small.geometry, scaled) >= 0.99


def test_merged_parts_get_a_dome_each():
    """One paint running from a head into a body (a teddy drawn as one shape): each blob
    is inflated as its own dome, so lit from the right each has its own crescent, as wide
    on its middle row as Eq. 1 says of its own chord there."""
    head, body = Point(100, 60).buffer(40, quad_segs=64), Point(100, 150).buffer(60, quad_segs=64)
    bear = head.union(body)
    assert isinstance(bear, Polygon)
    sun = svgshade.Sun(0, 40)  # from the right: the far sides are on the left
    shade = shade_in_area(make_area((100.0, 150.0), bear), sun).geometry
    for centre, radius in (((100, 60), 40), ((100, 150), 60)):
        row = LineString([(centre[0] - radius - 1, centre[1]), (centre[0], centre[1])]).intersection(shade)
        assert row.length == pytest.approx(2 * radius * eq1_fraction(40), rel=0.15)
    assert shade.geom_type == "Polygon"  # the two crescents meet at the neck: one piece


SQUARE = make_area((50.0, 50.0), Polygon([(0, 0), (100, 0), (100, 100), (0, 100)]))


def test_a_crack_between_pieces_is_filled_and_the_fill_ends_with_it():
    """Two pieces of a shade side by side, a crack 0.2 wide between them (issue 23): the clean
    shade is one piece that covers the crack, and the fill ends where the crack does. A lens
    of all that lies within the crack reach of both ran on past the crack's ends, a knob on
    the shade's edge."""
    from svgshade.shading.engine import _clean

    left, right = shapely.box(20, 20, 49.9, 80), shapely.box(50.1, 20, 80, 60)
    reach = JOIN_FRACTION * math.hypot(60, 60)
    clean = _clean(shapely.multipolygons([left, right]), SQUARE)
    assert clean.geom_type == "Polygon"
    assert clean.covers(shapely.box(49.9, 20.5, 50.1, 59.5))  # the crack, but for its ends' fillets
    assert clean.difference(shapely.box(20, 20, 80, 80)).area == 0  # no knob past the crack's open end
    beside = shapely.box(49.9, 60, 50.1, 80)  # past its end in the corner: a fillet at most
    assert clean.intersection(beside).difference(shapely.box(49.9, 60, 50.1, 60 + reach)).area < 1e-9


def test_tips_close_together_are_joined_by_a_bridge_the_size_of_their_gap():
    """Two pieces whose tips come within 0.3 of each other (crescents meeting at a neck): one
    piece, joined by a bridge a few gap widths across, not by one the whole reach across."""
    from svgshade.shading.engine import _clean

    upper, lower = Polygon([(30, 20), (70, 20), (50, 49.85)]), Polygon([(50, 50.15), (70, 80), (30, 80)])
    clean = _clean(shapely.multipolygons([upper, lower]), SQUARE)
    assert clean.geom_type == "Polygon"
    assert clean.area - upper.area - lower.area < (4 * 0.3) ** 2


def test_pieces_that_touch_are_filled_only_in_the_hollows_beside_the_point():
    """Pieces meeting at a point (a terminator through a stripe's tip) need no lens: what lay
    within the crack reach of both was a disc round the point, a knob on the shade's edge.
    Only the narrow hollows either side of the point are filled."""
    from svgshade.shading.engine import _clean

    upper, lower = Polygon([(30, 20), (70, 20), (50, 50)]), Polygon([(50, 50), (70, 80), (30, 80)])
    reach = JOIN_FRACTION * math.hypot(40, 60)
    clean = _clean(shapely.multipolygons([upper, lower]), SQUARE)
    assert clean.area - upper.area - lower.area < 0.2 * math.pi * reach**2


def test_a_pose_drawn_again_is_inflated_once_a_run_and_shades_the_same(tmp_path, monkeypatch):
    """The bundled bounce mirrors its way down on its way up (six poses, twelve frames): a
    job's run inflates each pose once, and its frames come out byte for byte as when every
    frame inflates its own."""
    import shutil

    import svgshade.geometry.surface
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    bounce = Path(svgshade.__file__).parent / "data" / "bounce"
    inflated: list[BaseGeometry] = []
    plain_inflate = svgshade.geometry.surface.inflate

    def counted(form, cells=None, creases=None, parts=None):
        inflated.append(form)
        return plain_inflate(form, cells, creases, parts)

    outputs = {}
    for memo in ("kept", "none"):
        shutil.copytree(bounce, tmp_path / memo)
        with monkeypatch.context() as patch:
            patch.setattr(svgshade.geometry.surface, "inflate", counted)
            if memo == "none":
                patch.setattr(
                    svgshade.geometry.surface.SurfaceMemo,
                    "inflated",
                    lambda self, form, creases=None, parts=None: counted(form, creases=creases, parts=parts),
                )
            inflated.clear()
            run_job(load_job(tmp_path / memo / "job.yaml"))
        outputs[memo] = {p.name: p.read_bytes() for p in sorted((tmp_path / memo / "out").glob("*.svg"))}
        assert len(inflated) == (6 if memo == "kept" else 12)
    assert len(outputs["kept"]) == 12
    assert outputs["kept"] == outputs["none"]


def test_a_memo_keeps_a_surface_by_the_forms_exact_coordinates():
    from svgshade.geometry.surface import SurfaceMemo

    memo = SurfaceMemo(size=2)
    disc = Point(0, 0).buffer(40, quad_segs=32)
    first = memo.inflated(disc)
    assert memo.inflated(shapely.from_wkb(shapely.to_wkb(disc))) is first  # another object, the same form
    moved = memo.inflated(affinity.translate(disc, 1e-9, 0))  # moved by a hair: its own surface
    assert moved is not first
    assert memo.inflations == 2
    memo.inflated(Point(0, 0).buffer(10))
    assert memo.inflated(disc) is not first  # the least recently used went first


@pytest.mark.parametrize(
    "form",
    [
        Polygon(lobed_ring(400, 0.0, 0.0, 45.0)),
        Polygon([(0, 0), (100, 0), (100, 30), (30, 30), (30, 100), (0, 100)]),
        Point(0, 0).buffer(50).difference(Point(5, 0).buffer(20)),
    ],
    ids=["lobed", "L", "ring"],
)
def test_each_link_meets_the_silhouette_where_it_first_leaves_the_form(form):
    """The silhouette's crossings of the grid's links, found by scanlines, against shapely:
    each lies on the outline, and the link is inside the form up to it."""
    from svgshade.geometry import surface

    shape = surface._oriented(form)
    x0, y0, x1, y1 = shape.bounds
    h = max(x1 - x0, y1 - y0) / 40
    xs, ys = x0 + h * np.arange(-2, 44), y0 + h * np.arange(-2, 44)
    gx, gy = np.meshgrid(xs, ys)
    inside = np.asarray(shapely.contains_xy(shape, gx, gy))
    r, c, dr, dc = surface._outward_links(inside)
    theta, normal = surface._Silhouette.of(shape).link_crossings(xs, ys, r, c, dr, dc)
    found = ~np.isnan(theta)
    assert found.mean() > 0.8
    start = np.stack([gx[r, c], gy[r, c]], axis=1)[found]
    step = np.stack([dc, dr], axis=1)[found] * h
    at = start + theta[found, None] * step
    assert shapely.distance(shape.boundary, shapely.points(at)).max() < 1e-9
    short_of = start + (theta[found, None] - 1e-6) * step
    assert shapely.contains_xy(shape, short_of[:, 0], short_of[:, 1]).all()
    assert np.allclose(np.hypot(*normal[found].T), 1.0)


def off_the_hemisphere(built, radius: float, within: float) -> float:
    """How far a surface inflated from a disc of ``radius`` at the origin is from the
    hemisphere's in-plane normal ``p / radius``, at its nodes nearer the centre than ``within``."""
    gx, gy = built.grid
    inner = np.hypot(gx, gy) < within
    return float(max(np.abs(built.nx - gx / radius)[inner].max(), np.abs(built.ny - gy / radius)[inner].max()))


def test_a_convex_form_is_inflated_as_drawn():
    """A convex form has no notch to close, so its outline is inflated as drawn: on a
    64-gon disc the in-plane normal is the hemisphere's ``p / R`` to within 1e-3 everywhere
    inside (closing it first moved its vertices, and the normals by 1e-2)."""
    from svgshade.geometry import surface

    built = surface.inflate(Point(0, 0).buffer(40, quad_segs=16))
    assert off_the_hemisphere(built, 40, within=39.5) < 1e-3


def test_a_corner_keeps_each_sides_own_normal():
    """Where the outline turns sharply (a box's corner, a wedge's tip) each side keeps its
    own normal up to the corner; where it bends gently (a flattened curve) the normal turns
    smoothly through the vertex."""
    from svgshade.geometry import surface

    box = surface._Silhouette.of(surface._oriented(Polygon([(0, 0), (100, 0), (100, 50), (0, 50)])))
    along = np.full(len(box.start), 0.05)  # a twentieth of each side from its start corner
    outward = box.normal_at(np.arange(len(box.start)), along)
    edge = box.end - box.start
    own = np.stack([edge[:, 1], -edge[:, 0]], axis=1) / np.hypot(*edge.T)[:, None]
    assert np.allclose(outward, own)
    disc = surface._Silhouette.of(surface._oriented(Point(0, 0).buffer(10, quad_segs=16)))
    start = disc.normal_at(np.arange(len(disc.start)), np.zeros(len(disc.start)))
    assert np.allclose(start, disc.start / 10, atol=1e-9)  # the vertex's own radial normal


def test_an_ellipse_starts_near_its_answer(monkeypatch):
    """The solve starts from the cubic harmonic polynomial nearest the silhouette's normals:
    on a 1.25:0.8 ellipse it is within 0.03 of the solved field (a linear start is 0.11
    off), so a squashed ball takes a few steps, not dozens."""
    from svgshade.geometry import surface

    ellipse = affinity.scale(Point(0, 0).buffer(40, quad_segs=32), 1.25, 0.8)
    solved = surface.inflate(ellipse)
    monkeypatch.setattr(surface, "SOLVER_STEPS", 0)
    started = surface.inflate(ellipse)
    inside = np.asarray(shapely.contains_xy(ellipse, *solved.grid))
    assert np.abs(started.nx - solved.nx)[inside].max() < 0.03
    assert np.abs(started.ny - solved.ny)[inside].max() < 0.03


def test_links_to_the_outlines_extreme_vertex_need_no_halving(monkeypatch):
    """The grid's nodes lie on the form's bounds, so a ball's extreme vertices can sit on
    grid nodes, a rounding error from a link's end: the scanline still finds the links'
    crossings there, without halving a link (the bundled bounce's balls, as read)."""
    import re
    from importlib import resources

    from svgshade.geometry import surface

    def refuse(*_args):
        raise AssertionError("a link was halved")

    monkeypatch.setattr(surface, "_crossing", refuse)
    frames = Path(str(resources.files("svgshade.data") / "bounce" / "frames"))
    for frame in sorted(frames.glob("*.svg")):
        text = frame.read_text()
        centre = [float(m[1]) for m in (re.search(rf'{axis}="([0-9.]+)"', text) for axis in ("cx", "cy")) if m]
        area = svgshade.Analysis(svgshade.read_svg(frame)).inkmap().area_at(centre)
        surface.inflate(area.form.silhouette)


def test_on_a_disc_the_solve_starts_at_its_answer(monkeypatch):
    """The solve starts from the harmonic polynomial nearest the silhouette's normals: on a
    disc that is the hemisphere's own ``p / R``, so no conjugate-gradient step is needed."""
    from svgshade.geometry import surface

    monkeypatch.setattr(surface, "SOLVER_STEPS", 0)
    built = surface.inflate(Point(0, 0).buffer(40, quad_segs=128))
    assert off_the_hemisphere(built, 40, within=38) < 2e-3


def test_a_form_thinner_than_the_grid_inflates_flat_and_shades_nothing():
    """A sliver so thin that no grid node lies inside it (the fuzzer's mutated Twemoji drawing
    found one): a flat surface, an empty shade, no crash."""
    from shapely.geometry import Polygon

    sliver = Polygon([(0, 0), (100, 0.01), (100, 0.03)])
    surface = svgshade.geometry.surface.inflate(sliver)
    assert not np.any(surface.nx)
    assert not np.any(surface.ny)
    assert surface.region(svgshade.Sun(90, 30)).is_empty


@pytest.mark.parametrize(
    "shape",
    [
        Point(0, 0).buffer(40),
        affinity.scale(Point(0, 0).buffer(40), 3, 1),
        LineString([(0, 0), (200, 0)]).buffer(8, cap_style="flat"),
        LineString([(0, 0), (100, 0), (100, 100)]).buffer(15),
        Polygon(lobed_ring(400, 0, 0, 45)),
    ],
    ids=["disc", "ellipse", "bar", "bent-arm", "lobed"],
)
def test_the_radius_bound_is_never_below_the_heights_radius_and_close_on_round_forms(shape):
    """:func:`radius_bounds` stands in for the heights' radius where only a bound is asked (cast
    shadows' touch test): from the box alone, never below it, and within a cell on a disc."""
    from svgshade.geometry.surface import HEIGHT_CELLS, heights, radius_bounds

    disc = Point(0, 0).buffer(40)
    bound, disc_bound = radius_bounds(np.array([shape.bounds, disc.bounds]))
    assert heights(shape).radius <= bound
    assert disc_bound - heights(disc).radius <= 2 * 80 / HEIGHT_CELLS


@pytest.mark.parametrize(
    "lines",
    [
        Point(0, 0).buffer(40).boundary,
        Point(0, 0).buffer(40).difference(Point(8, 4).buffer(12)).boundary,  # a ring with a hole
        shapely.MultiPolygon([Point(0, 0).buffer(5), Point(30, 0).buffer(8)]).boundary,
        LineString([(0, 0), (0, 0), (10, 0), (10, 10)]),  # a segment of no length among them
    ],
    ids=["ring", "holed", "two-rings", "zero-length-segment"],
)
def test_the_heights_distances_are_geos_distances_to_the_outline(lines, monkeypatch):
    """:func:`distances_to` (every point against every segment, in numpy) against GEOS's own
    point-to-line distance, the oracle, in one chunk and in chunks of a few points."""
    from svgshade.geometry import surface

    rng = np.random.default_rng(7)
    x, y = rng.uniform(-60, 60, 500), rng.uniform(-60, 60, 500)
    expected = shapely.distance(shapely.points(x, y), lines)
    assert np.allclose(surface.distances_to(x, y, lines), expected, rtol=0, atol=1e-9)
    monkeypatch.setattr(surface, "DISTANCE_PAIRS", 30)
    assert np.allclose(surface.distances_to(x, y, lines), expected, rtol=0, atol=1e-9)


@pytest.mark.parametrize(("length", "width"), [(80, 80), (240, 40), (400, 40), (4000, 10)])
def test_the_heights_grid_keeps_nodes_across_a_thin_form_and_stays_bounded(length, width):
    """:func:`height_steps`: a round form gets :data:`HEIGHT_CELLS` along it; a thin one at least
    :data:`HEIGHT_CELLS_ACROSS` across, finer along (a strap keeps heights to cast from); a
    strand thinner than 1:12 no more than :data:`HEIGHT_CELLS_MOST` along."""
    from svgshade.geometry.surface import HEIGHT_CELLS, HEIGHT_CELLS_ACROSS, HEIGHT_CELLS_MOST, heights

    bar = shapely.box(0, 0, length, width)
    found = heights(bar)
    step = float(found.xs[1] - found.xs[0])
    along, across = length / step, width / step
    assert along >= HEIGHT_CELLS - 1e-9
    assert along <= HEIGHT_CELLS_MOST + 1e-9
    if length / width <= HEIGHT_CELLS_MOST / HEIGHT_CELLS_ACROSS:
        assert across >= HEIGHT_CELLS_ACROSS - 1e-9
        assert found.radius == pytest.approx(width / 2, abs=step)  # the strap's half width
    assert found.h.size <= (HEIGHT_CELLS_MOST + 3) * (HEIGHT_CELLS_MOST + 3)


@pytest.mark.parametrize("fixture", ["streamline/snail.svg", "streamline/mushroom.svg", "openmoji/1F388.svg"])
def test_a_drawing_at_another_scale_takes_the_same_shades(tmp_path, fixture):
    """Shading is scale invariant: the drawing drawn 2.5 times larger and moved (its viewBox
    with it) lists the same areas, and each takes the same shade, moved and scaled so. The
    notches' closing grew an overlay's sliver (a spike a thousandth of a unit wide, where a
    part's pieces were joined) into a bump of the whole reach, and the slivers lie elsewhere
    at another scale: the snail's shell took a shade 1.5% apart, the mushroom's 1%."""
    import re

    from helpers import FIXTURES, svg_parts, viewbox_of
    from svgshade.geometry.catalog import list_areas

    scale, dx, dy, sun = 2.5, 13.0, 7.0, svgshade.Sun(135, 40)
    head, drawn = svg_parts((FIXTURES / fixture).read_text())
    x, y, w, h = viewbox_of(head)
    moved = re.sub(r'viewBox="[^"]+"', f'viewBox="{x * scale + dx} {y * scale + dy} {w * scale} {h * scale}"', head)
    big = f'{moved}<g transform="translate({dx} {dy}) scale({scale})">{drawn}</g></svg>'
    (tmp_path / "big.svg").write_text(big)
    small, large = (svgshade.Analysis(svgshade.read_svg(p)) for p in (FIXTURES / fixture, tmp_path / "big.svg"))
    listed, listed_large = list_areas(small), list_areas(large)
    assert [round(e.size * scale**2, 6) for e in listed] == pytest.approx([e.size for e in listed_large], rel=1e-6)
    for entry in listed[:4]:
        shade = svgshade.build_shade(small, sun, entry.point).geometry
        point = (entry.point[0] * scale + dx, entry.point[1] * scale + dy)
        larger = svgshade.build_shade(large, sun, point).geometry
        back = shapely.make_valid(
            affinity.scale(affinity.translate(larger, -dx, -dy), 1 / scale, 1 / scale, origin=(0, 0))
        )
        assert shade.is_empty == larger.is_empty
        assert shade.is_empty or iou(shade, back) > 0.999
