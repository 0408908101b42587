"""Cast shadows from the stacking order (issue 27): no drag, the painter's order says what is
in front.

Oracles: the shadow a hemisphere raised by the depth gap casts on a plane, in closed form
(the convex hull of its points moved along the light); the painter's order itself (swapped,
the shadow goes the other way); the paper's own drag, which keeps its pair; a real drawing
(the Tux Paint toadstool) rendered with every ink pixel kept. Within one form: an arm its two
lines close off, raised by the gap, throws its shadow no further than its height allows, and on
the far side alone (the Streamline monkey's arm on its body).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry.base import BaseGeometry

import svgshade
from helpers import corpus, iou, svg_text
from svgshade.geometry.surface import heights
from svgshade.shading.cast import DEPTH_GAP_SHARE, CastSettings, with_cast_shadows

BACKDROP = '<rect x="20" y="20" width="360" height="360" fill="#88aacc" stroke="#000" stroke-width="1"/>'
DISC = '<circle cx="200" cy="200" r="40" fill="#ffcc88" stroke="#000" stroke-width="1"/>'


def analysis_of(tmp_path, body: str, viewbox: str = "0 0 400 400") -> svgshade.Analysis:
    path = tmp_path / "in.svg"
    path.write_text(svg_text(body, viewbox))
    return svgshade.Analysis(svgshade.read_svg(path))


def hemisphere_shadow(centre: tuple[float, float], radius: float, sun: svgshade.Sun, gap: float) -> BaseGeometry:
    """The shadow on the plane z = 0 of a hemisphere of ``radius`` standing on z = ``gap``:
    each of its points moved away from the light by its height over the plane times
    tan(inclination), and their convex hull (a hemisphere is convex)."""
    travel, inclination = sun.at(np.array([centre]))
    d, run = travel[0], math.tan(float(inclination[0]))
    phi, z = np.meshgrid(np.linspace(0, 2 * math.pi, 241), np.linspace(0, radius, 61))
    r = np.sqrt(np.clip(radius**2 - z**2, 0, None))
    x = centre[0] + r * np.cos(phi) + d[0] * (gap + z) * run
    y = centre[1] + r * np.sin(phi) + d[1] * (gap + z) * run
    return shapely.MultiPoint(np.column_stack([x.ravel(), y.ravel()])).convex_hull


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(0, 30), svgshade.Sun(270, 55)], ids=str)
def test_a_disc_over_a_plane_casts_the_shadow_of_a_hemisphere_raised_by_the_gap(tmp_path, sun):
    analysis = analysis_of(tmp_path, BACKDROP + DISC)
    back = svgshade.build_shade(analysis, sun, (50, 50), name="back")
    disc = svgshade.build_shade(analysis, sun, (200, 200), name="disc")
    cast_back, cast_disc = with_cast_shadows([back, disc], CastSettings())
    assert cast_disc.geometry.equals(disc.geometry)  # the backdrop is behind the disc: it casts nothing on it
    got = cast_back.geometry.difference(back.geometry)
    form = disc.area.form.silhouette
    radius = heights(form).radius
    centre = (form.centroid.x, form.centroid.y)
    assert radius == pytest.approx(39.5, abs=0.2)  # the disc inside its stroke
    expected = hemisphere_shadow(centre, radius, sun, DEPTH_GAP_SHARE * radius)
    expected = expected.difference(form).intersection(back.area.polygon).difference(back.geometry)
    assert expected.area > 0.1 * form.area
    overlap = iou(got, expected)
    assert overlap >= 0.9, overlap
    # Away from the light: every point of the cast shadow is downwind of the disc's centre.
    travel, _ = sun.at(np.array([centre]))
    c = shapely.get_coordinates(got.centroid)[0]
    assert float(np.dot(c - np.array(centre), travel[0])) > 0


def test_a_larger_gap_throws_the_shadow_further(tmp_path):
    analysis = analysis_of(tmp_path, BACKDROP + DISC)
    sun = svgshade.Sun(135, 40)
    back = svgshade.build_shade(analysis, sun, (50, 50), name="back")
    disc = svgshade.build_shade(analysis, sun, (200, 200), name="disc")
    near, _ = with_cast_shadows([back, disc], CastSettings(0.0))
    far, _ = with_cast_shadows([back, disc], CastSettings(1.0))
    travel, _ = sun.at(np.array([[200.0, 200.0]]))

    def reach(shade: svgshade.Shade) -> float:
        points = shapely.get_coordinates(shade.geometry.difference(back.geometry))
        return float((points - 200.0).dot(travel[0]).max())

    assert reach(far) > reach(near) + 0.5 * 39.5 * math.tan(math.radians(50))


def test_a_backdrop_under_several_discs_takes_each_ones_shadow_as_it_would_alone(tmp_path):
    """The shadows falling on one receiver are clipped to it together: where it shows (off the
    discs drawn over it), its shade is what each disc alone casts on it, the oracle, joined."""
    discs = "".join(
        f'<circle cx="{cx}" cy="{cy}" r="{r}" fill="#ffcc88" stroke="#000" stroke-width="1"/>'
        for cx, cy, r in ((110, 150, 40), (175, 190, 35), (250, 160, 45))  # each touching the next
    )
    sun = svgshade.Sun(120, 35)
    analysis = analysis_of(tmp_path, BACKDROP + discs)
    back = svgshade.build_shade(analysis, sun, (30, 30), name="back")
    fronts = [svgshade.build_shade(analysis, sun, (cx, cy), name=f"d{i}")
              for i, (cx, cy) in enumerate(((110, 150), (175, 190), (250, 160)))]  # fmt: skip
    together = with_cast_shadows([back, *fronts], CastSettings())[0].geometry
    alone = shapely.union_all([with_cast_shadows([back, front], CastSettings())[0].geometry for front in fronts])
    drawn_over = shapely.union_all([shapely.Point(cx, cy).buffer(r + 0.5) for cx, cy, r in
                                    ((110, 150, 40), (175, 190, 35), (250, 160, 45))])  # fmt: skip
    shown, expected = together.difference(drawn_over), alone.difference(drawn_over)
    cast = expected.difference(back.geometry)  # what the discs' shadows add where the backdrop shows
    assert cast.area > 0.2 * drawn_over.area
    # Alike but for slivers along the discs' lines, a twentieth of a pixel wide at most (where
    # this test's circles and the drawing's flattened ones part): under the ink.
    apart = shown.symmetric_difference(expected)
    assert apart.area < 1e-5 * expected.area
    assert apart.buffer(-0.025 * back.area.pixel).is_empty


HEAD = '<circle cx="100" cy="70" r="45" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
NECK = '<rect x="80" y="90" width="40" height="90" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'


def test_a_head_over_its_neck_shades_the_neck_under_the_chin_and_not_the_other_way(tmp_path):
    """Sun from above: the chin's shadow falls on the neck, at its top; drawn the other way
    round (the neck over the head) the neck lies in front, and the head gets nothing from
    being drawn first."""
    sun = svgshade.Sun(90, 50)  # from the top of the page: shadows fall down it
    analysis = analysis_of(tmp_path, NECK + HEAD, "0 0 200 200")
    head = svgshade.build_shade(analysis, sun, (100, 60), name="head")
    neck = svgshade.build_shade(analysis, sun, (100, 160), name="neck")
    cast_head, cast_neck = with_cast_shadows([head, neck], CastSettings())
    added = cast_neck.geometry.difference(neck.geometry)
    assert added.area > 0.1 * neck.area.polygon.area
    assert added.bounds[1] <= neck.area.polygon.bounds[1] + 1.0  # right under the chin
    assert added.centroid.y < neck.area.polygon.centroid.y  # the top of the neck, not its foot
    assert cast_head.geometry.equals(head.geometry)
    swapped = analysis_of(tmp_path, HEAD + NECK, "0 0 200 200")
    head2 = svgshade.build_shade(swapped, sun, (100, 50), name="head")
    neck2 = svgshade.build_shade(swapped, sun, (100, 160), name="neck")
    _, neck_after = with_cast_shadows([head2, neck2], CastSettings())
    assert neck_after.geometry.equals(neck2.geometry)  # the neck is in front: the head casts nothing on it


def test_a_fringe_over_a_face_casts_a_band_across_the_forehead(tmp_path):
    face = '<circle cx="100" cy="110" r="70" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
    fringe = (
        '<path d="M 35 95 C 40 20 160 20 165 95 C 130 70 70 70 35 95 Z" fill="#6a3b1f" stroke="#000" stroke-width="2"/>'
    )
    sun = svgshade.Sun(90, 45)
    analysis = analysis_of(tmp_path, face + fringe, "0 0 200 200")
    shade = svgshade.build_shade(analysis, sun, (100, 150), name="face")
    hair = svgshade.build_shade(analysis, sun, (100, 50), name="fringe")
    face_after, _ = with_cast_shadows([shade, hair], CastSettings())
    band = face_after.geometry.difference(shade.geometry)
    assert band.area > 200
    x0, _, x1, y1 = band.bounds
    assert x1 - x0 > 60  # across the forehead
    assert y1 < 130  # under the fringe, above the face's middle
    assert band.distance(hair.area.form.silhouette) < 3.0  # from the fringe's edge


#: Hair of one paint drawn in two shapes: a mass behind the head, and a lock over its upper left.
HAIR_BEHIND = '<circle cx="100" cy="75" r="62" fill="#301020"/>'
HEAD_UNDER_HAIR = '<circle cx="100" cy="120" r="50" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
LOCK = '<ellipse cx="78" cy="82" rx="30" ry="14" fill="#301020"/>'


def test_a_lock_of_hair_over_the_head_casts_and_the_hair_behind_it_does_not(tmp_path):
    """One area of one paint, two places in the painter's order: the lock drawn over the head
    casts on it, just below the lock; the mass drawn behind the head casts nothing on it, so
    the head's upper right, under the mass alone, stays lit. (The area was given one place,
    the mass's, and the hair cast nothing.)"""
    sun = svgshade.Sun(90, 45)  # from above the page
    analysis = analysis_of(tmp_path, HAIR_BEHIND + HEAD_UNDER_HAIR + LOCK, "0 0 200 200")
    head = svgshade.build_shade(analysis, sun, (100, 150), name="head")
    hair = svgshade.build_shade(analysis, sun, (100, 30), name="hair")
    assert sorted(s.order for s in hair.area.strata) == [0, 2]  # the mass, then the lock
    head_after, hair_after = with_cast_shadows([head, hair], CastSettings())
    band = head_after.geometry.difference(head.geometry)
    assert band.area > 150
    assert band.distance(shapely.Point(78, 82).buffer(1)) < 20  # just below the lock
    x0, y0, x1, y1 = band.bounds
    assert y1 < 120  # a band under the lock, not the head down to its middle
    assert x0 >= 45
    assert x1 <= 112  # no wider than the lock (a sun from above casts straight down)
    assert y0 >= 80  # below the lock's middle, on the head
    upper_right = shapely.box(118, 75, 140, 95).intersection(head.area.polygon)
    assert head_after.geometry.intersection(upper_right).area < 0.02 * upper_right.area
    # The head casts on the mass behind it (below the head, as the sun is above), not on the lock.
    on_hair = hair_after.geometry.difference(hair.geometry)
    assert on_hair.intersection(shapely.Point(78, 82).buffer(8)).area < 1.0


