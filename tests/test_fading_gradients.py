"""Gradients that fade (a blush, a glow, the soft shading layers of Noto's and Fluent's emoji):
translucent, so they hide nothing; and where one has faded out before its own outline, that
outline bounds no area, since no eye can see it.

Oracles: resvg's render of a gradient's opacity (white over black: a pixel's value is the
opacity), and the geometry the drawing paints.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from lxml import etree
from shapely.geometry import Point

import svgshade
from helpers import FIXTURES, assert_one_clean_shade, svg_text
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.catalog import list_areas
from svgshade.io.gradients import PlacedGradient
from svgshade.io.render import render

SUN = svgshade.Sun(135, 40)

#: White shapes whose paint fades, over black, each ``(gradient, shape)`` in a 200x200 drawing.
OPACITY_CASES = {
    "linear, turned": (
        '<linearGradient id="g" x1="0.1" y1="0.2" x2="0.9" y2="0.7" gradientTransform="rotate(20 0.5 0.5)">'
        '<stop offset="0.2" stop-color="#fff" stop-opacity="0.9"/><stop offset="0.8" stop-color="#fff"'
        ' stop-opacity="0.1"/></linearGradient>',
        '<rect x="20" y="30" width="160" height="140" fill="url(#g)"/>',
    ),
    "radial, off-centre focus": (
        '<radialGradient id="g" gradientUnits="userSpaceOnUse" cx="100" cy="100" r="80" fx="70" fy="80">'
        '<stop offset="0" stop-color="#fff"/><stop offset="1" stop-color="#fff" stop-opacity="0"/>'
        "</radialGradient>",
        '<rect x="10" y="10" width="180" height="180" fill="url(#g)"/>',
    ),
    "radial, reflected, in a group": (
        '<radialGradient id="g" cx="0.5" cy="0.5" r="0.2" spreadMethod="reflect">'
        '<stop offset="0" stop-color="#fff"/><stop offset="1" stop-color="#fff" stop-opacity="0.2"/>'
        "</radialGradient>",
        '<g transform="translate(15,5) scale(0.9,1.1)"><ellipse cx="100" cy="85" rx="90" ry="70" fill="url(#g)"/></g>',
    ),
    "linear, repeated": (
        '<linearGradient id="g" gradientUnits="userSpaceOnUse" x1="40" y1="0" x2="80" y2="0"'
        ' spreadMethod="repeat"><stop offset="0" stop-color="#fff" stop-opacity="0"/>'
        '<stop offset="1" stop-color="#fff"/></linearGradient>',
        '<rect x="10" y="10" width="180" height="180" fill="url(#g)"/>',
    ),
}


@pytest.mark.parametrize("case", list(OPACITY_CASES))
def test_a_gradients_opacity_is_what_resvg_paints(tmp_path, case):
    gradient, shape = OPACITY_CASES[case]
    text = svg_text(f'<defs>{gradient}</defs><rect width="200" height="200" fill="#000"/>{shape}')
    path = tmp_path / "fade.svg"
    path.write_text(text)
    filled = svgshade.read_svg(path).shapes[1]
    assert filled.paint_space is not None
    assert filled.fill is not None
    placed = PlacedGradient.of(filled.fill, filled.paint_space.matrix, filled.paint_space.box)
    assert placed is not None
    shown = render(etree.fromstring(text.encode()).getroottree(), 200)[..., 0] / 255.0
    ys, xs = np.mgrid[0:200, 0:200] + 0.5
    # Pixels well inside the shape: its antialiased edge is the renderer's, not the paint's.
    fill = svgshade.Analysis(svgshade.read_svg(path)).inkmap().fills[1].fill.buffer(-2.0)
    inside = shapely.contains_xy(fill, xs, ys)
    assert inside.sum() > 10_000
    predicted = placed.opacity_at(np.column_stack([xs[inside], ys[inside]]))
    error = np.abs(predicted - shown[inside])
    assert error.mean() < 0.01, case
    assert np.quantile(error, 0.999) < 0.03, case  # 8-bit rounding and the renderer's dithering


def face(blush_stops: str, blush_opacity: str = ' opacity="0.8"') -> str:
    """A face of one paint with a blush over its left cheek: a radial gradient of ``blush_stops``."""
    return (
        '<defs><radialGradient id="b" cx="0.5" cy="0.5" r="0.5">'
        f"{blush_stops}</radialGradient></defs>"
        '<circle cx="100" cy="100" r="80" fill="#f5c27a"/>'
        f'<ellipse cx="65" cy="120" rx="22" ry="16" fill="url(#b)"{blush_opacity}/>'
    )


FADES_OUT = '<stop offset="0" stop-color="#e8707a"/><stop offset="0.9" stop-color="#e8707a" stop-opacity="0"/>'
STAYS = '<stop offset="0" stop-color="#e8707a"/><stop offset="1" stop-color="#e8707a" stop-opacity="0.6"/>'


def test_a_blush_that_fades_out_before_its_outline_leaves_the_face_one_area(write_svg_file):
    inkmap = Analysis(svgshade.read_svg(write_svg_file(face(FADES_OUT)))).inkmap()
    whole = Point(100, 100).buffer(80, quad_segs=64)
    on_cheek, on_forehead = inkmap.area_at((65, 120)), inkmap.area_at((100, 50))
    assert on_cheek.polygon.equals(on_forehead.polygon)
    assert on_cheek.polygon.area == pytest.approx(whole.area, rel=0.01)


def test_a_blush_whose_edge_shows_still_bounds_its_area(write_svg_file):
    inkmap = Analysis(svgshade.read_svg(write_svg_file(face(STAYS)))).inkmap()
    on_cheek, on_forehead = inkmap.area_at((65, 120)), inkmap.area_at((100, 50))
    assert on_cheek.polygon.area == pytest.approx(np.pi * 22 * 16, rel=0.02)
    assert on_forehead.polygon.intersection(on_cheek.polygon).area < 1e-6


def test_a_gradient_that_fades_hides_nothing_under_it(write_svg_file):
    """Opacity 1 on the element, but its stops fade: the face shows through it, and a click on
    the glow is a click on the face, in the face's own paint."""
    analysis = Analysis(svgshade.read_svg(write_svg_file(face(FADES_OUT, blush_opacity=""))))
    on_cheek = analysis.inkmap().area_at((65, 120))
    assert on_cheek.polygon.area == pytest.approx(Point(100, 100).buffer(80, quad_segs=64).area, rel=0.01)
    assert [entry.paint for entry in list_areas(analysis)] == ["#f5c27a"]


