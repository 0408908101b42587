"""Parts within one form (issue 27): a thin neck parts it (the minima rule), with ``parts``.

The oracles: where a dumbbell's and a head's necks are, by construction; a head parted from
its neck shades as the same head drawn alone does (the sphere's crescent, closed at the chin);
a part blended into a wider neighbour (an ear) shades as the uncut form does there. Two lines
run in from an outline close off the part between them, by construction; one line, or two
whose ends lie far apart, close nothing.
"""

from __future__ import annotations

import itertools
import pickle

import numpy as np
import pytest
import shapely
from shapely import affinity
from shapely.geometry import LineString, Point, Polygon, box

import svgshade
from helpers import iou
from svgshade.geometry.areas import Form, make_area
from svgshade.geometry.parts import InkLine, lined_parts, neck_cuts, parts_of
from svgshade.geometry.surface import SurfaceMemo
from svgshade.shading.engine import shade_in_area

DUMBBELL = shapely.union_all([Point(0, 0).buffer(40), Point(160, 0).buffer(40), box(20, -8, 140, 8)])
HEAD_ON_NECK: Polygon = Point(0, 0).buffer(60).union(box(-15, 40, 15, 160))  # type: ignore[assignment]
UNCUT = {
    "disc": Point(0, 0).buffer(50),
    "ellipse": affinity.scale(Point(0, 0).buffer(50), 2, 1),
    "capsule": LineString([(0, 0), (200, 0)]).buffer(30),
    "bent arm": LineString([(0, 0), (100, 0), (100, 100)]).buffer(20),
    # Two discs of 50 whose centres are 70 apart: a waist of 71, too wide to be a neck.
    "peanut": Point(0, 0).buffer(50).union(Point(70, 0).buffer(50)),
}


def ends(cut: LineString) -> np.ndarray:
    return np.asarray(sorted(cut.coords))


def test_a_dumbbells_bar_is_cut_from_each_ball_where_it_meets_it():
    cuts = sorted(neck_cuts(DUMBBELL), key=lambda c: c.centroid.x)
    assert len(cuts) == 2
    for cut, x in zip(cuts, (np.sqrt(40**2 - 8**2), 160 - np.sqrt(40**2 - 8**2)), strict=True):
        assert np.allclose(ends(cut), [[x, -8], [x, 8]], atol=1.0)


def test_a_head_is_cut_from_its_neck_at_the_chin():
    (cut,) = neck_cuts(HEAD_ON_NECK)
    chin = np.sqrt(60**2 - 15**2)
    assert np.allclose(ends(cut), [[-15, chin], [15, chin]], atol=1.0)
    parts = parts_of(HEAD_ON_NECK)
    assert parts is not None
    assert parts.blended.area == pytest.approx(HEAD_ON_NECK.area - Point(0, 0).buffer(60).area, rel=0.02)


@pytest.mark.parametrize("name", sorted(UNCUT))
def test_blobs_tubes_and_a_shallow_waist_have_no_neck(name):
    assert neck_cuts(UNCUT[name]) == ()
    assert parts_of(UNCUT[name]) is None


@pytest.mark.parametrize("sun", [svgshade.Sun(135, 40), svgshade.Sun(60, 35), svgshade.Sun(200, 30)])
def test_a_head_parted_from_its_neck_shades_as_the_head_alone(sun):
    """Above the chin the parted form's shade is the lone head's (the sphere's crescent, closed
    at the chin line); the uncut form's runs on into the neck and is another shape there."""
    head = Point(0, 0).buffer(60)
    chin = np.sqrt(60**2 - 15**2)
    above = box(-100, -100, 100, chin - 2)
    alone = shade_in_area(make_area((0.0, 0.0), head), sun).geometry.intersection(above)
    area = make_area((0.0, 0.0), HEAD_ON_NECK)
    parted = shade_in_area(area, sun, parts=True).geometry.intersection(above)
    uncut = shade_in_area(area, sun).geometry.intersection(above)
    assert iou(parted, alone) >= 0.95
    assert iou(parted, alone) > iou(uncut, alone)


@pytest.mark.parametrize("sun", [svgshade.Sun(90, 30), svgshade.Sun(270, 30)], ids=["sun-90", "sun-270"])
@pytest.mark.parametrize("angle", [35, -35])
def test_a_part_blended_into_a_wider_one_keeps_the_uncut_surface(angle, sun):
    """An ear on a head: the head is parted at the ear's base and the ear keeps the surface of
    the form uncut, so no silhouette of its own turns toward the head (a slash at its base,
    lit side or not): its shade is the uncut form's. Inflated as a blob of its own too, the
    ear's shade would differ by 3 to 8% of it."""
    face = Point(0, 0).buffer(60)
    ear = affinity.rotate(box(-12, -90, 12, -50), angle, origin=(0, 0)).union(
        affinity.rotate(Point(0, -92).buffer(14), angle, origin=(0, 0))
    )
    form: Polygon = face.union(ear)  # type: ignore[assignment]
    parts = parts_of(form)
    assert parts is not None
    assert not parts.blended.is_empty
    area = make_area((0.0, 0.0), form)
    on_ear = ear.difference(face.buffer(1))
    parted = shade_in_area(area, sun, parts=True).geometry.intersection(on_ear)
    uncut = shade_in_area(area, sun).geometry.intersection(on_ear)
    assert parted.symmetric_difference(uncut).area <= 0.005 * on_ear.area


