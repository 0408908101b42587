"""Faded drawings: a group's ``opacity`` (a faded layer, a Lottie fade-in, an Inkscape layer's
opacity) and translucent paint over bare canvas.

A renderer composites a group before fading it, and nested opacities multiply. Translucent paint
over nothing veils nothing: the eye sees its own colour on the page, so it is a paint of its own,
and within a faded group a shape opaque of its own hides the ones under it. Before, every shape
of a faded drawing was a veil over nothing, and the drawing had no area to click.

The oracles: resvg's own compositing for the opacities, and the same drawing unfaded for the
areas and the shades (fading a drawing changes its colours, not its forms).
"""

from __future__ import annotations

import numpy as np
import pytest
from lxml import etree

import svgshade
from helpers import FIXTURES, corpus, iou, svg_parts, svg_text, viewbox_of
from svgshade.colour import PAGE, ToneModel, faded
from svgshade.geometry.catalog import list_areas
from svgshade.io.render import render
from svgshade.io.safexml import parse_svg_bytes

SUN = svgshade.Sun(135, 40)
#: A background's colour, under a faded drawing.
SKY = "#cfe8ff"
#: Three red squares in a group of 0.8 in a group of 0.5: the first and second of opacity 0.5 of
#: their own (an attribute, a style), the third of none.
NESTED = (
    '<g opacity="0.5"><g opacity="0.8">'
    '<rect x="0" width="10" height="10" fill="#f00" opacity="0.5"/>'
    '<rect x="20" width="10" height="10" fill="#f00" style="opacity:0.5"/>'
    '<rect x="40" width="10" height="10" fill="#f00"/>'
    "</g></g>"
)


def test_nested_opacities_multiply_as_resvg_composites_them(tmp_path):
    path = tmp_path / "nested.svg"
    path.write_text(svg_text(NESTED, viewbox="0 0 60 10"))
    shapes = svgshade.read_svg(path).shapes
    pixels = render(path.read_bytes(), 60)  # RGBA, one pixel a unit, over no page
    for shape, x in zip(shapes, (5, 25, 45), strict=True):
        assert shape.fill_alpha == pytest.approx(pixels[5, x, 3] / 255.0, abs=1.5 / 255)
    assert [round(s.fill_alpha, 6) for s in shapes] == [0.2, 0.2, 0.4]
    assert [round(s.group_alpha, 6) for s in shapes] == [0.4, 0.4, 0.4]


#: Clones: a <use> of opacity 0.5 of a rect of 0.3 in <defs>; in a group of 0.8, uses of a group
#: of 0.5 in <defs>, of an opaque rect, and of it at 0.5; a drawn rect of 0.5 in a group of 0.9,
#: and an Inkscape clone of it (a <use> of the drawn element) in a group of 0.5.
CLONES = (
    '<defs><rect id="a" width="10" height="10" fill="#f00" opacity="0.3"/>'
    '<g id="b" opacity="0.5"><rect width="10" height="10" fill="#f00"/></g>'
    '<rect id="c" width="10" height="10" fill="#f00"/></defs>'
    '<use href="#a" y="5" opacity="0.5"/>'
    '<g opacity="0.8"><use href="#b" x="20" y="5"/><use xlink:href="#c" x="40" y="5"/>'
    '<use href="#c" x="60" y="5" opacity="0.5"/></g>'
    '<g opacity="0.9"><rect id="o" x="80" y="5" width="10" height="10" fill="#f00" opacity="0.5"/></g>'
    '<g opacity="0.5"><use href="#o" x="20"/></g>'
)


def test_a_clone_is_as_faded_as_the_use_and_what_it_names_together(tmp_path):
    """A ``<use>`` draws its element as a group where it stands: the use's opacity, its groups'
    and those of the elements it names multiply, and the groups' part is what fades it as a
    layer. svgelements hands the nearest down (0.3 for the first, where resvg paints 0.15).
    A <use> nested in what another clones keeps svgelements' reading (not checked here)."""
    path = tmp_path / "clones.svg"
    path.write_text(svg_text(CLONES, viewbox="0 0 120 20"))
    shapes = svgshade.read_svg(path).shapes
    pixels = render(path.read_bytes(), 120)  # RGBA, one pixel a unit, over no page
    for shape, x in zip(shapes, (5, 25, 45, 65, 85, 105), strict=True):
        assert shape.fill_alpha == pytest.approx(pixels[10, x, 3] / 255.0, abs=1.5 / 255)
    assert [round(s.fill_alpha, 6) for s in shapes] == [0.15, 0.4, 0.8, 0.4, 0.45, 0.25]
    assert [round(s.group_alpha, 6) for s in shapes] == [0.5, 0.4, 0.8, 0.4, 0.9, 0.5]


