"""The Inkscape extension run in the test's own process, and the svgshade command it starts.

The extension runs ``svgshade`` as a process (``subprocess.run``), as Inkscape runs the
extension. Tests of what the extension makes of a document (the arguments it builds, the
layer it takes back) need not pay two process starts each: :func:`effect_output` runs the
effect as inkex's tester does, with :class:`InProcessSubprocess` standing in for the
extension's ``subprocess`` module, so the same command line goes through the CLI's
``main``. The process boundary itself is tested by the ``process`` tests (the script as
Inkscape runs it; a real Inkscape).
"""

from __future__ import annotations

import functools
import importlib.util
import io
import subprocess
from collections.abc import Sequence
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

from svgshade_cli.main import main

SCRIPT = Path(__file__).resolve().parent.parent / "svgshade" / "data" / "inkscape" / "svgshade_inkscape.py"


@functools.cache
def extension() -> ModuleType:
    """The extension's script, imported as Inkscape's interpreter would run it."""
    spec = importlib.util.spec_from_file_location("svgshade_inkscape", SCRIPT)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    # inkex sets numpy to raise on invalid values when imported (inkex/paths): the errstate
    # keeps that to the import, not to every test this worker runs afterwards.
    with np.errstate():
        spec.loader.exec_module(module)
    return module


class InProcessSubprocess:
    """The part of :mod:`subprocess` the extension uses: ``run`` and ``TimeoutExpired``."""

    TimeoutExpired = subprocess.TimeoutExpired

    @staticmethod
    def run(args: Sequence[str], **_: Any) -> subprocess.CompletedProcess[str]:
        """``args`` as the extension builds them (the command, then its arguments), run by
        ``main``: its exit status and what it printed, as text."""
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            code = main([str(a) for a in args[1:]])
        return subprocess.CompletedProcess(list(args), code, out.getvalue(), err.getvalue())


def effect_output(*args: object) -> bytes:
    """The document the extension writes for ``args`` (its options, then the input file),
    run in this process with svgshade in it too."""
    module = extension()
    written = io.BytesIO()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(module, "subprocess", InProcessSubprocess)
        module.ShadeExtension().run([str(a) for a in args], output=written)
    return written.getvalue()