def test_a_parted_form_crosses_processes_and_the_memo_keeps_it_apart_from_the_uncut():
    form = Form(HEAD_ON_NECK).shaped(parted=True)
    assert form.parts is not None
    again = pickle.loads(pickle.dumps(form))
    assert shapely.equals(again.parts.cuts, form.parts.cuts)
    assert np.array_equal(again.surface.nx, form.surface.nx)
    memo = SurfaceMemo()
    uncut, parted = memo.inflated(HEAD_ON_NECK), memo.inflated(HEAD_ON_NECK, parts=form.parts)
    assert memo.inflations == 2
    assert not np.array_equal(uncut.nx, parted.nx)
    assert np.array_equal(parted.nx, form.surface.nx)


def test_parts_and_creases_are_switched_each_on_its_own():
    """A head on its neck with a fold line across the head: ``parts`` alone parts the form at
    the chin and leaves the fold alone, ``creases`` alone folds it and leaves the neck uncut;
    with neither the form is its own (its surface the one already built)."""
    fold = box(-40, -1, 40, 1)  # a line drawn across the head
    form = Form(HEAD_ON_NECK)
    parted, creased, both = form.shaped(parted=True), form.shaped([fold]), form.shaped([fold], parted=True)
    assert form.shaped() is form
    assert parted.parts is not None
    assert parted.creases is None
    assert creased.parts is None
    assert creased.creases is not None
    assert both.parts is not None
    assert both.creases is not None
    assert form.shaped(parted=True) is parted  # kept: every copy of an area shares them
    disc = Form(Point(0, 0).buffer(50))
    assert disc.shaped(parted=True) is disc  # no neck to part: the form itself
    surfaces = [f.surface.nx for f in (form, parted, creased, both)]
    for a, b in itertools.combinations(surfaces, 2):
        assert not np.array_equal(a, b)


BODY = box(0, 0, 100, 100)


def ink_lines(*paths: list[tuple[float, float]], width: float = 2.0) -> list[InkLine]:
    return [InkLine(LineString(p), width) for p in paths]


@pytest.mark.parametrize("reverse", [False, True], ids=["drawn-inward", "drawn-outward"])
def test_two_lines_run_in_from_the_outline_close_off_the_arm_between_them(reverse):
    """An arm drawn over a body as its two edges, each run in from the body's outline, the
    gap between their inner ends (10) left open: the part is the arm, however the lines run."""
    upper: list[tuple[float, float]] = [(0, 40), (60, 40)]
    lower: list[tuple[float, float]] = [(0, 60), (60, 60), (60, 50)]
    lines = ink_lines(*(p[::-1] if reverse else p for p in (upper, lower)))
    (part,) = lined_parts(BODY, lines)
    assert iou(part, box(0, 40, 60, 60)) > 0.999


@pytest.mark.parametrize(
    "paths",
    [
        ([(0, 40), (60, 40)],),  # one line: a fold, no part
        ([(0, 40), (30, 40)], [(0, 60), (30, 60)]),  # inner ends 20 apart, lines of 30: open
        ([(0, 40), (100, 40)], [(0, 60), (60, 60), (60, 50)]),  # a line across the form, outline to outline
        ([(20, 40), (60, 40)], [(20, 60), (60, 60), (60, 50)]),  # lines drawn inside, off the outline
        ([(0, 40), (60, 40)], [(0, 42), (60, 42), (60, 41)]),  # a sliver between them: no part
        ([(0, 5), (90, 5)], [(0, 55), (90, 55), (90, 50)]),  # near halves (0.45): neither is in front
    ],
    ids=["one-line", "ends-far-apart", "across", "inside", "sliver", "halves"],
)
def test_lines_that_do_not_close_a_part_give_none(paths):
    assert lined_parts(BODY, ink_lines(*paths)) == ()


def test_hatching_run_in_from_the_outline_closes_no_part():
    """Twenty lines run in from one side, 5 apart: any two neighbours would close a strip of
    the form past the sliver limit, but so many lines from one outline are hatching."""
    hatch = [[(0.0, 2.5 + 5 * k), (50.0, 2.5 + 5 * k)] for k in range(20)]
    assert len(lined_parts(BODY, ink_lines(*hatch[4:6]))) == 1  # two of them alone close their strip
    assert lined_parts(BODY, ink_lines(*hatch)) == ()
