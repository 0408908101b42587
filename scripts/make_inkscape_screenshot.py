"""The README's Inkscape screenshot, taken from the real Inkscape in Xvfb: ``make docs``.

Shades the snowman as Inkscape 1.2 saved it with the extension, run by Inkscape itself
(Extensions > Shading > Shade on the selected head and left body stroke, through ``--actions``), opens
the result in Inkscape on a virtual display and grabs the window (Pillow's X11 grab).
Needs ``inkscape`` and ``Xvfb`` (Debian: inkscape, xvfb); says so and stops without them.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import ImageGrab

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"  # where the README's pictures live
DISPLAY = ":73"


def main() -> int:
    inkscape, xvfb = shutil.which("inkscape"), shutil.which("Xvfb")
    if inkscape is None or xvfb is None:
        print("the Inkscape screenshot needs inkscape and Xvfb (Debian: apt-get install inkscape xvfb)")
        return 1
    svgshade = Path(sys.executable).with_name("svgshade")
    with tempfile.TemporaryDirectory() as tmp:
        shaded = Path(tmp) / "snowman.svg"
        profile = Path(tmp) / "profile"
        subprocess.run([svgshade, "inkscape", "install", "--dir", profile / "extensions"], check=True)
        env = {
            **os.environ, "DISPLAY": DISPLAY, "HOME": tmp, "INKSCAPE_PROFILE_DIR": str(profile),
            "PATH": f"{svgshade.parent}{os.pathsep}{os.environ.get('PATH', '')}",
        }  # fmt: skip
        server = subprocess.Popen([xvfb, DISPLAY, "-screen", "0", "1280x800x24"], stderr=subprocess.DEVNULL)
        try:
            time.sleep(1)
            actions = f"select-by-id:circle2,body-left;org.svgshade.shade.noprefs;export-filename:{shaded};export-do"
            subprocess.run(
                [inkscape, "--with-gui", "--batch-process", f"--actions={actions}",
                 str(ROOT / "fixtures/inkscape/snowman-inkscape-1.2.svg")],
                env=env, check=True, capture_output=True, timeout=180,
            )  # fmt: skip
            app = subprocess.Popen(
                [inkscape, str(shaded)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
            )
            try:
                time.sleep(15)  # Inkscape's first start builds its font cache
                image = ImageGrab.grab(xdisplay=DISPLAY)
            finally:
                app.kill()
        finally:
            server.kill()
    pixels = np.asarray(image.convert("RGB"))
    rows = np.nonzero(pixels.max(axis=(1, 2)) > 0)[0]  # the window, without the empty screen below
    image.crop((0, 0, image.width, int(rows.max()) + 1)).save(DOCS / "inkscape.png", optimize=True)
    print(DOCS / "inkscape.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
