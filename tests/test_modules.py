"""Modules no other test imports, each held to its own promise against an independent oracle
(issue 25): flattening against svgpathtools' curves, the chord sweep against Eq. 1, the
budget against svgelements' own expansion, the visible map against shapely's difference,
propagation against section 5's candidates and Eqs. 6-8, the byte-for-byte splice against
the input's own bytes. (Stale temporaries are held in tests/test_interrupt.py.)"""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

import numpy as np
import pytest
import shapely
import svgelements
from lxml import etree
from shapely.geometry import Point, box

import svgshade
from helpers import eq1_fraction
from svgshade.geometry.areas import make_area
from svgshade.geometry.visible import paint_in_order
from svgshade.io.budget import DEFAULT_LIMITS, check_tree
from svgshade.io.flatten import _arc_cubics, cubic_points, quadratic_points
from svgshade.shading.chordsweep import runs

if TYPE_CHECKING:
    import svgpathtools


def _deviation(chord_ends: np.ndarray, curve: svgpathtools.path.Segment) -> float:
    """How far the true curve strays from the polyline through ``chord_ends`` (n + 1, 2),
    each chord against the stretch of the curve between its ends' parameters."""
    n = len(chord_ends) - 1
    worst = 0.0
    for k in range(n):
        a, b = chord_ends[k], chord_ends[k + 1]
        line = shapely.LineString([a, b])
        for t in np.linspace(k / n, (k + 1) / n, 12):
            z = curve.point(float(t))
            worst = max(worst, line.distance(shapely.Point(z.real, z.imag)))
    return worst


@pytest.mark.parametrize("tolerance", [1.0, 0.1, 0.01])
def test_a_cubic_is_flattened_within_the_tolerance_of_the_true_curve(tolerance):
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    p = np.array([[0.0, 0.0], [30.0, 90.0], [80.0, -60.0], [100.0, 10.0]])
    points = np.vstack([p[:1], cubic_points(p, tolerance)])
    curve = svgpathtools.CubicBezier(*(complex(x, y) for x, y in p))
    assert points[-1] == pytest.approx(p[-1])
    assert _deviation(points, curve) <= tolerance
    assert len(points) < 4 * len(np.vstack([p[:1], cubic_points(p, tolerance * 4)]))  # no more than it needs


@pytest.mark.parametrize("tolerance", [1.0, 0.05])
def test_a_quadratic_is_flattened_within_the_tolerance_of_the_true_curve(tolerance):
    import svgpathtools  # here: it imports scipy, a second each test worker pays at collection

    p = np.array([[0.0, 0.0], [50.0, 120.0], [100.0, 0.0]])
    points = np.vstack([p[:1], quadratic_points(p, tolerance)])
    curve = svgpathtools.QuadraticBezier(*(complex(x, y) for x, y in p))
    assert points[-1] == pytest.approx(p[-1])
    assert _deviation(points, curve) <= tolerance


def test_a_curve_is_flattened_to_the_same_bits_whatever_the_processor():
    """Each flattened point is the Bernstein sum in IEEE products and sums, the same on every
    processor: numpy's ``u**3`` is its ``power``, which on a processor with AVX-512 is a vector
    routine a last bit away from the C library's, and a drawing read on one machine then had
    other points than on another (the points decide where GEOS finds two strokes touching, and
    Streamline's pear grew a spike between three strokes on one and not the other). The oracle
    is the same sum in Python's floats, whose products round as numpy's do everywhere."""
    rng = np.random.default_rng(11)
    for _ in range(200):
        for order, flatten in ((4, cubic_points), (3, quadratic_points)):
            p = rng.uniform(-500.0, 500.0, (order, 2))
            points = flatten(p, 0.01)
            n = len(points)
            for k, point in enumerate(points.tolist(), start=1):
                t = np.linspace(0.0, 1.0, n + 1)[k].item()
                u = 1.0 - t
                for axis in (0, 1):
                    c = [float(v) for v in p[:, axis]]
                    if order == 4:
                        want = u * u * u * c[0] + 3 * u * u * t * c[1] + 3 * u * t * t * c[2] + t * t * t * c[3]
                    else:
                        want = u * u * c[0] + 2 * u * t * c[1] + t * t * c[2]
                    assert point[axis] == want, (order, k, axis)


