"""The package's layout rules (docs/architecture.md): no import cycle, imports one way, small modules.

Imports are read from the source with ``ast`` (every ``import`` statement, function-level ones
included, since a lazy import is still a dependency), not by importing anything.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "rs_panda_grasp"
#: Modules with a command line that are libraries too: training writes its stage records with provenance's
#: record_environment; its command line only reads them.
LIBRARIES_WITH_A_COMMAND = {"rs_panda_grasp.provenance"}
#: What the task layer may import: itself, the reward terms and the controller.
TASK_LAYER = ("rs_panda_grasp.tasks", "rs_panda_grasp.rewards", "rs_panda_grasp.controllers")
MAX_LINES = 400


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def _imports(path: Path, modules: dict[str, Path]) -> set[str]:
    """The package's modules that ``path`` imports (a name imported from a package counts as its
    submodule when there is one, else as the package)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.split(".")[0] == "rs_panda_grasp")
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0 and node.module.split(".")[0] == "rs_panda_grasp":
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                found.add(sub if sub in modules else node.module)
    return {m for m in found if m in modules}


def _graph() -> dict[str, set[str]]:
    modules = _modules()
    return {name: _imports(path, modules) - {name} for name, path in modules.items()}


def test_no_import_cycle():
    graph = _graph()
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycle = stack[stack.index(nxt):] + [nxt]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node)


def test_tasks_import_nothing_of_training_or_the_script():
    graph = _graph()
    for name, imported in graph.items():
        if name.startswith("rs_panda_grasp.tasks"):
            outside = sorted(m for m in imported if not m.startswith(TASK_LAYER))
            assert not outside, f"{name} imports {outside}"


def _command_lines() -> set[str]:
    """Every module that runs as ``python -m`` (an ``if __name__ == "__main__":`` statement), found, not listed."""
    def runs_as_main(path: Path) -> bool:
        return any(isinstance(node, ast.If) and isinstance(node.test, ast.Compare) and isinstance(node.test.left, ast.Name)
                   and node.test.left.id == "__name__" for node in ast.parse(path.read_text()).body)

    return {name for name, path in _modules().items() if runs_as_main(path)}


def test_training_imports_no_command_line_module():
    graph = _graph()
    clis = _command_lines() - LIBRARIES_WITH_A_COMMAND
    assert {"rs_panda_grasp.curriculum", "rs_panda_grasp.evaluate", "rs_panda_grasp.tasks.gallery"} <= clis  # found, not listed
    for name, imported in graph.items():
        if name.startswith("rs_panda_grasp.training"):
            assert not imported & clis, f"{name} imports {sorted(imported & clis)}"


def test_no_module_over_400_lines():
    long = {name: n for name, path in _modules().items() if (n := len(path.read_text().splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def test_architecture_map_names_every_module():
    """docs/architecture.md is the code's map: a module it does not name is one a reader cannot place."""
    text = (PACKAGE.parent / "docs" / "architecture.md").read_text()
    unnamed = sorted(
        str(p.relative_to(PACKAGE.parent))
        for p in _modules().values()
        if p.name != "__init__.py" and p.name not in text
    )
    assert not unnamed, f"docs/architecture.md does not name: {unnamed}"
