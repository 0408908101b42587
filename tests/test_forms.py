"""A form is what an artist shades as one thing (issue 23), on real drawings.

- Details never shape the surface: each piece of a shade reaches the form's rim (a crescent
  does; a patch on the lit side of an eye or a spot would not), and pieces are apart only
  where something is drawn between them.
- Nested colour bands inside one outline are one form: a click on any band shades the whole
  part, across the bands.
- A form runs on under the shapes drawn in front of it, as its own shapes are drawn: the
  edge a head or a fringe makes across it is no silhouette of its own.

Drawings: fixtures/streamline (Streamline Emojis, CC BY 4.0), fixtures/streamline-flex
(Streamline Flex, CC BY 4.0), fixtures/streamline-plump (Streamline Plump, CC BY 4.0),
fixtures/twemoji (Twemoji, CC BY 4.0), and the Tux Paint
toadstool read from ../shared/corpus (see fixtures/CREDITS.md).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import pytest
import shapely
from shapely.geometry import Point

import svgshade
from helpers import FIXTURES, assert_a_crescent_under_its_details, assert_one_clean_shade, built, corpus, iou
from svgshade.animation.report import Method
from svgshade.geometry import areas as areas_module
from svgshade.geometry.areas import Form, InkMap
from svgshade.geometry.catalog import list_areas
from svgshade.io.safexml import parse_svg_bytes

SUNS = [svgshade.Sun(135, 40), svgshade.Sun(300, 30), svgshade.Sun(200, 55)]
SUN_IDS = ["sun-135-40", "sun-300-30", "sun-200-55"]


def area_points(path, paint):
    return [a.point for a in list_areas(svgshade.read_svg(path)) if a.paint == paint]


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_the_twemoji_cats_face_is_one_crescent_passing_under_its_details(sun):
    path = FIXTURES / "twemoji" / "1f431.svg"
    shade = svgshade.build_shade(svgshade.read_svg(path), sun, area_points(path, "#ffcc4d")[0])
    assert shade.fraction > 0.01
    assert_a_crescent_under_its_details(shade)
    assert_one_clean_shade(shade)


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_the_toadstools_cap_is_one_crescent_passing_under_its_spots(sun):
    path = corpus("tuxpaint-stamps/toadstool.svg")
    shade = svgshade.build_shade(svgshade.read_svg(path), sun, area_points(path, "#fa0000")[0])
    assert shade.fraction > 0.01
    assert_a_crescent_under_its_details(shade)
    assert_one_clean_shade(shade)


#: Banded parts: the paints of the bands one outline encloses.
BANDED = {
    "snail.svg": ["#dea47a", "#f0c2a1"],  # the shell: a darker and a lighter spiral band
    "mushroom.svg": ["#ff6242", "#ff866e"],  # the cap and its lighter upper band
    "pear.svg": ["#9ceb60", "#6dd627"],  # the pear and its darker lower band
}


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
@pytest.mark.parametrize("name", sorted(BANDED))
def test_a_click_on_any_band_shades_the_whole_part_across_the_bands(name, sun):
    path = FIXTURES / "streamline" / name
    analysis = svgshade.Analysis(svgshade.read_svg(path))  # the forms found once, for every click
    clicks = [area_points(path, paint)[0] for paint in BANDED[name]]
    shades = [svgshade.build_shade(analysis, sun, click) for click in clicks]
    first = shades[0]
    for other in shades[1:]:
        assert other.geometry.symmetric_difference(first.geometry).area <= 0.01 * first.geometry.area
        assert other.area.form is first.area.form
    for click in clicks:  # the part holds every band
        assert first.area.polygon.covers(Point(click))
    for shade in shades:
        assert_one_clean_shade(shade)
    # The shade is the part's, not a band's: a share of the whole part, on its far side.
    assert 0.01 < first.fraction < 0.5
    shift = (
        shapely.get_coordinates(first.geometry.centroid)[0] - shapely.get_coordinates(first.area.polygon.centroid)[0]
    )
    assert shift @ sun.direction > 0


def test_small_pieces_inside_an_outline_stay_details():
    """The snail body's small gloss (4% of the body) is a detail: cut out of the shade."""
    path = FIXTURES / "streamline" / "snail.svg"
    drawing = svgshade.read_svg(path)
    body = svgshade.build_shade(drawing, svgshade.Sun(135, 40), area_points(path, "#f7e5c6")[0])
    gloss = area_points(path, "#fff5e3")[1]
    assert not body.area.polygon.covers(Point(gloss))
    assert body.area.outline.covers(Point(gloss))  # inside the form: it never shaped the surface


#: OpenMoji's rainbow apple, as a disc: one outline (a stroke) round stripes of colour that run
#: from side to side with no line between them.
def _striped_disc(colours: Sequence[str]) -> str:
    height = 120 / len(colours)
    stripes = "".join(
        f'<rect x="40" y="{40 + k * height}" width="120" height="{height}" fill="{c}"/>' for k, c in enumerate(colours)
    )
    return (
        '<defs><clipPath id="disc"><circle cx="100" cy="100" r="60"/></clipPath></defs>'
        f'<g clip-path="url(#disc)">{stripes}</g>'
        '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="3"/>'
    )


RAINBOW = ["#61b2e4", "#fcea2b", "#ea5a47", "#8967aa"]
PLAIN_DISC = '<circle cx="100" cy="100" r="60" fill="#fcea2b" stroke="#000" stroke-width="3"/>'


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(300, 30)])
@pytest.mark.parametrize("stripe", range(len(RAINBOW)))
def test_stripes_of_colour_inside_one_outline_are_one_form(write_svg_file, sun, stripe):
    """OpenMoji's rainbow apple: inside one outline, stripes of four colours from side to
    side, no line between. They are paint on one form: a click on any stripe shades the disc
    drawn in one paint. Before, each stripe (no tone of the others) domed on its own, a shade
    along its lower edge and a highlight along its upper: stripes along the light."""
    clicks = {k: (100, 40 + (k + 0.5) * 120 / len(RAINBOW)) for k in range(len(RAINBOW))}
    assert_one_part_shaded_as_drawn_alone(write_svg_file, _striped_disc(RAINBOW), PLAIN_DISC, clicks, stripe, sun)


@pytest.mark.parametrize("colours", [RAINBOW[:2], RAINBOW[:3]], ids=["two-paints", "one-off-the-outline"])
def test_other_colours_inside_one_outline_that_stripe_it_in_two_or_miss_it_stay_apart(write_svg_file, colours):
    """Two paints of other colours that both meet the outline are two parts as likely as a
    pattern (a shirt and its collar); and where one paint meets the outline nowhere (a lens in
    its frame, here a patch in the middle stripe), the outline holds several parts."""
    body = _striped_disc(colours)
    if len(colours) == 3:
        body += '<rect x="70" y="85" width="60" height="30" fill="#8967aa"/>'  # 16% of the disc
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(body, name="striped.svg"))).inkmap()
    top, bottom = inkmap.area_at((100, 45)), inkmap.area_at((100, 155))
    assert top.form is not bottom.form


def test_a_union_of_areas_is_one_form(run, tmp_path):
    """``--seed area:1+2``: the Twemoji pig's face and snout (two paints, touching) shaded as
    one form: one surface inflated from their union, the shade across both; the same from the
    API's ``joined`` clicks, whichever area comes first."""
    path = FIXTURES / "twemoji" / "1f437.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    entries = list_areas(analysis)
    face, snout = entries[0].point, entries[1].point
    sun = svgshade.Sun(135, 35)
    alone = svgshade.build_shade(analysis, sun, face)
    united = svgshade.build_shade(analysis, sun, face, joined=[snout])
    again = svgshade.build_shade(analysis, sun, snout, joined=[face])
    assert united.area.polygon.covers(Point(snout))
    assert united.area.polygon.covers(Point(face))
    assert not alone.area.polygon.covers(Point(snout))
    assert united.area.form is again.area.form  # kept: another light only re-thresholds it
    assert united.geometry.symmetric_difference(again.geometry).area <= 1e-6 * united.geometry.area
    assert united.geometry.intersection(analysis.inkmap().area_at(snout).polygon).area > 0  # across the snout
    assert_one_clean_shade(united)
    code, out, err = run("shade", path, "-o", tmp_path / "pig.svg", "--sun", "135,35", "--seed", "area:1+2")
    assert code == 0, err
    assert "(1 shade)" in out


def test_a_union_of_areas_apart_or_unknown_is_refused_in_one_line(run, tmp_path):
    path = FIXTURES / "twemoji" / "1f437.svg"
    code, _, err = run("shade", path, "-o", tmp_path / "o.svg", "--sun", "135,35", "--seed", "area:5+6")  # the eyes
    assert code == 1
    assert "do not touch: a form of several areas is one piece" in err
    assert len(err.strip().splitlines()) == 1
    code, _, err = run("shade", path, "-o", tmp_path / "o.svg", "--sun", "135,35", "--seed", "area:1+99")
    assert code == 1
    assert "area:99: the drawing has 8 areas" in err
    assert not (tmp_path / "o.svg").exists()