def test_a_lock_whose_paint_meets_the_hair_at_a_corner_elsewhere_still_casts(tmp_path):
    """A lock drawn over the face by a path of two shapes, the second a square that meets the
    hair's mass at one corner only: GEOS gives that stratum of the hair its polygon and the
    corner's point, and the lock's heights were asked of the point too and crashed (found on
    Noto's face with monocle and ledger). The stratum is its polygons alone; the lock casts."""
    body = (
        '<rect x="20" y="20" width="100" height="100" fill="#301020"/>'  # the hair's mass, behind the face
        '<rect x="20" y="100" width="100" height="100" fill="#ffe0c0" stroke="#000" stroke-width="1"/>'
        '<path d="M60 90 H80 V140 H60 Z M120 10 H130 V20 H120 Z" fill="#301020"/>'  # the lock, and a corner
    )
    analysis = analysis_of(tmp_path, body, "0 0 200 220")
    sun = svgshade.Sun(90, 45)
    hair = svgshade.build_shade(analysis, sun, (30, 30), name="hair")
    face = svgshade.build_shade(analysis, sun, (40, 170), name="face")
    assert [s.order for s in hair.area.strata] == [0, 2]
    assert all(s.region.geom_type in ("Polygon", "MultiPolygon") for s in hair.area.strata)
    face_after, _ = with_cast_shadows([face, hair], CastSettings())
    band = face_after.geometry.difference(face.geometry)
    assert band.area > 50
    x0, y0, x1, _ = band.bounds
    assert x0 >= 55  # under the lock...
    assert x1 <= 85
    assert y0 >= 100  # ...on the face


