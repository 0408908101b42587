"""The Inkscape extension (issue 14) under inkex's own tester: its effect on fixture documents
(``tests/data/svg``) compared with stored references (``tests/data/refs``).

The references are regenerated, after a deliberate change, with
``EXPORT_COMPARE=1 .venv/bin/python -m pytest tests/test_inkscape_extension.py`` (inkex's
convention); the tests then fail until the new files are reviewed and renamed from
``.export`` as inkex says.

In the comparisons the extension runs in this process, as inkex's tester runs it, and so does
the svgshade command it starts (tests/inprocess.py). The tests marked ``process`` run the
script as Inkscape does, and the real ``svgshade`` command of this checkout, found on PATH.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from inprocess import SCRIPT, InProcessSubprocess, effect_output
from inprocess import extension as extension_script

# inkex sets numpy to raise on invalid values when imported (inkex/paths): the errstate
# keeps that to the import, not to every test this worker runs afterwards.
with np.errstate():
    from inkex.tester import ComparisonMixin, TestCase
    from inkex.tester.filters import CompareNumericFuzzy

ROOT = Path(__file__).resolve().parent.parent


extension = extension_script()


@pytest.fixture(autouse=True)
def svgshade_in_process(request, monkeypatch):
    """The extension's svgshade run in this process, unless the test runs the script itself."""
    if request.node.get_closest_marker("process") is None:
        monkeypatch.setattr(extension, "subprocess", InProcessSubprocess)


# The extension finds svgshade on PATH, as in Inkscape: this checkout's own command.
os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"


class TestShadeSelected(ComparisonMixin, TestCase):
    """Extensions > Shading > Shade...: each selected object's centre is a click."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/ball.svg"
    comparisons = (
        ("--id=ball", "--light=sun", "--azimuth=135", "--elevation=40"),
        (
            "--id=ball",
            "--light=point",
            "--x=40",
            "--y=40",
            "--z=80",
            "--color=#802020",
            "--opacity=0.6",
            "--paint=overlay",
        ),
        ("--id=ball", "--concave=true", "--azimuth=0", "--elevation=30"),
        ("--id=ball", "--tones=shadow,shadow2,highlight", "--paint=palette", "--trace=true"),
        ("--id=ball", "--azimuth=135", "--elevation=35", "--fill=true", "--fill_azimuth=45", "--fill_elevation=35"),
    )
    compare_filters = (CompareNumericFuzzy(),)


class TestShadowDrag(ComparisonMixin, TestCase):
    """A selected line is a shadow drag (and is not ink while shading)."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/chin.svg"
    comparisons = (("--id=chin", "--id=drag", "--azimuth=90", "--elevation=45"),)
    compare_filters = (CompareNumericFuzzy(),)


class TestCastShadows(ComparisonMixin, TestCase):
    """Cast shadows ticked: the head, drawn over the neck, shades it under the chin."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/head.svg"
    comparisons = (("--id=head", "--id=neck", "--azimuth=90", "--elevation=50", "--cast_shadows=true"),)
    compare_filters = (CompareNumericFuzzy(),)


class TestCastShadowsInFrames(ComparisonMixin, TestCase):
    """Cast shadows ticked in Shade animation: every frame's head shades its neck."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/heads.svg"
    comparisons = (("--mode=animation", "--azimuth=90", "--elevation=50", "--cast_shadows=true"),)
    compare_filters = (CompareNumericFuzzy(),)


class TestShadeMarks(ComparisonMixin, TestCase):
    """Nothing selected: the circles of the svgshade layer are the clicks."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/marks.svg"
    comparisons = (("--azimuth=200", "--elevation=25"),)
    compare_filters = (CompareNumericFuzzy(),)


class TestShadeAnimation(ComparisonMixin, TestCase):
    """Extensions > Shading > Shade animation...: every frame layer gets its Shading layer."""

    effect_class = extension.ShadeExtension
    compare_file = "svg/frames.svg"
    comparisons = (
        ("--mode=animation", "--azimuth=135", "--elevation=60"),
        ("--mode=animation", "--azimuth=135", "--elevation=60", "--keyframes=true", "--last_elevation=20"),
        (
            "--mode=animation",
            "--azimuth=135",
            "--elevation=40",
            "--keyframes=true",
            "--last_elevation=20",
            "--fill=true",
        ),
    )
    compare_filters = (CompareNumericFuzzy(),)


def _run(args, source: Path) -> tuple[int, str]:
    """Run the extension as Inkscape does (arguments, then the input file) and return its
    exit status and stderr (what Inkscape's message box shows)."""
    import subprocess

    done = subprocess.run(
        [sys.executable, str(SCRIPT), *args, str(source)], capture_output=True, text=True, check=False, timeout=120
    )
    return done.returncode, done.stderr


def test_a_rerun_replaces_the_shading_layer(tmp_path):
    (tmp_path / "once.svg").write_bytes(effect_output("--id=ball", ROOT / "tests/data/svg/ball.svg"))
    text = effect_output("--id=ball", "--azimuth=0", tmp_path / "once.svg").decode()
    assert text.count('id="svgshade-shading"') == 1
    assert text.count('class="svgshade-shade"') == 1
    assert 'id="ball"' in text  # the drawing itself is kept


@pytest.mark.process
def test_an_error_is_the_commands_own_line_naming_the_document(tmp_path):
    source = tmp_path / "open.svg"
    source.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"'
        ' width="200" height="200" viewBox="0 0 200 200" sodipodi:docname="open.svg">'
        '<path id="arc" d="M40,100 A60,60 0 1 1 100,160" fill="none" stroke="#000" stroke-width="2"/>'
        '<rect id="r" x="95" y="95" width="10" height="10" fill="none" stroke="none"/></svg>'
    )
    code, err = _run(["--id=r"], source)
    assert code != 0
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("svgshade: error: open.svg")
    assert "id:r: the element encloses no area of the drawing" in lines[0]
    assert "Traceback" not in err


