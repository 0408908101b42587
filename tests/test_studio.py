"""The studio's session (issue 16): clicks, drags, the light, safe mode and saving, held to
what the command line does with the same clicks, and to the area each shade is in."""

from __future__ import annotations

import re
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from helpers import FIXTURES, svg_text
from svgshade.animation.job import load_job
from svgshade.animation.report import Status
from svgshade.apps.studio import Session
from svgshade.errors import InputError
from svgshade.io.safexml import parse_svg_bytes
from svgshade.light import PointLight, Sun
from svgshade.shading.engine import build_shade

SNOWMAN = FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg"
BOUNCE = Path(__file__).resolve().parent.parent / "svgshade" / "data" / "bounce"
HEAD = (120.0, 60.0)


def outline(d: str) -> BaseGeometry:
    """A studio path ("M x y x y ... Z", rings even-odd) as a shapely geometry."""
    rings = []
    for ring in re.findall(r"M([^MZ]+)Z", d):
        numbers = [float(v) for v in ring.split()]
        rings.append(Polygon(list(zip(numbers[::2], numbers[1::2], strict=True))).buffer(0))  # rounding may pinch
    found: BaseGeometry = Polygon()
    for ring in rings:
        found = found.symmetric_difference(ring)
    return found


@pytest.fixture
def snowman(tmp_path) -> Path:
    path = tmp_path / "snowman.svg"
    path.write_bytes(SNOWMAN.read_bytes())
    return path


@pytest.fixture
def bounce(tmp_path) -> Path:
    shutil.copytree(BOUNCE, tmp_path / "bounce")
    return tmp_path / "bounce" / "job.yaml"


def test_a_click_shades_its_area_as_the_command_line_would(snowman):
    session = Session.open(snowman)
    name = session.add(1, "seed", (HEAD,))
    view = session.view(1)
    (shade,) = view.shades
    assert (shade.name, shade.kind, shade.status, shade.points) == (name, "seed", Status.SEEDED, (HEAD,))
    drawn = outline(shade.d)
    expected = build_shade(session.frames[0].drawing, Sun(135, 40), HEAD)
    assert drawn.symmetric_difference(expected.geometry).area < 0.01 * expected.geometry.area
    assert expected.area.polygon.buffer(0.05).contains(drawn)  # inside the head, nowhere else


def test_a_light_change_relights_from_the_same_click(snowman):
    session = Session.open(snowman)
    session.add(1, "seed", (HEAD,))
    before = outline(session.view(1).shades[0].d)
    session.set_light(1, Sun(315, 30))
    after = outline(session.view(1).shades[0].d)
    expected = build_shade(session.frames[0].drawing, Sun(315, 30), HEAD).geometry
    assert after.symmetric_difference(expected).area < 0.01 * expected.area
    assert after.intersection(before).area < 0.2 * before.area  # the other side of the head
    assert session.keys == (1,)  # one light for every frame: its one keyframe was changed


def test_a_point_light_relights_as_the_engine_builds(snowman):
    session = Session.open(snowman)
    session.add(1, "seed", (HEAD,))
    lamp = PointLight(260.0, -40.0, 150.0)
    session.set_light(1, lamp)
    view = session.view(1)
    assert view.light == lamp
    expected = build_shade(session.frames[0].drawing, lamp, HEAD).geometry
    drawn = outline(view.shades[0].d)
    assert not expected.is_empty
    assert drawn.symmetric_difference(expected).area < 0.01 * expected.area