def test_the_lottie_chickens_hair_shadows_its_face():
    """The corpus's Lottie chicken: its afro is one paint drawn behind the head, with a lock over
    the head's upper left. In every eighth frame of its 32 and the last, under a sun from
    above, the lock shadows most of the face between the hair and the glasses."""
    import glob

    from svgshade.geometry.catalog import list_areas

    frames = sorted(glob.glob(str(corpus("lottie-funky-chicken") / "*.svg")))
    assert len(frames) == 32
    sun = svgshade.Sun(90, 45)
    for path in [*frames[::8], frames[-1]]:
        analysis = svgshade.Analysis(svgshade.read_svg(path))
        entries = list_areas(analysis)
        hair = max((e for e in entries if e.paint == "#2e0925"), key=lambda e: e.size)
        yellow = sorted((e for e in entries if e.paint == "#ffdf0a"), key=lambda e: -e.size)
        face = yellow[1]  # the body is the largest; the face above the glasses the next
        shades = [svgshade.build_shade(analysis, sun, e.point, name=n) for e, n in ((hair, "hair"), (face, "face"))]
        _, face_after = with_cast_shadows(shades, CastSettings())
        shadowed = face_after.geometry.difference(shades[1].geometry)
        assert shadowed.area > 0.4 * face.size, path
        lock = next(s for s in shades[0].area.strata if s.order == max(t.order for t in shades[0].area.strata))
        assert shadowed.centroid.y > lock.region.centroid.y, path  # below the lock, the light being above


