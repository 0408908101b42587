"""Fuzz targets for what svgshade reads from others, and a time-bounded fuzzer.

The targets (``KINDS``): the SVG reader, the job loader, an earlier run's ``report.json``
(read and reused by a rerun), the studio's WebSocket messages, and a sweep's lights (a
job's ``variations:`` and the command line's ranges). A target passes a case when svgshade
either succeeds or raises InputError (the studio: answers, never raises); anything else
(another exception, a hang past HANG_SECONDS) is a finding. Cases are mutations of real
inputs (the fixtures, the bundled demo files, a run's own report, the page's own messages)
with tokens that have hurt readers of SVG, YAML and JSON before.

    python tests/fuzz_inputs.py --seconds 60     # what `make fuzz` runs
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import functools
import json
import random
import shutil
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

import typer

import svgshade
from svgshade.animation.animate import run_job
from svgshade.animation.job import load_job
from svgshade.apps.studio import Session
from svgshade.apps.studio_server import _Live
from svgshade.apps.variations import Variation, sweep, variation_name
from svgshade_cli.sweep import _axis

ROOT = Path(__file__).resolve().parent.parent

HANG_SECONDS = 20

SVG_SEEDS = [*sorted((ROOT / "fixtures").rglob("*.svg")), ROOT / "svgshade" / "data" / "snowman.svg"]
JOB_SEEDS = [ROOT / "svgshade" / "data" / "bounce" / "job.yaml"]

SVG_TOKENS = [
    b"<g>",
    b"</g>",
    b'<g transform="scale(0)">',
    b' transform="matrix(1e300 0 0 1 0 0)"',
    b' transform="rotate(',
    b'<!DOCTYPE svg [<!ENTITY x "yy">]>',
    b"&x;",
    b"&#0;",
    b"&#xFFFF;",
    b"NaN",
    b"1e308",
    b"-1e400",
    b"inf",
    b"0",
    b'<use href="#a"/>',
    b' id="a"',
    b'<path d="',
    b'"/>',
    b"M0,0",
    b" L",
    b" A 5 5 0 1 1 ",
    b"Z",
    b" C1e9,1e9 -1e9,-1e9 ",
    b"<![CDATA[",
    b"]]>",
    b'<?xml version="1.0"?>',
    b"\x00",
    b"\xff\xfe",
    b' style="display:none"',
    b' stroke-width="1e9"',
    b' inkscape:groupmode="layer" inkscape:label="svgshade"',
    b'<circle r="0"/>',
    b"<style>*{stroke:#000}</style>",
    b'<image href="file:///etc/passwd"/>',
    b"<!--",
    b"-->",
    b"<svg>",
    b"</svg>",
    b'viewBox="0 0 0 0"',
    b' r="-5"',
]
#: Issue 13's classes: references as svgelements follows them, expanding content, tiny
#: arcs, what outputs must not carry.
SECOND_ROUND_SVG_TOKENS = [
    b'<use href="xa"/>',
    b'<use xlink:href="?a" href=""/>',
    b'<g id="b"><use href="#a"/><use href="#a"/><use href="#a"/></g><use href="#b"/><use href="#b"/>',
    b" A 1e-320 1e-320 0 1 1 ",
    b" a1e-200,2e-200 0 0110,10",
    b'<image href="data:image/png;base64,' + b"A" * 2000 + b'"/>',
    b"<style>" + b".x{fill:red}" * 50 + b"</style>",
    b'<xi:include xmlns:xi="http://www.w3.org/2001/XInclude" href="file:///etc/passwd"/>',
    b'<?xml-stylesheet href="http://example.invalid/a.css"?>',
    b'<!DOCTYPE svg SYSTEM "http://example.invalid/a.dtd">',
    b' clip-path="url(#a)"',
    b"9" * 400,
    b'viewBox="0 0 1e-14 1e-14"',
    b"\x1b[2J",
]
SECOND_ROUND_YAML_TOKENS = [
    "output: a\noutput: b\n",
    "[" * 200,
    "9" * 5000,
    "azimuth: 1.0e+308",
    "point: [1.0e+300, 0, 1]",
    "review_below: 2",
    "output: ../../x",
    "frames: [/dev/zero]",
    "frames: {layers: /dev/zero}",
]
SVG_TOKENS += SECOND_ROUND_SVG_TOKENS

YAML_TOKENS = [
    "frames:",
    "output:",
    "light:",
    "shades:",
    "- ",
    "{",
    "}",
    "[",
    "]",
    ": ",
    "\n",
    "  ",
    "&a",
    "*a",
    "!!python/object:os.system",
    "keyframes:",
    "frame: 0",
    "frame: -1",
    "at: [1]",
    "at: [nan, 1]",
    "sun:",
    "point: [1, 2]",
    "elevation: 100",
    "~",
    "null",
    "'",
    '"',
    "\t",
    "1e999",
    "layers:",
    "concave: maybe",
    "name:",
    "seeds:",
    "drags:",
    "from:",
    "to:",
    "\x00",
    *SECOND_ROUND_YAML_TOKENS,
]


#: Issue 24's classes: JSON from strangers (a report, a WebSocket message) and sweep lights.
JSON_TOKENS = [
    b"{",
    b"}",
    b"[",
    b"]",
    b",",
    b":",
    b'"',
    b"NaN",
    b"Infinity",
    b"-Infinity",
    b"1e999",
    b"-1",
    b"0",
    b"1.5",
    b"null",
    b"true",
    b'"lost"',
    b'"confidence": ',
    b'"frame": ',
    b'"points": [[1e308, -1e308]]',
    b'"points": [[1]]',
    b'"name": "s1"',
    b'"op": "save"',
    b'"op": "place"',
    b'"op": "join"',
    b'"light": {"point": [0, 0, 0]}',
    b"[" * 200,
    b"9" * 5000,
    b"\\u0000",
    b"\x00",
    b"\xff",
]
SWEEP_TOKENS = [
    "variations:",
    "sun:",
    "point:",
    "azimuth:",
    "elevation:",
    "{from: 0, to: 1e9, step: 1e-9}",
    "{from: 5, to: 0, step: 1}",
    "step: 0",
    "step: -1",
    "[[1, 2, 3], [1, 2, 3]]",
    "- {name: a, sun: {azimuth: 1, elevation: 2}}",
    "- {name: a, point: [0, 0, 0]}",
    "name: ../x",
    "name: /etc",
    "name: ''",
    "1e999",
    ":",
    ",",
    "-",
]
AXIS_SEEDS = ["0:315:45", "25,50", "10", "0:360:0.5"]
AXIS_TOKENS = [":", ",", "-", "1e308", "1e-308", "inf", "nan", "0", ".", " ", "9" * 400, ",,,,", "1e9"]
#: A job of one small drawing, two frames: what the report, sweep and studio targets work on.
TINY_DRAWING = (
    '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 200">'
    '<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000" stroke-width="4"/>'
    '<circle cx="120" cy="80" r="10" fill="#000"/></svg>'
)
TINY_JOB = """frames: f_*.svg
output: out
light: {sun: {azimuth: 135, elevation: 40}}
shades: [{name: s1, seeds: [{frame: 1, at: [80, 120]}]}]
variations:
  sun: {azimuth: {from: 0, to: 90, step: 45}, elevation: [25, 50]}
