"""No function or method in ``src/`` is longer than 80 lines (its docstring included).

A longer one is several passes in one body (STYLE, "Passes, not a god function"): split it
into named steps rather than raise the limit.
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "src" / "artiplan"
LIMIT = 80


def long_functions(source: str, limit: int = LIMIT) -> list[tuple[str, int]]:
    """(name, lines) of every function in ``source`` longer than ``limit`` lines, from its
    ``def`` line (decorators not counted) to its last line."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            length = (node.end_lineno or node.lineno) - node.lineno + 1
            if length > limit:
                found.append((node.name, length))
    return found


def test_no_function_in_the_package_is_over_80_lines() -> None:
    offenders = [
        f"{path.relative_to(ROOT)}: {name} ({length} lines)"
        for path in sorted(SOURCE.rglob("*.py"))
        for name, length in long_functions(path.read_text(encoding="utf-8"))
    ]
    assert not offenders, f"functions over {LIMIT} lines:\n" + "\n".join(offenders)


def test_the_count_runs_from_def_to_the_last_line_nested_ones_too() -> None:
    body = "".join(f"    x{i} = {i}\n" for i in range(LIMIT - 1))
    assert long_functions(f"def fits():\n{body}") == []
    assert long_functions(f"def over():\n{body}    return 0\n") == [("over", LIMIT + 1)]
    inner = "".join(f"            y{i} = {i}\n" for i in range(LIMIT))
    nested = f"class C:\n    def m(self):\n        def inner():\n{inner}"
    assert sorted(name for name, _ in long_functions(nested)) == ["inner", "m"]
