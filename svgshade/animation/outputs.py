"""A job's outputs: where each frame is written, checked before anything is shaded, and
writing them all or none (each frame's SVG, ``report.json`` and, when asked, the previews).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from ..errors import InputError
from ..io.files import OutputBatch, check_output, make_folder, same_file
from ..io.safexml import parse_svg_bytes
from ..paint import Paint
from ..shading.engine import Shade
from ..shading.shadow import Shadow
from .frames import Frame, isolate_frame
from .job import Job
from .preview import preview_files
from .report import REPORT_NAME, FrameReport, Report, Review, review_of
from .shaded import frame_file, layer_frames_file
from .tracked import Entry


@dataclass
class FrameResult:
    """One frame carried: the frame, where it is written, and each shade's and shadow's entry."""

    frame: Frame
    output: Path
    shades: list[Entry]
    shadows: list[Entry]


@dataclass(frozen=True)
class CarriedJob:
    """A job's frames read and every shade and shadow carried through them (nothing written):
    the layer-frames ``document`` (``None`` for frame files), each frame's result, the paint
    of each name, and what was lost or is uncertain."""

    document: etree._ElementTree | None
    frames: list[FrameResult]
    paints: dict[str, Paint]
    lost: list[str]
    uncertain: list[str]
    reused: int = 0  # shades and shadows placed where an earlier run's correspondence put them
    tracking: str = ""  # see svgshade.animation.remember.tracking_of()


#: What a job may write: SVG frames (plain or compressed), and report.json and the
#: previews, whose names are fixed.
FRAME_SUFFIXES = (".svg", ".svgz")


def frame_outputs(job: Job, sources: dict[int, Path]) -> dict[int, Path]:
    """Every frame's output (``sources`` maps frame numbers to the files they are read
    from), checked before anything is shaded or written: named ``*.svg`` (or ``*.svgz``),
    colliding with no other, writing over no input and onto nothing that is not a file
    (:func:`svgshade.io.files.check_output`)."""
    out = job.output
    if job.layers_file is not None:
        target = out / job.layers_file.name
        if same_file(target, job.layers_file):
            raise InputError("the output would overwrite the input frames; choose another output folder", job.source)
        targets = dict.fromkeys(sources, target)
    else:
        targets = _frame_targets(job, sources)
    for number, source in sources.items():
        name = targets[number].name
        if not name.lower().endswith(FRAME_SUFFIXES):
            raise InputError(
                f"frame {number} would be written as '{name}': a job writes only files named *.svg "
                "(or *.svgz), *.png, *.gif and report.json",
                job.source,
            )
        if out.is_dir():
            check_output(targets[number], [source])
    return targets


def _frame_targets(job: Job, sources: dict[int, Path]) -> dict[int, Path]:
    out = job.output
    targets = {number: out / source.name for number, source in sources.items()}
    if len(set(targets.values())) != len(targets):
        raise InputError("two frames have the same file name; the outputs would collide", job.source)
    for number, source in sources.items():
        if same_file(targets[number], source):
            raise InputError(f"the output would overwrite the frame {source}; choose another output folder", job.source)
    return targets


def _items(result: FrameResult) -> list[Shade | Shadow]:
    return [e.item for e in result.shades + result.shadows if e.item is not None]


def write_outputs(job: Job, carried: CarriedJob, preview: bool) -> tuple[Path, tuple[Path, ...]]:
    """Every output, ``report.json`` and (with ``preview``) the previews, all or nothing
    (:class:`svgshade.io.files.OutputBatch`): the report's path and the previews'."""
    make_folder(job.output)
    results, paints = carried.frames, carried.paints
    # frame_outputs() already refused outputs over inputs; each write re-checks its own frame.
    sources = [r.frame.source for r in results]
    written: dict[Path, bytes] = {}
    with OutputBatch() as batch:
        if carried.document is not None:
            frames = [(r.frame.number, r.frame.analysis, _items(r)) for r in results]
            original = results[0].frame.data or job.layers_file
            data = layer_frames_file(
                carried.document,
                frames,
                paints,
                job.invisible_layer,
                original,
                results[0].output,
                job.look,
            )
            batch.add(results[0].output, data, sources[:1])
            written[results[0].output] = data
        else:
            for result in results:
                original = result.frame.data or result.frame.source
                frame, items = result.frame.analysis, _items(result)
                look = job.look.at(result.frame.number)
                data = frame_file(frame, items, paints, job.invisible_layer, original, result.output, look)
                batch.add(result.output, data, [result.frame.source])
                written[result.output] = data
        report = batch.add(job.output / REPORT_NAME, _report(job, results, carried.tracking).to_json(), sources[:1])
        previews = preview_files(*_preview_documents(job, results, written), report.parent).items() if preview else ()
        return report, tuple(batch.add(path, data, sources) for path, data in previews)


def _report(job: Job, results: list[FrameResult], tracking: str) -> Report:
    base = job.source.parent

    def rel(p: Path) -> str:
        return Path(os.path.relpath(p, base)).as_posix()

    return Report(
        job=rel(job.source),
        tracking=tracking,
        frames=tuple(
            FrameReport(
                frame=r.frame.number,
                source=rel(r.frame.source) + (f"#{r.frame.label}" if r.frame.label is not None else ""),
                output=rel(r.output),
                shades=tuple(e.row for e in r.shades),
                shadows=tuple(e.row for e in r.shadows),
                digest=r.frame.digest,
            )
            for r in results
        ),
    )


def _preview_documents(
    job: Job, results: list[FrameResult], written: dict[Path, bytes]
) -> tuple[list[etree._ElementTree], list[str], list[Review]]:
    """Each shaded frame as its own document (a layer frame isolated and shown) parsed from
    the bytes ``written`` for its output, its label, and what it asks of a reviewer (a lost
    or an uncertain shade or shadow): what a contact sheet and animation show."""
    documents, labels, reviews = [], [], []
    parsed: dict[Path, etree._ElementTree] = {}
    for r in results:
        if r.output not in parsed:
            parsed[r.output] = parse_svg_bytes(written[r.output], r.output)
        tree = parsed[r.output]
        if job.layers_file is not None:
            tree = isolate_frame(tree, r.frame.number, job.invisible_layer)
        documents.append(tree)
        labels.append(f"{r.frame.number}: " + (r.frame.label if r.frame.label is not None else r.frame.source.name))
        reviews.append(review_of([e.row for e in r.shades + r.shadows]))
    return documents, labels, reviews
