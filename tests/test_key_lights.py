"""Several key lights (issue 26) against the sphere with the same lights: on a disc the surface
is the hemisphere, so the shade of a form under key lights l1, l2 is where ``n . l1 < 0`` and
``n . l2 < 0`` (no key light reaches it), each shadow tone the same with its threshold, and the
highlight where either light gives one. The oracle is the sphere's normal in closed form."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import shapely
from test_tones import ALL, DISC, R, disc_drawing, sampled_iou, sphere_facing

import svgshade
from helpers import built, svg_text
from svgshade.animation.animate import run_job
from svgshade.animation.job import load_job
from svgshade.io.safexml import parse_svg_bytes
from svgshade.shading.engine import Shade
from svgshade.shading.tones import DEFAULT_THRESHOLDS


@pytest.fixture(scope="module")
def samples():
    """Points on the disc's inside, 0.2 units apart."""
    g = np.linspace(100 - R, 100 + R, 601)
    xy = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    return xy[np.hypot(*(xy - 100.0).T) < R - 0.1]


PAIRS = [
    (svgshade.Sun(135, 35), svgshade.Sun(45, 35)),  # a key and a fill either side of the top
    (svgshade.Sun(0, 25), svgshade.Sun(270, 50)),  # from the right, and high from below
    (svgshade.Sun(90, 40), svgshade.Sun(200, 30)),  # from the top, and low from the left
]
#: Low suns close in azimuth: their core shadows overlap in a band to compare (at 35 degrees,
#: two suns' core shadows barely meet).
LOW_PAIRS = [
    (svgshade.Sun(135, 20), svgshade.Sun(75, 25)),
    (svgshade.Sun(90, 15), svgshade.Sun(160, 20)),
    (svgshade.Sun(135, 25), svgshade.Sun(95, 30)),
]


@pytest.mark.parametrize("construction", ["surface", "chords"])
@pytest.mark.parametrize(("key", "fill"), PAIRS)
def test_the_shade_is_where_no_key_light_reaches_the_sphere(tmp_path, samples, key, fill, construction):
    shade = svgshade.build_shade(disc_drawing(tmp_path), key, (100, 100), other_keys=(fill,), construction=construction)
    truth = (sphere_facing(key, samples) < 0) & (sphere_facing(fill, samples) < 0)
    assert truth.mean() > 0.02  # the pair leaves a shade to find
    assert sampled_iou(shade.geometry, truth, samples) >= 0.95
    assert shade.other_keys == (fill,)


@pytest.mark.parametrize(("key", "fill"), LOW_PAIRS)
def test_each_tone_under_two_keys_is_the_spheres_region(tmp_path, samples, key, fill):
    shade = svgshade.build_shade(disc_drawing(tmp_path), key, (100, 100), tones=ALL, other_keys=(fill,))
    one, two = sphere_facing(key, samples), sphere_facing(fill, samples)
    tones = {t.name: t.geometry for t in shade.tones}
    core = DEFAULT_THRESHOLDS["shadow2"]
    assert ((one < core) & (two < core)).mean() > 0.01
    assert sampled_iou(tones["shadow2"], (one < core) & (two < core), samples) >= 0.95
    high = DEFAULT_THRESHOLDS["highlight"]
    assert sampled_iou(tones["highlight"], (one > high) | (two > high), samples) >= 0.95
    assert tones["highlight"].intersection(shade.geometry).area < 1e-6 * shade.geometry.area


def test_a_second_key_light_the_same_as_the_first_changes_nothing(tmp_path):
    sun = svgshade.Sun(135, 35)
    alone = svgshade.build_shade(disc_drawing(tmp_path), sun, (100, 100))
    twice = svgshade.build_shade(disc_drawing(tmp_path), sun, (100, 100), other_keys=(sun,))
    assert twice.geometry.symmetric_difference(alone.geometry).area < 1e-6 * alone.geometry.area


def test_two_keys_facing_each_other_leave_no_shade(tmp_path):
    shade = svgshade.build_shade(
        disc_drawing(tmp_path), svgshade.Sun(0, 30), (100, 100), other_keys=(svgshade.Sun(180, 30),)
    )
    assert shade.geometry.area < 0.01 * np.pi * R**2  # what both leave is a sliver at the top and bottom


