"""Checked on renders (resvg): shades never paint over ink and never spill out of their area."""

from pathlib import Path

import numpy as np
import pytest
import shapely

import svgshade
from helpers import drawing_file, eroded, svg_text
from svgshade.io.render import render
from svgshade.io.writer import shaded_document

DEMO = Path(svgshade.__file__).parent / "data" / "snowman.svg"
WIDTH = 480


def _ink(rgba: np.ndarray) -> np.ndarray:
    return (rgba[..., :3].max(axis=-1) < 80) & (rgba[..., 3] > 250)


CASES = [
    ("disc", None, [(100, 100)]),
    ("openmoji/1F600.svg", "openmoji", [(36, 20)]),
    ("openmoji/1F438.svg", "openmoji", [(36, 45)]),
    ("kenney/character_beige_idle.svg", "kenney", [(64, 60), (64, 100), (80, 110)]),
    ("snowman", None, [(120, 60), (150, 200)]),
]


def _check(before, after, allowed_areas, viewbox):
    ink = eroded(_ink(before))
    assert ink.sum() > 100
    diff = np.abs(after.astype(int) - before.astype(int)).max(axis=-1)
    assert diff[ink].max() <= 2, "a shade painted over ink"
    changed = diff > 3
    assert changed.sum() > 50, "no visible shade"
    x0, y0, w, _h = viewbox
    px = w / WIDTH
    ys, xs = np.nonzero(changed)
    ux, uy = x0 + (xs + 0.5) * px, y0 + (ys + 0.5) * px
    allowed = shapely.union_all(allowed_areas).buffer(1.5 * px)
    inside = shapely.contains_xy(allowed, ux, uy)
    assert inside.all(), f"{(~inside).sum()} changed pixels outside the clicked areas"


def test_shadows_and_concave_shades_keep_ink_and_their_areas(tmp_path):
    path = tmp_path / "chin.svg"
    path.write_text(
        svg_text(
            # The neck first, the head over it (drawn the other way round, the neck's fill
            # would hide the head's outline and join them into one skin area).
            '<path d="M80,114 L80,200 L120,200 L120,114" fill="#fde" stroke="#000" stroke-width="3"/>'
            '<circle cx="100" cy="80" r="40" fill="#fde" stroke="#000" stroke-width="3"/>'
        )
    )
    drawing = svgshade.read_svg(path)
    light = svgshade.PointLight(20, -60, 150)
    items: list[svgshade.Shade | svgshade.Shadow] = [
        svgshade.build_shadow(drawing, light, (100, 110), (100, 145), name="chin"),
        svgshade.build_shade(drawing, light, (100, 60), name="head", concave=True),
    ]
    before = render(drawing.document, WIDTH)
    after = render(shaded_document(drawing, items, svgshade.Paint("#202080", 0.6)), WIDTH)
    _check(before, after, [i.area.polygon for i in items], drawing.viewbox)


@pytest.mark.parametrize(("name", "_", "seeds"), CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("light", [svgshade.Sun(135, 30), svgshade.PointLight(-50, 300, 120)], ids=["sun", "point"])
def test_ink_is_untouched_and_nothing_spills(tmp_path, name, _, seeds, light):
    if name == "disc":
        path = tmp_path / "disc.svg"
        path.write_text(svg_text('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="3"/>'))
    elif name == "snowman":
        path = DEMO
    else:
        path = drawing_file(name)
    drawing = svgshade.read_svg(path)
    shades = [svgshade.build_shade(drawing, light, s, name=f"s{i}") for i, s in enumerate(seeds)]
    before = render(drawing.document, WIDTH)
    after = render(shaded_document(drawing, shades, svgshade.Paint("#202080", 0.6)), WIDTH)
    assert before.shape == after.shape
    _check(before, after, [s.area.polygon for s in shades], drawing.viewbox)