"""
#: The page's own messages (studio.js), one of each op.
MESSAGES = [
    {"op": "hello", "frame": 1},
    {"op": "view", "frame": 1},
    {"op": "add", "frame": 1, "kind": "seed", "points": [[80, 120]]},
    {"op": "add", "frame": 1, "kind": "shadow", "points": [[70, 100], [90, 140]]},
    {"op": "place", "frame": 1, "name": "s1", "points": [[90, 130]]},
    {"op": "join", "frame": 1, "name": "s1", "points": [[120, 80]]},
    {"op": "paint", "frame": 1, "name": "s1", "color": "#223344", "opacity": 0.5},
    {"op": "light", "frame": 1, "light": {"sun": {"azimuth": 200, "elevation": 30}}},
    {"op": "key", "frame": 2},
    {"op": "unkey", "frame": 2},
    {"op": "safe", "frame": 1, "on": True},
    {"op": "creases", "frame": 1, "on": True},
    {"op": "parts", "frame": 1, "on": True},
    {"op": "accept", "frame": 1},
    {"op": "reject", "frame": 2},
    {"op": "accept_rest", "frame": 1},
    {"op": "delete", "frame": 1, "name": "s1"},
    {"op": "save", "frame": 1},
]


def tiny_job(folder: Path) -> Path:
    """The tiny job's two frames and job file, written into ``folder``; its path."""
    folder.mkdir(parents=True, exist_ok=True)
    for number in (1, 2):
        (folder / f"f_{number}.svg").write_text(TINY_DRAWING)
    (folder / "job.yaml").write_text(TINY_JOB)
    return folder / "job.yaml"


