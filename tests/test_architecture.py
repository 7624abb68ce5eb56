"""The layering of docs/architecture.md, checked on the source: who may import whom."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "robopose"

# layer -> robopose layers it may import (besides itself and robopose.errors)
ALLOWED = {
    "model": set(),
    "collision": {"model"},
    "solver": {"model", "collision"},
    "motion": {"model", "collision"},
    "config": {"model", "motion"},
    "drivers": {"model", "motion", "collision"},
    "sim": {"model", "config"},
    "ui": {"model", "collision", "solver", "motion", "config", "drivers"},
}


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        yield path, parts


def _imports(path: Path):
    """(module name, is at module level) for every import in the file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top = set(map(id, tree.body))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, id(node) in top
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module, id(node) in top


def _layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "robopose" and len(parts) > 1 else None


def _id(value) -> str:
    return "/".join(value) if isinstance(value, tuple) else ""


@pytest.mark.parametrize(("path", "parts"), list(_modules()), ids=_id)
def test_layer_imports(path, parts):
    layer = parts[0] if len(parts) > 1 else None
    for module, at_top in _imports(path):
        target = _layer(module)
        if layer == "collision":
            assert module.split(".")[0] in {"robopose", "numpy", "__future__", "dataclasses",
                                            "math", "typing", "collections", "itertools",
                                            "functools"}, (
                f"collision/{path.name} imports {module}; the layer is numpy only, without I/O")
        if module.split(".")[0] == "pygame":
            assert layer == "ui", f"{path.name} imports pygame; only robopose.ui may"
        if layer == "cli" and at_top:
            assert target not in {"ui"} and module.split(".")[0] != "pygame", (
                f"cli/{path.name} imports {module} at module level; import it inside run()"
            )
        if layer in ALLOWED and target not in (None, "errors", layer):
            assert target in ALLOWED[layer], f"robopose.{layer} ({path.name}) must not import {module}"


def test_sim_and_drivers_never_know_each_other():
    for path, parts in _modules():
        for module, _ in _imports(path):
            if parts[0] == "sim":
                assert _layer(module) != "drivers", path
            if parts[0] == "drivers":
                assert _layer(module) != "sim", path


# -- module-level rules: no import circle, no private names across modules --------------------

OPTIONAL_EXTRAS = {"PIL", "imageio_ffmpeg"}  # pyproject's media / video extras

def _module_name(parts: tuple[str, ...]) -> str:
    names = ("robopose", *parts)
    return ".".join(names[:-1] if names[-1] == "__init__" else names)


MODULES = {_module_name(parts): path for path, parts in _modules()}


def _type_checking_only(tree: ast.Module) -> set[int]:
    """ids of the import nodes under ``if TYPE_CHECKING:`` (no import at run time)."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", None) == "TYPE_CHECKING":
            out.update(id(n) for n in ast.walk(node))
    return out


def _robopose_imports(name: str, path: Path):
    """(imported robopose module, names taken from it, node) for every run-time import."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = _type_checking_only(tree)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in MODULES:
                    yield alias.name, (), node
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1]
                                + ([base] if base else []))
            if not base.startswith("robopose"):
                continue
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                if sub in MODULES:  # ``from robopose.ui import commands``: a module
                    yield sub, (), node
                elif base in MODULES:
                    yield base, (alias.name,), node


def _graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {name: set() for name in MODULES}
    for name, path in MODULES.items():
        for target, _, _ in _robopose_imports(name, path):
            if target != name and not name.startswith(target + "."):  # a package's own parent
                graph[name].add(target)
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_circle_between_modules():
    """Imports inside functions count too: hiding an import in a function does not break a
    circle, it only moves where it bites."""
    assert _cycles(_graph()) == []


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _private_uses() -> list[str]:
    found = []
    for name, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases = {}
        for target, names, node in _robopose_imports(name, path):
            found += [f"{name} imports {target}.{n}" for n in names if _private(n)]
            if not names:
                for alias in node.names:
                    aliases[alias.asname or alias.name.rpartition(".")[2]] = target
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and _private(node.attr)):
                found.append(f"{name} uses {aliases[node.value.id]}.{node.attr}")
    return found


def test_no_private_names_across_modules():
    assert list(_private_uses()) == []


def _imports_in_functions(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for node in ast.walk(fn):
                if isinstance(node, ast.Import):
                    yield from (alias.name for alias in node.names)
                elif isinstance(node, ast.ImportFrom):
                    yield node.module or "."


def test_ui_imports_at_module_level():
    """ui modules import at the top (optional extras excepted), so the layout above is what
    runs."""
    found = [f"{name}: {module}" for name, path in MODULES.items()
             if name.startswith("robopose.ui")
             for module in _imports_in_functions(path)
             if module.split(".")[0] not in OPTIONAL_EXTRAS]
    assert found == []