def test_an_arc_is_cut_into_svgelements_own_cubics_to_the_bit():
    """The reader's arcs (of paths, circles, rotated and skewed ellipses, rounded rects) are
    the cubics svgelements' ``as_cubic_curves`` gives, every float equal: what the reader
    flattened before it built them itself."""
    rng = np.random.default_rng(7)
    paths = [svgelements.Path(svgelements.Rect(0, 0, 40, 30, 6, 4))]
    for _ in range(300):
        low, high = [-99, -99, 0.01, 0.01, -360, -99, -99], [99, 99, 90, 90, 360, 99, 99]
        x0, y0, rx, ry, turn, x1, y1 = rng.uniform(low, high)
        large, sweep = rng.integers(0, 2, 2)
        paths.append(svgelements.Path(f"M {x0} {y0} A {rx} {ry} {turn} {large} {sweep} {x1} {y1}"))
        ellipse = svgelements.Ellipse(x0, y0, rx, ry, transform=f"rotate({turn}) skewX({turn / 12})")
        paths.append(svgelements.Path(ellipse))
    arcs = 0
    for path in paths:
        path.reify()
        for seg in path:
            if isinstance(seg, svgelements.Arc):
                pieces = seg.as_cubic_curves()
                cut = [[v for q in (c.start, c.control1, c.control2, c.end) for v in (q.x, q.y)] for c in pieces]
                assert _arc_cubics(seg) == cut
                arcs += 1
    assert arcs > 600


@pytest.mark.parametrize(("azimuth", "elevation"), [(30, 40), (200, 15), (90, 70)])
def test_every_chord_of_a_disc_meets_eq1(azimuth, elevation):
    """Section 4.2: on a circular cross-section, the shade takes (1 - cos theta) / 2 of every
    chord along the light, theta = 90 degrees - elevation, from the far end."""
    area = make_area((0.0, 0.0), Point(0, 0).buffer(100, quad_segs=128))
    (run,) = runs(area, svgshade.Sun(azimuth, elevation), False)
    far, near, shade = run.far[run.core], run.near[run.core], run.shade[run.core]
    assert len(far) > 20
    fraction = np.hypot(*(far - shade).T) / np.hypot(*(far - near).T)
    assert fraction == pytest.approx(np.full(len(fraction), eq1_fraction(elevation)), abs=1e-9)


NESTED_USES = (
    '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><defs>'
    '<path id="p" d="M0,0 L1,1 L2,0"/>'
    '<g id="g0"><use href="#p"/><use href="#p"/><use href="#p"/></g>'
    '<g id="g1"><use href="#g0"/><use href="#g0"/></g>'
    '</defs><use href="#g1"/><use href="#g1" x="3"/><circle r="1"/></svg>'
)


def test_the_budget_counts_every_clone_svgelements_draws():
    """Two clones of a group of two clones of a group of three clones of one path: 12 paths
    drawn, and the circle. The budget costs the definitions too (1 + 3 + 6 shapes), since
    they are read; it never counts fewer than svgelements draws."""
    cost = check_tree(etree.fromstring(NESTED_USES.encode()), DEFAULT_LIMITS, "nested.svg")
    drawn = [e for e in svgelements.SVG.parse(io.StringIO(NESTED_USES)).elements() if isinstance(e, svgelements.Shape)]
    assert len(drawn) == 13
    assert cost.shapes == 13 + 1 + 3 + 6
    assert cost.points >= sum(len(list(svgelements.Path(e).segments())) for e in drawn)


