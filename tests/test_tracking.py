"""Propagation through real animation (issue 11): the paper's width test first, then area
correspondence, with a confidence and a review of what is uncertain.

Oracles: Eq. 1 on the squash-and-stretch ball; for real sequences, the part each shade
belongs to named independently of the matcher (the Lottie exports' element ids, which
the matcher never sees, or hand-picked points in the untrimmed Kenney drawings).
Corpus: Lottie animations from airbnb/lottie-android (Apache-2.0), Kenney's New
Platformer Pack (CC0), read from ../shared/corpus.
"""

from __future__ import annotations

import math
import re
import shutil

import numpy as np
import pytest
import shapely
from lxml import etree
from PIL import Image
from shapely import affinity

from helpers import assert_one_clean_shade, ball_shape, built, corpus, eq1_fraction, svg_text, write_ball
from svgshade.animation.animate import carry_job, run_job
from svgshade.animation.correspond import FrameAreas, Source, frame_shift, match, scores
from svgshade.animation.frames import read_layer_frames
from svgshade.animation.job import load_job
from svgshade.animation.motion import PaintedPiece, overall_shift
from svgshade.animation.preview import CHECK_COLOUR, contact_sheet
from svgshade.animation.report import Method, Review, Status, read_report
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.ink import shape_fill_area
from svgshade.io.reader import read_svg
from svgshade.light import Sun
from svgshade.shading.engine import Shade
from svgshade.shading.shadow import Shadow

INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"


def write_job(folder, text):
    path = folder / "job.yaml"
    path.write_text(text)
    return path


def statuses(result, index=0, kind="shades"):
    return [str(getattr(f, kind)[index].status) for f in result.frames]


# --------------------------------------------------------------------------- the squash ball


def test_squash_and_stretch_ball_is_shaded_in_every_frame_by_eq1(tmp_path):
    job = load_job(write_ball(tmp_path))
    result = run_job(job)
    rows = [f.shades[0].row for f in result.frames]
    assert [str(r.status) for r in rows] == ["seeded"] + ["propagated"] * 11
    assert Method.MATCHED in {r.method for r in rows}  # the paper's test alone loses it at frame 3
    for frame in result.frames:
        shade = built(frame.shades[0])
        light = job.light.at(frame.frame.number)
        assert isinstance(light, Sun)
        elevation = light.elevation
        # Eq. 1 on the round frames; the squashed ones (4:3) are read off their surface,
        # which no chord-by-chord rule matches exactly on an elongated form (test_surface.py).
        squashed = frame.frame.number <= 2
        expected = pytest.approx(eq1_fraction(elevation), rel=0.10 if squashed else 0.04)
        assert shade.fraction == expected, frame.frame.number
        cx, cy, rx, ry = ball_shape(frame.frame.number)
        ellipse = affinity.scale(shapely.Point(cx, cy).buffer(1.0, 64), rx + 1, ry + 1)
        assert shade.geometry.difference(ellipse).area < 1e-6 * ellipse.area


def test_the_report_says_which_method_carried_each_shade_and_how_sure(tmp_path):
    job = load_job(write_ball(tmp_path))
    run_job(job)
    report = read_report(job.output / "report.json")
    rows = [f.shades[0] for f in report.frames]
    assert rows[0].method is None
    assert rows[0].confidence is None
    assert rows[1].method is Method.PAPER  # a close inbetween: the paper's test carries it
    assert rows[1].confidence is not None
    assert 0.5 <= rows[1].confidence <= 1.0
    assert rows[2].method is Method.MATCHED
    assert rows[2].similarity is None
    assert all(r.confidence is not None and job.review_below <= r.confidence <= 1.0 for r in rows[1:])


# --------------------------------------------------------------------------- real sequences


CHICKEN_PARTS = {  # the part a click on frame 1 names, by the element whose fill holds it
    "body": ((313.5, 392.5), "path_19"),
    "left_wing": ((149.6, 349.0), "path_28"),
    "right_wing": ((409.0, 315.2), "path_11"),
    # A lens is two tones of pink in the frame's outline (path_41 lighter over path_40): one
    # part, shaded across both (issue 23), inside the darker shape's fill.
    "left_lens": ((255.5, 295.5), "path_40"),
    "right_lens": ((348.8, 282.7), "path_36"),
    "hair": ((179.0, 149.5), "path_14"),
}


