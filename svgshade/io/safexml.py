"""The one place svgshade parses XML.

Every SVG and every file we read back goes through :func:`parse_svg_bytes`, so
the hardening lives here and nowhere else:

* ``resolve_entities=False`` and ``load_dtd=False``: entity references are never
  expanded and no DTD is ever read, so neither entity bombs nor local-file leaks
  through external entities can happen.
* ``no_network=True``: libxml2 never opens a URL (a DOCTYPE with a public
  identifier is common in Illustrator exports and is simply ignored).
* ``huge_tree=False``: libxml2's own limits on depth and text size stay on.

A document that *declares* entities, or uses entity references, is refused
with one clear line instead of being half-read: its meaning depends on text we
will not expand.
"""

from __future__ import annotations

import json
import re
import zlib
from pathlib import Path
from typing import Any

from lxml import etree

from ..errors import InputError
from .files import read_regular
from .limits import DEFAULT_MAX_BYTES
from .namespaces import SVG_NS


def _parser() -> etree.XMLParser:
    # A new parser per call: lxml parsers keep error logs and are not thread safe.
    return etree.XMLParser(
        resolve_entities=False,
        load_dtd=False,
        no_network=True,
        huge_tree=False,
        remove_comments=False,
        remove_pis=False,
    )


def read_limited(path: str | Path, max_bytes: int = DEFAULT_MAX_BYTES) -> bytes:
    """Read a whole SVG file (:func:`svgshade.io.files.read_regular`), unpacking gzip, refusing
    empty and oversized ones."""
    path = Path(path)
    data = read_regular(path, max_bytes)
    if data.startswith(GZIP_MAGIC):
        data = _gunzip(data, max_bytes, path)
    if not data.strip():
        raise InputError("empty file", path)
    return data


#: Compressed SVG (.svgz, as Inkscape saves it) is gzip data.
GZIP_MAGIC = b"\x1f\x8b"
_CHUNK = 1 << 20
#: Bytes of gzip data handed to a member's decompressor at first, and at most at once.
_FIRST_FEED, _FEED = 1 << 8, 1 << 16
_NOT_NUL = re.compile(rb"[^\x00]")


def _gunzip(data: bytes, max_bytes: int, path: Path) -> bytes:
    """Unpack gzip data (every member, NUL padding between and after them skipped), refusing
    more than ``max_bytes`` unpacked: a gzip bomb is stopped when its output passes the
    limit, not after it has filled memory.

    Linear in the input: it is fed to each member's decompressor from one view, in pieces
    that start at :data:`_FIRST_FEED` bytes and double up to :data:`_FEED`, so what a
    member leaves over (copied by zlib) is never more than its own size and a piece; and
    a run of padding is skipped in one search, not a byte at a time."""
    out = bytearray()
    view = memoryview(data)
    at = 0
    try:
        while True:
            found = _NOT_NUL.search(data, at)
            if found is None:
                break
            at = found.start()
            unpacker = zlib.decompressobj(16 + zlib.MAX_WBITS)
            feed = _FIRST_FEED
            while not unpacker.eof:
                if at >= len(data):
                    raise InputError("the compressed SVG (gzip) ends too soon", path)
                piece = view[at : at + feed]
                at += len(piece)
                feed = min(2 * feed, _FEED)
                chunk = unpacker.decompress(piece, _CHUNK)
                while True:
                    out += chunk
                    if len(out) > max_bytes:
                        raise InputError(
                            f"unpacks to over the limit of {max_bytes} bytes (raise it with --max-bytes)", path
                        )
                    if not unpacker.unconsumed_tail:
                        break
                    chunk = unpacker.decompress(unpacker.unconsumed_tail, _CHUNK)
            at -= len(unpacker.unused_data)  # the next member's start, fed with this one
    except zlib.error as exc:
        raise InputError(f"not valid compressed SVG (gzip): {exc}", path) from None
    return bytes(out)


def parse_svg_bytes(data: bytes, source: str | Path) -> etree._ElementTree:
    """Parse SVG bytes safely; raise :class:`InputError` naming the place on any problem.

    Returns the lxml tree exactly as written (comments, namespaces, ids kept).
    """
    if b"\x00" in data[:4096] and not data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise InputError("not an SVG file (binary data)", source)
    try:
        tree = etree.ElementTree(etree.fromstring(data, _parser()))
    except etree.XMLSyntaxError as exc:
        line, column = exc.position if exc.position else (exc.lineno, None)
        message = (exc.msg or "malformed XML").split(", line ")[0]
        if "Excessive depth" in message:
            message = "elements nest deeper than 256 levels"
        raise InputError(f"malformed XML: {message}", source, line, column) from None
    except ValueError as exc:  # e.g. a str with an encoding declaration
        raise InputError(f"malformed XML: {exc}", source) from None
    docinfo = tree.docinfo
    dtd = docinfo.internalDTD
    if dtd is not None and any(True for _ in dtd.iterentities()):
        name = next(iter(dtd.iterentities())).name
        raise InputError(
            f"XML entities are not allowed (the DOCTYPE declares entity '{name}'); they are never expanded or fetched",
            source,
        )
    for node in tree.iter(etree.Entity):
        raise InputError(
            f"XML entity reference '{node.text}' is not allowed; entities are never expanded",
            source,
            node.sourceline,
        )
    root = tree.getroot()
    if etree.QName(root).localname != "svg" or etree.QName(root).namespace not in (SVG_NS, None):
        raise InputError(
            f"not an SVG file (the root element is <{etree.QName(root).localname}>)",
            source,
            root.sourceline,
        )
    return tree


def parse_json(text: str | bytes) -> Any:
    """JSON from outside (a report left in an output folder, a studio page's message),
    parsed as JSON says: ``NaN`` and ``Infinity``, which Python's reader takes, are refused
    with ``ValueError``, as is anything else not JSON; ``RecursionError`` when it nests too
    deep for the reader."""
    return json.loads(text, parse_constant=_not_json)


def _not_json(name: str) -> float:
    raise ValueError(f"{name} is not JSON")
