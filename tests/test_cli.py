"""The command line: every example of the README and the documentation's pages runs, output
keeps the input, reference output."""

import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

import svgshade
from helpers import documentation, documented_blocks
from svgshade.io.safexml import parse_svg_bytes

README = Path(__file__).resolve().parent.parent / "README.md"
INKSCAPE = "http://www.inkscape.org/namespaces/inkscape"
readme_blocks = documented_blocks


# Each command once: a page shows the same command as another (the demo, a job's run), and
# it writes the same files from the same inputs again.
_SHOWN = [line[2:] for block in readme_blocks("console") for line in block.splitlines() if line.startswith("$ ")]
CONSOLE = list(dict.fromkeys(_SHOWN))


def split_args(line: str) -> list[str]:
    import shlex

    words = shlex.split(line)
    assert words[0] == "svgshade"
    return words[1:]


def test_readme_has_examples():
    assert len(CONSOLE) >= 3
    assert readme_blocks("python")


def test_every_readme_example_runs(tmp_path, monkeypatch, run):
    monkeypatch.chdir(tmp_path)
    for line in CONSOLE:
        args = split_args(line)
        code, out, err = run(*args)
        assert code == 0, f"{line}\n{err}"
        if args[0] == "shade":  # what it wrote: every shade and shadow it counts, none empty
            assert "warning" not in err, f"{line}\n{err}"
            said = re.search(r"\((\d+) shades?(?:, (\d+) shadows?)?\)", out)
            assert said is not None, out
            document = parse_svg_bytes((tmp_path / args[args.index("-o") + 1]).read_bytes(), line)
            # One path a shade or shadow; a shade's further tones (data-tone) are paths of their own.
            kinds = "(@class='svgshade-shade' or @class='svgshade-shadow')"
            drawn = document.getroot().xpath(f"//*[{kinds} and (not(@data-tone) or @data-tone='shadow')]")
            assert len(drawn) == int(said.group(1)) + int(said.group(2) or 0), line
            assert all(p.get("d") for p in drawn), line
    namespace: dict[str, object] = {}
    for block in readme_blocks("python"):
        exec(compile(block, "docs/python.md", "exec"), namespace)
    assert (tmp_path / "out" / "head.svg").exists()
    written = list((tmp_path / "out").glob("snowman-*.svg"))
    assert len(written) >= 6
    for path in written:
        assert_each_shade_one_clean_path(path)


def assert_each_shade_one_clean_path(path: Path) -> None:
    """Issue 23's clean path, as written: one ``<path>`` a shade or shadow (and a tone of it),
    non-zero, its pieces never overlapping. Measured with svgpathtools (not our reader): with every hole
    wound against its outline and no overlap, the rings' signed areas add up to the even-odd
    area; two pieces overlapping, or a hole wound the wrong way, would not."""
    import shapely
    import svgpathtools

    tree = parse_svg_bytes(path.read_bytes(), path)
    found = tree.getroot().xpath("//*[@class='svgshade-shade' or @class='svgshade-shadow']")
    names = [(p.get("data-name"), p.get("data-tone")) for p in found]
    assert len(names) == len(set(names)), f"{path.name}: a shade written as several paths"
    for element in found:
        assert "fill-rule:nonzero" in element.get("style", ""), path.name
        rings = []
        for sub in svgpathtools.parse_path(element.get("d")).continuous_subpaths():
            points = [sub.point(t) for t in np.linspace(0, 1, 400, endpoint=False)]
            rings.append([(z.real, z.imag) for z in points])
        signed = sum(shapely.Polygon(r).area * (1 if shapely.LinearRing(r).is_ccw else -1) for r in rings)
        even_odd: shapely.geometry.base.BaseGeometry = shapely.Polygon()
        for ring in rings:
            even_odd = even_odd.symmetric_difference(shapely.Polygon(ring).buffer(0))
        assert abs(signed) == pytest.approx(even_odd.area, rel=0.01), f"{path.name}: pieces overlap"


def test_shaded_output_keeps_every_original_element_and_adds_one_layer(tmp_path, monkeypatch, run):
    monkeypatch.chdir(tmp_path)
    run("demo", "-o", "out")
    code, out, _ = run(
        "shade", "out/snowman.svg", "-o", "o.svg", "--sun", "135,35", "--seed", "120,60", "--seed", "150,200"
    )
    assert code == 0
    assert "wrote o.svg (2 shades)" in out
    source = parse_svg_bytes((tmp_path / "out/snowman.svg").read_bytes(), "in")
    result = parse_svg_bytes((tmp_path / "o.svg").read_bytes(), "out")
    layer = result.getroot()[-1]
    assert layer.get("id") == "svgshade-shading"
    assert layer.get(f"{{{INKSCAPE}}}label") == "Shading"
    assert layer.get(f"{{{INKSCAPE}}}groupmode") == "layer"
    paths = layer.findall("{http://www.w3.org/2000/svg}path")
    assert [p.get("data-name") for p in paths] == ["shade-1", "shade-2"]
    assert all(p.get("class") == "svgshade-shade" for p in paths)
    assert all(set(re.sub(r"[-\d.,\s]", "", p.get("d", ""))) <= {"M", "C", "Z"} for p in paths)
    # Everything else is exactly the input, as canonical XML.
    result.getroot().remove(layer)
    assert etree.tostring(result, method="c14n") == etree.tostring(source, method="c14n")


