"""Animation frames: one SVG per frame, or one SVG whose top-level layers are the frames.

Layer frames follow how animators hand them over from Inkscape: every
top-level layer is a frame, hidden or not (animators hide all but the one they
draw), in document order, numbered from 1; a single parent layer holding only
frame layers is looked through. Top-level layers for clicks (``svgshade``) and
invisible lines are not frames: they apply to every frame.
"""

from __future__ import annotations

import copy
import hashlib
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from lxml import etree

from ..drawing import Drawing, Mark
from ..errors import InputError
from ..geometry.analysis import Analysis
from ..geometry.areas import Bounds
from ..io.budget import DEFAULT_LIMITS, Limits, check_tree
from ..io.layers import MARKS_LAYER, has_layer, layer_label, show
from ..io.reader import drawing_from_tree
from ..io.safexml import parse_svg_bytes, read_limited
from ..labels import same_label
from .correspond import FrameAreas


@dataclass(frozen=True, eq=False)
class Frame:
    """One frame: its number (from 1), where it came from, and its parsed ``document``.

    A layer frame has its layer's ``label``, and its ``document`` is a copy holding that
    frame alone (:func:`isolate_frame`); the layer itself is the frame's place in
    :func:`frame_layers` of the whole document. ``data`` is the file's bytes as they were
    read (the whole document's, for layer frames): outputs are spliced into them, and
    sweeps send them to their workers, without reading again; ``digest`` is theirs
    (:func:`digest_of`), taken once a file (report.json keeps it, to tell a redrawn frame).

    The :attr:`drawing` is made on first use. Flattening a frame costs far more than
    parsing it, and a sweep tracks frame 1 and starts shading it while the later frames are
    still to be flattened (:mod:`svgshade.apps.variations`); a run that promises every frame
    read before anything is shaded makes them all at once (``drawn=True`` below).
    """

    number: int
    source: Path
    document: etree._ElementTree = field(repr=False)
    label: str | None = None
    data: bytes = field(default=b"", repr=False)
    limits: Limits = field(default=DEFAULT_LIMITS, repr=False)
    digest: str = field(default="", repr=False)
    _areas: dict[Bounds, FrameAreas] = field(default_factory=dict, init=False, repr=False)

    @cached_property
    def drawing(self) -> Drawing:
        """The frame flattened (:func:`svgshade.io.reader.drawing_from_tree`), once; raises
        :class:`InputError` for a frame that cannot be drawn (each time it is asked)."""
        return drawing_from_tree(self.document, self.source, limits=self.limits)

    @cached_property
    def analysis(self) -> Analysis:
        """What is found on the frame's drawing (ink maps, areas, fill indexes), kept with the
        frame for every question the run asks of it."""
        return Analysis(self.drawing)

    def areas(self, bounds: Bounds) -> FrameAreas:
        """The frame's areas that ``bounds`` bounds, indexed for tracking, found once."""
        found = self._areas.get(bounds)
        if found is None:
            found = self._areas[bounds] = FrameAreas.build(self.analysis, bounds)
        return found

    def draw(self) -> Drawing:
        """Flatten the frame now, if it is not yet: where a frame that cannot be drawn must
        stop the work with its own error, before anything depends on it."""
        return self.drawing

    @property
    def marks(self) -> tuple[Mark, ...]:
        """The clicks drawn in the frame's ``svgshade`` layer. A frame with no such layer has
        none, found without flattening it: a job looks for clicks in every frame first."""
        if not has_layer(self.document.getroot(), MARKS_LAYER):
            return ()
        return self.drawing.marks


def digest_of(data: bytes) -> str:
    """The SHA-256 of a file's bytes, in hex: what tells one drawing from another."""
    return hashlib.sha256(data).hexdigest()


def frame_layers(root: etree._Element, invisible_layer: str) -> list[etree._Element]:
    """The frame layers of a layer-frames document, in order."""

    def is_frame(element: etree._Element) -> bool:
        label = layer_label(element) if isinstance(element.tag, str) else None
        return label is not None and not same_label(label, MARKS_LAYER) and not same_label(label, invisible_layer)

    def layers_of(parent: etree._Element) -> list[etree._Element]:
        return [c for c in parent if is_frame(c)]

    top = _without_templates(layers_of(root))
    if len(top) == 1:
        inner = layers_of(top[0])
        others = [
            c for c in top[0] if isinstance(c.tag, str) and c not in inner and etree.QName(c).localname != "title"
        ]
        if inner and not others:
            return inner  # one parent layer holding only frame layers: look through it
    return top


_HREFS = ("href", "{http://www.w3.org/1999/xlink}href")