def test_a_click_on_a_groups_id_shades_the_groups_union(write_svg_file, run, tmp_path):
    """``--seed id:GROUP`` on a ``<g>``: the areas its shapes paint, as one form (a head and a
    body in two paints); a shape's own id still gives its own area."""
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    path = write_svg_file(
        '<g id="bear"><circle id="body" cx="100" cy="140" r="50" fill="#a0522d"/>'
        '<circle id="head" cx="100" cy="70" r="35" fill="#c0724d"/></g>'
    )
    outputs = {}
    for click in ("id:bear", "id:head"):
        out = tmp_path / f"{click[3:]}.svg"
        code, _, err = run("shade", path, "-o", out, "--sun", "0,40", "--seed", click)
        assert code == 0, err
        # Every piece of the shade: palette paint writes one a paint it lies on (head, body).
        pieces = parse_svg_bytes(out.read_bytes(), out).getroot().xpath("//*[@class='svgshade-shade']")
        outputs[click] = svgpathtools.parse_path(" ".join(p.get("d") for p in pieces))
    bear_box, head_box = (outputs[c].bbox() for c in ("id:bear", "id:head"))  # (xmin, xmax, ymin, ymax)
    assert bear_box[3] > 150  # the group's shade runs down the body...
    assert bear_box[2] < 60  # ...and up the head: one form of both
    assert head_box[3] < 106  # the head's alone stays in the head


# ------------------------------------------------------------------ unions through frames


def bear_svg(dx: float, head_dy: float = 0.0, head_dx: float = 0.0) -> str:
    """A bear of two paints, a head over a body (as a group), moved ``dx`` to the right; the
    head ``head_dy`` further down (and ``head_dx`` further right)."""
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" width="320" height="220" viewBox="0 0 320 220">'
        f'<g id="bear"><circle cx="{100 + dx}" cy="140" r="50" fill="#a0522d"/>'
        f'<circle cx="{100 + dx + head_dx}" cy="{70 + head_dy}" r="35" fill="#c0724d"/></g></svg>'
    )


def bear_job(folder, frames, at: str, light: str = "sun: {azimuth: 0, elevation: 40}"):
    (folder / "frames").mkdir(exist_ok=True)
    for i, text in enumerate(frames, start=1):
        (folder / "frames" / f"bear_{i:02d}.svg").write_text(text)
    job = folder / "job.yaml"
    job.write_text(
        f"frames: frames/bear_*.svg\noutput: out\nlight:\n  {light}\n"
        f"shades:\n  - name: bear\n    seeds:\n      - {{frame: 1, at: '{at}'}}\n"
    )
    return job


@pytest.mark.parametrize("at", ["area:1+2", "id:bear"])
def test_a_union_in_a_job_is_carried_through_every_frame_as_one_form(tmp_path, at):
    """``at: area:1+2`` (or a group's ``id:``) on frame 1: the bear's head and body are one
    form in every frame as it walks and its head bobs; every member area is carried by area
    correspondence (the paper's candidates would each find one member), and report.json keeps
    every member's click."""
    import json

    from svgshade.animation.animate import run_job
    from svgshade.animation.job import job_text, load_job

    moves = [(12.0 * i, 4.0 * math.sin(i)) for i in range(6)]
    job = load_job(bear_job(tmp_path, [bear_svg(dx, dy) for dx, dy in moves], at))
    result = run_job(job)
    assert not result.lost
    for frame, (dx, dy) in zip(result.frames, moves, strict=True):
        (entry,) = frame.shades
        shade = built(entry)
        assert isinstance(shade, svgshade.Shade)
        assert shade.area.polygon.covers(Point(100 + dx, 150)), frame.frame.number  # the body...
        assert shade.area.polygon.covers(Point(100 + dx, 60 + dy)), frame.frame.number  # ...and the head
        assert len(shade.clicks) == 2
        assert_one_clean_shade(shade)
    assert [f.shades[0].status for f in result.frames][1:] == ["propagated"] * 5
    assert {f.shades[0].row.method for f in result.frames[1:]} == {Method.MATCHED}
    rows = json.loads(result.report.read_text())["frames"]
    assert all(len(r["shades"][0]["joined"]) == 1 for r in rows)
    assert f"at: '{at}'" in job_text(job)  # written back as given...
    (tmp_path / "again.yaml").write_text(job_text(job))
    assert load_job(tmp_path / "again.yaml").shades[0].clicks == job.shades[0].clicks  # ...and read back the same


def test_a_union_whose_areas_part_is_lost_with_a_reason(tmp_path):
    """Frame 3's head has left the body: the union's areas no longer touch, so the shade is
    lost there, saying why, and not shaded as the body alone."""
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    frames = [bear_svg(0), bear_svg(6), bear_svg(12, head_dx=150)]
    warnings: list[str] = []
    result = run_job(load_job(bear_job(tmp_path, frames, "area:1+2")), warn=warnings.append)
    assert [f.shades[0].status for f in result.frames] == ["seeded", "propagated", "lost"]
    assert any("or the matched areas do not touch" in w for w in warnings)


def test_a_sweep_takes_a_union_of_areas(tmp_path, run):
    """``svgshade sweep --seed area:1+2``: each light's shade is the union's."""
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    path = tmp_path / "bear.svg"
    path.write_text(bear_svg(0))
    code, _, err = run("sweep", path, "--seed", "area:1+2", "--azimuth", "0,180", "--elevation", "40",
                       "-o", tmp_path / "sweep", "--workers", "1")  # fmt: skip
    assert code == 0, err
    for folder in ("az000-el40", "az180-el40"):
        out = tmp_path / "sweep" / folder / "bear.svg"
        pieces = parse_svg_bytes(out.read_bytes(), out).getroot().xpath("//*[@class='svgshade-shade']")
        _, _, ymin, ymax = svgpathtools.parse_path(" ".join(p.get("d") for p in pieces)).bbox()
        assert ymax - ymin > 120, folder  # across the head and the body: one form


HEAD = '<circle cx="100" cy="70" r="45" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
NECK = '<rect x="80" y="90" width="40" height="90" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'


def test_a_neck_runs_on_under_the_head_so_a_sun_behind_leaves_no_lit_rim_under_the_chin(write_svg_file):
    """A sun above and behind the drawing: a neck drawn as a tube, on under the head, faces
    away from it all along (its normals lie across it; only its ends turn up or down). Read
    off the visible part alone, the chin's edge would be a silhouette facing up, lit."""
    drawing = svgshade.read_svg(write_svg_file(NECK + HEAD))
    sun = svgshade.Sun(90, -45)
    neck = svgshade.build_shade(drawing, sun, (100, 160))
    visible = neck.area.polygon
    assert neck.geometry.area >= 0.95 * visible.area
    assert neck.area.form.silhouette.bounds[1] <= 91.0  # the form reaches the rect's top, under the chin


def test_a_face_under_a_fringe_has_the_whole_faces_terminator(write_svg_file):
    """A fringe drawn over the top of a round face: under a sun from the side, the face's
    shade is the whole face's, clipped to what shows, not a terminator bent along the
    fringe's edge. The oracle: the same face drawn alone, its shade clipped the same way."""
    face = '<circle cx="100" cy="100" r="60" fill="#ffe0c0"/>'
    fringe = '<path d="M30,40 H170 V85 Q100,70 30,85 Z" fill="#6b3a1e"/>'
    sun = svgshade.Sun(10, 35)
    under = svgshade.build_shade(svgshade.read_svg(write_svg_file(face + fringe, name="fringe.svg")), sun, (100, 130))
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(face, name="alone.svg")), sun, (100, 130))
    expected = alone.geometry.intersection(under.area.polygon)
    assert iou(under.geometry, expected) >= 0.97


WHOLE_HEAD = '<circle cx="100" cy="100" r="60" fill="#ffcc4d"/>'  # its chin shows under the muzzle
MUZZLE = '<ellipse cx="100" cy="128" rx="72" ry="24" fill="#ffffff"/>'  # wider than the head


@pytest.mark.parametrize("sun", [svgshade.Sun(90, 40), svgshade.Sun(20, 35), svgshade.Sun(300, 30)])
@pytest.mark.parametrize("clicked", [(100, 60), (100, 157)], ids=["face", "chin"])
def test_a_head_under_a_muzzle_is_one_form_though_its_chin_shows(write_svg_file, sun, clicked):
    """Twemoji's tiger and lion: a head drawn whole under a muzzle wider than it, its chin
    showing below. The hidden part joins the face to the chin, a peek of the same head: the
    form is the whole head, whichever is clicked, and its shade the head's drawn alone,
    clipped to what shows (no band along the muzzle's edge)."""
    under = svgshade.build_shade(
        svgshade.read_svg(write_svg_file(WHOLE_HEAD + MUZZLE, name="muzzle.svg")), sun, clicked
    )
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(WHOLE_HEAD, name="alone.svg")), sun, clicked)
    assert under.area.form.silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
    expected = alone.geometry.intersection(under.area.polygon)
    if expected.area < 0.02 * under.area.polygon.area:  # the head's lit side shows: nearly nothing
        assert under.geometry.area < 0.02 * under.area.polygon.area + expected.area
    else:
        assert iou(under.geometry, expected) >= 0.95