def test_errors_are_the_command_lines_lines_and_change_nothing(snowman, run, write_svg_file):
    session = Session.open(snowman)
    with pytest.raises(InputError) as raised:
        session.add(1, "seed", ((5.0, 5.0),))
    code, _, err = run("shade", snowman, "--sun", "135,40", "--seed", "5,5", "-o", snowman.with_name("x.svg"))
    assert code == 1
    assert err.strip() == f"svgshade: error: {raised.value}"
    assert session.specs == ()
    # A click on a line: the command line's words too.
    with pytest.raises(InputError, match=r"seed \(120, 40\) is on a line of the drawing; click inside an area") as line:
        session.add(1, "seed", ((120.0, 40.0),))
    code, _, err = run("shade", snowman, "--sun", "135,40", "--seed", "120,40", "-o", snowman.with_name("x.svg"))
    assert err.strip() == f"svgshade: error: {line.value}"
    # An area that leaks through a gap says so, with the --close-gaps hint.
    gap = write_svg_file('<path d="M 50 50 L 150 50 L 150 150 L 50 150 L 50 52" fill="none" stroke="#000"/>')
    leaking = Session.open(gap)
    with pytest.raises(InputError, match=r"leaks through a gap .*--close-gaps"):
        leaking.add(1, "seed", ((100.0, 100.0),))


def test_marks_are_named_moved_repainted_and_deleted(snowman):
    session = Session.open(snowman)
    first = session.add(1, "seed", (HEAD,))
    second = session.add(1, "concave", ((150.0, 200.0),))
    shadow = session.add(1, "shadow", ((120.0, 130.0), (126.0, 160.0)))
    assert (first, second, shadow) == ("shade-1", "shade-2", "shadow-3")
    kinds = {v.name: v.kind for v in session.view(1).shades}
    assert kinds == {"shade-1": "seed", "shade-2": "concave", "shadow-3": "shadow"}
    session.place(second, 1, ((140.0, 230.0),))
    moved = {v.name: v for v in session.view(1).shades}[second]
    assert moved.points == ((140.0, 230.0),)
    session.set_paint(first, "#ff0000", 0.25)
    assert {v.name: (v.paint.color, v.paint.opacity) for v in session.view(1).shades}[first] == ("#ff0000", 0.25)
    with pytest.raises(InputError):  # a move onto the background is refused; the mark stays
        session.place(first, 1, ((5.0, 5.0),))
    assert {v.name: v.points for v in session.view(1).shades}[first] == (HEAD,)
    session.delete(first)
    assert [v.name for v in session.view(1).shades] == [second, shadow]
    assert session.add(1, "seed", (HEAD,)) == "shade-4"  # names are never reused


def test_save_writes_the_job_the_command_line_runs_to_the_same_file(snowman, run):
    session = Session.open(snowman)
    session.add(1, "seed", (HEAD,))
    session.set_light(1, Sun(300, 30))
    done = session.save()
    job_path = snowman.with_name("snowman.job.yaml")
    job = load_job(job_path)
    assert [s.clicks for s in job.shades] == [{1: HEAD}]
    assert job.light.at(1) == Sun(300, 30)
    (output,) = done.outputs
    assert (output.parent / "report.json").is_file()
    cli = snowman.with_name("cli.svg")
    code, _, err = run("shade", snowman, "--sun", "300,30", "--seed", "120,60", "-o", cli)
    assert code == 0, err
    assert output.read_bytes() == cli.read_bytes()
    # Opened again, the job is the session.
    again = Session.open(job_path)
    assert [(v.name, v.points, v.d) for v in again.view(1).shades] == [
        (v.name, v.points, v.d) for v in session.view(1).shades
    ]
    # A drawing whose job is already there is not started afresh over it.
    with pytest.raises(InputError, match="a job is already there"):
        Session.open(snowman)


def test_keyframes_the_light_moves_between(bounce):
    session = Session.open(bounce)
    assert list(session.keys) == [1, 12]
    session.set_light(12, Sun(135, 10))  # the key on that frame
    session.set_light(6, Sun(90, 45))  # a new key
    assert list(session.keys) == [1, 6, 12]
    assert session.view(9).light == Sun(112.5, 27.5)
    session.remove_key(6)
    session.add_key(3)
    assert list(session.keys) == [1, 3, 12]


