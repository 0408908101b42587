"""The data model every step shares: a :class:`Drawing` of flattened :class:`Shape` s.

All coordinates are the SVG's root user units (the viewBox numbers an Inkscape
user reads in the XML editor), y down. Curves are flattened to polylines
within ``Drawing.tolerance`` of the true curve.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from lxml import etree


@dataclass(frozen=True, eq=False)
class Shape:
    """One rendered SVG element (path, rect, circle, ... or a ``<use>`` clone), flattened.

    ``subpaths`` are ``(n, 2)`` float arrays in root user units; ``closed[i]``
    says whether subpath ``i`` ended with a close command. ``fill`` and
    ``stroke`` are normalised paints (``'#rrggbb'``, ``'url(#id)'``) or ``None``.
    ``layer`` is the chain of enclosing Inkscape layer labels, outermost first.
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

    @property
    def segment_count(self) -> int:
        return sum(max(len(p) - 1, 0) + (1 if c else 0) for p, c in zip(self.subpaths, self.closed))

    def in_layer(self, name: str) -> bool:
        """True when any enclosing layer is labelled ``name`` (case-insensitive)."""
        name = name.casefold()
        return any(label.casefold() == name for label in self.layer)

    def describe(self) -> str:
        what = f"<{self.tag}>" + (f" id '{self.element_id}'" if self.element_id else "")
        return what + (f" (line {self.line})" if self.line else "")


@dataclass(frozen=True)
class Mark:
    """A click drawn in the drawing's ``svgshade`` layer: a seed (a circle's centre) or a
    shadow drag (a line, from its start to its end), in root user units."""

    kind: str  # "seed" or "drag"
    name: str
    points: tuple[tuple[float, float], ...]
    line: int | None = None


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
    # Geometry caches (ink maps per choice of bounding layers); not part of the value.
    cache: dict[Any, Any] = field(default_factory=dict, repr=False, compare=False)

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

    def has_layer(self, name: str) -> bool:
        return any(label.casefold() == name.casefold() for label in self.layer_labels)
