"""Real files that crashed or would not finish (issue 24), and drawings built like them.

The Inkscape logo Debian ships (``/usr/share/inkscape``, installed wherever Inkscape is; CI
installs it) has 22 translucent highlights over its paints: cutting every piece of a paint
by every highlight made two to the power of 22 pieces, and GEOS gave up on their slivers
("Unable to determine overlay result geometry dimension")."""

from __future__ import annotations

from pathlib import Path

import pytest
import shapely

import svgshade
from svgshade.geometry.analysis import Analysis
from svgshade.geometry.catalog import list_areas

INKSCAPE_LOGO = Path("/usr/share/inkscape/branding/inkscape.svg")


def test_many_translucent_highlights_cut_a_paint_into_its_faces_only(write_svg_file, monkeypatch):
    """24 translucent discs in a row over one paint, each overlapping the next: the paint's
    pieces are the faces they make (inside one disc, inside two, outside all), found by a
    few cuts each, not by cutting 2^24 pieces (GEOS's overlay calls are counted)."""
    discs = "".join(
        f'<circle cx="{20 + 12 * i}" cy="100" r="10" fill="#ffffff" fill-opacity="0.3"/>' for i in range(24)
    )
    path = write_svg_file('<rect x="0" y="50" width="340" height="100" fill="#3366aa"/>' + discs, viewbox="0 0 340 200")
    drawing = svgshade.read_svg(path)
    inkmap = Analysis(drawing).inkmap()
    (key,) = {f.paint for f in inkmap.fills if f.paint is not None and not f.translucent}
    inkmap.paint_region(key)
    calls = []

    def counted(real):
        def call(*args, **kwargs):
            calls.append(real)
            return real(*args, **kwargs)

        return call

    for name in ("intersection", "intersection_scalar", "difference", "difference_scalar"):
        monkeypatch.setattr(shapely.lib, name, counted(getattr(shapely.lib, name)))
    pieces = inkmap.paint_pieces(key)
    assert len(calls) <= 2 * 24 * 3  # each disc cuts the few pieces it overlaps: in, out
    # Each disc alone (its middle), each pair's lens, and the rest of the paint outside all.
    assert len(pieces) == 24 + 23 + 1
    assert sum(p.area for p in pieces) == pytest.approx(inkmap.paint_region(key).area, rel=1e-9)


@pytest.mark.skipif(not INKSCAPE_LOGO.is_file(), reason="Debian's inkscape package is not installed here")
def test_the_inkscape_logo_is_listed_and_shaded(run, tmp_path):
    code, _, err = run("areas", INKSCAPE_LOGO, "--json")
    assert code == 0, err
    entries = list_areas(svgshade.read_svg(INKSCAPE_LOGO))
    assert len(entries) > 20
    biggest = entries[0]
    code, _, err = run("shade", INKSCAPE_LOGO, "-o", tmp_path / "logo.svg", "--sun", "135,40", "--seed", "area:1")
    assert code == 0, err
    assert biggest.polygon.area > 0