def element_fill(drawing, element_id):
    shape = next(s for s in drawing.shapes if s.element_id == element_id)
    return shape_fill_area(shape, drawing.tolerance)


@pytest.mark.parametrize(
    "frames", [pytest.param(10, id="first-10"), pytest.param(32, id="all-32", marks=pytest.mark.long)]
)
def test_the_funky_chicken_keeps_every_part_and_both_wings_their_names(tmp_path, frames):
    """Two wings and the body of one yellow, two lenses of one pink: clicks on frame 1 only.
    In every frame each shade lies in the element it was clicked on (ids the matcher never
    reads). The first 10 frames already carry shades both ways (frame 4 is the first a body
    is matched in, frame 6 a wing); all 32 take seconds, and run in ``make test-slow``."""
    source = corpus("lottie-funky-chicken")
    shutil.copytree(source, tmp_path / "chick", ignore=shutil.ignore_patterns("*.txt"))
    for extra in sorted((tmp_path / "chick").glob("*.svg"))[frames:]:
        extra.unlink()
    lines = "".join(
        f"  - {{name: {n}, seeds: [{{frame: 1, at: [{x}, {y}]}}]}}\n" for n, ((x, y), _) in CHICKEN_PARTS.items()
    )
    job = write_job(
        tmp_path, f"frames: chick/*.svg\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\nshades:\n{lines}"
    )
    result = carry_job(load_job(job))  # what is carried; writing it is other tests'
    assert len(result.frames) == frames
    methods = set()
    for frame in result.frames:
        for entry, (name, (_, element)) in zip(frame.shades, CHICKEN_PARTS.items(), strict=True):
            assert entry.status in (Status.SEEDED, Status.PROPAGATED), (frame.frame.number, name, entry.status)
            methods.add(entry.row.method)
            shade = built(entry)
            assert not shade.geometry.is_empty
            assert isinstance(shade, Shade)
            assert_one_clean_shade(shade)  # no wedges or cracks, in any frame (issue 23)
            part = element_fill(frame.frame.drawing, element)
            outside = shade.geometry.difference(part.buffer(frame.frame.drawing.tolerance * 4)).area
            assert outside <= 0.01 * shade.geometry.area, (frame.frame.number, name)
    assert methods >= {Method.PAPER, Method.MATCHED}


def test_the_bouncing_ball_is_carried_through_all_thirty_frames(tmp_path):
    shutil.copytree(corpus("lottie-bouncing-ball"), tmp_path / "ball", ignore=shutil.ignore_patterns("*.txt"))
    job = write_job(
        tmp_path,
        "frames: ball/*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - {name: ball, seeds: [{frame: 1, at: [400, 200]}]}\n",
    )
    result = carry_job(load_job(job))
    assert statuses(result) == ["seeded"] + ["propagated"] * 29
    for frame in result.frames:
        ball = element_fill(frame.frame.drawing, "ellipse_2")
        shade = built(frame.shades[0])
        assert shade.geometry.difference(ball.buffer(1.0)).area <= 0.01 * shade.geometry.area


# Hand-picked points inside each part of the two Kenney walk drawings (the figure bobs 5 units).
KENNEY_PARTS = {
    "face": {"walk_a": (70.3, 63.6), "walk_b": (70.3, 58.6)},
    "helmet": {"walk_a": (41.8, 48.1), "walk_b": (41.8, 43.1)},
    "body": {"walk_a": (56.9, 90.5), "walk_b": (56.9, 85.5)},
    "visor": {"walk_a": (66.95, 79.0), "walk_b": (66.95, 74.0)},
    "arm": {"walk_a": (96.7, 92.5), "walk_b": (93.9, 94.5)},
}
WALK = ["walk_a", "walk_b", "walk_a", "walk_b", "walk_a", "walk_b"]
#: The walk cycle's frames a test carries: three in ``make test`` (a step and back: each pose
#: from the other), all six in ``make test-slow``.
WALK_FRAMES = [pytest.param(3, id="3-frames"), pytest.param(len(WALK), id="6-frames", marks=pytest.mark.long)]


def kenney(pose):
    return corpus(f"kenney-platformer/character_beige_{pose}.svg")


