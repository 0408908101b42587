"""What correspondence found in an earlier run of the same job, reused by a relight.

Area correspondence (:mod:`svgshade.animation.match`) does not depend on the light, so a rerun
of the same frames and clicks with only the light changed takes the areas the earlier run
matched, from its ``report.json``, instead of matching again. The paper's test, which does
depend on the light, still runs first.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..clicks import AreaUnion
from ..drawing import Point
from ..errors import InputError
from .frames import Frame
from .job import Job, ShadeJob, ShadowJob
from .report import REPORT_NAME, Method, Report, Status, read_report

Warn = Callable[[str], None]


@dataclass(frozen=True)
class Remembered:
    """What correspondence found in an earlier run of the same job: for (frame, kind, name),
    the click it chose and its confidence. Correspondence does not depend on the light, so a
    rerun with only the light changed takes these instead of matching again; the paper's
    test, which does depend on it, still runs first."""

    clicks: dict[tuple[int, str, str], tuple[tuple[Point, ...], float]] = field(default_factory=dict)

    @classmethod
    def of(
        cls, job: Job, frames: list[Frame], shades: list[ShadeJob], shadows: list[ShadowJob], warn: Warn | None = None
    ) -> Remembered:
        """The earlier run's choices, from ``report.json`` in the output folder, when that run
        had the same frames and the same clicks; else nothing. A report that is not one (a
        stranger's, a damaged one) is never trusted: it is ignored, and ``warn`` says so."""
        report = _earlier_report(job.output / REPORT_NAME, warn)
        if report is None or len(report.frames) != len(frames) or report.tracking != tracking_of(job, shades, shadows):
            return cls()
        base = job.source.parent
        clicks: dict[tuple[str, str, int], object] = {
            ("shade", s.name, n): at for s in shades for n, at in s.clicks.items()
        }
        clicks |= {("shadow", s.name, n): drag for s in shadows for n, drag in s.clicks.items()}
        found: dict[tuple[int, str, str], tuple[tuple[Point, ...], float]] = {}
        for earlier, frame in zip(report.frames, frames, strict=True):
            if earlier.source.split("#")[0] != Path(os.path.relpath(frame.source, base)).as_posix():
                return cls()
            if earlier.digest != frame.digest:
                return cls()  # a frame redrawn: correspondence may match it elsewhere now
            for kind, rows in (("shade", earlier.shades), ("shadow", earlier.shadows)):
                for row in rows:
                    given = clicks.get((kind, row.name, frame.number))
                    if row.status is Status.SEEDED and not _same_click(given, row.click):
                        return cls()  # a click changed: track again
                    if row.method is Method.MATCHED and row.click is not None and row.confidence is not None:
                        found[(frame.number, kind, row.name)] = (row.click, row.confidence)
        stored = set()
        for earlier in report.frames:
            for kind, rows in (("shade", earlier.shades), ("shadow", earlier.shadows)):
                stored |= {(kind, row.name, earlier.frame) for row in rows if row.status is Status.SEEDED}
        return cls(found) if set(clicks) == stored else cls()  # no click added or taken away


def _earlier_report(path: Path, warn: Warn | None) -> Report | None:
    """The report an earlier run left at ``path``, or ``None``: none there, or one that is
    not a report (said through ``warn``)."""
    try:
        return read_report(path) if path.is_file() else None
    except InputError as exc:
        if warn is not None:
            warn(f"{exc}; ignored: the frames are tracked anew")
        return None


def tracking_of(job: Job, shades: Sequence[ShadeJob], shadows: Sequence[ShadowJob]) -> str:
    """What besides frames and clicks decides where shades are tracked, as a short string:
    each name's bounding layers, the gap size and the invisible-lines layer."""
    layers = {s.name: list(s.layers or ()) for s in shades} | {s.name: list(s.layers or ()) for s in shadows}
    settings = {"layers": layers, "close_gaps": job.close_gaps, "invisible_layer": job.invisible_layer}
    return json.dumps(settings, sort_keys=True, separators=(",", ":"))


def _same_click(given: object, stored: tuple[Point, ...] | None) -> bool:
    """Whether a job's click (a point, an area number or a drag) is the one a report stored."""
    if isinstance(given, int | str | AreaUnion):
        return stored is not None  # area:N, area:N+M and id:NAME are placed anew each run: the same click
    if not isinstance(given, tuple) or stored is None:
        return False
    points = [p for p in given if isinstance(p, tuple)] if given and isinstance(given[0], tuple) else [given]
    return len(points) == len(stored) and all(
        abs(float(a[0]) - b[0]) < 1e-9 and abs(float(a[1]) - b[1]) < 1e-9 for a, b in zip(points, stored, strict=True)
    )
