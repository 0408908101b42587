"""Live preview in a real Inkscape window (issue 14): Debian's ``inkscape`` on a virtual
screen (``Xvfb``), driven by ``xdotool`` as a person would drive it.

Inkscape opens the snowman with the head selected and the extension's dialog up
(``--with-gui --actions=select-by-id:...;org.svgshade.shade``). The test ticks "Live
preview", reads the shade off the screen, changes the sun's azimuth and reads it again,
then applies, saves with Ctrl+S, reruns with Extensions > Previous Extension (Alt+Q) and
saves again. The saved file must hold the Shading layer the command line writes for the
same click and light, once.

The dialog's widgets are found by their place in the dialog: Inkscape 1.2's extension
dialog puts "Live preview" at its bottom left and Apply and Close at its bottom right,
whatever the extension. Without a window manager, every window sits at the screen's origin.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageGrab
from scipy import ndimage

import helpers
from helpers import FIXTURES, program
from svgshade.io.safexml import parse_svg_bytes

pytestmark = pytest.mark.process
SVGSHADE = Path(sys.executable).with_name("svgshade")
SVG = "{http://www.w3.org/2000/svg}"
#: How long Inkscape may take to start, or to redraw after a preview, in seconds.
PATIENCE = 90


@dataclass(frozen=True)
class Box:
    """A window's place on the screen, in pixels."""

    x: int
    y: int
    width: int
    height: int


@dataclass
class Screen:
    """A virtual X display and the programs driving it."""

    display: str
    xdotool: str

    def run(self, *args: str) -> str:
        env = {**os.environ, "DISPLAY": self.display}
        done = subprocess.run([self.xdotool, *args], env=env, capture_output=True, text=True, timeout=30, check=False)
        return done.stdout

    def window(self, name: str, timeout: float = PATIENCE) -> str:
        """The id of the visible window whose title matches ``name`` (a regular expression)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            found = self.run("search", "--onlyvisible", "--name", name).split()
            if found:
                return found[0]
            time.sleep(0.5)
        raise AssertionError(f"no window named {name!r} within {timeout} s")

    def title(self, window: str) -> str:
        return self.run("getwindowname", window).strip()

    def box(self, window: str) -> Box:
        text = self.run("getwindowgeometry", "--shell", window)
        values = dict(line.split("=", 1) for line in text.split() if "=" in line)
        return Box(int(values["X"]), int(values["Y"]), int(values["WIDTH"]), int(values["HEIGHT"]))

    def click(self, window: str, x: int, y: int, repeat: int = 1) -> None:
        self.run("mousemove", "--window", window, str(x), str(y), "click", "--repeat", str(repeat), "1")

    def keys(self, *keys: str) -> None:
        self.run("key", *keys)

    def type(self, text: str) -> None:
        self.run("type", text)

    def grab(self) -> np.ndarray:
        """The whole screen, (height, width, 3) uint8 RGB."""
        image: Image.Image = ImageGrab.grab(xdisplay=self.display)
        return np.asarray(image.convert("RGB"))


@pytest.fixture
def screen() -> Iterator[Screen]:
    xvfb, xdotool = program("Xvfb"), program("xdotool")
    read, write = os.pipe()
    server = subprocess.Popen(
        [xvfb, "-displayfd", str(write), "-screen", "0", "1280x800x24", "-nolisten", "tcp"],
        pass_fds=(write,), stderr=subprocess.DEVNULL,
    )  # fmt: skip
    os.close(write)
    try:
        with os.fdopen(read) as numbers:
            display = ":" + numbers.readline().strip()
        yield Screen(display, xdotool)
    finally:
        server.kill()
        server.wait()


def wait_for(what: str, ready: Callable[[], bool], timeout: float = PATIENCE) -> None:
    helpers.wait_for(what, ready, timeout, every=0.5)


@dataclass
class Canvas:
    """The part of the screen right of the dialog, and how it looked before any shade."""

    screen: Screen
    left: int
    bottom: int
    before: np.ndarray

    def now(self) -> np.ndarray:
        return self.screen.grab()[: self.bottom, self.left :].astype(int)

    def darkened(self, image: np.ndarray) -> np.ndarray:
        """Where the page in ``image`` is darker than before by a shade's worth: (rows,
        columns) bool. Only the page (the white of ``before``, and what is drawn on it):
        outside it, GTK's scroll bars fade in and out."""
        pieces, _ = ndimage.label((self.before >= 250).all(axis=2))
        largest = np.bincount(pieces.ravel())[1:].argmax() + 1
        rows, columns = np.nonzero(pieces == largest)
        page = np.zeros(image.shape[:2], dtype=bool)
        page[rows.min() : rows.max() + 1, columns.min() : columns.max() + 1] = True
        return bool_mask(((self.before - image).sum(axis=2) > 60) & page)

    def shade_after(self, change: Callable[[], None], previous: np.ndarray | None) -> np.ndarray:
        """Make ``change`` and wait until the screen shows a new, settled shade: its mask."""
        change()
        found: list[np.ndarray] = []

        def settled() -> bool:
            mask = self.darkened(self.now())
            moved = previous is None or (mask ^ previous).sum() > 200
            found.append(mask)
            return bool(mask.sum() > 300 and moved and len(found) > 1 and (found[-2] == mask).all())

        wait_for("a shade on the canvas", settled)
        return found[-1]