def test_what_is_painted_over_a_fill_hides_it_and_a_translucent_one_does_not(tmp_path):
    drawn = tmp_path / "squares.svg"
    drawn.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="-10 -10 30 30">'
        '<rect x="0" y="0" width="10" height="10" fill="#ff0000"/>'
        '<rect x="5" y="5" width="10" height="10" fill="#0000ff"/>'
        '<rect x="-5" y="-5" width="8" height="8" fill="#00ff00" fill-opacity="0.5"/></svg>'
    )
    drawing = svgshade.read_svg(drawn)
    painted = paint_in_order(list(enumerate(drawing.shapes)), drawing.tolerance)
    expected = box(0, 0, 10, 10).difference(box(5, 5, 15, 15))
    assert painted[0].visible_fill.symmetric_difference(expected).area == pytest.approx(0, abs=1e-9)
    assert painted[1].visible_fill.area == pytest.approx(100)
    assert painted[2].visible_fill.area == pytest.approx(64)  # the glaze hides nothing under it


def _disc_shade(tmp_path, name: str, cx: float, cy: float, r: float) -> svgshade.Shade:
    path = tmp_path / f"{name}.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 400 400">'
        f'<circle cx="{cx}" cy="{cy}" r="{r}" fill="#e85d4a" stroke="#222" stroke-width="2"/></svg>'
    )
    return svgshade.build_shade(svgshade.read_svg(path), svgshade.Sun(135, 40), (cx, cy), construction="chords")


def test_the_papers_similarity_takes_a_moved_shape_and_refuses_a_grown_one(tmp_path):
    """Section 5.2, Eqs. 6-8: Pi is the best sliding RMSE of the chord widths, xi = 0.02 x
    RMS(Omega). The same disc moved is the same width profile (Pi ~ 0, far under xi); one
    half as large again is not (Pi over xi)."""
    from svgshade.animation.propagate import PROFILE_SAMPLES, similarity, width_profile

    here = _disc_shade(tmp_path, "here", 120, 150, 60)
    moved = _disc_shade(tmp_path, "moved", 230, 190, 60)
    grown = _disc_shade(tmp_path, "grown", 200, 200, 90)
    pi, xi = similarity(here, moved)
    middles = (here.far + here.near) / 2
    spacing = float(np.hypot(*np.diff(middles, axis=0).T).sum()) / PROFILE_SAMPLES
    assert xi == pytest.approx(0.02 * math.sqrt(float(np.mean(width_profile(here, spacing) ** 2))))
    assert pi < 0.1 * xi
    pi_grown, xi_grown = similarity(here, grown)
    assert xi_grown == pytest.approx(xi)  # the threshold is the previous shade's
    assert pi_grown > xi


def test_the_nine_candidates_sit_in_the_thirds_of_three_chords(tmp_path):
    """Section 5.1: the shade points at 1/4, 1/2 and 3/4 of the line by arc length; on
    each one's chord, the middle of each third, from the near end."""
    from svgshade.animation.propagate import candidates

    shade = _disc_shade(tmp_path, "disc", 200, 200, 80)
    found = candidates(shade)
    assert found.shape == (9, 2)
    for k in range(3):
        near, far = None, None
        for i in range(len(shade.near)):  # the chord whose thirds these are
            step = shade.far[i] - shade.near[i]
            if np.allclose(found[3 * k], shade.near[i] + step / 6):
                near, far = shade.near[i], shade.far[i]
                break
        assert near is not None, k
        assert found[3 * k + 1] == pytest.approx(near + (far - near) / 2)
        assert found[3 * k + 2] == pytest.approx(near + 5 * (far - near) / 6)
        assert shade.area.contains(found[3 * k : 3 * k + 3]).all()