def _without_templates(layers: list[etree._Element]) -> list[etree._Element]:
    """``layers`` without the template layers: hidden layers whose parts the other layers
    clone (``<use>``), as Inkscape 0.48 game sprites keep a torso and legs that every walk
    frame clones. A template is drawn only through its clones, so it is not a frame."""
    if len(layers) < 2:
        return layers
    cloned_by = []
    for layer in layers:
        hrefs = {(use.get(_HREFS[0]) or use.get(_HREFS[1]) or "") for use in layer.iter("{*}use")}
        cloned_by.append({h[1:] for h in hrefs if h.startswith("#")})
    layers_cloning = Counter(i for ids in cloned_by for i in ids)  # how many layers clone each id
    kept = []
    for layer, own in zip(layers, cloned_by, strict=True):
        hidden = "display:none" in (layer.get("style") or "").replace(" ", "") or layer.get("display") == "none"
        ids = {e.get("id") or "" for e in layer.iter() if isinstance(e.tag, str)} - {""} if hidden else set()
        if not any(layers_cloning[i] > (i in own) for i in ids):  # no other layer clones its parts
            kept.append(layer)
    return kept or layers


def isolate_frame(tree: etree._ElementTree, number: int, invisible_layer: str) -> etree._ElementTree:
    """A copy of a layer-frames document holding only frame ``number`` (from 1), shown.

    Copies the document without its frame layers, then that one frame: copying
    the whole document for each frame would make a run quadratic in its length.
    """
    layers = frame_layers(tree.getroot(), invisible_layer)
    parent = layers[0].getparent()  # frame layers are siblings (frame_layers())
    assert parent is not None
    places = [parent.index(layer) for layer in layers]
    address = _child_indices(parent)
    for layer in layers:  # detach the frames for the copy; put back below
        parent.remove(layer)
    try:
        alone = copy.deepcopy(tree)
    finally:
        for layer, place in zip(layers, places, strict=True):
            parent.insert(place, layer)
    keep = copy.deepcopy(layers[number - 1])
    # The parent's copy, found by where it stands (a path string such as getpath()'s would
    # name an svg: prefix that xpath() cannot resolve in files declaring xmlns:svg).
    parent_copy = alone.getroot()
    for index in address:
        parent_copy = parent_copy[index]
    parent_copy.insert(places[number - 1] - (number - 1), keep)
    if number > 1:
        # Clicks drawn in a top-level svgshade layer are clicks on frame 1.
        for g in list(alone.getroot()):
            label = layer_label(g) if isinstance(g.tag, str) else None
            if label is not None and same_label(label, MARKS_LAYER):
                alone.getroot().remove(g)
    show(keep)
    return alone


def _child_indices(element: etree._Element) -> list[int]:
    """Where an element stands below the root: the child index at each level, root first."""
    indices: list[int] = []
    parent = element.getparent()
    while parent is not None:
        indices.append(parent.index(element))
        element, parent = parent, parent.getparent()
    return indices[::-1]


def read_frame_files(paths: Sequence[Path], limits: Limits = DEFAULT_LIMITS, *, drawn: bool = True) -> list[Frame]:
    """One frame per SVG file, every file read and parsed at once; with ``drawn``, every
    frame flattened too, so that a frame that cannot be drawn stops the run before anything
    is shaded. Without it, each is flattened when first used (:class:`Frame`)."""
    frames = []
    for number, path in enumerate(paths, start=1):
        data = read_limited(path, limits.file_bytes)
        document = parse_svg_bytes(data, path)
        frames.append(Frame(number, path, document, data=data, limits=limits, digest=digest_of(data)))
        if drawn:
            frames[-1].draw()  # made now: see the docstring
    return frames


def read_layer_frames(
    path: Path, invisible_layer: str, limits: Limits = DEFAULT_LIMITS
) -> tuple[etree._ElementTree, list[Frame]]:
    """The document and one frame per frame layer (each drawn alone, shown); more frame
    layers than ``limits.frames`` are refused before any is read."""
    data = read_limited(path, limits.file_bytes)
    tree = parse_svg_bytes(data, path)
    return tree, frames_of_document(tree, path, invisible_layer, limits, data)


def frames_of_document(
    tree: etree._ElementTree,
    path: Path,
    invisible_layer: str,
    limits: Limits = DEFAULT_LIMITS,
    data: bytes = b"",
) -> list[Frame]:
    """One frame per frame layer of an already parsed layer-frames document."""
    layers = frame_layers(tree.getroot(), invisible_layer)
    if not layers:
        raise InputError("has no top-level layers to use as frames", path)
    if len(layers) > limits.frames:
        raise limits.refuse("frames", len(layers), "frame layers", path)
    check_tree(tree.getroot(), limits, path)  # the whole document at once: each frame is a part of it
    frames = []
    digest = digest_of(data)  # the one file's: every frame's
    for number, layer in enumerate(layers, start=1):
        alone = isolate_frame(tree, number, invisible_layer)
        frame = Frame(number, path, alone, layer_label(layer), data, limits, digest)
        frame.draw()  # layer frames are one file, read as one: flattened at once
        frames.append(frame)
    return frames