def faded_copy(text: str, opacity: float = 0.85, under: str = "") -> str:
    """``text`` (an SVG) with everything it draws in one group of ``opacity``, drawn over ``under``."""
    head, drawn = svg_parts(text)
    return f'{head}{under}<g opacity="{opacity}">{drawn}</g></svg>'


def sky_of(text: str) -> str:
    """A background for ``text`` (an SVG): a rectangle over its whole viewBox."""
    x, y, w, h = viewbox_of(text)
    return f'<rect x="{x:g}" y="{y:g}" width="{w:g}" height="{h:g}" fill="{SKY}"/>'


@pytest.mark.parametrize(
    "fixture",
    [
        "twemoji/1f431.svg",  # flat stacked fills: eyes, nose and mouth over the face
        "streamline/pear.svg",  # outlined, a ground shadow of opacity .15 of its own, bands
        "streamline/bear-face.svg",  # outlined: the faded outline hides the fills' edges under it
        "openmoji/1F600.svg",  # line art over colour fills
        "fluent/red-apple.svg",  # gradient fills, opaque of their own in the faded group
        "noto/1f60d.svg",  # gradient fills and gradient shading layers that fade out
    ],
)
@pytest.mark.parametrize("background", [False, True], ids=["over the page", "over a background"])
def test_a_faded_drawing_has_the_areas_and_shades_of_the_drawing_unfaded(tmp_path, fixture, background):
    """Over a background, the faded group is one veil over it: its shapes keep their own
    stacking (an eye is the face's detail), where before each was a veil over the background
    and every area listed was the background's."""
    assert_fading_keeps_areas_and_shades(tmp_path, (FIXTURES / fixture).read_text(), background)


def test_a_faded_glazes_edge_bounds_areas_as_it_does_unfaded(tmp_path):
    """Tux Paint's orange (Inkscape clip art): a white gloss, a gradient to transparent at 0.75,
    whose edge shows (a little over the 0.1 of an unseen edge) and cuts the orange in two. The
    group that fades the gloss fades the orange under it too: the edge shows against it as it
    did, and the orange is still two areas, where the gloss's edge read as unseen faded."""
    assert_fading_keeps_areas_and_shades(tmp_path, corpus("tuxpaint-stamps/orange.svg").read_text(), False)


def assert_fading_keeps_areas_and_shades(tmp_path, text: str, background: bool) -> None:
    """The drawing ``text`` faded to 0.85 (over a background, or over the page) lists the areas
    of the drawing unfaded, and its first five areas' shades are theirs (IoU over 0.999)."""
    source, faded_path = tmp_path / "plain.svg", tmp_path / "faded.svg"
    sky = sky_of(text) if background else ""
    source.write_text(faded_copy(text, 1.0, sky))  # in a group of 1: drawn as it is
    faded_path.write_text(faded_copy(text, under=sky))
    plain, fading = (svgshade.Analysis(svgshade.read_svg(p)) for p in (source, faded_path))
    listed, listed_faded = list_areas(plain), list_areas(fading)
    assert len(listed) == len(listed_faded) > 1
    for a, b in zip(listed, listed_faded, strict=True):
        assert b.size == pytest.approx(a.size, rel=1e-6)
        assert b.point == pytest.approx(a.point, abs=1e-6)
    for entry in listed[:5]:
        shade = svgshade.build_shade(plain, SUN, entry.point).geometry
        faded_shade = svgshade.build_shade(fading, SUN, entry.point).geometry
        assert shade.is_empty == faded_shade.is_empty
        assert shade.is_empty or iou(shade, faded_shade) > 0.999


def test_translucent_paint_alone_is_a_paint_and_a_glaze_over_paint_stays_a_veil(tmp_path):
    path = tmp_path / "glass.svg"
    path.write_text(
        svg_text(
            '<circle cx="60" cy="100" r="40" fill="#8cf" fill-opacity="0.5"/>'  # over nothing
            '<rect x="120" y="60" width="70" height="80" fill="#fc8"/>'
            '<circle cx="180" cy="100" r="30" fill="#fff" fill-opacity="0.5"/>',  # half over the rect
            viewbox="0 0 240 200",
        )
    )
    inkmap = svgshade.Analysis(svgshade.read_svg(path)).inkmap()
    alone, _, glaze = inkmap.fills
    assert alone.own_paint
    assert not alone.translucent
    assert glaze.translucent
    assert not glaze.own_paint
    assert inkmap.area_at((60, 100)).polygon.area == pytest.approx(np.pi * 40**2, rel=0.01)
    with pytest.raises(svgshade.SeedError, match="over no opaque paint"):
        inkmap.area_at((200, 100))  # the glaze where it runs past the rect, over nothing


