"""Files from every Inkscape (issue 14): each shaded from the command line, from a job and
from the extension, with everything outside the Shading layer coming back unchanged.

The fixtures (``fixtures/inkscape``, see CREDITS.md) are the demo snowman as the real
Inkscape 1.2 saves it (Inkscape SVG, plain SVG, a mm document) and in Inkscape 0.48's
style. Oracles: canonical XML (C14N) of the output without the Shading layer equals the
input's; and the command line and jobs write the input's own bytes with the layer
spliced in, so removing the layer's bytes gives the input byte for byte.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from inprocess import effect_output
from lxml import etree

from helpers import FIXTURES

ROOT = Path(__file__).resolve().parent.parent
SVGSHADE = Path(sys.executable).with_name("svgshade")

# name: the ids the extension selects (head, body) and the clicks the command line gets.
FILES = {
    "snowman-inkscape-1.2.svg": ("circle2", "ellipse4"),
    "snowman-inkscape-1.2-plain.svg": ("circle2", "ellipse4"),
    "snowman-inkscape-1.2-mm.svg": ("circle2", "ellipse4"),
    "snowman-0.48.svg": ("head", "body"),
}
CLICKS = ["--seed", "120,60", "--seed", "150,200", "--shadow", "120,130:126,160"]
SHADING = "svgshade-shading"


def canonical_without_shading(data: bytes) -> bytes:
    root = etree.fromstring(data)
    for layer in [e for e in root.iter(etree.Element) if str(e.get("id") or "").startswith(SHADING)]:
        parent = layer.getparent()
        assert parent is not None
        parent.remove(layer)
    return etree.tostring(etree.ElementTree(root), method="c14n")


def without_layer_bytes(data: bytes) -> bytes:
    """The output's bytes with the spliced Shading layer (and its newline) cut out."""
    at = data.index(f'id="{SHADING}"'.encode())
    start = data.rindex(b"<", 0, at)
    tag = data[start + 1 : data.index(b" ", start)]  # g, or svg:g where the file prefixes SVG
    end = data.index(b"</" + tag + b">\n", start) + len(tag) + 4
    return data[:start] + data[end:]


def shading_paths(data: bytes) -> list[str]:
    root = etree.fromstring(data)
    return [str(p.get("class")) for p in root.iter("{http://www.w3.org/2000/svg}path") if p.get("data-name")]


@pytest.mark.parametrize("name", list(FILES))
def test_the_command_line_adds_only_its_layer_byte_for_byte(tmp_path, run, name):
    source = FIXTURES / "inkscape" / name
    code, _, err = run("shade", source, "-o", tmp_path / "out.svg", "--sun", "135,35", *CLICKS)
    assert code == 0, err
    data = (tmp_path / "out.svg").read_bytes()
    assert shading_paths(data) == ["svgshade-shade", "svgshade-shade", "svgshade-shadow"]
    assert canonical_without_shading(data) == canonical_without_shading(source.read_bytes())
    assert without_layer_bytes(data) == source.read_bytes()


@pytest.mark.parametrize("name", list(FILES))
def test_a_job_adds_only_its_layer_byte_for_byte(tmp_path, run, name):
    source = FIXTURES / "inkscape" / name
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / name).write_bytes(source.read_bytes())
    job = tmp_path / "job.yaml"
    job.write_text(
        f"frames: [frames/{name}]\noutput: out\nlight: {{sun: {{azimuth: 135, elevation: 35}}}}\n"
        "shades:\n  - {name: head, seeds: [{frame: 1, at: [120, 60]}]}\n"
        "  - {name: body, seeds: [{frame: 1, at: [150, 200]}]}\n"
        "shadows:\n  - {name: chin, drags: [{frame: 1, from: [120, 130], to: [126, 160]}]}\n"
    )
    code, _, err = run("run", job)
    assert code == 0, err
    data = (tmp_path / "out" / name).read_bytes()
    assert shading_paths(data) == ["svgshade-shade", "svgshade-shade", "svgshade-shadow"]
    assert without_layer_bytes(data) == source.read_bytes()


