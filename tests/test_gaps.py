"""Gaps in line art: stroke ends, and ends of outlines drawn as filled ribbons, that stop short
of other ink (issues 9 and 24, --close-gaps)."""

from __future__ import annotations

import math
import re

import pytest
from shapely.geometry import LineString, Point, box

import svgshade
from helpers import eq1_fraction
from svgshade.errors import SeedError
from svgshade.geometry.gaps import _ribbon_tips, suggested_size

# A circle of radius 100 drawn as an arc whose ends stop about 1.8 units apart, at (300, 200).
GAPPED = '<path d="M299.996,200.9 A100,100 0 1 1 299.996,199.1" fill="none" stroke="#000" stroke-width="2"/>'
SUN = svgshade.Sun(135, 40)


@pytest.fixture
def gapped(write_svg_file):
    return write_svg_file(GAPPED, viewbox="0 0 400 400")


def test_an_area_that_leaks_says_where_how_wide_and_what_to_pass(gapped):
    drawing = svgshade.read_svg(gapped)
    with pytest.raises(SeedError) as caught:
        svgshade.build_shade(drawing, SUN, (200, 200))
    found = re.search(
        r"seed \(200, 200\) is in an area that leaks through a gap of about ([\d.]+) units "
        r"near \(([\d.]+), ([\d.]+)\); try --close-gaps ([\d.]+)",
        str(caught.value),
    )
    assert found, str(caught.value)
    width, x, y, size = (float(v) for v in found.groups())
    assert width == pytest.approx(1.8, abs=0.15)  # between the butt ends, flattened arcs
    assert math.hypot(x - 300, y - 200) < 1.5
    assert size == 2


def test_closing_the_gap_makes_the_area_and_its_shade(gapped):
    drawing = svgshade.read_svg(gapped)
    shade = svgshade.build_shade(drawing, SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=2))
    assert shade.area.polygon.area == pytest.approx(math.pi * 99**2, rel=0.01)
    assert shade.fraction == pytest.approx(eq1_fraction(SUN.elevation), rel=0.03)


def test_a_size_below_the_gap_leaves_it_open(gapped):
    with pytest.raises(SeedError, match="leaks through a gap"):
        svgshade.build_shade(svgshade.read_svg(gapped), SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=1.5))


def test_the_command_line_gives_the_hint_and_takes_the_size(gapped, run, tmp_path):
    out = tmp_path / "out.svg"
    code, _, err = run("shade", gapped, "-o", out, "--sun", "135,40", "--seed", "200,200")
    assert code == 1
    assert "try --close-gaps 2" in err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()
    code, stdout, err = run("shade", gapped, "-o", out, "--sun", "135,40", "--seed", "200,200", "--close-gaps", "2")
    assert "wrote" in stdout
    assert code == 0, err
    assert out.exists()


def test_a_job_closes_gaps_with_its_key(gapped, tmp_path):
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    job = tmp_path / "job.yaml"
    job.write_text(
        f"frames: [{gapped.name}]\noutput: out\nclose_gaps: 2\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\n"
        "shades: [{name: ring, seeds: [{frame: 1, at: [200, 200]}]}]\n"
    )
    result = run_job(load_job(job))
    assert result.frames[0].shades[0].status == "seeded"


def test_a_background_click_gets_no_gap_hint(write_svg_file):
    drawing = svgshade.read_svg(write_svg_file(GAPPED, viewbox="0 0 400 400"))
    with pytest.raises(SeedError, match="is not inside a closed area") as caught:
        svgshade.build_shade(drawing, SUN, (350, 350))
    assert "close-gaps" not in str(caught.value)


@pytest.mark.parametrize(("width", "size"), [(1.8, 2), (0.27, 0.3), (12.0, 20), (0.5, 0.6)])
def test_the_suggested_size_is_a_round_number_just_above_the_gap(width, size):
    assert suggested_size(width) == pytest.approx(size)


def test_a_job_seed_can_name_an_area_of_its_frame(tmp_path):
    import json
    import shutil

    from helpers import FIXTURES
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job
    from svgshade.geometry.catalog import list_areas

    shutil.copy(FIXTURES / "openmoji" / "1F600.svg", tmp_path / "face.svg")
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [face.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: face, seeds: [{frame: 1, at: area:1}]}]\n"
    )
    result = run_job(load_job(job))
    point = list_areas(svgshade.read_svg(tmp_path / "face.svg"))[0].point
    row = json.loads(result.report.read_text())["frames"][0]["shades"][0]
    assert row["status"] == "seeded"
    assert row["seed"] == pytest.approx(list(point))


