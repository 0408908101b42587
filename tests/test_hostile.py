"""Hostile input, second round (issue 13), one class of case at a time.

Every case must end in one plain line on stderr naming the file, exit 1 (never 70, the
code for a bug), no traceback, and nothing written or clobbered.
"""

from __future__ import annotations

import errno
import math
import os
import stat
import threading

import numpy as np
import pytest
from lxml import etree
from shapely.errors import GEOSException

import svgshade
import svgshade.io.render as render_module
from helpers import svg_text
from svgshade.errors import InputError
from svgshade.geometry import ink
from svgshade.io.render import RENDER_SECONDS, Renderer, render

DISC = '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="4"/>'
SHADE = ["--sun", "135,40", "--seed", "100,100"]


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture
def good(tmp_path):
    path = tmp_path / "good.svg"
    path.write_text(svg_text(DISC))
    return path


# --------------------------------------------------------------------------- files that aren't files


def test_a_fifo_is_refused_at_once_not_read_forever(tmp_path, run):
    fifo = tmp_path / "pipe.svg"
    os.mkfifo(fifo)
    writer_gone = threading.Timer(20, lambda: os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))  # unblocks a bad reader
    writer_gone.start()
    try:
        code, _, err = run("shade", fifo, "-o", tmp_path / "out.svg", *SHADE)
    finally:
        writer_gone.cancel()
    assert code == 1
    assert "pipe.svg" in one_line(err)
    assert "not a regular file (a FIFO)" in err
    assert not (tmp_path / "out.svg").exists()


def test_a_device_is_refused_not_read_until_memory_runs_out(tmp_path, run):
    code, _, err = run("shade", "/dev/zero", "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    assert "/dev/zero" in one_line(err)
    assert "a device" in err


def test_a_job_file_that_is_a_fifo_is_refused(tmp_path, run):
    fifo = tmp_path / "job.yaml"
    os.mkfifo(fifo)
    code, _, err = run("run", fifo)
    assert code == 1
    assert "not a regular file" in one_line(err)


def test_an_output_onto_a_fifo_or_socket_is_refused_and_left_as_it_was(tmp_path, run, good):
    fifo = tmp_path / "out.svg"
    os.mkfifo(fifo)
    code, _, err = run("shade", good, "-o", fifo, *SHADE)
    assert code == 1
    assert "a FIFO" in one_line(err)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_an_output_through_a_symlink_replaces_the_link_never_its_target(tmp_path, run, good):
    target = tmp_path / "elsewhere.txt"
    target.write_text("keep me")
    link = tmp_path / "out.svg"
    link.symlink_to(target)
    code, _, err = run("shade", good, "-o", link, *SHADE)
    assert code == 0, err
    assert target.read_text() == "keep me"
    assert not link.is_symlink()
    assert "svgshade-shading" in link.read_text()


# --------------------------------------------------------------------------- ordinary OS conditions


def test_a_symlink_loop_is_one_line(tmp_path, run):
    loop = tmp_path / "loop.svg"
    loop.symlink_to(loop)
    code, _, err = run("shade", loop, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    assert "loop.svg" in one_line(err)
    assert "symbolic links" in err


def test_a_name_too_long_fails_as_itself(tmp_path, run, good):
    name = "n" * 260 + ".svg"  # the final name is too long; a temporary name beside it is not
    code, _, err = run("shade", good, "-o", tmp_path / name, *SHADE)
    assert code == 1
    assert "File name too long" in one_line(err)


@pytest.mark.parametrize("number", [errno.ENOSPC, errno.EROFS, errno.EACCES])
def test_disk_full_or_a_read_only_folder_is_one_line_and_leaves_nothing(tmp_path, run, good, monkeypatch, number):
    # As root, permissions and a full disk cannot be made for real here; the rename fails as they would.
    def fail(*_args: object) -> None:
        raise OSError(number, os.strerror(number))

    monkeypatch.setattr(os, "replace", fail)
    code, _, err = run("shade", good, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    assert os.strerror(number) in one_line(err)
    assert "out.svg" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["good.svg"]


def test_an_output_that_is_a_folder_is_one_line(tmp_path, run, good):
    (tmp_path / "out.svg").mkdir()
    code, _, err = run("shade", good, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    assert "a folder" in one_line(err)


def frames_job(tmp_path, count=3):
    (tmp_path / "frames").mkdir(parents=True)
    for f in range(1, count + 1):
        (tmp_path / "frames" / f"f_{f}.svg").write_text(svg_text(DISC))
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: disc, seeds: [{frame: 1, at: [100, 100]}]}]\n"
    )
    return job


def test_a_job_whose_third_output_is_blocked_writes_none_of_them(tmp_path, run):
    job = frames_job(tmp_path)
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "f_3.svg").mkdir()  # blocked
    code, _, err = run("run", job)
    assert code == 1
    assert "f_3.svg" in one_line(err)
    assert [p.name for p in (tmp_path / "out").iterdir()] == ["f_3.svg"]


