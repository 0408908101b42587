"""The studio for real (issue 16): ``svgshade studio`` as its own process, its page in a
real headless Chromium (Debian's ``chromium``, driven by Playwright, under the page's own
Content-Security-Policy), clicked and dragged as a person would.

- On the demo drawing (the snowman): a click seeds a shade; a drag on the sphere moves the
  light; the shade's path in the page's DOM changes and stays inside its area; Save writes
  the job the command line would need, and its output is the command line's, byte for
  byte; the screenshots show the shade, and the sphere lit on the light's side.
- Safe mode on the bundled animation: three frames approved, one rejected and reseeded, the
  rest accepted.
- The server: bound to 127.0.0.1 only, and stopped cleanly by Ctrl-C.

With ``SVGSHADE_WRITE_DOCS=1`` the first test also writes the README's screenshot,
``docs/studio.png`` (``make docs`` does so); otherwise nothing is written into the checkout.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from shapely.geometry import Point
from test_studio import HEAD_ON_NECK_ONE_OUTLINE, outline

from helpers import FIXTURES, ROOT, program, svg_text, wait_for
from svgshade import read_svg
from svgshade.animation.job import load_job
from svgshade.apps.studio import Session
from svgshade.light import Sun
from svgshade.shading.engine import build_shade

pytestmark = pytest.mark.process
SVGSHADE = Path(sys.executable).with_name("svgshade")
#: Chromium as root in a container: no sandbox, and nothing fetched from Google's hosts.
CHROMIUM_FLAGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync",
]  # fmt: skip
HEAD = (120.0, 60.0)


@dataclass
class Studio:
    """A running ``svgshade studio``: its address and its process."""

    url: str
    process: subprocess.Popen[str]

    @property
    def port(self) -> int:
        return int(re.search(r":(\d+)/", self.url).group(1))  # type: ignore[union-attr]

    def stop(self) -> tuple[int, str]:
        """Ctrl-C, as a terminal sends it (to the whole process group, the studio's relight
        workers too): the exit status and everything it printed."""
        os.killpg(self.process.pid, signal.SIGINT)
        out, _ = self.process.communicate(timeout=20)
        return self.process.returncode, out


def start_studio(*args: str | Path) -> Studio:
    process = subprocess.Popen(
        [SVGSHADE, "studio", *map(str, args), "--no-browser", "--port", "0"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
    )  # fmt: skip
    assert process.stdout is not None
    line = process.stdout.readline()
    found = re.search(r"http://127\.0\.0\.1:\d+/\?token=\S+", line)
    if found is None:
        process.kill()
        raise AssertionError(f"no address from svgshade studio: {line!r} {process.stdout.read()}")
    process.stdout.readline()  # "Ctrl-C stops it."
    return Studio(found.group(0), process)


@pytest.fixture
def studio_on() -> Iterator[Callable[..., Studio]]:
    started: list[Studio] = []

    def start(*args: str | Path) -> Studio:
        started.append(start_studio(*args))
        return started[-1]

    yield start
    for studio in started:
        if studio.process.poll() is None:
            code, out = studio.stop()
            assert code == 0, out
            assert "svgshade studio stopped" in out


@pytest.fixture(scope="module")
def chromium():
    executable = program("chromium")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_FLAGS)
        yield browser
        browser.close()


@pytest.fixture
def page(chromium):
    context = chromium.new_context(viewport={"width": 1200, "height": 800})
    page = context.new_page()
    problems: list[str] = []
    page.on("pageerror", lambda error: problems.append(str(error)))
    page.on("console", lambda m: problems.append(m.text) if m.type == "error" else None)
    yield page
    context.close()
    assert problems == []  # no script error, nothing the page's policy refused


def wait_until(page, script: str, what: str, timeout: float = 30.0):
    """Poll ``script`` (a JavaScript function) in the page until it returns something truthy.
    (Playwright's wait_for_function evaluates a string, which the page's policy forbids.)"""
    return wait_for(what, lambda: page.evaluate(script), timeout)


def on_screen(page, point: tuple[float, float]) -> tuple[float, float]:
    """Where a point of the drawing (user units) is on the page, in CSS pixels."""
    x, y = page.evaluate(
        """([x, y]) => { const svg = document.getElementById('view');
             const p = new DOMPoint(x, y).matrixTransform(svg.getScreenCTM()); return [p.x, p.y]; }""",
        list(point),
    )
    return float(x), float(y)


def shade_paths(page) -> dict[str, str]:
    return dict(
        page.evaluate(
            "() => [...document.querySelectorAll('#shades path')].map(p => [p.dataset.name, p.getAttribute('d')])"
        )
    )


def shot(locator) -> np.ndarray:
    return np.asarray(Image.open(BytesIO(locator.screenshot())).convert("RGB")).astype(int)


def test_seed_drag_the_light_save_and_look(tmp_path, studio_on, page):
    drawing = tmp_path / "snowman.svg"
    drawing.write_bytes((FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg").read_bytes())
    studio = studio_on(drawing)
    page.goto(studio.url)
    wait_until(page, "() => document.querySelector('#drawing').getAttribute('href')", "the drawing")
    stage = page.locator("#stage")
    time.sleep(0.3)
    before = shot(stage)

    # A click in the head seeds its shade, drawn inside the head.
    page.mouse.click(*on_screen(page, HEAD))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "the shade")
    first = shade_paths(page)["shade-1"]
    head = build_shade(Session.open(drawing).frames[0].drawing, Sun(135, 40), HEAD).area.polygon
    assert head.buffer(0.05).contains(outline(first))

    # A drag on the sphere to its right edge: the light comes from the right (azimuth 0).
    sphere = page.locator("#sphere").bounding_box()
    cx, cy = sphere["x"] + sphere["width"] / 2, sphere["y"] + sphere["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    for step in range(1, 11):
        page.mouse.move(cx + step * 0.08 * (sphere["width"] / 2 - 2), cy)
        time.sleep(0.03)
    page.mouse.up()
    wait_until(page, "() => window.svgshadeStats.relights.length >= 3", "relights")
    light = wait_until(
        page, "() => document.getElementById('light-text').textContent.match(/sun 0(\\.0)?\\u00b0/)", "the light"
    )
    assert light
    time.sleep(0.3)
    relit = shade_paths(page)["shade-1"]
    assert relit != first
    assert head.buffer(0.05).contains(outline(relit))
    # The shade now lies on the head's left, away from the light.
    assert outline(relit).centroid.x < head.centroid.x < outline(first).centroid.x

    # Screenshots: the shade is there (the head darkened on its left), and the sphere is lit
    # on its right, where the light is.
    after = shot(stage)
    box = stage.bounding_box()
    left, top = on_screen(page, head.bounds[:2])
    right, bottom = on_screen(page, head.bounds[2:])
    region = (slice(int(top - box["y"]), int(bottom - box["y"])), slice(int(left - box["x"]), int(right - box["x"])))
    darkened = (before[region] - after[region]).sum(axis=2) > 60
    _rows, columns = np.nonzero(darkened)
    assert darkened.sum() > 0.15 * darkened.size  # a good part of the head's box
    assert columns.mean() < darkened.shape[1] / 2  # on its left
    sphere_pixels = shot(page.locator("#sphere")).sum(axis=2)
    bright = np.nonzero(sphere_pixels > np.percentile(sphere_pixels[sphere_pixels > 0], 90))
    dy, dx = bright[0].mean() - sphere_pixels.shape[0] / 2, bright[1].mean() - sphere_pixels.shape[1] / 2
    assert abs(math.degrees(math.atan2(-dy, dx))) < 20  # the lit side faces azimuth 0

    # Save: the job the command line needs for this shade, and its output is the command's.
    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    assert (
        page.text_content("#message") == "saved snowman.job.yaml; wrote 1 output and report.json into snowman-shaded/"
    )
    job = load_job(tmp_path / "snowman.job.yaml")
    ((seed_frame, seed),) = job.shades[0].clicks.items()
    assert seed_frame == 1
    assert isinstance(seed, tuple)
    assert math.dist(seed, HEAD) < 1.5  # the click, as the page placed it
    sun = job.light.at(1)
    assert isinstance(sun, Sun)
    assert abs(sun.azimuth) < 0.01 or abs(sun.azimuth - 360) < 0.01
    assert job.frames == (drawing,)
    assert job.output == tmp_path / "snowman-shaded"
    cli = tmp_path / "cli.svg"
    done = subprocess.run(
        [SVGSHADE, "shade", drawing, "-o", cli, "--sun", f"{sun.azimuth:g},{sun.elevation:g}",
         "--seed", f"{seed[0]:g},{seed[1]:g}"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "snowman-shaded" / "snowman.svg").read_bytes() == cli.read_bytes()
    assert (tmp_path / "snowman-shaded" / "report.json").is_file()
    more_marks(page, drawing)


BODY = (150.0, 200.0)
#: The snowman's top button, a detail painted over the body (area 3).
BUTTON = (120.0, 180.0)
#: A drag from the head down into the body: the shadow the head casts on it.
DRAG = ((120.0, 130.0), (126.0, 160.0))


def more_marks(page, drawing: Path) -> None:
    """A drag makes a shadow, a click in the body a second shade; a mark dragged moves, and
    Delete takes the selected one away. Then the README's screenshot, when asked for."""
    # The demo's light, typed into the fields: a sun from the upper left.
    page.locator("#azimuth").fill("135")
    page.locator("#elevation").fill("35")
    page.locator("#elevation").press("Tab")
    wait_until(
        page,
        "() => document.getElementById('light-text').textContent.startsWith('sun 135\u00b0, 35\u00b0')",
        "the light",
    )
    start, end = on_screen(page, DRAG[0]), on_screen(page, DRAG[1])
    page.mouse.move(*start)
    page.mouse.down()
    for step in range(1, 9):
        page.mouse.move(start[0] + (end[0] - start[0]) * step / 8, start[1] + (end[1] - start[1]) * step / 8)
    page.mouse.up()
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 2", "the shadow")
    body_area = build_shade(read_svg(drawing), Sun(135, 35), BODY).area.polygon
    shadow = outline(shade_paths(page)["shadow-2"])
    assert not shadow.is_empty
    assert body_area.buffer(0.05).contains(shadow)  # the shadow falls on the body
    page.mouse.click(*on_screen(page, BODY))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 3", "the body's shade")
    assert body_area.buffer(0.05).contains(outline(shade_paths(page)["shade-3"]))

    # Drag shade-1's mark across the head: the mark and its shade follow (the whole head is
    # one area, so the shade stays the head's).
    scale = page.evaluate("() => document.getElementById('view').getScreenCTM().a")
    marks = page.evaluate("() => [...document.querySelectorAll('.mark')].map(m => m.dataset.name)")
    assert marks == ["shade-1", "shade-3", "shadow-2"]
    seed = page.evaluate("() => document.querySelector('.mark[data-name=\"shade-1\"] circle').getAttribute('cx')")
    grab = on_screen(page, (float(seed), HEAD[1]))
    to = on_screen(page, (110.0, 80.0))
    replies = page.evaluate("() => window.svgshadeStats.replies")
    page.mouse.move(*grab)
    page.mouse.down()
    for step in range(1, 9):
        page.mouse.move(grab[0] + (to[0] - grab[0]) * step / 8, grab[1] + (to[1] - grab[1]) * step / 8)
    page.mouse.up()
    wait_until(
        page,
        "() => document.querySelector('.mark[data-name=\"shade-1\"] circle').getAttribute('cx') === '110'",
        "the mark moved",
    )
    wait_until(page, f"() => window.svgshadeStats.replies > {replies}", "the server's answer to the move")
    if os.environ.get("SVGSHADE_WRITE_DOCS"):
        page.screenshot(path=str(ROOT / "docs" / "studio.png"))
    # Delete takes the selected mark (the one just moved) away, and its shade.
    page.keyboard.press("Delete")
    wait_until(page, "() => !document.querySelector('#shades path[data-name=\"shade-1\"]')", "the delete")
    assert sorted(shade_paths(page)) == ["shade-3", "shadow-2"]

    # Zoomed in on the head (the wheel, at the pointer), a click still lands where it is.
    box = page.evaluate("() => document.getElementById('view').getAttribute('viewBox')")
    page.mouse.move(*on_screen(page, HEAD))
    page.mouse.wheel(0, -400)
    wait_until(page, f"() => document.getElementById('view').getAttribute('viewBox') !== '{box}'", "the zoom")
    assert page.evaluate("() => document.getElementById('view').getScreenCTM().a") > 1.5 * scale
    page.mouse.click(*on_screen(page, (HEAD[0] + 10, HEAD[1] + 10)))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 3", "a shade at the new zoom")
    head = build_shade(read_svg(drawing), Sun(135, 35), HEAD).area.polygon
    assert head.buffer(0.05).contains(outline(shade_paths(page)["shade-4"]))

    # Shift+click on a button with the body's shade selected: the button joins the body's
    # form (a mark in each), and the shade is the union's, as the engine builds it; a second
    # shift+click takes the button out again.
    page.click("#names li[data-name=shade-3] .name")
    body_marks = "() => document.querySelectorAll('.mark[data-name=\"shade-3\"] circle').length"
    page.keyboard.down("Shift")
    page.mouse.click(*on_screen(page, BUTTON))
    page.keyboard.up("Shift")
    wait_until(page, f"() => ({body_marks})() === 2", "the button joined")
    united = build_shade(read_svg(drawing), Sun(135, 35), BODY, joined=[BUTTON]).geometry
    drawn = outline(shade_paths(page)["shade-3"])
    assert drawn.symmetric_difference(united).area < 0.01 * united.area
    page.keyboard.down("Shift")
    page.mouse.click(*on_screen(page, BUTTON))
    page.keyboard.up("Shift")
    wait_until(page, f"() => ({body_marks})() === 1", "the button taken out")

    # A click on the background: its error in the header; the next action that succeeds
    # clears it.
    _, y0, x1, _ = head.bounds  # the head's box corner, outside the round head: background
    page.mouse.click(*on_screen(page, (x1 - 2, y0 + 2)))
    wait_until(page, "() => document.getElementById('message').classList.contains('error')", "the error")
    page.mouse.click(*on_screen(page, (HEAD[0] - 10, HEAD[1] + 10)))  # a new shade in the head
    wait_until(page, "() => !document.getElementById('message').classList.contains('error')", "the error cleared")
    assert page.text_content("#message") == ""


