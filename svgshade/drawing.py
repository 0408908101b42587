"""The data model every step shares: a :class:`Drawing` of flattened :class:`Shape` s.

All coordinates are the SVG's root user units (the viewBox numbers an Inkscape
user reads in the XML editor), y down. Curves are flattened to polylines
within ``Drawing.tolerance`` of the true curve.
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass, field
from enum import StrEnum
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import shapely
from lxml import etree
from shapely.geometry.base import BaseGeometry

from .layers import same_label

if TYPE_CHECKING:  # the modules that fill the caches import this one
    from .areas import InkKey, InkMap
    from .correspond import FrameAreas
    from .fills import FillIndex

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
    shape (:mod:`svgshade.clips`): for each, the rings of its children, root user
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


@dataclass(eq=False)
class DerivedGeometry:
    """What is derived from one drawing and kept for the next question about it.

    The one mutable part of a :class:`Drawing`, owned by it and filled on first
    use: ``inkmaps`` by :meth:`svgshade.areas.InkMap.of` (one per choice of
    bounding layers), ``fills`` by :meth:`svgshade.fills.FillIndex.of` (one per
    invisible-lines layer), ``frame_areas`` by :meth:`svgshade.correspond.FrameAreas.of`
    (one per choice of bounding layers). All depend only on the drawing, never on a light.
    """

    inkmaps: dict[InkKey, InkMap] = field(default_factory=dict)
    fills: dict[str, FillIndex] = field(default_factory=dict)
    frame_areas: dict[InkKey, FrameAreas] = field(default_factory=dict)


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
    derived: DerivedGeometry = field(default_factory=DerivedGeometry, repr=False, compare=False)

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
        return any(same_label(label, name) for label in self.layer_labels)

    def portable(self) -> PortableDrawing:
        """The drawing as it is now, without its document: small, and cheap to send to
        another process (a sweep's worker), where :meth:`PortableDrawing.drawing` puts it
        back."""
        shading = DerivedGeometry(inkmaps=dict(self.derived.inkmaps), fills=dict(self.derived.fills))
        fields = (self.source, self.viewbox, self.tolerance, self.shapes, self.layer_labels, self.marks, shading)
        return PortableDrawing(pickle.dumps(fields, protocol=pickle.HIGHEST_PROTOCOL))


@dataclass(frozen=True)
class PortableDrawing:
    """A :class:`Drawing` without the document it was read from, pickled: its flattened
    shapes and the ink maps and fill indexes found on it so far (what shading asks for; not
    the areas that tracking matches frames by, nor anything to do with the light).

    A sweep sends its workers every frame as tracking left it, with the frame's bytes for the
    document (:mod:`svgshade.variations`). Flattening a frame and finding its areas costs a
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