def test_a_drag_keeps_its_pair_and_a_light_facing_the_drawing_casts_nothing(tmp_path):
    analysis = analysis_of(tmp_path, NECK + HEAD, "0 0 200 200")
    sun = svgshade.Sun(90, 50)
    head = svgshade.build_shade(analysis, sun, (100, 60), name="head")
    neck = svgshade.build_shade(analysis, sun, (100, 160), name="neck")
    _, kept = with_cast_shadows([head, neck], CastSettings(), frozenset({("head", "neck")}))
    assert kept.geometry.equals(neck.geometry)
    above = svgshade.Sun(90, 90)
    facing = [svgshade.build_shade(analysis, above, p, name=n) for p, n in (((100, 60), "head"), ((100, 160), "neck"))]
    assert [s.geometry for s in with_cast_shadows(facing, CastSettings())] == [s.geometry for s in facing]


def test_the_command_line_and_a_job_cast_shadows_carried_through_every_frame(tmp_path, run):
    sun = "90,50"
    for n, dx in enumerate((0, 10, 20), start=1):
        body = NECK.replace('x="80"', f'x="{80 + dx}"') + HEAD.replace('cx="100"', f'cx="{100 + dx}"')
        (tmp_path / f"f{n}.svg").write_text(svg_text(body))
    plain, cast = tmp_path / "plain.svg", tmp_path / "cast.svg"
    args = ("shade", tmp_path / "f1.svg", "--sun", sun, "--seed", "100,60", "--seed", "100,160")
    assert run(*args, "-o", plain)[0] == 0
    assert run(*args, "-o", cast, "--cast-shadows")[0] == 0
    code, _, err = run(*args, "-o", tmp_path / "x.svg", "--depth-gap", "0.5")
    assert code == 2
    assert "--cast-shadows" in err

    def neck_area(path) -> float:
        neck = svgshade.read_svg(path).document.getroot().xpath("//*[@data-name='shade-2']")[0]
        return float(_shape_of(neck.get("d")).area)

    assert neck_area(cast) > 1.5 * neck_area(plain)
    (tmp_path / "job.yaml").write_text(
        "frames: [f1.svg, f2.svg, f3.svg]\noutput: out\nlight: {sun: {azimuth: 90, elevation: 50}}\n"
        "cast_shadows: {depth_gap: 0.25}\n"
        "shades:\n  - {name: head, seeds: [{at: [100, 60]}]}\n  - {name: neck, seeds: [{at: [100, 160]}]}\n"
    )
    assert run("run", tmp_path / "job.yaml", "--quiet")[0] == 0
    for n, dx in enumerate((0, 10, 20), start=1):
        document = svgshade.read_svg(tmp_path / "out" / f"f{n}.svg").document.getroot()
        neck = _shape_of(document.xpath("//*[@data-name='neck']")[0].get("d"))
        chin = shapely.box(85 + dx, 116, 115 + dx, 124)  # the neck just under the chin, wherever the head went
        assert neck.intersection(chin).area > 0.5 * chin.area, n


#: A disc drawn over the disc on the backdrop, and over the backdrop beside it.
COVER = '<circle cx="170" cy="170" r="25" fill="#cc8844" stroke="#000" stroke-width="1"/>'