def trimmed(pose: str, pad: float) -> tuple[str, tuple[float, float]]:
    """A Kenney frame as a sprite exporter trims it: cropped to its content (plus ``pad``)
    and moved to the origin. Returns the SVG text and the shift applied to its content."""
    x0, y0, x1, y1 = read_svg(kenney(pose)).bounds
    dx, dy = pad - x0, pad - y0
    w, h = x1 - x0 + 2 * pad, y1 - y0 + 2 * pad
    text = kenney(pose).read_text()
    opening = re.search(r"<svg[^>]*>", text)
    assert opening is not None
    head = re.sub(r'(width|height|viewBox)="[^"]*"', "", opening.group(0))
    head = head.replace("<svg", f'<svg width="{w:.3f}" height="{h:.3f}" viewBox="0 0 {w:.3f} {h:.3f}"', 1)
    body = text[opening.end() :].replace("</svg>", "")
    return f'{head}<g transform="translate({dx:.3f},{dy:.3f})">{body}</g></svg>', (dx, dy)


def assert_in_own_parts(result, shifts):
    """Each shade, moved back by its frame's shift, lies in the part of the untrimmed drawing."""
    drawings = {pose: read_svg(kenney(pose)) for pose in set(WALK)}
    for frame, pose, (dx, dy) in zip(result.frames, WALK[: len(result.frames)], shifts, strict=True):
        inkmap = Analysis(drawings[pose]).inkmap()
        for entry, (name, points) in zip(frame.shades, KENNEY_PARTS.items(), strict=True):
            assert entry.status in (Status.SEEDED, Status.PROPAGATED), (frame.frame.number, name, entry.status)
            shade = affinity.translate(built(entry).geometry, -dx, -dy)
            part = inkmap.area_at(points[pose]).outline
            assert not shade.is_empty
            assert shade.difference(part.buffer(0.5)).area <= 0.01 * shade.area, (frame.frame.number, name)


def shade_lines(first_shift):
    dx, dy = first_shift
    return "".join(
        f"  - {{name: {name}, seeds: [{{frame: 1, at: [{x + dx:.3f}, {y + dy:.3f}]}}]}}\n"
        for name, p in KENNEY_PARTS.items()
        for x, y in [p["walk_a"]]
    )


@pytest.mark.parametrize("frames", WALK_FRAMES)
def test_a_walk_cycle_of_trimmed_sprite_frames_keeps_every_part(tmp_path, frames):
    """Each frame cropped to its own content: the figure moves within every new viewBox."""
    shifts = []
    for i, pose in enumerate(WALK[:frames], start=1):
        text, shift = trimmed(pose, pad=3 + 2 * (i % 3))
        (tmp_path / f"walk_{i}.svg").write_text(text)
        shifts.append(shift)
    assert len({round(s[1], 3) for s in shifts}) > 1  # the crops really differ
    job = write_job(
        tmp_path,
        "frames: walk_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\nshades:\n"
        + shade_lines(shifts[0]),
    )
    result = run_job(load_job(job))
    assert_in_own_parts(result, shifts)


def read_back(path):
    """The layer frames of a written file with their Shading layers read as drawing (the
    reader leaves svgshade's own layers out, so they are renamed and unmarked first)."""
    copy = path.with_name("read-back.svg")
    text = path.read_text().replace('id="svgshade-shading', 'id="read-back').replace(' data-svgshade="shading"', "")
    copy.write_text(text)
    _, frames = read_layer_frames(copy, "invisible")
    return frames


def drawn_shades(frame):
    return [s for s in frame.drawing.shapes if "Shading" in s.layer]


def inkscape_walk(tmp_path, moves):
    """The walk cycle as one Inkscape 0.92 file: xmlns:svg, sodipodi:namedview, every frame a
    sub-layer of one 'walk' layer, moved by a transform, all but the first hidden, one locked."""
    layers = []
    for i, (pose, (dx, dy)) in enumerate(zip(WALK[: len(moves)], moves, strict=True), start=1):
        text = kenney(pose).read_text()
        opening = re.search(r"<svg[^>]*>", text)
        assert opening is not None
        body = text[opening.end() :].replace("</svg>", "")
        body = re.sub(r'id="(gradient\d+)"', rf'id="\1-f{i}"', body)
        body = re.sub(r"url\(#(gradient\d+)\)", rf"url(#\1-f{i})", body)
        hidden = "" if i == 1 else ' style="display:none"'
        locked = ' sodipodi:insensitive="true"' if i == 2 else ""
        layers.append(
            f'<g inkscape:groupmode="layer" id="layer{i}" inkscape:label="walk {i}"'
            f' transform="translate({dx},{dy})"{hidden}{locked}>{body}</g>'
        )
    path = tmp_path / "walk.svg"
    path.write_text(
        '<?xml version="1.0" encoding="UTF-8" standalone="no"?>\n'
        '<svg xmlns:svg="http://www.w3.org/2000/svg" xmlns="http://www.w3.org/2000/svg"'
        ' xmlns:xlink="http://www.w3.org/1999/xlink"'
        ' xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"'
        ' xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
        ' width="180" height="160" viewBox="0 0 180 160" version="1.1" inkscape:version="0.92.4">'
        '<sodipodi:namedview id="base" inkscape:current-layer="layer1"/>'
        '<g inkscape:groupmode="layer" id="walk" inkscape:label="walk" transform="translate(10,5)">'
        + "".join(layers)
        + "</g></svg>"
    )
    return path


