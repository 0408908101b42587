"""Paint compared by value: a gradient is its stops and geometry, not its id (issue 9)."""

from __future__ import annotations

import svgshade
from svgshade.geometry.analysis import Analysis

GRADIENT = (
    '<defs><radialGradient id="{id}" cx="0.4" cy="0.35" r="0.6">'
    '<stop offset="0" stop-color="#FFE08A"/><stop offset="100%" style="stop-color:#f0a030;stop-opacity:1"/>'
    "</radialGradient></defs>"
)
BALL = '<circle cx="100" cy="100" r="60" fill="url(#{id})" stroke="#000" stroke-width="2"/>'


def drawing(write_svg_file, gradient_id: str, name: str, stops: str | None = None) -> svgshade.Drawing:
    gradient = GRADIENT.format(id=gradient_id)
    if stops is not None:
        gradient = gradient.replace("#FFE08A", stops)
    return svgshade.read_svg(write_svg_file(gradient + BALL.format(id=gradient_id), name))


def test_the_same_gradient_under_another_id_is_the_same_paint(write_svg_file):
    a = drawing(write_svg_file, "warm", "a.svg")
    b = drawing(write_svg_file, "linearGradient4711", "b.svg")
    assert Analysis(a).paint_at((100, 100)) == Analysis(b).paint_at((100, 100))
    assert Analysis(a).paint_at((100, 100)) is not None
    assert "url(" not in str(Analysis(a).paint_at((100, 100)))


def test_other_stops_are_another_paint(write_svg_file):
    a = drawing(write_svg_file, "warm", "a.svg")
    b = drawing(write_svg_file, "warm", "b.svg", stops="#ff0000")
    assert Analysis(a).paint_at((100, 100)) != Analysis(b).paint_at((100, 100))


def test_a_gradient_inherits_its_stops_through_href(write_svg_file):
    base = GRADIENT.format(id="base")
    child = '<defs><radialGradient id="child" xlink:href="#base" cx="0.4" cy="0.35" r="0.6"/></defs>'
    inherited = svgshade.read_svg(write_svg_file(base + child + BALL.format(id="child"), "c.svg"))
    direct = drawing(write_svg_file, "warm", "d.svg")
    assert Analysis(inherited).paint_at((100, 100)) == Analysis(direct).paint_at((100, 100))


def test_a_job_carries_a_shade_across_frames_that_renamed_their_gradient(write_svg_file, tmp_path):
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    drawing(write_svg_file, "warm", "f_1.svg")
    write_svg_file(GRADIENT.format(id="g2") + BALL.format(id="g2").replace('cx="100"', 'cx="102"'), "f_2.svg")
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: ball, seeds: [{frame: 1, at: [100, 100]}]}]\n"
    )
    result = run_job(load_job(job))
    assert [f.shades[0].status for f in result.frames] == ["seeded", "propagated"]


def test_an_offset_that_is_no_number_is_0_and_offsets_are_clamped_as_renderers_read_them(write_svg_file):
    """A stop offset of '.47!' (found by the fuzz run) read as 0, and 150% as 1, as browsers and
    Inkscape draw them: the same paint as the stops written so, not an internal error."""

    def paint(stops: str, name: str) -> object:
        gradient = f'<defs><linearGradient id="g">{stops}</linearGradient></defs>'
        return Analysis(svgshade.read_svg(write_svg_file(gradient + BALL.format(id="g"), name))).paint_at((100, 100))

    odd = paint('<stop offset=".47!" stop-color="#f00"/><stop offset="150%" stop-color="#00f"/>', "odd.svg")
    plain = paint('<stop offset="0" stop-color="#f00"/><stop offset="1" stop-color="#00f"/>', "plain.svg")
    assert odd == plain
    assert "stops=0 #ff0000 1,1 #0000ff 1" in str(plain)
