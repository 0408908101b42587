"""Inkscape layers: how a layer is recognised, and the layer names svgshade reserves.

A layer is ``<g inkscape:groupmode="layer" inkscape:label="...">``. Three
labels mean something to svgshade, compared case-insensitively:

* :data:`MARKS_LAYER` holds clicks drawn in the drawing (circles are seeds,
  lines are shadow drags); it is dropped from the output;
* :data:`DEFAULT_INVISIBLE_LAYER` holds invisible lines: they bound shades
  like ink and are hidden in the output (another label can be chosen);
* the Shading layer svgshade writes, ``id`` :data:`SHADING_LAYER_ID` (a
  suffix ``-N`` per frame layer), is output, never drawing.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from ..labels import same_label
from .namespaces import INKSCAPE_NS

if TYPE_CHECKING:  # only methods of elements are used: the CLI can import this module cheaply
    from lxml import etree

MARKS_LAYER = "svgshade"
DEFAULT_INVISIBLE_LAYER = "invisible"
SHADING_LAYER_ID = "svgshade-shading"
SHADING_LAYER_LABEL = "Shading"

GROUPMODE = f"{{{INKSCAPE_NS}}}groupmode"
LABEL = f"{{{INKSCAPE_NS}}}label"


def layer_label(element: etree._Element) -> str | None:
    """The label of an Inkscape layer ``<g>`` (its id when unlabelled), else ``None``."""
    if element.get(GROUPMODE) != "layer":
        return None
    return element.get(LABEL) or element.get("id") or ""


def has_layer(root: etree._Element, label: str) -> bool:
    """Whether any layer below ``root`` has ``label``."""
    for element in root.iterdescendants():
        own = layer_label(element) if isinstance(element.tag, str) else None  # not comments
        if own is not None and same_label(own, label):
            return True
    return False


#: The attribute (and its value) that marks a Shading layer as svgshade's own.
SHADING_MARKER = ("data-svgshade", "shading")
#: The ids of svgshade's Shading layers: ``svgshade-shading``, and ``-N`` per frame layer.
_SHADING_ID = re.compile(rf"{SHADING_LAYER_ID}(-[0-9]+)?")


def is_shading_layer(element: etree._Element) -> bool:
    """Whether ``element`` is a Shading layer svgshade wrote (so a rerun may replace it):
    marked so (:data:`SHADING_MARKER`), or, as svgshade wrote them before the marker, a
    layer of exactly its id and label. A user's element whose id merely begins the same
    is the user's."""
    name, value = SHADING_MARKER
    if element.get(name) == value:
        return True
    element_id = element.get("id")
    return (
        element_id is not None
        and _SHADING_ID.fullmatch(element_id) is not None
        and element.get(GROUPMODE) == "layer"
        and element.get(LABEL) == SHADING_LAYER_LABEL
    )


_DISPLAY = re.compile(r"(^|;)\s*display\s*:[^;]*")


def _without_display(style: str) -> str:
    return _DISPLAY.sub(r"\1", style).strip(";").strip()


def hide(element: etree._Element) -> None:
    """Hide an element the way Inkscape hides a layer (``style="display:none"``)."""
    style = _without_display(element.get("style", ""))
    element.set("style", (style + ";" if style else "") + "display:none")


def show(element: etree._Element) -> None:
    """Undo any ``display`` setting of an element, in its attribute or its style."""
    element.attrib.pop("display", None)
    style = element.get("style")
    if style is None:
        return
    style = _without_display(style)
    if style:
        element.set("style", style)
    else:
        del element.attrib["style"]


def detach(element: etree._Element) -> None:
    """Remove an element from its parent (the root has none: nothing to do)."""
    parent = element.getparent()
    if parent is not None:
        parent.remove(element)