def test_safe_mode_approves_rejects_reseeds_and_accepts_the_rest(bounce):
    session = Session.open(bounce)
    session.set_safe_mode(True)
    for _ in range(3):  # relights of frame 1: nothing is carried past what is shown
        session.view(1)
    assert len(session.carried_through(1)) == 1
    assert session.view(3).state == "pending"
    assert session.view(3).shades[0].d == ""
    for number in (2, 3, 4):  # approve three frames
        view = session.view(number)
        assert view.state in ("propagated", "matched")
        assert view.shades[0].d
        session.accept(number)
    assert session.frontier() == 5
    session.reject(5)
    assert session.view(5).rejected
    reseed = (100.0, 150.0)  # inside the ball in frame 5
    session.place("ball", 5, (reseed,))
    reseeded = session.view(5)
    assert reseeded.shades[0].seeded_here
    assert reseeded.shades[0].status is Status.SEEDED
    assert session.approved == {2, 3, 4}  # what came before the reseed stands
    session.accept(5)
    session.accept_rest()
    states = session.states()
    assert None not in states
    assert "pending" not in states
    assert "lost" not in states
    assert session.approved == set(range(2, 13))
    assert load_job(bounce).shades[0].clicks == {1: (100.0, 75.0)}  # nothing saved yet
    session.save()
    assert load_job(bounce).shades[0].clicks == {1: (100.0, 75.0), 5: reseed}


def test_a_drawing_with_nothing_to_carry_has_no_frames_pending(tmp_path):
    path = tmp_path / "empty.svg"
    path.write_text(svg_text('<circle cx="100" cy="100" r="50" fill="#fff" stroke="#000"/>'))
    session = Session.open(path)
    assert session.view(1).shades == ()
    assert session.states() == ["seeded"]


def test_relighting_on_every_core_gives_the_same_shades(tmp_path):
    path = tmp_path / "blobs.svg"
    circles = "".join(
        f'<circle cx="{40 + 60 * i}" cy="{40 + 60 * j}" r="25" fill="#fed" stroke="#000"/>'
        for i in range(3)
        for j in range(2)
    )
    path.write_text(svg_text(circles))
    here, pooled = Session.open(path), Session.open(path)
    for session in (here, pooled):
        for i in range(3):
            for j in range(2):
                session.add(1, "seed", ((40.0 + 60 * i, 40.0 + 60 * j),))
    pooled.use_every_core(2)
    try:
        for light in (Sun(10, 30), Sun(200, 60)):
            here.set_light(1, light)
            pooled.set_light(1, light)
            assert [v.d for v in pooled.view(1).shades] == [v.d for v in here.view(1).shades]
        assert all(v.d for v in pooled.view(1).shades)
    finally:
        pooled.close()


def test_layer_frames_are_shown_one_at_a_time_and_carried(tmp_path):
    """An Inkscape document with a layer a frame (the second one hidden, as Inkscape saves
    an animation): each frame's drawing is that layer alone, shown; the shade is carried."""
    (tmp_path / "anim.svg").write_bytes((FIXTURES / "inkscape" / "inkscape-layers-defaultfirst.svg").read_bytes())
    (tmp_path / "job.yaml").write_text(
        "frames: {layers: anim.svg}\noutput: out\nlight: {sun: {azimuth: 45, elevation: 40}}\n"
        "shades: [{name: ball, seeds: [{frame: 1, at: [50, 50]}]}]\n"
    )
    session = Session.open(tmp_path / "job.yaml")
    assert session.count == 2
    from svgshade.io.safexml import parse_svg_bytes

    second = parse_svg_bytes(session.frame_svg(2), "frame 2").getroot()
    layers = {g.get("id"): g.get("style") or "" for g in second.iter("{http://www.w3.org/2000/svg}g")}
    assert "display:none" not in layers["layer2"]
    assert "layer1" not in layers or "display:none" in layers["layer1"]
    view = session.view(2)
    assert view.state in ("propagated", "matched")
    drawn = outline(view.shades[0].d)
    assert drawn.centroid.x < 52  # the ball's centre in frame 2 is x = 52: a sun from the upper right
    done = session.save()
    assert [p.name for p in done.outputs] == ["anim.svg"]