@pytest.mark.process
def test_without_svgshade_on_path_it_says_so_in_one_line(tmp_path):
    import subprocess

    env = {**os.environ, "PATH": str(tmp_path)}  # nothing there
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--id=ball", str(ROOT / "tests/data/svg/ball.svg")],
        capture_output=True, text=True, env=env, check=False, timeout=60,
    )  # fmt: skip
    assert done.returncode != 0
    assert done.stderr.strip() == extension.NOT_FOUND


@pytest.mark.process
def test_with_an_errors_file_the_error_goes_there_and_nothing_to_stderr(tmp_path):
    """For a batch run: anything on stderr opens Inkscape's message box, which waits for a
    click. A relative name is from the shell's folder (Inkscape runs the script in its own)."""
    import subprocess

    env = {**os.environ, "PATH": str(tmp_path), extension.ERRORS_ENV: "errors.txt", "PWD": str(tmp_path)}
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--id=ball", str(ROOT / "tests/data/svg/ball.svg")],
        capture_output=True, text=True, env=env, check=False, timeout=60, cwd=ROOT,
    )  # fmt: skip
    assert done.returncode == 0
    assert done.stderr == ""
    assert (tmp_path / "errors.txt").read_text() == extension.NOT_FOUND + "\n"
    assert 'id="svgshade-shading"' not in done.stdout  # the document left as it was (inkex writes none)


@pytest.mark.parametrize("platform", ["linux", "darwin", "win32"])
def test_the_extension_installs_where_inkscape_looks(tmp_path, run, platform):
    from svgshade.apps.extension import EXTENSION_FILES, user_extensions_folder

    env = {"HOME": "/home/u", "APPDATA": "C:/Users/u/AppData/Roaming"}
    expected = {
        "linux": Path("/home/u/.config/inkscape/extensions"),
        "darwin": Path("/home/u/Library/Application Support/org.inkscape.Inkscape/config/inkscape/extensions"),
        "win32": Path("C:/Users/u/AppData/Roaming/inkscape/extensions"),
    }[platform]
    assert user_extensions_folder(platform, env) == expected
    code, out, err = run("inkscape", "install", "--dir", tmp_path / "ext")
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "ext").iterdir()) == sorted(EXTENSION_FILES)
    assert "restart Inkscape" in out


def test_a_relative_xdg_config_home_is_ignored():
    """The XDG spec: a relative ``XDG_CONFIG_HOME`` is invalid, and ``~/.config`` is used."""
    from svgshade.apps.extension import user_extensions_folder

    assert user_extensions_folder("linux", {"HOME": "/home/u", "XDG_CONFIG_HOME": "conf"}) == Path(
        "/home/u/.config/inkscape/extensions"
    )
    assert user_extensions_folder("linux", {"HOME": "/home/u", "XDG_CONFIG_HOME": "/x/conf"}) == Path(
        "/x/conf/inkscape/extensions"
    )


def test_a_failed_install_leaves_no_half_extension(tmp_path, run):
    """The script's place is taken (a folder there): the install fails in one line, and no
    menu entry is left without its script; an earlier copy's menu entries stay as they were."""
    from svgshade.apps.extension import EXTENSION_FILES

    target = tmp_path / "ext"
    (target / "svgshade_inkscape.py").mkdir(parents=True)
    code, _, err = run("inkscape", "install", "--dir", target)
    assert code == 1
    assert "the output is a folder, not a file" in err
    assert sorted(p.name for p in target.iterdir()) == ["svgshade_inkscape.py"]
    (target / "svgshade_inkscape.py").rmdir()
    assert run("inkscape", "install", "--dir", target)[0] == 0
    script = target / "svgshade_inkscape.py"
    assert script.stat().st_mode & 0o100  # executable
    assert sorted(p.name for p in target.iterdir()) == sorted(EXTENSION_FILES)