@pytest.mark.parametrize("frames", WALK_FRAMES)
def test_an_inkscape_layer_per_frame_walk_cycle_keeps_every_part(tmp_path, frames):
    moves = [(0, 0), (6, 1), (12, 0), (18, 1), (24, 0), (30, 1)][:frames]  # the animator moved each frame's layer
    inkscape_walk(tmp_path, moves)
    first = (10 + moves[0][0], 5 + moves[0][1])
    job = write_job(
        tmp_path,
        "frames: {layers: walk.svg}\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\nshades:\n"
        + shade_lines(first),
    )
    result = run_job(load_job(job))
    assert_in_own_parts(result, [(10 + dx, 5 + dy) for dx, dy in moves])
    # Written and read back: each frame's Shading sub-layer draws where the shade was built.
    for frame, written in zip(result.frames, read_back(result.outputs[0]), strict=True):
        drawn = drawn_shades(written)
        assert len(drawn) == len(KENNEY_PARTS)
        for entry, shape in zip(frame.shades, drawn, strict=True):
            ink = shape_fill_area(shape, written.drawing.tolerance)
            shade = built(entry).geometry
            # Written as Beziers through the outline's vertices: close to it, not equal. An
            # ignored layer transform would move it 10 units or more, off its small shade.
            assert ink.symmetric_difference(shade).area <= 0.1 * shade.area, frame.frame.number


# --------------------------------------------------------------------------- leaving the picture


def ball_a_x(frame: int) -> float:
    """Ball A runs right out of the picture (400 wide) after frame 4, and comes back in
    from the left at frame 8."""
    return 230 + 40 * frame if frame < 8 else 60 + 40 * (frame - 8)


def two_balls(tmp_path, off_canvas=False):
    """Ball A leaves the picture at frame 5 (removed from the drawing, or drawn past the
    viewBox's edge) and is back at frame 8; ball B, of the same colour, stays."""
    (tmp_path / "frames").mkdir()
    circle = '<circle cx="{x}" cy="{y}" r="28" fill="#3a6" stroke="#000" stroke-width="2"/>'
    for f in range(1, 11):
        a = circle.format(x=ball_a_x(f), y=80) if f not in (5, 6, 7) or off_canvas else ""
        b = circle.format(x=300, y=200)  # 5.4 radii from where A was last seen
        (tmp_path / "frames" / f"f_{f:02d}.svg").write_text(svg_text(a + b, "0 0 400 300"))


def leaving_job(tmp_path, extra=""):
    return write_job(
        tmp_path,
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\nshades:\n"
        f"  - {{name: a, seeds: [{{frame: 1, at: [{ball_a_x(1)}, 80]}}, {{frame: 8, at: [{ball_a_x(8)}, 80]}}]}}\n"
        + extra,
    )


@pytest.mark.parametrize("off_canvas", [False, True], ids=["removed", "off-canvas"])
def test_an_area_that_leaves_the_picture_is_lost_never_matched_to_another_of_its_colour(tmp_path, off_canvas):
    two_balls(tmp_path, off_canvas=off_canvas)
    lost: list[str] = []
    result = run_job(load_job(leaving_job(tmp_path)), warn=lost.append)
    assert statuses(result) == ["seeded"] + ["propagated"] * 3 + ["lost"] * 3 + ["seeded", "propagated", "propagated"]
    assert any("'a', frame 5" in m and "lost" in m for m in lost)
    for frame in result.frames[4:7]:
        assert 'data-name="a"' not in frame.output.read_text()  # nothing drawn on ball B, or off the picture
    for frame in result.frames[7:]:
        assert built(frame.shades[0]).area.polygon.centroid.y < 150  # on ball A again


