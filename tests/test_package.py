"""A plain (non-editable) install carries the bundled drawing, job and frames."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
#: Not sources: what installing, testing and linting leave in a checkout.
NOT_SOURCE = shutil.ignore_patterns(".venv", ".git", "build", "*.egg-info", "__pycache__", ".*_cache", ".hypothesis")


@pytest.mark.process
def test_the_wheel_holds_the_package_data(tmp_path):
    # Built from a copy: setuptools writes build/ and egg-info into the tree it builds.
    source = tmp_path / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCE)
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(source)],
        check=True,
        capture_output=True,
    )
    (wheel,) = tmp_path.glob("svgshade-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "svgshade/data/snowman.svg" in names
    assert "svgshade/data/bounce/job.yaml" in names
    assert "svgshade/data/bounce/night.yaml" in names
    assert {f"svgshade/data/bounce/frames/ball_{i:02d}.svg" for i in range(1, 13)} <= names
    assert {f"svgshade/data/studio/{name}" for name in ("index.html", "studio.js", "studio.css")} <= names
    assert {f"svgshade/data/inkscape/{name}" for name in ("svgshade_shade.inx", "svgshade_animation.inx",
                                                           "svgshade_inkscape.py")} <= names  # fmt: skip
    assert "svgshade_cli/main.py" in names
    floors = ("io/reader", "geometry/areas", "shading/engine", "shading/equations", "animation/animate", "apps/studio")
    assert {f"svgshade/{module}.py" for module in floors} <= names
    assert not any(n.startswith("cli/") for n in names)
