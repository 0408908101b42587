"""Gaps in line art: stroke ends that stop short of other ink (issue 9, --close-gaps)."""

from __future__ import annotations

import math
import re

import pytest

import svgshade
from helpers import eq1_fraction
from svgshade.errors import SeedError
from svgshade.gaps import suggested_size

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
    shade = svgshade.build_shade(drawing, SUN, (200, 200), close_gaps=2)
    assert shade.area.polygon.area == pytest.approx(math.pi * 99**2, rel=0.01)
    assert shade.fraction == pytest.approx(eq1_fraction(SUN.elevation), rel=0.03)


def test_a_size_below_the_gap_leaves_it_open(gapped):
    with pytest.raises(SeedError, match="leaks through a gap"):
        svgshade.build_shade(svgshade.read_svg(gapped), SUN, (200, 200), close_gaps=1.5)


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
    from svgshade.animate import run_job
    from svgshade.job import load_job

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
    from svgshade.animate import run_job
    from svgshade.catalog import list_areas
    from svgshade.job import load_job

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