def test_two_tracked_balls_of_one_colour_do_not_swap_when_one_leaves(tmp_path):
    two_balls(tmp_path)
    job = leaving_job(tmp_path, "  - {name: b, seeds: [{frame: 1, at: [300, 200]}]}\n")
    result = run_job(load_job(job))
    assert statuses(result, 1) == ["seeded"] + ["propagated"] * 9
    for frame in result.frames[1:]:
        assert built(frame.shades[1]).area.polygon.centroid.y > 150  # b stays on ball B


# --------------------------------------------------------------------------- confidence and review


def crowded(tmp_path):
    """A ball in frame 1; in frame 2 two squashed copies of it stand a little way off on
    either side: the paper's test rejects both (their widths differ), and no candidate
    is clearly the one."""
    (tmp_path / "frames").mkdir()
    ball = '<ellipse cx="{x}" cy="{y}" rx="{rx}" ry="{ry}" fill="#39c" stroke="#000" stroke-width="2"/>'
    (tmp_path / "frames" / "f_1.svg").write_text(svg_text(ball.format(x=200, y=150, rx=25, ry=25), "0 0 400 300"))
    (tmp_path / "frames" / "f_2.svg").write_text(
        svg_text(ball.format(x=168, y=150, rx=30, ry=21) + ball.format(x=233, y=151, rx=30, ry=21), "0 0 400 300")
    )
    return write_job(
        tmp_path,
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - {name: ball, seeds: [{frame: 1, at: [200, 150]}]}\n",
    )


def test_an_unclear_match_is_uncertain_written_flagged_and_strict_fails(tmp_path, run):
    job = crowded(tmp_path)
    warned: list[str] = []
    result = run_job(load_job(job), warn=warned.append)
    row = result.frames[1].shades[0].row
    assert row.status is Status.UNCERTAIN
    assert row.method is Method.MATCHED
    assert row.confidence is not None
    assert row.confidence < 0.5
    assert 'data-name="ball"' in result.frames[1].output.read_text()  # written all the same
    assert any("uncertain" in m and "frame 2" in m for m in warned)
    assert result.uncertain
    assert not result.lost
    code, _, err = run("run", job, "--strict")
    assert code == 3
    assert "uncertain" in err
    code, _, _ = run("run", job)
    assert code == 0


def test_review_below_is_a_job_key(tmp_path):
    job = crowded(tmp_path)
    job.write_text(job.read_text() + "review_below: 0\n")
    assert load_job(job).review_below == 0
    result = run_job(load_job(job))
    assert result.frames[1].shades[0].status is Status.PROPAGATED
    job.write_text(job.read_text().replace("review_below: 0", "review_below: 2"))
    with pytest.raises(Exception, match="review_below"):
        load_job(job)


def test_the_contact_sheet_marks_uncertain_frames_check_in_amber(tmp_path, run):
    job = crowded(tmp_path)
    code, _, err = run("run", job, "--preview")
    assert code == 0, err
    sheet = np.asarray(Image.open(tmp_path / "out" / "contact-sheet.png").convert("RGB")).astype(int)
    half = sheet.shape[1] // 2
    amber = np.abs(sheet - CHECK_COLOUR).sum(axis=-1) == 0
    assert amber[:, half:].sum() > 20
    assert amber[:, :half].sum() == 0
    frames = [Image.new("RGB", (60, 40), "white") for _ in range(3)]
    marked = np.asarray(contact_sheet(frames, ["1", "2", "3"], [Review.OK, Review.CHECK, Review.LOST], 3)).astype(int)
    third = marked.shape[1] // 3
    amber = np.abs(marked - CHECK_COLOUR).sum(axis=-1) == 0
    assert [bool(amber[:, k * third : (k + 1) * third].sum() > 20) for k in range(3)] == [False, True, False]


# --------------------------------------------------------------------------- light independence


def test_tracking_does_not_depend_on_the_light(tmp_path):
    """Under two very different lights the carried shades sit in the same areas in every
    frame: once tracked, a relight needs no new tracking."""
    write_ball(tmp_path)
    first = run_job(load_job(tmp_path / "job.yaml"))
    text = (tmp_path / "job.yaml").read_text().replace("azimuth: 135", "azimuth: 300")
    (tmp_path / "job.yaml").write_text(text.replace("output: out", "output: out2"))
    second = run_job(load_job(tmp_path / "job.yaml"))
    for a, b in zip(first.frames, second.frames, strict=True):
        assert built(a.shades[0]).area.polygon.equals(built(b.shades[0]).area.polygon)
        assert built(a.shades[0]).geometry.symmetric_difference(built(b.shades[0]).geometry).area > 0


