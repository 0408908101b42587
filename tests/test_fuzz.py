"""The short fuzz run of `make test`: hypothesis picks the mutations (`make fuzz` runs longer).

Each case must succeed or fail with an InputError: no other exception, no hang.
"""

import random

import pytest
from fuzz_inputs import TINY_JOB, case, run_case, tiny_job
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from helpers import examples


@pytest.mark.property
@settings(
    max_examples=examples(150),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    kind=st.sampled_from(["svg", "job"]),
    seed_file=st.integers(0, 1000),
    salt=st.integers(0, 2**32),
    edits=st.sampled_from([1, 1, 2, 3, 6, 12]),
)
def test_mutated_inputs_never_crash_or_hang(tmp_path_factory, kind, seed_file, salt, edits):
    folder = tmp_path_factory.mktemp("fuzz")
    data = case(kind, seed_file, random.Random(salt), edits)
    assert run_case(kind, data, folder) is None


@pytest.mark.property
@settings(
    max_examples=examples(80),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    kind=st.sampled_from(["svg", "job"]),
    seed_file=st.integers(0, 1000),
    salt=st.integers(0, 2**32),
    edits=st.sampled_from([1, 2, 3, 6]),
)
def test_the_second_rounds_classes_never_crash_or_hang(tmp_path_factory, kind, seed_file, salt, edits):
    """Issue 13's classes alone: references, expanding content, tiny arcs, what outputs must not carry."""
    folder = tmp_path_factory.mktemp("fuzz2")
    data = case(kind, seed_file, random.Random(salt), edits, second_round=True)
    assert run_case(kind, data, folder) is None


@pytest.mark.property
@settings(
    max_examples=examples(60),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    kind=st.sampled_from(["report", "message", "sweep"]),
    seed_file=st.integers(0, 1000),
    salt=st.integers(0, 2**32),
    edits=st.sampled_from([1, 2, 3, 6]),
)
def test_the_third_rounds_classes_never_crash_or_hang(tmp_path_factory, kind, seed_file, salt, edits):
    """Issue 24's classes: an earlier run's report.json reused, the studio's WebSocket
    messages, a sweep's lights (a job's variations and the command line's ranges)."""
    folder = tmp_path_factory.mktemp("fuzz3")
    data = case(kind, seed_file, random.Random(salt), edits)
    assert run_case(kind, data, folder) is None


def test_a_broken_target_is_a_finding(tmp_path):
    """The harness can fail (an exception other than InputError is a finding), and the
    page's own message and a good sweep pass."""
    assert run_case("message", b'{"op": "hello"}', tmp_path) is None
    assert run_case("nonsense", b"", tmp_path) is not None  # a KeyError is a finding
    assert run_case("sweep", b"0:315:45\n" + tiny_job(tmp_path / "j").read_bytes(), tmp_path) is None


def test_the_findings_so_far_stay_fixed(tmp_path):
    """Inputs the fuzzer found crashing, kept as regressions."""
    cases = [
        (
            "svg",
            b'<svg xmlns="http://www.w3.org/2000/svg" width="128" height="g" viewBox="0 0 128 '
            b'128"><circle r="5"/></svg>',
        ),
        ("svg", b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 M0,072 72"><circle r="5"/></svg>'),
        (
            "svg",
            b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1e308 1e308"><circle r="5" stroke="#000"/></svg>',
        ),
        (
            "svg",
            b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path d="M1,1 C" '
            b'stroke="#000"/><path d="C1,2 3,4 5,6"/></svg>',
        ),
        (
            "svg",
            b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><circle r="3" cx="5" '
            b'cy="5" stroke="#000" stroke-width="1e400"/></svg>',
        ),
        # A relative namespace URI: C14N (the byte-for-byte writer's check) refuses it.
        (
            "svg",
            b'<svg xmlns="http://www.w3.org/2000/svg" xmlns:a="rel/ns" viewBox="0 0 200 200">'
            b'<circle cx="100" cy="100" r="60" fill="#ffe" stroke="#000"/></svg>',
        ),
        ("job", b"frames: &a [*a]\noutput: o\n"),
        # A range whose count is infinite (OverflowError from math.floor).
        (
            "sweep",
            b"0\n" + TINY_JOB.split("variations:")[0].encode() + b"variations:\n  sun: {azimuth: "
            b"{from: -1.0e+308, to: 1.0e+308, step: 0.5}, elevation: 45}\n",
        ),
        # A light named longer than a file name may be (OSError from is_dir).
        (
            "sweep",
            b"0\n"
            + TINY_JOB.split("variations:")[0].encode()
            + b"variations:\n  - {name: "
            + b"x" * 300
            + b", sun: {azimuth: 1, elevation: 2}}\n",
        ),
        ("job", b"frames: x\n\x00"),
    ]
    for kind, data in cases:
        assert run_case(kind, data, tmp_path) is None, data
