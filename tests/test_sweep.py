"""Scripted light-variation renders (issue 15): one tracking, many lights, any executor.

Oracles: a serial sweep's files (the same tasks, run here one after another) for the
pool and the Dask cluster; Eq. 1 for what a relit frame shades; the job's own run for
where the tracked seeds are.
"""

from __future__ import annotations

import contextlib
import filecmp
import shutil
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from importlib import resources
from pathlib import Path

import pytest

import svgshade
from helpers import documented_blocks, eq1_fraction, svg_text, write_ball
from svgshade.animation.job import load_job
from svgshade.apps.cluster import SWEEP_CONFIG
from svgshade.apps.variations import CHUNK_FRAMES, SWEEP_NAME, frame_chunks, sun_variations, sweep

LIGHTS = sun_variations([0, 90, 180, 270], [30])


@pytest.fixture
def bounce(tmp_path) -> Path:
    """The bundled 12-frame animation and its job, copied here."""
    with resources.as_file(resources.files("svgshade") / "data" / "bounce") as bundled:
        shutil.copytree(bundled, tmp_path / "bounce")
    return tmp_path / "bounce" / "job.yaml"


def same_files(a: Path, b: Path) -> None:
    left = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    right = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert left == right
    assert len(left) == 4 * 12 + 1
    _match, mismatch, errors = filecmp.cmpfiles(a, b, [str(p) for p in left], shallow=False)
    assert mismatch == []
    assert errors == []


def test_a_sweep_on_two_processes_equals_the_serial_one_file_for_file(bounce, tmp_path):
    job = load_job(bounce)
    sweep(job, LIGHTS, output=tmp_path / "serial")
    with ProcessPoolExecutor(2) as pool:
        sweep(job, LIGHTS, pool, output=tmp_path / "pool")
    same_files(tmp_path / "serial", tmp_path / "pool")