# --------------------------------------------------------------------------- the parts alone


def test_overall_shift_recovers_a_known_motion_within_a_cell():
    pieces = [PaintedPiece("red", shapely.Point(50, 50).buffer(20)), PaintedPiece("blue", shapely.box(0, 0, 100, 10))]
    for dx, dy in [(13.3, -8.8), (-30.0, 4.5), (0.0, 0.0)]:
        moved = [PaintedPiece(p.paint, affinity.translate(p.polygon, dx, dy)) for p in pieces]
        got = overall_shift(pieces, moved)
        assert got is not None
        assert math.hypot(got[0] - dx, got[1] - dy) < 140 / 128
    ball = [PaintedPiece("red", shapely.Point(200, 150).buffer(25))]
    twins = [PaintedPiece("red", shapely.Point(x, 150).buffer(25)) for x in (110, 290)]
    assert overall_shift(ball, twins) is None  # two shifts fit as well: no overall motion


def sources_at(frame, *points):
    areas = [frame.at(p) for p in points]
    assert None not in areas
    return [Source(a) for a in areas if a is not None]


def test_two_arms_of_one_colour_neither_swap_nor_merge(tmp_path):
    """Two arms of one paint swing towards each other: each keeps its own, and the joint
    matching never gives both the same one, even when one arm has left."""
    arm = '<rect x="{x}" y="100" width="20" height="70" fill="#fc9" stroke="#000" stroke-width="2"/>'
    frames = []
    for i, (left, right) in enumerate([(60, 220), (95, 185), (120, 160)]):
        path = tmp_path / f"arms_{i}.svg"
        path.write_text(svg_text(arm.format(x=left) + arm.format(x=right), "0 0 300 300"))
        frames.append(FrameAreas.build(Analysis(read_svg(path))))
    sources = sources_at(frames[0], (70, 130), (230, 130))
    for after in frames[1:]:
        found = match(sources, after, frame_shift(frames[0], after))
        areas = [m.area for m in found]
        assert None not in areas
        assert [a.centroid[0] < 150 for a in areas if a is not None] == [True, False]
        sources = [Source(a) for a in areas if a is not None]
    # The arms meet and one is hidden: both would pick the one left, which goes to one only.
    near = tmp_path / "near.svg"
    near.write_text(svg_text(arm.format(x=110) + arm.format(x=170), "0 0 300 300"))
    one_arm = tmp_path / "one.svg"
    one_arm.write_text(svg_text(arm.format(x=141), "0 0 300 300"))
    before, alone = FrameAreas.build(Analysis(read_svg(near))), FrameAreas.build(Analysis(read_svg(one_arm)))
    sources = sources_at(before, (120, 130), (180, 130))
    assert all(s > 0.2 for s in (scores(sources[0], alone, None).max(), scores(sources[1], alone, None).max()))
    found = match(sources, alone, None)
    assert sum(m.area is not None for m in found) == 1


def test_a_layer_frame_moved_by_a_transform_is_shaded_where_it_is_drawn(tmp_path):
    """The Shading layer inside a transformed frame layer undoes the transform: written and
    read back, the shade lies on the ball it was built for (Inkscape 1.x mm document)."""
    layers = "".join(
        f'<g inkscape:groupmode="layer" id="f{i}" inkscape:label="f{i}" transform="translate({5 * i},2) scale(0.9)"'
        + ("" if i == 1 else ' style="display:none"')
        + f'><circle cx="{40 + 3 * i}" cy="50" r="25" fill="#fc0" stroke="#000" stroke-width="1"/></g>'
        for i in range(1, 4)
    )
    (tmp_path / "anim.svg").write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
        ' xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd" inkscape:version="1.3 (0e150ed6c4)"'
        ' width="100mm" height="100mm" viewBox="0 0 100 100">'
        '<sodipodi:namedview id="namedview1" inkscape:document-units="mm"/>'
        f'<g inkscape:groupmode="layer" id="anim" inkscape:label="anim" transform="translate(3,4)">{layers}</g></svg>'
    )
    job = write_job(
        tmp_path,
        "frames: {layers: anim.svg}\noutput: out\nlight: {sun: {azimuth: 45, elevation: 40}}\n"
        "shades:\n  - {name: ball, seeds: [{frame: 1, at: [47.5, 51]}]}\n",
    )
    result = run_job(load_job(job))
    assert statuses(result) == ["seeded", "propagated", "propagated"]
    tree = etree.parse(str(result.outputs[0]))
    assert tree.getroot().get("width") == "100mm"
    for frame, written in zip(result.frames, read_back(result.outputs[0]), strict=True):
        (drawn,) = drawn_shades(written)
        ink = shape_fill_area(drawn, written.drawing.tolerance)
        shade = built(frame.shades[0]).geometry
        assert ink.symmetric_difference(shade).area <= 0.05 * shade.area
        assert ink.difference(built(frame.shades[0]).area.polygon.buffer(0.2)).area < 0.01 * ink.area