@pytest.mark.parametrize("first", ["face", "chin"])
def test_a_head_and_its_peeking_chin_share_one_form_whichever_is_clicked_first(write_svg_file, first):
    """The face and the chin that peeks out under the muzzle are one form: one object, so one
    surface, built from the face whichever is clicked first, and `svgshade areas` says so."""
    from svgshade.geometry.analysis import Analysis
    from svgshade.geometry.catalog import parts

    drawing = svgshade.read_svg(write_svg_file(WHOLE_HEAD + MUZZLE, name="muzzle.svg"))
    inkmap = Analysis(drawing).inkmap()
    clicks = {"face": (100, 60), "chin": (100, 157)}
    order = [first, *(k for k in clicks if k != first)]
    found = {k: inkmap.area_at(clicks[k]).form for k in order}
    assert found["face"] is found["chin"]
    assert found["face"].silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
    entries = list_areas(drawing)
    hints = parts(drawing, entries)
    face, chin = (
        next(e.number for e in entries if e.paint == "#ffcc4d" and abs(e.point[1] - y) < 40) for y in (60, 157)
    )
    assert hints[face] == hints[chin] == tuple(sorted((face, chin)))


LINE_HEAD = '<circle cx="100" cy="100" r="60" fill="#debb7e"/>'
LINE_BAND = '<path d="M40,100 A60,60 0 0 1 160,100 Q100,70 40,100 Z" fill="#f0d5a8"/>'  # a lighter top, its own tone
LINE_MUZZLE = '<ellipse cx="100" cy="140" rx="28" ry="26" fill="#f7e5c6"/>'  # over the chin, below the head
LINE_INK = (
    '<circle cx="100" cy="100" r="60" fill="none" stroke="#45413c" stroke-width="3"/>'
    '<ellipse cx="100" cy="140" rx="28" ry="26" fill="none" stroke="#45413c" stroke-width="3"/>'
)


@pytest.mark.parametrize("banded", [False, True], ids=["one-paint", "two-bands"])
@pytest.mark.parametrize("sun", [svgshade.Sun(90, 40), svgshade.Sun(300, 35)])
def test_in_line_art_a_face_runs_on_under_a_muzzle_its_own_line_parts_from_it(write_svg_file, sun, banded):
    """Streamline's bear: a muzzle filled over the head and outlined by a line of its own,
    so the line's ink lies between the face and the muzzle's fill. The face's form still runs
    on under the muzzle (the whole head), with or without the artist's lighter band over its
    top, and its shade is the head's drawn alone clipped to what shows: no band along the
    muzzle's line. The oracle: the same head and outline with no muzzle."""
    band = LINE_BAND if banded else ""
    drawing = write_svg_file(LINE_HEAD + band + LINE_MUZZLE + LINE_INK, name="bear.svg")
    under = svgshade.build_shade(svgshade.read_svg(drawing), sun, (100, 95))
    alone_ink = LINE_INK.split("/>")[0] + "/>"
    alone = svgshade.build_shade(
        svgshade.read_svg(write_svg_file(LINE_HEAD + band + alone_ink, name="alone.svg")), sun, (100, 95)
    )
    if banded:
        assert under.area.polygon.covers(Point(100, 50))  # the band is of the face's one form
    assert under.area.form.silhouette.covers(Point(100, 155))  # under the muzzle, in the head
    expected = alone.geometry.intersection(under.area.polygon)
    assert iou(under.geometry, expected) >= 0.95


def test_a_shape_showing_in_two_places_keeps_each_visible_form(write_svg_file):
    """One skin shape under a shirt, showing as a face above it and a hand below: which part
    the hidden skin belongs to is unknown, so each piece's form is the piece that shows."""
    skin = '<rect x="60" y="20" width="80" height="170" rx="30" fill="#ffe0c0"/>'
    shirt = '<rect x="40" y="80" width="120" height="60" fill="#3060c0"/>'
    drawing = svgshade.read_svg(write_svg_file(skin + shirt))
    face = svgshade.build_shade(drawing, svgshade.Sun(90, 40), (100, 50))
    assert face.area.form.silhouette.equals_exact(face.area.outline, 1e-9) or (
        face.area.form.silhouette.symmetric_difference(face.area.outline).area < 1e-6 * face.area.outline.area
    )


MASKED_HEAD = (
    '<defs><clipPath id="head"><circle cx="100" cy="100" r="60"/></clipPath></defs>'
    '<circle cx="100" cy="100" r="60" fill="#fcc21b"/>'
    '<g clip-path="url(#head)" fill="#ffffff">'  # the straps run from rim to rim, clipped to the head
    '<rect x="30" y="100" width="140" height="6"/><rect x="30" y="126" width="140" height="6"/>'
    '<rect x="70" y="92" width="60" height="48" rx="8"/></g>'
)
MASKED_CLICKS = {"face": (100, 70), "between the straps": (50, 116), "chin": (100, 150)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 35), svgshade.Sun(300, 40)])
@pytest.mark.parametrize("clicked", sorted(MASKED_CLICKS))
def test_a_face_divided_by_a_mask_and_its_straps_is_one_form(write_svg_file, sun, clicked):
    """Noto's face with a medical mask: the mask and its straps lie on the head (clipped to
    it) and divide what shows of it into a face, strips between the straps and a chin. They
    are things on the form, as details are, so its form runs on under them: the whole head,
    one for every piece, and each piece's shade is the head's drawn alone, clipped to what
    shows. Before, the face domed on its own and took a band along the straps."""
    masked = svgshade.read_svg(write_svg_file(MASKED_HEAD, name="masked.svg"))
    under = svgshade.build_shade(masked, sun, MASKED_CLICKS[clicked])
    alone = svgshade.build_shade(
        svgshade.read_svg(write_svg_file(MASKED_HEAD.split("<g ")[0], name="alone.svg")), sun, (100, 100)
    )
    assert under.area.form.silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
    assert_the_shade_drawn_alone_where_it_shows(under, alone)
    inkmap = svgshade.Analysis(masked).inkmap()
    assert len({id(inkmap.area_at(point).form) for point in MASKED_CLICKS.values()}) == 1


def assert_the_shade_drawn_alone_where_it_shows(shade, alone):
    """``shade`` is the ``alone`` shade (its form drawn by itself) clipped to what shows of
    its area: nearly nothing where that lies on the lit side."""
    expected = alone.geometry.intersection(shade.area.polygon)
    if expected.area < 0.02 * shade.area.polygon.area:  # on the lit side: nearly nothing
        assert shade.geometry.area < 0.02 * shade.area.polygon.area + expected.area
    else:
        assert iou(shade.geometry, expected) >= 0.95


#: Streamline's nerd: glasses over the head, their lenses within it and their arms (a line)
#: run out past its rim, divide it into a face above and a face below; a bow tie over the chin
#: reaches past the rim too, but divides nothing.
GLASSES_FACE = '<circle cx="100" cy="100" r="60" fill="#ffe500"/>'
GLASSES_HEAD = (
    GLASSES_FACE + '<circle cx="72" cy="85" r="16" fill="#00b8f0"/><circle cx="128" cy="85" r="16" fill="#00b8f0"/>'
    '<path d="M30,85 H170" stroke="#45413c" stroke-width="3" fill="none"/>'
    '<rect x="78" y="150" width="44" height="26" fill="#ff6242"/>'
)
GLASSES_CLICKS = {"above": (100, 50), "below": (100, 130)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 35), svgshade.Sun(60, 40), svgshade.Sun(250, 30)])
@pytest.mark.parametrize("clicked", sorted(GLASSES_CLICKS))
def test_a_head_divided_by_glasses_is_one_form_though_a_bow_tie_reaches_past_it(write_svg_file, sun, clicked):
    """The glasses divide the head, and lie on it; the bow tie over the chin reaches past it
    and divides nothing, so it does not part the pieces the glasses divide: one form, the
    whole head, for both, each shaded as the head drawn alone where it shows. Before, the
    lower piece, asked whether every shape over it lay on the form, counted the bow tie and
    kept to itself, and the upper piece shared its form (the larger's), which does not hold
    it: the face above the glasses took no shade at all."""
    assert_the_whole_head_is_one_form(write_svg_file, GLASSES_HEAD, GLASSES_FACE, GLASSES_CLICKS, clicked, sun)