def test_cast_shadows_and_a_sun_behind_from_the_page(tmp_path, studio_on, page):
    """On a head drawn over its neck: ticking Cast shadows lays the chin's shadow on the
    neck's shade in the page, and ticking the head's marking box takes it off again (a marking
    casts nothing), unticking it puts it back; ticking Behind mirrors the sun behind the drawing, so the
    head's shade covers more than half of it, and a drag on the sphere keeps it behind.
    Save writes both into the job."""
    drawing = tmp_path / "head.svg"
    shutil.copy(ROOT / "tests" / "data" / "svg" / "head.svg", drawing)
    studio = studio_on(drawing)
    page.goto(studio.url)
    wait_until(page, "() => document.querySelector('#drawing').getAttribute('href')", "the drawing")
    page.locator("#azimuth").fill("90")
    page.locator("#elevation").fill("50")
    page.locator("#elevation").press("Tab")
    wait_until(
        page, "() => document.getElementById('light-text').textContent.startsWith('sun 90\u00b0, 50\u00b0')", "light"
    )
    page.mouse.click(*on_screen(page, (100.0, 60.0)))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "the head's shade")
    page.mouse.click(*on_screen(page, (100.0, 160.0)))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 2", "the neck's shade")
    plain = shade_paths(page)["shade-2"]
    neck = outline(plain)
    assert not page.is_checked("#cast")

    page.check("#cast")
    wait_until(page, "() => document.querySelector('#shades path[data-name=\"shade-2\"]').getAttribute('d') "
               f"!== {json.dumps(plain)}", "the chin's shadow")  # fmt: skip
    added = outline(shade_paths(page)["shade-2"]).difference(neck)
    assert added.area > 200.0
    assert added.bounds[1] < 117.0  # right under the chin
    cast = shade_paths(page)["shade-2"]
    # The head's box in the list ticked: a marking painted on the neck, it casts nothing.
    page.check('#names li[data-name="shade-1"] input.marking')
    wait_until(page, "() => document.querySelector('#shades path[data-name=\"shade-2\"]').getAttribute('d') "
               f"=== {json.dumps(plain)}", "the neck without the chin's shadow")  # fmt: skip
    page.uncheck('#names li[data-name="shade-1"] input.marking')
    wait_until(page, "() => document.querySelector('#shades path[data-name=\"shade-2\"]').getAttribute('d') "
               f"=== {json.dumps(cast)}", "the chin's shadow again")  # fmt: skip

    head_disc = Point(100, 70).buffer(44)
    lit_front = outline(shade_paths(page)["shade-1"]).area
    page.check("#behind")
    wait_until(
        page, "() => document.getElementById('light-text').textContent.startsWith('sun 90\u00b0, -50\u00b0')", "behind"
    )
    time.sleep(0.3)
    assert outline(shade_paths(page)["shade-1"]).area > 0.55 * head_disc.area > lit_front
    # A drag on the sphere toward its top, Behind still ticked: the sun stays behind.
    sphere = page.locator("#sphere").bounding_box()
    cx, cy = sphere["x"] + sphere["width"] / 2, sphere["y"] + sphere["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    for step in range(1, 8):
        page.mouse.move(cx, cy - step * 0.1 * (sphere["height"] / 2 - 2))
        time.sleep(0.03)
    page.mouse.up()
    time.sleep(0.3)
    text = wait_until(
        page,
        "() => document.getElementById('light-text').textContent.match(/sun ([0-9.]+)\u00b0, (-[0-9.]+)\u00b0/)",
        "the dragged light",
    )
    assert 75.0 < float(text[1]) < 105.0  # toward the sphere's top: from the top of the page
    assert -60.0 < float(text[2]) < -30.0  # and still behind

    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    job = load_job(tmp_path / "head.job.yaml")
    assert job.cast is not None
    sun = job.light.at(1)
    assert isinstance(sun, Sun)
    assert sun.elevation < 0


def test_parts_from_the_page(tmp_path, studio_on, page):
    """On a head and its neck drawn as one outline: ticking Parts closes the head's shade at
    the chin in the page (its form parted at the neck), and Save writes ``parts: true`` on the
    shade; the Creases box beside it stays as it was."""
    drawing = tmp_path / "one.svg"
    drawing.write_text(svg_text(HEAD_ON_NECK_ONE_OUTLINE, "0 0 200 200"))
    studio = studio_on(drawing)
    page.goto(studio.url)
    wait_until(page, "() => document.querySelector('#drawing').getAttribute('href')", "the drawing")
    page.mouse.click(*on_screen(page, (100.0, 70.0)))
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "the shade")
    plain = shade_paths(page)["shade-1"]
    assert not page.is_checked("#parts")
    page.check("#parts")
    wait_until(page, "() => document.querySelector('#shades path[data-name=\"shade-1\"]').getAttribute('d') "
               f"!== {json.dumps(plain)}", "the parted shade")  # fmt: skip
    assert outline(shade_paths(page)["shade-1"]).symmetric_difference(outline(plain)).area > 20.0
    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    assert [(s.parts, s.creases) for s in load_job(tmp_path / "one.job.yaml").shades] == [(True, False)]
    assert not page.is_checked("#creases")


