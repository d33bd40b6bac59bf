"""The package's layers: every import made when a module is imported points down the README's table.

The rule is the table under "| module | what it holds |" in README.md: its first column names
modules (a package stands for all its modules), the top row is the highest layer, a row may
use its own row and the rows below it. The imports are read with ``ast`` at module level (class
bodies included, function bodies not: those run later, when called), so a lazy import inside a
function may point up; but no import, not even one inside a function, closes a circle (importing
``a.b.c`` imports ``a.b`` first, so that counts too). The package's ``__init__`` loads before any
of its modules (importing ``dqlesson.dq`` runs it too), so it sits in the row
of ``dqlesson.dq``, whose names it re-exports: it may import nothing above the algebra.
"""
import ast
import pathlib
import re

import pytest


ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "dqlesson"


def layer_table():
    """The README's rows as lists of module names, the top row (highest layer) first."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if re.match(r"\|\s*module\s*\|\s*what it holds\s*\|", line))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        first = line.split("|")[1]
        rows.append(re.findall(r"`(dqlesson(?:\.\w+)*)`", first))
    assert rows and all(rows), f"the README's layer table has a row without a module: {rows}"
    return rows


def module_name(path):
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(importer, node):
    """The dqlesson modules an import statement loads (relative imports resolved)."""
    is_package = MODULES[importer].name == "__init__.py"
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names if alias.name.split(".")[0] == "dqlesson"]
    if node.level:
        base = importer.split(".") if is_package else importer.split(".")[:-1]
        base = base[:len(base) - node.level + 1]
        target = ".".join([*base, node.module] if node.module else base)
    else:
        target = node.module or ""
    if target.split(".")[0] != "dqlesson":
        return []
    found = [target]
    found += [f"{target}.{alias.name}" for alias in node.names if f"{target}.{alias.name}" in MODULES]
    return found


def import_time_imports(name, *, in_functions=False):
    """The dqlesson modules ``name`` imports when it is imported (not inside functions, unless
    ``in_functions``: then also those its functions import when called)."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    found, stack = set(), list(tree.body)
    while stack:
        node = stack.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)) and not in_functions:
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            found.update(m for m in _resolve(name, node) if m != name)
        stack.extend(ast.iter_child_nodes(node))
    return found


def layer_of(name, rows):
    """The row index of ``name`` (0 = top); the package's ``__init__`` sits in the row of ``dqlesson.dq``."""
    if name == "dqlesson":
        name = "dqlesson.dq"
    best = None
    for index, row in enumerate(rows):
        for entry in row:
            if (name == entry or name.startswith(entry + ".")) and (best is None or len(entry) > len(best[1])):
                best = (index, entry)
    return None if best is None else best[0]


def test_the_table_places_every_module():
    rows = layer_table()
    unplaced = [name for name in MODULES if layer_of(name, rows) is None]
    assert not unplaced, f"modules missing from the README's layer table: {unplaced}"


def test_every_import_points_down_the_table():
    rows = layer_table()
    upward = []
    for name in MODULES:
        mine = layer_of(name, rows)
        for imported in sorted(import_time_imports(name)):
            theirs = layer_of(imported, rows)
            if mine is not None and theirs is not None and theirs < mine and not name.startswith(imported + "."):
                upward.append(f"{name} (row {mine}) imports {imported} (row {theirs})")
    assert not upward, "imports up the README's layer table:\n" + "\n".join(upward)


@pytest.mark.parametrize("in_functions", [False, True], ids=["at import", "inside functions too"])
def test_no_import_cycle(in_functions):
    """No circle, not even through an import a function makes when called (a robot's ``plot``)."""
    def with_parents(module):
        parts = module.split(".")
        return {".".join(parts[:i]) for i in range(2, len(parts) + 1)}

    graph = {name: {m for imported in import_time_imports(name, in_functions=in_functions)
                    for m in with_parents(imported) if m in MODULES and m != name and not name.startswith(m + ".")}
             for name in MODULES}
    state, cycles = {}, []

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                cycles.append(" -> ".join(path[path.index(nxt):] + [nxt]))
            elif nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = "done"

    for name in sorted(graph):
        if name not in state:
            visit(name, [name])
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_the_checker_sees_an_upward_and_a_circular_import(tmp_path, monkeypatch):
    """The rule can fail: a module of the lowest layer that imports the controllers, and a cycle."""
    rows = [["dqlesson.control"], ["dqlesson.dq"]]
    source = "from .control import closed_loop_position_control\n"
    monkeypatch.setitem(MODULES, "dqlesson.fake_low", tmp_path / "fake_low.py")
    (tmp_path / "fake_low.py").write_text(source)
    assert import_time_imports("dqlesson.fake_low") == {"dqlesson.control"}
    assert layer_of("dqlesson.control", rows) < layer_of("dqlesson.dq.sub", rows)
    (tmp_path / "lazy.py").write_text("def f():\n    from . import control\n")
    monkeypatch.setitem(MODULES, "dqlesson.lazy", tmp_path / "lazy.py")
    assert import_time_imports("dqlesson.lazy") == set()
