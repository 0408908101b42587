"""Previews: the light sphere (Figure 2), renders, animations and contact sheets."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import svgshade
from helpers import eq1_fraction
from svgshade.animation.preview import LOST_COLOUR, contact_sheet, light_sphere
from svgshade.animation.report import Review

BUNDLED_BOUNCE = Path(svgshade.__file__).parent / "data" / "bounce"


@pytest.mark.parametrize(("azimuth", "elevation"), [(0, 30), (135, 45), (250, 60), (90, 15)])
def test_the_sphere_shade_obeys_eq1(azimuth, elevation):
    sphere = light_sphere(svgshade.Sun(azimuth, elevation))
    assert sphere.shade.fraction == pytest.approx(eq1_fraction(elevation), rel=0.02)
    assert sphere.document.getroot().xpath("//*[@class='svgshade-shade']")


def test_a_point_light_sphere_sits_where_asked():
    here = light_sphere(svgshade.PointLight(300, 100, 200), at=(100, 100))  # light 200 to the right
    there = light_sphere(svgshade.PointLight(300, 100, 200), at=(500, 100))  # light 200 to the left
    assert here.shade.geometry.centroid.x < 0 < there.shade.geometry.centroid.x


def test_preview_light_row_and_sizes(tmp_path, run):
    out = tmp_path / "row.png"
    code, stdout, err = run(
        "preview-light", "--sun", "135,40", "--sun", "0,20", "--light", "200,-100,150", "-o", out, "--size", "100"
    )
    assert code == 0, err
    assert "3 spheres" in stdout
    image = Image.open(out)
    assert image.size[0] == 300
    assert image.size[1] == 100
    code, _, _ = run("preview-light", "--sun", "135,40", "-o", tmp_path / "one.svg")
    assert code == 0
    assert svgshade.read_svg(tmp_path / "one.svg").shapes


def test_preview_light_along_a_jobs_keyframes(tmp_path, run):
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    code, _stdout, err = run(
        "preview-light", "--job", tmp_path / "bounce" / "job.yaml", "-o", tmp_path / "strip.png", "--size", "40"
    )
    assert code == 0, err
    assert Image.open(tmp_path / "strip.png").size == (40 * 12, 40)


def test_one_sphere_under_several_key_lights_marks_each_and_shades_where_none_reaches(tmp_path, run):
    """``--together``: the sphere's shade is the engine's under both key lights, whose Eq. 1
    crescents meet in the lower band only (each alone would shade far more)."""
    key, fill = svgshade.Sun(135, 35), svgshade.Sun(45, 35)
    both = light_sphere(key, other_keys=(fill,))
    alone = light_sphere(key)
    assert 0 < both.shade.geometry.area < 0.5 * alone.shade.geometry.area
    assert both.shade.geometry.difference(alone.shade.geometry).area < 1e-6 * alone.shade.geometry.area
    marks = both.document.getroot().xpath("//*[starts-with(@id, 'svgshade-light-mark')]")
    assert [m.get("id") for m in marks] == ["svgshade-light-mark", "svgshade-light-mark-2"]
    code, stdout, err = run(
        "preview-light", "--sun", "135,35", "--sun", "45,35", "--together", "-o", tmp_path / "s.svg"
    )
    assert code == 0, err
    assert "1 sphere" in stdout
    code, _, err = run("preview-light", "--together", "-o", tmp_path / "none.svg")
    assert code == 2
    assert "--together" in err
    assert not (tmp_path / "none.svg").exists()


def test_render_pngs_gif_and_sheet(tmp_path, run):
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    code, stdout, err = run("run", tmp_path / "bounce" / "job.yaml", "--preview")
    assert code == 0, err
    assert "preview:" in stdout
    out = tmp_path / "bounce" / "out"
    assert (out / "contact-sheet.png").exists()
    assert Image.open(out / "preview.gif").n_frames == 12
    frames = sorted(out.glob("ball_*.svg"))
    code, _stdout, err = run(
        "render",
        *frames,
        "--png",
        "-o",
        tmp_path / "pngs",
        "--gif",
        tmp_path / "a.gif",
        "--sheet",
        tmp_path / "s.png",
        "--width",
        "150",
        "--fps",
        "8",
    )
    assert code == 0, err
    pngs = sorted((tmp_path / "pngs").glob("*.png"))
    assert len(pngs) == 12
    assert all(Image.open(p).size == (150, 195) for p in pngs)
    gif = Image.open(tmp_path / "a.gif")
    assert gif.n_frames == 12
    assert abs(gif.info["duration"] - 125) <= 10
    code, _, _ = run("render", *frames[:3], "--gif", tmp_path / "a.png")
    assert code == 0
    assert Image.open(tmp_path / "a.png").n_frames == 3


def _red_in(sheet: np.ndarray, box) -> bool:
    """Whether the box holds the sheet's lost-frame red (its frame lines are drawn exactly)."""
    x0, y0, x1, y1 = box
    cell = sheet[y0:y1, x0:x1].astype(int)
    return int((np.abs(cell - LOST_COLOUR).sum(axis=-1) == 0).sum()) > 20