def test_safe_mode_on_the_bundled_animation(tmp_path, studio_on, page, request):
    shutil.copytree(ROOT / "svgshade" / "data" / "bounce", tmp_path / "bounce")
    job_path = tmp_path / "bounce" / "job.yaml"
    studio = studio_on(job_path)
    # As the studio hands it to a browser: a private file that sends it on to the page.
    from svgshade_cli.studio import redirect_file

    redirect = redirect_file(studio.url)
    request.addfinalizer(lambda: shutil.rmtree(redirect.parent))  # as the studio removes it when it stops
    page.goto(redirect.as_uri())
    page.wait_for_url(studio.url, timeout=30_000)  # the redirect to the studio
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "frame 1's shade")
    page.check("#safe")
    wait_until(
        page, "() => document.querySelector('#strip button:nth-child(3)').classList.contains('pending')", "pending"
    )

    def strip_classes() -> list[list[str]]:
        return page.evaluate("() => [...document.querySelectorAll('#strip button')].map(b => [...b.classList])")

    page.click("#strip button:nth-child(2)")
    for number in (2, 3, 4):  # approve three frames
        wait_until(
            page,
            f"() => document.getElementById('frame-text').textContent.startsWith('frame {number} ')",
            f"frame {number}",
        )
        assert not page.locator("#review").is_hidden()
        assert shade_paths(page)["ball"]
        page.click("#accept")
    wait_until(page, "() => document.getElementById('frame-text').textContent.startsWith('frame 5 ')", "frame 5")
    assert all("approved" in strip_classes()[n - 1] for n in (2, 3, 4))
    assert "pending" in strip_classes()[5]  # frame 6 waits

    # Reject frame 5 and reseed it: select the ball, click inside it.
    page.click("#reject")
    page.click("#names li[data-name=ball] .name")
    session = Session.open(job_path)
    ball = session.carried_through(5)[4].shades[0].row.click[0]  # type: ignore[index]
    page.mouse.click(*on_screen(page, ball))
    wait_until(
        page, "() => document.querySelector('#names li[data-name=ball] .status').textContent === 'seeded'", "the reseed"
    )
    page.click("#accept")
    page.click("#accept-rest")
    wait_until(
        page,
        "() => [...document.querySelectorAll('#strip button')]"
        ".every((b, i) => i === 0 || b.classList.contains('approved'))",
        "every frame approved",
    )
    assert not any(set(c) & {"pending", "lost"} for c in strip_classes())

    # A light keyframe on frame 6, with the sun turned there; then play, and stop.
    page.click("#strip button:nth-child(6)")
    wait_until(page, "() => document.getElementById('frame-text').textContent.startsWith('frame 6 ')", "frame 6")
    page.click("#key")
    wait_until(page, "() => document.querySelector('#strip button:nth-child(6)').classList.contains('key')", "the key")
    page.locator("#azimuth").fill("60")
    page.locator("#azimuth").press("Tab")
    wait_until(page, "() => document.getElementById('light-text').textContent.startsWith('sun 60\u00b0')", "the light")
    page.click("#play")
    wait_until(page, "() => !document.getElementById('frame-text').textContent.startsWith('frame 6 ')", "playing")
    page.click("#play")

    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    saved = load_job(job_path)
    assert [f for f, _ in saved.light.keys] == [1, 6, 12]
    assert saved.light.at(6) == Sun(60, saved.light.at(6).elevation)  # type: ignore[union-attr]
    seeds = saved.shades[0].clicks
    assert sorted(seeds) == [1, 5]
    assert math.dist(seeds[5], ball) < 1.5  # type: ignore[arg-type]
    report = (tmp_path / "bounce" / "out" / "report.json").read_text()
    assert '"lost"' not in report


