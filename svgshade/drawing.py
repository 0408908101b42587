"""The data model every step shares: a :class:`Drawing` of flattened :class:`Shape` s.

All coordinates are the SVG's root user units (the viewBox numbers an Inkscape
user reads in the XML editor), y down. Curves are flattened to polylines
within ``Drawing.tolerance`` of the true curve.
"""

from __future__ import annotations

import pickle
from collections.abc import Hashable
from dataclasses import dataclass, field
from enum import StrEnum
from functools import cached_property
from pathlib import Path
from typing import TypeVar, cast

import numpy as np
import shapely
from lxml import etree
from shapely.geometry.base import BaseGeometry

from .labels import same_label

#: What a :class:`Derived` keeps: an ink map, a fill index, a frame's areas.
Kept = TypeVar("Kept")

#: A point of the drawing: (x, y) in root user units.
Point = tuple[float, float]


@dataclass(frozen=True, eq=False)
class Shape:
    """One rendered SVG element (path, rect, circle, ... or a ``<use>`` clone), flattened.

    ``subpaths`` are ``(n, 2)`` float arrays in root user units; ``closed[i]``
    says whether subpath ``i`` ended with a close command. ``fill`` and
    ``stroke`` are normalised paints (``'#rrggbb'``, ``'url(#id)'``) or ``None``;
    ``fill_alpha`` and ``stroke_alpha`` (0..1) are their effective opacity, the
    element's (and its groups') ``opacity`` included: below 1 a paint is translucent.
    ``dashes`` is the stroke's dash pattern in user units (empty: solid), starting
    ``dash_offset`` into it. ``clips`` are the clip paths and masks that apply to the
    shape (:mod:`svgshade.io.clips`): for each, the rings of its children, root user
    units; the shape paints only inside all of them.
    ``layer`` is the chain of enclosing Inkscape layer labels, outermost first; ``groups``
    the ids of the enclosing groups that have one, outermost first.
    """

    tag: str
    element_id: str | None
    line: int | None
    layer: tuple[str, ...]
    hidden: bool
    fill: str | None
    stroke: str | None
    stroke_width: float
    linecap: str
    linejoin: str
    miterlimit: float
    subpaths: tuple[np.ndarray, ...]
    closed: tuple[bool, ...]
    fill_alpha: float = 1.0
    stroke_alpha: float = 1.0
    dashes: tuple[float, ...] = ()
    dash_offset: float = 0.0
    clips: tuple[tuple[tuple[np.ndarray, ...], ...], ...] = ()
    groups: tuple[str, ...] = ()

    @property
    def segment_count(self) -> int:
        return sum(max(len(p) - 1, 0) + (1 if c else 0) for p, c in zip(self.subpaths, self.closed, strict=True))

    def in_layer(self, name: str) -> bool:
        """True when any enclosing layer is labelled ``name`` (case-insensitive)."""
        return any(same_label(label, name) for label in self.layer)

    def describe(self) -> str:
        what = f"<{self.tag}>" + (f" id '{self.element_id}'" if self.element_id else "")
        return what + (f" (line {self.line})" if self.line else "")


class MarkKind(StrEnum):
    """What a mark drawn in the ``svgshade`` layer stands for."""

    SEED = "seed"  # a circle: a click at its centre
    DRAG = "drag"  # a line: a shadow drag from its start to its end


@dataclass(frozen=True)
class Mark:
    """A click drawn in the drawing's ``svgshade`` layer: a seed (one point) or a shadow
    drag (two points, start and end), in root user units."""

    kind: MarkKind
    name: str
    points: tuple[tuple[float, float], ...]
    line: int | None = None


