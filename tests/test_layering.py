"""Layering: no import cycle among the modules of sfjm_sym and sfjm_codegen, and the library never imports the CLI.

Every import counts, at module level or inside a function (a lazy import hides a cycle, it does not
remove it): the sources are parsed, not imported.  ``from package import name`` is an edge to the
submodule ``package.name`` if there is one, else to the package; the implicit import of a module's
parent package (its ``__init__``) is not an edge.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: top-level package -> its folder
PACKAGES = {"sfjm_sym": ROOT / "sfjm_sym", "sfjm_codegen": ROOT / "codegen" / "sfjm_codegen"}
#: the command line: only sfjm_sym/cli.py and sfjm_sym/__main__.py may import it
CLI_MODULES = ("sfjm_sym.cli", "sfjm_codegen.cli", "sfjm_codegen.fmu.cli")
CLI_IMPORTERS = {"sfjm_sym.cli", "sfjm_sym.__main__"}


def _modules() -> dict[str, Path]:
    """Dotted module name -> source file, for every module of the packages."""
    mods = {}
    for folder in PACKAGES.values():
        for f in sorted(folder.rglob("*.py")):
            parts = list(f.relative_to(folder.parent).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            mods[".".join(parts)] = f
    return mods


MODULES = _modules()


def _absolute(module: str, is_package: bool, node: ast.ImportFrom) -> str:
    """The absolute dotted name a ``from ... import`` refers to (relative imports resolved)."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _resolve(name: str) -> str | None:
    """The package module ``name`` denotes: itself, or the longest module prefix (``pkg.mod.attr`` -> ``pkg.mod``)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _edges(module: str) -> set[str]:
    """The package modules ``module`` imports explicitly."""
    path = MODULES[module]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(r for r in (_resolve(a.name) for a in node.names) if r)
        elif isinstance(node, ast.ImportFrom):
            target = _absolute(module, path.name == "__init__.py", node)
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                r = sub if sub in MODULES else _resolve(target)
                if r:
                    out.add(r)
    out.discard(module)
    return out


GRAPH = {m: _edges(m) for m in MODULES}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle ``[a, b, ..., a]`` of ``graph``, or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return path[path.index(nxt) :] + [nxt]
            if nxt not in state and (cycle := visit(nxt)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for start in sorted(graph):
        if start not in state and (cycle := visit(start)):
            return cycle
    return None


def all_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle per group of mutually importing modules (strongly connected component) of ``graph``."""
    reach = {m: _reachable(graph, m) for m in graph}
    groups = {frozenset(n for n in reach[m] if m in reach[n]) for m in graph if m in reach[m]}
    cycles = [find_cycle({m: graph[m] & g for m in g}) for g in groups]
    return sorted(c for c in cycles if c)


def _reachable(graph: dict[str, set[str]], start: str) -> set[str]:
    """The modules reached from ``start`` by one or more imports."""
    seen: set[str] = set()
    todo = list(graph.get(start, ()))
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(graph.get(m, ()))
    return seen


def test_the_parser_sees_lazy_and_relative_imports():
    """The graph is built from the source, function bodies and relative imports included."""
    assert "sfjm_sym.core.errors" in GRAPH["sfjm_sym.simulation.simulate"]
    assert "sfjm_sym.simulation.simulate" in GRAPH["sfjm_sym.simulation.schemes"]
    assert {"sfjm_codegen.options", "sfjm_codegen.c_emit"} <= GRAPH["sfjm_codegen.build"]  # ``from .x import``
    assert "sfjm_sym.cli" in GRAPH["sfjm_sym.__main__"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    two = {"a": {"b"}, "b": {"a", "c"}, "c": {"d"}, "d": {"c"}, "e": {"a"}}
    assert all_cycles(two) == [["a", "b", "a"], ["c", "d", "c"]]


def test_no_import_cycle():
    cycles = all_cycles(GRAPH)
    assert not cycles, "import cycle(s): " + "; ".join(" -> ".join(c) for c in cycles)


def _cli_imports(module: str) -> set[str]:
    """The command-line modules (:data:`CLI_MODULES`, or names inside them) that ``module`` imports."""
    path = MODULES[module]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            target = _absolute(module, path.name == "__init__.py", node)
            names = [target] + [f"{target}.{a.name}" for a in node.names]
        else:
            continue
        found.update(n for n in names if any(n == c or n.startswith(c + ".") for c in CLI_MODULES))
    return found


def test_the_library_does_not_import_the_command_line():
    """Only sfjm_sym/cli.py and sfjm_sym/__main__.py import ``sfjm_sym.cli`` or an emitter ``cli`` module."""
    offenders = {
        str(MODULES[m].relative_to(ROOT)): sorted(found)
        for m in MODULES
        if m.startswith("sfjm_sym") and m not in CLI_IMPORTERS and (found := _cli_imports(m))
    }
    assert not offenders, f"the library imports the command line: {offenders}"