# --------------------------------------------------------------------------- permissions


def test_a_new_output_honours_the_umask(tmp_path, run, good):
    old = os.umask(0o077)
    try:
        code, _, err = run("shade", good, "-o", tmp_path / "out.svg", *SHADE)
    finally:
        os.umask(old)
    assert code == 0, err
    assert stat.S_IMODE(os.stat(tmp_path / "out.svg").st_mode) == 0o600


def test_a_replaced_output_keeps_its_mode(tmp_path, run, good):
    out = tmp_path / "out.svg"
    out.write_text("old")
    out.chmod(0o600)
    old = os.umask(0o022)
    try:
        code, _, err = run("shade", good, "-o", out, *SHADE)
    finally:
        os.umask(old)
    assert code == 0, err
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o600
    assert "svgshade-shading" in out.read_text()


# --------------------------------------------------------------------------- terminal injection


def test_a_file_name_cannot_forge_a_line_or_drive_the_terminal(tmp_path, run):
    evil = tmp_path / "a\nsvgshade: error: forged\x1b[2J.svg"
    evil.write_text("<svg")
    code, _, err = run("shade", evil, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    line = one_line(err)
    assert "\x1b" not in err
    assert "a\\nsvgshade: error: forged\\x1b[2J.svg" in line


def test_a_warning_naming_a_frame_is_one_printable_line(tmp_path, run):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "f_1.svg").write_text(svg_text(DISC))
    (tmp_path / "frames" / "f_2\x1b[31m\n.svg").write_text(svg_text(""))  # the disc is gone: lost
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: disc, seeds: [{frame: 1, at: [100, 100]}]}]\n"
    )
    code, out, err = run("run", job)
    assert code == 0, err
    assert "lost" in one_line(err)
    assert "\x1b" not in err + out
    assert "f_2\\x1b[31m\\n.svg" in err


# --------------------------------------------------------------------------- what outputs must not carry


