"""The XML namespaces svgshade reads and writes, how an element names another, and what it
declares in its style or its attributes."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the command line's --version and --help import this module, never lxml
    from lxml import etree

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
XINCLUDE_NS = "http://www.w3.org/2001/XInclude"

#: Where an element names another: SVG 2's ``href``, then SVG 1.1's ``xlink:href``.
HREFS = ("href", f"{{{XLINK_NS}}}href")


def href_of(element: etree._Element) -> str:
    """What ``element`` names by ``href``, else by ``xlink:href``: the first of them set and
    not empty; empty for neither."""
    return next((value for value in (element.get(h) for h in HREFS) if value), "")


def declared(element: etree._Element, name: str) -> str | None:
    """The value ``element`` declares for the presentation property ``name``: its ``style``'s
    (the last declaration, as CSS takes it), else its attribute's; None for neither."""
    found = None
    for part in (element.get("style") or "").split(";"):
        key, colon, value = part.partition(":")
        if colon and key.strip() == name:
            found = value.strip()
    return found if found is not None else element.get(name)


def use_target(element: etree._Element) -> str | None:
    """The id a ``<use>`` clones, as svgelements finds it: its ``href`` wherever it is set,
    even empty, else its ``xlink:href``, the first character dropped, whether it is ``#`` or
    not (``href="xa"`` names ``a``); None when neither is set."""
    href = element.get(HREFS[0])
    url = href if href is not None else element.get(HREFS[1])
    return None if url is None else url[1:]
