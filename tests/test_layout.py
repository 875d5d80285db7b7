"""hbc's modules import one another one way: no import cycle (imports inside functions
counted), and the model layer (the profile, the model's build, its posture, stance, support
points and muscles) imports nothing of the control above it."""

import ast
from pathlib import Path

from hbc import code_version

PACKAGE = Path(code_version.__file__).resolve().parent
MODEL_LAYER = {"mj", "profile", "posture", "stance", "support", "muscle", "model", "exo", "push"}
ABOVE_THE_MODEL = {"cost", "controller", "controller_interface", "controllers", "planner", "rollout",
                   "rollout_model", "trial", "trial_setup", "runner", "rl", "dynsyn", "dynsyn_policy", "baselines",
                   "study", "study_plan", "cli"}


def import_graph() -> dict[str, set[str]]:
    graph = {}
    for path in PACKAGE.glob("*.py"):
        name = "hbc" if path.stem == "__init__" else f"hbc.{path.stem}"
        tree = ast.parse(path.read_text())
        graph[name.removeprefix("hbc.")] = {m.removeprefix("hbc.") for m in
                                            code_version._imports(tree, name, path.name == "__init__.py")
                                            if m not in ("hbc", name)}
    return graph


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
    assert cycle(import_graph()) is None, " -> ".join(cycle(import_graph()))


def test_the_cycle_finder_finds_a_cycle():
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def test_the_model_layer_imports_nothing_above_it():
    graph = import_graph()
    upward = {(m, d) for m in MODEL_LAYER for d in graph[m] if d in ABOVE_THE_MODEL}
    assert upward == set()