def chin_and_neck(cx: float, cy: float, rx: float, ry: float) -> str:
    """A head (ellipse) over a neck: a strip whose top is the head's outline."""
    top = cy + ry * math.sqrt(1 - (20 / rx) ** 2)
    return (
        f'<ellipse cx="{cx}" cy="{cy}" rx="{rx}" ry="{ry}" fill="#fde" stroke="#000" stroke-width="2"/>'
        f'<path d="M{cx - 20},{top:.3f} L{cx - 20},290 L{cx + 20},290 L{cx + 20},{top:.3f}" fill="none" '
        'stroke="#000" stroke-width="2"/>'
    )


def test_a_shadow_is_carried_by_area_correspondence_with_its_drag_unchanged(tmp_path):
    """The head squashes (the paper's test rejects its casting shade) and moves: the shadow
    under it is matched, its drag the same length and direction, cast onto the neck."""
    (tmp_path / "frames").mkdir()
    heads = [(100, 80, 40, 40), (104, 86, 47, 34), (112, 86, 47, 34), (118, 80, 40, 40)]
    for f, head in enumerate(heads, start=1):
        (tmp_path / "frames" / f"f_{f}.svg").write_text(svg_text(chin_and_neck(*head), "0 0 300 300"))
    job = write_job(
        tmp_path,
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 90, elevation: 45}}\n"
        "shadows:\n  - {name: chin, drags: [{frame: 1, from: [100, 110], to: [100, 135]}]}\n",
    )
    result = run_job(load_job(job))
    rows = [f.shadows[0].row for f in result.frames]
    assert [str(r.status) for r in rows] == ["seeded", "propagated", "propagated", "propagated"]
    assert Method.MATCHED in {r.method for r in rows}
    for frame, (cx, cy, rx, ry) in zip(result.frames, heads, strict=True):
        shadow = built(frame.shadows[0])
        assert isinstance(shadow, Shadow)
        start, end = np.array(shadow.start), np.array(shadow.end)
        assert np.allclose(end - start, [0, 25])
        assert ((start[0] - cx) / rx) ** 2 + ((start[1] - cy) / ry) ** 2 < 1  # starts on the head
        neck = shapely.box(cx - 20, cy, cx + 20, 290).difference(
            affinity.scale(shapely.Point(cx, cy).buffer(1.0, 64), rx, ry)
        )
        assert neck.contains(shapely.Point(*end))
        assert not shadow.geometry.is_empty
        assert shadow.geometry.difference(neck.buffer(1.5)).area < 1e-6


def test_a_relight_reuses_the_tracking_and_a_changed_click_redoes_it(tmp_path, monkeypatch):
    """Rerun with only the light changed: where correspondence carried a shade before, its
    click is taken from report.json, not matched again (matching is refused here); the
    paper's test still runs first under the new light."""
    import svgshade.animation.match as matching

    job_file = write_ball(tmp_path)
    first = run_job(load_job(job_file))
    matched = [f.frame.number for f in first.frames if f.shades[0].row.method is Method.MATCHED]
    assert matched
    text = job_file.read_text()
    job_file.write_text(text.replace("azimuth: 135", "azimuth: 150"))

    def no_matching(*_args, **_kwargs):
        raise AssertionError("correspondence ran again")

    monkeypatch.setattr(matching, "match", no_matching)
    again = run_job(load_job(job_file))
    assert again.reused > 0
    assert all(f.shades[0].status is Status.PROPAGATED for f in again.frames[1:])
    for a, b in zip(first.frames, again.frames, strict=True):
        if b.shades[0].row.method is Method.MATCHED:
            assert a.shades[0].row.click == b.shades[0].row.click
    monkeypatch.undo()
    job_file.write_text(text.replace("at: [70, 245]", "at: [72, 246]"))  # another click: track again
    calls = counted_matching(monkeypatch)
    redone = run_job(load_job(job_file))
    assert calls
    assert redone.reused == 0


