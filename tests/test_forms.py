"""A form is what an artist shades as one thing (issue 23), on real drawings.

- Details never shape the surface: each piece of a shade reaches the form's rim (a crescent
  does; a patch on the lit side of an eye or a spot would not), and pieces are apart only
  where something is drawn between them.
- Nested colour bands inside one outline are one form: a click on any band shades the whole
  part, across the bands.

Drawings: fixtures/streamline (Streamline Emojis, CC BY 4.0), fixtures/twemoji (Twemoji,
CC BY 4.0), and the Tux Paint toadstool read from ../shared/corpus (see fixtures/CREDITS.md).
"""

from __future__ import annotations

import pytest
import shapely
import svgpathtools
from shapely.geometry import Point

import svgshade
from helpers import FIXTURES, assert_one_clean_shade, corpus
from svgshade.catalog import list_areas
from svgshade.safexml import parse_svg_bytes

SUNS = [svgshade.Sun(135, 40), svgshade.Sun(300, 30), svgshade.Sun(200, 55)]
SUN_IDS = ["sun-135-40", "sun-300-30", "sun-200-55"]


def pieces(geometry):
    return [g for g in getattr(geometry, "geoms", [geometry]) if not g.is_empty]


def assert_a_crescent_under_its_details(shade: svgshade.Shade) -> None:
    """Every piece of the shade reaches the form's rim: a crescent does, and so do its pieces
    where a whisker or a spot drawn over it cuts it; a patch on the lit side of an eye or a
    spot, or a band along a stripe, would not."""
    rim = shade.area.outline.exterior.buffer(shade.area.pixel * 2)
    for piece in pieces(shade.geometry):
        assert piece.intersects(rim), f"a patch away from the rim at {piece.representative_point()}"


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
    drawing = svgshade.read_svg(path)
    clicks = [area_points(path, paint)[0] for paint in BANDED[name]]
    shades = [svgshade.build_shade(drawing, sun, click) for click in clicks]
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


def test_a_union_of_areas_is_one_form(run, tmp_path):
    """``--seed area:1+2``: the Twemoji pig's face and snout (two paints, touching) shaded as
    one form: one surface inflated from their union, the shade across both; the same from the
    API's ``joined`` clicks, whichever area comes first."""
    from svgshade.areas import InkMap

    path = FIXTURES / "twemoji" / "1f437.svg"
    drawing = svgshade.read_svg(path)
    entries = list_areas(drawing)
    face, snout = entries[0].point, entries[1].point
    sun = svgshade.Sun(135, 35)
    alone = svgshade.build_shade(drawing, sun, face)
    united = svgshade.build_shade(drawing, sun, face, joined=[snout])
    again = svgshade.build_shade(drawing, sun, snout, joined=[face])
    assert united.area.polygon.covers(Point(snout))
    assert united.area.polygon.covers(Point(face))
    assert not alone.area.polygon.covers(Point(snout))
    assert united.area.form is again.area.form  # kept: another light only re-thresholds it
    assert united.geometry.symmetric_difference(again.geometry).area <= 1e-6 * united.geometry.area
    assert united.geometry.intersection(InkMap.of(drawing).area_at(snout).polygon).area > 0  # across the snout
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
    path = write_svg_file(
        '<g id="bear"><circle id="body" cx="100" cy="140" r="50" fill="#a0522d"/>'
        '<circle id="head" cx="100" cy="70" r="35" fill="#c0724d"/></g>'
    )
    outputs = {}
    for click in ("id:bear", "id:head"):
        out = tmp_path / f"{click[3:]}.svg"
        code, _, err = run("shade", path, "-o", out, "--sun", "0,40", "--seed", click)
        assert code == 0, err
        (element,) = parse_svg_bytes(out.read_bytes(), out).getroot().xpath("//*[@class='svgshade-shade']")
        outputs[click] = svgpathtools.parse_path(element.get("d"))
    bear_box, head_box = (outputs[c].bbox() for c in ("id:bear", "id:head"))  # (xmin, xmax, ymin, ymax)
    assert bear_box[3] > 150  # the group's shade runs down the body...
    assert bear_box[2] < 60  # ...and up the head: one form of both
    assert head_box[3] < 106  # the head's alone stays in the head
