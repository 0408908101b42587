"""Glazes over a shade (palette paint, issue 26): the shading lies on top of the drawing, so a
piece painted opaque would hide the flat translucent fills the artist painted over the paint (a
gloss, a glow). Where one lies over a piece, the piece is painted in its tone colour with the
glaze composited over it.

The oracle is resvg's own compositing: the drawing with the shade painted by hand *under* the
glaze, in the tone colour, rendered beside the output with the shade on top.
"""

from __future__ import annotations

import numpy as np
import pytest
from lxml import etree

import svgshade
from helpers import svg_text
from svgshade.colour import Glaze, ToneModel, glazed, glazes_of
from svgshade.io.render import render
from svgshade.io.safexml import parse_svg_bytes

PAINT = "#e8c39e"
DISC = f'<circle cx="100" cy="100" r="70" fill="{PAINT}"/>'
#: A gloss over the lower right quarter of the disc, where a sun from the upper left shades it.
GLAZE = '<rect x="100" y="100" width="90" height="90" fill="#ffffff" fill-opacity="0.35"{extra}/>'
#: A click on each side of the glaze's edge: the glaze cuts the disc into areas of one form.
CLICKS = ("--seed", "60,80", "--seed", "140,140")
SVG = "{http://www.w3.org/2000/svg}"


def shaded(tmp_path, run, glaze: str, *extra: str) -> bytes:
    drawing, out = tmp_path / "glazed.svg", tmp_path / "out.svg"
    drawing.write_text(svg_text(DISC + glaze))
    code, _, err = run("shade", drawing, "-o", out, "--sun", "135,35", *CLICKS, *extra)
    assert code == 0, err
    return out.read_bytes()


def pieces(data: bytes) -> list[etree._Element]:
    return parse_svg_bytes(data, "out.svg").getroot().xpath("//*[@class='svgshade-shade']")


def assert_drawn_as_under_the_glaze(data: bytes, glaze: str, tone: str) -> None:
    """The output ``data`` renders as the drawing does with every shade piece painted by hand in
    the plain ``tone`` colour just before the glaze (its first element ``glaze``): the glaze over
    the shade, as resvg composites it."""
    reference = parse_svg_bytes(svg_text(DISC + glaze).encode(), "reference.svg").getroot()
    drawn = next(e for e in reference.iter(f"{SVG}rect"))
    for piece in pieces(data):
        drawn.addprevious(etree.Element(f"{SVG}path", d=piece.get("d", ""), fill=tone))
    ours = render(data, 400).astype(int)
    truth = render(etree.tostring(reference), 400).astype(int)
    off = np.abs(ours[..., :3] - truth[..., :3]).max(axis=-1) > 3
    assert off.mean() < 0.002  # the pieces' antialiased seams at the glaze's edge, no more


def test_a_flat_glaze_stays_over_the_shaded_paint_as_resvg_paints_it(tmp_path, run):
    data = shaded(tmp_path, run, GLAZE.format(extra=""))
    tone = ToneModel().colour(PAINT, "shadow")
    under = [p for p in pieces(data) if p.get("data-glaze")]
    assert under, "no piece under the glaze"
    for piece in under:
        (glaze,) = glazes_of(piece.get("data-glaze", ""))
        assert glaze.colour == "#ffffff"
        assert glaze.alpha == pytest.approx(0.35, abs=1 / 255)  # read as svgelements keeps it, in 8 bits
        assert f"fill:{glazed(tone, (glaze,))};" in piece.get("style", "")
    assert_drawn_as_under_the_glaze(data, GLAZE.format(extra=""), tone)


#: A glaze that fades (a soft light, a blush: a gradient from white at half opacity to none).
FADING = (
    '<defs><linearGradient id="g" x1="0" x2="1"><stop offset="0" stop-color="#fff" stop-opacity="0.5"/>'
    '<stop offset="1" stop-color="#fff" stop-opacity="0.1"/></linearGradient></defs>'
    '<rect x="100" y="100" width="90" height="90" fill="url(#g)"/>'
)


