"""Modules no other test imports, each held to its own promise against an independent oracle
(issue 25): flattening against svgpathtools' curves, the chord sweep against Eq. 1, the
budget against svgelements' own expansion, the visible map against shapely's difference,
stale temporaries against the processes that wrote them."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
import pytest
import shapely
import svgelements
import svgpathtools
from lxml import etree
from shapely.geometry import Point, box

import svgshade
from helpers import eq1_fraction
from svgshade.areas import make_area
from svgshade.budget import DEFAULT_LIMITS, check_tree
from svgshade.chordsweep import runs
from svgshade.files import TEMP_PREFIX, TEMP_SUFFIX, remove_stale_temporaries
from svgshade.flatten import cubic_points, quadratic_points
from svgshade.visible import paint_in_order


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
    p = np.array([[0.0, 0.0], [30.0, 90.0], [80.0, -60.0], [100.0, 10.0]])
    points = np.vstack([p[:1], cubic_points(p, tolerance)])
    curve = svgpathtools.CubicBezier(*(complex(x, y) for x, y in p))
    assert points[-1] == pytest.approx(p[-1])
    assert _deviation(points, curve) <= tolerance
    assert len(points) < 4 * len(np.vstack([p[:1], cubic_points(p, tolerance * 4)]))  # no more than it needs


@pytest.mark.parametrize("tolerance", [1.0, 0.05])
def test_a_quadratic_is_flattened_within_the_tolerance_of_the_true_curve(tolerance):
    p = np.array([[0.0, 0.0], [50.0, 120.0], [100.0, 0.0]])
    points = np.vstack([p[:1], quadratic_points(p, tolerance)])
    curve = svgpathtools.QuadraticBezier(*(complex(x, y) for x, y in p))
    assert points[-1] == pytest.approx(p[-1])
    assert _deviation(points, curve) <= tolerance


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


def test_only_a_dead_writers_temporaries_are_removed(tmp_path):
    """A killed run's temporary files go on the next write into the folder; a running
    writer's (this process's parent here) and anyone else's files stay."""
    # A process id past the kernel's largest: no process has it, or ever will.
    dead_pid = (
        int(Path("/proc/sys/kernel/pid_max").read_text()) + 1
        if Path("/proc/sys/kernel/pid_max").exists()
        else 2**31 - 1
    )
    names = {
        "dead": f"{TEMP_PREFIX}{dead_pid}-0a1b2c3d4e5f{TEMP_SUFFIX}",
        "alive": f"{TEMP_PREFIX}{os.getppid()}-0a1b2c3d4e5f{TEMP_SUFFIX}",
        "mine": f"{TEMP_PREFIX}{os.getpid()}-0a1b2c3d4e5f{TEMP_SUFFIX}",
        "other": "notes.tmp",
    }
    for name in names.values():
        (tmp_path / name).write_text("x")
    removed = remove_stale_temporaries(tmp_path)
    assert removed == [tmp_path / names["dead"]]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(v for k, v in names.items() if k != "dead")
