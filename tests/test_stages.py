"""One unit test (or a few) for each stage module that no other test imports, each against an
independent oracle: shapely for areas and clips, lxml for layers and the spliced output,
numpy for bounds and the filter's smoothing, the job's own clicks for the tracking key,
and building the same item directly for the relight and the analysis.

Drawings are written here; none needs the corpus.
"""

from __future__ import annotations

import math
import os
import pickle

import numpy as np
import pytest
import shapely
import svgelements
from lxml import etree
from shapely.geometry import Point

import svgshade
from helpers import svg_text
from svgshade.animation.job import Job
from svgshade.errors import InputError
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.areas import InkMap

SUN = svgshade.Sun(135, 40)
DISC = '<circle cx="100" cy="100" r="60" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'


def read(tmp_path, body: str, name: str = "in.svg", viewbox: str = "0 0 200 200") -> svgshade.Drawing:
    path = tmp_path / name
    path.write_text(svg_text(body, viewbox), encoding="utf-8")
    return svgshade.read_svg(path)


# --------------------------------------------------------------------------- drawing, labels


def test_a_drawings_bounds_are_its_points_extremes_and_it_keeps_nothing_it_finds(tmp_path):
    drawing = read(
        tmp_path, '<path d="M 10 20 L 150 30 L 40 170 Z" fill="#f00"/><rect x="5" y="60" width="10" height="10"/>'
    )
    points = np.concatenate([p for s in drawing.shapes for p in s.subpaths])
    assert drawing.bounds == pytest.approx((*points.min(axis=0), *points.max(axis=0)))
    assert drawing.shapes[0].segment_count == 3  # two lines and the closing one
    # A plain value: the fields are the parsed document and shapes, nothing found on them.
    import dataclasses

    names = {f.name for f in dataclasses.fields(svgshade.Drawing)}
    assert names == {"source", "document", "viewbox", "tolerance", "shapes", "layer_labels", "marks"}


def test_layer_labels_compare_without_case():
    from svgshade.labels import same_label

    assert same_label("Ink", "iNK")
    assert same_label("Straße", "STRASSE")  # casefold, not lower
    assert not same_label("ink", "ink ")


# --------------------------------------------------------------------------- io


def test_layers_are_found_by_label_and_the_shading_layer_by_its_marker():
    from svgshade.io.layers import SHADING_LAYER_ID, has_layer, is_shading_layer, layer_label
    from svgshade.io.namespaces import INKSCAPE_NS, SVG_NS

    root = etree.fromstring(
        f'<svg xmlns="{SVG_NS}" xmlns:inkscape="{INKSCAPE_NS}">'
        '<g inkscape:groupmode="layer" inkscape:label="Ink"/>'
        '<g inkscape:label="not a layer"/>'
        f'<g id="{SHADING_LAYER_ID}-3" inkscape:groupmode="layer" inkscape:label="Shading"/>'
        '<g id="mine" data-svgshade="shading"/></svg>'
    )
    ink, plain, numbered, marked = list(root)
    assert layer_label(ink) == "Ink"
    assert has_layer(root, "ink")
    assert not has_layer(root, "not a layer")  # a group with a label is no layer
    assert is_shading_layer(numbered)
    assert is_shading_layer(marked)
    assert not is_shading_layer(ink)
    assert not is_shading_layer(plain)


