"""Tone colours over gradients (issue 26): a tone over a gradient-filled shape is painted with
that gradient, lying where the shape's own lies (through its transforms and bounding box), each
stop in its colour's tone colour. Oracles: the colour model on each stop, and renders: inside
the shade, each pixel is (near) the model's shadow colour of the pixel the drawing had there."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from lxml import etree

import svgshade
from helpers import FIXTURES, svg_text
from svgshade.colour import Palette, ToneModel
from svgshade.io.render import render
from svgshade.shading.coat import coat_of
from svgshade.shading.tones import ToneSet

#: A disc in a diagonal gradient, in a rotated and moved group: its gradient in bounding-box units.
DISC = (
    '<defs><linearGradient id="g" x1="0" y1="0" x2="1" y2="1"><stop offset="0" stop-color="#f0c040"/>'
    '<stop offset="1" stop-color="#d04020"/></linearGradient>'
    '<radialGradient id="r" gradientUnits="userSpaceOnUse" cx="60" cy="60" r="50" gradientTransform="scale(1.2 1)">'
    '<stop offset="0.2" stop-color="#60c0f0"/><stop offset="1" stop-color="#2040a0"/></radialGradient></defs>'
    '<g transform="translate(10,20) rotate(15 90 80)"><circle cx="90" cy="80" r="60" fill="url(#g)" stroke="#222" '
    'stroke-width="3"/></g>'
)


def rgb(colour: str) -> tuple[int, int, int]:
    return int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16)


def hexed(pixel: np.ndarray) -> str:
    r, g, b = (int(np.rint(v)) for v in pixel[:3])
    return f"#{r:02x}{g:02x}{b:02x}"


def shaded(tmp_path, run, fill: str = "url(#g)", *extra: str) -> tuple[Path, Path]:
    body = DISC.replace('fill="url(#g)"', f'fill="{fill}"')
    source, out = tmp_path / "disc.svg", tmp_path / "out.svg"
    source.write_text(svg_text(body))
    code, _, err = run("shade", source, "-o", out, "--sun", "135,30", "--seed", "100,100", "--paint", "palette", *extra)
    assert code == 0, err
    return source, out


@pytest.mark.parametrize("fill", ["url(#g)", "url(#r)"])
def test_a_shade_over_a_gradient_is_that_gradient_in_each_stops_shadow_colour(tmp_path, run, fill):
    source, out = shaded(tmp_path, run, fill)
    root = etree.fromstring(out.read_bytes())
    ns = {"s": "http://www.w3.org/2000/svg"}
    (piece,) = root.xpath("//s:path[@class='svgshade-shade']", namespaces=ns)
    gradient_id = piece.get("style").split("url(#")[1].split(")")[0]
    (gradient,) = root.xpath(f"//*[@id='{gradient_id}']")
    original = root.xpath(f"//*[@id='{fill[5:-1]}']")[0]
    stops = [(s.get("offset"), s.get("stop-color")) for s in original]
    written = [(s.get("offset"), s.get("style"), s.get("data-paint")) for s in gradient]
    model = ToneModel()
    assert written == [(f"{float(o):g}", f"stop-color:{model.colour(c, 'shadow')};stop-opacity:1", c) for o, c in stops]
    # Rendered: inside the shade (away from its edges), each pixel is the model's shadow
    # colour of what the drawing had there; the gradient lies where the disc's own does.
    before, after = (render(etree.parse(str(p)), 200).astype(float) for p in (source, out))
    shade = svgshade.build_shade(svgshade.read_svg(source), svgshade.Sun(135, 30), (100, 100)).geometry
    inner = shade.buffer(-4)
    ys, xs = np.mgrid[0:200, 0:200] + 0.5
    inside = shapely.contains_xy(inner, xs, ys)
    assert inside.sum() > 300
    expected = np.array([rgb(model.colour(hexed(p), "shadow")) for p in before[inside]])
    error = np.abs(after[inside][:, :3] - expected).max(axis=1)
    assert np.percentile(error, 95) <= 4  # the model is not linear between stops: a few units
    assert error.max() <= 8


def test_recolor_repaints_a_gradients_stops_byte_for_byte_as_shading_with_that_palette(tmp_path, run):
    (tmp_path / "night.yaml").write_text('"#f0c040": {shadow: "#402060"}\n')
    _, out = shaded(tmp_path, run)
    code, _, err = run("recolor", out, "--palette", tmp_path / "night.yaml", "-o", tmp_path / "recoloured.svg")
    assert code == 0, err
    direct = tmp_path / "direct.svg"
    code, _, err = run("shade", tmp_path / "disc.svg", "-o", direct, "--sun", "135,30", "--seed", "100,100",
                       "--palette", tmp_path / "night.yaml")  # fmt: skip
    assert code == 0, err
    assert (tmp_path / "recoloured.svg").read_bytes() == direct.read_bytes()
    assert b"#402060" in direct.read_bytes()


def test_a_shade_over_a_gradient_that_fades_out_keeps_the_overlay_and_darkens(tmp_path, run):
    """A shading layer that fades to transparent (as Fluent's emoji draw theirs) over a flat
    paint: its tone in the same fade would shade nothing, so the piece keeps the translucent
    overlay, and the rendered shade is darker than the drawing everywhere inside it."""
    fade = (
        '<defs><radialGradient id="f" cx="0.4" cy="0.4" r="0.6"><stop offset="0" stop-color="#ffffff" '
        'stop-opacity="0.6"/><stop offset="1" stop-color="#ffffff" stop-opacity="0"/></radialGradient></defs>'
        '<circle cx="100" cy="100" r="60" fill="#d04020"/><circle cx="100" cy="100" r="60" fill="url(#f)"/>'
    )
    source, out = tmp_path / "fade.svg", tmp_path / "out.svg"
    source.write_text(svg_text(fade))
    code, _, err = run("shade", source, "-o", out, "--sun", "135,30", "--seed", "100,100", "--paint", "palette")
    assert code == 0, err
    root = etree.fromstring(out.read_bytes())
    pieces = root.xpath("//*[@class='svgshade-shade']")
    assert pieces
    assert all("url(" not in p.get("style") for p in pieces)
    before, after = (render(etree.parse(str(p)), 200).astype(float) for p in (source, out))
    shade = svgshade.build_shade(svgshade.read_svg(source), svgshade.Sun(135, 30), (100, 100)).geometry
    ys, xs = np.mgrid[0:200, 0:200] + 0.5
    inside = shapely.contains_xy(shade.buffer(-3), xs, ys)
    assert inside.sum() > 300
    assert (after[inside][:, :3].sum(axis=1) < before[inside][:, :3].sum(axis=1) - 30).all()


@pytest.mark.parametrize("name", ["red-apple", "grinning-face", "tangerine"])
def test_real_gradient_drawings_shade_visibly_in_palette_paint(tmp_path, run, name):
    """Fluent's emoji (every part a gradient; fixtures/CREDITS.md), shaded in palette paint
    with tones: the command writes one path a tone piece, and rendered, the shade is darker
    than the drawing across most of its inside (no piece painted in a fade that shows nothing),
    with the artist's own glazes drawn again over it (tests/test_glazes.py)."""
    source, out = FIXTURES / "fluent" / f"{name}.svg", tmp_path / "out.svg"
    args = ["--sun", "135,35", "--seed", "area:1", "--paint", "palette", "--tones", "shadow2,highlight"]
    code, _, err = run("shade", source, "-o", out, *args)
    assert code == 0, err
    root = etree.fromstring(out.read_bytes())
    assert root.xpath("//*[@class='svgshade-shade']")
    width = 256
    before, after = (render(etree.parse(str(p)), width).astype(float) for p in (source, out))
    drawing = svgshade.read_svg(source)
    catalog = svgshade.Analysis(drawing)
    from svgshade.geometry.catalog import list_areas

    first = list_areas(drawing)[0]
    shade = svgshade.build_shade(catalog, svgshade.Sun(135, 35), first.point).geometry
    x0, y0, w, _ = drawing.viewbox
    scale = width / w
    ys, xs = np.mgrid[0:width, 0:width] + 0.5
    toned = svgshade.build_shade(catalog, svgshade.Sun(135, 35), first.point, tones=ToneSet.of("shadow2,highlight"))
    coat = coat_of(toned, catalog.inkmap(), Palette())
    assert len(root.xpath("//*[@class='svgshade-glaze']")) == len(coat.glazes)  # each drawn again
    inside = shapely.contains_xy(shade.buffer(-2.0 / scale), x0 + xs / scale, y0 + ys / scale)
    assert inside.sum() > 200
    darker = after[inside][:, :3].sum(axis=1) < before[inside][:, :3].sum(axis=1) - 15
    # Not all of it: the apple's soft light at its foot, drawn again over the shade, lightens an
    # eighth of it (0.88 darker; the faces and the tangerine 0.98 and 1.0). A piece painted in a
    # fade that shows nothing would leave next to none of it darker.
    assert darker.mean() > 0.85
