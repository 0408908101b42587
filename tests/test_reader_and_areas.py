"""The reader (shapes, transforms, use, units, layers, visibility) and the areas it bounds."""

import math

import numpy as np
import pytest
from shapely.geometry import Point

import svgshade
from helpers import eq1_fraction
from svgshade.errors import SeedError
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.catalog import list_areas
from svgshade.geometry.ink import shape_fill_area
from svgshade.io.render import render

SUN = svgshade.Sun(135, 40)


def test_every_shape_kind_is_read_in_user_units(write_svg_file):
    path = write_svg_file(
        '<path d="M10,10 L40,10 L40,40 Z"/><rect x="50" y="10" width="30" height="20"/>'
        '<circle cx="100" cy="20" r="10"/><ellipse cx="130" cy="20" rx="10" ry="5"/>'
        '<line x1="0" y1="60" x2="50" y2="60" stroke="#000"/><polyline points="0,70 20,80 '
        '40,70" stroke="#000" fill="none"/>'
        '<polygon points="60,60 80,60 70,80"/><defs><rect id="r" width="5" '
        'height="5"/></defs><use xlink:href="#r" x="150" y="150"/>',
        viewbox="0 0 100 100",
        size='width="100mm" height="100mm"',
    )
    drawing = svgshade.read_svg(path)
    tags = [s.tag for s in drawing.shapes]
    assert tags == ["path", "rect", "circle", "ellipse", "line", "polyline", "polygon", "rect"]
    # An mm document stays in its own user units, not px.
    assert np.allclose(drawing.shapes[1].subpaths[0].min(axis=0), (50, 10))
    assert np.allclose(drawing.shapes[-1].subpaths[0].min(axis=0), (150, 150))  # the <use> clone, moved
    circle = drawing.shapes[2].subpaths[0]
    assert np.allclose(np.hypot(*(circle - (100, 20)).T), 10, atol=drawing.tolerance)


def test_nested_transforms_and_use_give_the_same_area(write_svg_file, tmp_path):
    plain = write_svg_file('<circle cx="100" cy="100" r="50" fill="none" stroke="#000" stroke-width="2"/>', "plain.svg")
    moved = write_svg_file(
        '<defs><circle id="c" r="25" fill="none" stroke="#000" stroke-width="1"/></defs>'
        '<g transform="translate(100 100)"><g transform="rotate(33) scale(2)"><use xlink:href="#c"/></g></g>',
        "moved.svg",
    )
    a = svgshade.build_shade(svgshade.read_svg(plain), SUN, (100, 100))
    b = svgshade.build_shade(svgshade.read_svg(moved), SUN, (100, 100))
    assert b.area.polygon.area == pytest.approx(a.area.polygon.area, rel=2e-3)
    assert b.geometry.area == pytest.approx(a.geometry.area, rel=0.01)


@pytest.mark.parametrize("transform", ["", "translate(10 5)"], ids=["untransformed", "transformed"])
def test_path_data_that_breaks_off_is_drawn_up_to_the_break(write_svg_file, transform):
    """An ``H`` with no number (a fuzzed Twemoji path: ``...5.162-2HF2.839z``) leaves
    svgelements a line to ``Point(None, y)``. The path is drawn up to the break, as browsers
    render path data up to its first error, transformed or not: before, a transformed one was
    refused with a Python error's text, and an untransformed one crashed the reader."""
    broken = "M20 100 L100 20 L180 100 L100 180 Z M40 150 L60 150 L60 170 HF2z"
    body = f'<g transform="{transform or "matrix(1 0 0 1 0 0)"}"><path fill="#ffcc4d" d="{broken}"/></g>'
    drawing = svgshade.read_svg(write_svg_file(body, viewbox="0 0 200 200"))
    (shape,) = drawing.shapes
    first = shape.subpaths[0] - ([10.0, 5.0] if transform else [0.0, 0.0])
    assert np.allclose(first.min(axis=0), [20, 20])
    assert np.allclose(first.max(axis=0), [180, 180])
    assert len(shape.subpaths) == 2  # the second subpath as far as its break