BOUNCE = Path(svgshade.__file__).parent / "data" / "bounce"
TWO_KEYS = """frames: frames/ball_*.svg
output: out
lights:
  - keyframes:
      - {frame: 1, sun: {azimuth: 135, elevation: 40}}
      - {frame: 12, sun: {azimuth: 160, elevation: 30}}
  - keyframes:
      - {frame: 1, sun: {azimuth: 30, elevation: 30}}
      - {frame: 12, sun: {azimuth: 60, elevation: 45}}
shades:
  - name: ball
    seeds:
      - {frame: 1, at: [100, 75]}
"""


def test_a_job_with_two_keyframed_key_lights_shades_each_frame_under_both(tmp_path):
    shutil.copytree(BOUNCE / "frames", tmp_path / "frames")
    (tmp_path / "job.yaml").write_text(TWO_KEYS)
    job = load_job(tmp_path / "job.yaml")
    assert job.light.at(12) == svgshade.Sun(160, 30)
    assert job.other_keys_at(12) == (svgshade.Sun(60, 45),)
    result = run_job(job)
    assert len(result.frames) == 12
    for number in (1, 6, 12):
        (entry,) = result.frames[number - 1].shades
        shade = built(entry)
        assert isinstance(shade, Shade)
        drawing = svgshade.read_svg(job.frames[number - 1])
        key, (fill,) = job.light.at(number), job.other_keys_at(number)
        both = svgshade.build_shade(drawing, key, shade.seed, other_keys=(fill,))
        alone = svgshade.build_shade(drawing, key, shade.seed)
        assert shade.geometry.symmetric_difference(both.geometry).area < 1e-6 * both.geometry.area
        assert shade.geometry.area < 0.8 * alone.geometry.area  # the fill light took its part


def written_shade(path: Path) -> shapely.Polygon:
    """The one shade an output holds, read with svgpathtools (not svgshade's reader): one piece."""
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    tree = parse_svg_bytes(path.read_bytes(), path)
    (element,) = tree.getroot().xpath("//*[@class='svgshade-shade']")
    (ring,) = svgpathtools.parse_path(element.get("d")).continuous_subpaths()
    return shapely.Polygon([(z.real, z.imag) for z in (ring.point(t) for t in np.linspace(0, 1, 800))])


def test_repeated_suns_on_the_command_line_are_key_lights(tmp_path, run):
    (tmp_path / "disc.svg").write_text(svg_text(DISC))
    code, _out, err = run("shade", tmp_path / "disc.svg", "-o", tmp_path / "out.svg", "--sun", "135,35",
                         "--sun", "45,35", "--seed", "100,100")  # fmt: skip
    assert code == 0, err
    written = written_shade(tmp_path / "out.svg")
    both = svgshade.build_shade(disc_drawing(tmp_path), svgshade.Sun(135, 35), (100, 100),
                                other_keys=(svgshade.Sun(45, 35),))  # fmt: skip
    assert written.symmetric_difference(both.geometry).area < 0.02 * both.geometry.area


def test_a_sweep_moves_the_first_key_light_and_keeps_the_fill(tmp_path, run):
    shutil.copytree(BOUNCE / "frames", tmp_path / "frames")
    (tmp_path / "job.yaml").write_text(TWO_KEYS)
    code, _out, err = run("sweep", tmp_path / "job.yaml", "-o", tmp_path / "sweep", "--azimuth", "90",
                          "--elevation", "35", "--workers", "1")  # fmt: skip
    assert code == 0, err
    (written,) = (tmp_path / "sweep").glob("*/ball_06.svg")
    drawn = written_shade(written)
    job = load_job(tmp_path / "job.yaml")
    frame = svgshade.read_svg(tmp_path / "frames" / "ball_06.svg")
    centre = frame.shapes[0].subpaths[0].mean(axis=0)
    both = svgshade.build_shade(frame, svgshade.Sun(90, 35), centre, other_keys=job.other_keys_at(6))
    assert drawn.symmetric_difference(both.geometry).area < 0.03 * both.geometry.area