@functools.cache
def _report_seed() -> bytes:
    """The tiny job's own report.json: what a rerun finds and reuses."""
    with tempfile.TemporaryDirectory() as tmp:
        return run_job(load_job(tiny_job(Path(tmp)))).report.read_bytes()


@functools.cache
def _live() -> _Live:
    """One studio session on the tiny job, kept across cases as a page's would be."""
    folder = Path(tempfile.mkdtemp(prefix="svgshade-fuzz-studio-"))
    atexit.register(shutil.rmtree, folder, True)
    return _Live(Session.open(tiny_job(folder)))


def mutate(data: bytes, tokens: list[bytes], rng: random.Random, count: int) -> bytes:
    """Apply ``count`` random edits: flip, delete, duplicate, or insert a token."""
    out = bytearray(data)
    for _ in range(count):
        op = rng.randrange(4)
        at = rng.randrange(len(out) + 1)
        if op == 0 and out:
            out[min(at, len(out) - 1)] = rng.randrange(256)
        elif op == 1 and out:
            del out[at : at + rng.randrange(1, 64)]
        elif op == 2 and out:
            piece = out[at : at + rng.randrange(1, 256)]
            out[at:at] = piece * rng.randrange(1, 4)
        else:
            out[at:at] = rng.choice(tokens)
    return bytes(out)


class HangError(Exception):
    pass


def _alarm(signum, frame):
    raise HangError()


def run_case(kind: str, data: bytes, folder: Path) -> str | None:
    """Run one case of ``kind`` (one of :data:`KINDS`); return a description of a finding,
    or None when it passed."""
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(HANG_SECONDS)
    try:
        TARGETS[kind](data, folder)
        return None
    except (svgshade.InputError, typer.BadParameter):
        return None
    except HangError:
        return f"hang: over {HANG_SECONDS} s"
    except Exception:
        return traceback.format_exc(limit=6)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _svg_target(data: bytes, folder: Path) -> None:
    path = folder / "case.svg"
    path.write_bytes(data)
    drawing = svgshade.read_svg(path)
    x0, y0, x1, y1 = drawing.bounds
    shades = []
    for seed in (((x0 + x1) / 2, (y0 + y1) / 2), (x0 + (x1 - x0) / 3, y0 + (y1 - y0) / 3)):
        with contextlib.suppress(svgshade.InputError):
            shades.append(svgshade.build_shade(drawing, svgshade.Sun(135, 40), seed))
    svgshade.write_svg(drawing, shades, folder / "out.svg")


def _job_target(data: bytes, folder: Path) -> None:
    if not (folder / "frames").exists():  # the bundled job's frames, so that it can resolve
        shutil.copytree(JOB_SEEDS[0].parent / "frames", folder / "frames")
    path = folder / "job.yaml"
    path.write_bytes(data)
    load_job(path)


def _report_target(data: bytes, folder: Path) -> None:
    """A rerun of the tiny job with this report.json beside its outputs: read, and where it
    passes validation, reused."""
    job = tiny_job(folder / "report-case")
    (job.parent / "out").mkdir(exist_ok=True)
    (job.parent / "out" / "report.json").write_bytes(data)
    run_job(load_job(job), warn=lambda message: None)


def _message_target(data: bytes, folder: Path) -> None:
    """One WebSocket message: the studio must answer it (JSON with ``ok``), never raise."""
    answer = json.loads(_live().answer(data.decode("utf-8", "replace")))
    if not isinstance(answer.get("ok"), bool):
        raise AssertionError(f"an answer without ok: {answer}")


#: Sweeps of more lights than this are checked but not shaded (a case must stay quick).
MAX_FUZZED_LIGHTS = 8