PAINT = "#e8a33d"
FACE = f'<circle cx="100" cy="100" r="70" fill="{PAINT}"/><circle cx="80" cy="80" r="10" fill="#ffffff"/>'
GRASS = "#7fb069"
#: A background of two colours, met along y = 130: the sky above, the grass below.
SKY_AND_GRASS = f'<rect width="200" height="130" fill="{SKY}"/><rect y="130" width="200" height="70" fill="{GRASS}"/>'
#: A face of one colour painted as a gradient (its two stops alike), with a white eye.
GRADIENT_FACE = (
    f'<defs><radialGradient id="face"><stop offset="0" stop-color="{PAINT}"/>'
    f'<stop offset="1" stop-color="{PAINT}"/></radialGradient></defs>'
    '<circle cx="100" cy="100" r="70" fill="url(#face)"/><circle cx="80" cy="80" r="10" fill="#ffffff"/>'
)


@pytest.mark.parametrize(("opacity", "layer"), [(0.85, True), (0.4, False)], ids=["a faded layer", "a faint veil"])
def test_a_faded_group_over_paint_is_a_layer_of_its_own_and_a_faint_one_a_veil(tmp_path, opacity, layer):
    """A faded character over a background keeps its own stacking: the eye is the face's
    detail, and the face is an area of its own whatever lies under it; the background shows
    through it. A faint group over paint (Noto's shading layers, Fluent's motion ghosts) is a
    veil over it, as a glaze is: the area there is the background's."""
    path = tmp_path / "layer.svg"
    path.write_text(svg_text(f'{SKY_AND_GRASS}<g opacity="{opacity}">{FACE}</g>'))
    inkmap = svgshade.Analysis(svgshade.read_svg(path)).inkmap()
    sky, grass, face, eye = inkmap.fills
    assert (face.own_paint, eye.own_paint) == (layer, layer)
    assert face.translucent is not layer
    area = inkmap.area_at((120, 120))
    if layer:
        assert [s.colour for s in face.seen_through] == [GRASS, SKY]  # the topmost first
        assert sum(s.geometry.area for s in face.seen_through) == pytest.approx(face.fill.area)
        assert not eye.seen_through[0].geometry.intersects(grass.fill)  # the eye lies over the sky only
        assert area.outline.area == pytest.approx(face.fill.area, rel=1e-9)
        assert [d.area for d in area.details] == pytest.approx([eye.fill.area], rel=1e-9)
        assert sky.visible_fill.intersection(face.fill).area == pytest.approx(0, abs=1e-6)
    else:
        assert face.seen_through == eye.seen_through == ()
        # The sky's, seen through the veil (whose edge bounds it, as a translucent edge does).
        assert area.polygon.difference(sky.visible_fill).area == pytest.approx(0, abs=1e-6)
        assert area.polygon.difference(face.fill).area == pytest.approx(0, abs=1e-6)


def shaded(tmp_path, run, body: str, *extra: str) -> bytes:
    drawing, out = tmp_path / "in.svg", tmp_path / "out.svg"
    drawing.write_text(svg_text(body))
    code, _, err = run("shade", drawing, "-o", out, "--sun", "135,40", "--seed", "120,120", *extra)
    assert code == 0, err
    return out.read_bytes()


def pieces(data: bytes) -> list[etree._Element]:
    return parse_svg_bytes(data, "out.svg").getroot().xpath("//*[@class='svgshade-shade']")


def assert_renders_alike_inside(ours: bytes, truth: bytes, found: list[etree._Element]) -> None:
    """resvg renders ``ours`` as ``truth`` (two SVGs of 200 units square) within 2 levels a
    channel inside the pieces ``found``, off every piece's antialiased edge (where pieces
    meet, and where a second shadow lies over the shadow)."""
    ours_pixels, truth_pixels = render(ours, 200).astype(int), render(truth, 200).astype(int)
    inside, edges = np.zeros(ours_pixels.shape[:2], dtype=bool), np.zeros(ours_pixels.shape[:2], dtype=bool)
    for piece in found:
        alpha = render(svg_text(f'<path d="{piece.get("d")}" fill="#000"/>').encode(), 200)[..., 3]
        inside |= alpha == 255
        edges |= (alpha > 0) & (alpha < 255)
    for shift in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        edges |= np.roll(edges, shift, axis=(0, 1))
    inside &= ~edges
    assert inside.sum() > 500
    assert np.abs(ours_pixels[inside][:, :3] - truth_pixels[inside][:, :3]).max() <= 2


