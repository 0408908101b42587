"""How shades are written as path data: cubic Beziers through every vertex of the outline.

Oracles: a square's corners, whose control points lie a third and two thirds along each
edge; svgelements reading the path data back, whose curves must end on the ring's vertices;
and Python's own formatting of each number, one at a time.
"""

from __future__ import annotations

import numpy as np
import pytest
import svgelements as se

from svgshade.io.writer import ring_to_beziers


def test_a_square_keeps_its_corners_with_control_points_at_thirds_of_each_edge():
    square = np.array([(0, 0), (10, 0), (10, 10), (0, 10)], dtype=float)
    assert ring_to_beziers(square, 3) == (
        "M0,0 C3.333,0 6.667,0 10,0 C10,3.333 10,6.667 10,10 C6.667,10 3.333,10 0,10 C0,6.667 0,3.333 0,0 Z"
    )


def test_numbers_lose_their_trailing_zeros_and_a_negative_zero_its_sign():
    square = np.array([(-1e-9, 0), (10, -0.0004), (10.5, 10.25), (0, 10)], dtype=float)
    data = ring_to_beziers(square, 3)
    assert data.startswith("M0,0 C")
    assert " 10,0 C" in data  # -0.0004 at 3 decimals
    assert "10.5,10.25 C" in data
    assert "-0" not in data.replace("-0.", "")


@pytest.mark.parametrize("decimals", [1, 3, 6])
def test_the_curves_end_on_every_vertex_and_each_number_prints_as_python_prints_it(decimals):
    rng = np.random.default_rng(decimals)
    ring = rng.normal(size=(40, 2)) * 50
    data = ring_to_beziers(ring, decimals)
    curves = [s for s in se.Path(data) if isinstance(s, se.CubicBezier)]
    assert len(curves) == len(ring)
    ends = np.array([(c.end.x, c.end.y) for c in curves])
    assert np.abs(ends - np.roll(ring, -1, axis=0)).max() <= 0.5 * 10.0**-decimals + 1e-12
    for number in data.replace("M", " ").replace("C", " ").replace("Z", " ").replace(",", " ").split():
        value = float(number)
        one_by_one = f"{value:.{decimals}f}".rstrip("0").rstrip(".")
        assert number == ("0" if one_by_one == "-0" else one_by_one)
