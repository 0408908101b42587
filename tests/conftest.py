"""Fixtures: files written into tmp_path, and the CLI run in-process."""

from __future__ import annotations

from pathlib import Path

import pytest

from helpers import svg_text
from svgshade_cli.main import main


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
