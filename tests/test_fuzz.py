"""The short fuzz run of `make test`: hypothesis picks the mutations (`make fuzz` runs longer).

Each case must succeed or fail with an InputError: no other exception, no hang.
"""

import random

from fuzz_inputs import case, run_case
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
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


@settings(
    max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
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
        ("job", b"frames: x\n\x00"),
    ]
    for kind, data in cases:
        assert run_case(kind, data, tmp_path) is None, data