def assert_the_whole_head_is_one_form(write_svg_file, drawn, head, clicks, clicked, sun):
    """In ``drawn``, every click of ``clicks`` finds one form, the whole ``head`` (a circle of
    radius 60 at the middle), and the ``clicked`` one shades the head drawn alone where it shows."""
    analysis = svgshade.Analysis(svgshade.read_svg(write_svg_file(drawn, name="drawn.svg")))
    shade = svgshade.build_shade(analysis, sun, clicks[clicked])
    assert shade.area.form.silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
    inkmap = analysis.inkmap()
    assert len({id(inkmap.area_at(point).form) for point in clicks.values()}) == 1
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(head, name="alone.svg")), sun, (100, 100))
    assert_the_shade_drawn_alone_where_it_shows(shade, alone)


def test_a_piece_never_takes_a_shared_form_that_does_not_hold_it(write_svg_file, monkeypatch):
    """A piece shares the form of the largest piece its form joins, as a click there finds
    it; should that click find a form that does not hold this piece (the two decided apart),
    the piece keeps its own run on: a form that misses it would shade none of it."""
    elsewhere = Form(shapely.box(300, 300, 400, 400))
    monkeypatch.setattr(InkMap, "_form_of_piece", lambda self, piece, detail_fraction: elsewhere)
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(GLASSES_HEAD, name="nerd.svg"))).inkmap()
    above = inkmap.area_at(GLASSES_CLICKS["above"])
    assert above.form is not elsewhere
    assert above.form.silhouette.covers(above.polygon)


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_streamlines_nerds_face_above_and_below_its_glasses_is_one_form(sun):
    """Streamline's nerd face: the glasses divide the yellow into a face above and a face
    below them, and the bow tie reaches past the chin. Both pieces are one form, the whole
    head (a circle of radius 20), and the face above the glasses takes its share of the shade."""
    path = FIXTURES / "streamline" / "nerd-face.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    above, below = sorted(area_points(path, "#ffe500")[:2], key=lambda p: p[1])
    inkmap = analysis.inkmap()
    forms = {id(inkmap.area_at(point).form) for point in (above, below)}
    assert len(forms) == 1
    assert inkmap.area_at(above).form.silhouette.area == pytest.approx(math.pi * 20**2, rel=0.01)
    assert inkmap.area_at(above).form.silhouette.covers(inkmap.area_at(above).polygon)


#: Fluent's snowman: a head and a body drawn as one white shape, two circles that meet at a
#: waist, and a scarf tied there (clipped to the shape: it lies on it, as a mask does).
SNOWMAN = (
    '<defs><clipPath id="snow"><circle cx="100" cy="60" r="35"/><circle cx="100" cy="140" r="55"/></clipPath></defs>'
    '<path d="M100,25 A35,35 0 1 1 119.96,88.75 A55,55 0 1 1 80.04,88.75 A35,35 0 0 1 100,25 Z" fill="#ffffff"'
    ' stroke="#b4acbc" stroke-width="2"/>'
    '<rect x="40" y="80" width="120" height="18" fill="#0084ce" clip-path="url(#snow)"/>'
)


#: A thin stick held in front of a ball, reaching past it both ways (a guide dog's harness
#: handle, a wand): it divides what shows of the ball, but hides only a strip of it.
STICK = '<rect x="20" y="96" width="160" height="6" fill="#8a5a2b" transform="rotate(30 100 100)"/>'
STICK_CLICKS = {"above": (80, 60), "below": (120, 140)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 35), svgshade.Sun(300, 40)])
@pytest.mark.parametrize("clicked", sorted(STICK_CLICKS))
def test_a_thin_stick_in_front_of_a_form_is_a_strip_on_it(write_svg_file, sun, clicked):
    """A stick in front of a ball, reaching past it, divides what shows of it in two; unlike a
    shirt over a skin shape (which hides as much of it as shows), it hides only a strip, and
    the form runs on under a strip: one form, the whole ball, each piece shaded as the ball
    drawn alone where it shows. Before, each half domed on its own, a highlight along the
    stick on one and a shade along it on the other."""
    assert_the_whole_head_is_one_form(write_svg_file, FLAT_HEAD + STICK, FLAT_HEAD, STICK_CLICKS, clicked, sun)


#: A band wound across a ball, its loose end hanging past the rim (a thread round a spool):
#: wider than a strip (14 of the head's 106 square root), but mostly on the form; and a cap
#: over the top reaching well past it, which only hides the top, dividing nothing. Both in
#: one compound path, as Streamline draws them.
WOUND_BAND = '<path d="M20,94 H160 V108 H20 Z M30,20 H170 V60 H30 Z" fill="#8a5a2b"/>'
WOUND_CLICKS = {"above": (100, 75), "below": (100, 140)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 35), svgshade.Sun(300, 40)])
@pytest.mark.parametrize("clicked", sorted(WOUND_CLICKS))
def test_a_band_wound_across_a_form_with_a_loose_end_is_on_it(write_svg_file, sun, clicked):
    """A band across a ball, a fifth of it hanging past the rim, and a cap over the top in the
    same compound path: the band divides what shows of the ball and lies on it but for its end,
    as a thread wound round a spool does; the cap divides nothing. One form, the whole ball,
    each piece shaded as the ball drawn alone where it shows. Before, the compound path was
    one shape reaching well past the ball (a shirt's case) and each piece domed on its own."""
    assert_the_whole_head_is_one_form(write_svg_file, FLAT_HEAD + WOUND_BAND, FLAT_HEAD, WOUND_CLICKS, clicked, sun)


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_streamline_flex_spools_body_is_one_form_under_its_thread(write_svg_file, sun):
    """Streamline Flex's spool of thread: one light body path, and over it one dark compound
    path of the two caps and the thread wound round the body in two turns, its loose end
    hanging past it. What shows of the body is three bands between the turns; each is of one
    form, the body as drawn, and shaded as the body drawn alone where it shows. Before, each
    band domed on its own, a shade along its lower edge and a highlight in each."""
    path = FIXTURES / "streamline-flex" / "thread-post-tweet-flat.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    bands = area_points(path, "#8fbffa")
    assert len(bands) == 3
    body_path = parse_svg_bytes(path.read_bytes(), path).find(".//{http://www.w3.org/2000/svg}path")
    assert body_path is not None
    assert body_path.get("fill") == "#8fbffa"  # the body, drawn first
    body_svg = f'<path d="{body_path.get("d")}" fill="#8fbffa"/>'
    body = svgshade.read_svg(write_svg_file(body_svg, viewbox="0 0 14 14", name="body.svg"))
    alone = svgshade.build_shade(body, sun, bands[0])
    inkmap = analysis.inkmap()
    assert len({id(inkmap.area_at(point).form) for point in bands}) == 1
    assert inkmap.area_at(bands[0]).form.silhouette.area == pytest.approx(alone.area.polygon.area, rel=0.01)
    for point in bands:
        assert_the_shade_drawn_alone_where_it_shows(svgshade.build_shade(analysis, sun, point), alone)


#: A balloon drawn as line art: its envelope an ellipse, and a narrower ellipse of the same
#: paint over it, its own outline touching the envelope's at the top and the bottom: the
#: middle gore, which divides what shows of the envelope into a left and a right gore.
BALLOON = (
    '<g stroke="#2859c5" stroke-width="6"><ellipse cx="100" cy="100" rx="75" ry="55" fill="#8fbffa"/>'
    '<ellipse cx="100" cy="100" rx="33" ry="55" fill="#8fbffa"/></g>'
)
BALLOON_GORES = {"left": (45, 100), "right": (155, 100)}


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_a_gore_drawn_over_a_balloon_lies_on_it(write_svg_file, sun):
    """The balloon's middle gore lies within its envelope, a shape drawn on it as a mask is on
    a face, though its outline divides the envelope in two: the left and right gores are of one
    form, the envelope as drawn (its fill, out to its line's middle), and each is shaded as the
    envelope drawn alone where it shows.
    Before, the middle gore's fill, grown by its line's width to cover the line between, reached
    past the envelope where the two outlines meet, so it was a thing in front: each side gore
    domed on its own, a shade along the middle gore's edge."""
    analysis = svgshade.Analysis(svgshade.read_svg(write_svg_file(BALLOON, name="balloon.svg")))
    inkmap = analysis.inkmap()
    gores = [inkmap.area_at(point) for point in BALLOON_GORES.values()]
    assert gores[0].form is gores[1].form
    assert gores[0].form.silhouette.area == pytest.approx(math.pi * 75 * 55, rel=0.02)
    envelope = '<ellipse cx="100" cy="100" rx="75" ry="55" fill="#8fbffa"/>'  # its fill, as drawn
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(envelope, name="alone.svg")), sun, (100, 100))
    for point in BALLOON_GORES.values():
        assert_the_shade_drawn_alone_where_it_shows(svgshade.build_shade(analysis, sun, point), alone)


def test_streamline_plumps_balloon_gores_are_one_envelope():
    """Streamline Plump's hot-air balloon, drawn as the balloon above is (an envelope and a
    middle gore of one paint, each with its outline): both side gores are of one form, the
    envelope (an 18 by 13 ellipse), and the middle gore keeps its own, what shows inside its line."""
    path = FIXTURES / "streamline-plump" / "hot-air-balloon.svg"
    inkmap = svgshade.Analysis(svgshade.read_svg(path)).inkmap()
    middle, right, left = (inkmap.area_at(point) for point in area_points(path, "#8fbffa")[:3])
    assert left.form is right.form
    assert left.form.silhouette.area == pytest.approx(math.pi * 18 * 13, rel=0.02)
    assert middle.form is not left.form
    assert middle.form.silhouette.area == pytest.approx(math.pi * 6.5 * 11.5, rel=0.02)  # inside its line