def test_shift_click_joins_an_area_to_the_selected_shades_form_and_takes_it_out(tmp_path, run):
    """Shift+click (``join``): the bear's head joins the body's shade as one form, seeded as
    ``area:N+M``; the saved job shades the same as ``svgshade shade --seed area:N+M``; a mark of
    the union moved moves that member; a second shift+click on the head takes it out."""
    from svgshade.clicks import AreaUnion
    from svgshade.geometry.catalog import list_areas

    path = tmp_path / "bear.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="220" height="220" viewBox="0 0 220 220">'
        '<circle cx="100" cy="140" r="50" fill="#a0522d"/><circle cx="100" cy="70" r="35" fill="#c0724d"/></svg>'
    )
    body, head = (100.0, 160.0), (100.0, 60.0)
    session = Session.open(path)
    name = session.add(1, "seed", (body,))
    alone = outline(session.view(1).shades[0].d)
    session.join(name, 1, head)
    (view,) = session.view(1).shades
    united = outline(view.d)
    assert [e.paint for e in list_areas(session.frames[0].drawing)] == ["#a0522d", "#c0724d"]  # area 1, area 2
    assert session.job.shades[0].clicks == {1: AreaUnion((1, 2))}
    assert len(view.points) == 2  # a mark in each area
    assert united.bounds[1] < 60 < alone.bounds[1]  # up into the head
    expected = build_shade(session.frames[0].drawing, Sun(135, 40), body, joined=[head])
    assert united.symmetric_difference(expected.geometry).area < 0.01 * expected.geometry.area
    (output,) = session.save().outputs
    assert "at: area:1+2" in path.with_name("bear.job.yaml").read_text().replace("'", "")
    code, _, err = run("shade", path, "--sun", "135,40", "--seed", "area:1+2", "-o", tmp_path / "cli.svg")
    assert code == 0, err
    assert output.read_bytes() == (tmp_path / "cli.svg").read_bytes()
    session.place(name, 1, (body, (100.0, 80.0)))  # the head's mark moved within the head: the same union
    assert session.job.shades[0].clicks == {1: AreaUnion((1, 2))}
    session.join(name, 1, head)
    assert session.job.shades[0].clicks == {1: 1}
    assert outline(session.view(1).shades[0].d).symmetric_difference(alone).area < 0.01 * alone.area
    with pytest.raises(InputError, match="keeps one area at least"):
        session.join(name, 1, body)
    with pytest.raises(InputError, match="no listed area"):
        session.join(name, 1, (5.0, 5.0))


def test_a_save_never_replaces_a_job_another_session_wrote(snowman):
    """Two studios on one drawing: the first Save creates the job; the second session's
    Save is refused and the first one's clicks are kept. A session saves over its own job
    again and again, and one opened on the job saves over it, until someone else writes it."""
    first, second = Session.open(snowman), Session.open(snowman)
    first.add(1, "seed", (HEAD,))
    second.add(1, "seed", ((150.0, 200.0),))
    first.save()
    job_path = snowman.with_name("snowman.job.yaml")
    written = job_path.read_bytes()
    with pytest.raises(InputError, match="someone else wrote this file"):
        second.save()
    assert job_path.read_bytes() == written
    assert not [p for p in job_path.parent.iterdir() if p.name.startswith(".svgshade-")]  # no temporary left
    first.set_light(1, Sun(300, 30))
    first.save()  # its own file: written over
    assert load_job(job_path).light.at(1) == Sun(300, 30)
    reopened = Session.open(job_path)
    reopened.set_light(1, Sun(10, 30))
    reopened.save()
    with pytest.raises(InputError, match="someone else wrote this file"):
        first.save()  # the reopened session wrote it since
    assert load_job(job_path).light.at(1) == Sun(10, 30)