#: Path data with an error in it, each drawn by resvg (as by browsers) up to its first error.
BROKEN_PATHS = [
    "M20 20 L380 20 L380 380 L20 380 Z M60 60 h",  # a relative h with no number: svgelements raised
    "M20 20 L380 20 L380 200 HF2 Z",  # an H with no number, then a stray letter
    "M20 20 L380 20 L380 380 L20 380 Z M40 40 L100",  # a lineto of one number
    "M20 20 h360 v360 h-360 z 5 5",  # a number after a closepath
    "M20 20 L380 20 A10 10 0 0 2 380 380 L20 380",  # an arc flag that is no flag
    "M20 20 L380 20 L380 380 L20 380 Z M 60 60 L 1e",  # a number cut in its exponent
    "M20 20 L380 20 L380 380 L20 380 Z M60 60 A1e999 5 0 0 1 100 100 L60 100 Z",  # too large for a double
]


#: Transform lists, whole and not: resvg (as browsers) ignores one with an error in it.
TRANSFORMS = [
    "rotate(a)",  # svgelements raised an IndexError, refusing the drawing
    "matrix(1 0 0)",  # too few numbers: the same
    "rotate(45 50)",  # a rotate of two numbers
    "translate(20) junk",
    "translate(10),,scale(2)",  # two commas between functions
    "scale()",
    "translate(20-5)",  # whole: two numbers, run together by a sign
    "translate(20 30) , scale(0.5)",  # whole: one comma between functions
    "translate (10)",  # whole: white space before the parenthesis
    "translate(1e999)",  # a number too large for a double: svgelements placed the shape at infinity
]


@pytest.mark.parametrize(
    ("text", "whole"),
    [
        ("", True),
        ("matrix(1,0,0,1,0,0) rotate(45, 50, 50)", True),
        ("skewX(30)skewY(1e-3)", True),
        ("translate(10),", True),  # a comma after the last, as resvg takes
        (",translate(10)", False),
        ("scale(2", False),
        ("TRANSLATE(10)", False),
        ("scale(1e999)", False),
        ("scale(1e300)", True),  # huge, but a double: the shape's coordinates are refused, saying so
    ],
)
def test_a_transform_list_is_whole_or_not_as_svg_writes_it(text, whole):
    from svgshade.io.transforms import readable_transform

    assert readable_transform(text) is whole


@pytest.mark.parametrize("transform", TRANSFORMS)
def test_a_transform_is_read_as_resvg_draws_it(write_svg_file, tmp_path, transform, run):
    """A transform list with an error in it is no transform at all, as resvg and browsers read
    it; a whole one is read whole. The oracle is resvg's render: the rect read lies where it
    paints it (one pixel a unit). And a layer so transformed is written into, as Inkscape
    layers are (the writer undoes the layers' transforms for the shading layer)."""
    body = f'<g transform="{transform}"><rect x="10" y="10" width="20" height="20" fill="#0f0"/></g>'
    path = write_svg_file(body, viewbox="0 0 100 100")
    drawing = svgshade.read_svg(path)
    (shape,) = drawing.shapes
    covered = render(path.read_bytes(), 100)[..., 3] > 127
    ys, xs = covered.nonzero()
    bounds = shape_fill_area(shape, drawing.tolerance).bounds
    assert bounds == pytest.approx((xs.min(), ys.min(), xs.max() + 1, ys.max() + 1), abs=0.6)
    layered = write_svg_file(
        f'<g inkscape:groupmode="layer" inkscape:label="Colour" transform="{transform}">'
        '<circle cx="40" cy="40" r="30" fill="#fc0"/></g>',
        name="layered.svg",
        viewbox="0 0 100 100",
    )
    point = list_areas(svgshade.read_svg(layered))[0].point
    code, _, err = run(
        "shade", layered, "-o", tmp_path / "out.svg", "--sun", "135,40", "--seed", f"{point[0]},{point[1]}"
    )
    assert code == 0, err