def test_a_marking_casts_nothing_and_still_receives(tmp_path):
    """The disc on the backdrop marked as a marking painted on it (an eye on a face): the
    backdrop takes the shadow of the disc drawn over both alone, as if the marked disc cast
    nothing, and the marked disc still takes the shadow of the one over it."""
    analysis = analysis_of(tmp_path, BACKDROP + DISC + COVER)
    sun = svgshade.Sun(135, 40)
    back = svgshade.build_shade(analysis, sun, (50, 50), name="back")
    disc = svgshade.build_shade(analysis, sun, (225, 225), name="disc")
    cover = svgshade.build_shade(analysis, sun, (170, 170), name="cover")
    every = with_cast_shadows([back, disc, cover], CastSettings())
    marked = with_cast_shadows([back, disc, cover], CastSettings(markings=frozenset({"disc"})))
    (cover_alone, _) = with_cast_shadows([back, cover], CastSettings())
    assert marked[0].geometry.equals(cover_alone.geometry)
    assert every[0].geometry.area > marked[0].geometry.area + 0.1 * disc.area.form.silhouette.area
    assert marked[1].geometry.equals(every[1].geometry)  # it receives as before
    assert marked[1].geometry.area > disc.geometry.area + 100.0  # the cover's shadow on it


def test_the_command_lines_marking_is_shaded_as_a_seed_and_casts_nothing(tmp_path, run):
    """``--marking`` shades its area as ``--seed`` does, and with ``--cast-shadows`` casts
    nothing: the backdrop's shade is the one written without cast shadows; a job's
    ``marking: true`` writes the same."""
    drawing = tmp_path / "disc.svg"
    drawing.write_text(svg_text(BACKDROP + DISC, "0 0 400 400"))

    def written(out: str, *clicks: str) -> dict[str, str]:
        code, _, err = run("shade", drawing, "-o", tmp_path / out, "--sun", "135,40", *clicks)
        assert code == 0, err
        document = svgshade.read_svg(tmp_path / out).document.getroot()
        return {p.get("data-name"): p.get("d") for p in document.xpath("//*[@class='svgshade-shade']")}

    plain = written("plain.svg", "--seed", "50,50", "--seed", "200,200")
    seeded = written("seeded.svg", "--seed", "50,50", "--seed", "200,200", "--cast-shadows")
    marked = written("marked.svg", "--seed", "50,50", "--marking", "200,200", "--cast-shadows")
    assert marked["shade-2"] == seeded["shade-2"] == plain["shade-2"]  # the disc's own shade
    assert marked["shade-1"] == plain["shade-1"] != seeded["shade-1"]
    (tmp_path / "job.yaml").write_text(
        "frames: [disc.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\ncast_shadows: true\n"
        "shades:\n  - {name: shade-1, seeds: [{at: [50, 50]}]}\n"
        "  - {name: shade-2, seeds: [{at: [200, 200]}], marking: true}\n"
    )
    assert run("run", tmp_path / "job.yaml", "--quiet")[0] == 0
    document = svgshade.read_svg(tmp_path / "out" / "disc.svg").document.getroot()
    assert document.xpath("//*[@data-name='shade-1']")[0].get("d") == plain["shade-1"]
    # A depth gap in front of a marking means nothing: said, not ignored.
    code, _, err = run("shade", drawing, "-o", tmp_path / "x.svg", "--sun", "135,40", "--seed", "50,50",
                       "--marking", "200,200", "--cast-shadows", "--depth-gap", "shade-2:shade-1=0.5")  # fmt: skip
    assert code == 2
    assert "shade-2 is a --marking and casts nothing" in err
    (tmp_path / "gap.yaml").write_text(
        (tmp_path / "job.yaml")
        .read_text()
        .replace("cast_shadows: true", "cast_shadows: {pairs: [{front: shade-2, back: shade-1, depth_gap: 0.5}]}")
    )
    code, _, err = run("run", tmp_path / "gap.yaml")
    assert code == 1
    assert "gap.yaml:4: cast_shadows.pairs[0]: 'shade-2' is a marking (marking: true) and casts nothing" in err


def _shape_of(d: str) -> BaseGeometry:
    """A written shade's path data as a shapely geometry, read with svgelements (not our
    reader): its rings, holes wound against their outlines, as even-odd polygons."""
    import svgelements

    from svgshade.io.flatten import flatten_path

    rings, _ = flatten_path(svgelements.Path(d), 0.01)
    shape: BaseGeometry = shapely.Polygon()
    for ring in rings:
        if len(ring) >= 3:
            shape = shape.symmetric_difference(shapely.Polygon(ring))
    return shape