@pytest.mark.parametrize("opacity", [0.9, 0.3])
def test_a_faded_paints_tone_lies_over_the_pages_as_the_paint_lies_over_the_page(tmp_path, run, opacity):
    """A faded character's shade is as faded as its paint (the page's tone showing through at
    0.1), and a faint tint's is the page's shade, tinted: the tone colour composited at the
    paint's opacity over the page's tone colour, written opaque, the opacity recorded."""
    data = shaded(tmp_path, run, f'<g opacity="{opacity}">{FACE}</g>', "--tones", "shadow2,highlight")
    model = ToneModel()
    found = pieces(data)
    assert {p.get("data-tone") for p in found} == {"shadow", "shadow2", "highlight"}
    for piece in found:
        tone = piece.get("data-tone", "")
        colour = faded(model.colour(PAINT, tone), model.colour(PAGE, tone), opacity)
        assert piece.get("data-paint") == PAINT
        assert piece.get("data-alpha") == f"{opacity:g}"
        assert f"fill:{colour};fill-opacity:1;" in piece.get("style", "")
    # Against resvg: where the shade lies, the output is the page's tone under the paint's
    # tone at the paint's opacity, as a hand-painted stack of the two renders.
    plain = shaded(tmp_path, run, f'<g opacity="{opacity}">{FACE}</g>')  # no tone over the shade
    (shadow,) = pieces(plain)
    hand = svg_text(
        f'<path d="{shadow.get("d")}" fill="{model.colour(PAGE, "shadow")}"/>'
        f'<path d="{shadow.get("d")}" fill="{model.colour(PAINT, "shadow")}" fill-opacity="{opacity}"/>'
    )
    assert_renders_alike_inside(plain, hand.encode(), [shadow])


@pytest.mark.parametrize(
    ("under", "face"),
    [("", FACE), (SKY_AND_GRASS, FACE), (SKY_AND_GRASS, GRADIENT_FACE)],
    ids=["over the page", "over a background", "a gradient over a background"],
)
def test_recolor_composites_a_faded_paints_tones_again_byte_for_byte(tmp_path, run, under, face):
    night = tmp_path / "night.yaml"
    night.write_text(f'"{PAINT}": {{shadow: "#3b4a78", shadow2: "#242d52", highlight: "#c0c8e8"}}\n')
    body, args = f'{under}<g opacity="0.8">{face}</g>', ("--tones", "shadow2,highlight")
    shaded(tmp_path, run, body, *args)
    (tmp_path / "out.svg").rename(tmp_path / "day.svg")
    at_night = shaded(tmp_path, run, body, *args, "--palette", str(night))
    if face == FACE:  # one colour each piece, composited
        assert all(p.get("data-alpha") == "0.8" for p in pieces(at_night))
        assert {p.get("data-under") for p in pieces(at_night)} == ({SKY, GRASS} if under else {None})
    else:  # the gradient's pieces over the background's, its stops in the night's colours
        assert {p.get("data-paint") for p in pieces(at_night) if "url(" not in p.get("style", "")} == {SKY, GRASS}
        assert b"stop-color:#3b4a78" in at_night
    assert at_night != (tmp_path / "day.svg").read_bytes()
    code, _, err = run("recolor", tmp_path / "day.svg", "--palette", night, "-o", tmp_path / "recoloured.svg")
    assert code == 0, err
    assert (tmp_path / "recoloured.svg").read_bytes() == at_night


def test_a_faded_paints_tone_over_a_background_lies_over_the_backgrounds_tone(tmp_path, run):
    """A faded character over a background of two colours: each tone piece is split where the
    background's colours meet under it, and painted in the paint's tone composited at its
    opacity over the tone of the background there, the background recorded; against resvg,
    as a hand-painted stack of the two."""
    opacity = 0.8
    data = shaded(tmp_path, run, f'{SKY_AND_GRASS}<g opacity="{opacity}">{FACE}</g>', "--tones", "shadow2")
    model = ToneModel()
    found = pieces(data)
    assert {(p.get("data-tone"), p.get("data-under")) for p in found} == {
        (tone, under) for tone in ("shadow", "shadow2") for under in (SKY, GRASS)
    }
    hand = ""
    for piece in found:
        tone, under = piece.get("data-tone", ""), piece.get("data-under", "")
        colour = faded(model.colour(PAINT, tone), model.colour(under, tone), opacity)
        assert (piece.get("data-paint"), piece.get("data-alpha")) == (PAINT, f"{opacity:g}")
        assert f"fill:{colour};fill-opacity:1;" in piece.get("style", "")
        hand += f'<path d="{piece.get("d")}" fill="{model.colour(under, tone)}"/>'
        hand += f'<path d="{piece.get("d")}" fill="{model.colour(PAINT, tone)}" fill-opacity="{opacity}"/>'
    assert_renders_alike_inside(data, svg_text(hand).encode(), found)