HEAD_OVER_NECK = (
    '<rect x="80" y="90" width="40" height="90" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
    '<circle cx="100" cy="70" r="45" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
)


def head_over_neck_clicked(tmp_path: Path) -> tuple[Path, Session]:
    """The head drawn over its neck, in a session lit from above, the head clicked (shade-1)
    and then the neck (shade-2)."""
    drawing = tmp_path / "head.svg"
    drawing.write_text(svg_text(HEAD_OVER_NECK, "0 0 200 200"))
    session = Session.open(drawing)
    session.set_light(1, Sun(90, 50))
    session.add(1, "seed", ((100.0, 60.0),))
    session.add(1, "seed", ((100.0, 160.0),))
    return drawing, session


def test_cast_shadows_on_show_the_chins_shadow_and_save_as_the_command_line_runs(tmp_path, run):
    """Cast shadows ticked: the neck's shade takes the chin's shadow at once (the live view
    is the run's output), the saved job says ``cast_shadows: true``, and its output is
    ``svgshade shade --cast-shadows``'s, byte for byte. Unticked, the neck is as before."""
    drawing, session = head_over_neck_clicked(tmp_path)
    plain = {v.name: outline(v.d) for v in session.view(1).shades}
    session.set_cast_shadows(True)
    cast = {v.name: outline(v.d) for v in session.view(1).shades}
    neck = plain["shade-2"]
    added = cast["shade-2"].difference(neck)
    assert added.area > 200.0  # the chin's shadow across the neck's top
    assert added.bounds[1] < 117.0  # right under the chin (its foot at y 115)...
    assert added.centroid.y < 147.0  # ...on the neck's upper half, not at its foot
    assert cast["shade-1"].symmetric_difference(plain["shade-1"]).area < 1e-6  # nothing falls on the head
    done = session.save()
    assert "cast_shadows: true" in drawing.with_name("head.job.yaml").read_text()
    cli = tmp_path / "cli.svg"
    code, _, err = run("shade", drawing, "--sun", "90,50", "--seed", "100,60", "--seed", "100,160",
                       "--cast-shadows", "-o", cli)  # fmt: skip
    assert code == 0, err
    assert done.outputs[0].read_bytes() == cli.read_bytes()
    session.set_cast_shadows(False)
    assert outline(session.view(1).shades[1].d).symmetric_difference(neck).area < 1e-6


#: A head on its neck drawn as one outline: one area, one form, which the neck parts at the chin.
HEAD_ON_NECK_ONE_OUTLINE = (
    '<path d="M 88 112 A 45 45 0 1 1 112 112 L 112 185 L 88 185 Z" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
)


def test_parts_ticked_part_every_shade_and_the_new_ones_and_save_as_the_command_line_runs(tmp_path, run):
    """Parts ticked: the head's shade closes at the chin at once (its form is parted at its
    neck), a shade clicked afterwards is parted too, the saved job says ``parts: true`` on
    each, and its output is ``svgshade shade --parts``'s, byte for byte. Unticked, the shade is
    as before. Creases are a box of their own: on a form with no line drawn inside, ticked,
    they change nothing."""
    drawing = tmp_path / "one.svg"
    drawing.write_text(svg_text(HEAD_ON_NECK_ONE_OUTLINE, "0 0 200 200"))
    session = Session.open(drawing)
    assert session.parts is False
    session.set_light(1, Sun(135, 40))
    session.add(1, "seed", ((100.0, 70.0),))
    plain = outline(session.view(1).shades[0].d)
    session.set_creases(True)
    assert outline(session.view(1).shades[0].d).symmetric_difference(plain).area < 1e-6
    session.set_creases(False)
    session.set_parts(True)
    parted = outline(session.view(1).shades[0].d)
    assert parted.symmetric_difference(plain).area > 50.0
    session.add(1, "seed", ((100.0, 60.0),))  # the same area again: parted as the first
    both = [outline(v.d) for v in session.view(1).shades]
    assert both[1].symmetric_difference(both[0]).area < 1e-6
    done = session.save()
    saved = load_job(drawing.with_name("one.job.yaml"))
    assert [(s.parts, s.creases) for s in saved.shades] == [(True, False), (True, False)]
    assert Session.open(drawing.with_name("one.job.yaml")).parts is True
    cli = tmp_path / "cli.svg"
    code, _, err = run("shade", drawing, "--sun", "135,40", "--seed", "100,70", "--seed", "100,60", "--parts",
                       "-o", cli)  # fmt: skip
    assert code == 0, err
    assert done.outputs[0].read_bytes() == cli.read_bytes()
    session.set_parts(False)
    assert outline(session.view(1).shades[0].d).symmetric_difference(plain).area < 1e-6


