"""Animation jobs (section 5): job files, keyframes, frames, drawn clicks, propagation, report."""

import dataclasses
import json
import math
import re
import shutil
from pathlib import Path

import pytest
from lxml import etree

import svgshade
from helpers import FIXTURES, assert_a_crescent_under_its_details, built, corpus, eq1_fraction
from svgshade.animation.animate import run_job
from svgshade.animation.job import LightTrack, load_job
from svgshade.errors import InputError

BUNDLED_BOUNCE = Path(svgshade.__file__).parent / "data" / "bounce"


def ball_svg(cx, cy, rx, ry):
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" width="200" height="260" viewBox="0 0 200 260">'
        + (
            f'<ellipse cx="{cx}" cy="{cy}" rx="{rx}" ry="{ry}" fill="#e85d4a" stroke="#222" stroke-width="2.5"/>'
            if rx
            else ""
        )
        + '<path d="M20,250 H180" stroke="#222" stroke-width="2"/></svg>'
    )


def write_job(folder: Path, text: str) -> Path:
    path = folder / "job.yaml"
    path.write_text(text)
    return path


def test_bouncing_ball_every_frame_matches_eq1(tmp_path):
    """A ball squashes and stretches over 12 frames while a sun sinks from elevation 60 to 20;
    one click on frame 1 shades every frame, each within 4% of Eq. 1 for its ellipse and light."""
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    job = load_job(tmp_path / "bounce" / "job.yaml")
    result = run_job(job)
    assert len(result.frames) == 12
    assert not result.lost
    statuses = [f.shades[0].status for f in result.frames]
    assert statuses == ["seeded"] + ["propagated"] * 11
    for frame in result.frames:
        ellipse = etree.parse(str(frame.frame.source)).getroot()[0]
        rx, ry = float(ellipse.get("rx", "")), float(ellipse.get("ry", ""))
        elevation = 60 + (20 - 60) * (frame.frame.number - 1) / 11
        shade = built(frame.shades[0])
        inner = math.pi * (rx - 1.25) * (ry - 1.25)  # inside the 2.5-wide stroke
        assert shade.geometry.area / inner == pytest.approx(eq1_fraction(elevation), rel=0.04), frame.frame.number
    report = json.loads(result.report.read_text())
    assert [f["frame"] for f in report["frames"]] == list(range(1, 13))
    row = report["frames"][3]["shades"][0]
    assert row["name"] == "ball"
    assert row["status"] == "propagated"
    assert len(row["seed"]) == 2
    assert row["similarity"] >= 0
    assert row["points"] > 10
    assert report["frames"][0]["output"] == "out/ball_01.svg"


def test_propagated_seeds_pasted_back_give_the_same_shades(tmp_path):
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    first = run_job(load_job(tmp_path / "bounce" / "job.yaml"))
    rows = json.loads(first.report.read_text())["frames"]
    seeds = "\n".join(f"      - {{frame: {r['frame']}, at: {r['shades'][0]['seed']}}}" for r in rows)
    pinned = (tmp_path / "bounce" / "job.yaml").read_text().split("    seeds:")[0] + "    seeds:\n" + seeds + "\n"
    pinned = pinned.replace("output: out", "output: pinned")
    again = run_job(load_job(write_job(tmp_path / "bounce", pinned)))
    for a, b in zip(first.frames, again.frames, strict=True):
        assert b.shades[0].status == "seeded"
        assert built(a.shades[0]).geometry.symmetric_difference(built(b.shades[0]).geometry).area < 1e-6


def test_an_object_that_vanishes_is_lost_then_restarted(tmp_path, run):
    frames = tmp_path / "frames"
    frames.mkdir()
    for f in range(1, 9):
        present = f not in (4, 5)
        (frames / f"f_{f}.svg").write_text(ball_svg(100, 60 + 8 * f, 40 if present else 0, 40))
    job = write_job(
        tmp_path,
        "frames: frames/f_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - name: ball\n    seeds: [{frame: 1, at: [100, 70]}, {frame: 7, at: [100, 116]}]\n",
    )
    code, _out, err = run("run", job)
    assert code == 0, err
    assert "shade 'ball', frame 4" in err
    assert "lost" in err
    assert "Traceback" not in err
    rows = json.loads((tmp_path / "out" / "report.json").read_text())["frames"]
    assert [r["shades"][0]["status"] for r in rows] == [
        "seeded",
        "propagated",
        "propagated",
        "lost",
        "lost",
        "lost",
        "seeded",
        "propagated",
    ]
    assert 'class="svgshade-shade"' not in (tmp_path / "out" / "f_5.svg").read_text()
    code, _, err = run("run", job, "--strict")
    assert code == 3
    code, _, err = run("run", job, "--quiet")
    assert code == 0
    assert err == ""


