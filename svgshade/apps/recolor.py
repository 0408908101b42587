"""``svgshade recolor``: an earlier output's tones repainted for another palette, the geometry
untouched (a night scene from a day's shading, a palette swapped per scene).

Palette-painted outputs record on each piece the tone and the paint it lies on (``data-tone``,
``data-paint``, :mod:`svgshade.shading.coat`): a piece's colour is the palette's for those two
alone, never its geometry; a piece over a gradient is painted with a gradient of its own, whose
stops record their tone and the stop colour they were painted from. So only each piece's
``style`` (and each such stop's colour) changes, in the bytes as they are, and the file is the
one shading with that palette would have written, byte for byte. A piece under the artist's
glazes records them (``data-glaze``): its colour is the new tone colour with them composited
over it again. A piece over a faded paint (a translucent paint of its own) records the paint's
opacity (``data-alpha``), and the background that shows through it where that is not the page
(``data-under``): its colour is the new tone colour composited over that one's again.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..colour import PAGE, Palette, faded, glazed, glazes_of
from ..errors import InputError
from ..io.files import Inputs, OutputBatch, make_folder, same_file
from ..io.safexml import read_limited
from ..paint import Paint

#: A palette-painted piece as the writer writes it (its attributes in the writer's order).
_PIECE = re.compile(
    rb'(<path class="svgshade-shade" data-name="[^"]*" style=")([^"]*)(" d="[^"]*" '
    rb'data-tone="(shadow|shadow2|highlight|rim)" data-paint="(#[0-9a-f]{6})"'
    rb'(?: data-alpha="([^"]*)")?(?: data-under="(#[0-9a-f]{6})")?(?: data-glaze="([^"]*)")?)'
)


#: A piece painted with a gradient of its own (its stops are repainted, not its style).
_GRADIENT_PIECE = re.compile(rb'<path class="svgshade-shade" data-name="[^"]*" style="fill:url\(#[^"]*-gradient-\d+\)')
#: A stop of a piece's gradient, over a gradient-filled shape (its attributes in the writer's
#: order): its colour is the palette's for its tone and the stop colour it was painted from.
_STOP = re.compile(
    rb'(<stop offset="[^"]*" style="stop-color:)(#[0-9a-f]{6})(;stop-opacity:[^"]*" '
    rb'data-tone="(shadow|shadow2|highlight|rim)" data-paint="(#[0-9a-f]{6})")'
)


@dataclass(frozen=True)
class Recoloured:
    """What :func:`recolor` wrote: each output and how many pieces it repainted."""

    outputs: tuple[Path, ...]
    pieces: int


def recolored_bytes(data: bytes, palette: Palette) -> tuple[bytes, int]:
    """``data`` (a palette-painted output's bytes) with every piece in ``palette``'s colour
    for its tone and paint; and how many pieces there were."""
    count = 0

    def repaint(found: re.Match[bytes]) -> bytes:
        nonlocal count
        count += 1
        tone, base, alpha, under, recorded = (found.group(k) for k in range(4, 9))
        tone, base = tone.decode(), base.decode()
        colour = palette.colour(base, tone)
        if alpha is not None:  # a faded paint's piece: its tone over the page's, or the background's
            colour = faded(colour, palette.colour(under.decode() if under else PAGE, tone), float(alpha))
        if recorded is not None:
            colour = glazed(colour, glazes_of(recorded.decode()))
        style = Paint(colour, 1.0).style().encode()
        return found.group(1) + style + found.group(3)

    def restop(found: re.Match[bytes]) -> bytes:
        tone, base = found.group(4).decode(), found.group(5).decode()
        return found.group(1) + palette.colour(base, tone).encode() + found.group(3)

    return _STOP.sub(restop, _PIECE.sub(repaint, data)), count + len(_GRADIENT_PIECE.findall(data))


def recolor(source: Path, output: Path, palette: Palette) -> Recoloured:
    """Repaint ``source`` (an output file, or a folder of them) into ``output`` (a file for a
    file, a folder for a folder), all or nothing. An output with no painted piece (shaded
    without ``--paint palette``) is refused: it has no paints recorded to repaint."""
    files = sorted(p for p in source.iterdir() if p.suffix.lower() == ".svg") if source.is_dir() else [source]
    if not files:
        raise InputError("no .svg files to recolour", source)
    targets = [output / f.name for f in files] if source.is_dir() else [output]
    for file, target in zip(files, targets, strict=True):
        if same_file(file, target):
            raise InputError("the output would overwrite what is recoloured; choose another output", target)
    recoloured = []
    total = 0
    for file in files:
        data, count = recolored_bytes(read_limited(file), palette)
        if count == 0:
            raise InputError("no palette-painted shades to recolour (shade it with --paint palette)", file)
        recoloured.append(data)
        total += count
    if source.is_dir():
        make_folder(output)
    inputs = Inputs.of(files)
    with OutputBatch() as batch:
        written = tuple(batch.add(t, d, inputs) for t, d in zip(targets, recoloured, strict=True))
    return Recoloured(written, total)