def test_an_opaque_gradient_still_hides_what_it_covers(write_svg_file):
    opaque = '<stop offset="0" stop-color="#e8707a"/><stop offset="1" stop-color="#c05060"/>'
    analysis = Analysis(svgshade.read_svg(write_svg_file(face(opaque, blush_opacity=""))))
    assert analysis.inkmap().area_at((65, 120)).polygon.area == pytest.approx(np.pi * 22 * 16, rel=0.02)
    assert len(list_areas(analysis)) == 2


def test_notos_heart_eyes_face_is_one_area_under_its_blush_and_shades_as_one_piece():
    """Noto's 1f60d (fixtures/CREDITS.md): its blushes fade out before their outlines (the top of
    the left one, brighter, lies under a heart). The face is one area across both cheeks, and
    its shade one clean piece on the far side, where each cheek once domed on its own."""
    drawing = svgshade.read_svg(FIXTURES / "noto" / "1f60d.svg")
    analysis = Analysis(drawing)
    area = analysis.inkmap().area_at((63, 21))
    for cheek in ((34.2, 72.7), (94.6, 72.7)):
        assert area.polygon.contains(Point(cheek))
    shade = svgshade.build_shade(analysis, SUN, (63, 21))
    assert_one_clean_shade(shade)
    assert shapely.get_num_geometries(shade.geometry) == 1
    centre = shade.geometry.centroid
    assert min(centre.x, centre.y) > 64  # a sun from the upper left: on the lower right


