"""Palette colours (issue 26): each tone painted opaque in the tone colour of the paint under
it, split where the paints meet; exact colours from a palette file, the colour model for the
rest; and on renders of real drawings, every ink pixel kept."""

from __future__ import annotations

import pytest
from lxml import etree

import svgshade
from helpers import FIXTURES, dark_pixels, svg_text
from svgshade.io.render import render
from svgshade.io.safexml import parse_svg_bytes

#: A body of one skin paint carrying a lighter band of the same hue: one form, two paints.
BANDED = (
    '<circle cx="100" cy="100" r="70" fill="#e8c39e"/>'
    '<path d="M 30 100 A 70 70 0 0 0 170 100 Z" fill="#f0d4b4"/>'
    '<circle cx="100" cy="100" r="70" fill="none" stroke="#222" stroke-width="3"/>'
)
PALETTE = '"#e8c39e": {shadow: "#b98a6e", shadow2: "#8c5f4c"}\n"#f0d4b4": {shadow: "#c49a7a"}\n'


def shaded(tmp_path, run, *extra: str) -> etree._Element:
    drawing, out = tmp_path / "banded.svg", tmp_path / "out.svg"
    drawing.write_text(svg_text(BANDED))
    code, _, err = run("shade", drawing, "-o", out, "--sun", "135,35", "--seed", "100,60", *extra)
    assert code == 0, err
    return etree.fromstring(out.read_bytes())


def test_a_tone_across_two_paints_is_split_and_painted_in_each_ones_colour(tmp_path, run):
    (tmp_path / "palette.yaml").write_text(PALETTE)
    root = shaded(tmp_path, run, "--tones", "shadow2", "--palette", str(tmp_path / "palette.yaml"))
    pieces = root.xpath("//*[@class='svgshade-shade']")
    painted = {(p.get("data-tone"), p.get("data-paint")): p.get("style") for p in pieces}
    assert ("shadow", "#e8c39e") in painted
    assert ("shadow", "#f0d4b4") in painted
    assert "fill:#b98a6e" in painted[("shadow", "#e8c39e")]
    assert "fill:#c49a7a" in painted[("shadow", "#f0d4b4")]
    assert all("fill-opacity:1" in style for style in painted.values())
    # The second shadow of the band comes from the model: the sheet does not list it.
    from svgshade.colour import ToneModel

    if ("shadow2", "#f0d4b4") in painted:
        assert f"fill:{ToneModel().colour('#f0d4b4', 'shadow2')}" in painted[("shadow2", "#f0d4b4")]


def test_without_a_palette_file_the_model_paints_every_tone(tmp_path, run):
    from svgshade.colour import ToneModel

    root = shaded(tmp_path, run, "--tones", "shadow2,highlight", "--paint", "palette")
    for piece in root.xpath("//*[@class='svgshade-shade']"):
        colour = ToneModel().colour(piece.get("data-paint"), piece.get("data-tone"))
        assert f"fill:{colour}" in piece.get("style")


@pytest.mark.parametrize(
    ("args", "painted"),
    [
        ((), True),  # palette paint, the default
        (("--paint", "overlay"), False),
        (("--color", "#204060"), False),  # a colour asked for is the overlay's
        (("--opacity", "0.5"), False),
        (("--color", "#204060", "--paint", "palette"), True),  # unless the palette is asked for too
    ],
)
def test_palette_paint_is_the_default_and_a_colour_given_asks_for_the_overlay(tmp_path, run, args, painted):
    root = shaded(tmp_path, run, *args)
    pieces = root.xpath("//*[@class='svgshade-shade']")
    if painted:
        assert pieces
        assert all(p.get("data-paint") and "fill-opacity:1" in p.get("style") for p in pieces)
    else:
        (piece,) = pieces
        assert piece.get("data-paint") is None
        assert "fill-opacity:1" not in piece.get("style")


@pytest.mark.parametrize(
    ("drawing", "seed"),
    [("twemoji/1f431.svg", "area:1"), ("streamline/snail.svg", "area:1"), ("openmoji/1F438.svg", "area:1")],
)
def test_real_drawings_in_two_tones_and_a_highlight_keep_every_ink_pixel(tmp_path, run, drawing, seed):
    """Rendered, the palette-painted output keeps every dark ink pixel of the drawing."""
    source = FIXTURES / drawing
    out = tmp_path / "out.svg"
    args = ["--sun", "135,35", "--seed", seed, "--tones", "shadow2,highlight", "--paint", "palette"]
    code, _, err = run("shade", source, "-o", out, *args)
    assert code == 0, err
    before = render(parse_svg_bytes(source.read_bytes(), source), 300)
    after = render(parse_svg_bytes(out.read_bytes(), out), 300)
    ink = dark_pixels(before, 90)
    # The ink's own pixels, not its antialiased rim (an opaque paint beside a line softens the
    # line's edge pixel as any abutting paint does): every dark pixel whose 4 neighbours are dark.
    core = ink.copy()
    core[1:-1, 1:-1] &= ink[:-2, 1:-1] & ink[2:, 1:-1] & ink[1:-1, :-2] & ink[1:-1, 2:]
    assert core.sum() > 100
    assert dark_pixels(after, 90)[core].all()
    tones = {p.get("data-tone") for p in etree.fromstring(out.read_bytes()).xpath("//*[@class='svgshade-shade']")}
    assert {"shadow", "shadow2"} <= tones