def bounce_lit_by_a_key_and_a_fill(tmp_path: Path, studio_on, page) -> Path:
    """The bundled bounce, lit by a key (upper left) and a fill (upper right), open in a studio
    page showing frame 1's shade: the job's path."""
    shutil.copytree(ROOT / "svgshade" / "data" / "bounce", tmp_path / "bounce")
    job_path = tmp_path / "bounce" / "job.yaml"
    text = job_path.read_text()
    light = text[text.index("light:") : text.index("shades:")]
    job_path.write_text(
        text.replace(light, "lights:\n  - sun: {azimuth: 135, elevation: 35}\n  - sun: {azimuth: 45, elevation: 35}\n")
    )
    page.goto(studio_on(job_path).url)
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "frame 1's shade")
    return job_path


def test_a_job_with_a_key_and_a_fill_light_shades_and_shows_both(tmp_path, studio_on, page):
    """A job of two key lights (``lights:``): the page's shade is the engine's under both (the
    band neither reaches), the light's line names the second, the sphere is lit on both upper
    sides and dark only at its bottom, and Save keeps both lights."""
    job_path = bounce_lit_by_a_key_and_a_fill(tmp_path, studio_on, page)
    wait_until(page, "() => document.getElementById('light-text').textContent.includes('+ 1 key light')", "the fill")
    frame = read_svg(tmp_path / "bounce" / "frames" / "ball_01.svg")
    both = build_shade(frame, Sun(135, 35), (100, 75), other_keys=(Sun(45, 35),))
    alone = build_shade(frame, Sun(135, 35), (100, 75))
    drawn = outline(shade_paths(page)["ball"])
    assert drawn.symmetric_difference(both.geometry).area < 0.03 * both.geometry.area
    assert drawn.area < 0.6 * alone.geometry.area
    pixels = shot(page.locator("#sphere")).sum(axis=2)
    size = pixels.shape[0]
    upper_left, upper_right = pixels[size // 4, size // 4], pixels[size // 4, 3 * size // 4]
    bottom = pixels[size - size // 12, size // 2]
    assert min(upper_left, upper_right) > 2 * bottom  # both keys light the top; neither the bottom
    # The fill moved from its own fields, low from the right: the shade is the engine's under it.
    page.locator("#other-keys input[data-field=azimuth]").fill("0")
    page.locator("#other-keys input[data-field=elevation]").fill("20")
    page.locator("#other-keys input[data-field=elevation]").press("Tab")
    moved = build_shade(frame, Sun(135, 35), (100, 75), other_keys=(Sun(0, 20),))

    def drawn_as_moved():
        return outline(shade_paths(page)["ball"]).symmetric_difference(moved.geometry).area < 0.03 * moved.geometry.area

    wait_for("the fill moved", drawn_as_moved, 30.0)
    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    saved = load_job(job_path)
    assert (saved.light.at(1), saved.other_keys_at(1)) == (Sun(135, 35), (Sun(0, 20),))


def test_a_drag_on_the_sphere_from_a_further_key_light_moves_that_light(tmp_path, studio_on, page):
    """Every key light is a dot on the sphere; a drag from the fill's dot moves the fill (the
    first light stays), and the shade is the engine's under both."""
    bounce_lit_by_a_key_and_a_fill(tmp_path, studio_on, page)
    box = page.locator("#sphere").bounding_box()
    assert box is not None
    r = box["width"] / 2 - 2
    centre = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)

    def at(sun: Sun) -> tuple[float, float]:  # where a sun faces the sphere, on the page
        a, e = math.radians(sun.azimuth), math.radians(sun.elevation)
        return centre[0] + r * math.cos(e) * math.cos(a), centre[1] - r * math.cos(e) * math.sin(a)

    page.mouse.move(*at(Sun(45, 35)))
    page.mouse.down()
    page.mouse.move(*at(Sun(20, 50)), steps=8)
    page.mouse.up()
    fields = "() => [...document.querySelectorAll('#other-keys input')].map(f => Number(f.value))"
    wait_until(page, f"() => Math.abs(({fields})()[0] - 20) < 2", "the fill's fields at azimuth 20")
    azimuth, elevation = page.evaluate(fields)
    assert abs(elevation - 50) < 2
    assert (page.input_value("#azimuth"), page.input_value("#elevation")) == ("135", "35")  # the first stays
    frame = read_svg(tmp_path / "bounce" / "frames" / "ball_01.svg")
    moved = build_shade(frame, Sun(135, 35), (100, 75), other_keys=(Sun(azimuth, elevation),))

    def drawn_as_moved():
        return outline(shade_paths(page)["ball"]).symmetric_difference(moved.geometry).area < 0.03 * moved.geometry.area

    wait_for("the shade under the moved fill", drawn_as_moved, 30.0)


def test_tones_ticked_on_the_page_are_the_engines_and_saved(tmp_path, studio_on, page):
    """Second shadow and Highlight ticked: each shade gets the engine's tones of that frame
    under that light (the second shadow inside the shade, the highlight off it), drawn over
    it; Save writes ``tones:``; unticked, they go."""
    shutil.copytree(ROOT / "svgshade" / "data" / "bounce", tmp_path / "bounce")
    job_path = tmp_path / "bounce" / "job.yaml"
    # A sun low enough for a core shadow (at elevation 60 a ball has none); the tones over
    # the overlay (palette paint draws each tone's pieces instead: tested below).
    job_path.write_text(job_path.read_text().replace("elevation: 60", "elevation: 30") + "palette: false\n")
    studio = studio_on(job_path)
    page.goto(studio.url)
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "frame 1's shade")
    assert page.locator("#tone-boxes input[data-tone=rim]").is_disabled()  # the job has no rim light
    page.check("#tone-boxes input[data-tone=shadow2]")
    page.check("#tone-boxes input[data-tone=highlight]")
    wait_until(page, "() => document.querySelectorAll('#tones path').length === 2", "two tones")
    script = "() => [...document.querySelectorAll('#tones path')].map(p => [p.dataset.tone, p.getAttribute('d')])"
    tones = dict(page.evaluate(script))
    frame = read_svg(tmp_path / "bounce" / "frames" / "ball_01.svg")
    from svgshade.shading.tones import ToneSet

    built = build_shade(frame, Sun(135, 30), (100, 75), tones=ToneSet.of("shadow2,highlight"))
    engine = {tone.name: tone.geometry for tone in built.tones}
    shade = outline(shade_paths(page)["ball"])
    for name in ("shadow2", "highlight"):
        drawn = outline(tones[name])
        assert drawn.area > 0
        assert drawn.symmetric_difference(engine[name]).area < 0.03 * engine[name].area, name
    assert outline(tones["shadow2"]).difference(shade).area < 0.01 * outline(tones["shadow2"]).area
    assert outline(tones["highlight"]).intersection(shade).area < 0.01 * outline(tones["highlight"]).area
    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    assert [name for name, _ in load_job(job_path).tones.extra] == ["shadow2", "highlight"]
    page.uncheck("#tone-boxes input[data-tone=shadow2]")
    page.uncheck("#tone-boxes input[data-tone=highlight]")
    wait_until(page, "() => document.querySelectorAll('#tones path').length === 0", "no tones")


