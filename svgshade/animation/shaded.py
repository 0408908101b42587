"""A shaded frame's output file, as bytes: the frame's document with its Shading layer,
spliced into the bytes it was read from (:func:`svgshade.io.splice.serialized`) and packed
again when it is ``.svgz``. One place for ``svgshade run`` and for a sweep's tasks, which
make the same files under other lights.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from lxml import etree

from ..colour import Palette
from ..drawing import Drawing
from ..geometry.areas import InkKey, InkMap
from ..io.layers import SHADING_LAYER_ID
from ..io.splice import serialized
from ..io.writer import (
    Drawn,
    add_shading_layer,
    decimals_for,
    output_tree,
    packed_for,
    simplify_for,
    trace_for,
)
from ..paint import Paint, TraceStyle
from ..shading.coat import PaintedPiece, painted_pieces
from ..shading.engine import Shade
from .frames import frame_layers

Items = Sequence[Drawn]


def frame_file(
    drawing: Drawing,
    items: Items,
    paints: Mapping[str, Paint],
    invisible_layer: str,
    original: bytes | Path | None,
    name: str | Path,
    trace: TraceStyle | None = None,
    palette: Palette | None = None,
    soft: float | None = None,
) -> bytes:
    """A frame file's output: ``drawing``'s document with one Shading layer of ``items``,
    ``original`` being what it was read from and ``name`` the output's file name; with
    ``trace``, the tones' trace lines in its Trace sub-layer; with ``palette``, each shade's
    tones painted in the tone colours of the paints under them (:mod:`svgshade.shading.coat`)."""
    tree = output_tree(drawing.document, invisible_layer)
    layer = add_shading_layer(
        tree.getroot(), items, paints, decimals_for(drawing), SHADING_LAYER_ID, simplify_for(drawing),
        trace_for(drawing, trace), coats_of(drawing, items, invisible_layer, palette), soft,
    )  # fmt: skip
    return packed_for(name, serialized(tree, original, [layer]))


def layer_frames_file(
    document: etree._ElementTree,
    frames: Sequence[tuple[int, Drawing, Items]],
    paints: Mapping[str, Paint],
    invisible_layer: str,
    original: bytes | Path | None,
    name: str | Path,
    trace: TraceStyle | None = None,
    palette: Palette | None = None,
    soft: float | None = None,
) -> bytes:
    """A layer-frames document's output: a Shading sub-layer in each frame layer, from each
    frame's (number, drawing, items), with ``trace`` its trace lines too."""
    tree = output_tree(document, invisible_layer)
    layers = frame_layers(tree.getroot(), invisible_layer)
    added = []
    for number, drawing, items in frames:
        layer_id = f"{SHADING_LAYER_ID}-{number}"
        parent = layers[number - 1]
        look = (decimals_for(drawing), layer_id, simplify_for(drawing), trace_for(drawing, trace))
        coats = coats_of(drawing, items, invisible_layer, palette)
        added.append(add_shading_layer(parent, items, paints, *look, coats, soft))
    return packed_for(name, serialized(tree, original, added))


def coats_of(
    drawing: Drawing, items: Items, invisible_layer: str, palette: Palette | None
) -> dict[str, list[PaintedPiece]] | None:
    """Each shade's painted pieces under ``palette`` (``None``: the translucent overlay)."""
    if palette is None:
        return None
    inkmap = InkMap.of(drawing, InkKey.of(None, invisible_layer))
    return {item.name: painted_pieces(item, inkmap, palette) for item in items if isinstance(item, Shade)}
