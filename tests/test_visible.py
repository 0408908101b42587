"""Areas as a paint bucket sees them: only what is painted on top bounds them (issue 9).

Each case is checked against Eq. 1, (1 - cos theta) / 2 of the visible area, or against
the geometry the drawing paints.
"""

from __future__ import annotations

import math

import pytest
import shapely
from shapely.geometry import Point, box
from shapely.geometry.base import BaseGeometry

import svgshade
from helpers import eq1_fraction
from svgshade.geometry.analysis import Analysis

SUN = svgshade.Sun(135, 40)
CLICK = (215, 215)
DISC = '<circle cx="200" cy="200" r="100" fill="#f5c27a"{extra}/>'


def drawing_of(write_svg_file, body: str) -> svgshade.Drawing:
    return svgshade.read_svg(write_svg_file(body, viewbox="0 0 400 400"))


def far_side_shade(drawing: svgshade.Drawing, inner_radius: float) -> svgshade.Shade:
    """The disc's shade, checked: inside the visible disc, on the far side, Eq. 1 within 3%."""
    shade = svgshade.build_shade(drawing, SUN, CLICK)
    disc = Point(200, 200).buffer(inner_radius + 0.5, quad_segs=64)
    assert shade.geometry.difference(disc).area < 1e-6 * disc.area
    assert shade.geometry.centroid.x > 200
    assert shade.geometry.centroid.y > 200
    expected = eq1_fraction(SUN.elevation) * math.pi * inner_radius**2
    assert shade.geometry.area == pytest.approx(expected, rel=0.03)
    return shade


def test_a_stroke_hidden_under_a_disc_bounds_nothing(write_svg_file):
    rect = '<rect x="150" y="230" width="100" height="160" fill="#8ac" stroke="#000" stroke-width="3"/>'
    body = rect + DISC.format(extra=' stroke="#000" stroke-width="2"')
    far_side_shade(drawing_of(write_svg_file, body), inner_radius=99)


def test_stacked_fills_without_strokes_shade_the_top_disc_under_its_eye(write_svg_file):
    body = (
        '<circle cx="200" cy="200" r="112" fill="#2b2b3a"/>'
        + DISC.format(extra="")
        + '<circle cx="165" cy="170" r="12" fill="#fff"/>'  # the eye, on the lit side
    )
    shade = far_side_shade(drawing_of(write_svg_file, body), inner_radius=100)
    assert len(shade.area.details) == 1  # the eye: walked under, not painted over
    assert shade.area.outline.area == pytest.approx(math.pi * 100**2, rel=0.01)


def test_a_fill_cut_below_a_disc_bounds_nothing(write_svg_file):
    body = '<rect x="0" y="0" width="200" height="400" fill="#7c9"/>' + DISC.format(extra="")
    far_side_shade(drawing_of(write_svg_file, body), inner_radius=100)


CHIN_OVER_NECK = (
    '<path d="M175,190 V400 M225,190 V400" stroke="#000" stroke-width="2"/>'
    '<rect x="175" y="190" width="50" height="210" fill="#f2c9a0" stroke="#000" stroke-width="2"/>'
    '<circle cx="200" cy="140" r="60" fill="#f2c9a0" stroke="#000" stroke-width="2"/>'
)


def test_the_chin_casts_a_band_across_the_whole_visible_neck(write_svg_file):
    """Section 4.4, Eq. 5: a sun shifts the chin's rim by the drag's length along the light."""
    drawing = drawing_of(write_svg_file, CHIN_OVER_NECK)
    shadow = svgshade.build_shadow(drawing, svgshade.Sun(90, 45), (200, 170), (200, 215))
    x0, _y0, x1, _y1 = shadow.geometry.bounds
    assert x0 < 177
    assert x1 > 223
    assert shadow.geometry.area == pytest.approx(50 * 45, rel=0.15)
    neck = shadow.area.polygon
    assert neck.bounds[1] < 201  # the neck's visible top is the chin's rim, not its hidden edge


def test_a_head_over_a_neck_bounds_the_neck(write_svg_file):
    drawing = drawing_of(write_svg_file, CHIN_OVER_NECK)
    neck = Analysis(drawing).inkmap().area_at((200, 300)).polygon
    head = Point(200, 140).buffer(60)
    assert neck.intersection(head).area < 1.0
    visible_neck = box(176, 190, 224, 400).difference(head)
    assert neck.area == pytest.approx(visible_neck.area, rel=0.02)
    chin = Analysis(drawing).inkmap().area_at((200, 140)).polygon
    assert chin.area == pytest.approx(math.pi * 59**2, rel=0.01)  # not cut by the neck's hidden top