#: A zebra's ball: white, with four black stripes across it, clipped to it (Twemoji's tiger
#: and zebra draw stripes so): shapes of another paint lying on the ball and dividing it.
STRIPED_BALL = (
    '<defs><clipPath id="ball"><circle cx="100" cy="100" r="60"/></clipPath></defs>'
    '<circle cx="100" cy="100" r="60" fill="#f4f4f4"/><g clip-path="url(#ball)" fill="#303030">'
    + "".join(f'<rect x="30" y="{y}" width="140" height="12"/>' for y in (52, 82, 112, 142))
    + "</g>"
)
STRIPE_CLICKS = {"upper stripe": (100, 88), "lower stripe": (100, 118), "white between": (100, 103)}


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
@pytest.mark.parametrize("clicked", sorted(STRIPE_CLICKS))
def test_stripes_across_a_form_are_paint_on_it(write_svg_file, sun, clicked):
    """A stripe lies on the ball, within it, and divides it: paint on the form, not a form of
    its own. A click on a stripe or on the white between finds the one form, the ball, and each
    is shaded as the ball drawn alone where it shows. Before, each stripe domed on its own: a
    shade along its lower edge and a highlight at its end, stripes along the light."""
    ball = '<circle cx="100" cy="100" r="60" fill="#f4f4f4"/>'
    assert_the_whole_head_is_one_form(write_svg_file, STRIPED_BALL, ball, STRIPE_CLICKS, clicked, sun)


def test_every_square_of_a_checked_flag_is_of_the_flags_form(write_svg_file):
    """A checked flag: a dark rectangle, and its light squares drawn over it as one path. Every
    square lies on the flag and the path divides it, so each, the middle one too (met all round
    by one piece of the flag's dark, as an eye is by a face), shares the flag's form."""
    squares = "".join(
        f"M{x},{y} h20 v20 h-20 Z" for row, y in enumerate((40, 60, 80)) for x in range(40 + 20 * (row % 2), 160, 40)
    )
    flag = f'<rect x="40" y="40" width="120" height="60" fill="#2e3ecd"/><path d="{squares}" fill="#6bafff"/>'
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(flag, name="flag.svg"))).inkmap()
    centres = [(x + 10, y + 10) for row, y in enumerate((40, 60, 80)) for x in range(40, 160, 20)]
    forms = {id(inkmap.area_at(point).form) for point in centres}
    assert len(forms) == 1
    assert inkmap.area_at((70, 70)).form.silhouette.area == pytest.approx(120 * 60, rel=0.01)


ON_A_FORM_BUT_NO_BAND_ACROSS_IT = {
    "an eye in a face": (
        '<circle cx="100" cy="100" r="60" fill="#efb086"/><circle cx="80" cy="90" r="10" fill="#303030"/>',
        (80, 90),
    ),
    "a face on the dark shape drawn as its outline": (
        '<circle cx="100" cy="100" r="64" fill="#353541"/><circle cx="100" cy="100" r="60" fill="#efb086"/>',
        (100, 100),
    ),
    "a letter O on a button": (
        '<circle cx="100" cy="100" r="60" fill="#f4900c"/>'
        '<path d="M100,60 A40,40 0 1 1 99.99,60 Z M100,72 A28,28 0 1 0 100.01,72 Z" fill="#ffffff"/>',
        (100, 66),
    ),
    "a lid across a box, wider than a band": (
        '<defs><clipPath id="ball"><circle cx="100" cy="100" r="60"/></clipPath></defs>'
        '<circle cx="100" cy="100" r="60" fill="#84462d"/>'
        '<rect x="30" y="60" width="140" height="40" fill="#5a2d1b" clip-path="url(#ball)"/>',
        (100, 80),
    ),
}


@pytest.mark.parametrize("case", sorted(ON_A_FORM_BUT_NO_BAND_ACROSS_IT))
def test_a_shape_on_a_form_but_no_band_across_it_keeps_its_own_form(write_svg_file, case):
    """A shape lies on one of another paint but is no band across it, so it is a form of its
    own, as the paper's details are: an eye leaves the face one piece round it; a face drawn on
    a dark shape a little larger (Kenney's filled outlines) leaves a ring; what a letter O on a
    button encloses of the button meets no rim of it; a lid across a box cuts it rim to rim,
    but is as wide as a quarter of it, a thing on it (sunglasses are as wide)."""
    drawn, point = ON_A_FORM_BUT_NO_BAND_ACROSS_IT[case]
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(drawn, name="drawn.svg"))).inkmap()
    area = inkmap.area_at(point)
    assert area.form.silhouette.area == pytest.approx(area.polygon.area, rel=0.01)


#: Mauritania's flag as circle-flags draws it: a red field with notches at its sides, a green
#: band over its middle: what shows of the red is a top and a bottom band, as large as each
#: other to the last bits but one.
NOTCHED_FLAG = (
    '<defs><clipPath id="disc"><circle cx="256" cy="256" r="256"/></clipPath></defs><g clip-path="url(#disc)">'
    '<path fill="#d80027" d="M0 0h512v128l-32 128l32 128v128H0V384l32-128L0 128Z"/>'
    '<path fill="#6da544" d="M0 128h512v256H0Z"/></g>'
)


def test_two_bands_as_large_as_each_other_share_one_form(write_svg_file):
    """The red field's two bands each run on under the green into the whole field, and each
    names the larger of the two as the one to build it from. Found two ways (a paint's piece,
    a shape's visible part), one band's size differed from the other's in its last bits, so
    each named the other, without end: a RecursionError. Ranked to nine digits, both name the
    top band, and share its form."""
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(NOTCHED_FLAG, viewbox="0 0 512 512"))).inkmap()
    red = ("#d80027", 1.0)
    as_pieces = [g for g in inkmap.paint_pieces(red) if g.area > 1]
    as_shown = [g for f in inkmap.opaque_fills(red) for g in shapely.get_parts(f.visible_fill) if g.area > 1]
    for way in (as_pieces, as_shown):
        assert max(way, key=areas_module._by_size_then_place).bounds[1] == pytest.approx(0)  # the top band
    top, bottom = inkmap.area_at((256, 64)), inkmap.area_at((256, 448))
    assert top.form is bottom.form
    assert top.form.silhouette.covers(Point(256, 256))


def test_pieces_that_each_name_the_other_still_find_a_form(write_svg_file, monkeypatch):
    """Should two pieces each rank the other first however they are ranked (every rank asked
    here is larger than the last), a piece whose form is being found for the other is not
    asked again: each keeps its run on, and the click finds a form, not a RecursionError."""
    counter = itertools.count()
    monkeypatch.setattr(areas_module, "_by_size_then_place", lambda piece: (next(counter), 0.0, 0.0))
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(NOTCHED_FLAG, viewbox="0 0 512 512"))).inkmap()
    for point in ((256, 64), (256, 448)):
        area = inkmap.area_at(point)
        assert area.form.silhouette.covers(Point(256, 256))


#: Twemoji's frog, drawn so: a pale ellipse for the body first, and the green head over it,
#: reaching past it at the top (its eyes' bumps), its lower edge the mouth.
FROG_BODY = '<ellipse cx="100" cy="110" rx="70" ry="60" fill="#c6e5b3"/>'
FROG_HEAD = (
    '<path d="M30,115 C30,85 40,65 50,58 A16,16 0 1 1 80,50 C93,47 107,47 120,50 A16,16 0 1 1 150,58'
    ' C160,65 170,85 170,115 C140,125 60,125 30,115 Z" fill="#77b255"/>'
)
FROG_CLICKS = {"head": (100, 85), "body": (100, 150)}


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
@pytest.mark.parametrize("clicked", sorted(FROG_CLICKS))
def test_a_head_drawn_over_its_pale_underside_is_one_part_with_it(write_svg_file, sun, clicked):
    """The green head and the pale body are tones of one colour; the head lies within the body
    but for its bumps, and each runs along the rim of the two: the body's underside and its
    upper band, one part whichever is clicked, shaded as the frog drawn in one colour. Before,
    each domed on its own: the head took a second shadow all along its mouth."""
    analysis = svgshade.Analysis(svgshade.read_svg(write_svg_file(FROG_BODY + FROG_HEAD, name="frog.svg")))
    shade = svgshade.build_shade(analysis, sun, FROG_CLICKS[clicked])
    assert all(shade.area.polygon.covers(Point(point)) for point in FROG_CLICKS.values())
    one_colour = (FROG_BODY + FROG_HEAD).replace("#c6e5b3", "#77b255")
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(one_colour, name="alone.svg")), sun, (100, 85))
    assert iou(shade.geometry, alone.geometry) >= 0.95