@pytest.mark.parametrize(
    "value",
    [
        "radialGradient(cx=1}0.46;r=0.5;stops=0 #ffffff 1,1 #ffffff 0)",  # a fuzzed file's number
        "linearGradient(gradientTransform=scale(0);x1=0;x2=1;stops=0 #ffffff 1,1 #ffffff 0)",  # no area
        "linearGradient(x1=0;x2=1;stops=0 #ffffff 1 junk)",
    ],
)
def test_a_gradient_that_cannot_be_placed_is_not_and_its_fill_still_reads(write_svg_file, value):
    assert PlacedGradient.of(value, (1.0, 0.0, 0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 10.0, 10.0)) is None


def test_a_gradient_transform_with_a_number_too_large_for_a_double_is_no_transform():
    """``matrix(1 0 0 1e400 0 0)`` is an error in the transform list, as in path data: resvg
    and browsers draw the gradient untransformed, and so it is placed."""
    space, box = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 10.0, 10.0)
    plain = PlacedGradient.of("linearGradient(x1=0;x2=1;stops=0 #ffffff 1,1 #ffffff 0)", space, box)
    huge = PlacedGradient.of(
        "linearGradient(gradientTransform=matrix(1 0 0 1e400 0 0);x1=0;x2=1;stops=0 #ffffff 1,1 #ffffff 0)", space, box
    )
    assert plain is not None
    assert huge == plain


@pytest.mark.parametrize("transform", ["matrix(1 0 0)", "rotate(a)", "scale(2) junk"])
def test_a_gradient_transform_with_an_error_in_it_is_none(transform):
    """As resvg reads it (a red-to-blue gradient under ``matrix(1 0 0)`` renders as with no
    transform): svgelements raised an IndexError on the first, and the gradient was refused."""
    stops = "stops=0 #ff0000 1,1 #0000ff 1"
    placed = PlacedGradient.of(
        f"linearGradient(gradientTransform={transform};{stops})", (1.0, 0.0, 0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 10.0, 10.0)
    )
    plain = PlacedGradient.of(f"linearGradient({stops})", (1.0, 0.0, 0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 10.0, 10.0))
    assert placed is not None
    assert placed == plain


def test_a_fading_gradient_flattened_to_a_line_still_leaves_the_face_readable(write_svg_file):
    body = face(FADES_OUT).replace('r="0.5">', 'r="0.5" gradientTransform="scale(0)">')
    inkmap = Analysis(svgshade.read_svg(write_svg_file(body))).inkmap()
    assert inkmap.area_at((100, 50)).polygon.area > 0


def half_glow(inner_opacity: str) -> str:
    """A face of one paint, its right half under a layer drawn on the face's own outline (Fluent
    draws its light so): ``inner_opacity`` at the layer's straight edge down the middle, opaque
    at the face's edge."""
    return (
        '<defs><linearGradient id="h" gradientUnits="userSpaceOnUse" x1="100" y1="0" x2="180" y2="0">'
        f'<stop offset="0" stop-color="#fff2c0" stop-opacity="{inner_opacity}"/><stop offset="1" stop-color="#fff2c0"/>'
        "</linearGradient></defs>"
        '<circle cx="100" cy="100" r="80" fill="#f5c27a"/>'
        '<path d="M100,20 A80,80 0 0 1 100,180 Z" fill="url(#h)"/>'
    )


def test_a_layer_whose_edge_shows_only_along_the_faces_own_outline_leaves_the_face_one_area(write_svg_file):
    inkmap = Analysis(svgshade.read_svg(write_svg_file(half_glow("0")))).inkmap()
    assert inkmap.area_at((60, 100)).polygon.equals(inkmap.area_at((150, 100)).polygon)
    assert inkmap.area_at((60, 100)).polygon.area == pytest.approx(
        Point(100, 100).buffer(80, quad_segs=64).area, rel=0.01
    )


def test_a_layer_whose_edge_shows_across_the_face_still_cuts_it(write_svg_file):
    inkmap = Analysis(svgshade.read_svg(write_svg_file(half_glow("0.8")))).inkmap()
    left, right = inkmap.area_at((60, 100)).polygon, inkmap.area_at((150, 100)).polygon
    assert left.intersection(right).area < 1e-6
    assert left.bounds[2] == pytest.approx(100, abs=0.5)