def test_outputs_drop_the_doctype_instructions_and_xincludes_and_keep_comments(tmp_path, run):
    source = tmp_path / "in.svg"
    source.write_text(
        '<?xml version="1.0"?>\n<!-- made by hand -->\n<?xml-stylesheet href="http://example.invalid/x.css"?>\n'
        '<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n'
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xi="http://www.w3.org/2001/XInclude" width="200" height="200"'
        ' viewBox="0 0 200 200"><?app do-something?><xi:include href="file:///etc/passwd" parse="text"/>'
        f"{DISC}</svg>"
    )
    code, _, err = run("shade", source, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 0, err
    text = (tmp_path / "out.svg").read_text()
    for gone in ("DOCTYPE", "<?xml-stylesheet", "<?app", "xi:include", "/etc/passwd"):
        assert gone not in text
    assert "<!-- made by hand -->" in text
    assert "svgshade-shading" in text


# --------------------------------------------------------------------------- jobs that YAML allows


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("frames: a.svg\noutput: out\noutput: elsewhere\n", ["job.yaml:3:", "'output' is given twice", "line 2"]),
        ("frames: " + "[" * 3000 + "]" * 3000 + "\n", ["job.yaml", "nests deeper"]),
        ("frames: a.svg\noutput: out\nclose_gaps: " + "9" * 5000 + "\n", ["job.yaml:3:", "5000 characters"]),
        (
            "frames: a.svg\noutput: out\nlight: {sun: {azimuth: 1.0e+308, elevation: 10}}\n",
            ["job.yaml:3:", "light.sun.azimuth"],
        ),
        (
            "frames: a.svg\noutput: out\nlight: {point: [1.0e+300, 0, 10]}\n",
            ["job.yaml:3:", "light.point", "beyond"],
        ),
    ],
    ids=["duplicate-key", "deep", "digits", "azimuth", "point"],
)
def test_what_yaml_allows_and_a_job_never_means_is_refused_with_its_line(tmp_path, run, text, words):
    (tmp_path / "a.svg").write_text(svg_text(DISC))
    job = tmp_path / "job.yaml"
    job.write_text(text)
    code, _, err = run("run", job)
    assert code == 1
    line = err.strip().splitlines()[0]
    assert "Traceback" not in err
    for word in words:
        assert word in line


# --------------------------------------------------------------------------- jobs from strangers


def stranger_job(tmp_path, output="out", frames="frames/f_*.svg"):
    folder = tmp_path / "downloaded"
    (folder / "frames").mkdir(parents=True)
    (folder / "frames" / "f_1.svg").write_text(svg_text(DISC))
    job = folder / "job.yaml"
    job.write_text(
        f"frames: {frames}\noutput: {output}\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\n"
        "shades: [{name: disc, seeds: [{frame: 1, at: [100, 100]}]}]\n"
    )
    return job


def files_under(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.mark.parametrize("output", ["..", "../../elsewhere", "/tmp/svgshade-stranger-test"])
def test_a_job_writes_only_inside_its_own_folder(tmp_path, run, output):
    job = stranger_job(tmp_path, output)
    before = files_under(tmp_path)
    code, _, err = run("run", job)
    assert code == 1
    assert "job.yaml:2:" in one_line(err)
    assert "outside the job's folder" in err
    assert files_under(tmp_path) == before


def test_a_symlinked_output_folder_pointing_away_is_outside_too(tmp_path, run):
    job = stranger_job(tmp_path, "out")
    (tmp_path / "ssh").mkdir()
    (job.parent / "out").symlink_to(tmp_path / "ssh")
    code, _, err = run("run", job)
    assert code == 1
    assert "outside the job's folder" in one_line(err)
    assert list((tmp_path / "ssh").iterdir()) == []


def test_the_command_line_may_send_a_job_anywhere(tmp_path, run):
    job = stranger_job(tmp_path, "..")
    code, _, err = run("run", job, "-o", tmp_path / "chosen")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "chosen").iterdir()) == ["f_1.svg", "report.json"]


def test_a_job_never_writes_a_file_not_named_like_its_outputs(tmp_path, run):
    job = stranger_job(tmp_path, "out", frames="'[../keys/authorized_keys]'")
    (tmp_path / "keys").mkdir()
    (tmp_path / "keys" / "authorized_keys").write_text(svg_text(DISC))  # an SVG, named to land on a key file
    job.write_text(job.read_text().replace("frames: '[../keys/authorized_keys]'", "frames: [../keys/authorized_keys]"))
    code, _, err = run("run", job)
    assert code == 1
    assert "'authorized_keys'" in one_line(err)
    assert "*.svg" in err
    assert not (job.parent / "out").exists()


def test_frames_may_be_read_from_outside_the_jobs_folder(tmp_path, run):
    job = stranger_job(tmp_path, "out", frames="[../shared/f_1.svg]")
    (tmp_path / "shared").mkdir()
    (tmp_path / "shared" / "f_1.svg").write_text(svg_text(DISC))
    code, _, err = run("run", job)
    assert code == 0, err
    assert (job.parent / "out" / "f_1.svg").is_file()


