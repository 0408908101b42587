"""Area correspondence for what the paper's test could not carry into a frame.

Every pending shade and shadow of a frame is matched jointly, per choice of bounding layers:
the areas its clicks were in, in the frame before, are matched to this frame's areas
(:func:`svgshade.animation.correspond.match`), and each item is placed by its own kind's rule
(:meth:`~svgshade.animation.tracked.Tracked.matched`). An earlier run's choices are taken first
when the frames and clicks are the same (:mod:`svgshade.animation.remember`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..drawing import Point
from ..geometry.areas import Bounds
from ..light import Light
from .correspond import FrameArea, FrameAreas, Source, frame_shift, match
from .frames import Frame
from .tracked import Claim, Entry, Pair, RunState, Tracked


def match_pending(
    run: RunState, frame: Frame, light: Light, pending: list[Tracked[Any, Any]], claims: list[Claim]
) -> dict[Tracked[Any, Any], Entry]:
    """Each pending item's entry in ``frame``: as an earlier run matched it, else matched now."""
    entries: dict[Tracked[Any, Any], Entry] = {}
    if run.remembered is not None:
        for item in pending:
            entry = item.remembered(run, frame, light)
            if entry is not None:
                entries[item] = entry
        pending = [item for item in pending if item not in entries]
    groups: dict[Bounds, list[Tracked[Any, Any]]] = {}
    for item in pending:
        groups.setdefault(run.job.bounds(item.spec.layers), []).append(item)
    for key, items in groups.items():
        entries |= _match_group(run, frame, light, items, [c for c in claims if run.job.bounds(c.layers) == key])
    return entries


@dataclass
class _Sources:
    """The areas of the frame before that pending items were in, each once, with its own
    motion from the frame before that (when both are known)."""

    before: FrameAreas
    older: FrameAreas | None
    found: dict[FrameArea, Source] = field(default_factory=dict)

    def at(self, point: Point, earlier: Point | None) -> FrameArea | None:
        area = self.before.at(point)
        if area is not None and area not in self.found:
            was = self.older.at(earlier) if self.older is not None and earlier is not None else None
            motion = None if was is None else (area.centroid[0] - was.centroid[0], area.centroid[1] - was.centroid[1])
            self.found[area] = Source(area, motion)
        return area


def _match_group(
    run: RunState, frame: Frame, light: Light, items: list[Tracked[Any, Any]], claims: list[Claim]
) -> dict[Tracked[Any, Any], Entry]:
    """:func:`match_pending` for items of one choice of bounding layers. An area the
    paper's test carried another area's item into (``claims``) is taken."""
    previous = run.previous_frame
    assert previous is not None
    key = run.job.bounds(items[0].layers)

    before, after = previous.areas(key), frame.areas(key)
    sources = _Sources(before, run.frame_before.areas(key) if run.frame_before is not None else None)
    wanted = [(item, [sources.at(now, then) for now, then in item.clicks_before()]) for item in items]
    taken: dict[FrameArea, FrameArea] = {}
    for claim in claims:
        target, source = after.at(claim.target), before.at(claim.source)
        if target is not None and source is not None:
            taken.setdefault(target, source)
    found = match(list(sources.found.values()), after, frame_shift(before, after), taken)
    by_source = {s.area: m for s, m in zip(sources.found.values(), found, strict=True)}
    entries: dict[Tracked[Any, Any], Entry] = {}
    for item, areas in wanted:
        pairs: list[Pair | None] = [(a, by_source[a]) if a is not None else None for a in areas]
        entries[item] = item.matched(run, frame, light, pairs)
    return entries
