"""A job written and read back is the same job (issue 24: the studio's Save dropped every key
it did not write by hand). Over generated jobs: every key, every kind of click, light and
sweep; and a job that cannot be written is refused, not written short."""

from __future__ import annotations

import dataclasses
import operator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers import examples
from svgshade.animation.job import Job, LightTrack, ShadeJob, ShadowJob, job_text, load_job
from svgshade.clicks import AreaUnion
from svgshade.colour import Palette
from svgshade.constructions import CONSTRUCTIONS
from svgshade.errors import InputError
from svgshade.light import PointLight, Sun
from svgshade.paint import Paint, TraceStyle
from svgshade.shading.cast import CastSettings
from svgshade.shading.tones import TONE_NAMES, ToneSet

FRAMES = ("a_1.svg", "a_2.svg", "a_3.svg")

coordinate = st.floats(-1e5, 1e5, allow_nan=False, allow_infinity=False)
point = st.tuples(coordinate, coordinate)
sun = st.builds(Sun, st.floats(-720, 720, allow_nan=False), st.floats(-90, 90, allow_nan=False))
point_light = st.builds(PointLight, coordinate, coordinate, coordinate)
light = st.one_of(sun, point_light)
# Names and colours built from their parts, not by regex: hypothesis draws them several
# times faster, and they are the same sets of strings.
_LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
# Names YAML 1.2 reads as numbers (and YAML 1.1 as text): a job file writes them quoted.
_NUMBER_LIKE = st.sampled_from(["1e3", "1.5e6", "2E10", "0.5e-3", "7."])
name = st.one_of(
    st.builds(operator.add, st.sampled_from(_LETTERS), st.text(_LETTERS + "0123456789_-", max_size=8)), _NUMBER_LIKE
)
colour = st.integers(0, 0xFFFFFF).map(lambda value: f"#{value:06x}")
click = st.one_of(
    point,
    st.integers(1, 500),
    st.lists(st.integers(1, 500), min_size=2, max_size=4).map(lambda n: AreaUnion(tuple(n))),
    name,
)
paint = st.builds(Paint, colour, st.floats(0, 1, allow_nan=False))
layers = st.one_of(st.none(), st.lists(name, min_size=1, max_size=2).map(tuple))
frame_number = st.integers(1, len(FRAMES))


# The strategies are built once, not in each draw: building one costs hypothesis more than
# drawing from it.
tracks = st.lists(st.tuples(frame_number, light), min_size=1, max_size=3, unique_by=lambda k: k[0]).map(
    lambda keys: LightTrack(tuple(sorted(keys, key=lambda k: k[0])))
)
constructions = st.sampled_from(CONSTRUCTIONS)
seeds = st.dictionaries(frame_number, click, min_size=1, max_size=2)
drags = st.dictionaries(frame_number, st.tuples(point, point), min_size=1, max_size=2)
gaps = st.floats(0, 10, allow_nan=False)
traces = st.one_of(st.none(), st.builds(TraceStyle, colour, colour, st.none(), st.booleans()))
sheets = st.dictionaries(colour, st.dictionaries(st.sampled_from(TONE_NAMES), colour, min_size=1), max_size=2)
palettes = st.one_of(st.none(), sheets.map(Palette.of))


