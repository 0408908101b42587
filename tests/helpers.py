"""Helpers the tests share: tiny SVG builders, Eq. 1, ink masks."""

from __future__ import annotations

import math
import os
import re
import time
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from svgshade.animation.animate import Entry
from svgshade.shading.engine import Shade
from svgshade.shading.shadow import Shadow

T = TypeVar("T")

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT / "fixtures"
#: The share of each property test's examples a run draws: ``make test`` draws half
#: (SVGSHADE_EXAMPLES=0.5), ``make test-slow`` and a plain ``pytest`` all of them.
EXAMPLES_SHARE = float(os.environ.get("SVGSHADE_EXAMPLES", "1"))


def examples(full: int) -> int:
    """A property test's example count in this run: its ``full`` count, times :data:`EXAMPLES_SHARE`
    (at least 20, so that a quick run still draws every kind its strategies draw)."""
    return max(20, round(full * EXAMPLES_SHARE)) if EXAMPLES_SHARE < 1 else full


#: Real drawings and animations beside the checkout (../shared/corpus, see its README.md;
#: SVGSHADE_CORPUS names another place). Repository-snapshot material there (Kenney, Tux
#: Paint, Lottie) is read from there, never copied into the project.
CORPUS = Path(os.environ.get("SVGSHADE_CORPUS", ROOT.parent / "shared" / "corpus"))


def corpus(relative: str) -> Path:
    """A file or folder of the shared corpus; the test is skipped, saying why, without it."""
    path = CORPUS / relative
    if not path.exists():
        pytest.skip(f"{path} is absent: the shared corpus (../shared/corpus) is read in place, never copied here")
    return path


def documentation() -> list[Path]:
    """The README, then the documentation's pages in the site's order (``mkdocs.yml``'s nav,
    the home page being the README): their examples run as tests in this order, in one folder."""
    import yaml

    nav = yaml.safe_load((ROOT / "mkdocs.yml").read_text())["nav"]
    pages = [entry if isinstance(entry, str) else next(iter(entry.values())) for entry in nav]
    return [ROOT / "README.md", *(ROOT / "docs" / page for page in pages if page != "index.md")]


def documented_blocks(kind: str) -> list[str]:
    """Every fenced ``kind`` block of the documentation, in its order."""
    import re

    return [b for page in documentation() for b in re.findall(rf"```{kind}\n(.*?)```", page.read_text(), flags=re.S)]


def drawing_file(name: str) -> Path:
    """A test drawing by name: ``kenney/...`` from the shared corpus, the rest from fixtures/."""
    if name.startswith("kenney/"):
        return corpus("kenney-platformer/" + name.removeprefix("kenney/"))
    return FIXTURES / name


SVG_HEAD = (
    '<svg xmlns="http://www.w3.org/2000/svg" '
    'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
    'xmlns:xlink="http://www.w3.org/1999/xlink" {size}>'
)


def svg_text(body: str, viewbox: str = "0 0 200 200", size: str | None = None) -> str:
    """A complete SVG document around ``body``."""
    w, h = viewbox.split()[2:]
    size = size or f'width="{w}" height="{h}"'
    return SVG_HEAD.format(size=f'{size} viewBox="{viewbox}"') + body + "</svg>"


def svg_parts(text: str) -> tuple[str, str]:
    """A whole SVG document's opening ``<svg ...>`` tag and what it draws (all between that tag
    and the closing one), to wrap the drawing in a group of one's own."""
    opening = re.search(r"<svg[^>]*>", text)
    assert opening is not None
    return opening.group(0), text[opening.end() : text.rindex("</svg>")]


def viewbox_of(svg_tag: str) -> tuple[float, float, float, float]:
    """The viewBox (x, y, width, height) an ``<svg ...>`` tag or a document declares."""
    found = re.search(r'<svg[^>]*viewBox="([^"]+)"', svg_tag)
    assert found is not None
    x, y, w, h = (float(v) for v in found.group(1).replace(",", " ").split())
    return x, y, w, h


def iou(a: BaseGeometry, b: BaseGeometry) -> float:
    """Intersection over union of two polygonal geometries, 0 when both are empty. The union's
    area is ``|a| + |b| - |a & b|`` (exact for polygons), so only one overlay is computed, and
    none for two geometries equal vertex for vertex (the same shade from two clicks): 1."""
    if a.equals_exact(b, tolerance=0.0):
        return 1.0 if a.area > 0 else 0.0
    common = a.intersection(b).area
    union = a.area + b.area - common
    return common / union if union > 0 else 0.0


def eq1_fraction(elevation: float) -> float:
    """(1 - cos theta) / 2 for a sun at this elevation (degrees)."""
    return (1.0 - math.cos(math.radians(90.0 - elevation))) / 2.0


def assert_one_clean_shade(shade: Shade) -> None:
    """Issue 23's clean shade: its pieces never overlap (a valid geometry), and no two lie
    closer than 1% of its size unless something the area excludes (ink, a detail drawn on
    top) lies between them: the shortest line from one to the other leaves the area."""

    geometry = shade.geometry
    assert geometry.is_valid, f"{shade.name}: pieces overlap"
    pieces = list(shapely.get_parts(geometry))
    if len(pieces) < 2:
        return
    x0, y0, x1, y1 = geometry.bounds
    near = 0.01 * math.hypot(x1 - x0, y1 - y0)
    free = shade.area.polygon
    for i, a in enumerate(pieces):
        for b in pieces[i + 1 :]:
            if a.distance(b) >= near:
                continue
            gap = shapely.shortest_line(a, b)
            assert gap.length == 0 or not free.covers(gap), f"{shade.name}: a crack at {gap.centroid}"