#: Exponents of three digits that a double holds: whole, though not in the one pass.
HUGE_BUT_WHOLE = "M0 0 L1e300 1e-300 .5e+100 0"
#: Path data that is whole however it is written: none of it may be cut.
WHOLE_PATHS = [
    "M0 0 10 10 20 0z",  # a moveto's further pairs are linetos
    "m1,1 2,2 Z m3 3 l1 1",  # commas, and a relative moveto after a closepath
    "M0 0a5 5 0 0010 0",  # an arc's flags written together with no separator
    "M-.5.5L1e-5 2E3l+3-4",  # numbers run together by their signs and points, and exponents
    "M0 0 zz",  # closepaths in a row
    HUGE_BUT_WHOLE,
    "\n M 0 0\tL 1 1 \n",  # white space of every kind around it
    "",  # no data at all: nothing drawn, and nothing cut
]


@pytest.mark.parametrize("d", WHOLE_PATHS)
def test_whole_path_data_is_never_cut(d):
    """The cut of path data in error must not touch data that is whole, however it is
    written: a cut there would drop part of a drawing without a word."""
    from svgshade.io.pathdata import drawable_prefix

    assert drawable_prefix(d) is None


@pytest.mark.parametrize("d", [*WHOLE_PATHS, *BROKEN_PATHS, "M12", "M1 2 3", "M0 0 a1 1 0 2 0 5 5"])
def test_the_one_pass_match_of_whole_path_data_never_takes_broken_data_for_whole(d):
    """Whole path data is matched in one pass, and only what that does not match is read
    command by command: the one pass must never take data with an error for whole (a number
    split in two, "M12" as "M1 2", would hide the error)."""
    from svgshade.io.pathdata import whole_in_one_pass

    # Numbers that may be too large for a double are read one by one (HUGE_BUT_WHOLE is whole).
    assert whole_in_one_pass(d) is (d in WHOLE_PATHS and d != HUGE_BUT_WHOLE)


@pytest.mark.parametrize("d", BROKEN_PATHS)
def test_path_data_with_an_error_is_read_as_resvg_draws_it(write_svg_file, d):
    """SVG draws a path up to the command in error (implementation notes F.2), as resvg and
    browsers do. svgelements raised on some such data, refusing the whole drawing, and left a
    point unset on other. The oracle is resvg's render: the fill read covers the pixels it
    paints (one pixel a unit)."""
    path = write_svg_file(f'<path fill="#ffcc4d" d="{d}"/>', viewbox="0 0 400 400")
    drawing = svgshade.read_svg(path)
    (shape,) = drawing.shapes
    covered = render(path.read_bytes(), 400)[..., 3] > 127
    assert shape_fill_area(shape, drawing.tolerance).area == pytest.approx(covered.sum(), rel=0.02)


def test_touching_open_strokes_close_an_area(write_svg_file):
    # Two open half circles that only meet at their round-capped ends (OpenMoji style).
    path = write_svg_file(
        '<g fill="none" stroke="#000" stroke-width="3" stroke-linecap="round">'
        '<path d="M40,100 A60,60 0 0 1 160,100"/><path d="M160,100 A60,60 0 0 1 40,100"/></g>'
    )
    shade = svgshade.build_shade(svgshade.read_svg(path), SUN, (100, 100))
    assert shade.fraction == pytest.approx(eq1_fraction(40), rel=0.02)


def test_a_gap_in_the_outline_is_an_open_area(write_svg_file):
    path = write_svg_file('<path d="M40,100 A60,60 0 1 1 100,160" fill="none" stroke="#000" stroke-width="2"/>')
    with pytest.raises(SeedError, match="not inside a closed area"):
        svgshade.build_shade(svgshade.read_svg(path), SUN, (100, 100))