class Derived:
    """What is derived from one drawing and kept for the next question about it.

    The one mutable part of a :class:`Drawing`, owned by it and filled on first use by the
    classes that derive things from a drawing, each under its own type and key: an ink map
    per choice of bounding ink (:meth:`svgshade.geometry.areas.InkMap.of`), a fill index per
    invisible-lines layer (:meth:`svgshade.geometry.fills.FillIndex.of`), a frame's areas
    (:meth:`svgshade.animation.correspond.FrameAreas.of`). All depend only on the drawing,
    never on a light. The store names none of their types, so the data model imports
    nothing above it.
    """

    def __init__(self) -> None:
        self._kept: dict[tuple[type, Hashable], object] = {}
        self._portable: set[tuple[type, Hashable]] = set()

    def get(self, kind: type[Kept], key: Hashable) -> Kept | None:
        """What was kept of ``kind`` under ``key``, or ``None``."""
        return cast("Kept | None", self._kept.get((kind, key)))

    def keep(self, kind: type[Kept], key: Hashable, value: Kept, *, portable: bool = True) -> Kept:
        """Keep ``value`` of ``kind`` under ``key``; ``portable`` ones travel with
        :meth:`Drawing.portable` (what shading asks for), the rest stay in this process."""
        self._kept[(kind, key)] = value
        if portable:
            self._portable.add((kind, key))
        return value

    def forget(self, kind: type) -> None:
        """Forget everything kept of ``kind`` (a benchmark builds it again)."""
        for found in [k for k in self._kept if k[0] is kind]:
            del self._kept[found]
            self._portable.discard(found)

    def portable(self) -> Derived:
        """A copy of what is portable, as it is now."""
        copy = Derived()
        copy._kept = {k: v for k, v in self._kept.items() if k in self._portable}
        copy._portable = set(copy._kept)
        return copy


@dataclass(frozen=True, eq=False)
class Drawing:
    """A parsed SVG: the untouched document for writing back, and its flattened shapes.

    ``viewbox`` is (x, y, width, height) in user units. ``tolerance`` is the
    flattening tolerance in user units, derived from the drawing's size so
    that everything downstream is scale invariant.
    """

    source: Path | None
    document: etree._ElementTree
    viewbox: tuple[float, float, float, float]
    tolerance: float
    shapes: tuple[Shape, ...]
    layer_labels: tuple[str, ...]
    marks: tuple[Mark, ...] = ()
    derived: Derived = field(default_factory=Derived, repr=False, compare=False)

    @cached_property
    def segment_count(self) -> int:
        """How many straight stroke segments the flattened drawing has."""
        return sum(s.segment_count for s in self.shapes)

    @cached_property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of every shape's points, or the viewBox when empty."""
        pts = [p for s in self.shapes for p in s.subpaths if len(p)]
        if not pts:
            x, y, w, h = self.viewbox
            return (x, y, x + w, y + h)
        allp = np.concatenate(pts)
        return (*allp.min(axis=0), *allp.max(axis=0))

    @cached_property
    def picture(self) -> BaseGeometry:
        """The viewBox as a rectangle: what the drawing shows."""
        x, y, w, h = self.viewbox
        return shapely.box(x, y, x + w, y + h)

    def shows(self, geometry: BaseGeometry) -> bool:
        """Whether any of ``geometry`` lies in the picture (an area wholly past the viewBox's
        edge has left the picture)."""
        return bool(geometry.intersects(self.picture))

    def has_layer(self, name: str) -> bool:
        """Whether a layer is labelled ``name`` (:func:`~svgshade.labels.same_label`)."""
        return any(same_label(label, name) for label in self.layer_labels)

    def portable(self) -> PortableDrawing:
        """The drawing as it is now, without its document: small, and cheap to send to
        another process (a sweep's worker), where :meth:`PortableDrawing.drawing` puts it
        back."""
        shading = self.derived.portable()
        fields = (self.source, self.viewbox, self.tolerance, self.shapes, self.layer_labels, self.marks, shading)
        return PortableDrawing(pickle.dumps(fields, protocol=pickle.HIGHEST_PROTOCOL))


@dataclass(frozen=True)
class PortableDrawing:
    """A :class:`Drawing` without the document it was read from, pickled: its flattened
    shapes and the ink maps and fill indexes found on it so far (what shading asks for; not
    the areas that tracking matches frames by, nor anything to do with the light).

    A sweep sends its workers every frame as tracking left it, with the frame's bytes for the
    document (:mod:`svgshade.apps.variations`). Flattening a frame and finding its areas costs a
    worker several to tens of times more than unpickling what tracking found.

    Pickled when made, in the thread that made it: tracking goes on filling the ink maps'
    caches (an earlier frame's, too), and an executor's own thread, which sends the tasks,
    must not read them half changed. Bytes are also sent as they are, however many tasks
    (one a light, for a sweep's last frames) carry the same frame.
    """

    pickled: bytes

    def drawing(self, document: etree._ElementTree) -> Drawing:
        """The drawing again, with ``document`` (parsed from the bytes it was flattened from)."""
        source, viewbox, tolerance, shapes, layer_labels, marks, derived = pickle.loads(self.pickled)
        return Drawing(source, document, viewbox, tolerance, shapes, layer_labels, marks, derived)
