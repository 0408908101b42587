"""Before/after pairs: each input drawing, shaded by one command line, against its stored
output (``tests/data/golden/NAME.svg``, canonical XML).

The structure must be the same, element for element and attribute for attribute, and
every number within :data:`NUMBER_TOLERANCE` (a shade's outline moves by floating-point
noise between libraries' builds, never by this much). After a deliberate change to what
svgshade writes, regenerate the outputs, look at them (``svgshade render``), and commit
them with the change::

    .venv/bin/python -m pytest tests/test_golden.py --regenerate-goldens
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
from lxml import etree

from svgshade.io.safexml import parse_svg_bytes

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = Path(__file__).resolve().parent / "data" / "golden"
#: User units a number of the output may differ by from the stored one.
NUMBER_TOLERANCE = 2e-3
_NUMBER = r"-?\d+(?:\.\d+)?"

#: Each pair: the input (from the checkout: the bundled demo, fixtures/) and the command
#: line's arguments after ``svgshade shade IN.svg -o OUT.svg``.
PAIRS = {
    "snowman": ("svgshade/data/snowman.svg", "--sun 135,35 --seed 120,60 --seed 150,200 --shadow 120,130:126,160"),
    "openmoji-grinning": ("fixtures/openmoji/1F600.svg", "--sun 135,40 --seed 36,20"),
    "twemoji-cat-face": ("fixtures/twemoji/1f431.svg", "--sun 135,35 --seed area:1"),
    "streamline-snail": ("fixtures/streamline/snail.svg", "--sun 60,30 --seed area:1"),
    "openmoji-frog-point-light": ("fixtures/openmoji/1F438.svg", "--light 90,-20,60 --seed 36,45 --color #1d3a2a"),
    "twemoji-lion-cast-shadows": (
        "fixtures/twemoji/1f981.svg",
        "--sun 90,40 --seed area:1 --seed area:2 --seed area:3 --cast-shadows",
    ),
    "twemoji-pig-union": ("fixtures/twemoji/1f437.svg", "--sun 135,35 --seed area:1+2"),
    "streamline-pear-tones-trace": (
        "fixtures/streamline/pear.svg",
        "--sun 135,40 --seed area:1 --tones shadow2,highlight --trace",
    ),
    "twemoji-fox-palette": ("fixtures/twemoji/1f98a.svg", "--sun 120,40 --seed area:1 --seed area:2 --paint palette"),
    "streamline-mushroom-soft-edge": ("fixtures/streamline/mushroom.svg", "--sun 60,35 --seed area:1 --edge soft=1.5"),
    "openmoji-penguin-concave": ("fixtures/openmoji/1F427.svg", "--sun 135,40 --seed area:1 --concave-seed area:2"),
    "inkscape-snowman-mm-rim": (
        "fixtures/inkscape/snowman-inkscape-1.2-mm.svg",
        "--sun 135,35 --seed area:1 --seed area:2 --rim 315,-20 --tones shadow",
    ),
}


def canonical(path: Path) -> str:
    return etree.tostring(parse_svg_bytes(path.read_bytes(), path), method="c14n").decode()


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_the_output_is_the_stored_one(tmp_path, run, name, request):
    source, args = PAIRS[name]
    out = tmp_path / "out.svg"
    code, _, err = run("shade", ROOT / source, "-o", out, *shlex.split(args))
    assert code == 0, err
    got = canonical(out)
    stored = GOLDEN / f"{name}.svg"
    if request.config.getoption("--regenerate-goldens"):
        stored.parent.mkdir(parents=True, exist_ok=True)
        stored.write_text(got)
    assert stored.exists(), f"no stored output for {name}: run pytest {__file__} --regenerate-goldens"
    want = stored.read_text()
    assert re.sub(_NUMBER, "#", got) == re.sub(_NUMBER, "#", want), f"{name}: the output's structure changed"
    numbers = [float(x) for x in re.findall(_NUMBER, got)]
    assert numbers == pytest.approx([float(x) for x in re.findall(_NUMBER, want)], abs=NUMBER_TOLERANCE), name


def test_every_stored_output_has_its_pair():
    assert {p.stem for p in GOLDEN.glob("*.svg")} == set(PAIRS)