def test_filled_outlines_bound_areas_without_strokes(write_svg_file):
    # Kenney style: a dark silhouette under a lighter shape; no strokes at all.
    path = write_svg_file(
        '<circle cx="100" cy="100" r="66" fill="#333"/><circle cx="100" cy="100" r="60" fill="#fc9"/>'
    )
    shade = svgshade.build_shade(svgshade.read_svg(path), SUN, (100, 100))
    assert shade.area.polygon.area == pytest.approx(math.pi * 60**2, rel=5e-3)
    assert shade.fraction == pytest.approx(eq1_fraction(40), rel=0.02)


def test_stroke_width_sets_the_area_edge(write_svg_file):
    path = write_svg_file('<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="10"/>')
    shade = svgshade.build_shade(svgshade.read_svg(path), SUN, (100, 100))
    assert shade.area.polygon.area == pytest.approx(math.pi * 55**2, rel=5e-3)


def test_a_mask_symbol_marker_or_flowed_text_among_the_shapes_draws_nothing_where_it_stands(write_svg_file):
    """SVG draws their content only through a reference: the masked rect (clipped by the mask),
    and the symbol where a ``<use>`` places it, once. Inkscape 0.4x's flowed text draws its
    text alone (and browsers nothing): its frame is no shape."""
    path = write_svg_file(
        '<mask id="m"><rect width="50" height="50" fill="#fff"/></mask>'
        '<symbol id="s"><rect id="in-symbol" width="10" height="10" fill="#0f0"/></symbol>'
        '<marker id="k"><rect width="2" height="2" fill="#ff0"/></marker>'
        '<g><mask id="inner"><circle cx="5" cy="5" r="5" fill="#fff"/></mask></g>'
        '<flowRoot style="fill:#000"><flowRegion><rect x="100" y="10" width="90" height="40"/></flowRegion>'
        "<flowPara>a label</flowPara></flowRoot>"
        '<rect id="drawn" width="80" height="80" fill="#333" mask="url(#m)"/>'
        '<use xlink:href="#s" x="150" y="150"/>'
    )
    drawing = svgshade.read_svg(path)
    assert [(s.tag, s.fill) for s in drawing.shapes] == [("rect", "#333333"), ("rect", "#00ff00")]
    assert len(drawing.shapes[0].clips) == 1  # the mask still clips what it masks
    assert drawing.shapes[1].subpaths[0].min(axis=0) == pytest.approx((150, 150))


@pytest.mark.parametrize(
    ("options", "drawn"),
    [
        ('<g systemLanguage="fr"><rect width="90" height="90" fill="#f00"/></g><g><rect width="90" height="90"'
         ' fill="#0f0"/></g>', "#00ff00"),
        ('<g systemLanguage="de, en-GB"><rect width="90" height="90" fill="#00f"/></g><rect width="90" height="90"'
         ' fill="#f00"/>', "#0000ff"),
        ('<foreignObject requiredExtensions="http://ns.adobe.com/AdobeIllustrator/10.0/" width="1" height="1"/>'
         '<g><rect width="90" height="90" fill="#0f0"/></g><rect width="90" height="90" fill="#f00"/>', "#00ff00"),
    ],
)  # fmt: skip
def test_a_switch_draws_its_first_child_whose_conditions_hold_as_resvg_does(write_svg_file, options, drawn):
    path = write_svg_file(f"<switch>{options}</switch>", viewbox="0 0 100 100")
    assert [s.fill for s in svgshade.read_svg(path).shapes] == [drawn]
    pixel = render(path.read_bytes(), 100)[45, 45, :3]
    assert "#" + "".join(f"{int(v):02x}" for v in pixel) == drawn