# --------------------------------------------------------------------------- silent surprises


@pytest.mark.parametrize("radius", ["1e-320", "1e-200", "1e-12"])
def test_an_arc_with_radii_too_small_is_drawn_as_svg_says_not_refused(tmp_path, radius):
    """SVG scales radii too small to reach the end point up, keeping their ratio: a
    half circle on the chord from (40, 100) to (160, 100)."""
    path = tmp_path / "arc.svg"
    path.write_text(svg_text(f'<path d="M40,100 A{radius},{radius} 0 1 1 160,100 Z" fill="#ffe" stroke="#000"/>'))
    ring = svgshade.read_svg(path).shapes[0].subpaths[0]
    distance = np.hypot(ring[:, 0] - 100, ring[:, 1] - 100)
    on_arc = ring[:, 1] < 100 - 1e-9
    assert on_arc.sum() > 10
    assert np.allclose(distance[on_arc], 60, atol=0.1)


def test_a_drawing_at_a_tiny_scale_writes_the_shade_it_reports(tmp_path, run):
    source = tmp_path / "tiny.svg"
    source.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 2e-12 2e-12" width="200" height="200">'
        '<circle cx="1e-12" cy="1e-12" r="6e-13" fill="#ffe" stroke="#000" stroke-width="2e-14"/></svg>'
    )
    code, out, err = run("shade", source, "-o", tmp_path / "out.svg", "--sun", "135,40", "--seed", "1e-12,1e-12")
    assert code == 0, err
    assert "1 shade" in out
    written = svgshade.read_svg(tmp_path / "out.svg")
    shade = svgshade.build_shade(written, svgshade.Sun(135, 40), (1e-12, 1e-12))
    tree = etree.parse(str(tmp_path / "out.svg"))
    (path,) = tree.getroot().iter("{http://www.w3.org/2000/svg}path")
    assert len(path.get("d", "")) > 100
    assert path.get("d", "").count("0.000000000001") > 10  # coordinates kept, not rounded to zero
    assert shade.fraction > 0.1


# --------------------------------------------------------------------------- render


HANG = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="300" height="300"><filter id="f">'
    '<feTurbulence baseFrequency="0.01" numOctaves="1000000000"/></filter>'
    '<rect width="300" height="300" filter="url(#f)"/></svg>'
)


#: A filter that takes minutes however its octaves are clamped: 1,000 primitives of 24 each.
SLOW = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="300" height="300"><filter id="f">'
    + '<feTurbulence baseFrequency="0.01" numOctaves="24"/>' * 1000
    + '</filter><rect width="300" height="300" filter="url(#f)"/></svg>'
)


def test_a_billion_octaves_render_as_the_last_ones_that_can_show():
    """resvg would compute all 10^9 octaves (the whole time limit); render() clamps them to
    MAX_OCTAVES, which resvg itself, unclamped, draws exactly as it draws 40."""
    clamped = HANG.replace("1000000000", str(render_module.MAX_OCTAVES))
    forty = HANG.replace("1000000000", "40")
    assert np.array_equal(render(HANG.encode(), 120), render(clamped.encode(), 120))
    assert np.array_equal(render_module.RENDERER.render(forty.encode(), 120), render(clamped.encode(), 120))


def test_a_render_that_never_ends_is_killed_and_the_next_one_works():
    renderer = Renderer(seconds=0.25)
    try:
        with pytest.raises(InputError, match=r"took over 0\.25 s"):
            renderer.render(HANG.encode(), 300, "hang.svg")
        renderer.seconds = RENDER_SECONDS  # the next render starts a new child: the usual limit
        ok = renderer.render(svg_text(DISC).encode(), 50)
        assert ok.shape == (50, 50, 4)
    finally:
        renderer.stop()