def test_kenney_walk_cycle_from_one_click(tmp_path):
    """The Kenney frames as a walk cycle: the head and helmet carried from one click on frame 1
    by the paper's test. The legs change pose between these key drawings: the paper's test
    rejects them, and area correspondence carries them."""
    order = ["walk_a", "walk_b", "walk_a", "walk_b"]
    for i, name in enumerate(order, start=1):
        shutil.copy(corpus(f"kenney-platformer/character_beige_{name}.svg"), tmp_path / f"walk_{i}.svg")
    job = write_job(
        tmp_path,
        "frames: walk_*.svg\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\nshades:\n"
        "  - {name: head, seeds: [{frame: 1, at: [66, 59]}]}\n"
        "  - {name: helmet, seeds: [{frame: 1, at: [48, 65]}]}\n"
        "  - {name: leg, seeds: [{frame: 1, at: [80, 110]}]}\n",
    )
    lost: list[str] = []
    result = run_job(load_job(job), warn=lost.append)
    by_name = {name: [f.shades[i].status for f in result.frames] for i, name in enumerate(["head", "helmet", "leg"])}
    assert by_name["head"] == ["seeded", "propagated", "propagated", "propagated"]
    assert by_name["helmet"] == ["seeded", "propagated", "propagated", "propagated"]
    methods = {name: [f.shades[i].row.method for f in result.frames] for i, name in ((0, "head"), (2, "leg"))}
    assert methods["head"][1:] == ["paper"] * 3
    assert by_name["leg"][1:] == ["propagated"] * 3
    assert methods["leg"][1:] == ["matched"] * 3
    assert lost == []
    for frame in result.frames:
        # The click lies in the gloss painted over the head (a white veil at 0.2): the gloss
        # bounds the area, not the form, so the shade is the head's crescent where it shows.
        head = built(frame.shades[0])
        assert isinstance(head, svgshade.Shade)
        assert head.geometry.area > 0
        assert_a_crescent_under_its_details(head)
        assert head.geometry.difference(head.area.polygon).area < 1e-9


LAYERED = """<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
  width="200" height="200" viewBox="0 0 200 200">
  <g inkscape:groupmode="layer" inkscape:label="anim">
    {frames}
  </g>
</svg>"""


def layered_file(tmp_path, count=5, hidden=(2, 3, 4, 5)):
    frames = []
    for f in range(1, count + 1):
        style = ' style="display:none"' if f in hidden else ""
        marks = (
            '<g inkscape:groupmode="layer" inkscape:label="svgshade"><circle id="ball" cx="100" '
            'cy="80" r="3" fill="#f0f"/></g>'
            if f == 1
            else ""
        )
        frames.append(
            f'<g inkscape:groupmode="layer" inkscape:label="frame {f}" id="frame{f}"{style}>'
            f'<circle cx="{90 + 4 * f}" cy="100" r="50" fill="#9cf" stroke="#000" stroke-width="2"/>{marks}</g>'
        )
    path = tmp_path / "anim.svg"
    path.write_text(LAYERED.format(frames="\n    ".join(frames)))
    return path