@pytest.fixture
def head_here_and_pooled(tmp_path) -> Iterator[tuple[Session, Session]]:
    """The head over its neck, each clicked, in two sessions: one relighting here, one on a
    pool of two workers (closed after the test)."""
    drawing = tmp_path / "head.svg"
    drawing.write_text(svg_text(HEAD_OVER_NECK, "0 0 200 200"))
    here, pooled = Session.open(drawing), Session.open(drawing)
    pooled.use_every_core(2)
    try:
        for session in (here, pooled):
            session.add(1, "seed", ((100.0, 60.0),))
            session.add(1, "seed", ((100.0, 160.0),))
        yield here, pooled
    finally:
        pooled.close()


def test_cast_shadows_relight_the_same_on_every_core(head_here_and_pooled):
    """With cast shadows on, a pool of workers relights the frame's shades together, so
    each receiver has every form in front of it: the same paths as in one process."""
    here, pooled = head_here_and_pooled
    for session in (here, pooled):
        session.set_light(1, Sun(90, 50))
        session.set_cast_shadows(True)
    assert [v.d for v in pooled.view(1).shades] == [v.d for v in here.view(1).shades]


def test_palette_paint_relights_the_same_on_every_core(head_here_and_pooled):
    """Each worker of a pool paints its share of the shades in the palette's colours: the
    same pieces as in one process."""
    here, pooled = head_here_and_pooled
    for session in (here, pooled):
        session.set_palette_colour("#ffe0c0", "shadow", "#a0522d")
    pieces = [v.pieces for v in pooled.view(1).shades]
    assert pieces == [v.pieces for v in here.view(1).shades]
    assert [[p.colour for p in shade] for shade in pieces] == [["#a0522d"], ["#a0522d"]]


def test_tones_set_in_a_session_keep_the_jobs_thresholds_and_need_its_rim_light(bounce):
    job = bounce
    job.write_text(job.read_text().replace("elevation: 60", "elevation: 30"))  # low enough for a core shadow
    job.write_text(job.read_text() + "tones: {shadow2: -0.4}\n")
    session = Session.open(job)
    session.set_tones(["shadow2", "highlight"])
    assert list(session.job.tones.thresholds) == [("shadow2", -0.4), ("highlight", 0.85)]
    (view,) = session.view(1).shades
    assert [name for name, d in view.tones if d] == ["shadow2", "highlight"]
    with pytest.raises(InputError, match="rim light"):
        session.set_tones(["rim"])
    assert [name for name, _ in session.job.tones.thresholds] == ["shadow2", "highlight"]  # as it was
    session.set_tones([])
    assert not session.job.tones.thresholds
    assert session.view(1).shades[0].tones == ()


