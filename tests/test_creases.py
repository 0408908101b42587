"""Creases (issue 27, parts within one colour): with ``creases`` on, a line drawn inside a form
(a nose, a fold, a seam) folds its surface as a silhouette of either side does, as Lumo reads
interior lines: each side's normal turns toward the line, so under a light across it the side
away from the light is shaded along it. Off (the default), details never shape the surface
(issue 23). Oracles: the sign of the surface's normal either side of the line, and the shade
a plain disc has."""

from __future__ import annotations

import shapely
from scipy.interpolate import RegularGridInterpolator

import svgshade
from helpers import svg_text

RIM = '<circle cx="100" cy="100" r="60" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
FOLD = '<path d="M 55 100 H 145" fill="none" stroke="#000" stroke-width="2"/>'
DOT = '<circle cx="100" cy="100" r="4" fill="#000"/>'
FROM_BELOW = svgshade.Sun(270, 40)  # the light travels up the page


def drawing(tmp_path, *parts: str) -> svgshade.Analysis:
    path = tmp_path / "form.svg"
    path.write_text(svg_text(RIM + "".join(parts)))
    return svgshade.Analysis(svgshade.read_svg(path))


def test_a_line_inside_a_form_creases_its_surface_and_the_far_side_is_shaded_along_it(tmp_path):
    analysis = drawing(tmp_path, FOLD)
    creased = svgshade.build_shade(analysis, FROM_BELOW, (100, 130), creases=True)
    plain = svgshade.build_shade(analysis, FROM_BELOW, (100, 130))
    assert creased.area.crease_lines  # the fold's ink is a line detail of the form
    surface = creased.area.form.shaped(creased.area.crease_lines).surface
    ny = RegularGridInterpolator((surface.ys, surface.xs), surface.ny)([(104.0, 100.0), (96.0, 100.0)])  # (y, x)
    assert ny[0] < -0.5 < 0.5 < ny[1]  # below the line its normal turns up, above it down: toward the line
    below, above = shapely.box(70, 102, 130, 108), shapely.box(70, 92, 130, 98)
    assert creased.geometry.intersection(below).area > 0.5 * below.area  # the side away from the light
    assert creased.geometry.intersection(above).area < 0.02 * above.area
    assert plain.geometry.intersection(below).area < 0.02 * below.area  # off: the line shapes nothing
    # Both keep the form's own shade at its top, away from the light.
    top = shapely.box(70, 42, 130, 48)
    assert min(creased.geometry.intersection(top).area, plain.geometry.intersection(top).area) > 0.3 * top.area


def test_a_dot_is_no_crease(tmp_path):
    analysis = drawing(tmp_path, DOT)
    creased = svgshade.build_shade(analysis, FROM_BELOW, (100, 130), creases=True)
    plain = svgshade.build_shade(analysis, FROM_BELOW, (100, 130))
    assert not creased.area.crease_lines
    assert creased.geometry.symmetric_difference(plain.geometry).area < 1e-9


def test_creases_from_the_command_line_and_a_job(tmp_path, run):
    source = tmp_path / "form.svg"
    source.write_text(svg_text(RIM + FOLD))
    code, _, err = run("shade", source, "-o", tmp_path / "out.svg", "--sun", "270,40", "--seed", "100,130", "--creases")
    assert code == 0, err
    code, _, err = run("shade", source, "-o", tmp_path / "plain.svg", "--sun", "270,40", "--seed", "100,130")
    assert code == 0, err
    assert (tmp_path / "out.svg").read_bytes() != (tmp_path / "plain.svg").read_bytes()
    from svgshade.animation.job import ShadeJob, load_job

    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [form.svg]\noutput: out\nlight: {sun: {azimuth: 270, elevation: 40}}\n"
        "shades:\n  - name: shade-1\n    seeds: [{frame: 1, at: [100, 130]}]\n    creases: true\n"
    )
    (spec,) = load_job(job).shades
    assert spec.creases
    assert spec.written() == ShadeJob.of("shade-1", {1: (100.0, 130.0)}, spec.paint, creases=True)
    code, _, err = run("run", job, "--quiet")
    assert code == 0, err
    assert (tmp_path / "out" / "form.svg").read_bytes() == (tmp_path / "out.svg").read_bytes()
