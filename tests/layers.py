"""The import rules of flapsym's layers, checked over the source's syntax trees (nothing is imported).

A module's layer is the first folder below flapsym/ (runtime, derivation, codegen, simulator, cli); the
package's own modules (`flapsym/__init__.py`, `__main__.py`, the public API modules such as
`flapsym/doman2009.py`) are the layer "api". Every import a module makes, at its top or inside a
function, is resolved to the module it names; `if TYPE_CHECKING:` blocks are skipped (they run never).
"""
from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

# layer -> the layers of flapsym it may import (its own always)
ALLOWED = {
    "runtime": set(),
    "derivation": {"runtime"},
    "codegen": {"runtime", "derivation", "simulator"},  # the report flies the simulator on what it wrote
    "simulator": {"runtime"},
    "cli": {"runtime", "derivation", "codegen", "simulator", "api"},
    "api": {"runtime", "simulator", "cli"},  # __main__ runs the command line; flapsym.simulate flies
}
# third-party packages a layer must not import: the runtime and the simulator run without SymPy
FORBIDDEN = {"runtime": {"sympy"}, "simulator": {"sympy"}, "api": {"sympy"}}
COMPILED = {"flapsym._native"}  # the compiled module is the runtime's


@dataclass(frozen=True)
class Violation:
    module: str
    line: int
    imported: str
    rule: str

    def __str__(self) -> str:
        return f"{self.module}:{self.line} imports {self.imported}: {self.rule}"


def module_name(package: Path, path: Path) -> str:
    parts = list(path.relative_to(package.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def layer(module: str) -> str:
    parts = module.split(".")
    if module in COMPILED:
        return "runtime"
    if len(parts) > 1 and parts[1] in ALLOWED and parts[1] != "api":
        return parts[1]
    return "api"


def _type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def imports(package: Path, path: Path) -> list[tuple[int, str]]:
    """(line, module) of every import in the file, relative ones resolved; `from X import y` names X.y
    when X.y is a module of the package, else X."""
    this = module_name(package, path)
    is_package = path.name == "__init__.py"
    found: list[tuple[int, str]] = []

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _type_checking(child):
                for other in child.orelse:
                    visit_one(other)
                continue
            visit_one(child)

    def visit_one(node: ast.AST) -> None:
        if isinstance(node, ast.Import):
            found.extend((node.lineno, a.name) for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = this.split(".")
                base = base if is_package else base[:-1]
                base = base[: len(base) - (node.level - 1)]
                origin = ".".join(base + ([node.module] if node.module else []))
            else:
                origin = node.module or ""
            for alias in node.names:
                candidate = f"{origin}.{alias.name}"
                found.append((node.lineno, candidate if _is_module(package, candidate) else origin))
        visit(node)

    visit(ast.parse(path.read_text(encoding="utf-8"), str(path)))
    return found


def _is_module(package: Path, name: str) -> bool:
    parts = name.split(".")
    if parts[0] != package.name:
        return False
    base = package.parent.joinpath(*parts)
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def modules(package: Path) -> dict[str, Path]:
    return {module_name(package, p): p for p in sorted(package.rglob("*.py")) if "__pycache__" not in p.parts}


def violations(package: Path) -> list[Violation]:
    """Every import that crosses a layer the wrong way, or brings a forbidden package into a layer."""
    out = []
    for name, path in modules(package).items():
        mine = layer(name)
        for line, imported in imports(package, path):
            top = imported.split(".")[0]
            if top == package.name:
                theirs = layer(imported)
                if theirs != mine and theirs not in ALLOWED[mine] and imported != package.name:
                    out.append(Violation(name, line, imported, f"the {mine} layer may not import the {theirs} layer"))
            elif top in FORBIDDEN.get(mine, ()):
                out.append(Violation(name, line, imported, f"the {mine} layer runs without {top}"))
    return out


def cycles(package: Path) -> list[list[str]]:
    """The import cycles between the package's modules (strongly connected components of two or more
    modules), each as its sorted module names. A package's __init__ importing its own submodules is no
    cycle of ideas and is left out."""
    mods = modules(package)
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        for _, imported in imports(package, path):
            if imported in graph and imported != name and not name.startswith(imported + "."):
                graph[name].add(imported)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def connect(v: str) -> None:  # Tarjan's algorithm
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    import sys

    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(max(limit, 10 * len(graph)))
    try:
        for v in sorted(graph):
            if v not in index:
                connect(v)
    finally:
        sys.setrecursionlimit(limit)
    return sorted(found)
