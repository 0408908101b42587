"""Fixtures: files written into tmp_path, and the CLI run in-process; a guard that no test
writes into the checkout.

Tests write only under pytest's temporary folders: hypothesis's home folder is in the
system's temporary folder, pytest's cache is off (``-p no:cacheprovider``), and bytecode goes to
the Makefile's cache under ``.venv`` (``PYTHONPYCACHEPREFIX``) or is not written at all. At
the end of the session, any new file in the checkout fails it.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis.configuration import set_hypothesis_home_dir

from helpers import svg_text
from svgshade_cli.main import main

if sys.pycache_prefix is None:
    # No bytecode cache outside the checkout (the Makefile gives one under .venv): write none,
    # in this process or in the commands the tests start.
    sys.dont_write_bytecode = True
    os.environ["PYTHONDONTWRITEBYTECODE"] = "1"
# Hypothesis's examples and caches, kept between runs, outside the checkout.
set_hypothesis_home_dir(Path(tempfile.gettempdir()) / "svgshade-hypothesis")

CHECKOUT = Path(__file__).resolve().parent.parent
#: Made by installing (make's .venv, setuptools' egg-info), not by the tests.
_INSTALL_PRODUCTS = {".venv", ".git", "svgshade.egg-info"}
_BEFORE = pytest.StashKey[set[str]]()


def _checkout_files() -> set[str]:
    found: set[str] = set()
    for folder, dirs, files in os.walk(CHECKOUT):
        if folder == str(CHECKOUT):
            dirs[:] = [d for d in dirs if d not in _INSTALL_PRODUCTS]
        found.update(os.path.relpath(os.path.join(folder, name), CHECKOUT) for name in files + dirs)
    return found


#: Where ``--regenerate-goldens`` writes (tests/test_golden.py).
GOLDEN = os.path.join("tests", "data", "golden")


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--regenerate-goldens",
        action="store_true",
        help="write the before/after pairs' outputs anew (tests/test_golden.py), after a deliberate change",
    )


def pytest_sessionstart(session: pytest.Session) -> None:
    session.config.stash[_BEFORE] = _checkout_files()


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    before: set[str] = session.config.stash[_BEFORE]
    new = sorted(_checkout_files() - before)
    if os.environ.get("SVGSHADE_WRITE_DOCS"):  # `make docs`: the README's pictures, asked for
        new = [n for n in new if not n.startswith("docs" + os.sep)]
    if session.config.getoption("--regenerate-goldens"):  # asked for, too
        new = [n for n in new if not n.startswith(GOLDEN)]
    if new:
        print(f"\ntests wrote into the checkout: {', '.join(new[:10])}", file=sys.stderr)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


@pytest.fixture
def write_svg_file(tmp_path):
    """Write an SVG document built from ``body`` into tmp_path and return its path."""

    def write(body: str, name: str = "in.svg", **kwargs) -> Path:
        path = tmp_path / name
        path.write_text(svg_text(body, **kwargs), encoding="utf-8")
        return path

    return write


@pytest.fixture
def run(capsys):
    """Run the CLI in-process: returns (exit code, stdout, stderr)."""

    def invoke(*args: str) -> tuple[int, str, str]:
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return invoke