def test_the_toadstools_cap_shadows_its_collar_and_stem():
    """The Tux Paint toadstool: its cap is drawn over the collar, the collar over the stem."""
    from svgshade.geometry.catalog import list_areas

    analysis = svgshade.Analysis(svgshade.read_svg(corpus("tuxpaint-stamps/toadstool.svg")))
    entries = list_areas(analysis)
    sun = svgshade.Sun(60, 40)
    cap, stem, collar = (svgshade.build_shade(analysis, sun, entries[i].point, name=n) for i, n in
                         ((0, "cap"), (1, "stem"), (3, "collar")))  # fmt: skip
    after = {s.name: s for s in with_cast_shadows([cap, stem, collar], CastSettings())}
    assert after["cap"].geometry.equals(cap.geometry)
    under_cap = after["collar"].geometry.difference(collar.geometry)
    assert under_cap.area > 0.2 * collar.area.polygon.area
    assert under_cap.centroid.y < collar.area.polygon.centroid.y  # the collar's top, under the cap
    stem_top = after["stem"].geometry.difference(stem.geometry)
    assert stem_top.area > 0.02 * stem.area.polygon.area  # through the collar, from twice the gap
    assert stem_top.centroid.y < stem.area.polygon.centroid.y


@pytest.mark.parametrize(
    ("drawing", "seeds", "sun"),
    [
        ("fixtures/twemoji/1f981.svg", ("area:1", "area:2", "area:3"), "135,35"),  # the face over the mane
        ("toadstool", ("area:1", "area:2", "area:4"), "90,40"),  # the cap over the collar over the stem
        ("fixtures/streamline/monkey.svg", ("area:1",), "135,40"),  # the arm over the body, one area
    ],
    ids=["twemoji-lion", "tuxpaint-toadstool", "streamline-monkey"],
)
def test_cast_shadows_rendered_keep_every_ink_pixel_and_darken_only_the_receivers(tmp_path, run, drawing, seeds, sun):
    """Rendered, the cast shadows keep every dark ink pixel of the drawing, darken pixels
    only inside the receivers' areas, and darken more of them than the self shades alone."""
    from helpers import ROOT, dark_pixels
    from svgshade.io.render import render
    from svgshade.io.safexml import parse_svg_bytes

    source = corpus("tuxpaint-stamps/toadstool.svg") if drawing == "toadstool" else ROOT / drawing
    args = ["--sun", sun, *(a for seed in seeds for a in ("--seed", seed))]
    plain, cast = tmp_path / "plain.svg", tmp_path / "cast.svg"
    assert run("shade", source, "-o", plain, *args)[0] == 0
    assert run("shade", source, "-o", cast, *args, "--cast-shadows")[0] == 0
    before, shaded, after = (render(parse_svg_bytes(p.read_bytes(), p), 300) for p in (source, plain, cast))
    ink = dark_pixels(before, 90)
    core = ink.copy()
    core[1:-1, 1:-1] &= ink[:-2, 1:-1] & ink[2:, 1:-1] & ink[1:-1, :-2] & ink[1:-1, 2:]
    assert core.sum() > 100
    assert dark_pixels(after, 90)[core].all()
    darker = after[..., :3].astype(int).sum(axis=2) < shaded[..., :3].astype(int).sum(axis=2) - 12
    assert darker.sum() > 200  # the cast shadows show
    assert not (darker & ~(before[..., 3] > 0)).any()  # and only on the drawing, none on the page


