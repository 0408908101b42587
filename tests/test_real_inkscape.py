"""Against a real Inkscape 1.x (issue 14): Debian's ``inkscape``, run headless.

- The extension, installed in a throw-away profile, runs through Inkscape's own command
  line (``--actions``, under Xvfb: Inkscape 1.2 registers extension actions only with its
  window system up) and writes the Shading layer.
- Inkscape opens svgshade's outputs and lists the layer (``--query-all``).
- Inkscape's PNG export of an output matches resvg's render of it.

They skip, saying why, where Inkscape or Xvfb is missing; ``.ci/run`` installs both and sets
``SVGSHADE_REQUIRE`` so that in CI they never skip.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from helpers import FIXTURES, documented_blocks, program
from svgshade.io.render import render
from svgshade.io.safexml import parse_svg_bytes

pytestmark = pytest.mark.process
ROOT = Path(__file__).resolve().parent.parent
SVGSHADE = Path(sys.executable).with_name("svgshade")


def inkscape_env(tmp_path: Path) -> dict[str, str]:
    """Inkscape with a fresh profile holding the extension, and this checkout's svgshade on PATH."""
    profile = tmp_path / "profile"
    subprocess.run([SVGSHADE, "inkscape", "install", "--dir", profile / "extensions"], check=True, capture_output=True)
    return {
        **os.environ,
        "INKSCAPE_PROFILE_DIR": str(profile),
        "HOME": str(tmp_path),
        "PATH": f"{SVGSHADE.parent}{os.pathsep}{os.environ.get('PATH', '')}",
    }


def run_inkscape(args: list[str], env: dict[str, str], gui: bool = False) -> subprocess.CompletedProcess[str]:
    command = [program("inkscape"), *args]
    if gui:
        command = [program("xvfb-run"), "-a", program("inkscape"), "--with-gui", "--batch-process", *args]
    return subprocess.run(command, env=env, capture_output=True, text=True, timeout=180, check=False)


@pytest.mark.parametrize(
    ("fixture", "actions"),
    [
        ("marks.svg", "org.svgshade.shade.noprefs"),  # nothing selected: the svgshade layer's circles
        ("ball.svg", "select-by-id:ball;org.svgshade.shade.noprefs"),
    ],
)
def test_the_extension_runs_in_a_real_inkscape(tmp_path, fixture, actions):
    source = tmp_path / fixture
    source.write_bytes((ROOT / "tests" / "data" / "svg" / fixture).read_bytes())
    out = tmp_path / "out.svg"
    done = run_inkscape(
        [f"--actions={actions};export-filename:{out};export-do", str(source)], inkscape_env(tmp_path), gui=True
    )
    assert out.is_file(), done.stderr
    text = out.read_text()
    assert text.count('id="svgshade-shading"') == 1
    assert text.count('class="svgshade-shade"') == 1


@pytest.fixture
def shaded(tmp_path) -> Path:
    out = tmp_path / "shaded.svg"
    subprocess.run(
        [SVGSHADE, "shade", FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg", "-o", out, "--sun", "135,35",
         "--seed", "120,60", "--seed", "150,200", "--shadow", "120,130:126,160"],
        check=True, capture_output=True,
    )  # fmt: skip
    return out


def test_inkscape_opens_the_output_and_lists_the_shading_layer(tmp_path, shaded):
    done = run_inkscape(["--query-all", str(shaded)], inkscape_env(tmp_path))
    assert done.returncode == 0, done.stderr
    ids = [line.split(",")[0] for line in done.stdout.splitlines()]
    assert "svgshade-shading" in ids
    assert sum(1 for i in ids if i.startswith("path")) >= 3  # its shades and shadow have boxes
    done = run_inkscape(["--actions=select-by-id:svgshade-shading;query-width", str(shaded)], inkscape_env(tmp_path))
    assert float(done.stdout.strip().split(",")[0]) > 50  # a layer with width: it draws