def test_a_layer_is_spliced_into_the_inputs_own_bytes():
    """Everything outside the inserted layer keeps its bytes (quotes, spacing, comments,
    the declaration); the result parses to the very tree built. Bytes carrying what an
    output must not (a DOCTYPE) are not spliced: lxml's serialisation is written instead."""
    from svgshade.io.safexml import parse_svg_bytes
    from svgshade.io.splice import serialized

    original = (
        b"<?xml version='1.0' encoding='UTF-8'?>\n<!-- kept -->\n"
        b"<svg xmlns='http://www.w3.org/2000/svg'   viewBox = '0 0 10 10'>\n"
        b"  <circle cx='5' cy='5'    r='4'/>\n</svg>\n"
    )
    tree = parse_svg_bytes(original, "in.svg")
    layer = etree.SubElement(tree.getroot(), "{http://www.w3.org/2000/svg}g", id="svgshade-shading")
    out = serialized(tree, original, [layer])
    end = original.rindex(b"</svg>")
    assert out.startswith(original[:end])
    assert out.endswith(original[end:])
    inserted = out[end : len(out) - (len(original) - end)]
    assert inserted.startswith(b"<g")
    assert b'id="svgshade-shading"' in inserted
    again = parse_svg_bytes(out, "out.svg")
    assert etree.tostring(again, method="c14n") == etree.tostring(tree, method="c14n")
    with_doctype = original.replace(b"<!-- kept -->", b"<!DOCTYPE svg>")
    tree = parse_svg_bytes(with_doctype, "in.svg")
    layer = etree.SubElement(tree.getroot(), "{http://www.w3.org/2000/svg}g", id="svgshade-shading")
    rewritten = serialized(tree, with_doctype, [layer])
    assert b"viewBox = '0 0 10 10'" not in rewritten  # not the input's bytes
    assert etree.tostring(parse_svg_bytes(rewritten, "out.svg"), method="c14n") == etree.tostring(tree, method="c14n")


def test_the_budget_costs_each_of_many_unnamed_groups_as_itself():
    """Its memo once went by id() of lxml's element proxies, which lxml makes anew and
    frees: a later group took an earlier one's cost (357 shapes counted here, not 603)."""
    body = "".join('<g><g><use href="#a"/></g><circle r="1"/></g>' for _ in range(200))
    text = (
        '<svg xmlns="http://www.w3.org/2000/svg"><defs><path id="p" d="M0,0 L1,1"/>'
        f'<g id="a"><use href="#p"/><use href="#p"/></g></defs>{body}</svg>'
    )
    cost = check_tree(etree.fromstring(text.encode()), DEFAULT_LIMITS, "groups.svg")
    assert cost.shapes == 1 + 2 + 200 * (2 + 1)  # the definitions, then each group's two clones and circle


@pytest.mark.parametrize("elevation", [10.0, 25.0, 40.0, 60.0, 85.0])
def test_eq1_share_is_the_spheres_unlit_slice(elevation):
    """Eq. 1's share against a sphere's slice along the light, sampled: the light comes from
    the chord's near end (x = -1) at inclination theta; a point x of the unit circle has the
    normal (x, sqrt(1 - x^2)), and it is unlit where n . l < 0."""
    from svgshade.shading.equations import shade_point, shaded_share

    theta = math.radians(90.0 - elevation)
    x = np.linspace(-1.0, 1.0, 200_001)
    unlit = -x * math.sin(theta) + np.sqrt(1.0 - x * x) * math.cos(theta) < 0.0
    assert shaded_share(theta) == pytest.approx(unlit.mean(), abs=1e-4)
    assert shaded_share(np.array([theta]))[0] == pytest.approx(shaded_share(theta), abs=1e-15)
    # S lies where the unlit part begins, from the far end (Eq. 1); from the near one, Eq. 3.
    assert shade_point(-1.0, 1.0, shaded_share(theta), False) == pytest.approx(x[unlit].min(), abs=1e-4)
    assert shade_point(-1.0, 1.0, shaded_share(theta), True) == pytest.approx(-x[unlit].min(), abs=1e-4)