def test_palette_paint_in_a_session_paints_each_piece_in_its_tone_colour_and_is_saved(bounce):
    """Palette paint on: the ball's shade is drawn as pieces over its paint, opaque in the
    paint's shadow colour (the tone model's, the palette listing none); a colour set for it
    is the piece's; off and on again, it comes back; Save writes it into the job's palette,
    and the run paints it."""
    from svgshade.colour import Palette

    ball = "#e85d4a"
    session = Session.open(bounce)
    assert session.view(1).shades[0].pieces != ()  # palette paint, the default
    session.set_palette(False)
    assert session.view(1).shades[0].pieces == ()  # the overlay
    session.set_palette(True)
    (view,) = session.view(1).shades
    (piece,) = view.pieces
    assert (piece.tone, piece.base, piece.colour) == ("shadow", ball, Palette().colour(ball, "shadow"))
    assert outline(piece.d).symmetric_difference(outline(view.d)).area < 0.01 * outline(view.d).area
    session.set_palette_colour(ball, "shadow", "#123456")
    assert [p.colour for p in session.view(1).shades[0].pieces] == ["#123456"]
    session.set_palette(False)
    assert session.view(1).shades[0].pieces == ()
    session.set_palette(True)
    assert [p.colour for p in session.view(1).shades[0].pieces] == ["#123456"]
    done = session.save()
    saved = load_job(bounce).palette
    assert saved is not None
    assert saved.colours == {ball: {"shadow": "#123456"}}
    assert "fill:#123456;fill-opacity:1" in done.outputs[0].read_text()


def test_a_further_key_light_is_keyed_as_the_first_and_shades_with_it(bounce):
    job = bounce
    text = job.read_text()
    light = text[text.index("light:") : text.index("shades:")]
    job.write_text(text.replace(light, LIGHTS_OF_A_KEY_AND_A_FILL))
    session = Session.open(job)
    session.set_other_key(6, 0, Sun(20, 30))  # one light on every frame: it is moved on every frame
    assert session.job.other_keys[0].keys == ((1, Sun(20, 30)),)
    (view,) = session.view(1).shades
    frame = session.frame(1)
    both = build_shade(frame.drawing, session.job.light.at(1), (100, 75), other_keys=(Sun(20, 30),))
    assert outline(view.d).symmetric_difference(both.geometry).area < 0.03 * both.geometry.area
    with pytest.raises(InputError, match="1 further key lights, not a number 2"):
        session.set_other_key(1, 1, Sun(0, 30))


LIGHTS_OF_A_KEY_AND_A_FILL = "lights:\n  - sun: {azimuth: 135, elevation: 40}\n  - sun: {azimuth: 45, elevation: 35}\n"


def test_a_marking_ticked_casts_nothing_and_saves_as_the_command_lines_marking(tmp_path, run):
    """The head ticked as a marking painted on the neck: with cast shadows on, the neck is as
    without them; the saved job says ``marking: true`` on the head, and its output is
    ``svgshade shade --marking``'s, byte for byte. Unticked, the chin's shadow is back."""
    drawing, session = head_over_neck_clicked(tmp_path)
    neck = outline(session.view(1).shades[1].d)
    session.set_cast_shadows(True)
    session.set_marking("shade-1", True)
    assert outline(session.view(1).shades[1].d).symmetric_difference(neck).area < 1e-6
    done = session.save()
    saved = load_job(drawing.with_name("head.job.yaml"))
    assert [s.marking for s in saved.shades] == [True, False]
    cli = tmp_path / "cli.svg"
    code, _, err = run("shade", drawing, "--sun", "90,50", "--seed", "100,160", "--marking", "100,60",
                       "--cast-shadows", "-o", cli)  # fmt: skip
    assert code == 0, err
    # The command line names its --seed shades first: the neck is its shade-1, the head its shade-2.
    written, studio = (
        {p.get("data-name"): p.get("d") for p in parse_svg_bytes(path.read_bytes(), path).getroot().iter()
         if p.get("class") == "svgshade-shade"}
        for path in (cli, done.outputs[0])
    )  # fmt: skip
    assert (written["shade-1"], written["shade-2"]) == (studio["shade-2"], studio["shade-1"])
    session.set_marking("shade-1", False)
    assert outline(session.view(1).shades[1].d).difference(neck).area > 200.0  # the chin's shadow again
    session.add(1, "shadow", ((100.0, 60.0), (100.0, 160.0)))
    with pytest.raises(InputError, match="no marking"):
        session.set_marking("shadow-3", True)