def test_a_palette_file_that_is_not_one_is_one_line(tmp_path, run):
    (tmp_path / "palette.yaml").write_text('"#e8c39e": {shadow: black}\n')
    drawing = tmp_path / "d.svg"
    drawing.write_text(svg_text(BANDED))
    code, _, err = run("shade", drawing, "-o", tmp_path / "o.svg", "--sun", "0,40", "--seed", "100,60",
                       "--palette", str(tmp_path / "palette.yaml"))  # fmt: skip
    assert code == 1
    assert len(err.strip().splitlines()) == 1
    assert "palette.yaml" in err
    assert "no colour" in err
    assert not (tmp_path / "o.svg").exists()


def test_recolor_repaints_an_output_byte_for_byte_as_shading_with_that_palette(tmp_path, run):
    day, night = tmp_path / "day.yaml", tmp_path / "night.yaml"
    day.write_text(PALETTE)
    night.write_text('"#e8c39e": {shadow: "#3b4a78", shadow2: "#242d52"}\n"#f0d4b4": {shadow: "#4a5a8a"}\n')
    drawing = tmp_path / "banded.svg"
    drawing.write_text(svg_text(BANDED))
    args = ["--sun", "135,35", "--seed", "100,60", "--tones", "shadow2,highlight"]
    for name, palette in (("day", day), ("night", night)):
        code, _, err = run("shade", drawing, "-o", tmp_path / f"{name}.svg", *args, "--palette", palette)
        assert code == 0, err
    code, out, err = run("recolor", tmp_path / "day.svg", "--palette", night, "-o", tmp_path / "recoloured.svg")
    assert code == 0, err
    assert "recoloured" in out
    assert (tmp_path / "recoloured.svg").read_bytes() == (tmp_path / "night.svg").read_bytes()
    assert (tmp_path / "day.svg").read_bytes() != (tmp_path / "night.svg").read_bytes()


def test_recolor_refuses_an_overlay_output_and_writes_nothing(tmp_path, run):
    drawing = tmp_path / "banded.svg"
    drawing.write_text(svg_text(BANDED))
    code, _, err = run("shade", drawing, "-o", tmp_path / "o.svg", "--sun", "135,35", "--seed", "100,60",
                       "--paint", "overlay")  # fmt: skip
    assert code == 0, err
    (tmp_path / "p.yaml").write_text(PALETTE)
    code, _, err = run("recolor", tmp_path / "o.svg", "--palette", tmp_path / "p.yaml", "-o", tmp_path / "n.svg")
    assert code == 1
    assert "--paint palette" in err
    assert not (tmp_path / "n.svg").exists()


def test_recolor_repaints_a_jobs_frames(tmp_path, run):
    import shutil
    from pathlib import Path

    bounce = Path(svgshade.__file__).parent / "data" / "bounce"
    shutil.copytree(bounce, tmp_path / "bounce")
    job = tmp_path / "bounce" / "job.yaml"
    (tmp_path / "bounce" / "night.yaml").write_text('"#e85d4a": {shadow: "#5a1f3a"}\n')
    job.write_text(job.read_text() + "palette: true\n")
    assert run("run", job, "--quiet")[0] == 0
    night_job = tmp_path / "bounce" / "night-job.yaml"
    night_job.write_text(
        job.read_text().replace("palette: true", "palette: night.yaml").replace("output: out", "output: night")
    )
    assert run("run", night_job, "--quiet")[0] == 0
    code, _, err = run("recolor", tmp_path / "bounce" / "out", "--palette", tmp_path / "bounce" / "night.yaml",
                       "-o", tmp_path / "recoloured")  # fmt: skip
    assert code == 0, err
    for frame in sorted((tmp_path / "bounce" / "night").glob("*.svg")):
        assert (tmp_path / "recoloured" / frame.name).read_bytes() == frame.read_bytes(), frame.name


def test_a_jobs_palette_changes_at_its_keyframes_and_each_frame_is_as_shaded_with_that_palette(tmp_path, run):
    """Day for six frames, night from frame 7, the overlay from frame 11: each frame byte for
    byte what a job of that one palette writes (the palette is swapped, never blended)."""
    import shutil
    from pathlib import Path

    bounce = Path(svgshade.__file__).parent / "data" / "bounce"
    shutil.copytree(bounce, tmp_path / "bounce")
    folder = tmp_path / "bounce"
    (folder / "night.yaml").write_text('"#e85d4a": {shadow: "#5a1f3a"}\n')
    base = (folder / "job.yaml").read_text()
    runs = {"day": "", "night": "palette: night.yaml\n", "plain": "palette: false\n"}
    for name, palette in runs.items():
        (folder / f"{name}-job.yaml").write_text(base.replace("output: out", f"output: {name}") + palette)
        assert run("run", folder / f"{name}-job.yaml", "--quiet")[0] == 0
    keyed = (
        "palette:\n  keyframes:\n    - {frame: 1, palette: true}\n    - {frame: 7, palette: night.yaml}\n"
        "    - {frame: 11, palette: false}\n"
    )
    (folder / "keyed.yaml").write_text(base.replace("output: out", "output: keyed") + keyed)
    code, _, err = run("run", folder / "keyed.yaml", "--quiet")
    assert code == 0, err
    frames = sorted((folder / "keyed").glob("*.svg"))
    assert len(frames) == 12
    for number, frame in enumerate(frames, start=1):
        name = "day" if number < 7 else "night" if number < 11 else "plain"
        assert frame.read_bytes() == (folder / name / frame.name).read_bytes(), (number, name)