def test_a_gloss_blob_at_the_rim_is_walked_under_and_not_painted(write_svg_file):
    # A blob on the far side whose edge touches the rim from inside (it covers the stroke there).
    gloss = '<circle cx="266.6" cy="244.4" r="20" fill="#fff"/>'
    body = DISC.format(extra=' stroke="#000" stroke-width="2"') + gloss
    drawing = drawing_of(write_svg_file, body)
    shade = svgshade.build_shade(drawing, SUN, CLICK)
    (detail,) = shade.area.details
    assert shade.geometry.intersection(detail).area < 1e-6
    assert shade.area.outline.area == pytest.approx(math.pi * 99**2, rel=0.01)  # the rim is whole
    # The shade is Eq. 1's, less the blob where it lies in it.
    eq1 = eq1_fraction(SUN.elevation) * math.pi * 99**2
    assert shade.geometry.area + detail.intersection(shade.geometry.convex_hull).area == pytest.approx(eq1, rel=0.03)


def test_a_stroke_across_an_area_divides_it(write_svg_file):
    body = (
        DISC.format(extra=' stroke="#000" stroke-width="2"') + '<path d="M90,200 H310" stroke="#000" stroke-width="3"/>'
    )
    area = Analysis(drawing_of(write_svg_file, body)).inkmap().area_at(CLICK)
    assert area.polygon.bounds[1] > 200  # the lower half only
    assert not area.details


def test_translucent_paint_bounds_areas_and_hides_nothing(write_svg_file):
    veil = '<rect x="150" y="100" width="200" height="60" fill="#000" fill-opacity="0.3"/>'
    line = '<path d="M200,100 V300" stroke="#000" stroke-width="2"/>'
    body = DISC.format(extra=' stroke="#000" stroke-width="2"') + line + veil
    inkmap = Analysis(drawing_of(write_svg_file, body)).inkmap()
    under_veil = inkmap.area_at((250, 130)).polygon
    assert under_veil.bounds[0] > 199  # the line under the veil still bounds
    assert under_veil.bounds[3] == pytest.approx(160, abs=0.5)  # the veil's edge bounds
    inside_disc = Point(200, 200).buffer(99, quad_segs=64)
    expected = inside_disc.intersection(box(201, 100, 350, 160)).area
    assert under_veil.area == pytest.approx(expected, rel=0.02)
    beside = inkmap.area_at((250, 250)).polygon
    assert beside.intersects(under_veil) is False or beside.intersection(under_veil).area < 1e-6
    assert beside.bounds[1] > 159  # the veil's edge bounds the area below it


@pytest.mark.parametrize(
    "hidden",
    [
        'style="display:none"',
        'visibility="hidden"',
        'opacity="0"',
    ],
)
def test_hidden_shapes_neither_hide_nor_bound(write_svg_file, hidden):
    over = f'<rect x="150" y="150" width="200" height="200" fill="#000" stroke="#000" {hidden}/>'
    body = DISC.format(extra=' stroke="#000" stroke-width="2"') + over
    far_side_shade(drawing_of(write_svg_file, body), inner_radius=99)


def test_an_unpainted_area_inside_line_art_is_an_area(write_svg_file):
    body = '<circle cx="200" cy="200" r="100" fill="none" stroke="#000" stroke-width="2"/>'
    far_side_shade(drawing_of(write_svg_file, body), inner_radius=99)


def test_a_dashed_outline_is_dashes_and_closes_nothing(write_svg_file):
    dashed = '<circle cx="200" cy="200" r="100" fill="none" stroke="#000" stroke-width="2" stroke-dasharray="10 6"/>'
    drawing = drawing_of(write_svg_file, dashed)
    with pytest.raises(svgshade.SeedError, match="not inside a closed area"):
        svgshade.build_shade(drawing, SUN, CLICK)
    ink = Analysis(drawing).inkmap().ink[0]
    assert ink.area == pytest.approx(2 * math.pi * 100 * 10 / 16 * 2, rel=0.02)  # the dashes' share of the ring


def test_a_dash_pattern_scales_with_its_transform(write_svg_file):
    dashed = (
        '<g transform="scale(2)"><circle cx="100" cy="100" r="50" fill="none" stroke="#000" '
        'stroke-width="1" stroke-dasharray="5 3"/></g>'
    )
    (shape,) = drawing_of(write_svg_file, dashed).shapes
    assert shape.dashes == pytest.approx((10, 6))


