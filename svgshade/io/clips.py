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

from .namespaces import SVG_NS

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


def _ctm(element: etree._Element) -> se.Matrix:
    """The element's transforms and its ancestors', up to the root's user space."""
    matrix = se.Matrix()
    chain = [element, *element.iterancestors()]
    for node in chain[:-1]:  # the root <svg>'s viewBox is the user space itself
        raw = node.get("transform")
        if raw:
            matrix = se.Matrix(raw) * matrix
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
            clips.append((_rings(target, se.Matrix() if bounding_box else _ctm(node), flatten), bounding_box))
    return tuple(clips)


def _rings(
    target: etree._Element, matrix: se.Matrix, flatten: Callable[[se.Shape], tuple[np.ndarray, ...]]
) -> ClipRings:
    """The clip's children, flattened in the coordinate system ``matrix`` gives them."""
    outer = etree.Element(f"{{{SVG_NS}}}svg", nsmap={None: SVG_NS})
    m = matrix  # str(Matrix) is not SVG syntax: write the transform out
    group = etree.SubElement(
        outer, f"{{{SVG_NS}}}g", transform=f"matrix({m.a!r} {m.b!r} {m.c!r} {m.d!r} {m.e!r} {m.f!r})"
    )
    if target.get("transform"):
        group = etree.SubElement(group, f"{{{SVG_NS}}}g", transform=str(target.get("transform")))
    for child in target:
        if isinstance(child.tag, str):
            copied = copy.deepcopy(child)
            copied.tail = None  # text after the child is no part of it (a serialised tail was parsed as such)
            group.append(copied)
    try:
        svg = se.SVG.parse(io.BytesIO(etree.tostring(outer)), reify=True, ppi=96.0)
    except Exception:  # a clip svgelements cannot read clips nothing
        return ()
    return tuple(
        flatten(shape) for shape in svg.elements() if isinstance(shape, se.Shape) and not isinstance(shape, se.Group)
    )