def test_a_render_that_runs_out_of_memory_is_one_line_and_the_next_one_works():
    renderer = Renderer(memory=300 * 1024**2)
    try:
        with pytest.raises(InputError, match=r"stopped|out of memory"):
            renderer.render(svg_text(DISC).encode(), 8000)
        assert renderer.render(svg_text(DISC).encode(), 50).shape == (50, 50, 4)
    finally:
        renderer.stop()


def test_a_very_tall_canvas_is_refused_before_rendering(tmp_path, run):
    tall = tmp_path / "tall.svg"
    tall.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="1" height="100000"><rect width="1" height="9"/></svg>'
    )
    code, _, err = run("render", tall, "--png", "-o", tmp_path / "png", "--width", "8192")
    assert code == 1
    assert "tall.svg" in one_line(err)
    assert "pixels, over 64,000,000" in err
    assert not (tmp_path / "png").exists() or not list((tmp_path / "png").iterdir())


def test_a_hung_render_from_the_command_line_is_one_line(tmp_path, run, monkeypatch):
    monkeypatch.setattr(render_module.RENDERER, "seconds", 0.25)
    hang = tmp_path / "hang.svg"
    hang.write_text(SLOW)
    code, _, err = run("render", hang, "--sheet", tmp_path / "sheet.png")
    assert code == 1
    assert "hang.svg" in one_line(err)
    assert "took over 0.25 s" in err


def test_gif_never_overwrites_an_input(tmp_path, run, good):
    frame = tmp_path / "frame.gif"  # an input that happens to be named like the animation
    frame.write_text(svg_text(DISC))
    code, _, err = run("render", frame, "--gif", frame)
    assert code == 1
    assert "overwrite an input" in one_line(err)
    assert frame.read_text() == svg_text(DISC)


# --------------------------------------------------------------------------- bombs past the first guard


def clone_bomb(levels: int, fan: int, prefix: str) -> str:
    """``levels`` of groups, each cloning the one below ``fan`` times through hrefs that
    begin with ``prefix`` (svgelements drops the first character, whatever it is)."""
    parts = ['<defs><path id="l0" d="' + " ".join(f"L{i},{i % 7}" for i in range(100)).replace("L", "M", 1) + '"/>']
    for level in range(1, levels + 1):
        uses = "".join(f'<use href="{prefix}l{level - 1}"/>' for _ in range(fan))
        parts.append(f'<g id="l{level}">{uses}</g>')
    parts.append(f'</defs><use href="{prefix}l{levels}"/>')
    return svg_text(DISC + "".join(parts))


BOMBS = {
    # name: (SVG text, the limit that refuses it)
    "href-without-hash": (lambda: clone_bomb(8, 10, "x"), "points"),
    "href-deeper-than-32": (lambda: clone_bomb(40, 2, "#"), "points"),
    "data-uri-cloned": (
        lambda: svg_text(
            DISC + '<defs><image id="im" width="1" height="1" href="data:image/png;base64,' + "A" * 1_000_000 + '"/>'
            "</defs>" + '<use href="#im"/>' * 100
        ),
        "data_bytes",
    ),
    "many-empty-groups": (lambda: svg_text(DISC + "<g></g>" * 300_000), "elements"),
    "many-circles": (lambda: svg_text(DISC + '<circle cx="5" cy="5" r="1"/>' * 60_000), "shapes"),
    "one-huge-self-crossing-path": (
        lambda: svg_text(
            # 600,000 vertices: the same 200 again and again (i * 37 and i * 91 repeat every 200 modulo 200)
            DISC
            + '<path d="M0,0 '
            + " ".join([" ".join(f"L{(i * 37) % 200},{(i * 91) % 200}" for i in range(200))] * 3000)
            + '"/>'
        ),
        "shape_points",
    ),
    "css-rules": (lambda: svg_text("<style>" + ".a{fill:red}" * 20_000 + "</style>" + DISC), "css_rules"),
    "marks": (
        lambda: svg_text(
            DISC
            + '<g inkscape:groupmode="layer" inkscape:label="svgshade">'
            + '<circle cx="100" cy="100" r="2"/>' * 1_500
            + "</g>"
        ),
        "marks",
    ),
}