def test_palette_paint_from_the_page_paints_the_pieces_and_a_picked_colour_is_theirs(tmp_path, studio_on, page):
    """Palette paint on (the default): the ball's shade is drawn as an opaque piece in its
    paint's shadow colour (the engine's), the palette panel lists the ball's paint; a colour
    picked there repaints the piece and is saved into the job's palette; unticked, the overlay."""
    from svgshade.colour import Palette

    ball = "#e85d4a"
    shutil.copytree(ROOT / "svgshade" / "data" / "bounce", tmp_path / "bounce")
    job_path = tmp_path / "bounce" / "job.yaml"
    studio = studio_on(job_path)
    page.goto(studio.url)
    wait_until(page, "() => document.querySelectorAll('#shades path').length === 1", "frame 1's shade")
    assert page.locator("#palette").is_checked()
    wait_until(page, "() => document.querySelectorAll('#tones path.piece').length === 1", "the shade's piece")
    assert page.locator("#palette-panel").is_visible()
    piece = page.locator("#tones path.piece")
    assert piece.get_attribute("fill") == Palette().colour(ball, "shadow")
    assert piece.get_attribute("fill-opacity") == "1"
    assert page.locator("#shades path").get_attribute("fill") == "none"  # the overlay gives way to the piece
    shade = build_shade(read_svg(tmp_path / "bounce" / "frames" / "ball_01.svg"), Sun(135, 60), (100, 75))
    drawn = outline(piece.get_attribute("d") or "")
    assert drawn.symmetric_difference(shade.geometry).area < 0.02 * shade.geometry.area
    picker = page.locator(f"#palette-panel tr[data-paint='{ball}'] input[data-tone=shadow]")
    picker.fill("#123456")
    wait_until(page, "() => document.querySelector('#tones path.piece').getAttribute('fill') === '#123456'", "the pick")
    page.click("#save")
    wait_until(page, "() => document.getElementById('message').textContent.startsWith('saved')", "the save")
    saved = load_job(job_path).palette
    assert saved is not None
    assert saved.colours == {ball: {"shadow": "#123456"}}
    page.uncheck("#palette")
    wait_until(page, "() => document.querySelectorAll('#tones path.piece').length === 0", "the overlay again")
    assert shade_paths(page)["ball"].startswith("M")
    assert page.locator("#shades path").get_attribute("fill") != "none"
    assert page.locator("#palette-panel").is_hidden()