def test_a_root_without_the_inkscape_namespace_gets_no_ns0_prefix(tmp_path, run):
    src = tmp_path / "plain.svg"
    src.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 200"><circle cx="100" '
        'cy="100" r="60" fill="none" stroke="#000"/></svg>'
    )
    code, _, err = run("shade", src, "-o", tmp_path / "o.svg", "--sun", "0,45", "--seed", "100,100")
    assert code == 0, err
    text = (tmp_path / "o.svg").read_text()
    assert "ns0:" not in text
    assert 'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"' in text


@pytest.mark.process
def test_version_and_help_from_the_installed_command():
    exe = Path(sys.executable).with_name("svgshade")
    out = subprocess.run([exe, "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"svgshade {svgshade.__version__}"
    help_text = subprocess.run([exe, "shade", "--help"], capture_output=True, text=True, check=True).stdout
    assert "--seed" in help_text
    assert "--sun" in help_text


def test_demo_works_from_package_data(tmp_path, run):
    code, out, _ = run("demo", "-o", tmp_path / "d")
    assert code == 0
    assert (tmp_path / "d" / "snowman-shaded.svg").exists()
    assert "shaded:" in out


def test_the_readme_job_file_is_a_valid_job(tmp_path, run):
    """The job shown in the README loads and runs as it stands."""
    from svgshade.animation.job import load_job

    block, lights, variations = readme_blocks("yaml")
    run("demo", "-o", tmp_path / "d")
    job = tmp_path / "d" / "bounce" / "readme-job.yaml"
    job.write_text(block)
    loaded = load_job(job)
    assert len(loaded.frames) == 12
    assert loaded.shades[0].name == "ball"
    code, _, err = run("run", job, "--quiet")
    assert code == 0, err
    # The several-lights block in place of the job's light: a key, a fill and a rim.
    light = block[block.index("light:") : block.index("# lights:")]
    job.write_text(block.replace(light, textwrap.dedent(lights)))
    loaded = load_job(job)
    assert loaded.other_keys_at(12) == (svgshade.Sun(30, 30),)
    assert loaded.tones.rim == svgshade.Sun(300, -20)
    code, _, err = run("run", job, "--quiet")
    assert code == 0, err
    # The sweep section's variations block, added to that job: 8 azimuths by 2 elevations.
    job.write_text(block + variations)
    assert len(load_job(job).variations) == 16


@pytest.mark.process  # a fresh interpreter, started as the command is
def test_version_and_help_load_none_of_the_geometry_libraries():
    """The CLI imports the library inside its commands: --version and --help stay instant."""
    probe = (
        "import sys\n"
        "from svgshade_cli.main import main\n"
        "assert main(['--version']) == 0\n"
        "main(['shade', '--help'])\n"
        "heavy = sorted({'numpy', 'shapely', 'svgelements', 'lxml', 'PIL', 'resvg', 'yaml'} & set(sys.modules))\n"
        "print(heavy)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]"


@pytest.mark.process  # a fresh interpreter, started as the command is
def test_a_shade_of_a_drawing_loads_no_scipy(tmp_path):
    """scipy costs a command half a second to import (ndimage and optimize): only a large
    drawing's background click and tracking between frames import it, when they need it."""
    probe = (
        "import sys\n"
        "from svgshade_cli.main import main\n"
        "code = main(['shade', sys.argv[1], '--sun', '135,35', '--seed', '120,60', '-o', sys.argv[2]])\n"
        "print(code, sorted(m for m in sys.modules if m.split('.')[0] == 'scipy')[:3])\n"
    )
    snowman = README.parent / "svgshade" / "data" / "snowman.svg"
    args = [sys.executable, "-c", probe, str(snowman), str(tmp_path / "out.svg")]
    out = subprocess.run(args, capture_output=True, text=True, check=False)
    assert out.stdout.strip().splitlines()[-1] == "0 []", out.stderr


def test_the_readme_states_the_walks_bounds_as_the_code_has_them():
    from svgshade.shading.walk import MAX_POINTS, MAX_TRIES

    text = "\n".join(page.read_text() for page in documentation())
    found = re.search(r"bounded \(([\d,]+) points a direction, ([\d,]+) chord evaluations a line\)", text)
    assert found is not None
    assert (int(found[1].replace(",", "")), int(found[2].replace(",", ""))) == (MAX_POINTS, MAX_TRIES)


def test_the_version_is_stated_once():
    """pyproject.toml reads it from svgshade.__version__; the installed metadata agrees."""
    from importlib.metadata import version

    import svgshade

    assert version("svgshade") == svgshade.__version__
    assert 'dynamic = ["version"]' in (README.parent / "pyproject.toml").read_text()


def test_an_element_whose_id_merely_begins_like_the_shading_layer_is_kept(write_svg_file, run, tmp_path):
    """Only svgshade's own Shading layers are replaced on a rerun (by their marker, or
    exactly their id and label): the user's ``svgshade-shading-notes`` group stays, and a
    rerun over svgshade's own output replaces its layer rather than adding a second."""
    path = write_svg_file(
        '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'
        '<g id="svgshade-shading-notes"><rect x="1" y="1" width="5" height="5" fill="#00f"/></g>'
        '<g id="svgshade-shadingX" inkscape:groupmode="layer" inkscape:label="Shading"'
        ' xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"/>'
    )
    once, twice = tmp_path / "once.svg", tmp_path / "twice.svg"
    for source, target in ((path, once), (once, twice)):
        code, _, err = run("shade", source, "-o", target, "--sun", "135,40", "--seed", "100,100")
        assert code == 0, err
    text = twice.read_text()
    assert 'id="svgshade-shading-notes"' in text
    assert 'id="svgshade-shadingX"' in text
    assert text.count('data-svgshade="shading"') == 1