CLIP_LEFT_HALF = '<defs><clipPath id="left"><rect x="0" y="0" width="200" height="400"/></clipPath></defs>'


@pytest.mark.parametrize("how", ['clip-path="url(#left)"', 'style="clip-path:url(#left)"', "group"])
def test_a_clip_path_cuts_the_geometry(write_svg_file, how):
    disc = '<circle cx="200" cy="200" r="100" fill="#f5c27a"/>'
    clipped = f'<g clip-path="url(#left)">{disc}</g>' if how == "group" else disc.replace("/>", f" {how}/>")
    under = '<rect x="180" y="80" width="160" height="240" fill="#68c" stroke="#000" stroke-width="2"/>'
    inkmap = Analysis(drawing_of(write_svg_file, CLIP_LEFT_HALF + under + clipped)).inkmap()
    half = inkmap.area_at((150, 200)).polygon
    assert half.area == pytest.approx(math.pi * 100**2 / 2, rel=0.01)
    right = inkmap.area_at((260, 200)).polygon  # the clipped-off half hides nothing of the rect
    visible_half = Point(200, 200).buffer(100, quad_segs=64).intersection(box(0, 0, 200, 400))
    assert right.area == pytest.approx(box(181, 81, 339, 319).difference(visible_half).area, rel=0.02)


def test_a_clip_path_follows_the_transforms_of_the_clipped_element(write_svg_file):
    disc = (
        '<g transform="translate(100 0)"><circle cx="100" cy="200" r="100" fill="#f5c27a" clip-path="url(#left)"/></g>'
    )
    half = Analysis(drawing_of(write_svg_file, CLIP_LEFT_HALF + disc)).inkmap().area_at((150, 200)).polygon
    # The clip is in the circle's user space, moved with it: x up to 300 in the root's.
    assert half.bounds[2] == pytest.approx(300, abs=0.5)
    assert half.area == pytest.approx(math.pi * 100**2, rel=0.01)


@pytest.mark.parametrize(
    "clip",
    [
        '<clipPath id="left"><use href="#half"/></clipPath>',
        '<clipPath id="left"><use xlink:href="#half"/></clipPath>',
        '<clipPath id="left"><use href="#again"/></clipPath><use id="again" href="#half"/>',  # a use of a use
        '<clipPath id="left"><use href="#moved" transform="translate(-100 0)"/></clipPath>'
        '<rect id="moved" x="100" y="0" width="200" height="400"/>',
    ],
)
def test_a_clip_drawn_by_use_clips_by_the_shape_it_names(write_svg_file, clip):
    """SVGO writes a shape a clip repeats once, and the clip as a <use> of it (Noto's emoji):
    the clip is the shape it names, placed where the use places it. It used to clip the whole
    shape away (Noto's right cherry, red over the stem's green, was not in the drawing)."""
    defs = f'<defs><rect id="half" x="0" y="0" width="200" height="400"/>{clip}</defs>'
    disc = '<circle cx="200" cy="200" r="100" fill="#f5c27a" clip-path="url(#left)"/>'
    namespaces = 'xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"'
    svg = f'<svg {namespaces} width="400" height="400">{defs}{disc}</svg>'
    half = Analysis(svgshade.read_svg(write_svg_file(svg))).inkmap().area_at((150, 200)).polygon
    assert half.bounds[2] == pytest.approx(200, abs=0.5)
    assert half.area == pytest.approx(math.pi * 100**2 / 2, rel=0.01)


def test_a_mask_clips_by_its_shapes(write_svg_file):
    mask = '<defs><mask id="m"><rect x="0" y="0" width="200" height="400" fill="#fff"/></mask></defs>'
    disc = '<circle cx="200" cy="200" r="100" fill="#f5c27a" mask="url(#m)"/>'
    half = Analysis(drawing_of(write_svg_file, mask + disc)).inkmap().area_at((150, 200)).polygon
    assert half.area == pytest.approx(math.pi * 100**2 / 2, rel=0.01)


def test_a_bounding_box_clip_is_placed_on_the_shape(write_svg_file):
    clip = '<defs><clipPath id="bb" clipPathUnits="objectBoundingBox"><rect width="0.5" height="1"/></clipPath></defs>'
    disc = '<circle cx="200" cy="200" r="100" fill="#f5c27a" clip-path="url(#bb)"/>'
    half = Analysis(drawing_of(write_svg_file, clip + disc)).inkmap().area_at((150, 200)).polygon
    assert half.bounds[2] == pytest.approx(200, abs=0.5)


