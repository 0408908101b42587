"""Clip paths and masks, applied to the geometry of what they clip.

svgelements does not clip. For a clipped shape, every element from it up to the
root that names a ``clip-path`` (or a ``mask``, read as a clip by its shapes:
what the mask's shapes cover shows, whatever their luminance) contributes one
clip: the ``<clipPath>``'s children, flattened through svgelements in the
clipping element's own coordinate system (its transforms and its ancestors'),
in root user units. A shape's paint is what lies inside every one of its clips.

Limits: ``objectBoundingBox`` units are taken on the clipped shape's box in root
units (exact for transforms that do not rotate or skew); content cloned by
``<use>`` is clipped as its original is.
"""

from __future__ import annotations

import copy
import io
import re
from collections.abc import Callable

import numpy as np
import svgelements as se
from lxml import etree

from .namespaces import SVG_NS, XLINK_NS, use_target
from .transforms import readable_transform

#: A clip: its rings (each (n, 2), root user units), grouped by the clip child they outline.
ClipRings = tuple[tuple[np.ndarray, ...], ...]
_URL = re.compile(r"url\(\s*['\"]?#([^)'\"]+)['\"]?\s*\)")
#: Nested clips (a clip path clipped in turn, groups in groups) beyond this are ignored.
MAX_CLIPS = 16


def _reference(element: etree._Element, name: str) -> str | None:
    """The id a ``clip-path`` or ``mask`` attribute (or style property) names."""
    raw = element.get(name)
    for part in (element.get("style") or "").split(";"):
        key, _, value = part.partition(":")
        if key.strip() == name:
            raw = value
    found = _URL.search(raw or "")
    return found.group(1) if found else None


def is_clipped(element: etree._Element) -> bool:
    """Whether the element or an ancestor names a clip path or a mask."""
    return any(_reference(node, name) for node in [element, *element.iterancestors()] for name in ("clip-path", "mask"))


def placement(element: etree._Element) -> se.Matrix:
    """The element's transforms and its ancestors', up to the root's user space; a transform
    with an error in it is none, as resvg reads it (:func:`readable_transform`)."""
    matrix = se.Matrix()
    chain = [element, *element.iterancestors()]
    for node in chain[:-1]:  # the root <svg>'s viewBox is the user space itself
        raw = node.get("transform")
        if raw and readable_transform(raw):
            # svgelements applies the left matrix first: the element's own, then each outer one.
            matrix = matrix * se.Matrix(raw)
    return matrix


def clips_of(
    element: etree._Element,
    by_id: dict[str, etree._Element],
    flatten: Callable[[se.Shape], tuple[np.ndarray, ...]],
) -> tuple[tuple[ClipRings, bool], ...]:
    """The clips of ``element`` (an element of the parsed tree): for each, its rings and
    whether they are in objectBoundingBox units (0..1 of the clipped shape's box)."""
    clips: list[tuple[ClipRings, bool]] = []
    for node in [element, *element.iterancestors()]:
        for attribute in ("clip-path", "mask"):
            target = by_id.get(_reference(node, attribute) or "")
            if target is None or len(clips) >= MAX_CLIPS:
                continue
            units = target.get("clipPathUnits" if attribute == "clip-path" else "maskContentUnits")
            bounding_box = units == "objectBoundingBox"
            matrix = se.Matrix() if bounding_box else placement(node)
            clips.append((_rings(target, matrix, flatten, by_id), bounding_box))
    return tuple(clips)


def _rings(
    target: etree._Element,
    matrix: se.Matrix,
    flatten: Callable[[se.Shape], tuple[np.ndarray, ...]],
    by_id: dict[str, etree._Element],
) -> ClipRings:
    """The clip's children, flattened in the coordinate system ``matrix`` gives them."""
    outer = etree.Element(f"{{{SVG_NS}}}svg", nsmap={None: SVG_NS, "xlink": XLINK_NS})
    # A clip drawn by <use> (SVGO writes every shape a clip repeats so: Noto's emoji) names
    # its shape elsewhere in the file; the shapes it names come along, unrendered, so that
    # the clip has them. Without them it clipped the whole shape away.
    defs = etree.SubElement(outer, f"{{{SVG_NS}}}defs")
    for referenced in _used(target, by_id):
        defs.append(_detached(referenced))
    m = matrix  # str(Matrix) is not SVG syntax: write the transform out
    group = etree.SubElement(
        outer, f"{{{SVG_NS}}}g", transform=f"matrix({m.a!r} {m.b!r} {m.c!r} {m.d!r} {m.e!r} {m.f!r})"
    )
    if target.get("transform"):
        group = etree.SubElement(group, f"{{{SVG_NS}}}g", transform=str(target.get("transform")))
    for child in target:
        if isinstance(child.tag, str):
            group.append(_detached(child))
    try:
        svg = se.SVG.parse(io.BytesIO(etree.tostring(outer)), reify=True, ppi=96.0)
    except Exception:  # a clip svgelements cannot read clips nothing
        return ()
    return tuple(
        flatten(shape) for shape in svg.elements() if isinstance(shape, se.Shape) and not isinstance(shape, se.Group)
    )


def _used(target: etree._Element, by_id: dict[str, etree._Element]) -> list[etree._Element]:
    """The elements the ``<use>`` elements in ``target`` name, and those they name in turn,
    each once (a loop of uses ends), none that contains ``target`` (a clip of its own user)."""
    found: dict[str, etree._Element] = {}
    pending = [target]
    while pending and len(found) < MAX_CLIPS * 4:
        node = pending.pop()
        for use in node.iter(f"{{{SVG_NS}}}use"):
            name = use_target(use) or ""
            element = by_id.get(name)
            if element is None or name in found or element in (target, *target.iterancestors()):
                continue
            found[name] = element
            pending.append(element)
    return list(found.values())


def _detached(element: etree._Element) -> etree._Element:
    """A copy of ``element`` for the clip's own document: without the text after it, which a
    serialised tail would make part of it."""
    copied = copy.deepcopy(element)
    copied.tail = None
    return copied