@pytest.mark.parametrize("name", list(BOMBS))
def test_a_bomb_is_refused_at_once_with_its_figure_and_limit(tmp_path, run, name, monkeypatch):
    """At once: from the raw tree's cost, before svgelements draws a single shape of it (the
    clicks of the svgshade layer are counted as they are read, :mod:`svgshade.io.budget`);
    never after any area of it is looked for."""
    import svgelements

    from svgshade.geometry.areas import InkMap

    text, limit = BOMBS[name]
    bomb = tmp_path / "bomb.svg"
    bomb.write_text(text())

    def reached(*args, **kwargs):
        raise AssertionError("the bomb was read on")

    monkeypatch.setattr(InkMap, "build", reached)
    if limit != "marks":
        monkeypatch.setattr(svgelements.SVG, "parse", reached)
    code, _, err = run("areas", bomb, "--max-bytes", str(200_000_000))
    assert code == 1
    line = one_line(err)
    assert "bomb.svg" in line
    assert "too complex" in line
    assert f"--limit {limit}=N" in line


def test_too_many_elements_are_refused_on_their_count_before_any_is_costed(tmp_path, run, monkeypatch):
    """Elements, or drawn shapes, as written over the limit are refused on their count alone:
    no subtree is costed (in Python, element by element) and no attribute is read for NaNs."""
    from svgshade.io import budget, reader

    def reached(*args, **kwargs):
        raise AssertionError("the tree was read on")

    monkeypatch.setattr(budget._Costing, "of", reached)
    monkeypatch.setattr(reader, "_check_numbers", reached)
    bomb = tmp_path / "bomb.svg"
    bomb.write_text(svg_text(DISC + "<g></g>" * 300))
    code, _, err = run("areas", bomb, "--limit", "elements=250")
    assert code == 1
    assert "302 elements, over the limit of 250" in one_line(err)
    # So are drawn shapes as written (in any namespace or none), before each is costed.
    bomb.write_text(svg_text(DISC + '<circle r="1"/><svg:rect xmlns:svg="http://www.w3.org/2000/svg"/>' * 150))
    code, _, err = run("areas", bomb, "--limit", "shapes=250")
    assert code == 1
    assert "301 shapes, over the limit of 250" in one_line(err)


def test_three_thousand_layer_frames_are_refused_before_any_is_read(tmp_path, run, monkeypatch):
    layers = "".join(f'<g inkscape:groupmode="layer" inkscape:label="f{i}">{DISC}</g>' for i in range(3000))
    (tmp_path / "anim.svg").write_text(svg_text(layers))
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: {layers: anim.svg}\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: disc, seeds: [{frame: 1, at: [100, 100]}]}]\n"
    )
    import svgshade.animation.frames

    def read(*args, **kwargs):
        raise AssertionError("a frame was read")

    monkeypatch.setattr(svgshade.animation.frames, "drawing_from_tree", read)
    monkeypatch.setattr(svgshade.animation.frames, "isolate_frame", read)
    code, _, err = run("run", job)
    assert code == 1
    assert "3,000 frame layers" in one_line(err)
    assert "--limit frames=N" in err


def test_a_limit_can_be_raised_from_the_command_line(tmp_path, run):
    bomb = tmp_path / "rules.svg"
    bomb.write_text(svg_text("<style>" + ".a{fill:red}" * 12_000 + "</style>" + DISC))
    assert run("areas", bomb)[0] == 1
    code, out, err = run("areas", bomb, "--limit", "css_rules=20000")
    assert code == 0, err
    assert "1 area" in out
    code, _, err = run("areas", bomb, "--limit", "nonsense=3")
    assert code == 1
    assert "no limit named 'nonsense'" in one_line(err)


