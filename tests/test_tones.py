"""Tones on the surface (issue 26) against the sphere: on a disc the surface is the hemisphere,
so each tone is the sphere's own region of ``n . l``, sampled here point by point (the oracle
is the sphere's normal in closed form, not the engine's surface)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import svgpathtools

import svgshade
from helpers import svg_text
from svgshade.errors import InputError
from svgshade.io.safexml import parse_svg_bytes
from svgshade.shading.tones import DEFAULT_THRESHOLDS, ToneSet

R = 59.0  # the disc's inner radius: r 60, stroke 2
DISC = '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
ALL = ToneSet.of("shadow,shadow2,highlight")


def disc_drawing(tmp_path):
    path = tmp_path / "disc.svg"
    path.write_text(svg_text(DISC))
    return svgshade.read_svg(path)


def sphere_facing(sun: svgshade.Sun, xy: np.ndarray) -> np.ndarray:
    """n . l of the hemisphere over the disc at points ``xy`` (k, 2)."""
    p = (xy - 100.0) / R
    nz = np.sqrt(np.clip(1.0 - (p * p).sum(axis=1), 0.0, 1.0))
    d = np.asarray(sun.direction)
    return -(p @ d) * np.sin(sun.theta) + nz * np.cos(sun.theta)


def sampled_iou(geometry, truth: np.ndarray, xy: np.ndarray) -> float:
    inside = shapely.contains_xy(geometry, xy[:, 0], xy[:, 1])
    union = (inside | truth).sum()
    return float((inside & truth).sum() / union) if union else 1.0


@pytest.fixture(scope="module")
def samples():
    g = np.linspace(100 - R, 100 + R, 601)
    xy = np.stack(np.meshgrid(g, g), axis=-1).reshape(-1, 2)
    return xy[np.hypot(*(xy - 100.0).T) < R - 0.1]  # the area ends at the stroke's inner edge


@pytest.mark.parametrize("elevation", [25, 40, 60])
@pytest.mark.parametrize("azimuth", [0, 135, 250])
def test_on_a_disc_each_tone_is_the_spheres_region(tmp_path, samples, azimuth, elevation):
    sun = svgshade.Sun(azimuth, elevation)
    shade = svgshade.build_shade(disc_drawing(tmp_path), sun, (100, 100), tones=ALL)
    facing = sphere_facing(sun, samples)
    assert sampled_iou(shade.geometry, facing < 0, samples) >= 0.95
    tones = {t.name: t for t in shade.tones}
    assert set(tones) == {"shadow2", "highlight"}
    assert sampled_iou(tones["shadow2"].geometry, facing < DEFAULT_THRESHOLDS["shadow2"], samples) >= 0.95
    assert sampled_iou(tones["highlight"].geometry, facing > DEFAULT_THRESHOLDS["highlight"], samples) >= 0.95


@pytest.mark.parametrize("elevation", [45, 50, 55])
def test_a_second_shadow_thinner_than_a_grid_cell_keeps_its_area(tmp_path, samples, elevation):
    """Near elevation 60 the core shadow is a band along the rim narrower than the surface's
    grid (under a unit at 55): its area is right to a two-hundredth of the disc."""
    sun = svgshade.Sun(135, elevation)
    shade = svgshade.build_shade(disc_drawing(tmp_path), sun, (100, 100), tones=ALL)
    (second,) = [t for t in shade.tones if t.name == "shadow2"]
    cell = (2 * R / 600) ** 2
    truth = (sphere_facing(sun, samples) < -0.5).sum() * cell
    assert abs(second.geometry.area - truth) < 0.005 * np.pi * R * R


@pytest.mark.parametrize("name", ["disc", "pear"])
def test_turning_tones_on_leaves_the_shade_where_it_was(tmp_path, name):
    """The shade at its default threshold is the plain one, to the vertex, with every tone on
    or none: the studio's tone list and a job's ``tones:`` never move it."""
    from helpers import FIXTURES
    from svgshade.geometry.catalog import list_areas

    drawing = disc_drawing(tmp_path) if name == "disc" else svgshade.read_svg(FIXTURES / "streamline" / "pear.svg")
    click = (100, 100) if name == "disc" else list_areas(drawing)[0].point  # the pear's body
    for sun in (svgshade.Sun(135, 40), svgshade.Sun(300, 60)):
        plain = svgshade.build_shade(drawing, sun, click)
        toned = svgshade.build_shade(drawing, sun, click, tones=ALL)
        assert toned.tones
        assert not plain.tones
        assert shapely.equals_exact(toned.geometry, plain.geometry, tolerance=0.0)


def test_tones_nest_the_second_shadow_in_the_shadow_and_the_highlight_apart(tmp_path):
    shade = svgshade.build_shade(disc_drawing(tmp_path), svgshade.Sun(135, 35), (100, 100), tones=ALL)
    tones = {t.name: t.geometry for t in shade.tones}
    assert tones["shadow2"].difference(shade.geometry).area < 1e-6 * shade.geometry.area
    assert tones["highlight"].intersection(shade.geometry).area < 1e-6 * shade.geometry.area
    assert 0 < tones["shadow2"].area < shade.geometry.area


def test_a_toned_relight_reads_the_lights_terms_once_and_a_new_light_anew(tmp_path, monkeypatch):
    from svgshade.geometry import surface

    drawing = disc_drawing(tmp_path)
    first, other = svgshade.Sun(135, 35), svgshade.Sun(300, 50)
    area = svgshade.build_shade(drawing, first, (100, 100)).area
    made: list[svgshade.Sun] = []
    real = surface._light_terms

    def counted(*args):
        made.append(args[-2])  # the light
        return real(*args)

    monkeypatch.setattr(surface, "_light_terms", counted)
    from svgshade.shading.engine import shade_in_area

    toned = shade_in_area(area, other, tones=ALL)
    assert made == [other]  # the shade's, then each tone's: one set of terms
    again = shade_in_area(area, first, tones=ALL)
    assert made == [other, first]
    (tmp_path / "fresh").mkdir()
    fresh = svgshade.build_shade(disc_drawing(tmp_path / "fresh"), first, (100, 100), tones=ALL)  # a new form
    kept = [again.geometry, *(t.geometry for t in again.tones)]
    for mine, theirs in zip(kept, [fresh.geometry, *(t.geometry for t in fresh.tones)], strict=True):
        assert shapely.equals_exact(mine, theirs, tolerance=0.0)
    assert len(toned.tones) == 2


def test_a_threshold_can_be_set_and_moves_the_tone(tmp_path, samples):
    sun = svgshade.Sun(135, 40)
    drawing = disc_drawing(tmp_path)
    default = svgshade.build_shade(drawing, sun, (100, 100), tones=ALL)
    deeper = svgshade.build_shade(drawing, sun, (100, 100), tones=ToneSet.of("shadow2", {"shadow2": -0.3}))
    (second,) = deeper.tones
    assert second.threshold == -0.3
    assert second.geometry.area > {t.name: t.geometry for t in default.tones}["shadow2"].area
    assert sampled_iou(second.geometry, sphere_facing(sun, samples) < -0.3, samples) >= 0.95
    raised = svgshade.build_shade(drawing, sun, (100, 100), tones=ToneSet.of("shadow", {"shadow": 0.2}))
    assert sampled_iou(raised.geometry, sphere_facing(sun, samples) < 0.2, samples) >= 0.95


def test_a_point_light_tones_by_each_points_own_direction(tmp_path, samples):
    lamp = svgshade.PointLight(100, 100, 40)  # over the centre: rings
    shade = svgshade.build_shade(disc_drawing(tmp_path), lamp, (100, 100), tones=ALL)
    xy = samples
    p = (xy - 100.0) / R
    nz = np.sqrt(np.clip(1.0 - (p * p).sum(axis=1), 0.0, 1.0))
    to_light = np.c_[100.0 - xy[:, 0], 100.0 - xy[:, 1], np.full(len(xy), 40.0)]
    to_light /= np.linalg.norm(to_light, axis=1)[:, None]
    facing = p[:, 0] * to_light[:, 0] + p[:, 1] * to_light[:, 1] + nz * to_light[:, 2]
    tones = {t.name: t.geometry for t in shade.tones}
    assert sampled_iou(tones["highlight"], facing > 0.85, xy) >= 0.9
    assert sampled_iou(tones["shadow2"], facing < -0.5, xy) >= 0.9


@pytest.mark.parametrize(
    ("names", "overrides", "message"),
    [("shadow,dark", None, "a tone is one of"), ("shadow2", {"shadow2": -1.5}, "from -1 to 1")],
)
def test_a_tone_that_is_none_is_refused(names, overrides, message):
    with pytest.raises(InputError, match=message):
        ToneSet.of(names, overrides)


def test_a_toned_shade_is_the_plain_one_and_each_tone_a_path_of_its_own(tmp_path):
    """Without tones a shade is as before (tests/test_golden.py holds it); with them it is the
    same region (its tones are read off the same grid), and each tone is written as its own path."""
    drawing = disc_drawing(tmp_path)
    sun = svgshade.Sun(135, 35)
    plain = svgshade.build_shade(drawing, sun, (100, 100))
    toned = svgshade.build_shade(drawing, sun, (100, 100), tones=ALL)
    assert plain.tones == ()
    assert plain.geometry.symmetric_difference(toned.geometry).area < 1e-9 * plain.geometry.area
    written = tmp_path / "t.svg"
    svgshade.write_svg(drawing, [toned], written)
    paths = written.read_text().count('data-tone="')
    assert paths == 3


def test_a_lit_area_with_no_shade_still_draws_its_highlight(tmp_path):
    """A sun straight above lights all of the disc: its shade is empty, but its highlight is
    the sphere's cap ``n . l > 0.85``, a disc of radius ``R sqrt(1 - 0.85^2)``, and it is drawn
    (a form cut into areas by glazes has such areas on its lit side)."""
    drawing = disc_drawing(tmp_path)
    toned = svgshade.build_shade(drawing, svgshade.Sun(135, 90), (100, 100), tones=ToneSet.of("highlight"))
    assert toned.geometry.is_empty
    written = tmp_path / "t.svg"
    svgshade.write_svg(drawing, [toned], written)
    root = parse_svg_bytes(written.read_bytes(), written).getroot()
    (path,) = root.xpath("//*[@class='svgshade-shade']")
    assert path.get("data-tone") == "highlight"
    drawn = svgpathtools.parse_path(path.get("d")).area()
    assert abs(drawn) == pytest.approx(math.pi * R**2 * (1 - 0.85**2), rel=0.02)


def _analytic_terminator(sun: svgshade.Sun, threshold: float) -> np.ndarray:
    """Points (k, 2) of the sphere's curve ``n . l = threshold`` over the disc, in closed form:
    the plane ``n . l = t`` cuts the unit sphere in a circle of centre ``t l`` and radius
    ``sqrt(1 - t^2)``; its half with ``n_z >= 0``, seen from the front, scaled by R."""
    d = np.asarray(sun.direction)
    light = np.array([-d[0] * np.sin(sun.theta), -d[1] * np.sin(sun.theta), np.cos(sun.theta)])
    e1 = np.cross(light, [0.0, 0.0, 1.0])
    e1 = e1 / np.linalg.norm(e1) if np.linalg.norm(e1) > 1e-9 else np.array([1.0, 0.0, 0.0])
    e2 = np.cross(light, e1)
    phi = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    n = threshold * light + np.sqrt(1 - threshold**2) * (np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2)
    return 100.0 + R * n[n[:, 2] >= 0][:, :2]


@pytest.mark.parametrize("elevation", [25, 40])
def test_trace_lines_lie_on_each_terminator_and_never_on_the_outline(tmp_path, elevation):
    sun = svgshade.Sun(135, elevation)
    shade = svgshade.build_shade(disc_drawing(tmp_path), sun, (100, 100), tones=ALL)
    traced = dict(shade.terminators())
    assert set(traced) == {"shadow", "shadow2", "highlight"}
    for tone, threshold in (("shadow", 0.0), ("shadow2", -0.5), ("highlight", 0.85)):
        curve = shapely.points(_analytic_terminator(sun, threshold))
        vertices = shapely.points(shapely.get_coordinates(traced[tone]))
        nearest = shapely.distance(vertices, shapely.multipoints(shapely.get_coordinates(curve)))
        assert nearest.max() < 0.01 * R, tone
        # Never along the outline: every vertex clear of the area's rim.
        assert (100.0 + R - np.hypot(*(shapely.get_coordinates(vertices) - 100.0).T)).min() > 0.5 * shade.area.pixel


def test_the_trace_layer_is_written_shown_or_hidden(tmp_path, run):
    path = tmp_path / "disc.svg"
    path.write_text(svg_text(DISC))
    for hidden in (False, True):
        out = tmp_path / f"t{hidden}.svg"
        args = ["shade", path, "-o", out, "--sun", "135,35", "--seed", "100,100", "--tones", "shadow2,highlight"]
        code, _, err = run(*args, "--hide-trace" if hidden else "--trace")
        assert code == 0, err
        from lxml import etree

        root = etree.fromstring(out.read_bytes())
        traces = root.xpath("//*[@class='svgshade-trace']")
        assert sorted(t.get("data-tone") for t in traces) == ["highlight", "shadow", "shadow2"]
        layer = traces[0].getparent()
        assert layer.get("{http://www.inkscape.org/namespaces/inkscape}label") == "Trace"
        assert ("display:none" in (layer.get("style") or "")) is hidden
        assert all("fill:none" in t.get("style") for t in traces)
        blue = [t for t in traces if t.get("data-tone") != "highlight"]
        assert all("#2a5cff" in t.get("style") for t in blue)


def test_a_job_carries_its_tones_and_trace_lines_through_every_frame(tmp_path):
    import shutil
    from pathlib import Path

    from lxml import etree

    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_job

    bounce = Path(svgshade.__file__).parent / "data" / "bounce"
    shutil.copytree(bounce, tmp_path / "bounce")
    job_file = tmp_path / "bounce" / "job.yaml"
    extra = "tones: {shadow2: -0.4, highlight: 0.9}\ntrace: true\n"
    extra += "rim: {azimuth: 315, elevation: -20}\nedge: {soft: 2}\n"
    job_file.write_text(job_file.read_text() + extra)
    job = load_job(job_file)
    rim = svgshade.Sun(315, -20)
    assert job.tones == ToneSet.of(["shadow2", "highlight"], {"shadow2": -0.4, "highlight": 0.9}, rim)
    assert job.soft == 2.0
    result = run_job(job)
    assert not result.lost
    for output in result.outputs:
        root = etree.fromstring(output.read_bytes())
        tones = sorted(p.get("data-tone") for p in root.xpath("//*[@class='svgshade-shade']"))
        assert set(tones) <= {"highlight", "rim", "shadow", "shadow2"}, output.name
        assert {"shadow", "shadow2", "rim"} <= set(tones), output.name
        traced = {p.get("data-tone") for p in root.xpath("//*[@class='svgshade-trace']")}
        assert {"shadow", "shadow2"} <= traced, output.name
        assert root.xpath("//*[local-name()='feGaussianBlur']"), output.name


@pytest.mark.parametrize(("azimuth", "elevation"), [(315, -20), (200, -35)])
def test_a_rim_light_gives_the_spheres_rim_band(tmp_path, samples, azimuth, elevation):
    """A sun behind the drawing lights a band along the silhouette on its side: the sphere's
    ``n . l_rim > 0.2`` (nijiGPen's rim light)."""
    rim = svgshade.Sun(azimuth, elevation)
    tones = ToneSet.of("shadow", rim=rim)
    shade = svgshade.build_shade(disc_drawing(tmp_path), svgshade.Sun(135, 35), (100, 100), tones=tones)
    (band,) = [t for t in shade.tones if t.name == "rim"]
    truth = sphere_facing(rim, samples) > DEFAULT_THRESHOLDS["rim"]
    assert truth.any()
    assert sampled_iou(band.geometry, truth, samples) >= 0.9
    # On the rim light's side: its centroid lies toward the light's foot.
    d = np.asarray(rim.direction)
    assert (np.asarray(band.geometry.centroid.coords[0]) - 100.0) @ d < -0.5 * R


def test_the_rim_tone_needs_its_light():
    with pytest.raises(InputError, match="rim light"):
        ToneSet.of("shadow,rim")


def test_a_soft_edge_blurs_the_shade_inside_its_area_and_keeps_the_ink(tmp_path, run):
    from lxml import etree

    from helpers import dark_pixels
    from svgshade.io.render import render
    from svgshade.io.safexml import parse_svg_bytes

    path = tmp_path / "disc.svg"
    path.write_text(svg_text(DISC))
    outputs = {}
    for edge in ("hard", "soft=3"):
        out = tmp_path / f"{edge}.svg"
        code, _, err = run("shade", path, "-o", out, "--sun", "0,35", "--seed", "100,100", "--edge", edge)
        assert code == 0, err
        outputs[edge] = out
    root = etree.fromstring(outputs["soft=3"].read_bytes())
    (blur,) = root.xpath("//*[local-name()='feGaussianBlur']")
    assert float(blur.get("stdDeviation")) == 3.0
    (shade,) = root.xpath("//*[@class='svgshade-shade']")
    assert shade.get("filter", "").startswith("url(#")
    assert shade.getparent().get("clip-path", "").startswith("url(#")
    hard, soft = (render(parse_svg_bytes(p.read_bytes(), p), 400) for p in outputs.values())
    row = 200  # across the disc's middle: the terminator runs across it
    assert len(np.unique(soft[row, :, 0])) > len(np.unique(hard[row, :, 0]))  # more steps: a soft edge
    ink = dark_pixels(hard, 90)
    core = ink.copy()
    core[1:-1, 1:-1] &= ink[:-2, 1:-1] & ink[2:, 1:-1] & ink[1:-1, :-2] & ink[1:-1, 2:]
    assert dark_pixels(soft, 90)[core].all()