def test_the_namespaces_are_the_ones_inkscape_writes():
    """Oracle: the namespace map of a file Inkscape 1.2 saved (fixtures/inkscape)."""
    from helpers import FIXTURES
    from svgshade.io import namespaces

    nsmap = etree.parse(str(FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg")).getroot().nsmap
    assert nsmap["inkscape"] == namespaces.INKSCAPE_NS
    assert nsmap["sodipodi"] == namespaces.SODIPODI_NS
    assert nsmap[None] == nsmap["svg"] == namespaces.SVG_NS
    assert namespaces.XLINK_NS == "http://www.w3.org/1999/xlink"


def test_an_arcs_too_small_radii_are_scaled_to_reach_its_end_and_nothing_else_changes():
    """SVG's rule (F.6.6): radii too small for the arc's chord are scaled up until the arc just
    spans it, a half ellipse. Oracle: the rescaled radius is half the chord."""
    from svgshade.io.pathdata import with_tiny_arcs_rescaled

    assert with_tiny_arcs_rescaled("M 0 0 L 10 10 Z") is None
    assert with_tiny_arcs_rescaled("M 0 0 A 50 50 0 0 1 10 0") is None  # big enough already
    tiny = "M 0 0 A 1e-200 2e-200 0 0 1 10 0 L 10 5"
    fixed = with_tiny_arcs_rescaled(tiny)
    assert fixed is not None
    assert fixed.startswith("M 0 0 A ")
    assert fixed.endswith(" 0 0 1 10 0 L 10 5")
    rx, ry = (float(v) for v in fixed.split()[4:6])
    assert ry / rx == pytest.approx(2.0)  # the ratio kept: only it matters
    arc = svgelements.Path(fixed)[1]
    # The drawn arc spans the chord as half an ellipse of that ratio: its end is (10, 0), and it
    # bulges by the scaled-up ry.
    assert (arc.end.x, arc.end.y) == pytest.approx((10.0, 0.0))
    assert max(abs(arc.point(t).y) for t in np.linspace(0, 1, 101)) > 1.0


def test_two_gradients_with_the_same_stops_are_one_paint_family():
    from svgshade.io.gradients import paint_family, paint_value
    from svgshade.io.namespaces import SVG_NS

    defs = etree.fromstring(
        f'<defs xmlns="{SVG_NS}">'
        '<linearGradient id="a" x1="0" x2="1"><stop offset="0" stop-color="#f00"/><stop offset="1" stop-color="#00f"/>'
        "</linearGradient>"
        '<linearGradient id="b" x1="5" x2="9" href="#a"/>'
        '<linearGradient id="c" x1="0" x2="1"><stop offset="0" stop-color="#0f0"/></linearGradient></defs>'
    )
    by_id = {str(e.get("id")): e for e in defs}
    a, b, c = (paint_value(f"url(#{n})", by_id) for n in "abc")
    assert a != b  # placed elsewhere
    assert paint_family(a) == paint_family(b)  # the same stops, inherited by b
    assert paint_family(a) != paint_family(c)
    assert paint_value("url(#missing)", by_id) == "url(#missing)"
    assert paint_family("#ff0000") == "#ff0000"


def test_a_clip_paints_the_shape_only_inside_it(tmp_path):
    """Oracle: shapely's intersection of the disc and the clip's rectangle."""
    clip = '<clipPath id="left"><rect x="0" y="0" width="100" height="200"/></clipPath>'
    disc = '<circle cx="100" cy="100" r="60" fill="#ffe0c0" clip-path="url(#left)"/>'
    drawing = read(tmp_path, f"<defs>{clip}</defs>{disc}")
    from svgshade.io.clips import is_clipped

    element = drawing.document.getroot().find(".//{http://www.w3.org/2000/svg}circle")
    assert element is not None
    assert is_clipped(element)
    (shape,) = drawing.shapes
    (((ring,),),) = shape.clips
    assert shapely.Polygon(ring).area == pytest.approx(100 * 200, rel=1e-6)
    fill = Analysis(drawing).inkmap().fills[0].visible_fill
    expected = Point(100, 100).buffer(60, quad_segs=64).intersection(shapely.box(0, 0, 100, 200))
    assert fill.symmetric_difference(expected).area <= 0.01 * expected.area


def test_a_file_is_read_whole_or_refused_and_written_atomically_never_over_its_input(tmp_path):
    from svgshade.io.files import TEMP_PREFIX, atomic_write, check_output, read_regular

    source = tmp_path / "in.svg"
    source.write_bytes(b"x" * 100)
    assert read_regular(source, 100) == b"x" * 100
    with pytest.raises(InputError, match="over the limit of 99 bytes"):
        read_regular(source, 99)
    with pytest.raises(InputError):
        read_regular(tmp_path, 1000)  # a folder is no file
    with pytest.raises(InputError):
        check_output(source, [source])
    out = atomic_write(tmp_path / "out.svg", b"new", [source])
    assert out.read_bytes() == b"new"
    assert source.read_bytes() == b"x" * 100
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(TEMP_PREFIX)]


def test_an_input_is_known_by_its_path_its_links_and_its_inode(tmp_path):
    """The inputs an output is checked against, worked out once (a sweep checks every frame's
    output against every frame): a symlink to one and a hard link to one are that input too."""
    from svgshade.io.files import Inputs, check_output

    source, other = tmp_path / "in.svg", tmp_path / "other.svg"
    source.write_bytes(b"x")
    other.write_bytes(b"x")  # the same bytes, another file
    (tmp_path / "soft.svg").symlink_to(source)
    os.link(source, tmp_path / "hard.svg")
    inputs = Inputs.of([source, tmp_path / "not-yet.svg"])
    assert source in inputs
    assert tmp_path / "sub" / ".." / "in.svg" in inputs
    assert tmp_path / "soft.svg" in inputs
    assert tmp_path / "hard.svg" in inputs
    assert tmp_path / "not-yet.svg" in inputs  # known by its path before it exists
    assert other not in inputs
    assert tmp_path / "new.svg" not in inputs
    for taken in ("hard.svg", "soft.svg"):
        with pytest.raises(InputError, match="overwrite an input"):
            check_output(tmp_path / taken, inputs)
    assert check_output(other, inputs) == other


# --------------------------------------------------------------------------- geometry


def test_the_paint_under_a_point_is_the_topmost_fill(tmp_path):
    """Oracle: painter's order, the later shape on top."""
    from svgshade.geometry.fills import FillIndex

    drawing = read(
        tmp_path,
        '<rect x="0" y="0" width="120" height="120" fill="#ff0000"/>'
        '<rect x="60" y="60" width="100" height="100" fill="#0000ff"/>',
    )
    index = FillIndex.build(Analysis(drawing).inkmap().painted)
    assert index.paint_at((30, 30)) == "#ff0000"
    assert index.paint_at((90, 90)) == "#0000ff"
    assert index.paint_at((190, 10)) is None
    assert FillIndex.build([]).paint_at((1, 1)) is None


def test_an_analysis_finds_each_ink_map_once_and_a_plain_drawing_keeps_none(tmp_path, monkeypatch):
    drawing = read(tmp_path, DISC)
    built = []
    original = InkMap.build.__func__  # type: ignore[attr-defined]

    def counted(cls, *args, **kwargs):
        built.append(args)
        return original(cls, *args, **kwargs)

    monkeypatch.setattr(InkMap, "build", classmethod(counted))
    analysis = Analysis(drawing)
    first = svgshade.build_shade(analysis, SUN, (100, 100))
    again = svgshade.build_shade(analysis, svgshade.Sun(20, 50), (80, 120))
    assert len(built) == 1
    assert first.area.form is again.area.form
    svgshade.build_shade(drawing, SUN, (100, 100))
    svgshade.build_shade(drawing, SUN, (100, 100))
    assert len(built) == 3  # a drawing is analysed for each call: it keeps nothing
    assert Analysis.of(analysis) is analysis
    assert Analysis.of(drawing).drawing is drawing


def test_an_analysis_sent_to_another_process_answers_as_it_did(tmp_path):
    from svgshade.io.safexml import parse_svg_bytes

    drawing = read(tmp_path, DISC + '<rect x="170" y="10" width="20" height="20" fill="#00f" stroke="#000"/>')
    analysis = Analysis(drawing)
    here = svgshade.build_shade(analysis, SUN, (100, 100))
    sent = pickle.loads(pickle.dumps(analysis.portable()))
    there = sent.analysis(parse_svg_bytes((tmp_path / "in.svg").read_bytes(), "in.svg"))
    assert there.drawing.viewbox == drawing.viewbox
    assert len(there.drawing.shapes) == len(drawing.shapes)
    assert there.paint_at((180, 20)) == analysis.paint_at((180, 20)) == "#0000ff"
    again = svgshade.build_shade(there, SUN, (100, 100))
    assert again.geometry.symmetric_difference(here.geometry).area <= 1e-9 * here.geometry.area


def test_a_shadow_bounded_by_a_layer_the_drawing_lacks_is_refused_naming_the_file(tmp_path):
    """Before the analysis context only shades checked their layers; a shadow's bad layer
    went on to a puzzling seed error."""
    drawing = read(tmp_path, DISC + '<rect x="80" y="150" width="40" height="40" fill="#0f0" stroke="#000"/>')
    bounds = svgshade.Bounds.of(["Nope"])
    for build in (
        lambda: svgshade.build_shade(drawing, SUN, (100, 100), bounds=bounds),
        lambda: svgshade.build_shadow(drawing, SUN, (100, 120), (100, 175), bounds=bounds),
    ):
        with pytest.raises(InputError) as caught:
            build()
        assert str(caught.value).startswith(str(tmp_path / "in.svg"))
        assert "no layer labelled 'Nope'" in str(caught.value)


# --------------------------------------------------------------------------- shading


def test_the_filter_smooths_jitter_keeps_the_ends_and_keeps_a_circles_radius():
    """Oracles: the straight line the jittered points were drawn from; Taubin's pair of steps
    keeps a smooth curve's size (a plain mean would shrink the circle by about s^2 / r)."""
    from svgshade.shading.filter import bilateral_filter_lines

    rng = np.random.default_rng(1)
    x = np.linspace(0, 100, 201)
    noisy = np.column_stack([x, rng.normal(0, 0.2, len(x))])
    circle_t = np.linspace(0, math.pi, 200)
    circle = 50 * np.column_stack([np.cos(circle_t), np.sin(circle_t)])
    line, arc, short = bilateral_filter_lines([noisy, circle, noisy[:2]], pixel=0.5)
    assert np.abs(line[:, 1]).mean() < 0.8 * np.abs(noisy[:, 1]).mean()
    assert np.array_equal(line[[0, -1]], noisy[[0, -1]])
    assert np.hypot(*arc[5:-5].T).mean() == pytest.approx(50, abs=0.05)
    assert np.array_equal(short, noisy[:2])  # too short to filter


def test_a_palette_shade_is_cut_where_the_paints_meet_each_piece_in_its_paints_tone(tmp_path):
    """Oracle: shapely's intersection of the shade with each fill."""
    from svgshade.colour import Palette
    from svgshade.shading.coat import painted_pieces

    left = '<path d="M 40 100 A 60 60 0 0 1 100 40 L 100 160 A 60 60 0 0 1 40 100 Z" fill="#e8c39e"/>'
    right = '<path d="M 100 40 A 60 60 0 0 1 100 160 Z" fill="#3a7bd5"/>'
    ring = '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>'
    drawing = read(tmp_path, left + right + ring)
    analysis = Analysis(drawing)
    # One form of the two halves (a click on each), shaded across the line between them.
    shade = svgshade.build_shade(analysis, svgshade.Sun(90, 40), (70, 100), joined=[(130, 100)])
    palette = Palette.of({"#e8c39e": {"shadow": "#b98a6e"}})
    pieces = painted_pieces(shade, analysis.inkmap(), palette)
    by_base = {p.base: p for p in pieces}
    assert by_base["#e8c39e"].colour == "#b98a6e"  # the sheet's
    assert by_base["#3a7bd5"].colour == palette.colour("#3a7bd5", "shadow")  # the model's
    union = shapely.union_all([p.geometry for p in pieces])
    assert union.symmetric_difference(shade.geometry).area <= 0.01 * shade.geometry.area


# --------------------------------------------------------------------------- animation


def job_file(tmp_path, frames: int = 2, extra: str = "") -> Job:
    from svgshade.animation.job import load_job

    for n in range(1, frames + 1):
        (tmp_path / f"f{n}.svg").write_text(svg_text(DISC.replace('cx="100"', f'cx="{95 + 5 * n}"')))
    names = ", ".join(f"f{n}.svg" for n in range(1, frames + 1))
    text = (
        f"frames: [{names}]\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\n"
        f"shades:\n  - name: ball\n    seeds: [{{frame: 1, at: [100, 100]}}]\n{extra}"
    )
    (tmp_path / "job.yaml").write_text(text)
    return load_job(tmp_path / "job.yaml")


def test_every_frame_gets_its_own_output_and_none_lands_on_an_input(tmp_path):
    from svgshade.animation.outputs import frame_outputs

    job = job_file(tmp_path)
    sources = {1: tmp_path / "f1.svg", 2: tmp_path / "f2.svg"}
    assert frame_outputs(job, sources) == {1: tmp_path / "out" / "f1.svg", 2: tmp_path / "out" / "f2.svg"}
    with pytest.raises(InputError, match="same file name"):
        frame_outputs(job, {1: tmp_path / "f1.svg", 2: tmp_path / "sub" / "f1.svg"})
    import dataclasses

    over = dataclasses.replace(job, output=tmp_path)
    with pytest.raises(InputError, match="overwrite the frame"):
        frame_outputs(over, sources)


def test_what_decides_the_tracking_besides_the_clicks_is_in_its_key(tmp_path):
    import dataclasses

    from svgshade.animation.remember import Remembered, tracking_of

    job = job_file(tmp_path)
    key = tracking_of(job, job.shades, job.shadows)
    assert tracking_of(dataclasses.replace(job, close_gaps=1.0), job.shades, job.shadows) != key
    layered = [job.shades[0].model_copy(update={"layers": ("ink",)})]
    assert tracking_of(job, layered, job.shadows) != key
    assert tracking_of(dataclasses.replace(job, light=job.light), job.shades, job.shadows) == key  # not the light
    assert Remembered.of(job, [], list(job.shades), []).clicks == {}  # no earlier run


def test_a_frame_file_is_its_input_with_one_shading_layer_added(tmp_path):
    """Oracle: the input's own tree, which the output minus its Shading layer must equal."""
    from svgshade.animation.frames import read_frame_files
    from svgshade.animation.shaded import PLAIN, frame_file
    from svgshade.io.layers import is_shading_layer

    job = job_file(tmp_path, frames=1)
    (frame,) = read_frame_files([tmp_path / "f1.svg"])
    shade = svgshade.build_shade(frame.analysis, SUN, (100, 100), name="ball")
    data = frame_file(frame.analysis, [shade], {"ball": job.shades[0].paint}, "invisible", frame.data, "f1.svg", PLAIN)
    out = etree.fromstring(data)
    layers = [e for e in out.iter() if isinstance(e.tag, str) and is_shading_layer(e)]
    assert len(layers) == 1
    assert len(layers[0]) == 1
    parent = layers[0].getparent()
    assert parent is not None
    parent.remove(layers[0])
    assert etree.tostring(out, method="c14n") == etree.tostring(etree.fromstring(frame.data), method="c14n")


def test_a_runs_messages_name_the_item_and_frame_and_are_kept_by_kind(tmp_path):
    from svgshade.animation.frames import read_frame_files
    from svgshade.animation.tracked import RunState, where

    job = job_file(tmp_path, frames=1)
    (frame,) = read_frame_files([tmp_path / "f1.svg"])
    assert where("shade", "ball", frame) == "shade 'ball', frame 1 (f1.svg)"
    said: list[str] = []
    run = RunState(job, said.append)
    run.lose("gone")
    run.flag("unsure")
    run.say("empty")
    assert run.lost == ["gone"]
    assert run.uncertain == ["unsure"]
    assert said == ["gone", "unsure", "empty"]
    assert job.bounds(["Ink"]) == svgshade.Bounds.of(["ink"])


# --------------------------------------------------------------------------- apps


def test_a_relight_builds_what_building_directly_builds(tmp_path):
    from svgshade.animation.frames import read_frame_files
    from svgshade.apps.relight import RelightSettings, relight
    from svgshade.apps.variations import PlannedShade
    from svgshade.io.writer import decimals_for, outline_path_data

    job = job_file(tmp_path, frames=1)
    (frame,) = read_frame_files([tmp_path / "f1.svg"])
    planned = PlannedShade.of("ball", ((100.0, 100.0),), job.shades[0])
    (relit,) = relight(frame, svgshade.Sun(200, 30), [planned], RelightSettings("invisible", 0.0))
    direct = svgshade.build_shade(frame.drawing, svgshade.Sun(200, 30), (100, 100), name="ball")
    assert relit.error is None
    assert relit.d == outline_path_data(direct.geometry, decimals_for(frame.drawing))
    (missed,) = relight(
        frame, SUN, [PlannedShade.of("ball", ((1.0, 1.0),), job.shades[0])], RelightSettings("invisible", 0.0)
    )
    assert missed.d == ""
    assert missed.error is not None
    assert "f1.svg" in missed.error


def test_a_recolour_with_the_palette_it_was_painted_with_changes_no_byte(tmp_path):
    from svgshade.animation.animate import run_job
    from svgshade.animation.job import load_palette
    from svgshade.apps.recolor import recolored_bytes
    from svgshade.colour import Palette

    (tmp_path / "pal.yaml").write_text("'#ffe0c0': {shadow: '#aa7755'}\n")
    palette = load_palette(tmp_path / "pal.yaml")
    job = job_file(tmp_path, frames=1, extra="palette: pal.yaml\n")
    assert job.palette is not None
    run_job(job)
    data = (tmp_path / "out" / "f1.svg").read_bytes()
    same, count = recolored_bytes(data, palette)
    assert same == data
    assert count >= 1
    other, _ = recolored_bytes(data, Palette.of({"#ffe0c0": {"shadow": "#112233"}}))
    assert other != data
    assert b"#112233" in other
    assert b"#aa7755" not in other


def test_the_demo_writes_its_drawing_and_animation_shaded(tmp_path):
    from svgshade.apps.demo import run

    result = run(tmp_path / "demo")
    from svgshade.io.layers import is_shading_layer

    shaded = etree.parse(str(result.shaded)).getroot()
    assert sum(1 for e in shaded.iter() if isinstance(e.tag, str) and is_shading_layer(e)) == 1
    assert len(result.frames) == 12
    assert all(p.is_file() for p in result.frames)
    assert result.report.is_file()
    assert result.animation.is_file()