def test_the_contact_sheet_marks_lost_frames():
    frames = [Image.new("RGB", (60, 40), "white") for _ in range(4)]
    sheet = np.asarray(
        contact_sheet(frames, [f"{i}" for i in range(1, 5)], [Review.OK, Review.LOST, Review.OK, Review.OK], columns=4)
    )
    cell = sheet.shape[1] // 4
    assert _red_in(sheet, (cell, 0, 2 * cell, sheet.shape[0]))
    assert not any(_red_in(sheet, (k * cell, 0, (k + 1) * cell, sheet.shape[0])) for k in (0, 2, 3))


def test_render_reads_lost_frames_from_the_report(tmp_path, run):
    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    run("run", tmp_path / "bounce" / "job.yaml")
    out = tmp_path / "bounce" / "out"
    report = json.loads((out / "report.json").read_text())
    report["frames"][1]["shades"][0]["status"] = "lost"
    (out / "report.json").write_text(json.dumps(report))
    frames = sorted(out.glob("ball_*.svg"))[:3]
    code, _, err = run("render", *frames, "--sheet", tmp_path / "s.png", "--width", "60")
    assert code == 0, err
    sheet = np.asarray(Image.open(tmp_path / "s.png").convert("RGB"))
    third = sheet.shape[1] // 3
    assert _red_in(sheet, (third, 0, 2 * third, sheet.shape[0]))
    assert not _red_in(sheet, (0, 0, third, sheet.shape[0]))


@pytest.mark.parametrize(
    ("args", "code", "words"),
    [
        (["preview-light", "--sun", "0,30", "-o", "sphere.jpg"], 1, ["sphere.jpg", ".svg or .png"]),
        (["preview-light", "--sun", "0,30", "-o", "nofolder/s.png"], 1, ["folder does not exist"]),
        (["preview-light", "-o", "s.png"], 2, ["--sun"]),
        (["preview-light", "--sun", "0", "-o", "s.png"], 2, ["--sun"]),
        (["render", "missing.svg", "--png"], 1, ["missing.svg", "no such file"]),
        (["render", "good.svg"], 2, ["--png"]),
        (["render", "good.svg", "--sheet", "s.gif"], 2, ["--sheet"]),
        (["render", "good.svg", "--gif", "a.bmp"], 1, ["a.bmp", ".gif or .png"]),
        (["render", "bad.svg", "--png"], 1, ["bad.svg:1:", "malformed XML"]),
    ],
)
def test_bad_preview_and_render_input(tmp_path, monkeypatch, run, args, code, words):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "good.svg").write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><circle r="3" cx="5" cy="5"/></svg>'
    )
    (tmp_path / "bad.svg").write_text("<svg")
    status, _, err = run(*args)
    assert status == code, err
    assert "Traceback" not in err
    assert all(w in err for w in words), err
    if code == 1:
        assert len(err.strip().splitlines()) == 1
    assert not any(p.suffix in (".png", ".gif", ".jpg", ".bmp") for p in tmp_path.rglob("*"))


def test_a_preview_that_cannot_render_leaves_every_output_as_it_was(tmp_path, run, monkeypatch):
    """The previews are written in the frames' batch: a render past its time limit (a filter
    of 1,000 turbulence primitives in the frames) writes no frame and no report."""
    import svgshade.io.render as render_module

    shutil.copytree(BUNDLED_BOUNCE, tmp_path / "bounce")
    for extra in sorted((tmp_path / "bounce" / "frames").glob("*.svg"))[3:]:
        extra.unlink()  # three frames make a batch as twelve do, in a quarter of the time
    slow = '<filter id="slow">' + '<feTurbulence baseFrequency="0.01" numOctaves="24"/>' * 1000 + "</filter>"
    for frame in (tmp_path / "bounce").rglob("*.svg"):
        text = frame.read_text()
        at = text.index(">", text.index("<svg")) + 1
        frame.write_text(
            text[:at] + slow + '<rect width="100%" height="100%" opacity="0.01" filter="url(#slow)"/>' + text[at:]
        )
    monkeypatch.setattr(render_module.RENDERER, "seconds", 0.25)
    code, _, err = run("run", tmp_path / "bounce" / "job.yaml", "--preview")
    assert code == 1
    assert "took over 0.25 s" in err
    assert not (tmp_path / "bounce" / "out").exists() or not list((tmp_path / "bounce" / "out").iterdir())
    code, _, err = run("run", tmp_path / "bounce" / "job.yaml")
    assert code == 0, err  # the same frames shade without previews