def test_a_pairs_own_gap_overrides_the_default_in_a_job_and_on_the_command_line(tmp_path, run):
    """``cast_shadows: {pairs: [...]}`` and ``--depth-gap FRONT:BACK=SHARE``: that pair's gap,
    whatever the default; a pair naming no shade is one line naming it."""
    from svgshade.animation.job import job_text, load_job

    analysis = analysis_of(tmp_path, NECK + HEAD, "0 0 200 200")
    sun = svgshade.Sun(90, 50)
    head = svgshade.build_shade(analysis, sun, (100, 60), name="head")
    neck = svgshade.build_shade(analysis, sun, (100, 160), name="neck")
    plain = with_cast_shadows([head, neck], CastSettings(0.0))[1]
    paired = with_cast_shadows([head, neck], CastSettings(0.0, (("head", "neck", 1.0),)))[1]
    other = with_cast_shadows([head, neck], CastSettings(0.0, (("neck", "head", 1.0),)))[1]
    assert paired.geometry.area > plain.geometry.area + 50
    assert other.geometry.equals(plain.geometry)  # another pair's gap is not this one's
    (tmp_path / "f1.svg").write_text(svg_text(NECK + HEAD))
    head_text = "frames: [f1.svg]\noutput: out\nlight: {sun: {azimuth: 90, elevation: 50}}\n"
    shades = "shades:\n  - {name: head, seeds: [{at: [100, 60]}]}\n  - {name: neck, seeds: [{at: [100, 160]}]}\n"
    (tmp_path / "job.yaml").write_text(
        head_text + "cast_shadows: {depth_gap: 0, pairs: [{front: head, back: neck, depth_gap: 1}]}\n" + shades
    )
    job = load_job(tmp_path / "job.yaml")
    assert job.cast == CastSettings(0.0, (("head", "neck", 1.0),))
    (tmp_path / "again.yaml").write_text(job_text(job))
    assert load_job(tmp_path / "again.yaml").cast == job.cast
    (tmp_path / "bad.yaml").write_text(
        head_text + "cast_shadows:\n  pairs:\n    - {front: head, back: nose, depth_gap: 1}\n" + shades
    )
    code, _, err = run("run", tmp_path / "bad.yaml")
    assert code == 1
    assert err.strip() == (
        f"svgshade: error: {tmp_path / 'bad.yaml'}:6: cast_shadows.pairs[0]: no shade named 'nose' (shades: head, neck)"
    )
    args = ("shade", tmp_path / "f1.svg", "--sun", "90,50", "--seed", "100,60", "--seed", "100,160", "--cast-shadows")
    assert run(*args, "-o", tmp_path / "a.svg", "--depth-gap", "0", "--depth-gap", "shade-1:shade-2=1")[0] == 0
    assert run(*args, "-o", tmp_path / "b.svg", "--depth-gap", "0")[0] == 0

    def neck_area(path) -> float:
        element = svgshade.read_svg(path).document.getroot().xpath("//*[@data-name='shade-2']")[0]
        return float(_shape_of(element.get("d")).area)

    assert neck_area(tmp_path / "a.svg") > neck_area(tmp_path / "b.svg") + 50
    code, _, err = run(*args, "-o", tmp_path / "c.svg", "--depth-gap", "shade-1:shade-9=1")
    assert code == 2
    assert "shade-9" in err


def test_under_two_key_lights_the_chins_shadow_is_where_neither_reaches(tmp_path):
    """A key from the upper left and a fill from the upper right: each alone casts the chin's
    shadow on the neck aside; together the cast shadow is only what both leave, as the
    shades are (their intersection)."""
    key, fill = svgshade.Sun(120, 45), svgshade.Sun(60, 45)
    analysis = analysis_of(tmp_path, NECK + HEAD, "0 0 200 200")

    def cast_on_neck(light: svgshade.Sun, *others: svgshade.Sun) -> BaseGeometry:
        head = svgshade.build_shade(analysis, light, (100, 60), name="head", other_keys=others)
        neck = svgshade.build_shade(analysis, light, (100, 160), name="neck", other_keys=others)
        _, after = with_cast_shadows([head, neck], CastSettings())
        return after.geometry

    under_key, under_fill, under_both = cast_on_neck(key), cast_on_neck(fill), cast_on_neck(key, fill)
    assert under_both.area > 0  # the band right under the chin stays dark under both
    common = under_key.intersection(under_fill)
    assert under_both.difference(common).area < 0.02 * under_both.area
    assert under_both.area < 0.9 * min(under_key.area, under_fill.area)


#: A body with an arm drawn over it as two edges run in from its outline, the gap between
#: their inner ends (20) left open where the arm joins the shoulder: the arm is box(20, 100, 140, 140).
BODY_WITH_ARM = (
    '<rect x="20" y="20" width="200" height="200" fill="#c08050" stroke="#000" stroke-width="2"/>'
    '<path d="M20,100 L140,100" fill="none" stroke="#000" stroke-width="2"/>'
    '<path d="M20,140 L140,140 L140,120" fill="none" stroke="#000" stroke-width="2"/>'
)


