"""``svgshade areas``: every area, numbered, with a click deep inside it; ``area:N`` clicks."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import shapely
from lxml import etree
from PIL import Image
from shapely.geometry import Point, Polygon

import svgshade
from helpers import FIXTURES, corpus
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.catalog import list_areas

DRAWINGS = ["openmoji/1F600.svg", "openmoji/1F427.svg", "twemoji/1f344.svg", "twemoji/1f43c.svg", "kenney"]


def path_of(name: str):
    if name == "kenney":
        return corpus("kenney-platformer/character_beige_idle.svg")
    if name.startswith("twemoji/"):
        return corpus(name)
    return FIXTURES / name


@pytest.mark.parametrize("name", DRAWINGS)
def test_each_listed_point_clicks_its_own_area(name):
    drawing = svgshade.read_svg(path_of(name))
    entries = list_areas(drawing)
    assert [e.number for e in entries] == list(range(1, len(entries) + 1))
    assert [e.size for e in entries] == sorted((e.size for e in entries), reverse=True)
    inkmap = Analysis(drawing).inkmap()
    for entry in entries:
        found = inkmap.area_at(entry.point).polygon
        assert found.symmetric_difference(entry.polygon).area < 1e-6 * entry.size, entry.number
        # Deep inside: at least as far from the area's edges as its centroid or its
        # representative point (the pole of inaccessibility is the farthest).
        depth = entry.polygon.boundary.distance(Point(entry.point))
        others = [entry.polygon.representative_point(), entry.polygon.centroid]
        assert all(depth >= 0.97 * entry.polygon.boundary.distance(o) for o in others if entry.polygon.contains(o))


@pytest.mark.parametrize("name", DRAWINGS)
def test_the_command_lists_draws_and_tells_json(name, run, tmp_path):
    path = path_of(name)
    code, out, err = run("areas", path, "--json")
    assert code == 0, err
    listed = json.loads(out)["areas"]
    assert [a["number"] for a in listed] == [e.number for e in list_areas(svgshade.read_svg(path))]
    png, svg = tmp_path / "map.png", tmp_path / "map.svg"
    code, out, err = run("areas", path, "-o", png, "--width", "300")
    assert code == 0, err
    assert f"{len(listed)} area" in out
    assert Image.open(png).size[0] == 300
    code, _, err = run("areas", path, "-o", svg)
    assert code == 0, err
    labels = etree.parse(str(svg)).getroot().findall(".//{http://www.w3.org/2000/svg}text")
    assert [t.text for t in labels] == [str(a["number"]) for a in listed]


def test_an_area_click_is_the_click_at_its_point(run, tmp_path):
    path = FIXTURES / "openmoji/1F600.svg"
    entry = list_areas(svgshade.read_svg(path))[0]
    by_number, by_point = tmp_path / "n.svg", tmp_path / "p.svg"
    x, y = entry.point
    assert run("shade", path, "-o", by_number, "--sun", "135,40", "--seed", "area:1")[0] == 0
    assert run("shade", path, "-o", by_point, "--sun", "135,40", "--seed", f"{x!r},{y!r}")[0] == 0
    assert by_number.read_bytes() == by_point.read_bytes()


def test_an_area_number_past_the_last_says_how_many_there_are(run, tmp_path, write_svg_file):
    path = FIXTURES / "openmoji/1F600.svg"
    count = len(list_areas(svgshade.read_svg(path)))
    code, _, err = run("shade", path, "-o", tmp_path / "o.svg", "--sun", "135,40", "--seed", "area:999")
    assert code == 1
    assert f"area:999: the drawing has {count} areas" in err
    one = write_svg_file('<circle cx="100" cy="100" r="50" fill="#ffe" stroke="#000"/>')
    code, _, err = run("shade", one, "-o", tmp_path / "one.svg", "--sun", "135,40", "--seed", "area:2")
    assert code == 1
    assert "area:2: the drawing has 1 area (see svgshade areas)" in err


def test_a_mosaic_of_a_paint_a_tile_lists_each_tiles_visible_part(tmp_path):
    """Traced art: nearly every shape its own paint. Oracle: painter's order done here with
    shapely, each tile less the tiles painted after it; the listing holds each visible part
    above the sliver floor, in its paint, and nothing else (not the specks below it, nor
    the canvas). Two tiles far apart share a paint: two areas of one paint."""
    import random

    from shapely.geometry import box
    from shapely.ops import unary_union

    from helpers import svg_text
    from svgshade.geometry.catalog import MIN_SHARE

    rng = random.Random(11)
    tiles: list[tuple[Polygon, str]] = []
    for row in range(8):
        for column in range(8):
            x, y = column * 10 + rng.uniform(-0.25, 0.25), row * 10 + rng.uniform(-0.25, 0.25)
            tiles.append((box(x, y, x + 11, y + 11), f"#{len(tiles) * 4099 + 0x102030:06x}"))
    tiles[63] = (tiles[63][0], tiles[0][1])  # the last tile in the first one's paint
    specks = [(box(12 * i + 5, 33, 12 * i + 5.5, 33.5), f"#ff{i:02x}00") for i in range(5)]  # painted last, too small
    painted = tiles + specks
    body = "".join(
        f'<rect x="{g.bounds[0]!r}" y="{g.bounds[1]!r}" width="{g.bounds[2] - g.bounds[0]!r}" '
        f'height="{g.bounds[3] - g.bounds[1]!r}" fill="{paint}"/>'
        for g, paint in painted
    )
    path = tmp_path / "mosaic.svg"
    path.write_text(svg_text(body, viewbox="-5 -5 95 95"))
    x0, y0, x1, y1 = unary_union([g for g, _ in painted]).bounds
    floor = MIN_SHARE * (x1 - x0) * (y1 - y0)
    expected = []
    for i, (tile, paint) in enumerate(tiles):
        visible = tile.difference(unary_union([g for g, _ in painted[i + 1 :]])) if i + 1 < len(painted) else tile
        expected += [(paint, g) for g in shapely.get_parts(visible) if g.area > floor]
    assert all(g.area < floor for g, _ in specks)

    entries = list_areas(svgshade.read_svg(path))
    assert len(entries) == len(expected) == 64
    for paint, polygon in expected:
        (match,) = [e for e in entries if e.polygon.symmetric_difference(polygon).area < 1e-6 * polygon.area]
        assert match.paint == paint


def test_the_listing_says_which_areas_are_one_form(run):
    """The Streamline snail's shell is two bands in one outline: areas 2 and 3, one form."""
    path = FIXTURES / "streamline" / "snail.svg"
    code, out, err = run("areas", path)
    assert code == 0, err
    rows = {line.split()[0]: line for line in out.splitlines()[1:]}
    assert rows["2"].endswith("one form with 2+3")
    assert rows["3"].endswith("one form with 2+3")
    assert "one form" not in rows["1"]  # the body, with its gloss as a detail
    code, out, err = run("areas", path, "--json")
    assert code == 0, err
    parts = {row["number"]: row.get("part") for row in json.loads(out)["areas"]}
    assert parts[2] == parts[3] == [2, 3]
    assert parts[1] is None


@pytest.mark.process  # a fresh interpreter, started as the command is
def test_a_reader_that_stops_reading_does_not_stop_the_map(tmp_path):
    """``svgshade areas IN -o MAP.png | head``: the pipe closes before the listing is done;
    the map is written all the same, nothing is said on stderr and the exit status is 0."""
    import subprocess
    import sys

    drawing = tmp_path / "many.svg"
    circles = "".join(
        f'<circle cx="{10 + 20 * (i % 20)}" cy="{10 + 20 * (i // 20)}" r="8" fill="#{i * 9973 % 0xFFFFFF:06x}"/>'
        for i in range(100)
    )
    drawing.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 400 400">{circles}</svg>')
    svgshade = Path(sys.executable).with_name("svgshade")
    for attempt in range(2):
        target = tmp_path / f"map-{attempt}.png"
        reader, writer = os.pipe()
        os.close(reader)  # the reader has gone before anything is printed
        done = subprocess.run(
            [svgshade, "areas", drawing, "-o", target], stdout=writer, stderr=subprocess.PIPE, text=True, check=False
        )
        os.close(writer)
        assert done.returncode == 0, done.stderr
        assert done.stderr == ""
        assert target.stat().st_size > 1000
