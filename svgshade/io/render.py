"""Rasterise SVG with resvg (a maintained Rust renderer from PyPI), for previews and tests.

resvg runs in a child process, never in ours: a hostile drawing can make it panic (a
``PanicException`` that is no ``Exception``), abort the process, or compute for ever (a
filter with ``numOctaves="1e9"``, which also ignores SIGTERM). The child has a memory
limit (:data:`RENDER_MEMORY`) and each render a time limit (:data:`RENDER_SECONDS`); a
child that breaks either, or dies, is killed and replaced, and the render becomes one
:class:`InputError` line. Canvases over :data:`MAX_PIXELS` are refused before rendering.
The child decodes resvg's PNG too, so Pillow's own limits are met there.
"""

from __future__ import annotations

import atexit
import contextlib
import copy
import io
import math
import os
import re
import select
import struct
import subprocess
import sys
import time
from dataclasses import dataclass, field
from typing import IO

import numpy as np
from lxml import etree

from ..errors import InputError
from .namespaces import HREFS

#: Each render may take this long, in seconds.
RENDER_SECONDS = 60.0
#: The renderer's child process may use this much memory (address space), in bytes.
RENDER_MEMORY = 4 * 1024**3
#: A render of more pixels than this is refused (a 8192-wide render of a very tall
#: drawing would need gigabytes).
MAX_PIXELS = 64_000_000
#: Turbulence octaves a render computes at most. Octave k adds noise of amplitude 2^-k, so
#: past 24 (below float32's precision, let alone 8-bit colour) nothing can change: resvg
#: draws 24 to 40 octaves alike, pixel for pixel. But it computes every octave asked for, so
#: ``numOctaves="1e9"`` would hold a render for its whole time limit (and from about 60 its
#: lattice arithmetic overflows into other pictures). SVG itself sets no maximum.
MAX_OCTAVES = 24


def render(document: etree._ElementTree | bytes, width: int, source: str | None = None) -> np.ndarray:
    """Render an SVG tree (or its bytes) ``width`` pixels wide; returns RGBA uint8 (h, w, 4).

    The drawing's root size decides the aspect ratio. Pass only trees or bytes
    that went through :mod:`svgshade.io.safexml`. References outside the document
    (images, CSS imports) are dropped first: a render never reads another file.
    ``source`` names the drawing in errors.
    """
    if isinstance(document, bytes):
        document = etree.ElementTree(etree.fromstring(document))
    data = etree.tostring(_renderable(document))
    return RENDERER.render(data, width, source)


@dataclass
class Renderer:
    """The child process resvg runs in (``python -m svgshade.io.render``), started on first use
    and replaced when it fails. A plain subprocess, not multiprocessing: that would re-run
    the caller's main script in the child, and a user's script needs no ``__main__`` guard.

    Messages are framed: the parent sends the width and the SVG's length and bytes; the
    child answers a status byte (``0`` pixels, ``1`` an error message) and a payload.
    """

    seconds: float = RENDER_SECONDS
    memory: int = RENDER_MEMORY
    _child: subprocess.Popen[bytes] | None = field(default=None, repr=False)
    _stops_at_exit: bool = field(default=False, repr=False)

    def render(self, data: bytes, width: int, source: str | None = None) -> np.ndarray:
        child = self._started()
        assert child.stdin is not None
        assert child.stdout is not None
        deadline = time.monotonic() + self.seconds
        try:
            child.stdin.write(_HEADER.pack(width, len(data)) + data)
            child.stdin.flush()
            status = _read(child.stdout, 1, deadline)
            (length,) = _LENGTH.unpack(_read(child.stdout, _LENGTH.size, deadline))
            payload = _read(child.stdout, length, deadline)
        except TimeoutError:
            self.stop()
            raise InputError(f"cannot render: resvg took over {self.seconds:g} s", source) from None
        except (EOFError, OSError):
            self.stop()
            raise InputError("cannot render: resvg stopped (it crashed or ran out of memory)", source) from None
        if status != b"\x00":
            raise InputError(f"cannot render: {payload.decode('utf-8', 'replace')}", source)
        height, width = _SHAPE.unpack(payload[: _SHAPE.size])
        return np.frombuffer(payload[_SHAPE.size :], dtype=np.uint8).reshape(height, width, 4)

    def _started(self) -> subprocess.Popen[bytes]:
        if self._child is None or self._child.poll() is not None:
            self.stop()
            if not self._stops_at_exit:
                atexit.register(self.stop)  # SIGTERM and Ctrl-C end svgshade through here too
                self._stops_at_exit = True
            self._child = subprocess.Popen(
                [sys.executable, "-m", "svgshade.io.render", str(self.memory)],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,  # a panic's own message: the error line says what happened
            )
        return self._child

    def stop(self) -> None:
        """Kill the child (SIGKILL: a hung filter ignores SIGTERM)."""
        if self._child is not None:
            if self._child.poll() is None:
                self._child.kill()
            self._child.wait(5)
            for stream in (self._child.stdin, self._child.stdout):
                if stream is not None:
                    stream.close()
        self._child = None