def test_on_a_large_drawing_the_background_is_refused_and_enclosed_areas_still_found(write_svg_file):
    """Past RASTER_FROM obstacles a raster answers "certainly open" first: it must never take
    an enclosed area for background (a flood only reaches the edge through free cells)."""
    from svgshade.geometry.canvas import RASTER_FROM

    dots = "".join(
        f'<circle cx="{20 + 15 * (i % 26)}" cy="{20 + 15 * (i // 26)}" r="3" fill="#000"/>' for i in range(26 * 26)
    )
    ring = '<circle cx="200" cy="200" r="30" fill="none" stroke="#000" stroke-width="2"/>'
    drawing = drawing_of(write_svg_file, dots + ring)
    inkmap = Analysis(drawing).inkmap()
    assert len(inkmap.canvas.polygons) >= RASTER_FROM
    with pytest.raises(svgshade.SeedError, match="not inside a closed area"):
        inkmap.area_at((27.5, 27.5))
    inside_ring = inkmap.area_at((190.5, 207.5))  # between the dots inside the ring
    assert inside_ring.outline.area == pytest.approx(math.pi * 29**2, rel=0.02)


def test_a_ladybug_whose_spots_touch_its_edge_keeps_its_whole_back(write_svg_file):
    """Spots painted on the back, two of them touching its edge from inside: details, walked
    under, not painted over; the back is not cut where they touch."""
    back = '<circle cx="200" cy="200" r="100" fill="#d42a20" stroke="#000" stroke-width="2"/>'
    spots = "".join(
        f'<circle cx="{200 + d * math.cos(a):.2f}" cy="{200 + d * math.sin(a):.2f}" r="{r}" fill="#111"/>'
        for d, a, r in ((82, 0.6, 18), (84, 2.2, 16), (40, 4.0, 14), (30, 1.2, 12))  # the first two touch
    )
    drawing = drawing_of(write_svg_file, back + spots)
    shade = svgshade.build_shade(drawing, SUN, CLICK)
    assert len(shade.area.details) == 4
    assert shade.area.outline.area == pytest.approx(math.pi * 99**2, rel=0.01)
    for spot in shade.area.details:
        assert shade.geometry.intersection(spot).area < 1e-6


def test_a_veils_edge_bounds_areas_but_not_the_form_they_are_cut_from(write_svg_file):
    """A glaze over half a disc (a glow, a blush whose edge shows) cuts it into two areas, as
    issue 9's rule says, but an artist shades the disc as one form whatever glazes lie on it:
    both areas take the disc's surface, and their shades together are Eq. 1's crescent of the
    whole disc. Domed apart, each half would take its own crescent, the veil's edge its rim.
    A gloss at the rim of one half is its detail (walked under), as on a disc with no veil."""
    veil = '<rect x="200" y="80" width="130" height="250" fill="#fff" fill-opacity="0.3"/>'
    gloss = '<circle cx="112" cy="180" r="10" fill="#fff"/>'  # touching the rim, on the lit side
    analysis = Analysis(drawing_of(write_svg_file, DISC.format(extra="") + veil + gloss))
    left, right = (svgshade.build_shade(analysis, SUN, click) for click in ((170, 230), (230, 230)))
    assert right.area.polygon.bounds[0] == pytest.approx(200, abs=0.5)  # the veil's edge bounds the area
    assert left.area.polygon.bounds[2] == pytest.approx(200, abs=0.5)
    assert any(d.covers(Point(112, 180)) for d in left.area.details)
    assert left.area.outline.area == pytest.approx(math.pi * 100**2 / 2, rel=0.01)  # the gloss walked under
    assert left.area.form is right.area.form
    assert left.area.form.silhouette.area == pytest.approx(math.pi * 100**2, rel=0.01)
    together = left.geometry.union(right.geometry)
    assert left.geometry.area > 0.05 * together.area  # the crescent runs across the veil's edge
    assert together.area == pytest.approx(eq1_fraction(SUN.elevation) * math.pi * 100**2, rel=0.03)
    assert together.centroid.x > 200  # on the far side
    assert together.centroid.y > 200