def test_inkscapes_png_export_matches_resvgs_render(tmp_path, shaded):
    png = tmp_path / "inkscape.png"
    done = run_inkscape(
        [str(shaded), "--export-type=png", f"--export-filename={png}", "--export-width=240",
         "--export-background=#ffffff", "--export-background-opacity=1"],
        inkscape_env(tmp_path),
    )  # fmt: skip
    assert png.is_file(), done.stderr
    theirs = np.asarray(Image.open(png).convert("RGB")).astype(float)
    rgba = render(parse_svg_bytes(shaded.read_bytes(), shaded), 240).astype(float)
    ours = rgba[..., :3] * (rgba[..., 3:] / 255) + 255 * (1 - rgba[..., 3:] / 255)
    assert theirs.shape == ours.shape
    difference = np.abs(theirs - ours).mean(axis=-1)
    assert difference.mean() < 3.0  # anti-aliasing differs at edges, not what is drawn
    assert (difference > 64).mean() < 0.01
    shade = ours.mean(axis=-1) < 200
    assert shade.any()


def readme_inkscape_block() -> str:
    """The documentation's one ``shell`` block (docs/inkscape.md): the command line it
    documents for Inkscape."""
    (block,) = documented_blocks("shell")
    return block


def test_the_readmes_inkscape_command_line_runs_as_written(tmp_path):
    """The block, run by bash as a user would (HOME here, this checkout's svgshade on PATH):
    the extension installed where Inkscape looks, the head shaded, nothing in errors.txt.
    Then the same Inkscape line without svgshade on PATH: the error goes to errors.txt and
    the run ends (Inkscape's message box would wait for a click for ever)."""
    env = {k: v for k, v in os.environ.items() if k not in ("INKSCAPE_PROFILE_DIR", "XDG_CONFIG_HOME")}
    env |= {"HOME": str(tmp_path), "PATH": f"{SVGSHADE.parent}{os.pathsep}{env.get('PATH', '')}"}
    for name in ("xvfb-run", "inkscape"):
        program(name)  # skips, saying why, where one is missing
    block = readme_inkscape_block()
    done = subprocess.run(["bash", "-e", "-c", block], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    text = (tmp_path / "head.svg").read_text()
    assert text.count('id="svgshade-shading"') == 1
    assert text.count('class="svgshade-shade"') == 1
    inkscape_line = block[block.index("SVGSHADE_INKSCAPE_ERRORS") : block.index("\ntest ")].replace("\\\n", " ")
    (tmp_path / "head.svg").unlink()
    env["PATH"] = os.pathsep.join(p for p in env["PATH"].split(os.pathsep) if not (Path(p) / "svgshade").exists())
    done = subprocess.run(["bash", "-e", "-c", inkscape_line], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120, check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "errors.txt").read_text().splitlines() == [
        "svgshade is not on PATH: put its folder there (.venv/bin of svgshade's checkout, after make demo), "
        "then restart Inkscape"
    ]
    assert 'id="svgshade-shading"' not in (tmp_path / "head.svg").read_text()


#: Inkscape's own example drawings (Debian's inkscape package installs them; read in place,
#: never copied here): a tiling of translucent tiles, a car, the tiger, gradient meshes.
INKSCAPE_EXAMPLES = ("tesselation-P3.svg", "car.svgz", "tiger.svgz", "gallardo.svgz", "gradient-mesh-experimental.svgz")


@pytest.mark.parametrize("name", INKSCAPE_EXAMPLES)
def test_inkscapes_own_examples_list_their_areas_and_shade(name):
    """Real drawings of every kind Inkscape makes: each lists its areas (the tiling took over
    two minutes before translucent cuts went part by part) and its largest area shades."""
    import svgshade
    from svgshade.geometry.catalog import list_areas

    program("inkscape")  # the examples come with it
    path = Path("/usr/share/inkscape/examples") / name
    if not path.exists():
        pytest.skip(f"{path} is absent: this Inkscape package ships no examples")
    drawing = svgshade.read_svg(path)
    areas = list_areas(drawing)
    assert len(areas) > 10
    largest = max(areas, key=lambda a: a.size)
    shade = svgshade.build_shade(drawing, svgshade.Sun(135, 40), largest.point)
    assert 0 < shade.fraction < 1
    assert shade.geometry.within(largest.polygon.buffer(drawing.tolerance))


#: Drawings an artist opens in Inkscape and edits: flat art, glazes and clips, line art; and a
#: character built as Inkscape users build one, of shapes in nested transformed groups, one
#: clipped (its clip moves onto each child when it is ungrouped).
EDITED = ("twemoji/1f431.svg", "noto/1f60d.svg", "fluent/red-apple.svg", "streamline/bear-face.svg", "grouped")
GROUPED = (
    '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 240 240">'
    '<defs><clipPath id="upper"><rect x="-80" y="-90" width="160" height="62"/></clipPath></defs>'
    '<g transform="translate(120 130) rotate(-8)">'
    '<g transform="scale(1.1 0.95)">'
    '<circle cx="0" cy="0" r="80" fill="#f2b35e"/>'
    '<g clip-path="url(#upper)"><ellipse cx="0" cy="-40" rx="70" ry="45" fill="#e89f48"/></g>'
    '<rect x="-30" y="20" width="60" height="36" rx="14" fill="#fbe3c0"/>'
    "</g>"
    '<g transform="translate(0 -14)"><circle cx="-28" cy="0" r="9" fill="#3a2a20"/>'
    '<circle cx="28" cy="0" r="9" fill="#3a2a20"/></g>'
    "</g></svg>"
)


@pytest.mark.parametrize("name", EDITED)
def test_a_drawing_edited_in_inkscape_lists_and_shades_as_before(tmp_path, name):
    """What Inkscape's edits keep, svgshade keeps: every shape turned into a path (a circle into
    four arcs of Bezier curves) and every group ungrouped, three deep (each group's transform,
    opacity and clip pushed down into its children, as Inkscape does), the drawing lists the
    same areas (sizes within 1%: the curves are not quite circles) and its main areas take the
    same shades (IoU 0.98) as drawn. The oracle is the drawing as the artist first drew it."""
    import svgshade
    from helpers import iou
    from svgshade.geometry.catalog import list_areas

    drawn = FIXTURES / name
    if name == "grouped":
        drawn = tmp_path / "grouped.svg"
        drawn.write_text(GROUPED)
    edited = tmp_path / "edited.svg"
    ungroup = "select-all:all;selection-ungroup"
    actions = f"select-all:all;object-to-path;{ungroup};{ungroup};{ungroup};export-filename:{edited};export-do"
    done = run_inkscape([f"--actions={actions}", str(drawn)], os.environ.copy())
    assert edited.is_file(), done.stderr
    svg = "{http://www.w3.org/2000/svg}"
    groups = parse_svg_bytes(edited.read_bytes(), edited).iter(f"{svg}g")
    # Nothing left grouped but a clip's own shapes: the edit did what it says.
    assert all(any(a.tag == f"{svg}clipPath" for a in g.iterancestors()) for g in groups)
    before, after = (svgshade.Analysis(svgshade.read_svg(p)) for p in (drawn, edited))
    listed, relisted = ([e for e in list_areas(a) if e.size > 0.01 * list_areas(a)[0].size] for a in (before, after))
    assert [round(e.size) for e in relisted] == pytest.approx([round(e.size) for e in listed], rel=0.01)
    sun = svgshade.Sun(135, 40)
    for entry in listed[:4]:
        shade, reshade = (svgshade.build_shade(a, sun, entry.point).geometry for a in (before, after))
        if not (shade.is_empty and reshade.is_empty):
            assert iou(shade, reshade) >= 0.98, entry.point