def test_layer_frames_with_clicks_drawn_in_an_svgshade_layer(tmp_path, run):
    layered_file(tmp_path)
    job = write_job(tmp_path, "frames: {layers: anim.svg}\noutput: out\nlight: {sun: {azimuth: 0, elevation: 45}}\n")
    code, _out, err = run("run", job)
    assert code == 0, err
    result = (tmp_path / "out" / "anim.svg").read_text()
    tree = etree.fromstring(result.encode())
    ns = {"svg": "http://www.w3.org/2000/svg", "inkscape": "http://www.inkscape.org/namespaces/inkscape"}
    for f in range(1, 6):
        layer = tree.xpath(f"//svg:g[@id='frame{f}']", namespaces=ns)[0]
        shading = layer.xpath("svg:g[@inkscape:label='Shading']", namespaces=ns)
        assert len(shading) == 1
        assert shading[0].get("id") == f"svgshade-shading-{f}"
        (path,) = shading[0].xpath("svg:path", namespaces=ns)
        assert path.get("class") == "svgshade-shade"
        assert path.get("data-name") == "ball"
    assert 'inkscape:label="svgshade"' not in result  # the clicks layer is dropped
    assert tree.xpath("//svg:g[@id='frame3']", namespaces=ns)[0].get("style") == "display:none"  # hidden stays hidden
    rows = json.loads((tmp_path / "out" / "report.json").read_text())["frames"]
    assert [r["shades"][0]["status"] for r in rows] == ["seeded"] + ["propagated"] * 4
    assert rows[2]["source"] == "anim.svg#frame 3"


def test_shade_command_takes_clicks_from_the_drawing(tmp_path, run):
    src = tmp_path / "d.svg"
    src.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" '
        'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" viewBox="0 0 200 200">'
        '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
        '<g inkscape:groupmode="layer" inkscape:label="svgshade"><circle inkscape:label="belly" '
        'cx="100" cy="100" r="2"/></g></svg>'
    )
    code, _out, err = run("shade", src, "-o", tmp_path / "o.svg", "--sun", "0,40")
    assert code == 0, err
    text = (tmp_path / "o.svg").read_text()
    assert 'data-name="belly"' in text
    assert 'inkscape:label="svgshade"' not in text


def test_light_keyframes_interpolate_and_hold():
    track = LightTrack(
        (
            (1, svgshade.Sun(100, 60)),
            (5, svgshade.Sun(140, 20)),
            (9, svgshade.PointLight(0, 0, 100)),
            (13, svgshade.PointLight(100, 40, 300)),
        )
    )
    assert track.at(1) == svgshade.Sun(100, 60)
    assert track.at(3) == svgshade.Sun(120, 40)  # halfway, by azimuth and elevation
    assert track.at(7) == svgshade.Sun(140, 20)  # a kind switch holds the earlier light
    assert track.at(11) == svgshade.PointLight(50, 20, 200)  # by position
    assert track.at(20) == svgshade.PointLight(100, 40, 300)  # after the last it holds
    assert LightTrack(((4, svgshade.Sun(1, 2)),)).at(1) == svgshade.Sun(1, 2)  # before the first too


GOOD_JOB = """frames: frames/ball_*.svg
output: out
light:
  keyframes:
    - {frame: 1, sun: {azimuth: 135, elevation: 60}}
    - {frame: 12, sun: {azimuth: 135, elevation: 20}}
shades:
  - name: ball
    seeds:
      - {frame: 1, at: [100, 75]}
"""

LIGHT_OF_GOOD_JOB = GOOD_JOB[GOOD_JOB.index("light:") : GOOD_JOB.index("shades:")]

RIM_A_POINT = "lights:\n  - sun: {azimuth: 45, elevation: 30}\n  - role: rim\n    point: [1, 2, 3]\n"

