"""The fast ray casts agree with the plain numpy ones (svgshade.geometry.rays.Walls)."""

import math

import numpy as np
import pytest

from svgshade.geometry.rays import ChordIndex, StepGrid, WallPlace, Walls


def ring(n=72, r=60.0, c=(100.0, 100.0), wobble=0.0):
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    rr = r * (1 + wobble * np.sin(5 * t))
    pts = np.c_[c[0] + rr * np.cos(t), c[1] + rr * np.sin(t)]
    return np.vstack([pts, pts[:1]])


WALLS = Walls.from_rings([ring(wobble=0.2), ring(n=12, r=12, c=(90, 110))])


@pytest.mark.parametrize("kind", ["sun", "point"])
def test_chord_index_matches_the_numpy_cast(kind):
    rng = np.random.default_rng(7)
    foot = np.array([140.0, 60.0])
    d = np.array([math.cos(1.1), math.sin(1.1)])
    index = (
        ChordIndex(WALLS.start, WALLS.edge, direction=d)
        if kind == "sun"
        else ChordIndex(WALLS.start, WALLS.edge, foot=(float(foot[0]), float(foot[1])))
    )
    for p in rng.uniform(20, 180, (3000, 2)):
        if kind == "point":
            v = p - foot
            d = v / np.hypot(*v)
        expected = WALLS.chord(p, d)
        got = index.chord(p[0], p[1], d[0], d[1])
        assert (expected is None) == (got is None)
        if got is not None:
            assert got[:2] == pytest.approx(expected, rel=1e-9, abs=1e-9)
            segment, u = got[2]  # where the far hit is on the walls
            far_point = WALLS.start[segment] + u * WALLS.edge[segment]
            assert far_point == pytest.approx(p + got[0] * d, abs=1e-7)


def test_lines_through_vertices_still_hit():
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], dtype=float)
    walls = Walls.from_rings([square])
    d = np.array([1.0, 1.0]) / math.sqrt(2)
    index = ChordIndex(walls.start, walls.edge, direction=d)
    hit = index.chord(5.0, 5.0, *d)
    assert hit is not None
    assert (hit.far, hit.near) == pytest.approx((5 * math.sqrt(2), 5 * math.sqrt(2)))
    radial = ChordIndex(walls.start, walls.edge, foot=(-5.0, -5.0))
    hit = radial.chord(5.0, 5.0, *d)
    assert hit is not None
    assert (hit.far, hit.near) == pytest.approx((5 * math.sqrt(2), 5 * math.sqrt(2)))


def test_wall_distance_goes_the_short_way_round():
    square = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]], dtype=float)
    walls = Walls.from_rings([square, square + 20])
    assert walls.wall_distance(WallPlace(0, 0.5), WallPlace(1, 0.5)) == pytest.approx(10)  # around the corner
    assert walls.wall_distance(WallPlace(0, 0.1), WallPlace(3, 0.9)) == pytest.approx(2)  # across the ring's seam
    assert walls.wall_distance(WallPlace(0, 0.5), WallPlace(4, 0.5)) == math.inf  # another ring


def test_step_grid_matches_the_numpy_test():
    rng = np.random.default_rng(3)
    grid = StepGrid(WALLS.start, WALLS.edge)
    for a in rng.uniform(20, 180, (3000, 2)):
        b = a + rng.normal(0, 12, 2)
        assert grid.crosses(*a, *b) == WALLS.crosses(a, b)
