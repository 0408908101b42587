"""Fuzz targets for the SVG reader and the job loader, and a time-bounded fuzzer.

A target passes a case when svgshade either succeeds or raises InputError;
anything else (another exception, a hang past HANG_SECONDS) is a finding.
Cases are mutations of real inputs (the fixtures, the bundled demo files)
with tokens that have hurt SVG and YAML readers before.

    python tests/fuzz_inputs.py --seconds 60     # what `make fuzz` runs
"""

from __future__ import annotations

import argparse
import contextlib
import random
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

import svgshade
from svgshade.job import load_job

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
    """Run one case; return a description of a finding, or None when it passed."""
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(HANG_SECONDS)
    try:
        if kind == "svg":
            path = folder / "case.svg"
            path.write_bytes(data)
            drawing = svgshade.read_svg(path)
            x0, y0, x1, y1 = drawing.bounds
            shades = []
            for seed in (((x0 + x1) / 2, (y0 + y1) / 2), (x0 + (x1 - x0) / 3, y0 + (y1 - y0) / 3)):
                with contextlib.suppress(svgshade.InputError):
                    shades.append(svgshade.build_shade(drawing, svgshade.Sun(135, 40), seed))
            svgshade.write_svg(drawing, shades, folder / "out.svg")
        else:
            path = folder / "job.yaml"
            path.write_bytes(data)
            load_job(path)
        return None
    except svgshade.InputError:
        return None
    except HangError:
        return f"hang: over {HANG_SECONDS} s"
    except Exception:
        return traceback.format_exc(limit=6)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def case(kind: str, seed_index: int, rng: random.Random, edits: int, second_round: bool = False) -> bytes:
    """A mutated input; with ``second_round``, only issue 13's tokens are inserted."""
    if kind == "svg":
        seeds, tokens = SVG_SEEDS, SECOND_ROUND_SVG_TOKENS if second_round else SVG_TOKENS
    else:
        seeds = JOB_SEEDS
        tokens = [t.encode() for t in (SECOND_ROUND_YAML_TOKENS if second_round else YAML_TOKENS)]
    return mutate(seeds[seed_index % len(seeds)].read_bytes(), tokens, rng, edits)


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
            kind = rng.choice(["svg", "job"])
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
