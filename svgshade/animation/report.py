"""``report.json``: what a job run made of every shade and shadow in every frame.

The one place its schema lives: :func:`svgshade.animation.animate.run_job` writes it, the
previews read it back (to mark frames that lost a shade). Seeds and drags in
it are in the frames' root user units and can be pasted back into the job.

```json
{"job": "job.yaml",
 "tracking": "{\"close_gaps\":0.0,\"invisible_layer\":\"invisible\",\"layers\":{\"ball\":[]}}",
 "frames": [{"frame": 1, "source": "frames/ball_01.svg", "digest": "9f86d0...", "output": "out/ball_01.svg",
             "shades": [{"name": "ball", "status": "seeded", "seed": [100, 75],
                         "method": null, "confidence": null,
                         "similarity": null, "points": 40, "fraction": 0.18, "lines": 1}],
             "shadows": [{"name": "chin", "status": "propagated", "drag": [[1, 2], [3, 4]],
                          "method": "paper", "confidence": 0.83,
                          "similarity": 0.01, "points": 12}]}]}
```

A carried shade or shadow says which ``method`` carried it: ``"paper"`` (section 5's width
test) or ``"matched"`` (area correspondence, :mod:`svgshade.animation.correspond`), and its
``confidence`` in [0, 1]; below the job's ``review_below`` its status is ``uncertain``.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..drawing import Point
from ..errors import InputError
from ..io.files import read_regular
from ..io.safexml import parse_json

REPORT_NAME = "report.json"
#: A report is a few hundred bytes a frame; one larger than this is not one svgshade wrote.
MAX_REPORT_BYTES = 64 * 1024 * 1024


class Status(StrEnum):
    """What became of one shade or shadow in one frame."""

    SEEDED = "seeded"  # built from a click (or drag) given for this frame
    PROPAGATED = "propagated"  # carried over from the frame before (section 5)
    UNCERTAIN = "uncertain"  # carried over with a confidence below the job's review_below: check it
    LOST = "lost"  # not carried over; lost until a later click restarts it
    EMPTY = "empty"  # built, but nothing to shade: the light faces the area, or it is too thin


class Method(StrEnum):
    """How a shade or shadow was carried over from the frame before."""

    PAPER = "paper"  # section 5: a candidate whose width profile matched (Eqs. 6-8)
    MATCHED = "matched"  # area correspondence, where the paper's test rejected every candidate


class Review(StrEnum):
    """What a frame asks of the person checking it: nothing, a look, or a new click."""

    OK = "ok"
    CHECK = "check"  # a shade or shadow is uncertain
    LOST = "lost"  # a shade or shadow is lost


@dataclass(frozen=True)
class Row:
    """One shade's or shadow's outcome in one frame. ``click`` is the seed (one point) of a
    shade, then the clicks in a union's further areas (``"joined"`` in the JSON), or the drag
    (start, end) of a shadow; ``None`` when lost."""

    name: str
    status: Status
    click: tuple[Point, ...] | None = None
    similarity: float | None = None
    points: int = 0
    fraction: float | None = None  # the share of the area in shade (shades only)
    lines: int | None = None  # how many shade lines make it (shades only)
    method: Method | None = None  # how it was carried over; None when seeded or lost
    confidence: float | None = None  # in [0, 1], for carried ones

    def as_json(self, key: str) -> dict[str, Any]:
        if self.click is None:
            click: Any = None
        elif key == "seed":
            click = list(self.click[0])
        else:
            click = [list(p) for p in self.click]
        row: dict[str, Any] = {
            "name": self.name,
            "status": str(self.status),
            key: click,
            "method": None if self.method is None else str(self.method),
            "confidence": self.confidence,
            "similarity": self.similarity,
            "points": self.points,
        }
        if key == "seed":  # shades: their share of the area and their lines
            row |= {"fraction": self.fraction, "lines": self.lines}
            if self.click is not None and len(self.click) > 1:
                row["joined"] = [list(p) for p in self.click[1:]]
        return row

    @classmethod
    def from_json(cls, data: dict[str, Any], key: str) -> Row:
        raw = data.get(key)
        click = None if raw is None else ((tuple(raw),) if key == "seed" else tuple(tuple(p) for p in raw))
        if click is not None and key == "seed":
            click += tuple(tuple(p) for p in data.get("joined") or ())
        return cls(
            str(data["name"]),
            Status(data["status"]),
            click,
            data.get("similarity"),
            int(data.get("points", 0)),
            data.get("fraction"),
            data.get("lines"),
            None if data.get("method") is None else Method(data["method"]),
            data.get("confidence"),
        )


@dataclass(frozen=True)
class FrameReport:
    """One frame: its number, its source (``file.svg`` or ``file.svg#layer label``) and
    output, relative to the job file, and a row per shade and shadow. ``digest`` is the
    SHA-256 of the source file's bytes as they were read (the whole document's, for layer
    frames): a later run reuses this tracking only for the same drawings."""

    frame: int
    source: str
    output: str
    shades: tuple[Row, ...]
    shadows: tuple[Row, ...]
    digest: str = ""

    @property
    def review(self) -> Review:
        """LOST when any shade or shadow was lost in this frame, else CHECK when any is
        uncertain, else OK."""
        return review_of(self.shades + self.shadows)


def review_of(rows: Sequence[Row]) -> Review:
    """What a frame with these rows asks for (see :class:`Review`)."""
    statuses = {row.status for row in rows}
    if Status.LOST in statuses:
        return Review.LOST
    return Review.CHECK if Status.UNCERTAIN in statuses else Review.OK


@dataclass(frozen=True)
class Report:
    """A run's report: the job file (relative to itself) and its frames in order."""

    job: str
    frames: tuple[FrameReport, ...]
    #: What, besides the frames and clicks, decided where the shades were tracked: the
    #: bounding layers of each name, the gap size, the invisible-lines layer. A relight
    #: reuses the tracking only when these are the same.
    tracking: str = ""

    def to_json(self) -> bytes:
        data = {
            "job": self.job,
            "tracking": self.tracking,
            "frames": [
                {
                    "frame": f.frame,
                    "source": f.source,
                    "digest": f.digest,
                    "output": f.output,
                    "shades": [row.as_json("seed") for row in f.shades],
                    "shadows": [row.as_json("drag") for row in f.shadows],
                }
                for f in self.frames
            ],
        }
        return (json.dumps(data, indent=2) + "\n").encode()

    @classmethod
    def from_json(cls, text: bytes | str, source: Path) -> Report:
        """Parse a report; raise :class:`InputError` naming ``source`` when it is not one.

        A report in an output folder is input from whoever wrote there: it is validated as
        strictly as a job file (:class:`_ReportSpec`: every type, every range, no NaN, no
        nesting a report never has) before anything of it is used."""
        try:
            data = parse_json(text)
            _ReportSpec.model_validate(data)
        except RecursionError:
            raise InputError("cannot read this report: it nests deeper than a report ever does", source) from None
        except ValidationError as exc:
            first = exc.errors()[0]
            place = ".".join(str(p) for p in first["loc"])
            raise InputError(f"cannot read this report: {place}: {first['msg']}", source) from None
        except ValueError as exc:
            raise InputError(f"cannot read this report: {exc}", source) from None
        try:
            frames = tuple(
                FrameReport(
                    frame=int(f["frame"]),
                    source=str(f["source"]),
                    output=str(f["output"]),
                    shades=tuple(Row.from_json(r, "seed") for r in f.get("shades", [])),
                    shadows=tuple(Row.from_json(r, "drag") for r in f.get("shadows", [])),
                    digest=str(f.get("digest", "")),  # reports before it: no reuse
                )
                for f in data["frames"]
            )
            return cls(str(data.get("job", "")), frames, str(data.get("tracking", "")))
        except (ValueError, KeyError, TypeError, AttributeError):
            raise InputError("cannot read this report", source) from None