def test_a_face_over_hair_of_a_near_hue_stays_its_own_part(write_svg_file):
    """The frog's shapes in Twemoji's blonde hair (under) and skin (over), 18 degrees of hue
    apart: tones of one colour as bands go, but another stuff, so each keeps its own part."""
    drawn = (FROG_BODY + FROG_HEAD).replace("#c6e5b3", "#ffe51e").replace("#77b255", "#f3d2a2")
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(drawn, name="hair.svg"))).inkmap()
    face = inkmap.area_at(FROG_CLICKS["head"])
    assert not face.polygon.covers(Point(FROG_CLICKS["body"]))
    assert face.form.silhouette.area < 1.02 * face.polygon.area


def test_a_face_over_a_mane_of_its_tone_stays_its_own_part(write_svg_file):
    """A face drawn over a mane of a tone of its colour lies within it, but the mane shows all
    round it and the face meets no rim of the two: a part of its own, its form the face."""
    mane = '<circle cx="100" cy="100" r="70" fill="#d9822b"/><circle cx="100" cy="105" r="45" fill="#ffb74d"/>'
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(mane, name="lion.svg"))).inkmap()
    face = inkmap.area_at((100, 105))
    assert face.polygon.area == pytest.approx(math.pi * 45**2, rel=0.01)
    assert face.form.silhouette.area == pytest.approx(face.polygon.area, rel=0.01)


#: A round flag as circle-flags draws one: three stripes side by side and a star on the
#: middle one, all clipped to one disc by a mask; no shape under them.
ROUND_FLAG = (
    '<defs><mask id="round"><circle cx="100" cy="100" r="60" fill="#fff"/></mask></defs><g mask="url(#round)">'
    '<rect x="40" y="40" width="40" height="120" fill="#6da544"/><rect x="80" y="40" width="40" height="120"'
    ' fill="#ffda44"/><rect x="120" y="40" width="40" height="120" fill="#d80027"/>'
    '<path d="M100,88 l4,9 h9 l-7,6 l3,9 l-9,-5 l-9,5 l3,-9 l-7,-6 h9 Z" fill="#3a3a3a"/></g>'
)
ROUND_FLAG_CLICKS = {"left stripe": (60, 100), "middle stripe": (100, 130), "right stripe": (140, 100)}


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
@pytest.mark.parametrize("clicked", sorted(ROUND_FLAG_CLICKS))
def test_stripes_clipped_to_one_disc_are_one_form(write_svg_file, sun, clicked):
    """The flag's stripes fill the disc their mask clips them to, each along its rim: one part,
    the disc, whichever stripe is clicked, its shade the disc's drawn alone (the star, a detail,
    cut out). Before, each stripe domed on its own: a shade down its right edge, a highlight
    down its left."""
    analysis = svgshade.Analysis(svgshade.read_svg(write_svg_file(ROUND_FLAG, name="flag.svg")))
    shade = svgshade.build_shade(analysis, sun, ROUND_FLAG_CLICKS[clicked])
    assert shade.area.form.silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
    for point in ROUND_FLAG_CLICKS.values():
        assert shade.area.polygon.covers(Point(point))  # every stripe is of the part
    disc = svgshade.read_svg(write_svg_file('<circle cx="100" cy="100" r="60" fill="#ffda44"/>', name="disc.svg"))
    alone = svgshade.build_shade(disc, sun, (100, 100))
    assert iou(shade.geometry, alone.geometry.intersection(shade.area.polygon)) >= 0.95


#: A round flag of three bands parted by thin white stripes (Mozambique's fimbriations),
#: clipped to one disc: each white stripe is 6% of the disc, under a band's tenth.
FIMBRIATED_FLAG = (
    '<defs><mask id="round"><circle cx="100" cy="100" r="60" fill="#fff"/></mask></defs><g mask="url(#round)">'
    '<rect x="40" y="40" width="120" height="34" fill="#496e2d"/><rect x="40" y="74" width="120" height="6"'
    ' fill="#eeeeee"/><rect x="40" y="80" width="120" height="40" fill="#333333"/><rect x="40" y="120"'
    ' width="120" height="6" fill="#eeeeee"/><rect x="40" y="126" width="120" height="34" fill="#ffda44"/></g>'
)


def test_bands_parted_by_thin_stripes_along_the_rim_are_one_part(write_svg_file):
    """Thin stripes between a clip's bands, along its rim, are of the part too: the bands are
    joined through them, and a click on any band or stripe, first, finds the whole disc. Before,
    the bands were joined only to one another, and each, parted from the next, was its own."""
    drawing = svgshade.read_svg(write_svg_file(FIMBRIATED_FLAG, name="flag.svg"))
    for clicked in ((100, 77), (100, 55), (100, 100), (100, 140)):
        area = svgshade.Analysis(drawing).inkmap().area_at(clicked)  # each click the first
        assert area.form.silhouette.area == pytest.approx(math.pi * 60**2, rel=0.01)
        assert all(area.polygon.covers(Point(100, y)) for y in (55, 77, 100, 123, 140))


@pytest.mark.parametrize(
    ("drawn", "radius"),
    [
        (  # a figure on a background, the whole drawing clipped to its artboard (a Figma export)
            '<defs><clipPath id="board"><rect width="200" height="200"/></clipPath></defs><g clip-path="url(#board)">'
            '<rect width="200" height="200" fill="#deeeff"/><circle cx="100" cy="100" r="50" fill="#f06e00"/></g>',
            50,
        ),
        (  # a lens in its frame: a band inside the clip that meets no rim of it
            '<defs><mask id="round"><circle cx="100" cy="100" r="60" fill="#fff"/></mask></defs>'
            '<g mask="url(#round)"><rect x="40" y="40" width="120" height="120" fill="#3a3a3a"/>'
            '<circle cx="100" cy="100" r="35" fill="#8fd3ff"/></g>',
            35,
        ),
    ],
    ids=["a figure on an artboard", "a lens in its frame"],
)
def test_shapes_under_one_clip_that_are_no_stripes_keep_their_own_forms(write_svg_file, drawn, radius):
    """Shapes clipped alike that are no stripes of the clip's shape: a band-sized piece inside
    it, away from its rim (a disc of ``radius`` at the middle), is a part of its own, its form
    its own, and so is the piece round it."""
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(drawn, name="drawn.svg"))).inkmap()
    inside, around = inkmap.area_at((100, 100)), inkmap.area_at((100, 45))
    assert inside.polygon.area == pytest.approx(math.pi * radius**2, rel=0.01)
    assert inside.form.silhouette.area == pytest.approx(inside.polygon.area, rel=0.01)
    assert not around.polygon.covers(Point(100, 100))


def test_a_strap_over_a_waist_is_a_strip_and_parts_nothing(write_svg_file):
    """The snowman's shape with a thin strap over its waist (a guide dog's harness from its
    nape to its belly): a strip runs on over a waist, so the head and the body are one form,
    where the scarf, a band, parts them."""
    strap = '<rect x="40" y="87" width="120" height="4" fill="#6d4534" clip-path="url(#snow)"/>'
    strapped = SNOWMAN.split("<rect")[0] + strap
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(strapped, name="strapped.svg"))).inkmap()
    assert inkmap.area_at((100, 50)).form is inkmap.area_at((100, 150)).form


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_streamlines_penguins_body_runs_on_under_its_face(write_svg_file, sun):
    """Streamline's penguin: the dark body is a disc (radius 18.99), its white face drawn over
    it with a line of its own, and the part the line art encloses is the dark crescent and its
    lighter band. The body's form is the disc, run on under the face, so the part is shaded as
    the disc drawn alone where it shows (a disc the size of the form: the fill inside the body's
    line). Before, the part was a crescent of its own, with a shade along its inner edge."""
    path = FIXTURES / "streamline" / "penguin-1.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    body = svgshade.build_shade(analysis, sun, area_points(path, "#656769")[0])
    assert body.area.form.silhouette.area == pytest.approx(math.pi * 18.99**2, rel=0.05)
    radius = math.sqrt(body.area.form.silhouette.area / math.pi)
    disc = f'<circle cx="25.76" cy="22.36" r="{radius}" fill="#656769"/>'
    alone = svgshade.build_shade(
        svgshade.read_svg(write_svg_file(disc, viewbox="0 0 48 48", name="disc.svg")), sun, (25.76, 22.36)
    )
    expected = alone.geometry.intersection(body.area.polygon)
    assert iou(body.geometry, expected) >= 0.9


def test_a_scarf_tied_at_a_waist_parts_two_balls_drawn_as_one_shape(write_svg_file):
    """The scarf lies on the white shape and divides it, as a mask divides a face, but at a
    waist: both halves bulge past it, so they are two balls, each its own form (the head
    shaded as a head). A band as wide across a round head divides one form (the mask)."""
    inkmap = svgshade.Analysis(svgshade.read_svg(write_svg_file(SNOWMAN, name="snowman.svg"))).inkmap()
    head, body = inkmap.area_at((100, 50)), inkmap.area_at((100, 150))
    assert head.form is not body.form
    assert head.form.silhouette.area < 0.5 * (head.polygon.area + body.polygon.area)
    assert not head.form.silhouette.covers(Point(100, 150))
    assert not body.form.silhouette.covers(Point(100, 50))


