"""hbc's subpackages are layers and import one way, down them: no import cycle (imports inside
functions counted), no subpackage importing one above it or the command line's modules, and
every subpackage says in its docstring what it may import."""

import ast
from pathlib import Path

import pytest

import hbc
from hbc.study import code_version

PACKAGE = Path(hbc.__file__).resolve().parent
# bottom to top; the modules at hbc's top (cli, bench, __main__) sit above them all
LAYERS = ["core", "records", "model", "control", "trial", "baselines", "analysis", "study", "tuning"]


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    graph = {}
    for path in PACKAGE.rglob("*.py"):
        name = module_name(path)
        tree = ast.parse(path.read_text())
        graph[name] = {m for m in code_version._imports(tree, name, path.name == "__init__.py") if m != name}
    return graph


def layer(module: str) -> int:
    """The module's layer: its subpackage's place in LAYERS; the top-level modules above them."""
    parts = module.split(".")
    if len(parts) > 1 and parts[1] in LAYERS:
        return LAYERS.index(parts[1])
    return len(LAYERS) if module != "hbc" else -1


def upward_imports(graph: dict[str, set[str]]) -> set[tuple[str, str]]:
    return {(m, d) for m, deps in graph.items() for d in deps if layer(d) > layer(m)}


def cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle of the graph, or None."""
    state = {}

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return path[path.index(nxt):] + [nxt] if nxt in path else [node, nxt]
            if nxt not in state:
                found = visit(nxt, path + [nxt])
                if found:
                    return found
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node, [node])
            if found:
                return found
    return None


def test_no_module_of_hbc_imports_itself_back():
    graph = import_graph()
    assert cycle(graph) is None, " -> ".join(cycle(graph))


def test_the_cycle_finder_finds_a_cycle():
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def test_imports_go_down_the_layers():
    assert upward_imports(import_graph()) == set()


def test_an_upward_import_is_found():
    graph = {"hbc.model.build": {"hbc.control.cost"}, "hbc.control.cost": {"hbc.model.support"},
             "hbc.trial.loop": {"hbc.cli"}}
    assert upward_imports(graph) == {("hbc.model.build", "hbc.control.cost"), ("hbc.trial.loop", "hbc.cli")}


def test_every_module_lives_in_a_layer():
    top = {p.stem for p in PACKAGE.glob("*.py")}
    assert top == {"__init__", "__main__", "cli", "bench"}
    assert {p.name for p in PACKAGE.iterdir() if p.is_dir() and (p / "__init__.py").exists()} == set(LAYERS)


@pytest.mark.parametrize("name", LAYERS)
def test_each_layer_says_what_it_holds_and_imports_only_what_it_says(name):
    doc = ast.get_docstring(ast.parse((PACKAGE / name / "__init__.py").read_text()))
    below = set(LAYERS[:LAYERS.index(name)])
    may = below if "every subpackage below it" in doc else {n for n in LAYERS if f"hbc.{n}" in doc}
    assert may <= below
    imported = {d.split(".")[1] for m, deps in import_graph().items() if m.startswith(f"hbc.{name}.")
                for d in deps if d.count(".") and d.split(".")[1] != name}
    assert imported <= may, f"hbc.{name} imports {sorted(imported - may)}, which its docstring does not name"
    modules = {p.stem for p in (PACKAGE / name).glob("*.py")} - {"__init__"}
    assert {m for m in modules if m not in doc} == set()