_HEADER = struct.Struct("<IQ")  # width, SVG length
_LENGTH = struct.Struct("<Q")
_SHAPE = struct.Struct("<II")  # height, width


def _read(stream: IO[bytes], count: int, deadline: float) -> bytes:
    """Exactly ``count`` bytes from the child, by ``deadline`` (TimeoutError) or EOFError."""
    chunks, wanted = [], count
    fd = stream.fileno()
    while wanted:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            raise TimeoutError
        chunk = os.read(fd, min(wanted, 1 << 20))
        if not chunk:
            raise EOFError
        chunks.append(chunk)
        wanted -= len(chunk)
    return b"".join(chunks)


#: The one renderer of this process.
RENDERER = Renderer()


def _serve(memory: int) -> None:  # pragma: no cover - runs in the child
    """The child: render what arrives on stdin until it closes."""
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    _die_with_parent()
    source, sink = sys.stdin.buffer, sys.stdout.buffer
    while True:
        header = source.read(_HEADER.size)
        if len(header) < _HEADER.size:
            return
        width, length = _HEADER.unpack(header)
        data = source.read(length)
        try:
            pixels, height, width = _rendered(data, width)
            payload, status = _SHAPE.pack(height, width) + pixels, b"\x00"
        except BaseException as exc:  # resvg's PanicException is no Exception
            payload, status = _said(exc).encode(), b"\x01"
        sink.write(status + _LENGTH.pack(len(payload)) + payload)
        sink.flush()


class _TooLargeError(ValueError):
    """A render refused before it is made: it would have too many pixels."""


def _die_with_parent() -> None:  # pragma: no cover - runs in the child
    """On Linux, ask the kernel to kill this child when its parent dies: a render stuck in
    resvg (which holds the interpreter) would otherwise outlive a svgshade killed with
    SIGKILL. Best effort: some sandboxes (gVisor) ignore it. A parent that ends any other
    way (SIGTERM and Ctrl-C included) kills the child itself, at exit."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes
    import signal

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG = 1


def _said(exc: BaseException) -> str:
    if isinstance(exc, _TooLargeError):
        return str(exc)
    if isinstance(exc, MemoryError):
        return "resvg ran out of memory"
    text = str(exc).strip().splitlines()
    return f"resvg failed: {text[0] if text else type(exc).__name__}"


def _rendered(data: bytes, width: int) -> tuple[bytes, int, int]:  # pragma: no cover - runs in the child
    import resvg
    from PIL import Image

    options = resvg.usvg.Options.default()
    # resvg sizes mm documents wrongly unless dpi is 96 (library-notes.md).
    options.dpi = 96.0
    tree = resvg.usvg.Tree.from_str(data.decode("utf-8"), options)
    w0, h0 = tree.int_size()
    scale = width / w0
    height = max(1, round(h0 * scale))
    if width * height > MAX_PIXELS or not math.isfinite(scale):
        pixels = f"{width} x {height} pixels, over {MAX_PIXELS:,}"
        raise _TooLargeError(f"the render would be {pixels}; use a smaller --width")
    # resvg's transform is row-major (a, b, c, d, e, f) = [[a, b, c], [d, e, f]].
    png = resvg.render(tree, (scale, 0.0, 0.0, 0.0, scale, 0.0), bg_size=(width, height))
    image = Image.open(io.BytesIO(bytes(png))).convert("RGBA")
    return image.tobytes(), image.height, image.width


def _renderable(document: etree._ElementTree) -> etree._ElementTree:
    """A copy to render: every reference to something outside the document removed, and
    turbulence octaves clamped to :data:`MAX_OCTAVES`."""
    tree = copy.deepcopy(document)
    for element in tree.getroot().iter(etree.Element):
        if etree.QName(element).localname == "feTurbulence" and _octaves(element.get("numOctaves")) > MAX_OCTAVES:
            element.set("numOctaves", str(MAX_OCTAVES))
        for name in HREFS:
            value = (element.get(name) or "").strip()
            if value and not value.startswith(("#", "data:")):
                del element.attrib[name]
        if etree.QName(element).localname == "style" and element.text:
            element.text = re.sub(r"@import[^;]*;?", "", element.text)
        style = element.get("style")
        if style and "url(" in style:
            element.set("style", re.sub(r"url\(\s*['\"]?(?!#)[^)]*\)", "none", style))
    return tree


def _octaves(value: str | None) -> float:
    """``numOctaves`` as a number (0 where it is not one: resvg then takes the default, 1)."""
    try:
        return float(value) if value is not None else 0.0
    except ValueError:
        return 0.0


if __name__ == "__main__":  # the renderer's child process (see Renderer)
    _serve(int(sys.argv[1]))
