"""One click grammar everywhere: the command line's ``--seed`` and a job's ``at:`` read the same
text the same way, through :func:`svgshade.clicks.read_click` (the Inkscape extension passes
its clicks to the command line, and a sweep's ``--seed`` is the command line's)."""

from __future__ import annotations

import json

import pytest
import typer

from svgshade.animation.job import load_job
from svgshade.clicks import AreaUnion, read_click
from svgshade.errors import InputError
from svgshade.io.limits import MAX_COORDINATE
from svgshade_cli import options

TEXTS = {
    "120,80": (120.0, 80.0),
    "-3.5,1e2": (-3.5, 100.0),
    "area:3": 3,
    "area:2+5": AreaUnion((2, 5)),
    "id:head": "head",
    "area:0": None,
    "area:0+2": None,
    "1e13,0": None,  # past any drawing
    "nan,1": None,
    "inf,1": None,
    "x,y": None,
    "120": None,
    "area:" + "9" * 20: None,
}


def _cli(text: str) -> object:
    try:
        return options.click(text)
    except (InputError, typer.BadParameter):
        return None


def _job(tmp_path, text: str) -> object:
    path = tmp_path / "job.yaml"
    (tmp_path / "f.svg").write_text("<svg/>")
    path.write_text(
        "frames: f.svg\noutput: out\nlight: {sun: {azimuth: 0, elevation: 40}}\n"
        f"shades: [{{name: s, seeds: [{{frame: 1, at: {json.dumps(text)}}}]}}]\n"
    )
    try:
        return load_job(path).shades[0].clicks[1]
    except InputError:
        return None


@pytest.mark.parametrize(("text", "meant"), list(TEXTS.items()), ids=list(TEXTS))
def test_the_command_line_and_a_job_read_a_click_alike(tmp_path, text, meant):
    assert _cli(text) == meant
    assert _job(tmp_path, text) == meant


@pytest.mark.parametrize(("text", "meant"), [(t, m) for t, m in TEXTS.items() if m is not None])
def test_read_click_is_the_one_parser(text, meant):
    assert read_click(text, MAX_COORDINATE) == meant


def test_a_job_bounds_a_listed_point_as_it_bounds_text(tmp_path):
    path = tmp_path / "job.yaml"
    (tmp_path / "f.svg").write_text("<svg/>")
    path.write_text(
        "frames: f.svg\noutput: out\nlight: {sun: {azimuth: 0, elevation: 40}}\n"
        "shades: [{name: s, seeds: [{frame: 1, at: [1e13, 0]}]}]\n"
    )
    with pytest.raises(InputError, match="no drawing is that large"):
        load_job(path)