def bool_mask(array: np.ndarray) -> np.ndarray:
    return np.asarray(array, dtype=bool)


def centre(mask: np.ndarray) -> tuple[float, float]:
    rows, columns = np.nonzero(mask)
    return float(columns.mean()), float(rows.mean())


def save(screen: Screen, main: str, document: Path) -> None:
    """Ctrl+S in the main window, and wait until the file has changed."""
    written = document.stat().st_mtime_ns
    screen.run("windowfocus", "--sync", main)
    screen.keys("ctrl+s")
    wait_for(
        "the document saved", lambda: document.stat().st_mtime_ns != written and not screen.title(main).startswith("*")
    )


def shade_d(path: Path) -> list[str]:
    """The ``d`` of every shade path in ``path``, all in its one Shading layer (a second
    one would come back from Inkscape with its id renamed: it is found by its label too)."""
    root = parse_svg_bytes(path.read_bytes(), path).getroot()
    label = "{http://www.inkscape.org/namespaces/inkscape}label"
    layers = [e for e in root.iter(f"{SVG}g") if e.get(label) == "Shading" or e.get("id") == "svgshade-shading"]
    assert [e.get("id") for e in layers] == ["svgshade-shading"]
    shades = [p for p in root.iter(f"{SVG}path") if p.get("class") == "svgshade-shade"]
    assert all(layers[0] in p.iterancestors() for p in shades)
    return [p.get("d") or "" for p in shades]


def test_live_preview_follows_the_light_and_apply_writes_the_command_line_layer(screen, tmp_path):
    inkscape = program("inkscape")
    original = FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg"
    document = tmp_path / "snowman.svg"
    document.write_bytes(original.read_bytes())
    profile = tmp_path / "profile"
    subprocess.run([SVGSHADE, "inkscape", "install", "--dir", profile / "extensions"], check=True, capture_output=True)
    env = {
        **os.environ, "DISPLAY": screen.display, "HOME": str(tmp_path), "INKSCAPE_PROFILE_DIR": str(profile),
        "PATH": f"{SVGSHADE.parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }  # fmt: skip
    app = subprocess.Popen(
        [inkscape, "--with-gui", "--actions=select-by-id:circle2;org.svgshade.shade", str(document)],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    try:
        main = screen.window(r"snowman\.svg - Inkscape")
        dialog = screen.window(r"^Shade$")
        box = screen.box(dialog)
        canvas = Canvas(screen, box.width, box.height, np.zeros(0))
        grabs = [canvas.now()]

        def drawn() -> bool:  # the page is up, and two looks a moment apart agree
            grabs.append(canvas.now())
            return bool((grabs[-1] == grabs[-2]).all() and (grabs[-1] >= 250).all(axis=2).sum() > 20000)

        wait_for("the drawing on the canvas", drawn)
        canvas.before = grabs[-1]

        # Tick "Live preview": the head's shade appears, away from the sun (azimuth 135).
        live_preview = (24, box.height - 58)
        lit_135 = canvas.shade_after(lambda: screen.click(dialog, *live_preview), None)
        # The sun's azimuth, typed into its field: the shade moves to the other side.
        azimuth = (box.width - 86, 114)

        def to_315() -> None:
            screen.click(dialog, *azimuth, repeat=3)
            screen.keys("ctrl+a")
            screen.type("315")
            screen.keys("Tab")

        lit_315 = canvas.shade_after(to_315, lit_135)
        (x135, y135), (x315, y315) = centre(lit_135), centre(lit_315)
        # Azimuth 0 is light from the right and 90 from the top of the screen
        # (svgshade.light.Sun): at 135 the light comes from the upper left and the shade
        # lies lower right; at 315, the other way round.
        assert x135 > x315 + 10
        assert y135 > y315 + 10
        for mask in (lit_135, lit_315):
            rows, columns = np.nonzero(mask)
            assert np.ptp(rows) < 90  # on the head (96 units at 79%), nowhere else
            assert np.ptp(columns) < 90

        # Apply, close, save.
        screen.click(dialog, box.width - 46, box.height - 20)
        wait_for("the document marked changed", lambda: screen.title(main).startswith("*"))
        screen.click(dialog, box.width - 135, box.height - 20)
        save(screen, main, document)
        applied = shade_d(document)
        # Again, with the same settings and selection (Extensions > Previous Extension):
        # the layer is replaced, not added to.
        screen.keys("alt+q")
        wait_for("the rerun", lambda: screen.title(main).startswith("*"))
        save(screen, main, document)
        rerun = shade_d(document)
    finally:
        app.kill()
        app.wait()

    expected = tmp_path / "cli.svg"
    subprocess.run(
        [SVGSHADE, "shade", original, "-o", expected, "--sun", "315,40", "--seed", "id:circle2",
         "--color", "#1d1a3a", "--opacity", "0.4", "--paint", "palette"],  # the dialog's defaults
        check=True, capture_output=True,
    )  # fmt: skip
    assert applied == rerun == shade_d(expected)
