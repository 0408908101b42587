"""Set operations that GEOS's robustness failures never stop (svgshade.geometry.overlay, issue 24).

Each stage of the repair is held to an operation that fails as GEOS does until that
stage's repair is made, so each test fails if its stage is taken away; and the result is
the exact operation's, within the snapping grid."""

from __future__ import annotations

from pathlib import Path

import pytest
import shapely
from shapely.errors import GEOSException
from shapely.geometry import Polygon, box

from svgshade.geometry import overlay
from svgshade.geometry.canvas import UnpaintedCanvas

SQUARE = box(0, 0, 10, 10)
SHIFTED = box(5, 5, 15, 15)
#: A bow-tie: invalid (it crosses itself), as real rings that touch themselves are.
BOWTIE = Polygon([(0, 0), (10, 10), (10, 0), (0, 10)])


def failing_until(stage: str):
    """shapely.intersection, failing as GEOS does unless ``stage``'s repair was made:
    ``valid`` inputs, a ``grid``, or ``cleaned`` inputs (buffer(0), on the coarsest grid)."""

    coarse: list[float] = []  # the coarsest grid's calls: the grid stage's, then the cleaned one's

    def operation(a, b, grid_size=None):
        calls.append(grid_size)
        if stage == "valid" and len(calls) == 2:  # the first retry: the inputs made valid
            return shapely.intersection(a, b)
        if stage == "grid" and grid_size is not None:
            return shapely.intersection(a, b, grid_size=grid_size)
        if grid_size == pytest.approx(15 * overlay.SNAP_SHARES[-1]):
            coarse.append(grid_size)
            if stage == "cleaned" and len(coarse) == 2:
                return shapely.intersection(a, b, grid_size=grid_size)
        raise GEOSException("TopologyException: unable to assign free hole to a shell")

    calls: list[float | None] = []

    return operation


@pytest.mark.parametrize("stage", ["valid", "grid", "cleaned"])
def test_each_repair_stage_recovers_the_exact_result(stage):
    result = overlay._robust(failing_until(stage), [SQUARE, SHIFTED])
    assert result.area == pytest.approx(25.0, abs=1e-3)  # within the snapping grid
    assert result.bounds == pytest.approx((5, 5, 10, 10), abs=1e-4)


def test_an_invalid_input_is_made_valid_keeping_its_polygons():
    """A bow-tie ring is repaired into its two triangles before the operation is tried again."""
    calls = []

    def operation(a, b, grid_size=None):
        calls.append(a.is_valid)
        if not a.is_valid:
            raise GEOSException("Unable to determine overlay result geometry dimension")
        return shapely.intersection(a, b)

    result = overlay._robust(operation, [BOWTIE, SQUARE])
    assert calls == [False, True]
    assert result.area == pytest.approx(50.0)


def test_when_every_repair_fails_the_first_error_is_raised():
    def operation(*parts, grid_size=None):
        raise GEOSException("first" if grid_size is None else "later")

    with pytest.raises(GEOSException, match="first"):
        overlay._robust(operation, [SQUARE, SHIFTED])


def test_the_operations_are_the_exact_ones_when_nothing_fails():
    assert overlay.intersection(SQUARE, SHIFTED).equals(box(5, 5, 10, 10))
    assert overlay.difference(SQUARE, SHIFTED).area == pytest.approx(75.0)
    assert overlay.union(SQUARE, SHIFTED).area == pytest.approx(175.0)
    assert overlay.symmetric_difference(SQUARE, SHIFTED).area == pytest.approx(150.0)
    assert overlay.union_all([SQUARE, SHIFTED]).area == pytest.approx(175.0)
    assert overlay.union_all([]).is_empty


#: The ink and closed gaps of Streamline's bear face (fixtures/streamline, CC BY 4.0) as an
#: early ribbon-closing change made them: GEOS cannot cut them from the canvas.
BEAR_WALLS = Path(__file__).parent / "data" / "geos" / "bear-face-walls.wkt"
BEAR_EXTENT = (5.800711351731821, 3.870790659254586, 42.249193819575595, 47.0)


def test_the_canvas_is_cut_in_pieces_where_geos_alone_cannot():
    """`svgshade areas` stopped with "TopologyException: unable to assign free hole to a
    shell" on these walls; the canvas's set operations are the repairing ones."""
    walls = shapely.from_wkt(BEAR_WALLS.read_text())
    frame = box(*BEAR_EXTENT)
    with pytest.raises(GEOSException, match="TopologyException"):
        frame.difference(walls)
    canvas = UnpaintedCanvas(list(shapely.get_parts(walls)), BEAR_EXTENT, 0.017)
    canvas.__dict__["obstacles"] = walls  # the union exactly as the drawing's came out (cached_property)
    enclosed, open_ = canvas.pieces()
    free = sum(p.area for p in enclosed + open_)
    assert free == pytest.approx(frame.area - frame.intersection(walls.buffer(0)).area, rel=1e-4)
    assert len(enclosed) >= 10  # the face's areas, each enclosed by its outlines


@pytest.mark.parametrize("count", [20, 2 * overlay.ONE_BY_ONE])
def test_cutting_one_at_a_time_leaves_what_cutting_by_the_union_leaves(count, monkeypatch):
    """``overlay.without``: a body less overlapping discs, one at a time (skipping those that
    miss what is left), is the body less their union, to a millionth of its area; past
    :data:`~svgshade.geometry.overlay.ONE_BY_ONE` of them it is one cut by their union (one
    at a time, each cut costs what is left: quadratic on a paint spread over a tiling)."""
    import numpy as np

    rng = np.random.default_rng(3)
    body = shapely.Point(0, 0).buffer(50, quad_segs=32)
    cutters = [shapely.Point(*rng.uniform(-60, 60, 2)).buffer(rng.uniform(3, 12)) for _ in range(count)]
    cutters.append(box(500, 500, 510, 510))  # meets nothing: skipped
    cuts = []
    difference = overlay.difference

    def counted(a, b):
        cuts.append(b)
        return difference(a, b)

    monkeypatch.setattr(overlay, "difference", counted)
    cut = overlay.without(body, cutters)
    oracle = body.difference(shapely.union_all(cutters))
    assert 0 < cut.area < body.area
    assert cut.symmetric_difference(oracle).area <= 1e-6 * body.area
    meeting = sum(1 for c in cutters if c.intersects(body))
    if meeting > overlay.ONE_BY_ONE:
        assert len(cuts) == 1
    else:
        assert 1 < len(cuts) <= meeting
    assert overlay.without(body, [body, *cutters]).area <= 1e-9 * body.area
