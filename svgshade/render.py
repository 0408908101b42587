"""Rasterise SVG with resvg (a maintained Rust renderer from PyPI), for previews and tests."""

from __future__ import annotations

import io

import numpy as np
import resvg
from lxml import etree
from PIL import Image


def render(document: etree._ElementTree | bytes, width: int) -> np.ndarray:
    """Render an SVG tree (or its bytes) ``width`` pixels wide; returns RGBA uint8 (h, w, 4).

    The drawing's root size decides the aspect ratio. Bytes are rendered as
    given: pass only trees or bytes that went through :mod:`svgshade.safexml`.
    """
    data = document if isinstance(document, bytes) else etree.tostring(document)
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