def test_geos_failing_on_a_shape_leaves_it_out_with_a_warning_naming_the_file_line_and_shape(
    tmp_path, run, good, monkeypatch
):
    """GEOS failing on a shape even after every repair (here, on every shape) does not refuse
    the drawing: the shape is left out, with one warning line naming the file, the line and
    the shape; the click, now on bare canvas, is refused in its own line."""

    def fail(*_args: object) -> None:
        raise GEOSException("std::bad_alloc")

    monkeypatch.setattr(ink, "_even_odd", fail)
    code, _, err = run("shade", good, "-o", tmp_path / "out.svg", *SHADE)
    assert code == 1
    warning, refusal = err.strip().splitlines()
    assert "Traceback" not in err
    assert warning.startswith(f"svgshade: warning: {good}: <circle> (line ")
    assert "<circle>" in warning
    assert "too complex to compute (std::bad_alloc); it is left out" in warning
    assert "good.svg" in refusal
    assert "not inside a closed area" in refusal


LEFT_OUT = (
    '<rect x="0" y="0" width="200" height="200" fill="#acd"/>\n'
    '<rect x="30" y="30" width="140" height="140" fill="#fc9" stroke="#000" stroke-width="2" clip-path="url(#c)"/>\n'
    '<circle cx="100" cy="100" r="40" fill="#6a4" stroke="#000" stroke-width="2"/>\n'
    '<clipPath id="c"><rect x="20" y="20" width="160" height="160"/></clipPath>'
)


def clip_fails(monkeypatch) -> None:
    """GEOS failing on the clipped square's clip alone, however it is repaired."""

    clip_region = ink.clip_region

    def fail(shape, tolerance):
        if shape.clips:
            raise GEOSException("TopologyException: unable to assign free hole to a shell")
        return clip_region(shape, tolerance)

    monkeypatch.setattr(ink, "clip_region", fail)


def test_a_shape_geos_cannot_compute_is_left_out_and_the_rest_is_shaded(tmp_path, run, monkeypatch):
    drawing = tmp_path / "clipped.svg"
    drawing.write_text(svg_text(LEFT_OUT))
    clip_fails(monkeypatch)
    out = tmp_path / "out.svg"
    code, stdout, err = run("shade", drawing, "-o", out, "--sun", "135,40", "--seed", "100,100")
    assert code == 0, err
    assert "wrote" in stdout
    assert out.exists()
    line = one_line(err)
    assert line.startswith(f"svgshade: warning: {drawing}: <rect> (line 2)")
    assert "free hole" in line
    assert "it is left out" in line
    shade = svgshade.build_shade(svgshade.read_svg(out), svgshade.Sun(135, 40), (100, 100))
    assert shade.area.outline.area == pytest.approx(math.pi * 39**2, rel=0.02)  # the disc, the square or not


def test_the_areas_command_warns_of_a_shape_left_out_and_lists_the_rest(tmp_path, run, monkeypatch):
    drawing = tmp_path / "clipped.svg"
    drawing.write_text(svg_text(LEFT_OUT))
    clip_fails(monkeypatch)
    code, stdout, err = run("areas", drawing)
    assert code == 0, err
    assert "free hole" in one_line(err)
    assert "area" in stdout.splitlines()[0]
    monkeypatch.undo()
    code, stdout_whole, err = run("areas", drawing)
    assert code == 0
    assert err == ""
    assert stdout_whole != stdout  # the square, left out, bounds the disc's surround no more


def test_an_output_folder_that_is_a_file_is_one_line(tmp_path, run, good):
    (tmp_path / "pngs").write_text("a file")
    code, _, err = run("render", good, "--png", "-o", tmp_path / "pngs")
    assert code == 1
    assert "pngs" in one_line(err)
    assert "is a file, not a folder" in err
    job = frames_job(tmp_path / "job")
    (job.parent / "out").write_text("a file")
    code, _, err = run("run", job)
    assert code == 1
    assert "is a file, not a folder" in one_line(err)
