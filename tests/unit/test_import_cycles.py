"""No two modules of ``artiplan`` import each other, directly or round a longer loop.

The layer table (``test_layers.py``) orders packages; inside one package modules can still
import each other, and a lazy import inside a function only hides such a loop (as
``instances/instance.py`` ↔ ``instances/jsonio.py`` once did). Imports inside functions and
under ``TYPE_CHECKING`` count. A package's ``__init__`` running when one of its modules is
imported is not an edge: that order is Python's, not a choice of the code.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "src" / "artiplan"


def module_sources(source: Path) -> dict[str, tuple[str, bool]]:
    """Dotted module name → (its source text, whether it is a package ``__init__``)."""
    found: dict[str, tuple[str, bool]] = {}
    for path in sorted(source.rglob("*.py")):
        parts = (source.name, *path.relative_to(source).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        name = ".".join(parts[:-1] if is_package else parts)
        found[name] = (path.read_text(encoding="utf-8"), is_package)
    return found


def import_graph(modules: dict[str, tuple[str, bool]]) -> dict[str, set[str]]:
    """Each module's imports of other modules of the same set (``from p import m`` names
    the module ``p.m`` where that is one, else ``p`` itself)."""
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, (text, is_package) in modules.items():
        package = name if is_package else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(text)):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    parts = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*parts, *([node.module] if node.module else [])])
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base
                           for a in node.names]
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan, iteratively)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, successors = work[-1]
            for nxt in successors:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        component.append(member)
                        if member == node:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return found


def test_the_package_has_no_import_cycle() -> None:
    loops = cycles(import_graph(module_sources(SOURCE)))
    assert not loops, "modules importing each other: " + "; ".join(" ↔ ".join(c) for c in loops)


def test_the_checker_finds_a_lazy_loop_and_ignores_package_inits() -> None:
    modules = {
        "p": ("from p.a import x\n", True),
        "p.a": ("def f():\n    from p.b import y\n", False),
        "p.b": ("from . import c\nfrom p import a\n", False),
        "p.c": ("import p\n", False),
    }
    graph = import_graph(modules)
    assert graph["p.b"] == {"p.a", "p.c"}
    assert cycles(graph) == [["p", "p.a", "p.b", "p.c"]]
    del modules["p.c"]
    modules["p.b"] = ("from . import a\n", False)
    assert cycles(import_graph(modules)) == [["p.a", "p.b"]]
    modules["p.a"] = ("x = 1\n", False)
    assert cycles(import_graph(modules)) == []