FLAT_HEAD = '<circle cx="100" cy="100" r="60" fill="#efb086"/>'
#: An artist's shade band over the head's left, in a darker tone of its colour (EmojiOne's
#: nose): the circle's left arc and a flatter arc inside it through its top and bottom.
FLAT_BAND = '<path d="M100,40 A60,60 0 0 0 100,160 A75,75 0 0 1 100,40 Z" fill="{paint}"/>'
FLAT_CLICKS = {"head": (130, 100), "band": (50, 100)}


@pytest.mark.parametrize("sun", [svgshade.Sun(0, 40), svgshade.Sun(180, 35), svgshade.Sun(250, 30)])
@pytest.mark.parametrize("clicked", sorted(FLAT_CLICKS))
def test_in_flat_art_a_band_over_a_form_is_shaded_as_part_of_it(write_svg_file, sun, clicked):
    """Flat art with no outline draws an artist's shade band over the form, a tone of its
    colour along its rim. A click on the head or on the band shades the one part: the shade
    of the head drawn alone, in one paint, whichever is clicked, crossing the band where it
    falls there (a sun from the right), and none along the band's inner edge. Before, each
    was shaded as its own form: a crescent along the band's edge, on the part's lit side."""
    band = FLAT_BAND.format(paint="#dda37c")
    assert_one_part_shaded_as_drawn_alone(write_svg_file, FLAT_HEAD + band, FLAT_HEAD, FLAT_CLICKS, clicked, sun)


def assert_one_part_shaded_as_drawn_alone(write_svg_file, drawn, alone, clicks, clicked, sun):
    """Every click of ``clicks`` (by name) in the drawing ``drawn`` finds one part of one form,
    and the ``clicked`` one shades it as the first click shades ``alone`` (the part drawn alone)."""
    analysis = svgshade.Analysis(svgshade.read_svg(write_svg_file(drawn, name="drawn.svg")))
    shades = {name: svgshade.build_shade(analysis, sun, point) for name, point in clicks.items()}
    shade = shades[clicked]
    assert len({id(s.area.form) for s in shades.values()}) == 1
    for point in clicks.values():
        assert shade.area.polygon.covers(Point(point))
    first = next(iter(clicks.values()))
    by_itself = svgshade.build_shade(svgshade.read_svg(write_svg_file(alone, name="alone.svg")), sun, first)
    assert iou(shade.geometry, by_itself.geometry) >= 0.95
    assert_one_clean_shade(shade)


def _rim_crescent(depth: float, paint: str) -> str:
    """A thin crescent along the head's lower right rim (FLAT_HEAD's circle), from -20 to 110
    degrees, ``depth`` units deep at its middle: its outer arc the head's own, its inner arc a
    flatter one back (Noto's faces' orange crescent). 6 deep: 4.6% of the head, and 0.52 of its
    rim on the head's."""
    x1, y1 = 100 + 60 * math.cos(math.radians(-20)), 100 + 60 * math.sin(math.radians(-20))
    x2, y2 = 100 + 60 * math.cos(math.radians(110)), 100 + 60 * math.sin(math.radians(110))
    half_chord, sagitta = 60 * math.sin(math.radians(65)), 60 * (1 - math.cos(math.radians(65))) - depth
    radius = (half_chord**2 + sagitta**2) / (2 * sagitta)
    return f'<path d="M{x1},{y1} A60,60 0 0 1 {x2},{y2} A{radius},{radius} 0 0 0 {x1},{y1} Z" fill="{paint}"/>'


#: A radial gradient from a yellow out to an orange, as Noto paints its faces.
GRADIENT_HEAD = (
    '<defs><radialGradient id="skin" cx="100" cy="90" r="60" gradientUnits="userSpaceOnUse">'
    '<stop offset="0.5" stop-color="#fde030"/><stop offset="1" stop-color="#f4a223"/></radialGradient></defs>'
    '<circle cx="100" cy="100" r="60" fill="url(#skin)"/>'
)
RIM_CLICKS = {"head": (100, 90), "crescent": (140.3, 140.3)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(45, 35), svgshade.Sun(300, 30)])
@pytest.mark.parametrize("clicked", sorted(RIM_CLICKS))
@pytest.mark.parametrize(
    ("head", "paint"), [(FLAT_HEAD, "#dda37c"), (GRADIENT_HEAD, "#eb8f00")], ids=["flat-head", "gradient-head"]
)
def test_a_thin_crescent_along_a_forms_rim_is_a_band_of_it(write_svg_file, sun, clicked, head, paint):
    """Noto draws each face as a radial gradient from yellow out to orange, and over its lower
    rim a thin crescent of flat orange: 4.6% of the face, too small for a band by its size
    alone, but along the rim for half its own. It is a band of the face: a click on either
    shades the head drawn alone, whichever is clicked, the shade crossing the crescent on the
    far side. Before, the crescent was a form of its own (and a gradient no paint's tone), a
    thin dome with a shade along its outer edge and a highlight in dashes along its inner."""
    assert_one_part_shaded_as_drawn_alone(
        write_svg_file, head + _rim_crescent(6, paint), head, RIM_CLICKS, clicked, sun
    )


@pytest.mark.parametrize(
    ("shape", "inside"),
    [
        (_rim_crescent(1.5, "#dda37c"), (148.2, 134.6)),  # 0.6% of the head: a rim line, no band
        ('<circle cx="136" cy="136" r="9" fill="#dda37c"/>', (136, 136)),  # a spot touching the rim
    ],
    ids=["too-thin", "spot-at-the-rim"],
)
def test_a_small_shape_of_the_forms_tone_at_its_rim_that_is_no_band_stays_apart(write_svg_file, shape, inside):
    """The rim band's bounds: a crescent under 2% of the head, and a spot of the head's tone
    that touches the rim at a point (none of its own rim along the head's), stay apart."""
    drawing = svgshade.read_svg(write_svg_file(FLAT_HEAD + shape, name="head.svg"))
    inkmap = svgshade.Analysis(drawing).inkmap()
    assert inkmap.area_at(inside).polygon.area < 0.03 * math.pi * 60**2  # the shape's own
    assert not inkmap.area_at(FLAT_CLICKS["head"]).polygon.covers(Point(inside))


#: Fxemoji's buttons: a rounded square, a thin band of a darker tone along its bottom rim (8.7%
#: of the square, 0.53 of its rim along the square's), and a white glyph over it that divides it
#: (here a thick frame: the orange shows outside it and inside it).
BUTTON = '<rect x="20" y="20" width="160" height="160" rx="12" fill="#ffb636"/>'
BUTTON_BAND = '<path d="M20,166 H180 V168 A12,12 0 0 1 168,180 H32 A12,12 0 0 1 20,168 Z" fill="#ed9b43"/>'
BUTTON_GLYPH = '<path d="M60,60 H140 V140 H60 Z M80,80 V120 H120 V80 Z" fill="#ffffff" fill-rule="evenodd"/>'


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(250, 35)])
@pytest.mark.parametrize("clicked", [(40, 40), (100, 174), (100, 100)], ids=["outside", "band", "inside"])
def test_a_buttons_band_joins_a_form_that_runs_on_under_the_glyph_that_divides_it(write_svg_file, sun, clicked):
    """Fxemoji's buttons: the band along the bottom is the button's, and the button's form
    still runs on under the glyph that divides what shows of it, whichever piece is clicked:
    the shade is the button's drawn without the band (its form the whole square). Before, the
    band was a form of its own; joined, the part's form stopped at the glyph's edge (domed
    between its strokes: highlights in scraps round the glyph), as the run on was looked for
    past the part's outline only, not in its holes."""
    banded = svgshade.read_svg(write_svg_file(BUTTON + BUTTON_BAND + BUTTON_GLYPH, name="button.svg"))
    shade = svgshade.build_shade(banded, sun, clicked)
    square = shapely.box(20, 20, 180, 180).buffer(-12).buffer(12)
    assert shade.area.form.silhouette.area == pytest.approx(square.area, rel=0.01)
    if clicked != (100, 100):  # the band and what shows outside the glyph are one part
        assert shade.area.polygon.covers(Point(100, 174))
        assert shade.area.polygon.covers(Point(40, 40))
    plain = svgshade.read_svg(write_svg_file(BUTTON + BUTTON_GLYPH, name="plain.svg"))
    alone = svgshade.build_shade(plain, sun, clicked)
    if alone.geometry.is_empty:  # the piece inside the glyph lies in the middle, lit
        assert shade.geometry.is_empty
    else:
        assert iou(shade.geometry, alone.geometry) >= 0.95


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_notos_face_and_the_crescent_along_its_rim_are_one_form(sun):
    """Noto's heart-eyes face: a radial gradient from yellow out to orange, and a crescent of
    flat orange over its lower right rim. A click on the crescent shades the face, as a click
    on the face does, and the face's shade runs on across the crescent where it lies there."""
    path = FIXTURES / "noto" / "1f60d.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    (crescent,) = area_points(path, "#eb8f00")
    face = list_areas(analysis)[0].point  # the largest area: the face
    on_face, on_crescent = (svgshade.build_shade(analysis, sun, p) for p in (face, crescent))
    assert on_crescent.area.form is on_face.area.form
    assert on_face.area.polygon.covers(Point(crescent))
    assert on_crescent.geometry.symmetric_difference(on_face.geometry).area <= 1e-6 * on_face.area.polygon.area
    assert_one_clean_shade(on_face)


