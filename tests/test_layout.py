"""The package's layout: stages as floors, each importing only the floors below it, with
one-way imports between modules and never the command line.

Every import counts, those under ``if TYPE_CHECKING:`` too: a type named from a floor above
is an arrow running back up all the same.
"""

from __future__ import annotations

import ast
import functools
import re
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "svgshade"

#: Each floor's subpackage, bottom first ("" is the package itself: the plain values).
FLOORS = ("", "io", "geometry", "shading", "animation", "apps")


def _module_name(path: Path) -> str:
    """``svgshade.sub.module`` for a path under the package (the package's ``__init__``
    named by its folder)."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    """The svgshade modules a module imports, by full name."""
    tree = ast.parse(path.read_text())
    package = _module_name(path) if path.name == "__init__.py" else _module_name(path).rpartition(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
            assert not any(n.startswith("svgshade_cli") for n in names), f"{path.name} imports the CLI"
        if isinstance(node, ast.ImportFrom) and node.level > 0:
            base = package.split(".")
            base = base[: len(base) - (node.level - 1)]
            if node.module:
                found.add(".".join([*base, node.module]))
            else:  # from . import module
                found.update(".".join([*base, a.name]) for a in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("svgshade"):
            found.add(node.module or "")
    return found


MODULES = {_module_name(p): p for p in PACKAGE.rglob("*.py") if "data" not in p.relative_to(PACKAGE).parts}


@functools.cache
def import_graph() -> dict[str, set[str]]:
    """Each module's svgshade imports, by full name: parsed when a test first asks (not as
    this file is collected, in every test worker)."""
    return {name: {m for m in _imports(path) if m in MODULES} for name, path in MODULES.items()}


def floor_of(module: str) -> int:
    """The floor a module lives on: its subpackage's place in :data:`FLOORS`."""
    parts = module.split(".")
    sub = parts[1] if len(parts) > 2 or (len(parts) == 2 and parts[1] in FLOORS) else ""
    return FLOORS.index(sub)


def test_every_module_lives_on_a_floor():
    stray = [m for m in MODULES if len(m.split(".")) > 3 or (len(m.split(".")) == 3 and m.split(".")[1] not in FLOORS)]
    assert not stray
    assert {p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__"} == {*FLOORS[1:], "data"}


def test_no_module_imports_a_floor_above_its_own():
    upward = [
        f"{m} (floor {floor_of(m)}) imports {d} (floor {floor_of(d)})"
        for m, deps in import_graph().items()
        if m != "svgshade"  # the package's lazy exports name every floor
        for d in deps
        if floor_of(d) > floor_of(m)
    ]
    assert not upward


def test_the_modules_import_one_way():
    try:
        order = list(TopologicalSorter(import_graph()).static_order())
    except CycleError as exc:
        pytest.fail(f"an import cycle: {exc.args[1]}")
    assert set(order) >= set(import_graph())


def test_each_floor_says_its_place_in_the_flow():
    for sub in FLOORS[1:]:
        doc = ast.get_docstring(ast.parse((PACKAGE / sub / "__init__.py").read_text()))
        assert doc is not None
        assert doc.startswith(f"Floor {FLOORS.index(sub)}, ")


def test_a_newcomer_finds_the_shade_and_eq1_from_the_folder_listing():
    assert (PACKAGE / "shading" / "engine.py").exists()  # where a shade is built
    assert "def shaded_share" in (PACKAGE / "shading" / "equations.py").read_text()  # where Eq. 1 lives


def test_eq1_is_written_once():
    """No module but the equations computes Eq. 1's share ``(1 - cos theta) / 2`` itself."""
    written = [
        name
        for name, path in MODULES.items()
        if name != "svgshade.shading.equations" and re.search(r"1(\.0)? - (math|np)\.cos\(", path.read_text())
    ]
    assert not written


@pytest.mark.parametrize(
    ("module", "must_not_import"),
    [
        ("svgshade.animation.job", "svgshade.io.writer"),  # a job's paint is paint.Paint
        ("svgshade.io.writer", "svgshade.io.reader"),  # layer names live in layers
        ("svgshade.io.writer", "svgshade.shading.engine"),  # the writer draws Drawn items
        ("svgshade.drawing", "svgshade.geometry.areas"),  # the data model comes first
        ("svgshade.geometry.visible", "svgshade.geometry.areas"),
    ],
)
def test_named_modules_stay_apart(module, must_not_import):
    assert must_not_import not in import_graph()[module]


#: Modules a test reaches other than by importing them, and how.
REACHED_OTHERWISE = {
    "svgshade.drawing": "through svgshade.Drawing and svgshade.read_svg, the package's own exports",
}


@functools.cache
def parsed_tests() -> dict[Path, ast.Module]:
    """Every module of the tests, parsed once for the tests that read them."""
    return {path: ast.parse(path.read_text()) for path in sorted(Path(__file__).resolve().parent.glob("*.py"))}


def test_every_stage_module_is_imported_by_a_test():
    """Each module has tests of its own (``tests/test_stages.py`` holds those of modules no
    other test needs): a module only reached through the command line is tested by chance."""
    imported: set[str] = set()
    for module in parsed_tests().values():
        for node in ast.walk(module):
            if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("svgshade"):
                imported.add(node.module or "")
                imported.update(f"{node.module}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Import):
                imported.update(a.name for a in node.names)
    stages = [m for m, p in MODULES.items() if p.name != "__init__.py"]
    untested = [m for m in stages if m not in imported and m not in REACHED_OTHERWISE]
    assert not untested, f"no test imports {untested}"


_CLOCKS = {"monotonic", "perf_counter", "time", "process_time"}


def _reads_a_clock(node: ast.AST) -> bool:
    return any(
        isinstance(n, ast.Call) and isinstance(n.func, ast.Attribute) and n.func.attr in _CLOCKS
        and isinstance(n.func.value, ast.Name) and n.func.value.id == "time"
        for n in ast.walk(node)
    )  # fmt: skip


def _marks(decorators: list[ast.expr]) -> set[str]:
    found = set()
    for d in decorators:
        target = d.func if isinstance(d, ast.Call) else d
        if isinstance(target, ast.Attribute):
            found.add(target.attr)
    return found


def test_make_test_asserts_on_no_clock():
    """Wall-clock asserts live in the benchmarks and the ``timed`` and ``process`` tiers of
    ``make test-slow``: on a busy machine a timing is no verdict on behaviour."""
    timing = []
    for path, module in parsed_tests().items():
        if not path.name.startswith("test_"):
            continue
        tiered = {
            m.attr
            for node in module.body
            if isinstance(node, ast.Assign)
            and any(isinstance(t, ast.Name) and t.id == "pytestmark" for t in node.targets)
            for m in ast.walk(node.value)
            if isinstance(m, ast.Attribute)
        }
        for node in ast.walk(module):
            if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
                if (_marks(node.decorator_list) | tiered) & {"process", "timed"}:
                    continue
                if any(isinstance(a, ast.Assert) and _reads_a_clock(a) for a in ast.walk(node)):
                    timing.append(f"{path.name}::{node.name}")
    assert not timing, f"wall-clock asserts in make test: {timing}"