def test_an_arm_its_own_lines_close_off_shadows_the_body_beyond_it_and_not_the_lit_side(tmp_path):
    """Lit from the left, the arm (a tube 40 wide raised by the gap, its end a dome of the
    heights' circular sections, ``h = sqrt(t (40 - t))`` a distance ``t`` in from its end)
    shadows the body just past its end, as far as the highest ray over that dome reaches:
    ``gap run + max over t of (h(t) run - t)``, ``run`` being ``1 / tan e``. Lit from the
    right, its shadow falls off the body (the outline it runs from): nothing is cast."""
    analysis = analysis_of(tmp_path, BODY_WITH_ARM, "0 0 240 240")
    left = svgshade.Sun(180, 40)
    body = svgshade.build_shade(analysis, left, (180, 60), name="body")
    (arm,) = body.area.front_parts
    assert iou(arm, shapely.box(20, 100, 140, 140)) > 0.97
    (after,) = with_cast_shadows([body], CastSettings())
    cast = after.geometry.difference(body.geometry)
    gap, run = DEPTH_GAP_SHARE * 20.0, 1 / math.tan(math.radians(40))
    t = np.linspace(0.0, 20.0, 2001)
    reach = gap * run + float((np.sqrt(t * (40 - t)) * run - t).max())
    x0, y0, x1, y1 = cast.bounds
    assert x0 >= 140 - 1.0
    assert x1 == pytest.approx(140 + reach, abs=1.5)
    assert y0 >= 95  # beside the arm, along the light
    assert y1 <= 145
    assert cast.area > 0.5 * 40 * (reach - gap * run)
    right = svgshade.Sun(0, 40)
    lit = svgshade.build_shade(analysis, right, (180, 60), name="body")
    assert with_cast_shadows([lit], CastSettings())[0].geometry.equals(lit.geometry)


def test_the_streamline_monkeys_arm_shadows_its_body():
    """The monkey's body and arm are one paint in one outline; the arm is drawn over the body
    by its sleeve's lower edge and its forearm's upper edge, each run in from the outline. Lit
    from the upper left, the arm shadows the body below and right of it, and nothing of that
    lies on the arm or on its lit side. (Streamline Emojis, fixtures/streamline, CC BY 4.0.)"""
    from helpers import FIXTURES

    analysis = svgshade.Analysis(svgshade.read_svg(FIXTURES / "streamline" / "monkey.svg"))
    sun = svgshade.Sun(135, 40)
    body = svgshade.build_shade(analysis, sun, (17.64, 38.73), name="body")
    (arm,) = body.area.front_parts
    assert arm.covers(shapely.Point(18.5, 31.0))  # the forearm
    assert arm.covers(shapely.Point(8.0, 29.7))  # the hand
    assert not arm.intersects(shapely.Point(27.0, 36.0))  # the belly
    (after,) = with_cast_shadows([body], CastSettings())
    cast = after.geometry.difference(body.geometry)
    assert cast.area > 0.02 * body.area.polygon.area
    assert cast.intersection(arm).area < 1e-6 * cast.area
    travel = np.asarray(sun.direction)
    assert np.dot(np.asarray(cast.centroid.coords[0]) - np.asarray(arm.centroid.coords[0]), travel) > 0


@pytest.mark.parametrize("cx", [70.0, 145.0, 148.0, 150.5, 151.0, 154.0, 185.0])
def test_a_form_lies_over_another_within_a_share_of_the_larger_ones_radius(tmp_path, cx):
    """A disc drawn over a rectangle: inside it (at 70), or beside it, 0 to 40 units off (the ink
    between them included). It lies over the rectangle when that is within :data:`TOUCH_SHARE`
    of the larger form's radius as its heights give it, whether or not the heights had to be
    built to say so (inside, or far off, they are not)."""
    from svgshade.shading.cast import TOUCH_SHARE, _lying_over, _overlap

    rect = '<rect x="20" y="20" width="100" height="60" fill="#88aacc" stroke="#000" stroke-width="1"/>'
    disc = f'<circle cx="{cx}" cy="50" r="25" fill="#ffcc88" stroke="#000" stroke-width="1"/>'
    analysis = analysis_of(tmp_path, rect + disc, "0 0 300 120")
    sun = svgshade.Sun(135, 40)
    back = svgshade.build_shade(analysis, sun, (25, 25), name="back").area
    front = svgshade.build_shade(analysis, sun, (cx, 50), name="front").area
    reach = TOUCH_SHARE * max(heights(front.form.silhouette).radius, heights(back.form.silhouette).radius)
    apart = front.form.silhouette.distance(back.outline)
    overlap = _overlap(front, back)
    assert overlap is not None
    assert _lying_over([(front, back, overlap)]) == [apart <= reach]