def test_the_extension_replaces_only_svgshades_own_shading_layers():
    """The extension takes away earlier Shading layers before it adds the new ones: only
    svgshade's own (marked, or exactly its id and label), never a user's element whose id
    merely begins the same."""
    from lxml import etree

    ink = "http://www.inkscape.org/namespaces/inkscape"

    marked = etree.Element("g", {"id": "whatever", "data-svgshade": "shading"})
    layer: dict[str | bytes | etree.QName, str | bytes | bytearray | etree.QName] = {
        f"{{{ink}}}groupmode": "layer",
        f"{{{ink}}}label": "Shading",
    }
    legacy = etree.Element("g", {"id": "svgshade-shading-3", **layer})
    users = [
        etree.Element("g", {"id": "svgshade-shading-notes"}),
        etree.Element("g", {"id": "svgshade-shadingX", **layer}),
        etree.Element("g", {"id": "svgshade-shading", f"{{{ink}}}label": "Shading"}),  # not a layer
    ]
    assert extension._is_shading_layer(marked)
    assert extension._is_shading_layer(legacy)
    assert not any(extension._is_shading_layer(e) for e in users)


#: A face with a fold line drawn inside it (creases fold it), and a head on its neck drawn as
#: one outline (parts part it at the chin): each shape's id is "face".
TICKED_DRAWINGS = {
    "creases": '<circle id="face" cx="100" cy="100" r="60" fill="#ffe0c0" stroke="#000" stroke-width="2"/>'
    '<path d="M 55 100 H 145" fill="none" stroke="#000" stroke-width="2"/>',
    "parts": '<path id="face" d="M 88 112 A 45 45 0 1 1 112 112 L 112 185 L 88 185 Z" fill="#ffe0c0" stroke="#000"'
    ' stroke-width="2"/>',
}


@pytest.mark.parametrize(("tick", "sun"), [("creases", "270,40"), ("parts", "135,40")])
def test_the_creases_and_parts_ticks_shade_as_the_command_line_does(tmp_path, run, tick, sun):
    """The shape selected, its tick ticked: the Shading layer's shade is the one
    ``svgshade shade --creases`` (or ``--parts``) writes, and not the plain one."""
    from svgshade.io.safexml import parse_svg_bytes

    drawing = tmp_path / f"{tick}.svg"
    drawing.write_text(
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 200" width="200" height="200">'
        f"{TICKED_DRAWINGS[tick]}</svg>"
    )

    def shade_d(data: bytes) -> str:
        (path,) = parse_svg_bytes(data, "out").getroot().xpath("//*[@class='svgshade-shade']")
        return path.get("d")

    azimuth, elevation = sun.split(",")
    ticked = effect_output(
        "--id=face", f"--azimuth={azimuth}", f"--elevation={elevation}", f"--{tick}=true", "--paint=overlay", drawing
    )
    for flag, out in ((f"--{tick}", "ticked.svg"), (None, "plain.svg")):
        args = ["shade", drawing, "-o", tmp_path / out, "--sun", sun, "--seed", "id:face", "--color", "#1d1a3a",
                "--opacity", "0.4"]  # fmt: skip
        assert run(*args, *([flag] if flag else []))[0] == 0
    assert shade_d(ticked) == shade_d((tmp_path / "ticked.svg").read_bytes())
    assert shade_d(ticked) != shade_d((tmp_path / "plain.svg").read_bytes())


def test_an_animation_is_painted_in_the_dialogs_paint():
    """Animation mode: palette paint (the default) leaves each shade in its paint's tone colour;
    the overlay paints every shade in the dialog's colour and opacity."""
    from svgshade.io.safexml import parse_svg_bytes

    source = ROOT / "tests" / "data" / "svg" / "frames.svg"

    def shades(*args: str) -> list[Any]:
        written = effect_output("--mode=animation", "--azimuth=135", "--elevation=60", *args, source)
        return parse_svg_bytes(written, "out").getroot().xpath("//*[@class='svgshade-shade']")

    painted = shades()
    assert painted
    assert all(p.get("data-paint") and "fill-opacity:1" in p.get("style") for p in painted)
    overlaid = shades("--paint=overlay", "--color=#802020", "--opacity=0.6")
    assert overlaid
    assert all(p.get("data-paint") is None for p in overlaid)
    assert all("fill:#802020" in p.get("style") and "fill-opacity:0.6" in p.get("style") for p in overlaid)


def test_the_marking_tick_casts_nothing_as_the_command_lines_marking_does(capsys):
    """Head and neck selected, cast shadows and Marking ticked: each is a marking painted on
    what lies under it, so neither casts, and the Shading layer is the one without cast
    shadows; with Marking unticked the head shades the neck under the chin. Concave and
    Marking together are one clear line, as a marking is shaded as a plain shade is."""
    from svgshade.io.safexml import parse_svg_bytes

    source = ROOT / "tests" / "data" / "svg" / "head.svg"

    def shades(*ticks: str) -> dict[str, str]:
        data = effect_output("--id=head", "--id=neck", "--azimuth=90", "--elevation=50", *ticks, source)
        found = parse_svg_bytes(data, "out").getroot().xpath("//*[@class='svgshade-shade']")
        return {p.get("data-name"): p.get("d") for p in found}

    plain = shades()
    marked = shades("--cast_shadows=true", "--marking=true")
    assert marked == plain
    assert shades("--cast_shadows=true") != plain
    with pytest.raises(SystemExit):
        shades("--cast_shadows=true", "--marking=true", "--concave=true")
    said = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert said == ["svgshade: a marking is shaded as a plain shade is: tick Concave or Marking, not both"]