def test_translucent_cuts_make_the_faces_the_whole_paint_cut_at_once_makes():
    """Part by part (issue 24's tiling of translucent tiles), the faces are those of the
    naive cut of the whole paint by each fill in turn: as many, of the same areas, tiling
    the paint, none crossing a cut."""
    from svgshade.geometry import overlay
    from svgshade.geometry.areas import _faces

    region = Point(50, 50).buffer(45).difference(Point(50, 50).buffer(10))
    cuts: list[BaseGeometry] = [box(x, y, x + 17, y + 13) for x in range(0, 90, 11) for y in range(0, 90, 23)]
    naive: list[BaseGeometry] = [region]
    for cut in cuts:
        naive = [
            h
            for g in naive
            for h in ((overlay.intersection(g, cut), overlay.difference(g, cut)) if g.intersects(cut) else (g,))
            if not h.is_empty
        ]
    expected = sorted(round(g.area, 6) for part in naive for g in shapely.get_parts(part) if g.geom_type == "Polygon")
    faces = _faces([region], cuts)
    assert sorted(round(f.area, 6) for f in faces) == expected
    assert sum(f.area for f in faces) == pytest.approx(region.area)
    for face in faces:
        for cut in cuts:
            inside = face.intersection(cut).area
            assert inside == pytest.approx(0, abs=1e-6) or inside == pytest.approx(face.area, rel=1e-6)


@pytest.mark.parametrize("clip", ['clip-path="url(#left)"', 'mask="url(#m)"'])
def test_a_clip_under_nested_transforms_is_where_resvg_clips(write_svg_file, clip):
    """The clip's user space is the clipping element's: its own transform, then each of its
    groups' outward. They were composed the wrong way round, which is the same for one
    transform and not for two: a masked group inside a moved and scaled one (Vite+'s logo
    drawn at another scale) was clipped at the wrong place, and its shapes vanished."""
    from svgshade.io.render import render

    defs = (
        '<defs><clipPath id="left"><rect x="0" y="0" width="200" height="400"/></clipPath>'
        '<mask id="m" maskUnits="userSpaceOnUse" style="mask-type:alpha">'
        '<rect x="0" y="0" width="200" height="400" fill="#fff"/></mask></defs>'
    )
    body = (
        '<g transform="translate(40 30)"><g transform="scale(0.8) rotate(10 200 200)">'
        f'<g {clip} transform="translate(20 0) scale(0.9)"><circle cx="200" cy="200" r="100" fill="#f5c27a"/></g>'
        "</g></g>"
    )
    path = write_svg_file(defs + body, viewbox="0 0 400 400")
    (painted,) = Analysis(svgshade.read_svg(path)).inkmap().painted
    covered = render(path.read_bytes(), 400)[..., 3] > 127  # one pixel a unit
    ys, xs = covered.nonzero()
    assert painted.visible_fill.area == pytest.approx(covered.sum(), rel=0.02)
    x0, y0, x1, y1 = painted.visible_fill.bounds
    assert (x0, y0, x1, y1) == pytest.approx((xs.min(), ys.min(), xs.max() + 1, ys.max() + 1), abs=1.5)


@pytest.mark.parametrize("corner", ["110", "109.999999999"], ids=["touching", "missing by a rounding error"])
def test_a_shape_that_misses_another_piece_of_the_paint_by_a_rounding_error_still_divides_it(write_svg_file, corner):
    """Fxemoji's envelope: its back shows as a left and a right flap either side of the front
    flaps, which divide them, so each flap is an area of its own; the front flaps lie on the
    back, so the back's form runs on under them, the whole back. Whether a front flap's
    corner touches the far flap or misses it by a rounding error (here a billionth of a unit,
    as flattening at another scale left it) must not decide that: missing it, the front flap
    read as a detail of the near one, whose form became the whole back with a hole."""
    back = '<rect x="0" y="0" width="200" height="100" fill="#4a90d9"/>'
    front = (
        f'<path d="M90 0 L{corner} 0 L90 50 Z" fill="#f5a623"/>'  # meets the right flap at a corner only
        '<path d="M110 0 L110 100 L90 100 L90 50 Z" fill="#e2504c"/>'
    )
    inkmap = Analysis(drawing_of(write_svg_file, back + front)).inkmap()
    left = inkmap.area_at((20, 80))
    assert left.details == ()
    assert left.outline.area == pytest.approx(90 * 100, rel=1e-6)  # the flap itself
    assert left.form.silhouette.area == pytest.approx(200 * 100, rel=1e-6)  # the whole back, no hole
    assert left.form is inkmap.area_at((180, 80)).form  # the right flap's too