def test_a_job_seed_that_is_neither_a_point_nor_an_area_says_so_on_its_line(tmp_path, run):
    (tmp_path / "f.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"/>')
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [f.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - name: s\n    seeds:\n      - {frame: 1, at: area:x}\n"
    )
    code, _, err = run("run", job)
    assert code == 1
    assert "job.yaml:7: shades[0].seeds[0].at: expected two numbers, area:N, area:N+M or id:NAME" in err


def ribbon(line: LineString, half_width: float = 1.0) -> str:
    """A stroke of ``line`` turned into a filled shape ("Stroke to Path"), as path data."""
    outline = line.buffer(half_width, cap_style="flat")
    return "M" + " L".join(f"{x:.4f},{y:.4f}" for x, y in outline.exterior.coords) + " Z"


def arc(degrees_open: float, radius: float = 100.0, centre=(200.0, 200.0)) -> LineString:
    """A circle of ``radius`` whose ends stand ``degrees_open`` apart round the centre, at 0 degrees."""
    half = math.radians(degrees_open / 2)
    t = [half + (2 * math.pi - 2 * half) * k / 400 for k in range(401)]
    return LineString([(centre[0] + radius * math.cos(a), centre[1] + radius * math.sin(a)) for a in t])


#: A circle outline drawn as a black ribbon 2 wide, its ends 1.8 units apart at (300, 200).
RIBBON_RING = f'<path d="{ribbon(arc(math.degrees(2 * math.asin(0.9 / 100))))}" fill="#000"/>'


def test_a_ribbon_open_at_one_end_gets_the_gap_hint_and_closes(write_svg_file):
    """Outlines drawn as fills had no area, no hint and a refused job; the ribbon's tips
    close to its own far end as a stroke's ends do."""
    drawing = svgshade.read_svg(write_svg_file(RIBBON_RING, viewbox="0 0 400 400"))
    with pytest.raises(SeedError) as caught:
        svgshade.build_shade(drawing, SUN, (200, 200))
    found = re.search(r"leaks through a gap of about ([\d.]+) units near \(([\d.]+), ([\d.]+)\)", str(caught.value))
    assert found, str(caught.value)
    width, x, y = (float(v) for v in found.groups())
    assert width == pytest.approx(1.8, abs=0.1)
    assert math.hypot(x - 300, y - 200) < 1.5
    assert "try --close-gaps 2" in str(caught.value)
    shade = svgshade.build_shade(drawing, SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=2))
    assert shade.area.polygon.area == pytest.approx(math.pi * 99**2, rel=0.01)
    assert shade.fraction == pytest.approx(eq1_fraction(SUN.elevation), rel=0.03)


def test_a_ribbon_end_closes_to_another_ribbon(write_svg_file):
    """A U of ribbon with a ribbon lid that stops 1.5 short of one arm: closed at 2, not at 1."""
    u = ribbon(LineString([(100, 100), (100, 300), (300, 300), (300, 100)]))
    lid = ribbon(LineString([(101 + 1.5, 100), (302, 100)]))  # its tip 1.5 from the left arm (x 99 to 101)
    drawing = svgshade.read_svg(write_svg_file(f'<path d="{u}"/><path d="{lid}"/>', viewbox="0 0 400 400"))
    with pytest.raises(SeedError, match=r"leaks through a gap of about 1\.5 units"):
        svgshade.build_shade(drawing, SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=1))
    shade = svgshade.build_shade(drawing, SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=2))
    assert shade.area.polygon.area == pytest.approx(198 * 199, rel=0.02)


@pytest.mark.parametrize(
    ("shape", "tips"),
    [
        (LineString([(0, 0), (100, 0)]).buffer(1, cap_style="flat"), 2),  # a straight ribbon: its two ends
        (arc(20).buffer(1, cap_style="round"), 2),  # a bent one with round caps
        (Point(0, 0).buffer(50).difference(Point(0, 0).buffer(48)), 0),  # a closed ring
        (Point(0, 0).buffer(50), 0),  # a disc
        (box(0, 0, 100, 3), 2),  # a thin bar has ends
        (box(0, 0, 100, 100).difference(box(2, 2, 98, 98)), 0),  # a square frame has none
    ],
    ids=["straight", "bent", "ring", "disc", "bar", "frame"],
)
def test_a_ribbons_tips_are_its_ends_and_nothing_else(shape, tips):
    assert len(_ribbon_tips(shape, 2.0 * shape.area / shape.length)) == tips


def test_a_stroke_end_over_a_thin_colour_still_closes_to_its_line(write_svg_file):
    """Line art drawn over its colours (OpenMoji): thin colour bars under both ends of the
    gapped circle are not line art, so the ends still close the gap between them."""
    bars = "".join(f'<rect x="299" y="{y}" width="31" height="1.5" fill="#fc9"/>' for y in (201.5, 197))
    drawing = svgshade.read_svg(write_svg_file(bars + GAPPED, viewbox="0 0 400 400"))
    shade = svgshade.build_shade(drawing, SUN, (200, 200), bounds=svgshade.Bounds.of(close_gaps=2))
    assert shade.area.polygon.area == pytest.approx(math.pi * 99**2, rel=0.01)