def _sweep_target(data: bytes, folder: Path) -> None:
    """A sweep's lights: the first line is a command-line ``--azimuth`` range, the rest the
    tiny job's text (its ``variations:`` mutated). Lights parsed, outputs checked, and a few
    lights shaded."""
    axis, _, text = data.partition(b"\n")
    with contextlib.suppress(typer.BadParameter, svgshade.InputError):
        _axis(axis.decode("utf-8", "replace"), "--azimuth")
    job_file = tiny_job(folder / "sweep-case")
    job_file.write_bytes(text)
    job = load_job(job_file)
    lights = [Variation(name or variation_name(light), light) for name, light in job.variations]
    if not lights or len(lights) > MAX_FUZZED_LIGHTS:
        return
    sweep(job, lights, output=folder / "sweep-case" / "lights", warn=lambda message: None)


TARGETS = {
    "svg": _svg_target,
    "job": _job_target,
    "report": _report_target,
    "message": _message_target,
    "sweep": _sweep_target,
}
KINDS = list(TARGETS)


def case(kind: str, seed_index: int, rng: random.Random, edits: int, second_round: bool = False) -> bytes:
    """A mutated input; with ``second_round``, only issue 13's tokens are inserted."""
    if kind == "svg":
        seeds, tokens = SVG_SEEDS, SECOND_ROUND_SVG_TOKENS if second_round else SVG_TOKENS
        return mutate(seeds[seed_index % len(seeds)].read_bytes(), tokens, rng, edits)
    if kind == "job":
        tokens = [t.encode() for t in (SECOND_ROUND_YAML_TOKENS if second_round else YAML_TOKENS)]
        return mutate(JOB_SEEDS[seed_index % len(JOB_SEEDS)].read_bytes(), tokens, rng, edits)
    if kind == "report":
        return mutate(_report_seed(), JSON_TOKENS, rng, edits)
    if kind == "message":
        return mutate(json.dumps(MESSAGES[seed_index % len(MESSAGES)]).encode(), JSON_TOKENS, rng, edits)
    axis = mutate(AXIS_SEEDS[seed_index % len(AXIS_SEEDS)].encode(), [t.encode() for t in AXIS_TOKENS], rng, edits)
    if seed_index % 2:  # well-formed YAML with hostile values
        job = (TINY_JOB.split("variations:")[0] + _variations_text(rng)).encode()
    else:
        job = mutate(TINY_JOB.encode(), [t.encode() for t in SWEEP_TOKENS], rng, edits)
    return axis.replace(b"\n", b" ") + b"\n" + job


SWEEP_NUMBERS = ["0", "1", "-1", "45", "90", "91", "-90", "0.5", "1e-9", "1e9", "1.0e+308", "3600000", "-0", ".nan"]
SWEEP_NAMES = ["a", "a", "..", "../up", "/abs", "''", "f_1.svg", "out", "sweep.json", "x" * 300, "'a/b'", "'\\n'"]


def _variations_text(rng: random.Random) -> str:
    """A ``variations:`` block that parses, with values from the edges."""

    def n() -> str:
        return rng.choice(SWEEP_NUMBERS)

    form = rng.randrange(3)
    if form == 0:
        return f"variations:\n  sun: {{azimuth: {{from: {n()}, to: {n()}, step: {n()}}}, elevation: [{n()}, {n()}]}}\n"
    if form == 1:
        return (
            "variations:\n  point: [" + ", ".join(f"[{n()}, {n()}, {n()}]" for _ in range(rng.randrange(1, 4))) + "]\n"
        )
    lights = "".join(
        f"  - {{name: {rng.choice(SWEEP_NAMES)}, sun: {{azimuth: {n()}, elevation: {n()}}}}}\n"
        for _ in range(rng.randrange(1, 4))
    )
    return "variations:\n" + lights


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=int(time.time()))
    args = parser.parse_args()
    rng = random.Random(args.seed)
    findings, cases = 0, 0
    deadline = time.monotonic() + args.seconds
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        while time.monotonic() < deadline:
            kind = rng.choice(KINDS)
            data = case(kind, rng.randrange(1000), rng, rng.choice([1, 1, 1, 2, 3, 6, 12]))
            problem = run_case(kind, data, folder)
            cases += 1
            if problem:
                findings += 1
                keep = ROOT / "fuzz-findings"
                keep.mkdir(exist_ok=True)
                (keep / f"{kind}-{findings}.bin").write_bytes(data)
                print(f"finding {findings} ({kind}):\n{problem}", file=sys.stderr)
    print(f"fuzzed {cases} cases in {args.seconds:g} s (seed {args.seed}): {findings} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