JOB_ERRORS = [
    (
        GOOD_JOB.replace("      - {frame: 1, at: [100, 75]}", "      - {frame: 1, at: [100]}"),
        ["job.yaml:10: shades[0].seeds[0].at: expected two numbers"],
    ),
    (GOOD_JOB + "    colour: red\n", ["job.yaml:11: shades[0].colour: unknown key"]),
    (GOOD_JOB + "speed: 3\n", ["job.yaml:11: speed: unknown key"]),
    (GOOD_JOB.replace("elevation: 60}", "elevation: high}"), ["job.yaml:5: light.keyframes[0].sun.elevation:"]),
    (GOOD_JOB.replace("frames/ball_*.svg", "nothing/*.svg"), ["job.yaml:1: frames: no files match 'nothing/*.svg'"]),
    (
        GOOD_JOB.replace("frames/ball_*.svg", "[frames/ball_01.svg, frames/missing.svg]"),
        ["job.yaml:1: frames: no such file 'frames/missing.svg'"],
    ),
    (
        GOOD_JOB.replace("{frame: 1, at: [100, 75]}", "{frame: 40, at: [100, 75]}"),
        ["job.yaml:10: shades 'ball': a click for frame 40, but there are 12 frames"],
    ),
    (
        GOOD_JOB.replace("{frame: 1, at: [100, 75]}", "{frame: 1, at: [5, 5]}"),
        ["job.yaml:10: shade 'ball', frame 1", "not inside a closed area"],
    ),
    (GOOD_JOB.replace("light:", "lamp:"), ["job.yaml:3: lamp: unknown key"]),
    (
        GOOD_JOB.replace("light:\n  keyframes:\n", "keyframes:\n"),
        ["job.yaml:3: keyframes: unknown key"],
    ),
    (
        GOOD_JOB.replace(LIGHT_OF_GOOD_JOB, "lights:\n  - role: rim\n    sun: {azimuth: 135, elevation: -30}\n"),
        ["job.yaml:3: lights: needs a key light (role: key, the default)"],
    ),
    (
        GOOD_JOB.replace(LIGHT_OF_GOOD_JOB, RIM_A_POINT),
        ["job.yaml:5: lights[1]: a rim light is one sun"],
    ),
    (
        GOOD_JOB.replace("light:", "lights:\n  - sun: {azimuth: 45, elevation: 30}\nlight:"),
        ["give the light as 'light:' or as 'lights:', one of them"],
    ),
    (GOOD_JOB.replace("  - name: ball", "  - name: [ball"), ["job.yaml:", "malformed YAML"]),
    ("- just\n- a list\n", ["job.yaml:1: a job is a mapping"]),
    (
        GOOD_JOB.replace("opacity", "x") + "    opacity: 2\n",
        ["job.yaml:11: shades[0].opacity: Input should be less than or equal to 1"],
    ),
    (  # a number YAML 1.1 would read as text, so the message would be "expected two numbers"
        GOOD_JOB.replace("sun: {azimuth: 135, elevation: 20}", "point: [1.7e308, 0, 100]"),
        ["job.yaml:6: light.keyframes[1].point: a coordinate beyond"],
    ),
]


def test_numbers_in_a_job_are_read_as_yaml_1_2_reads_them(tmp_path):
    """``1e1`` and ``6.0e-1`` are numbers (YAML 1.1, PyYAML's, reads them as text)."""
    shutil.copytree(BUNDLED_BOUNCE / "frames", tmp_path / "frames")
    text = GOOD_JOB.replace("elevation: 20}", "elevation: 2e1}").replace("at: [100, 75]", "at: [1e2, 7.5e+1]")
    job = load_job(write_job(tmp_path, text + "    opacity: 6e-1\n"))
    assert job.light.at(12) == svgshade.Sun(135.0, 20.0)
    assert job.shades[0].paint.opacity == 0.6
    assert job.shades[0].clicks == {1: (100.0, 75.0)}


@pytest.mark.parametrize(("text", "words"), JOB_ERRORS, ids=[str(i) for i in range(len(JOB_ERRORS))])
def test_job_errors_name_file_line_and_key_and_write_nothing(tmp_path, run, text, words):
    shutil.copytree(BUNDLED_BOUNCE / "frames", tmp_path / "frames")
    job = write_job(tmp_path, text)
    code, _out, err = run("run", job)
    assert code == 1, err
    assert "Traceback" not in err
    for word in words:
        assert word in err.replace(str(tmp_path) + "/", ""), err
    assert all(line.startswith("svgshade: error: ") for line in err.strip().splitlines())
    assert not (tmp_path / "out").exists()


def test_an_unreadable_frame_stops_the_run_before_anything_is_written(tmp_path, run):
    shutil.copytree(BUNDLED_BOUNCE / "frames", tmp_path / "frames")
    (tmp_path / "frames" / "ball_07.svg").write_text("<svg><broken")
    code, _, err = run("run", write_job(tmp_path, GOOD_JOB))
    assert code == 1
    assert "ball_07.svg:1:" in err
    assert "malformed XML" in err
    assert not (tmp_path / "out").exists()


def test_output_folder_equal_to_input_folder_is_refused(tmp_path, run):
    shutil.copytree(BUNDLED_BOUNCE / "frames", tmp_path / "frames")
    code, _, err = run("run", write_job(tmp_path, GOOD_JOB.replace("output: out", "output: frames")))
    assert code == 1
    assert "overwrite" in err


