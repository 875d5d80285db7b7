"""A version of the hbc code a workflow stage runs, for its `params:`.

Snakemake reruns a job when its script, params or inputs change, but not when a module of
hbc that the script calls does. The version is a hash of the hbc modules a script imports,
directly or through other hbc modules, and of the package data they read (profiles, SQL).
Python is hashed as its syntax tree without docstrings, so comments, docstrings and
formatting rerun nothing; any change to what the code does reruns the stage.
"""

from __future__ import annotations

import ast
import functools
import hashlib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent  # the hbc package
# modules that read package data: a change to these files is a change to the module
DATA = {"hbc.model.profile": ("model/profiles", "*.yaml"), "hbc.records.database": ("records/sql", "*.sql")}


def _module_file(name: str) -> Path | None:
    parts = name.split(".")[1:]
    base = PACKAGE.joinpath(*parts)
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports(tree: ast.AST, module: str, is_package: bool) -> set[str]:
    """hbc modules a module imports, at any depth of its code (imports inside functions too)."""
    here = module.split(".") if is_package else module.split(".")[:-1]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.split(".")[0] == "hbc"}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(here[: len(here) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            else:
                base = node.module or ""
            if base.split(".")[0] != "hbc":
                continue
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}  # `from hbc import module`
    return {m for m in found if _module_file(m) is not None}


def _normalised(source: str) -> str:
    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and body
                and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, annotate_fields=False)


@functools.lru_cache(maxsize=None)
def _module(path: Path, name: str, stamp: tuple) -> tuple[frozenset, str]:
    """A module file's hbc imports and normalised source, parsed once per version of the file
    (a Snakefile asks for the version of every rule's script, and they share modules)."""
    source = path.read_text()
    return frozenset(_imports(ast.parse(source), name, path.name == "__init__.py")), _normalised(source)


def _parsed(name: str) -> tuple[frozenset, str]:
    path = _module_file(name)
    st = path.stat()
    return _module(path, name, (st.st_mtime_ns, st.st_size))


def modules_of(script: str | Path) -> list[str]:
    """Every hbc module a script (a workflow script or a module's file) depends on, sorted."""
    tree = ast.parse(Path(script).read_text())
    todo, seen = list(_imports(tree, "__main__", False)), set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += _parsed(name)[0]
    return sorted(seen)


def code_version(script: str | Path) -> str:
    """16 hex digits that change exactly when the hbc code the script runs changes."""
    h = hashlib.sha256()
    for name in modules_of(script):
        h.update(f"{name}\0{_parsed(name)[1]}\0".encode())
        if name in DATA:
            folder, pattern = DATA[name]
            for f in sorted((PACKAGE / folder).glob(pattern)):
                h.update(f"{f.name}\0".encode() + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]
