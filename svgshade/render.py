"""Rasterise SVG with resvg (a maintained Rust renderer from PyPI), for previews and tests."""

from __future__ import annotations

import copy
import io
import re

import numpy as np
import resvg
from lxml import etree
from PIL import Image


def render(document: etree._ElementTree | bytes, width: int) -> np.ndarray:
    """Render an SVG tree (or its bytes) ``width`` pixels wide; returns RGBA uint8 (h, w, 4).

    The drawing's root size decides the aspect ratio. Pass only trees or bytes
    that went through :mod:`svgshade.safexml`. References outside the document
    (images, CSS imports) are dropped first: a render never reads another file.
    """
    if isinstance(document, bytes):
        document = etree.ElementTree(etree.fromstring(document))
    data = etree.tostring(_without_outside_references(document))
    options = resvg.usvg.Options.default()
    # resvg sizes mm documents wrongly unless dpi is 96 (library-notes.md).
    options.dpi = 96.0
    tree = resvg.usvg.Tree.from_str(data.decode("utf-8"), options)
    w0, h0 = tree.int_size()
    scale = width / w0
    height = max(1, round(h0 * scale))
    # resvg's transform is row-major (a, b, c, d, e, f) = [[a, b, c], [d, e, f]].
    png = resvg.render(tree, (scale, 0.0, 0.0, 0.0, scale, 0.0), bg_size=(width, height))
    return np.asarray(Image.open(io.BytesIO(bytes(png))).convert("RGBA"))


_HREFS = ("href", "{http://www.w3.org/1999/xlink}href")


def _without_outside_references(document: etree._ElementTree) -> etree._ElementTree:
    """A copy with every reference to something outside the document removed."""
    tree = copy.deepcopy(document)
    for element in tree.getroot().iter(etree.Element):
        for name in _HREFS:
            value = (element.get(name) or "").strip()
            if value and not value.startswith(("#", "data:")):
                del element.attrib[name]
        if etree.QName(element).localname == "style" and element.text:
            element.text = re.sub(r"@import[^;]*;?", "", element.text)
        style = element.get("style")
        if style and "url(" in style:
            element.set("style", re.sub(r"url\(\s*['\"]?(?!#)[^)]*\)", "none", style))
    return tree
