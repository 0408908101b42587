"""The data model every step shares: a :class:`Drawing` of flattened :class:`Shape` s.

All coordinates are the SVG's root user units (the viewBox numbers an Inkscape
user reads in the XML editor), y down. Curves are flattened to polylines
within ``Drawing.tolerance`` of the true curve.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property
from pathlib import Path

import numpy as np
import shapely
from lxml import etree
from shapely.geometry.base import BaseGeometry

from .labels import same_label

#: A point of the drawing: (x, y) in root user units.
Point = tuple[float, float]


@dataclass(frozen=True)
class PaintSpace:
    """Where a shape's paint server lies: ``matrix`` (a, b, c, d, e, f, as SVG writes one)
    maps the element's own user space to root user units, and ``box`` (x0, y0, x1, y1) is the
    element's bounding box in its own user space (what ``objectBoundingBox`` units refer to)."""

    matrix: tuple[float, float, float, float, float, float]
    box: tuple[float, float, float, float]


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
    #: For a shape filled with a gradient: where its gradient lies (``None`` otherwise).
    paint_space: PaintSpace | None = None
    #: The shape or a group around it has a ``filter`` (a blur, a glow): its geometry is read
    #: as drawn, unfiltered, so what it paints is not known to its edge.
    filtered: bool = False
    #: What of ``fill_alpha`` and ``stroke_alpha`` the enclosing groups' ``opacity`` gives (a
    #: faded layer's): within such a group its shapes hide one another as if opaque, as a
    #: renderer composites the group before fading it.
    group_alpha: float = 1.0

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


@dataclass(frozen=True, eq=False)
class Drawing:
    """A parsed SVG: the untouched document for writing back, and its flattened shapes.

    A plain value: what is found on a drawing (ink maps, areas, fill indexes) is kept by an
    :class:`~svgshade.geometry.analysis.Analysis` of it, owned by whoever analyses it.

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