@pytest.mark.process
def test_progress_bar_on_a_terminal_only(tmp_path):
    """On a terminal the run shows a progress bar; piped, it prints none."""
    import os
    import pty
    import subprocess
    import sys

    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    exe = Path(sys.executable).with_name("svgshade")
    main, child = pty.openpty()
    proc = subprocess.Popen(
        [exe, "run", tmp_path / "bounce" / "job.yaml"],
        stdout=subprocess.PIPE,
        stderr=child,
        env={**os.environ, "COLUMNS": "100"},
    )
    os.close(child)
    seen = b""
    while True:
        try:
            chunk = os.read(main, 4096)
        except OSError:
            break
        if not chunk:
            break
        seen += chunk
    proc.wait(timeout=60)
    os.close(main)
    assert proc.returncode == 0
    assert b"shading" in seen
    assert b"frames" in seen
    piped = subprocess.run([exe, "run", tmp_path / "bounce" / "job.yaml"], capture_output=True, check=True)
    assert b"shading" not in piped.stderr


@pytest.mark.parametrize("name", ["inkscape-layers-svgfirst.svg", "inkscape-layers-defaultfirst.svg"])
def test_inkscape_layer_frames_with_or_without_the_svg_prefix(tmp_path, name):
    """Inkscape 0.48-0.92 declare xmlns:svg before xmlns: a frame layer found again by a
    getpath() string then named an svg: prefix that xpath() could not resolve (a crash)."""
    shutil.copy(FIXTURES / "inkscape" / name, tmp_path / name)
    job = tmp_path / "job.yaml"
    job.write_text(
        f"frames: {{layers: {name}}}\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 40}}}}\n"
        "shades: [{name: ball, seeds: [{frame: 1, at: [50, 50]}]}]\n"
    )
    result = run_job(load_job(job))
    assert [f.shades[0].status for f in result.frames] == ["seeded", "propagated"]
    out = etree.parse(str(tmp_path / "out" / name)).getroot()
    for number, layer_id in ((1, "layer1"), (2, "layer2")):
        frame = out.find(f'.//{{http://www.w3.org/2000/svg}}g[@id="{layer_id}"]')
        assert frame is not None
        assert frame.find(f'{{http://www.w3.org/2000/svg}}g[@id="svgshade-shading-{number}"]') is not None


# --------------------------------------------------------------------------- job_text


def _same_job(a, b):
    """Equal as jobs: everything but where the file was and the line each click was on."""
    import dataclasses

    def plain(job):
        return dataclasses.replace(job, source=Path("job.yaml"))

    return plain(a) == plain(b)


@pytest.mark.parametrize(
    "text",
    [
        # the bundled job: a glob, keyframes, a coloured shade
        None,
        # frame files listed, a point light, a concave shade clicked by area and by id,
        # a shadow, every optional key
        """frames: [a.svg, b.svg]
output: out/shaded
light: {point: [10.5, -20, 300]}
shades:
  - {name: cheek, seeds: [{frame: 1, at: area:2}, {frame: 2, at: "id:face"}], concave: true, walk: true,
     layers: [Ink], opacity: 0.25}
shadows:
  - {name: nose, drags: [{frame: 1, from: [1, 2], to: [3.25, 4]}], color: "#102030"}
invisible_layer: hidden lines
close_gaps: 1.5
review_below: 0.7
""",
        """frames: {layers: a.svg}
output: out
light: {sun: {azimuth: -45.5, elevation: 10}}
shades: [{name: s, seeds: [{at: [5, 5]}]}]
""",
    ],
)
def test_job_text_is_read_back_as_the_same_job(tmp_path, text):
    from svgshade.animation.job import job_text

    if text is None:
        bundled = Path(__file__).resolve().parent.parent / "svgshade" / "data" / "bounce"
        shutil.copytree(bundled, tmp_path, dirs_exist_ok=True)
    else:
        for name in ("a.svg", "b.svg"):
            (tmp_path / name).write_text('<svg xmlns="http://www.w3.org/2000/svg"/>')
        (tmp_path / "job.yaml").write_text(text)
    job = load_job(tmp_path / "job.yaml")
    (tmp_path / "again.yaml").write_text(job_text(job, comment="written back\nby the test"))
    again = load_job(tmp_path / "again.yaml")
    assert _same_job(job, again)
    assert (tmp_path / "again.yaml").read_text().startswith("# written back\n# by the test\n")
    if text is None:
        assert "frames: frames/ball_*.svg" in (tmp_path / "again.yaml").read_text()  # the glob, kept


