"""Writing back byte for byte: the input's own bytes, with svgshade's layers spliced in.

A document re-serialised by lxml is the same XML, but not the same file: quotes,
attribute spacing, the XML declaration and character references change, and a version
control diff of a shaded drawing shows every line. So where the output differs from the
input only by the Shading layers svgshade added, the output is the input's bytes with
each layer inserted just before its parent's end tag.

That is only done when it is provably right: the spliced bytes are parsed again and
must be the very document svgshade built (canonical XML equal), and carry nothing an
output must not (a DOCTYPE, processing instructions, ``xi:include``). Otherwise, when the
input had an earlier Shading layer, a clicks layer that is dropped, another encoding or a
self-closing parent, lxml's serialisation is written instead.
"""

from __future__ import annotations

import re
import xml.parsers.expat
from collections.abc import Sequence
from pathlib import Path

from lxml import etree

from ..errors import InputError
from .namespaces import XINCLUDE_NS
from .safexml import parse_svg_bytes, read_limited

_DECLARED = re.compile(rb"^\s*<\?xml[^>]*encoding\s*=\s*[\"']([A-Za-z0-9._-]+)[\"']")


def serialized(tree: etree._ElementTree, original: Path | bytes | None, inserted: Sequence[etree._Element]) -> bytes:
    """The bytes to write for ``tree``: ``original``'s bytes (the file, or its bytes) with the
    ``inserted`` layers spliced in when that is exactly ``tree``, else lxml's serialisation."""
    fallback = etree.tostring(tree, xml_declaration=True, encoding="UTF-8")
    if original is None or not inserted:
        return fallback
    try:
        raw = original if isinstance(original, bytes) else read_limited(original)
    except InputError:
        return fallback  # gone or changed since it was read: nothing to keep
    candidate = _spliced(raw, tree, inserted)
    if candidate is None or not _is(candidate, tree):
        return fallback
    return candidate


def _spliced(raw: bytes, tree: etree._ElementTree, inserted: Sequence[etree._Element]) -> bytes | None:
    declared = _DECLARED.match(raw)
    if declared is not None and declared.group(1).lower() not in (b"utf-8", b"utf8", b"us-ascii", b"ascii"):
        return None
    # Proxies held in lists: lxml reuses a node's Python object only while one is alive,
    # so id() is only stable for these.
    added_nodes = [e for layer in inserted for e in layer.iter()]
    added = {id(e) for e in added_nodes}
    kept = [e for e in tree.iter(etree.Element) if id(e) not in added]
    order = {id(e): i for i, e in enumerate(kept)}
    ends = _end_tags(raw)
    if ends is None or len(ends) != len(order):
        return None
    places = []
    for layer in inserted:
        parent = layer.getparent()
        if parent is None or id(parent) not in order:
            return None
        at = ends[order[id(parent)]]
        if raw[at : at + 2] != b"</":
            return None  # a self-closing parent: nowhere to put a child
        places.append((at, etree.tostring(layer, encoding="UTF-8")))
    out = raw
    for at, data in sorted(places, key=lambda place: -place[0]):
        out = out[:at] + data + out[at:]
    return out


def _end_tags(raw: bytes) -> list[int] | None:
    """The byte offset of each element's end tag (of the element itself when it closes
    itself), by the element's place in document order; ``None`` when expat cannot read it."""
    parser = xml.parsers.expat.ParserCreate()
    parser.SetParamEntityParsing(xml.parsers.expat.XML_PARAM_ENTITY_PARSING_NEVER)
    ends: list[int] = []
    open_elements: list[int] = []

    def start(_name: str, _attributes: dict[str, str]) -> None:
        open_elements.append(len(ends))
        ends.append(-1)

    def end(_name: str) -> None:
        ends[open_elements.pop()] = parser.CurrentByteIndex

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(raw, True)
    except xml.parsers.expat.ExpatError:
        return None
    return ends


def _is(candidate: bytes, tree: etree._ElementTree) -> bool:
    """Whether ``candidate`` parses to ``tree`` (canonical XML) and carries nothing an
    output must not (see :func:`svgshade.io.writer.output_tree`)."""
    try:
        parsed = parse_svg_bytes(candidate, "the spliced output")
    except InputError:
        return False
    root = parsed.getroot()
    if parsed.docinfo.doctype or next(root.iter(etree.PI), None) is not None:
        return False
    if any(isinstance(e, etree._ProcessingInstruction) for e in root.itersiblings(preceding=True)):
        return False
    if next(root.iter(f"{{{XINCLUDE_NS}}}*"), None) is not None:
        return False
    try:
        return bool(etree.tostring(parsed, method="c14n") == etree.tostring(tree, method="c14n"))
    except etree.C14NError:  # e.g. a relative namespace URI, which C14N refuses: compare nothing
        return False
