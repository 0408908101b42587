"""``svgshade areas``: every area, numbered, with a click deep inside it; ``area:N`` clicks."""

from __future__ import annotations

import json

import pytest
from lxml import etree
from PIL import Image
from shapely.geometry import Point

import svgshade
from helpers import FIXTURES, corpus
from svgshade.areas import InkMap
from svgshade.catalog import list_areas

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
    inkmap = InkMap.of(drawing)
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


def test_an_area_number_past_the_last_says_how_many_there_are(run, tmp_path):
    path = FIXTURES / "openmoji/1F600.svg"
    count = len(list_areas(svgshade.read_svg(path)))
    code, _, err = run("shade", path, "-o", tmp_path / "o.svg", "--sun", "135,40", "--seed", "area:999")
    assert code == 1
    assert f"area:999: the drawing has {count} areas" in err