HOSTILE_REPORTS = {
    "wrong types": '{"frames": [{"frame": "one", "source": 3, "output": [], "shades": {}}]}',
    "deep nesting": "[" * 20_000 + "]" * 20_000,
    "NaN confidence": None,  # the run's own report, its confidences made NaN
    "confidence over 1": None,
    "not JSON": "\x00\x01garbage",
}


@pytest.mark.parametrize("case", list(HOSTILE_REPORTS))
def test_a_stale_or_hostile_report_is_ignored_with_a_warning_never_trusted(tmp_path, run, case):
    """``out/report.json`` is input from whoever wrote there: validated as strictly as a job,
    and one that fails is ignored with one warning; the run tracks anew and writes a valid
    report (no NaN, confidences in [0, 1])."""
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    job = tmp_path / "bounce" / "job.yaml"
    assert run("run", job, "--quiet")[0] == 0
    report = tmp_path / "bounce" / "out" / "report.json"
    text = HOSTILE_REPORTS[case]
    if text is None:
        value = "NaN" if case == "NaN confidence" else "7.5"
        text = re.sub(r'"confidence": [0-9.]+', f'"confidence": {value}', report.read_text())
    report.write_text(text)
    code, _, err = run("run", job)
    assert code == 0, err
    warnings = [line for line in err.splitlines() if "cannot read this report" in line]
    assert len(warnings) == 1, err
    assert "ignored" in warnings[0]
    written = json.loads(report.read_text(), parse_constant=lambda name: pytest.fail(f"{name} in the report"))
    confidences = [r["confidence"] for f in written["frames"] for r in f["shades"] if r["confidence"] is not None]
    assert confidences
    assert all(0 <= c <= 1 for c in confidences)


@pytest.mark.parametrize(
    ("count", "says"),
    [
        (1001, "the job is too long: 1,001 frames, over the limit of 1,000 (raise it with --limit frames=N)"),
        (2, "two frames have the same file name"),
    ],
)
def test_too_many_or_colliding_frames_are_refused_before_any_is_read(tmp_path, run, count, says):
    """The frame is malformed: had it been read first, that would be the error."""
    (tmp_path / "f.svg").write_text("<svg><broken")
    text = GOOD_JOB.replace("frames/ball_*.svg", "[" + ", ".join(["f.svg"] * count) + "]")
    code, _, err = run("run", write_job(tmp_path, text))
    assert code == 1
    assert says in err
    assert "malformed" not in err


def test_a_shade_is_declared_once_for_the_file_and_the_run(tmp_path):
    """The job file's ``shades:`` entries are the run's shades themselves (one pydantic
    declaration, read and written): ``walk: true`` reads as ``construction: walk``, a
    contradiction is one line naming the entry, and a shade made in code writes the same text
    as one read from a file."""
    from svgshade.animation.job import ShadeJob, job_text
    from svgshade.paint import SHADE_PAINT

    (tmp_path / "a.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg"/>')
    head = "frames: [a.svg]\noutput: out\nlight: {sun: {azimuth: 0, elevation: 40}}\nshades:\n"
    job = load_job(write_job(tmp_path, head + "  - {name: s, walk: true, concave: false, seeds: [{at: area:2}]}\n"))
    (shade,) = job.shades
    assert type(shade) is ShadeJob
    assert shade.construction == "walk"
    assert shade.clicks == {1: 2}
    made = ShadeJob.of("s", {1: 2}, SHADE_PAINT, construction="walk")
    assert made == shade.written()
    assert job_text(job) == job_text(dataclasses.replace(job, shades=(made,)))
    assert "concave" not in job_text(job)  # what is a default is not written, however the file spelled it
    with pytest.raises(InputError) as caught:
        load_job(write_job(tmp_path, head + "  - {name: s, walk: true, construction: chords, seeds: [{at: [1, 1]}]}\n"))
    assert str(caught.value) == f"{tmp_path / 'job.yaml'}:5: shades[0]: walk: true is construction: walk, not chords"
    moved = shade.with_click(3, (4.0, 5.0)).with_click(1, 7)
    assert moved.clicks == {1: 7, 3: (4.0, 5.0)}
    assert shade.clicks == {1: 2}  # frozen: a new shade, this one as it was