#: A thermometer's glass (the Meteocons' kind): an outline drawn over a faint gradient within it.
GLASS = "M80 30 h40 v100 a35 35 0 1 1 -40 0 z"
GLASS_OUTLINE = f'<path d="{GLASS}" fill="none" stroke="#9ca3af" stroke-width="4"/>'
GLASS_FILL = (
    '<defs><linearGradient id="glass" x1="0" x2="1"><stop offset="0" stop-color="#fff" stop-opacity="0.05"/>'
    '<stop offset="1" stop-color="#d1d5db" stop-opacity="0.1"/></linearGradient>'
    '<radialGradient id="glow"><stop offset="0" stop-color="#fc0" stop-opacity="0.6"/>'
    '<stop offset="1" stop-color="#fc0" stop-opacity="0.2"/></radialGradient></defs>'
    f'<path d="{GLASS}" fill="url(#glass)"/><circle cx="170" cy="40" r="20" fill="url(#glow)"/>'
)


def test_a_veil_over_the_canvas_leaves_the_canvas_to_its_ink(tmp_path, run):
    """A translucent gradient over bare canvas hides nothing: the canvas seen through it is an
    area as the ink bounds it, the same as without the veil, and the veil is drawn again over
    the shade there. Before, every fill bounded the canvas, and the glass had no area. Where
    the veil runs over open canvas (a glow with no outline), there is still nothing to shade."""
    glass, bare = tmp_path / "glass.svg", tmp_path / "bare.svg"
    glass.write_text(svg_text(GLASS_FILL + GLASS_OUTLINE))
    bare.write_text(svg_text(GLASS_OUTLINE))
    seed = (100, 150)
    found, oracle = (svgshade.Analysis(svgshade.read_svg(p)).inkmap().area_at(seed) for p in (glass, bare))
    assert oracle.polygon.area > 3000
    assert found.polygon.area == pytest.approx(oracle.polygon.area, rel=1e-9)
    assert found.polygon.symmetric_difference(oracle.polygon).area == pytest.approx(0, abs=1e-6)
    shades = [svgshade.build_shade(svgshade.Analysis(svgshade.read_svg(p)), SUN, seed).geometry for p in (glass, bare)]
    assert iou(*shades) == 1.0
    out = tmp_path / "out.svg"
    code, _, err = run("shade", glass, "-o", out, "--sun", "135,40", "--seed", "100,150")
    assert code == 0, err
    root = parse_svg_bytes(out.read_bytes(), "out.svg").getroot()
    (copy,) = root.xpath("//*[@class='svgshade-glaze']")  # the glass, drawn again over its shade
    assert "url(#" in copy.get("style", "")
    with pytest.raises(svgshade.SeedError, match="over no opaque paint"):
        svgshade.Analysis(svgshade.read_svg(glass)).inkmap().area_at((170, 40))


def test_a_faded_gradients_tone_is_painted_as_a_faded_flat_paints(tmp_path, run):
    """A faded gradient's tone is its stops' tone colours at the group's opacity over a piece in
    the tone colour of what is under it. The oracle: a gradient of one colour renders as that
    flat colour faded does (resvg), background by background, tone by tone."""
    opacity, args = 0.8, ("--tones", "shadow2")
    flat = shaded(tmp_path, run, f'{SKY_AND_GRASS}<g opacity="{opacity}">{FACE}</g>', *args)
    graded = shaded(tmp_path, run, f'{SKY_AND_GRASS}<g opacity="{opacity}">{GRADIENT_FACE}</g>', *args)
    under = [p for p in pieces(graded) if "url(" not in p.get("style", "")]
    over = [p for p in pieces(graded) if "url(" in p.get("style", "")]
    assert {(p.get("data-tone"), p.get("data-paint")) for p in under} == {
        (tone, paint) for tone in ("shadow", "shadow2") for paint in (SKY, GRASS)
    }
    assert len(over) == len(under)
    assert all(f"fill-opacity:{opacity:g};" in p.get("style", "") for p in over)
    assert_renders_alike_inside(graded, flat, under)
