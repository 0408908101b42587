"""Relighting a frame's tracked shades, here or on every core (the studio's live path).

A relight rebuilds each shade and shadow of one frame under a new light from its tracked
click (:func:`svgshade.apps.variations.build_planned`) and gives its outline as path data
(:func:`svgshade.io.writer.outline_path_data`). The shades are independent, so
:class:`RelightPool` shares them among worker processes, so a frame of many shades relights
in about the time of its share of them (``benchmarks/bench_studio.py`` measures it). With
cast shadows on, each shade also takes the shadows the others cast on it, as a run's output
does (:func:`svgshade.animation.shaded.cast_among`): then the frame's shades are built
together, in one process, since each receiver needs every form in front of it.

Each worker is forked once, when the pool starts, and keeps the frames it was forked with
(their drawings, and the areas it finds on them, built on first use and kept: the areas
do not depend on the light). Only the clicks and the light travel to it, and only path data
and error lines come back. Fork, not spawn: a worker has the frames without reading a file
again. So the pool must start before the process has threads (``svgshade studio`` starts it
before its server).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from dataclasses import dataclass

from shapely.geometry.base import BaseGeometry

from ..animation.frames import Frame
from ..animation.shaded import cast_among, pieces_of
from ..colour import Palette
from ..errors import InputError
from ..io.writer import Drawn, decimals_for, outline_path_data
from ..light import Light
from ..shading.cast import CastSettings
from ..shading.coat import PaintedPiece
from ..shading.engine import Shade
from ..shading.shadow import Shadow
from ..shading.tones import NO_TONES, ToneSet
from .pools import started_pool
from .variations import PlannedShade, PlannedShadow, build_planned

Planned = PlannedShade | PlannedShadow


@dataclass(frozen=True)
class RelitPiece:
    """A piece of a relit shade's tone over one paint, as the page draws it in palette paint
    (:class:`svgshade.shading.coat.PaintedPiece`): the tone, the paint under it, the colour it
    is painted (``None``: the shade's overlay, over a paint that is no flat colour) and its
    outline's path data. ``glazed``: the colour has the artist's glazes over the paint there
    composited over the tone colour, or is a faded paint's tone over the page's, so it is not
    the paint's tone colour itself."""

    tone: str
    base: str
    colour: str | None
    d: str
    glazed: bool = False


@dataclass(frozen=True)
class Relit:
    """One shade or shadow relit: its outline's path data ("" when there is none), or the
    command line's one line saying why it could not be built."""

    d: str
    error: str | None = None
    #: A shade's further tones as (tone name, path data), in its tone order.
    tones: tuple[tuple[str, str], ...] = ()
    #: In palette paint: every tone's pieces, each over one paint (none: the overlay).
    pieces: tuple[RelitPiece, ...] = ()


@dataclass(frozen=True)
class RelightSettings:
    """What besides the clicks and the light decides a shade: the job's invisible-lines
    layer and gap size, its cast shadows (``None``: none), and the frame's further key
    lights (the studio moves the first key light only)."""

    invisible_layer: str
    close_gaps: float
    cast: CastSettings | None = None
    other_keys: tuple[Light, ...] = ()
    tones: ToneSet = NO_TONES  # the tones every shade is built with besides itself
    palette: Palette | None = None  # the frame's palette paint (None: the translucent overlay)


def build_in_frame(frame: Frame, light: Light, item: Planned, settings: RelightSettings) -> Shade | Shadow:
    """``item`` built in ``frame`` under ``light``. An error about the click names the
    frame's file, as the command line's does."""
    try:
        return build_planned(
            frame.analysis, light, item, settings.invisible_layer, settings.close_gaps, settings.tones,
            settings.other_keys,
        )  # fmt: skip
    except InputError as exc:
        if exc.source is not None or exc.lines is not None:
            raise
        raise InputError(exc.message, frame.source, exc.line, exc.column) from None


def relight(frame: Frame, light: Light, items: Sequence[Planned], settings: RelightSettings) -> list[Relit]:
    """``items`` of ``frame`` built under ``light``, here, in order."""
    decimals = decimals_for(frame.drawing)
    built: list[Drawn | InputError] = []
    for item in items:
        try:
            built.append(build_in_frame(frame, light, item, settings))
        except InputError as exc:
            built.append(exc)
    if settings.cast is not None:
        shaded = [one for one in built if not isinstance(one, InputError)]
        with_shadows = iter(cast_among(shaded, settings.cast))
        built = [one if isinstance(one, InputError) else next(with_shadows) for one in built]
    drawn = [one for one in built if not isinstance(one, InputError)]
    coats = pieces_of(frame.analysis, drawn, settings.invisible_layer, settings.palette)
    return [
        Relit("", str(one)) if isinstance(one, InputError) else _relit(one, decimals, coats.get(one.name, ()))
        for one in built
    ]


def _relit(drawn: Drawn, decimals: int, coat: Sequence[PaintedPiece]) -> Relit:
    """A built shade or shadow as the page draws it: its outline, a shade's tones, and in
    palette paint its pieces."""
    tones = drawn.tones if isinstance(drawn, Shade) else ()
    # A piece that is its whole tone (a tone on one paint) is drawn by that tone's path data.
    written = {id(g): outline_path_data(g, decimals) for g in (drawn.geometry, *(tone.geometry for tone in tones))}

    def path_data(geometry: BaseGeometry) -> str:
        found = written.get(id(geometry))
        return found if found is not None else outline_path_data(geometry, decimals)

    return Relit(
        written[id(drawn.geometry)],
        tones=tuple((tone.name, written[id(tone.geometry)]) for tone in tones),
        pieces=tuple(
            RelitPiece(p.tone, p.base, p.colour, path_data(p.geometry), bool(p.glazes) or p.alpha < 1.0) for p in coat
        ),
    )


#: The frames a worker was forked with (filled once in each worker by the pool's initializer).
_worker_frames: list[Frame] = []


def _keep_frames(frames: list[Frame]) -> None:
    _worker_frames[:] = frames


def _relight_in_worker(number: int, light: Light, items: list[Planned], settings: RelightSettings) -> list[Relit]:
    return relight(_worker_frames[number - 1], light, items, settings)


class RelightPool:
    """:func:`relight` shared among ``workers`` processes forked now, each holding ``frames``."""

    def __init__(self, frames: list[Frame], workers: int) -> None:
        self.frames = frames
        self.workers = workers
        # With fork, initargs are inherited, not pickled: the frames cost nothing to send.
        context = multiprocessing.get_context("fork")
        self._pool = started_pool(workers, context=context, initializer=_keep_frames, initargs=(frames,))

    def relight(self, number: int, light: Light, items: Sequence[Planned], settings: RelightSettings) -> list[Relit]:
        """Frame ``number``'s ``items`` under ``light``, in order: one share a worker (every
        ``workers``-th item, so that neighbours in the list, often alike in size, are spread)."""
        if len(items) < 2 or settings.cast is not None:  # cast shadows: the frame's shades together
            return relight(self.frames[number - 1], light, items, settings)
        shares = [list(items[i :: self.workers]) for i in range(self.workers)]
        futures = [self._pool.submit(_relight_in_worker, number, light, share, settings) for share in shares if share]
        answers = [future.result() for future in futures]
        found: list[Relit] = [Relit("")] * len(items)
        for i, answer in enumerate(answers):
            found[i :: self.workers] = answer
        return found

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)
