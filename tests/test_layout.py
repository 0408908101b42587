"""The package's layout: one-way imports between its modules, and never the command line.

Imports under ``if TYPE_CHECKING:`` are for annotations only and do not count.
"""

from __future__ import annotations

import ast
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "svgshade"


def _imports(path: Path) -> set[str]:
    """The svgshade modules a module imports at run time (relative imports)."""
    tree = ast.parse(path.read_text())
    type_only = {
        id(node)
        for block in ast.walk(tree)
        if isinstance(block, ast.If) and "TYPE_CHECKING" in ast.unparse(block.test)
        for node in ast.walk(block)
    }
    found = set()
    for node in ast.walk(tree):
        if id(node) in type_only:
            continue
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            found.add(node.module or "")
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
            assert not any(n.startswith("svgshade_cli") for n in names), f"{path.name} imports the CLI"
    return {m.split(".")[0] for m in found if m}


GRAPH = {p.stem: _imports(p) for p in PACKAGE.glob("*.py") if p.stem != "__init__"}


def test_the_modules_import_one_way():
    try:
        order = list(TopologicalSorter(GRAPH).static_order())
    except CycleError as exc:
        pytest.fail(f"an import cycle: {exc.args[1]}")
    assert set(order) >= set(GRAPH)


@pytest.mark.parametrize(
    ("module", "must_not_import"),
    [
        ("job", "writer"),  # a job's paint is paint.Paint
        ("writer", "reader"),  # layer names live in layers
        ("reader", "areas"),  # the reader flattens; areas come after it
        ("drawing", "areas"),  # the data model comes first
        ("engine", "writer"),
        ("visible", "areas"),
    ],
)
def test_the_layers_named_in_issue_12_stay_apart(module, must_not_import):
    assert must_not_import not in GRAPH[module]
