"""What has been found on one drawing: an explicit context, owned by whoever analyses it.

A :class:`~svgshade.drawing.Drawing` is a plain value: the parsed shapes and the document.
What is derived from it and worth keeping for the next question (an ink map per choice of
bounding ink, with the areas found on it; a fill index per invisible-lines layer) lives
in an :class:`Analysis`, held by whoever asks those questions: a job's frame
(:attr:`svgshade.animation.frames.Frame.analysis`), a sweep worker's frames, the studio's
session. Nothing here depends on a light.

The functions that find areas and build shades take either: a drawing is analysed for that
one call, an analysis is asked again (``build_shade(analysis, ...)`` twice finds the area
once).

An analysis crosses processes as a :class:`PortableAnalysis`: the flattened shapes and
the ink maps and fill indexes found so far, without the document (a sweep's worker parses
the frame's bytes it is sent anyway).
"""

from __future__ import annotations

import pickle
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from ..drawing import Drawing, Mark, Shape
from ..errors import InputError
from ..io.layers import DEFAULT_INVISIBLE_LAYER
from .areas import ALL_INK, Bounds, InkMap
from .fills import FillIndex


class Analysis:
    """One drawing and what has been found on it so far: its ink maps, by the
    :class:`~svgshade.geometry.areas.Bounds` that bound their areas (each keeps the areas
    found on it), and its fill indexes, by invisible-lines layer (casefolded).

    Filled on first use and never emptied: the drawing does not change.
    """

    def __init__(
        self,
        drawing: Drawing,
        inkmaps: dict[Bounds, InkMap] | None = None,
        fills: dict[str, FillIndex] | None = None,
    ) -> None:
        self.drawing = drawing
        self._inkmaps: dict[Bounds, InkMap] = {} if inkmaps is None else inkmaps
        self._fills: dict[str, FillIndex] = {} if fills is None else fills

    @staticmethod
    def of(subject: Drawing | Analysis) -> Analysis:
        """``subject`` if it is an analysis; a new one of it if it is a drawing."""
        return subject if isinstance(subject, Analysis) else Analysis(subject)

    def inkmap(self, bounds: Bounds = ALL_INK) -> InkMap:
        """The ink map bounded by ``bounds``, built the first time it is asked for. Raises
        :class:`InputError` naming the drawing's file for a layer it lacks, a gap size that
        is not one, or a shape that cannot be drawn."""
        found = self._inkmaps.get(bounds)
        if found is not None:
            return found
        bounds.check(self.drawing)
        try:
            built = InkMap.build(self.drawing, bounds)
        except InputError as exc:
            if exc.source is not None:
                raise
            raise InputError(exc.message, self.drawing.source, exc.line, exc.column) from None
        self._inkmaps[bounds] = built
        return built

    def left_out(self) -> list[str]:
        """One warning line for each shape the ink maps built so far had to leave out (GEOS
        failed on it, repairs and all): ``FILE: <shape> (line N): why; it is left out``, each
        once."""
        name = str(self.drawing.source) if self.drawing.source is not None else "the drawing"
        lines = {
            f"{name}: {why}; it is left out, as if not drawn": None
            for inkmap in self._inkmaps.values()
            for why in inkmap.left_out
        }
        return list(lines)

    def fills(self, invisible_layer: str = DEFAULT_INVISIBLE_LAYER) -> FillIndex:
        """The index of the visible fills of every layer (the invisible lines' aside)."""
        key = invisible_layer.casefold()
        found = self._fills.get(key)
        if found is None:
            found = self._fills[key] = FillIndex.build(self.inkmap(Bounds.of(None, invisible_layer)).painted)
        return found

    def paint_at(self, point: Sequence[float], invisible_layer: str = DEFAULT_INVISIBLE_LAYER) -> str | None:
        """The fill of the topmost visible filled shape at ``point`` (x, y), or ``None``."""
        return self.fills(invisible_layer).paint_at(point)

    def forget_inkmaps(self) -> None:
        """Forget every ink map (and with them the fill indexes): a benchmark builds them again."""
        self._inkmaps.clear()
        self._fills.clear()

    def portable(self) -> PortableAnalysis:
        """This analysis as it is now, without the drawing's document: small, and cheap to
        send to another process (a sweep's worker), where :meth:`PortableAnalysis.analysis`
        puts it back."""
        d = self.drawing
        sent = _Sent(d.source, d.viewbox, d.tolerance, d.shapes, d.layer_labels, d.marks, self._inkmaps, self._fills)
        return PortableAnalysis(pickle.dumps(sent, protocol=pickle.HIGHEST_PROTOCOL))


@dataclass(frozen=True)
class _Sent:
    """What a :class:`PortableAnalysis` holds: a drawing's fields but its document, and the
    analysis's ink maps and fill indexes."""

    source: Path | None
    viewbox: tuple[float, float, float, float]
    tolerance: float
    shapes: tuple[Shape, ...]
    layer_labels: tuple[str, ...]
    marks: tuple[Mark, ...]
    inkmaps: dict[Bounds, InkMap]
    fills: dict[str, FillIndex]


@dataclass(frozen=True)
class PortableAnalysis:
    """An :class:`Analysis` without the document its drawing was read from, pickled.

    A sweep sends its workers every frame as tracking left it, with the frame's bytes for the
    document (:mod:`svgshade.apps.variations`). Flattening a frame and finding its areas costs a
    worker several to tens of times more than unpickling what tracking found.

    Pickled when made, in the thread that made it: tracking goes on filling the ink maps'
    caches (an earlier frame's, too), and an executor's own thread, which sends the tasks,
    must not read them half changed. Bytes are also sent as they are, however many tasks
    (one a light, for a sweep's last frames) carry the same frame.
    """

    pickled: bytes

    def analysis(self, document: etree._ElementTree) -> Analysis:
        """The analysis again, its drawing with ``document`` (parsed from the bytes it was
        flattened from)."""
        s: _Sent = pickle.loads(self.pickled)
        drawing = Drawing(s.source, document, s.viewbox, s.tolerance, s.shapes, s.layer_labels, s.marks)
        return Analysis(drawing, s.inkmaps, s.fills)