def test_a_mask_with_text_between_its_shapes_still_clips(write_svg_file):
    """Text after a mask's child is no part of it (it was read with the child, and refused)."""
    path = write_svg_file(
        '<mask id="m"><rect width="50" height="50" fill="#fff"/>stray text &amp; more</mask>'
        '<rect width="80" height="80" fill="#333" mask="url(#m)"/>'
    )
    (shape,) = svgshade.read_svg(path).shapes
    (((ring,),),) = shape.clips  # one clip, of one child, of one ring
    assert ring.max(axis=0) == pytest.approx((50, 50))


def test_an_inline_mask_over_a_face_leaves_the_face_its_own_paint(write_svg_file):
    """DiceBear's avatars (and Figma's exports) write masks inline, after what they lie over:
    its white shape is no fill, and a click on the face is a click on the face's own paint."""
    face = '<circle cx="100" cy="100" r="70" fill="#d78774"/>'
    mask = '<mask id="a" style="mask-type:luminance"><circle cx="100" cy="100" r="70" fill="#fff"/></mask>'
    glaze = '<g mask="url(#a)"><rect width="200" height="200" fill="#fff" opacity=".36"/></g>'
    analysis = Analysis(svgshade.read_svg(write_svg_file(face + mask + glaze)))
    assert [entry.paint for entry in list_areas(analysis)] == ["#d78774"]
    area = analysis.inkmap().area_at((100, 150))
    assert area.polygon.area == pytest.approx(math.pi * 70**2, rel=0.01)


def test_hidden_elements_and_layers_do_not_bound(write_svg_file):
    path = write_svg_file(
        '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>'
        '<line x1="100" y1="0" x2="100" y2="200" stroke="#000" style="display:none"/>'
        '<line x1="0" y1="100" x2="200" y2="100" stroke="#000" visibility="hidden"/>'
        '<g inkscape:groupmode="layer" inkscape:label="Sketch" style="display:none">'
        '<line x1="0" y1="0" x2="200" y2="200" stroke="#000"/></g>'
    )
    shade = svgshade.build_shade(svgshade.read_svg(path), SUN, (120, 80))
    assert shade.area.polygon.area == pytest.approx(math.pi * 59**2, rel=5e-3)


@pytest.mark.parametrize(("label", "option"), [("invisible", None), ("INVISIBLE", None), ("helpers", "helpers")])
def test_invisible_lines_bound_and_stay_invisible(write_svg_file, tmp_path, label, option):
    path = write_svg_file(
        '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>'
        f'<g inkscape:groupmode="layer" inkscape:label="{label}" style="display:none">'
        '<line x1="100" y1="20" x2="100" y2="180" stroke="#f00"/></g>'
    )
    drawing = svgshade.read_svg(path)
    kwargs = {"invisible_layer": option} if option else {}
    bounds = svgshade.Bounds.of(**kwargs)
    shade = svgshade.build_shade(drawing, svgshade.Sun(0, 40), (70, 100), bounds=bounds)
    # The invisible line splits the disc: the shade fills only the left half's share.
    assert shade.area.polygon.area == pytest.approx(math.pi * 59**2 / 2, rel=0.01)
    assert shade.geometry.bounds[2] <= 100 + 1e-6
    out = svgshade.write_svg(drawing, [shade], tmp_path / "out.svg", **kwargs)
    layer = (
        svgshade.read_svg(out)
        .document.getroot()
        .xpath(
            f"//*[@inkscape:label='{label}']", namespaces={"inkscape": "http://www.inkscape.org/namespaces/inkscape"}
        )[0]
    )
    assert "display:none" in layer.get("style")


def test_visible_invisible_layer_is_hidden_in_the_output(write_svg_file, tmp_path):
    path = write_svg_file(
        '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>'
        '<g inkscape:groupmode="layer" inkscape:label="Invisible" style="opacity:0.5"><line '
        'x1="100" y1="20" x2="100" y2="180" stroke="#f00"/></g>'
    )
    drawing = svgshade.read_svg(path)
    shade = svgshade.build_shade(drawing, svgshade.Sun(0, 40), (70, 100))
    out = svgshade.write_svg(drawing, [shade], tmp_path / "out.svg")
    text = out.read_text()
    assert 'style="opacity:0.5;display:none"' in text