@st.composite
def jobs(draw: st.DrawFn, folder: Path) -> Job:
    names = draw(st.lists(name, min_size=0, max_size=4, unique=True))
    split = draw(st.integers(0, len(names)))
    shades = tuple(
        ShadeJob.of(
            n,
            draw(seeds),
            draw(paint),
            concave=draw(st.booleans()),
            layers=draw(layers),
            construction=draw(constructions),
            creases=draw(st.booleans()),
            parts=draw(st.booleans()),
            marking=draw(st.booleans()),
        )
        for n in names[:split]
    )
    shadows = tuple(ShadowJob.of(n, draw(drags), draw(paint), layers=draw(layers)) for n in names[split:])
    shade_names = names[:split]
    fronts = [s.name for s in shades if not s.marking]  # a marking casts nothing: no gap in front of it
    cast_pairs: st.SearchStrategy[tuple[tuple[str, str, float], ...]] = (
        st.lists(st.tuples(st.sampled_from(fronts), st.sampled_from(shade_names), gaps), max_size=2).map(tuple)
        if fronts
        else st.just(())
    )
    kind = draw(st.sampled_from(["none", "named", "points", "suns"]))
    variations: tuple[tuple[str | None, Sun | PointLight], ...] = ()
    if kind == "named":
        variations = tuple((n, draw(light)) for n in draw(st.lists(name, min_size=1, max_size=3, unique=True)))
    elif kind == "points":
        variations = tuple((None, p) for p in draw(st.lists(point_light, min_size=1, max_size=3)))
    elif kind == "suns":
        azimuths = draw(st.lists(st.floats(-360, 360, allow_nan=False), min_size=1, max_size=3, unique=True))
        elevations = draw(st.lists(st.floats(-90, 90, allow_nan=False), min_size=1, max_size=2, unique=True))
        variations = tuple((None, Sun(a, e)) for a in azimuths for e in elevations)
    glob = draw(st.booleans())
    tone_names = draw(st.lists(st.sampled_from([t for t in TONE_NAMES if t != "rim"]), max_size=3, unique=True))
    rim = draw(st.one_of(st.none(), st.builds(Sun, st.floats(-360, 360, allow_nan=False), st.floats(-90, 0))))
    thresholds: dict[str, float] = {
        t: draw(st.floats(-1, 1, allow_nan=False)) for t in tone_names if draw(st.booleans())
    }
    return Job(
        source=folder / "job.yaml",
        frames=tuple(folder / f for f in FRAMES),
        layers_file=None,
        output=folder / draw(st.sampled_from(["out", "renders/out"])),
        light=draw(tracks),
        other_keys=tuple(draw(st.lists(tracks, max_size=2))),
        shades=shades,
        shadows=shadows,
        invisible_layer=draw(st.sampled_from(["invisible", "Hidden lines"])),
        close_gaps=draw(st.sampled_from([0.0, 1.5, 1e-3])),
        review_below=draw(st.floats(0, 1, allow_nan=False)),
        variations=variations,
        frames_glob="a_*.svg" if glob else None,
        tones=ToneSet.of(tone_names, thresholds, rim) if tone_names or thresholds or rim else ToneSet(),
        trace=draw(traces),
        palette=draw(palettes),
        palette_keys=tuple(
            sorted(draw(st.lists(st.tuples(st.integers(2, 12), palettes), max_size=2, unique_by=lambda k: k[0])))
        ),
        soft=draw(st.one_of(st.none(), st.floats(0.01, 50, allow_nan=False))),
        cast=draw(st.one_of(st.none(), st.builds(CastSettings, gaps, cast_pairs))),
    )


def without_lines(job: Job) -> Job:
    """The job without the lines of its clicks in its file (they are where the text put them,
    and no part of the job: ``Job.lines`` is not compared; this holds that it is not)."""
    return dataclasses.replace(job, lines={})


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    found = tmp_path_factory.mktemp("roundtrip")
    for frame in FRAMES:
        (found / frame).write_text("<svg/>")
    return found


@pytest.mark.property
def test_a_job_written_and_read_back_is_the_same_job(folder):
    @settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(jobs(folder))
    def check(job: Job) -> None:
        job.source.write_text(job_text(job, "a comment\nof two lines"))
        assert without_lines(load_job(job.source)) == job

    check()


def test_the_studios_save_keeps_a_jobs_variations(tmp_path):
    """The case the issue names: a job with a ``variations:`` block, opened in the studio and
    saved, keeps its variations (and every other key)."""
    from svgshade.apps.studio import Session

    (tmp_path / "f.svg").write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">'
        '<circle cx="50" cy="50" r="30" fill="#c00"/></svg>'
    )
    path = tmp_path / "job.yaml"
    path.write_text(
        "frames: [f.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades:\n  - name: ball\n    seeds: [{frame: 1, at: [50, 50]}]\n"
        "close_gaps: 0.5\nreview_below: 0.25\ninvisible_layer: lines\n"
        "variations:\n  sun: {azimuth: {from: 0, to: 90, step: 45}, elevation: [30, 60]}\n"
    )
    before = load_job(path)
    session = Session.open(path)
    session.set_light(1, Sun(200, 30))
    session.save()
    after = load_job(path)
    assert len(after.variations) == 6
    assert after.variations == before.variations
    assert (after.close_gaps, after.review_below, after.invisible_layer) == (0.5, 0.25, "lines")


def test_a_job_that_cannot_be_written_is_refused_and_nothing_is_written(tmp_path):
    """Suns that are not every pairing of some azimuths and elevations have no ``variations:``
    form: writing the job is refused, in one line naming the job."""
    job = Job(
        source=tmp_path / "job.yaml", frames=(tmp_path / "f.svg",), layers_file=None, output=tmp_path / "out",
        light=LightTrack(((1, Sun(0, 40)),)), shades=(), shadows=(), invisible_layer="invisible",
        variations=((None, Sun(0, 30)), (None, Sun(90, 60))),
    )  # fmt: skip
    with pytest.raises(InputError, match="cannot be written") as caught:
        job_text(job)
    assert str(caught.value).startswith(str(tmp_path / "job.yaml"))