def assert_a_crescent_under_its_details(shade: Shade) -> None:
    """The shade is its form's crescent where the area shows: the form's own region facing
    away (its surface's, clipped to its silhouette) comes in pieces that each reach the form's
    rim, as a crescent's do (a patch on the lit side of an eye or a spot, or a band along a
    stripe, would not), and the shade lies in it. The form is the area's outline with its
    details filled in, or run on under what is drawn over it: under the shapes in front, and
    under the veils that cut the paint into areas."""
    form = shade.area.form.silhouette
    assert isinstance(form, Polygon)
    facing_away = shapely.intersection(shade.area.form.surface.region(shade.light), form)
    rim = form.exterior.buffer(shade.area.pixel * 2)
    for piece in shapely.get_parts(facing_away):
        if piece.area > 1e-4 * form.area:  # the contour's crumbs where the surface grazes the light
            assert piece.intersects(rim), f"a patch away from the rim at {piece.representative_point()}"
    assert shade.geometry.difference(facing_away.buffer(shade.area.pixel)).area < 1e-6 * form.area


def dark_pixels(rgba: np.ndarray, threshold: int = 60) -> np.ndarray:
    """Mask of near-black, opaque pixels (the ink of the test drawings)."""
    rgb = rgba[..., :3].astype(int)
    return (rgb.max(axis=-1) < threshold) & (rgba[..., 3] > 250)


def built(entry: Entry) -> Shade | Shadow:
    """What a job run built for one shade or shadow in one frame (it was not lost)."""
    assert entry.item is not None, f"{entry.name}: {entry.status}"
    return entry.item


#: Programs some tests need (``inkscape``, ``xvfb-run``). Listed in ``SVGSHADE_REQUIRE``
#: (``.ci/run`` lists them), a missing one fails the test instead of skipping it: CI
#: never skips them.
REQUIRED = set(os.environ.get("SVGSHADE_REQUIRE", "").split())


def program(name: str) -> str:
    """The path of program ``name``; the test skips, saying why, when it is missing (and
    fails when ``SVGSHADE_REQUIRE`` names it)."""
    import shutil

    found = shutil.which(name)
    if found is None:
        message = f"{name} is not installed (Debian: apt-get install {DEBIAN_PACKAGES.get(name, name)})"
        if name in REQUIRED:
            pytest.fail(message + ", and SVGSHADE_REQUIRE says it must be here")
        pytest.skip(message)
    return found


DEBIAN_PACKAGES = {"xvfb-run": "xvfb", "Xvfb": "xvfb"}


def wait_for(what: str, ready: Callable[[], T], timeout: float, every: float = 0.05) -> T:
    """Poll ``ready()`` every ``every`` seconds until it gives something truthy, and return
    that; fail naming ``what`` after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while True:
        found = ready()
        if found:
            return found
        if time.monotonic() > deadline:
            raise AssertionError(f"{what}: not within {timeout} s")
        time.sleep(every)


def ball_shape(frame: int) -> tuple[float, float, float, float]:
    """(cx, cy, rx, ry) of the squash-and-stretch ball in frames 1-12: squashed on the
    ground in 1-2, a circle of 40 from 3 on, thrown along an arc."""
    if frame <= 2:
        return (70.0, 245.4, 46.2, 34.6)
    t = (frame - 3) / 9
    return (90 + 300 * t, 240 - 180 * math.sin(math.pi * t * 0.9), 40.0, 40.0)


def write_ball(folder: Path) -> Path:
    """The squash-and-stretch ball's 12 frames and its job (one click on frame 1): the
    paper's test alone loses the shade at frame 3, correspondence carries it."""
    (folder / "frames").mkdir()
    for f in range(1, 13):
        cx, cy, rx, ry = ball_shape(f)
        body = f'<ellipse cx="{cx}" cy="{cy}" rx="{rx}" ry="{ry}" fill="#e33" stroke="#000" stroke-width="2"/>'
        (folder / "frames" / f"ball_{f:02d}.svg").write_text(svg_text(body, "0 0 480 300"))
    job = folder / "job.yaml"
    job.write_text(
        "frames: frames/ball_*.svg\noutput: out\n"
        "light:\n  keyframes:\n    - {frame: 1, sun: {azimuth: 135, elevation: 60}}\n"
        "    - {frame: 12, sun: {azimuth: 135, elevation: 20}}\n"
        "shades:\n  - {name: ball, seeds: [{frame: 1, at: [70, 245]}]}\n"
    )
    return job


def eroded(mask: np.ndarray) -> np.ndarray:
    """Pixels of ``mask`` (rows, columns, bool) whose 8 neighbours are in it too: a render's
    antialiased edges left out."""
    out = mask.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            out &= np.roll(np.roll(mask, dy, axis=0), dx, axis=1)
    return out