_Finite = Annotated[float, Field(allow_inf_nan=False)]
_Share = Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)]
_XY = Annotated[list[_Finite], Field(min_length=2, max_length=2)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class _RowSpec(_Strict):
    name: str
    status: Annotated[Status, Field(strict=False)]  # from its JSON string
    seed: _XY | None = None
    joined: list[_XY] | None = None
    drag: Annotated[list[_XY], Field(min_length=2, max_length=2)] | None = None
    method: Annotated[Method, Field(strict=False)] | None = None
    confidence: _Share | None = None
    similarity: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    points: Annotated[int, Field(ge=0)] = 0
    fraction: _Share | None = None
    lines: Annotated[int, Field(ge=0)] | None = None


class _FrameSpec(_Strict):
    frame: Annotated[int, Field(ge=1)]
    source: str
    digest: str = ""
    output: str
    shades: list[_RowSpec] = []
    shadows: list[_RowSpec] = []


class _ReportSpec(_Strict):
    """What :meth:`Report.to_json` writes, and all a report read back may hold."""

    job: str = ""
    tracking: str = ""
    frames: list[_FrameSpec]


def read_report(path: Path) -> Report:
    """The report at ``path``."""
    return Report.from_json(read_regular(path, MAX_REPORT_BYTES, "report"), path)