@pytest.mark.process  # a real Dask cluster: a scheduler and two worker processes
def test_a_sweep_on_a_local_dask_cluster_equals_the_serial_one(bounce, tmp_path):
    distributed = pytest.importorskip("distributed", reason="Dask is the optional extra svgshade[dask]")
    dask = pytest.importorskip("dask")
    job = load_job(bounce)
    sweep(job, LIGHTS, output=tmp_path / "serial")
    with (
        dask.config.set(SWEEP_CONFIG),
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        sweep(job, LIGHTS, client.get_executor(), output=tmp_path / "dask")
    same_files(tmp_path / "serial", tmp_path / "dask")


def test_each_light_relights_the_tracked_areas_by_eq1(tmp_path):
    """One drawing, four suns: each output's shade covers Eq. 1's share of the disc."""
    (tmp_path / "disc.svg").write_text(
        svg_text('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>')
    )
    job = tmp_path / "job.yaml"
    job.write_text(
        "frames: [disc.svg]\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n"
        "shades: [{name: disc, seeds: [{frame: 1, at: [100, 100]}]}]\n"
        "variations:\n  sun: {azimuth: [0, 120], elevation: {from: 20, to: 60, step: 40}}\n"
    )
    loaded = load_job(job)
    with pytest.raises(svgshade.InputError, match="same name"):
        sweep(loaded, [svgshade.Variation("x", light) for _, light in loaded.variations])
    result = svgshade.sweep(loaded, [light for _, light in loaded.variations], output=tmp_path / "s")
    assert [v.name for v in result.variations] == ["az000-el20", "az000-el60", "az120-el20", "az120-el60"]
    for variation in result.variations:
        (path,) = result.outputs[variation.name]
        drawn = svgshade.read_svg(path)
        light = variation.light
        assert isinstance(light, svgshade.Sun)
        shade = svgshade.build_shade(drawn, light, (100, 100))
        assert shade.fraction == pytest.approx(eq1_fraction(light.elevation), rel=0.02)
        assert 'data-name="disc"' in path.read_text()
    assert (tmp_path / "s" / SWEEP_NAME).is_file()


def test_the_command_line_sweeps_a_job_and_one_drawing(bounce, tmp_path, run):
    code, out, err = run("sweep", bounce, "-o", tmp_path / "out", "--azimuth", "0:270:90", "--elevation", "30",
                         "--workers", "1", "--sheet", tmp_path / "sheet.png")  # fmt: skip
    assert code == 0, err
    assert "4 lights" in out
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [*sorted(v.name for v in LIGHTS), SWEEP_NAME]
    assert (tmp_path / "sheet.png").stat().st_size > 1000
    drawing = tmp_path / "disc.svg"
    drawing.write_text(svg_text('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'))
    code, out, err = run("sweep", drawing, "--seed", "100,100", "--azimuth", "0,180", "--elevation", "45",
                         "--light", "300,100,200", "-o", tmp_path / "one", "--workers", "1")  # fmt: skip
    assert code == 0, err
    assert sorted(p.name for p in (tmp_path / "one").iterdir()) == [
        "az000-el45", "az180-el45", SWEEP_NAME, "x300-y100-z200",
    ]  # fmt: skip


def test_resume_skips_what_is_done_and_gives_the_same_files(bounce, tmp_path, run):
    assert (
        run("sweep", bounce, "-o", tmp_path / "a", "--azimuth", "0:270:90", "--elevation", "30", "--workers", "1")[0]
        == 0
    )
    shutil.copytree(tmp_path / "a", tmp_path / "b")
    for path in sorted((tmp_path / "b" / "az180-el30").iterdir())[:5]:  # frames 1 to 5
        path.unlink()
    untouched = {p: p.stat().st_ino for p in (tmp_path / "b" / "az090-el30").iterdir()}
    code, out, err = run("sweep", bounce, "-o", tmp_path / "b", "--azimuth", "0:270:90", "--elevation", "30",
                         "--workers", "1", "--resume")  # fmt: skip
    assert code == 0, err
    # The three other lights' 12 frames each, and this light's frames in no chunk with 1 to 5.
    redone = sum(len(chunk) for chunk in frame_chunks(12) if chunk[0] <= 5)
    assert redone == 6  # chunks 1, 2-3, 4-6
    assert f"{36 + 12 - redone} outputs already there" in out
    assert {p: p.stat().st_ino for p in untouched} == untouched  # not written again
    same_files(tmp_path / "a", tmp_path / "b")


def test_a_bad_variations_block_is_reported_with_its_line(bounce, run):
    bounce.write_text(bounce.read_text() + "variations:\n  sun: {azimuth: {from: 0, to: 90, step: 0}, elevation: 30}\n")
    code, _, err = run("sweep", bounce, "-o", bounce.parent / "out")
    assert code == 1
    line = err.strip().splitlines()[0]
    assert "job.yaml:" in line
    assert "variations.sun.azimuth.step" in line
    assert "greater than 0" in line
    assert not (bounce.parent / "out").exists()


def test_a_light_named_longer_than_a_file_name_may_be_is_one_error(bounce, tmp_path, run):
    """In a job the name is refused with its line; from Python (a Variation of any name) the
    sweep's check refuses it before anything is tracked, where the file system would raise."""
    named = "variations:\n  - {name: " + "x" * 300 + ", sun: {azimuth: 10, elevation: 40}}\n"
    bounce.write_text(bounce.read_text() + named)
    code, _, err = run("sweep", bounce, "-o", tmp_path / "lights")
    assert code == 1
    assert "variations[0].name: String should have at most 100 characters" in err
    (tmp_path / "lights").mkdir()  # an existing sweep folder: its lights' folders are looked at
    bounce.write_text(bounce.read_text().replace(named, ""))
    with pytest.raises(svgshade.InputError, match="File name too long"):
        sweep(load_job(bounce), [svgshade.Variation("x" * 300, svgshade.Sun(10, 40))], output=tmp_path / "lights")
    assert list((tmp_path / "lights").iterdir()) == []


def test_a_dask_address_that_does_not_answer_is_one_line_and_writes_nothing(bounce, tmp_path, run, monkeypatch):
    pytest.importorskip("distributed", reason="Dask is the optional extra svgshade[dask]")
    monkeypatch.setattr("svgshade.apps.cluster.CONNECT_SECONDS", 0.3)
    code, _, err = run("sweep", bounce, "-o", tmp_path / "out", "--azimuth", "0", "--elevation", "30",
                       "--dask", "tcp://127.0.0.1:9")  # fmt: skip
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in lines[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.process
def test_a_sweep_stopped_by_sigterm_resumes_to_the_same_files(bounce, tmp_path):
    import signal
    import subprocess
    import sys
    import time

    from lxml import etree

    exe = Path(sys.executable).with_name("svgshade")
    args: list[str | Path] = [exe, "sweep", bounce, "--azimuth", "0:315:45", "--elevation", "25,50", "--quiet"]
    subprocess.run([*args, "-o", tmp_path / "whole", "--workers", "1"], check=True, capture_output=True)
    start = time.monotonic()
    subprocess.run([*args, "-o", tmp_path / "timed", "--workers", "2"], check=True, capture_output=True)
    whole = time.monotonic() - start
    out = tmp_path / "stopped"
    proc = subprocess.Popen([*args, "-o", out, "--workers", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(whole * 0.6)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode in (0, 143), err
    assert b"Traceback" not in err
    written = [p for p in out.rglob("*") if p.is_file()]
    assert not [p for p in written if p.name.endswith(".tmp")]
    for path in written:
        if path.suffix == ".svg":
            etree.parse(str(path))  # complete, not cut short
    done = subprocess.run([*args, "-o", out, "--workers", "2", "--resume"], capture_output=True, check=False)
    assert done.returncode == 0, done.stderr
    same = [p.relative_to(tmp_path / "whole") for p in (tmp_path / "whole").rglob("*") if p.is_file()]
    assert sorted(same) == sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    _match, mismatch, errors = filecmp.cmpfiles(tmp_path / "whole", out, [str(p) for p in same], shallow=False)
    assert mismatch == []
    assert errors == []


def test_without_dask_installed_a_dask_sweep_is_one_line(bounce, tmp_path, run, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra were not installed
    code, _, err = run("sweep", bounce, "-o", tmp_path / "out", "--azimuth", "0", "--elevation", "30",
                       "--dask", "tcp://127.0.0.1:8786")  # fmt: skip
    assert code == 1
    assert err.strip() == "svgshade: error: --dask: Dask is not installed: pip install '.[dask]' in svgshade's checkout"
    assert not (tmp_path / "out").exists()


def test_a_layer_frames_job_sweeps_into_one_file_per_light(tmp_path):
    """Layer frames: each light's output is the one document, every frame layer with its own
    Shading sub-layer, and each shade lies in its frame's ball."""
    from lxml import etree

    source = Path(__file__).parent / "data" / "svg" / "frames.svg"
    shutil.copy(source, tmp_path / "frames.svg")
    job = tmp_path / "job.yaml"
    job.write_text("frames: {layers: frames.svg}\noutput: out\nlight: {sun: {azimuth: 135, elevation: 40}}\n")
    result = sweep(load_job(job), sun_variations([0, 180], [30]), output=tmp_path / "sweep")
    for variation in result.variations:
        (path,) = result.outputs[variation.name]
        root = etree.parse(str(path)).getroot()
        for number in range(1, 5):
            (frame,) = root.iterfind(f".//{{http://www.w3.org/2000/svg}}g[@id='frame{number}']")
            (layer,) = frame.iterfind(f"{{http://www.w3.org/2000/svg}}g[@id='svgshade-shading-{number}']")
            (shade,) = layer
            assert shade.get("class") == "svgshade-shade"
    serial = sweep(load_job(job), sun_variations([0, 180], [30]), output=tmp_path / "again")
    with ProcessPoolExecutor(2) as pool:
        pooled = sweep(load_job(job), sun_variations([0, 180], [30]), pool, output=tmp_path / "pool")
    for name in serial.outputs:
        assert serial.outputs[name][0].read_bytes() == pooled.outputs[name][0].read_bytes()


def test_a_serial_sweep_flattens_each_frame_once_for_the_tracking_and_every_light(bounce, tmp_path, monkeypatch):
    import svgshade.animation.frames as frames
    import svgshade.apps.variations as variations
    from svgshade.io.reader import drawing_from_tree as original

    flattened: list[str] = []

    def counted(tree, source=None, **kwargs):
        flattened.append(Path(source).name)
        return original(tree, source, **kwargs)

    monkeypatch.setattr(frames, "drawing_from_tree", counted)  # the tracking's
    monkeypatch.setattr(variations, "drawing_from_tree", counted)  # the tasks'
    variations.worker_frames.cache_clear()  # the pool's workers are forked from this process
    serial = tmp_path / "serial"
    sweep(load_job(bounce), LIGHTS, output=serial)
    assert sorted(flattened) == sorted(p.name for p in (bounce.parent / "frames").glob("*.svg"))
    assert len(variations.worker_frames()) == 0  # a serial sweep reads through its own frames, not a worker's
    flattened.clear()
    with ProcessPoolExecutor(2) as pool:  # the workers read the frames again: the same files
        sweep(load_job(bounce), LIGHTS, pool, output=tmp_path / "pool")
    same_files(serial, tmp_path / "pool")


def test_frames_are_chunked_one_then_two_then_chunk_frames_at_a_time():
    assert [list(c) for c in frame_chunks(12)] == [[1], [2, 3], [4, 5, 6], [7, 8, 9], [10, 11, 12]]
    assert [list(c) for c in frame_chunks(2)] == [[1], [2]]
    assert frame_chunks(0) == []
    for count in range(1, 40):
        chunks = frame_chunks(count)
        assert [n for c in chunks for n in c] == list(range(1, count + 1))
        assert max(len(c) for c in chunks) <= CHUNK_FRAMES


class _Inline(Executor):
    """Runs each task at once, and notes how many frames were flattened when it came."""

    def __init__(self, flattened: list[str]) -> None:
        self.flattened = flattened
        self.seen: list[tuple[int, int]] = []  # (frames in the task, frames flattened by then)

    def submit(self, fn, /, *args, **kwargs):
        (task,) = args
        self.seen.append((len(task.plans), len(self.flattened)))
        future: Future[object] = Future()
        future.set_result(fn(task))
        return future


def test_the_first_task_starts_when_frame_1_is_tracked_not_when_every_frame_is_read(bounce, tmp_path, monkeypatch):
    """Tracking flattens each frame as it reaches it: the first task goes to the workers
    after one frame is flattened, not twelve, and each is flattened once all the same."""
    import svgshade.animation.frames as frames
    from svgshade.io.reader import drawing_from_tree as original

    flattened: list[str] = []

    def counted(tree, source=None, **kwargs):
        flattened.append(str(source))
        return original(tree, source, **kwargs)

    monkeypatch.setattr(frames, "drawing_from_tree", counted)
    executor = _Inline(flattened)
    sweep(load_job(bounce), LIGHTS, executor, output=tmp_path / "out")
    assert executor.seen[:3] == [(1, 1), (2, 3), (3, 6)]
    assert len(flattened) == 12  # by the tracking; the tasks flatten in their own cache


def test_a_frame_that_cannot_be_drawn_stops_the_sweep_with_its_line_and_writes_nothing(bounce, tmp_path, run):
    """Frame 10 is flattened only when tracking reaches it, once tasks of frames 1 to 6 have
    started on the pool: its error is still one line, and nothing is written."""
    frame = bounce.parent / "frames" / "ball_10.svg"
    frame.write_text(frame.read_text().replace('d="M20,250 H180"', 'd="M20,250 H1e300"'))
    code, _, err = run("sweep", bounce, "-o", tmp_path / "out", "--azimuth", "0:270:90", "--elevation", "30",
                       "--workers", "2")  # fmt: skip
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"svgshade: error: {frame}:5: <path> has coordinates that are not finite")
    assert not (tmp_path / "out").exists()


def test_a_frame_sent_to_a_worker_shades_the_same_without_finding_its_areas_again(monkeypatch):
    """What a sweep sends its workers: the tracked frame, pickled and read back in another
    process, shades byte for byte as the frame itself, from the ink map found by tracking."""
    import pickle

    from svgshade.geometry.areas import InkMap
    from svgshade.io.reader import drawing_from_tree
    from svgshade.io.safexml import parse_svg_bytes
    from svgshade.io.writer import geometry_to_path_data

    data = svg_text('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>').encode()
    tracked = drawing_from_tree(parse_svg_bytes(data, "disc.svg"))
    sun = svgshade.Sun(30, 40)
    analysis = svgshade.Analysis(tracked)
    here = svgshade.build_shade(analysis, sun, (100, 100))
    sent = pickle.loads(pickle.dumps(analysis.portable()))

    def no_rebuild(*args, **kwargs):
        raise AssertionError("the worker found the areas again")

    monkeypatch.setattr(InkMap, "build", no_rebuild)
    there = svgshade.build_shade(sent.analysis(parse_svg_bytes(data, "disc.svg")), sun, (100, 100))
    assert geometry_to_path_data(there.geometry, 3) == geometry_to_path_data(here.geometry, 3)
    assert there.fraction == pytest.approx(eq1_fraction(40), rel=0.02)


def test_a_frame_sent_is_the_frame_as_it_was_when_its_task_was_made():
    """Tracking goes on filling an ink map's caches after a frame's tasks are made (the next
    frame asks its areas of the last); what is sent is what was there then, read by no other
    thread later."""
    import pickle

    from svgshade.io.reader import drawing_from_tree
    from svgshade.io.safexml import parse_svg_bytes

    body = '<rect x="10" y="10" width="80" height="80" fill="#ffe" stroke="#000"/>'
    data = svg_text(body + body.replace('x="10"', 'x="110"')).encode()
    analysis = svgshade.Analysis(drawing_from_tree(parse_svg_bytes(data, "two.svg")))
    analysis.inkmap().area_at((50, 50))
    portable = analysis.portable()
    analysis.inkmap().area_at((150, 50))  # found after the task was made
    sent = pickle.loads(pickle.dumps(portable)).analysis(parse_svg_bytes(data, "two.svg")).inkmap()
    assert [a.seed for areas in sent.areas_found.values() for a in areas] == [(50.0, 50.0)]


def test_an_ink_map_is_sent_without_its_raster_and_answers_the_same(tmp_path):
    """A large drawing's unpainted canvas keeps a 1024-square raster: it is not pickled (4 MB
    a frame), and a worker that needs it makes it again."""
    import pickle

    import shapely

    from svgshade.geometry.analysis import Analysis
    from svgshade.geometry.canvas import RASTER_FROM
    from svgshade.io.reader import drawing_from_tree
    from svgshade.io.safexml import parse_svg_bytes

    dots = "".join(
        f'<circle cx="{20 + 15 * (i % 26)}" cy="{20 + 15 * (i // 26)}" r="3" fill="#000"/>' for i in range(26 * 26)
    )
    ring = '<circle cx="200" cy="200" r="30" fill="none" stroke="#000" stroke-width="2"/>'
    drawing = drawing_from_tree(parse_svg_bytes(svg_text(dots + ring, "0 0 420 420").encode(), "dots.svg"))
    inkmap = Analysis(drawing).inkmap()
    assert len(inkmap.canvas.polygons) >= RASTER_FROM
    assert inkmap.canvas.surely_open(shapely.Point(27.5, 27.5))  # the raster, made
    sent = pickle.dumps(inkmap)
    assert len(sent) < 1_000_000
    back = pickle.loads(sent)
    assert "_raster" not in vars(back.canvas)
    assert back.canvas.surely_open(shapely.Point(27.5, 27.5))
    inside = back.area_at((190.5, 207.5))
    assert inside.outline.area == pytest.approx(inkmap.area_at((190.5, 207.5)).outline.area)


def test_clicks_drawn_in_later_frames_are_found_when_frames_are_flattened_as_tracked(bounce, tmp_path):
    """A sweep flattens each frame only when tracking reaches it, but a job's clicks may be
    drawn in any frame's svgshade layer: those frames are read for them first. The carry is
    the same as a run's, which flattens every frame at once."""
    from svgshade.animation.animate import carry_job

    text = bounce.read_text()
    bounce.write_text(text[: text.index("shades:")])  # no clicks in the job: all drawn
    inkscape = 'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"'
    click = '<circle inkscape:label="ball" cx="100" cy="{}" r="2"/>'
    layer = f'<g inkscape:groupmode="layer" inkscape:label="svgshade">{click}</g>'
    for number, cy in ((1, 70), (7, 189)):
        frame = bounce.parent / "frames" / f"ball_{number:02d}.svg"
        body = frame.read_text().replace("<svg ", f"<svg {inkscape} ", 1)
        frame.write_text(body.replace("</svg>", layer.format(cy) + "</svg>"))
    job = load_job(bounce)
    heard: list[int] = []
    streamed = carry_job(job, on_frame=lambda result: heard.append(result.frame.number))
    whole = carry_job(job)
    assert heard == list(range(1, 13))

    def rows(carried):
        return [[(e.name, e.status, e.row.click) for e in r.shades] for r in carried.frames]

    assert rows(streamed) == rows(whole)
    statuses = [r.shades[0].status.value for r in whole.frames]
    assert statuses[:8] == ["seeded", *["propagated"] * 5, "seeded", "propagated"]


def test_a_sweep_after_a_run_takes_the_runs_correspondence_and_makes_the_same_files(tmp_path, monkeypatch):
    """Issue 15's reuse: `svgshade run` stored the tracked clicks; a sweep of the same frames
    and clicks takes what correspondence found there instead of matching again (matching is
    refused here), and its files are those of a sweep that matched."""
    import svgshade.animation.match as matching
    from svgshade.animation.animate import run_job
    from svgshade.animation.report import Method

    job_file = write_ball(tmp_path)
    fresh = sweep(load_job(job_file), LIGHTS, output=tmp_path / "fresh")
    assert fresh.carried is not None
    assert Method.MATCHED in {f.shades[0].row.method for f in fresh.carried.frames}
    run_job(load_job(job_file))

    def no_matching(*_args, **_kwargs):
        raise AssertionError("correspondence ran again")

    monkeypatch.setattr(matching, "match", no_matching)
    again = sweep(load_job(job_file), LIGHTS, output=tmp_path / "again")
    assert again.carried is not None
    assert again.carried.reused > 0
    left = sorted(p.relative_to(tmp_path / "fresh") for p in (tmp_path / "fresh").rglob("*.svg"))
    assert left == sorted(p.relative_to(tmp_path / "again") for p in (tmp_path / "again").rglob("*.svg"))
    _match, mismatch, errors = filecmp.cmpfiles(tmp_path / "fresh", tmp_path / "again", [str(p) for p in left])
    assert (mismatch, errors) == ([], [])


@pytest.mark.process
def test_the_readmes_dask_commands_start_a_cluster_that_sweeps(bounce, tmp_path):
    """The documentation's commands (docs/sweeps.md), as written there (another port, these paths): the settings of
    :data:`SWEEP_CONFIG` exported, a real `dask scheduler`, a real `dask worker` of 2
    processes, both with those settings, and the sweep through them gives the serial sweep's
    files."""
    import os
    import shlex
    import socket
    import subprocess
    import sys
    import time

    pytest.importorskip("distributed", reason="Dask is the optional extra svgshade[dask]")
    (block,) = [b for b in documented_blocks("sh") if "dask scheduler" in b]
    commands = [c.split("  #")[0].strip() for c in block.replace("\\\n", " ").splitlines() if c.strip()]
    assert [c.split()[0] for c in commands] == ["export", "dask", "dask", "svgshade"]
    assert [c.split()[1] for c in commands[1:]] == ["scheduler", "worker", "sweep"]
    exported = dict(word.split("=", 1) for word in shlex.split(commands.pop(0))[1:])
    # The page sets what SWEEP_CONFIG holds, in the variables Dask reads (a.b-c -> DASK_A__B_C).
    variables = {"DASK_" + "__".join(p.replace("-", "_").upper() for p in key.split(".")): key for key in SWEEP_CONFIG}
    assert exported == {variable: str(SWEEP_CONFIG[key]) for variable, key in variables.items()}
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = str(probe.getsockname()[1])
    bin_dir = Path(sys.executable).parent
    environment = {**os.environ, **exported, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"}

    def words(command: str) -> list[str]:
        return shlex.split(command.replace("8786", port).replace("8787", "0"))

    def settings() -> dict[str, object]:
        """This process's values of SWEEP_CONFIG's keys, as Dask reads them."""
        import dask

        return {key: dask.config.get(key) for key in SWEEP_CONFIG}

    started: list[subprocess.Popen[bytes]] = []
    try:
        started.extend(
            subprocess.Popen(words(c), env=environment, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            for c in commands[:2]
        )
        import distributed

        with distributed.Client(f"tcp://127.0.0.1:{port}", timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            listening = _listening(started)
            assert listening, "no listening socket found"
            assert {ip for ip, _ in listening} == {"127.0.0.1"}, listening  # nothing on every interface
            assert client.run_on_scheduler(settings) == SWEEP_CONFIG
            assert client.run(settings) == dict.fromkeys(client.scheduler_info()["workers"], SWEEP_CONFIG)
        args = words(commands[2])
        args = [str(bounce) if a == "job.yaml" else str(tmp_path / "dask") if a == "out/sweep" else a for a in args]
        args[args.index("--azimuth") + 1 : args.index("--azimuth") + 2] = ["0:270:90"]
        args[args.index("--elevation") + 1 : args.index("--elevation") + 2] = ["30"]
        start = time.monotonic()
        done = subprocess.run(args, env=environment, capture_output=True, text=True, timeout=120, check=False)
        assert done.returncode == 0, done.stderr
        assert time.monotonic() - start < 60
    finally:
        for process in reversed(started):
            process.terminate()
        for process in started:
            process.wait(timeout=30)
    sweep(load_job(bounce), LIGHTS, output=tmp_path / "serial")
    same_files(tmp_path / "serial", tmp_path / "dask")


def _listening(processes) -> set[tuple[str, int]]:
    """Every (address, port) the processes and their children listen on."""
    import psutil

    found = set()
    for process in processes:
        parent = psutil.Process(process.pid)
        for each in [parent, *parent.children(recursive=True)]:
            for conn in each.net_connections(kind="inet"):
                if conn.status == psutil.CONN_LISTEN:
                    found.add((conn.laddr.ip, conn.laddr.port))
    return found


def snapshot(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_light_named_like_the_frames_folder_never_writes_over_the_frames(bounce, run):
    """``-o .`` beside the frames' folder, and a light named ``frames``: its outputs would be
    the frames themselves. Refused in one line before anything is tracked; nothing changes."""
    folder = bounce.parent
    text = bounce.read_text() + "variations:\n  - {name: frames, sun: {azimuth: 0, elevation: 30}}\n"
    bounce.write_text(text)
    before = snapshot(folder)
    code, _, err = run("sweep", bounce, "-o", folder, "--workers", "1")
    assert code == 1
    assert "the output would overwrite an input" in err
    assert len(err.strip().splitlines()) == 1
    assert snapshot(folder) == before


def test_a_light_folder_that_links_elsewhere_is_refused_before_anything_is_shaded(bounce, tmp_path, run):
    """A light's folder that is a symlink (to the frames, or anywhere outside ``-o``) is not
    followed: refused, and nothing is written there or in ``-o``."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "az000-el30").symlink_to(bounce.parent / "frames")
    before = snapshot(bounce.parent)
    code, _, err = run("sweep", bounce, "-o", out, "--azimuth", "0,90", "--elevation", "30", "--workers", "1")
    assert code == 1
    assert "light 'az000-el30': its folder would lie outside the sweep's folder" in err
    assert snapshot(bounce.parent) == before
    assert sorted(p.name for p in out.iterdir()) == ["az000-el30"]  # no sweep.json, no other light


def test_a_sweep_json_that_is_an_input_is_refused_before_the_first_light(bounce, tmp_path, run):
    out = tmp_path / "out"
    out.mkdir()
    (out / SWEEP_NAME).symlink_to(bounce)
    before = bounce.read_bytes()
    code, _, err = run("sweep", bounce, "-o", out, "--azimuth", "0", "--elevation", "30", "--workers", "1")
    assert code == 1
    assert "sweep.json: the output would overwrite an input" in err
    assert bounce.read_bytes() == before
    assert sorted(p.name for p in out.iterdir()) == [SWEEP_NAME]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--azimuth", "0:359:1", "--elevation", "0:89:1"], "32,400 lights, over the 10,000"),
        (["--azimuth", ",".join(["1"] * 20_001), "--elevation", "30"], "20,001 values, over the 10,000"),
        (["--azimuth", "0:359.99:0.01", "--elevation", "30"], "at most 10,000 values"),
    ],
    ids=["product", "list", "range"],
)
def test_a_sweep_of_too_many_lights_is_refused_before_any_is_made(tmp_path, run, args, words):
    drawing = tmp_path / "disc.svg"
    drawing.write_text(svg_text('<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="2"/>'))
    code, _, err = run("sweep", drawing, "--seed", "100,100", *args, "-o", tmp_path / "out", "--workers", "1")
    assert code in (1, 2)
    assert words in err
    assert not (tmp_path / "out").exists()


def test_a_jobs_named_lights_are_capped_as_the_command_lines_are(bounce, run, tmp_path, monkeypatch):
    """Refused from the YAML's events, by the key's line, before ten thousand lights are
    composed, built and validated."""
    from svgshade.animation import job

    def reached(what):
        def step(*args, **kwargs):
            raise AssertionError(f"the lights were {what}")

        return step

    monkeypatch.setattr(job._JobSpec, "model_validate", reached("built"))
    monkeypatch.setattr(job._JobLoader, "get_single_node", reached("composed"))
    before = bounce.read_text()
    lights = "".join(f"  - {{name: l{i}, sun: {{azimuth: {i % 360}, elevation: 30}}}}\n" for i in range(10_001))
    bounce.write_text(before + "variations:\n" + lights)
    code, _, err = run("sweep", bounce, "-o", tmp_path / "out", "--workers", "1")
    assert code == 1
    line = before.count("\n") + 1
    assert f"job.yaml:{line}: variations: at most 10,000 lights, not 10,001" in err


@pytest.mark.timed
@pytest.mark.parametrize("answer", ["silence", "garbage", "scheme"])
def test_a_dask_port_that_is_not_a_scheduler_is_one_line_in_time(bounce, tmp_path, run, monkeypatch, answer):
    """A port that accepts and never speaks, one that answers garbage, an unknown scheme:
    each one line within the connect time (Dask's own connect waited for ever on the first,
    tried to allocate exabytes on the second and left a traceback on the last)."""
    import socket
    import threading
    import time

    pytest.importorskip("distributed", reason="Dask is the optional extra svgshade[dask]")
    monkeypatch.setattr("svgshade.apps.cluster.CONNECT_SECONDS", 1.0)
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]
    accepted: list[socket.socket] = []

    def serve() -> None:
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            accepted.append(conn)
            if answer == "garbage":
                with contextlib.suppress(OSError):
                    conn.sendall(b"\x00\xffnot dask" * 1000)

    threading.Thread(target=serve, daemon=True).start()
    address = f"tcp://127.0.0.1:{port}" if answer != "scheme" else f"nosuch://127.0.0.1:{port}"
    start = time.monotonic()
    try:
        code, _, err = run("sweep", bounce, "-o", tmp_path / "out", "--azimuth", "0", "--elevation", "30",
                           "--dask", address)  # fmt: skip
    finally:
        server.close()
        for conn in accepted:
            conn.close()
    assert time.monotonic() - start < 2.0 + 5.0
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert f"cannot reach the Dask scheduler at {address}" in lines[0]
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_a_sweep_keeps_the_jobs_tones_palette_trace_and_soft_edges(bounce, tmp_path):
    """The job's tones, palette colours, trace lines and soft edges travel to the workers with
    the clicks: every light's frames have them."""
    bounce.write_text(bounce.read_text() + "tones: [shadow2, highlight]\npalette: true\ntrace: true\nedge: {soft: 2}\n")
    job = load_job(bounce)
    sun = svgshade.Sun(200, 45)
    swept = sweep(job, [svgshade.Variation("low", sun)], output=tmp_path / "sweep")
    assert swept.carried is not None
    frames = sorted((tmp_path / "sweep" / "low").glob("*.svg"))
    assert len(frames) == 12
    for frame in frames:
        text = frame.read_text()
        assert 'data-tone="shadow2"' in text
        assert "svgshade-trace" in text
        assert "feGaussianBlur" in text
        assert 'data-paint="#e85d4a"' in text


def test_a_sweep_over_palettes_paints_each_light_as_a_sweep_of_that_palettes_job(bounce, tmp_path, run):
    """``--palette day.yaml --palette night.yaml``: two folders a light, each frame byte for
    byte what a sweep of the job with that ``palette:`` writes; sweep.json names the palette."""
    import json

    folder = bounce.parent
    (folder / "day.yaml").write_text('"#e85d4a": {shadow: "#b8402f"}\n')
    (folder / "night.yaml").write_text('"#e85d4a": {shadow: "#5a1f3a"}\n')
    args = ("--azimuth", "90", "--elevation", "35", "--workers", "1")
    code, out, err = run("sweep", bounce, "-o", tmp_path / "both", *args, "--palette", folder / "day.yaml",
                         "--palette", folder / "night.yaml")  # fmt: skip
    assert code == 0, err
    assert "wrote 2 lights x 12 outputs" in out
    index = json.loads((tmp_path / "both" / SWEEP_NAME).read_text())
    assert [(v["name"], v["palette"]) for v in index["variations"]] == [
        ("az090-el35-day", "day"), ("az090-el35-night", "night"),
    ]  # fmt: skip
    for name in ("day", "night"):
        job = folder / f"{name}-job.yaml"
        job.write_text(bounce.read_text() + f"palette: {name}.yaml\n")
        assert run("sweep", job, "-o", tmp_path / name, *args)[0] == 0
        frames = sorted(p.name for p in (tmp_path / name / "az090-el35").glob("*.svg"))
        assert len(frames) == 12
        _same, differ, missing = filecmp.cmpfiles(
            tmp_path / name / "az090-el35", tmp_path / "both" / f"az090-el35-{name}", frames, shallow=False
        )
        assert (differ, missing) == ([], [])
    code, _, err = run("sweep", bounce, "-o", tmp_path / "twice", *args, "--palette", folder / "day.yaml",
                       "--palette", tmp_path / "day.yaml")  # fmt: skip
    assert code == 2
    assert "two palettes named 'day'" in err
    assert not (tmp_path / "twice").exists()