@pytest.mark.parametrize("name", list(FILES))
def test_the_extension_adds_only_its_layer(tmp_path, name, monkeypatch):
    source = FIXTURES / "inkscape" / name
    head, body = FILES[name]
    monkeypatch.setenv("PATH", str(SVGSHADE.parent))  # the extension finds svgshade on PATH, as in Inkscape
    monkeypatch.setenv("HOME", str(tmp_path))
    written = effect_output(f"--id={head}", f"--id={body}", "--azimuth=135", "--elevation=35", source)
    assert shading_paths(written) == ["svgshade-shade", "svgshade-shade"]
    assert canonical_without_shading(written) == canonical_without_shading(source.read_bytes())


def test_a_rerun_on_its_own_output_replaces_the_layer_and_keeps_the_rest(tmp_path, run):
    source = FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg"
    run("shade", source, "-o", tmp_path / "once.svg", "--sun", "135,35", *CLICKS)
    code, _, err = run("shade", tmp_path / "once.svg", "-o", tmp_path / "twice.svg", "--sun", "20,35", *CLICKS)
    assert code == 0, err
    data = (tmp_path / "twice.svg").read_bytes()
    assert data.count(f'id="{SHADING}"'.encode()) == 1
    assert canonical_without_shading(data) == canonical_without_shading(source.read_bytes())


def test_an_id_click_is_the_area_the_element_encloses_not_its_box_centre(tmp_path, run):
    """The body's fill ellipse has a button at its box's centre: id:ellipse4 still shades the
    body (what the extension passes for a selected shape)."""
    source = FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg"
    code, _, err = run("shade", source, "-o", tmp_path / "id.svg", "--sun", "135,35", "--seed", "id:ellipse4")
    assert code == 0, err
    code, _, err = run("shade", source, "-o", tmp_path / "xy.svg", "--sun", "135,35", "--seed", "150,200")
    assert code == 0, err
    by_id, by_point = (etree.fromstring((tmp_path / n).read_bytes()) for n in ("id.svg", "xy.svg"))
    paths = [
        [p.get("d") for p in t.iter("{http://www.w3.org/2000/svg}path") if p.get("data-name")]
        for t in (by_id, by_point)
    ]
    assert paths[0] == paths[1]  # the same whole-area shade as a click inside the body
    code, _, err = run("shade", source, "-o", tmp_path / "none.svg", "--sun", "135,35", "--seed", "id:nothing")
    assert code == 1
    assert "id:nothing: no shape or group of the drawing has that id" in err


def test_a_job_and_a_sweep_take_id_clicks_too(tmp_path, run):
    source = FIXTURES / "inkscape" / "snowman-inkscape-1.2.svg"
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "snowman.svg").write_bytes(source.read_bytes())
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [frames/snowman.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 35}}\n"
        "shades: [{name: body, seeds: [{frame: 1, at: 'id:ellipse4'}]}]\n"
    )
    code, _, err = run("run", job)
    assert code == 0, err
    code, _, err = run("shade", source, "-o", tmp_path / "xy.svg", "--sun", "135,35", "--seed", "150,200")
    assert code == 0, err
    by_job, by_point = (
        etree.fromstring(p.read_bytes()) for p in (tmp_path / "out" / "snowman.svg", tmp_path / "xy.svg")
    )
    paths = [
        [p.get("d") for p in t.iter("{http://www.w3.org/2000/svg}path") if p.get("data-name")]
        for t in (by_job, by_point)
    ]
    assert paths[0] == paths[1]
    code, _, err = run("sweep", source, "--seed", "id:ellipse4", "--azimuth", "0", "--elevation", "35",
                       "-o", tmp_path / "sweep", "--workers", "1")  # fmt: skip
    assert code == 0, err
    assert 'data-name="shade-1"' in (tmp_path / "sweep" / "az000-el35" / source.name).read_text()