def test_a_gradient_glaze_is_drawn_again_over_the_shade_as_resvg_paints_it(tmp_path, run):
    """A glaze that fades has no one colour: it is drawn again over the pieces that cover it,
    in its own gradient where the shape's lies."""
    data = shaded(tmp_path, run, FADING)
    copies = parse_svg_bytes(data, "out.svg").getroot().xpath("//*[@class='svgshade-glaze']")
    assert copies
    assert not [p for p in pieces(data) if p.get("data-glaze")]  # no one colour to composite
    assert_drawn_as_under_the_glaze(data, FADING, ToneModel().colour(PAINT, "shadow"))


def test_a_glaze_that_is_filtered_is_covered_as_before(tmp_path, run):
    """A blurred glaze has no edge where its outline lies: neither composited with a hard edge
    nor drawn again unblurred, it is covered by the piece in the plain tone colour."""
    blurred = '<defs><filter id="soft"><feGaussianBlur stdDeviation="4"/></filter></defs>' + GLAZE.format(
        extra=' filter="url(#soft)"'
    )
    data = shaded(tmp_path, run, blurred)
    assert not [p for p in pieces(data) if p.get("data-glaze")]
    assert not parse_svg_bytes(data, "out.svg").getroot().xpath("//*[@class='svgshade-glaze']")


@pytest.mark.parametrize("glazes", [(), (Glaze("#ffffff", 0.35),), (Glaze("#ff0000", 0.5), Glaze("#000000", 0.25))])
def test_glazes_composite_in_painters_order_as_a_renderer_does(glazes):
    """Each glaze over what is under it, channel by channel: against resvg on the same stack."""
    stack = f'<rect width="10" height="10" fill="{PAINT}"/>' + "".join(
        f'<rect width="10" height="10" fill="{g.colour}" fill-opacity="{g.alpha}"/>' for g in glazes
    )
    pixel = render(svg_text(stack, viewbox="0 0 10 10").encode(), 10)[5, 5, :3].astype(int)
    colour = glazed(PAINT, glazes)
    assert np.abs(pixel - [int(colour[i : i + 2], 16) for i in (1, 3, 5)]).max() <= 1


def test_recolor_composites_the_glazes_again_byte_for_byte(tmp_path, run):
    night = tmp_path / "night.yaml"
    night.write_text(f'"{PAINT}": {{shadow: "#3b4a78", shadow2: "#242d52", highlight: "#c0c8e8"}}\n')
    args = ("--tones", "shadow2,highlight")
    shaded(tmp_path, run, GLAZE.format(extra=""), *args)
    (tmp_path / "out.svg").rename(tmp_path / "day.svg")
    at_night = shaded(tmp_path, run, GLAZE.format(extra=""), *args, "--palette", str(night))
    assert [p for p in pieces(at_night) if p.get("data-glaze")]
    code, _, err = run("recolor", tmp_path / "day.svg", "--palette", night, "-o", tmp_path / "recoloured.svg")
    assert code == 0, err
    assert (tmp_path / "recoloured.svg").read_bytes() == at_night


def test_the_studio_relight_marks_a_glazed_piece_so_the_palette_panel_skips_it(tmp_path):
    """The studio's palette panel lists each paint's tone colours from the pieces it draws: a
    piece under a glaze is painted in a composite, not the paint's tone colour, and says so."""
    from svgshade.animation.frames import read_frame_files
    from svgshade.animation.job import load_job
    from svgshade.apps.relight import RelightSettings, relight
    from svgshade.apps.variations import PlannedShade
    from svgshade.colour import Palette

    (tmp_path / "f1.svg").write_text(svg_text(DISC + GLAZE.format(extra="")))
    (tmp_path / "job.yaml").write_text(
        "frames: [f1.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 35}}\n"
        "shades:\n  - name: under\n    seeds: [{frame: 1, at: [140, 140]}]\n"
    )
    job = load_job(tmp_path / "job.yaml")
    (frame,) = read_frame_files([tmp_path / "f1.svg"])
    planned = PlannedShade.of("under", ((140.0, 140.0),), job.shades[0])
    (relit,) = relight(frame, svgshade.Sun(135, 35), [planned], RelightSettings("invisible", 0.0, palette=Palette()))
    assert relit.pieces
    assert all(p.glazed for p in relit.pieces)  # the area lies under the glaze, all of it
    tone = ToneModel().colour(PAINT, "shadow")
    assert all(p.colour != tone for p in relit.pieces)
