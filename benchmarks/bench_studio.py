"""The studio's live relight: 10 shades on 400-vertex outlines, the light turned a full circle.

The drawing: ten wobbly blobs (five lobes each, 400 vertices an outline), one shade
clicked in each. Timed on the server: a light change and the frame's view (every shade
rebuilt from its click, as path data for the page), at 36 suns round the circle (the work
depends on the direction: a lobed outline has more shade lines under some lights), in one
process and on every core (:class:`svgshade.apps.relight.RelightPool`). The aim: at most 16 ms,
60 a second.

In the page (when Debian's Chromium is here, driven by Playwright): a drag on the sphere,
from sending the light to the shades being in the page's DOM at the next frame the browser
draws, over the WebSocket of a real ``svgshade studio``. The aim: within 50 ms.

Run: ``make bench`` (all benchmarks, into docs/benchmarks.md) or ``python -m benchmarks.bench_studio``.
"""

from __future__ import annotations

import math
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from statistics import median
from typing import Any

from svgshade.apps.studio import Session
from svgshade.apps.variations import default_workers
from svgshade.light import Sun

from .common import lobed_ring, machine, main_of, measured_on

SIZES = {"smoke": (2, 4, False), "full": (10, 36, True)}  # shades, suns, in the page too
REPEAT = {"smoke": 1, "full": 5}
VERTICES = 400
AIM_SERVER_MS = 16.0
AIM_PAGE_MS = 50.0


def blobs(count: int) -> tuple[str, list[tuple[float, float]]]:
    """The drawing and each blob's centre: ``count`` lobed blobs of :data:`VERTICES` points."""
    parts, centres = [], []
    for i in range(count):
        cx, cy = 60 + 110 * (i % 5), 60 + 120 * (i // 5)
        ring = [f"{x:.2f},{y:.2f}" for x, y in lobed_ring(VERTICES, cx, cy)]
        parts.append(f'<path d="M{" L".join(ring)} Z" fill="#f4e0c0" stroke="#000" stroke-width="2"/>')
        centres.append((float(cx), float(cy)))
    rows = math.ceil(count / 5)
    svg = f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 560 {120 * rows + 20}">{"".join(parts)}</svg>'
    return svg, centres


def _turn(session: Session, suns: int, repeat: int) -> list[float]:
    """Milliseconds a relight took at each of ``suns`` suns round the circle: the best of
    ``repeat`` turns, light by light (this machine is shared, and its runs vary)."""
    for azimuth in (0.0, 180.0):  # the areas found and kept (they do not depend on the light)
        session.set_light(1, Sun(azimuth, 40))
        session.view(1)
    best = [math.inf] * suns
    for _ in range(repeat):
        for k in range(suns):
            start = time.perf_counter()
            session.set_light(1, Sun(k * 360 / suns, 40))
            session.view(1)
            best[k] = min(best[k], (time.perf_counter() - start) * 1000)
    return best


def measure(size: str) -> dict[str, Any]:
    count, suns, in_page = SIZES[size]
    svg, centres = blobs(count)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "blobs.svg"
        path.write_text(svg)
        session = Session.open(path)
        for centre in centres:
            session.add(1, "seed", (centre,))
        here = _turn(session, suns, REPEAT[size])
        workers = default_workers()
        session.use_every_core(workers)
        try:
            pooled = _turn(session, suns, REPEAT[size])
        finally:
            session.close()
        page = _in_page(path, centres) if in_page else None
    return {
        "machine": machine(), "repeat": REPEAT[size], "shades": count, "vertices": VERTICES, "suns": suns,
        "workers": workers,
        "here_ms": {"median": median(here), "worst": max(here)},
        "pool_ms": {"median": median(pooled), "worst": max(pooled)},
        "page_ms": page,
    }  # fmt: skip


def _in_page(path: Path, centres: list[tuple[float, float]]) -> dict[str, Any] | None:
    """A drag on the sphere in a real Chromium: the median and worst relight as the page
    measures it (window.svgshadeStats), or ``None`` without Chromium or Playwright."""
    chromium = shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return None
    if chromium is None:
        return None
    svgshade = Path(sys.executable).with_name("svgshade")
    process = subprocess.Popen(
        [svgshade, "studio", path, "--no-browser", "--port", "0"], stdout=subprocess.PIPE, text=True
    )
    try:
        assert process.stdout is not None
        url = re.search(r"http://\S+", process.stdout.readline()).group(0)  # type: ignore[union-attr]
        flags = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking", "--disable-sync"]
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=chromium, args=flags)
            page = browser.new_page(viewport={"width": 1200, "height": 800})
            page.goto(url)
            _wait(page, "() => document.querySelector('#drawing').getAttribute('href')")
            for i, centre in enumerate(centres):
                x, y = page.evaluate(
                    "([x, y]) => { const m = document.getElementById('view').getScreenCTM();"
                    " const p = new DOMPoint(x, y).matrixTransform(m); return [p.x, p.y]; }",
                    list(centre),
                )
                page.mouse.click(x, y)
                _wait(page, f"() => document.querySelectorAll('#shades path').length === {i + 1}")
            box = page.locator("#sphere").bounding_box()
            assert box is not None
            cx, cy, r = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2, box["width"] / 2 - 4
            page.mouse.move(cx + r, cy)
            page.mouse.down()
            for k in range(72):  # round the sphere twice, near its rim
                a = 2 * math.pi * k / 36
                page.mouse.move(cx + 0.8 * r * math.cos(a), cy - 0.8 * r * math.sin(a))
                time.sleep(0.03)
            page.mouse.up()
            time.sleep(0.5)
            relights = page.evaluate("() => window.svgshadeStats.relights.map(r => r.ms)")
            browser.close()
    finally:
        process.send_signal(signal.SIGINT)
        process.communicate(timeout=20)
    return {"median": median(relights), "worst": max(relights), "count": len(relights)}


def _wait(page: Any, script: str, timeout: float = 30.0) -> None:
    deadline = time.monotonic() + timeout
    while not page.evaluate(script):
        if time.monotonic() > deadline:
            raise TimeoutError(script)
        time.sleep(0.05)


def table(result: dict[str, Any]) -> str:
    """The Speed page's lines on the studio's relight."""

    def row(name: str, ms: dict[str, float] | None, aim: float) -> str:
        if ms is None:
            return f"| {name} | not measured (no Chromium) | | |"
        verdict = "met" if ms["median"] <= aim else "**not met**"
        return f"| {name} | {ms['median']:.1f} ms | {ms['worst']:.1f} ms | {aim:g} ms: {verdict} |"

    return "\n".join(
        [
            measured_on(result),
            "",
            f"{result['shades']} shades on {result['vertices']}-vertex outlines; {result['suns']} suns round the "
            "circle (each light's best run).",
            "",
            "| relight | median | worst | aim |",
            "| --- | ---: | ---: | --- |",
            row("on the server, one process", result["here_ms"], AIM_SERVER_MS),
            row(f"on the server, {result['workers']} processes (the studio's way)", result["pool_ms"], AIM_SERVER_MS),
            row("in the page: light sent to shades drawn (Chromium)", result["page_ms"], AIM_PAGE_MS),
        ]
    )


if __name__ == "__main__":
    sys.exit(main_of(measure, table))