def test_the_server_listens_on_the_loopback_only_and_stops_on_ctrl_c(tmp_path):
    drawing = tmp_path / "snowman.svg"
    drawing.write_bytes((FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg").read_bytes())
    studio = start_studio(drawing)
    try:
        listening = _listening(studio.port)
        assert listening == ["127.0.0.1"]  # not 0.0.0.0, not any IPv6 address
        for address in _other_addresses():
            with pytest.raises(ConnectionRefusedError):
                socket.create_connection((address, studio.port), timeout=2)
    finally:
        code, out = studio.stop()
    assert code == 0, out
    assert "svgshade studio stopped" in out
    assert "Traceback" not in out


@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["ctrl-c", "term", "hang-up"])
def test_the_page_that_hands_the_token_to_the_browser_is_removed_when_the_studio_stops(tmp_path, how):
    """The studio hands the browser a private page with its token (``redirect_file``); when it
    stops, by Ctrl-C, a kill or a terminal hanging up, the page's folder goes with it."""
    drawing = tmp_path / "snowman.svg"
    drawing.write_bytes((FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg").read_bytes())
    handed = tmp_path / "handed.txt"
    browser = tmp_path / "browser"
    browser.write_text(f'#!/bin/sh\necho "$1" >> {handed}\n')
    browser.chmod(0o700)
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    environment = {**os.environ, "BROWSER": str(browser), "TMPDIR": str(temporary)}
    process = subprocess.Popen(
        [SVGSHADE, "studio", str(drawing), "--port", "0"], env=environment,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
    )  # fmt: skip
    try:
        wait_for("the browser handed the page", handed.exists, timeout=30)
        page = Path(handed.read_text().split()[0].removeprefix("file://"))
        assert page.parent.parent == temporary
        assert page.exists()
        os.killpg(process.pid, how)
        out, _ = process.communicate(timeout=20)
    finally:
        if process.poll() is None:
            process.kill()
    code, said = {signal.SIGINT: (0, "svgshade studio stopped"), signal.SIGTERM: (143, "svgshade: terminated")}.get(
        how, (129, "svgshade: hung up")
    )
    assert process.returncode == code, out
    assert said in out
    assert "Traceback" not in out
    assert "Task" not in out  # asyncio's "Task was destroyed but it is pending"
    assert not page.parent.exists()
    assert list(temporary.iterdir()) == []


def _listening(port: int) -> list[str]:
    """The local addresses listening on ``port`` (from /proc/net/tcp and tcp6)."""
    found = []
    for table, width in (("/proc/net/tcp", 8), ("/proc/net/tcp6", 32)):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.split(":")
            if int(hex_port, 16) == port and state == "0A":  # LISTEN
                if width == 8:
                    found.append(".".join(str(b) for b in reversed(bytes.fromhex(address))))
                else:
                    found.append(address)
    return found


def _other_addresses() -> list[str]:
    """This machine's IPv4 addresses other than the loopback."""
    done = subprocess.run(["hostname", "-I"], capture_output=True, text=True, check=False)
    return [a for a in done.stdout.split() if "." in a and not a.startswith("127.")]
