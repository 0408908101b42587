"""A shaded frame's output file, as bytes: the frame's document with its Shading layer,
spliced into the bytes it was read from (:func:`svgshade.io.splice.serialized`) and packed
again when it is ``.svgz``. One place for ``svgshade run`` and for a sweep's tasks, which
make the same files under other lights.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from ..colour import Palette
from ..geometry.analysis import Analysis
from ..geometry.areas import Bounds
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
from ..shading.cast import CastSettings, with_cast_shadows
from ..shading.coat import Coat, PaintedPiece, coat_of, painted_pieces
from ..shading.engine import Shade
from ..shading.shadow import Shadow
from ..shading.tones import NO_TONES, ToneSet
from .frames import frame_layers

Items = Sequence[Drawn]


@dataclass(frozen=True)
class Look:
    """What a job's shades look like besides their paint: the tones they are built with, trace
    lines, palette colours and soft edges (none of them: the plain overlay). A job's
    (:attr:`svgshade.animation.job.Job.look`), sent as it is to a sweep's workers."""

    tones: ToneSet = NO_TONES
    trace: TraceStyle | None = None
    palette: Palette | None = None
    soft: float | None = None
    cast: CastSettings | None = None  # cast shadows from the stacking order (svgshade.shading.cast)
    #: The palette's later keyframes (frame, palette or ``None``: the overlay), each from its frame.
    palette_keys: tuple[tuple[int, Palette | None], ...] = ()

    def at(self, number: int) -> Look:
        """The look of frame ``number`` (from 1): its palette the last keyframe's at or before it."""
        if not self.palette_keys:
            return self
        palette = self.palette
        for frame, keyed in self.palette_keys:
            if frame <= number:
                palette = keyed
        return self.with_palette(palette)

    def with_palette(self, palette: Palette | None) -> Look:
        """This look with ``palette`` on every frame (``None``: the overlay), its keyframes gone."""
        return dataclasses.replace(self, palette=palette, palette_keys=())


#: The plain overlay: no tones, trace lines, palette or soft edges.
PLAIN = Look()


def frame_file(
    frame: Analysis,
    items: Items,
    paints: Mapping[str, Paint],
    invisible_layer: str,
    original: bytes | Path | None,
    name: str | Path,
    look: Look = PLAIN,
) -> bytes:
    """A frame file's output: the analysed ``frame``'s document with one Shading layer of
    ``items``, ``original`` being what it was read from and ``name`` the output's file name,
    drawn with ``look``'s trace lines, palette colours and soft edges (a job's look with
    palette keyframes: :meth:`Look.at` the frame's number)."""
    tree = output_tree(frame.drawing.document, invisible_layer)
    layer = _shading_layer(tree.getroot(), frame, items, paints, invisible_layer, SHADING_LAYER_ID, look)
    return packed_for(name, serialized(tree, original, [layer]))


def layer_frames_file(
    document: etree._ElementTree,
    frames: Sequence[tuple[int, Analysis, Items]],
    paints: Mapping[str, Paint],
    invisible_layer: str,
    original: bytes | Path | None,
    name: str | Path,
    look: Look = PLAIN,
) -> bytes:
    """A layer-frames document's output: a Shading sub-layer in each frame layer, from each
    frame's (number, analysis, items), drawn with ``look`` as it is at that frame."""
    tree = output_tree(document, invisible_layer)
    layers = frame_layers(tree.getroot(), invisible_layer)
    added = [
        _shading_layer(layers[n - 1], frame, items, paints, invisible_layer, f"{SHADING_LAYER_ID}-{n}", look.at(n))
        for n, frame, items in frames
    ]
    return packed_for(name, serialized(tree, original, added))


def _shading_layer(
    parent: etree._Element,
    frame: Analysis,
    items: Items,
    paints: Mapping[str, Paint],
    invisible_layer: str,
    layer_id: str,
    look: Look,
) -> etree._Element:
    """One Shading layer of ``items`` in ``parent``, at the ``frame``'s precision, in ``look``
    (the shadows the shaded forms cast on each other merged into their receivers' shades)."""
    drawing = frame.drawing
    if look.cast is not None:
        items = cast_among(items, look.cast)
    coats = coats_of(frame, items, invisible_layer, look.palette)
    return add_shading_layer(
        parent, items, paints, decimals_for(drawing), layer_id, simplify_for(drawing),
        trace_for(drawing, look.trace), coats, look.soft,
    )  # fmt: skip


def cast_among(items: Items, settings: CastSettings) -> list[Drawn]:
    """``items`` with the shadows their shades cast on each other (a shadow drag between two
    of them is the shadow of that pair)."""
    shades = [item for item in items if isinstance(item, Shade)]
    dragged = [(item.casting.area, item.area) for item in items if isinstance(item, Shadow)]
    pairs = frozenset(
        (front.name, back.name)
        for front in shades
        for back in shades
        for casting, receiving in dragged
        if front.area.form.silhouette.equals(casting.form.silhouette) and back.area.polygon.equals(receiving.polygon)
    )
    cast = {shade.name: shade for shade in with_cast_shadows(shades, settings, pairs)}
    return [cast[item.name] if isinstance(item, Shade) else item for item in items]


def coats_of(frame: Analysis, items: Items, invisible_layer: str, palette: Palette | None) -> dict[str, Coat] | None:
    """Each shade's and shadow's palette paint under ``palette`` (``None``: the translucent overlay)."""
    if palette is None:
        return None
    inkmap = frame.inkmap(Bounds.of(None, invisible_layer))
    return {item.name: coat_of(item, inkmap, palette) for item in items if isinstance(item, Shade | Shadow)}


def pieces_of(
    frame: Analysis, items: Items, invisible_layer: str, palette: Palette | None
) -> dict[str, list[PaintedPiece]]:
    """Each shade's and shadow's painted pieces under ``palette`` (none: the translucent overlay),
    without the glazes drawn again over them: what the studio's live view draws."""
    if palette is None:
        return {}
    inkmap = frame.inkmap(Bounds.of(None, invisible_layer))
    return {item.name: painted_pieces(item, inkmap, palette) for item in items if isinstance(item, Shade | Shadow)}