def test_palette_keyframes_out_of_order_are_one_line(tmp_path, run):
    import shutil
    from pathlib import Path

    bounce = Path(svgshade.__file__).parent / "data" / "bounce"
    shutil.copytree(bounce, tmp_path / "bounce")
    job = tmp_path / "bounce" / "job.yaml"
    job.write_text(
        job.read_text() + "palette:\n  keyframes:\n    - {frame: 5, palette: true}\n    - {frame: 2, palette: false}\n"
    )
    code, _, err = run("run", job, "--quiet")
    assert code == 1
    assert "job.yaml:" in err
    assert "increasing frame order" in err
    assert len(err.strip().splitlines()) == 1
    assert not (tmp_path / "bounce" / "out").exists()


def test_a_shade_on_one_paint_is_one_piece_the_shade_itself_and_across_two_each_paints_own(write_svg_file):
    """On one paint the shade is its one piece, uncut (the relight draws it by the shade's own
    path data); across the two bands, one piece a band, together the shade, apart."""
    from svgshade.colour import Palette
    from svgshade.geometry.analysis import Analysis
    from svgshade.geometry.areas import Bounds
    from svgshade.light import Sun
    from svgshade.shading.coat import painted_pieces
    from svgshade.shading.engine import build_shade

    plain = Analysis(svgshade.read_svg(write_svg_file('<circle cx="100" cy="100" r="70" fill="#e8c39e"/>', "p.svg")))
    shade = build_shade(plain, Sun(135, 35), (100, 100))
    (piece,) = painted_pieces(shade, plain.inkmap(Bounds.of(None, "invisible")), Palette())
    assert piece.geometry is shade.geometry
    assert piece.base == "#e8c39e"

    banded = Analysis(svgshade.read_svg(write_svg_file(BANDED, "b.svg")))
    shade = build_shade(banded, Sun(135, 35), (100, 60))
    pieces = painted_pieces(shade, banded.inkmap(Bounds.of(None, "invisible")), Palette())
    assert sorted(p.base for p in pieces) == ["#e8c39e", "#f0d4b4"]
    whole = pieces[0].geometry.union(pieces[1].geometry)
    assert whole.symmetric_difference(shade.geometry).area < 1e-6 * shade.geometry.area
    assert pieces[0].geometry.intersection(pieces[1].geometry).area < 1e-9 * shade.geometry.area


def test_a_dragged_shadow_is_painted_in_the_shadow_colour_of_each_paint_it_falls_on(tmp_path, run):
    """A head over a neck outlined once and painted in two bands (skin, and a collar): the
    drag's shadow on the neck is split where the paints meet, each piece opaque in its paint's own shadow colour
    from the palette file, as the neck's shade is; with the overlay, one translucent path."""
    drawing = tmp_path / "head.svg"
    drawing.write_text(
        svg_text(
            '<rect x="80" y="90" width="40" height="80" fill="#e8c39e"/>'
            '<rect x="80" y="135" width="40" height="35" fill="#f0d4b4"/>'
            '<rect x="80" y="90" width="40" height="80" fill="none" stroke="#222" stroke-width="2"/>'
            '<circle cx="100" cy="70" r="40" fill="#e8c39e" stroke="#222" stroke-width="2"/>'
        )
    )
    (tmp_path / "palette.yaml").write_text(PALETTE)
    common = ["shade", drawing, "--sun", "90,40", "--seed", "100,60", "--shadow", "100,100:100,130"]
    code, _, err = run(*common, "-o", tmp_path / "out.svg", "--palette", tmp_path / "palette.yaml")
    assert code == 0, err
    shadow = etree.fromstring((tmp_path / "out.svg").read_bytes()).xpath("//*[@class='svgshade-shadow']")
    painted = {p.get("data-paint"): p.get("style") for p in shadow}
    assert set(painted) == {"#e8c39e", "#f0d4b4"}
    assert "fill:#b98a6e;fill-opacity:1;" in painted["#e8c39e"]
    assert "fill:#c49a7a;fill-opacity:1;" in painted["#f0d4b4"]
    code, _, err = run(*common, "-o", tmp_path / "overlay.svg", "--paint", "overlay")
    assert code == 0, err
    (overlay,) = etree.fromstring((tmp_path / "overlay.svg").read_bytes()).xpath("//*[@class='svgshade-shadow']")
    assert "fill-opacity:0.5" in overlay.get("style")