def _stepped_glow(steps: int) -> str:
    """Noto's angry face's glow: ``steps`` nested ellipses over the head, clipped to it, each a
    step of colour from the head's yellow toward an orange (0.005-0.008 apart in OKLab)."""
    start, end = (0xFC, 0xC2, 0x1B), (0xF7, 0x93, 0x29)
    shapes = []
    for k in range(1, steps + 1):
        t = k / 8
        colour = "#" + "".join(f"{round(a + (b - a) * t):02x}" for a, b in zip(start, end, strict=True))
        shapes.append(f'<ellipse cx="100" cy="70" rx="{70 - 6 * k}" ry="{44 - 4 * k}" fill="{colour}"/>')
    return f'<g clip-path="url(#head)">{"".join(shapes)}</g>'


GLOW_HEAD = '<defs><clipPath id="head"><circle cx="100" cy="100" r="60"/></clipPath></defs>' + (
    '<circle cx="100" cy="100" r="60" fill="#fcc21b"/>'
)
GLOW_CLICKS = {"face": (100, 140), "outer ring": (100, 108), "inner ring": (100, 70)}


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(300, 35)])
@pytest.mark.parametrize("clicked", sorted(GLOW_CLICKS))
def test_a_glow_drawn_in_steps_of_colour_is_paint_on_the_form(write_svg_file, sun, clicked):
    """Noto's angry face: a glow drawn as a stack of opaque shapes, each a step of colour from
    the one under it. The eye sees a gradient with no edge; a paint bucket sees rings. So the
    face and every ring are one part, whichever is clicked, shaded as the head drawn alone:
    before, each ring domed on its own, a stripe along it on the far side."""
    drawing = svgshade.read_svg(write_svg_file(GLOW_HEAD + _stepped_glow(8), name="glow.svg"))
    shade = svgshade.build_shade(drawing, sun, GLOW_CLICKS[clicked])
    for point in GLOW_CLICKS.values():
        assert shade.area.polygon.covers(Point(point))
    alone = svgshade.build_shade(svgshade.read_svg(write_svg_file(GLOW_HEAD, name="alone.svg")), sun, (100, 100))
    assert iou(shade.geometry, alone.geometry) >= 0.95


@pytest.mark.parametrize(("steps", "one_part"), [(1, False), (2, True)], ids=["two-paints", "three-paints"])
def test_two_paints_a_step_apart_are_two_parts_three_are_a_glow(write_svg_file, steps, one_part):
    """Two paints as near as a glow's steps are two parts the artist told apart (Twemoji's
    fox: its ears' orange and its face's lie 0.010 apart): a gradient is three paints or more.
    Here a patch inside the face, off its rim (no band), of one step or two."""
    patches = "".join(
        f'<ellipse cx="100" cy="90" rx="{30 - 8 * k}" ry="{20 - 5 * k}" fill="{colour}"/>'
        for k, colour in enumerate(["#fbbe1c", "#fbb91e"][:steps])
    )
    drawing = svgshade.read_svg(write_svg_file(GLOW_HEAD + patches, name="patch.svg"))
    inkmap = svgshade.Analysis(drawing).inkmap()
    assert inkmap.area_at((100, 140)).polygon.covers(Point(100, 90)) is one_part


#: A base under the head in the band's own tone, drawn first, whose visible part touches the
#: band along the head's lower left: one paint, so one piece with the band.
FLAT_BASE = '<rect x="20" y="150" width="160" height="24" fill="#dda37c"/>'


@pytest.mark.parametrize("sun", [svgshade.Sun(0, 40), svgshade.Sun(180, 35)])
@pytest.mark.parametrize("clicked", sorted(FLAT_CLICKS))
def test_a_band_whose_paint_runs_on_into_a_shape_beside_the_form_is_still_its_band(write_svg_file, sun, clicked):
    """EmojiOne's mantel clock: the dark tone of its body's left half is its base's too, and
    the two touch, so the paint bucket's piece is the band and the base. The band is still
    the part's: the piece's part painted over the form, not the base drawn under it, which
    stays out of the part. The oracle is the same drawing without the base (the head and its
    band as one form). Before, the band domed on its own, with a shade along its inner edge."""
    band = FLAT_BAND.format(paint="#dda37c")
    based = svgshade.read_svg(write_svg_file(FLAT_BASE + FLAT_HEAD + band, name="clock.svg"))
    shade = svgshade.build_shade(based, sun, FLAT_CLICKS[clicked])
    for point in FLAT_CLICKS.values():
        assert shade.area.polygon.covers(Point(point))
    assert not shade.area.polygon.intersects(Point(30, 168))  # the base, below the head
    alone = svgshade.build_shade(
        svgshade.read_svg(write_svg_file(FLAT_HEAD + band, name="alone.svg")), sun, FLAT_CLICKS[clicked]
    )
    assert iou(shade.geometry, alone.geometry) >= 0.95


@pytest.mark.parametrize(
    ("shape", "inside"),
    [
        (FLAT_BAND.format(paint="#6aa0d8"), (50, 100)),  # a crescent of another colour: a part of its own
        (FLAT_BAND.format(paint="#4d3322"), (50, 100)),  # of the head's hue, far darker (a car's glass and frame)
        ('<ellipse cx="100" cy="130" rx="35" ry="30" fill="#f7d0b0"/>', (100, 140)),  # a muzzle meeting the chin
        ('<circle cx="90" cy="90" r="25" fill="#dda37c"/>', (90, 90)),  # a patch round an eye
    ],
    ids=["other-colour", "far-darker", "muzzle", "patch"],
)
def test_in_flat_art_a_shape_on_a_form_that_is_no_band_stays_apart(write_svg_file, shape, inside):
    """What is no band stays apart: a crescent of another colour or of the head's hue at under
    half its value, and shapes of the head's tones that do not run along its rim for a third
    of their own (a muzzle meeting the chin, a patch round an eye)."""
    drawing = svgshade.read_svg(write_svg_file(FLAT_HEAD + shape, name="head.svg"))
    inkmap = svgshade.Analysis(drawing).inkmap()
    assert not inkmap.area_at((150, 80)).polygon.covers(Point(inside))
    assert not inkmap.area_at(inside).polygon.covers(Point(150, 80))


def test_in_flat_art_a_band_over_a_shape_whose_fill_has_a_spike_is_found(write_svg_file):
    """A path that runs out and back along one line (Twemoji's koala's head has such a spike)
    fills a polygon and a line, a geometry collection, which has no boundary: the band over
    it is found all the same, where the rim of the shapes under it was read from the whole."""
    spiked = '<path d="M100,40 L100,20 L100,40 A60,60 0 1 0 100,160 A60,60 0 1 0 100,40 Z" fill="#efb086"/>'
    drawing = svgshade.read_svg(write_svg_file(spiked + FLAT_BAND.format(paint="#dda37c"), name="spiked.svg"))
    inkmap = svgshade.Analysis(drawing).inkmap()
    assert inkmap.area_at(FLAT_CLICKS["band"]).polygon.area == pytest.approx(math.pi * 60**2, rel=0.01)


@pytest.mark.parametrize("sun", SUNS, ids=SUN_IDS)
def test_notos_hearts_are_each_one_part_with_their_darker_band(sun):
    """Noto's heart-eyes: each heart a red shape with a darker red band drawn over its top
    right, no outline. A click on the band shades the whole heart, as a click on the heart
    does: one form, one shade, a crescent of the whole heart where it shows."""
    path = FIXTURES / "noto" / "1f60d.svg"
    analysis = svgshade.Analysis(svgshade.read_svg(path))
    hearts, bands = area_points(path, "#f44336"), area_points(path, "#c62828")[:2]  # the two largest: the bands
    assert len(hearts) == 2
    for band in bands:
        heart = next(h for h in hearts if Point(h).distance(Point(band)) < 40)
        on_heart, on_band = (svgshade.build_shade(analysis, sun, p) for p in (heart, band))
        assert on_band.area.form is on_heart.area.form
        assert on_heart.area.polygon.covers(Point(band))
        assert on_band.geometry.symmetric_difference(on_heart.geometry).area <= 1e-6 * on_heart.area.polygon.area
        assert_a_crescent_under_its_details(on_band)
        assert_one_clean_shade(on_band)