def counted_matching(monkeypatch) -> list[int]:
    """Correspondence counted: a 1 in the list for every call of the matcher."""
    import svgshade.animation.match as matching
    from svgshade.animation.correspond import match as original

    calls: list[int] = []

    def counted(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(matching, "match", counted)
    return calls


def test_a_rerun_after_a_frame_is_redrawn_tracks_again(tmp_path, monkeypatch):
    """The same files and clicks, but frame 7 redrawn (the ball moved): what correspondence
    found there before may now be another area, so nothing is reused, and report.json keeps
    each frame's digest to tell."""
    import hashlib
    import json

    job_file = write_ball(tmp_path)
    run_job(load_job(job_file))
    digests = [f["digest"] for f in json.loads((tmp_path / "out" / "report.json").read_text())["frames"]]
    files = sorted((tmp_path / "frames").glob("ball_*.svg"))
    assert digests == [hashlib.sha256(f.read_bytes()).hexdigest() for f in files]
    again = run_job(load_job(job_file))
    assert again.reused > 0  # nothing changed: reused
    frame = tmp_path / "frames" / "ball_07.svg"
    cx = ball_shape(7)[0]
    frame.write_text(frame.read_text().replace(f'cx="{cx}"', f'cx="{cx + 30}"'))
    calls = counted_matching(monkeypatch)
    redrawn = run_job(load_job(job_file))
    assert redrawn.reused == 0
    assert calls


def test_a_rerun_with_other_gaps_or_layers_tracks_again(tmp_path, monkeypatch):
    """The frames and clicks are the same, but what bounds the areas is not: the earlier
    correspondence may no longer hold, so it is not reused."""
    job_file = write_ball(tmp_path)
    run_job(load_job(job_file))
    job_file.write_text(job_file.read_text() + "close_gaps: 0.5\n")
    again = run_job(load_job(job_file))
    assert again.reused == 0
    assert Method.MATCHED in {f.shades[0].row.method for f in again.frames}


def test_layer_frames_of_clones_of_a_hidden_template_layer_are_drawn_and_carried(tmp_path):
    """An Inkscape 0.48 game sprite: a hidden template layer holds a torso and a leg, and each
    walk frame is three clones of them. The template is no frame (other layers clone it); the
    clones are drawn though it is hidden, as SVG says and resvg and Inkscape draw them; the
    shade seeded on frame 1's torso is carried to every frame's torso."""
    moves = [0.0, 4.0, 8.0, 12.0]
    hidden = ' style="display:none"'
    frames = "".join(
        f'<g inkscape:groupmode="layer" inkscape:label="walk{i}" id="walk{i}"{"" if i == 1 else hidden}>'
        f'<use xlink:href="#torso" transform="translate({dx},0)"/>'
        f'<use xlink:href="#leg" transform="translate({dx + 2 * (i % 2)},0)"/>'
        f'<use xlink:href="#leg" transform="translate({dx + 12},0)"/></g>'
        for i, dx in enumerate(moves, start=1)
    )
    (tmp_path / "sprite.svg").write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="200" height="200" viewBox="0 0 200 200">'
        '<g inkscape:groupmode="layer" inkscape:label="template" id="template" style="display:none">'
        '<g id="torso"><ellipse cx="100" cy="90" rx="30" ry="40" fill="#6a5" stroke="#000" stroke-width="2"/></g>'
        '<g id="leg"><rect x="90" y="128" width="8" height="40" fill="#333" stroke="#000"/></g></g>' + frames + "</svg>"
    )
    job = write_job(
        tmp_path,
        "frames: {layers: sprite.svg}\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - {name: torso, seeds: [{frame: 1, at: [100, 90]}]}\n",
    )
    result = run_job(load_job(job))
    assert len(result.frames) == len(moves)  # the template is not a frame
    assert statuses(result) == ["seeded", "propagated", "propagated", "propagated"]
    for frame, dx in zip(result.frames, moves, strict=True):
        torso = built(frame.shades[0]).area
        assert torso.polygon.centroid.x == pytest.approx(100 + dx, abs=0.5)
        assert torso.polygon.area == pytest.approx(math.pi * 29 * 39, rel=0.02)  # inside the stroke