def test_details_inside_an_area_do_not_stop_the_shade(write_svg_file):
    eyes = '<circle cx="80" cy="110" r="6" fill="#000"/><circle cx="120" cy="110" r="6" fill="#000"/>'
    mouth = '<path d="M70,140 Q100,160 130,140" fill="none" stroke="#000" stroke-width="3"/>'
    plain = write_svg_file('<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>', "plain.svg")
    face = write_svg_file(
        '<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="2"/>' + eyes + mouth, "face.svg"
    )
    light = svgshade.Sun(45, 20)  # from the top right: the shade crosses the eyes and mouth
    a = svgshade.build_shade(svgshade.read_svg(plain), light, (100, 70))
    b = svgshade.build_shade(svgshade.read_svg(face), light, (100, 70))
    assert len(b.area.details) == 3
    assert np.allclose(a.points, b.points, atol=1e-6)  # the same line: it passes under them
    for x, y in [(80, 110), (120, 110), (100, 150)]:  # but paints none of them
        assert not b.geometry.contains(Point(x, y))


def test_layer_option_limits_the_bounding_strokes(write_svg_file):
    path = write_svg_file(
        '<g inkscape:groupmode="layer" inkscape:label="body"><circle cx="100" cy="100" r="60" '
        'fill="none" stroke="#000" stroke-width="2"/></g>'
        '<g inkscape:groupmode="layer" inkscape:label="clothes"><path d="M30,100 H170" '
        'stroke="#000" stroke-width="2"/></g>'
    )
    drawing = svgshade.read_svg(path)
    split = svgshade.build_shade(drawing, SUN, (100, 70))
    whole = svgshade.build_shade(drawing, SUN, (100, 70), bounds=svgshade.Bounds.of(["body"]))
    assert split.area.polygon.area < 0.55 * whole.area.polygon.area
    assert whole.fraction == pytest.approx(eq1_fraction(40), rel=0.03)
    # The clothes line does not bound it, but the shade still never paints over its ink.
    ink = Analysis(drawing).inkmap().ink
    assert all(whole.geometry.intersection(p).area < 1e-6 for p in ink)


def test_unknown_layer_is_an_input_error(write_svg_file):
    drawing = svgshade.read_svg(write_svg_file('<circle cx="100" cy="100" r="60" fill="none" stroke="#000"/>'))
    with pytest.raises(svgshade.InputError, match="no layer labelled 'nope'"):
        svgshade.build_shade(drawing, SUN, (100, 100), bounds=svgshade.Bounds.of(["nope"]))


@pytest.mark.parametrize(
    ("seed", "message"), [((5, 5), "not inside a closed area"), ((160, 100), "on a line"), ((100, 250), "not inside")]
)
def test_seeds_outside_closed_areas_are_errors_naming_the_seed(write_svg_file, seed, message):
    drawing = svgshade.read_svg(
        write_svg_file('<circle cx="100" cy="100" r="60" fill="none" stroke="#000" stroke-width="4"/>')
    )
    with pytest.raises(SeedError, match=message) as info:
        svgshade.build_shade(drawing, SUN, seed)
    assert f"seed ({seed[0]:g}, {seed[1]:g})" in str(info.value)


def test_an_earlier_shading_layer_is_replaced_not_read(write_svg_file, tmp_path):
    path = write_svg_file('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>')
    drawing = svgshade.read_svg(path)
    first = svgshade.write_svg(drawing, [svgshade.build_shade(drawing, SUN, (100, 100))], tmp_path / "once.svg")
    again = svgshade.read_svg(first)
    shade = svgshade.build_shade(again, SUN, (100, 100))
    assert shade.area.polygon.area == pytest.approx(math.pi * 59**2, rel=5e-3)
    second = svgshade.write_svg(again, [shade], tmp_path / "twice.svg")
    assert second.read_text().count('id="svgshade-shading"') == 1
