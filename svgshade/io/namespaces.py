"""The XML namespaces svgshade reads and writes."""

SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
XINCLUDE_NS = "http://www.w3.org/2001/XInclude"

#: Where an element names another: SVG 2's ``href``, then SVG 1.1's ``xlink:href``.
HREFS = ("href", f"{{{XLINK_NS}}}href")


def use_target(href: str | None, xlink_href: str | None) -> str | None:
    """The id a ``<use>`` with these ``href`` and ``xlink:href`` values clones, as
    svgelements finds it: ``href`` wherever it is set, even empty, and its first character
    dropped, whether it is ``#`` or not (``href="xa"`` names ``a``); None when
    neither is set."""
    url = href if href is not None else xlink_href
    return None if url is None else url[1:]
