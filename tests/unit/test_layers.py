"""The layer table is the architecture: every import in ``src/`` points down it.

Each row of the table (``docs/explanation/layout.md``, the site's "Layout") is a layer; a
module may import its own package, packages in its own row, and packages in rows above.
Imports inside functions and under ``TYPE_CHECKING`` count too: a lazy import that runs
upward is still an upward arrow.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "src" / "artiplan"
LAYOUT = ROOT / "docs" / "explanation" / "layout.md"


def layer_table() -> list[set[str]]:
    """The layout page's layer rows, bottom first, as sets of top-level package names."""
    rows: list[set[str]] = []
    for line in LAYOUT.read_text(encoding="utf-8").splitlines():
        if not line.startswith("| `artiplan."):
            continue
        first_cell = line.split("|")[1]
        rows.append(set(re.findall(r"`artiplan\.(\w+)`", first_cell)))
    return rows


def top_level(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if parts[0] == "artiplan" and len(parts) > 1 else None


def imported_packages(source: str, package_parts: tuple[str, ...]) -> set[str]:
    """The top-level ``artiplan`` packages imported by ``source``, a module of the package
    ``package_parts`` (e.g. ``("artiplan", "model")``, for relative imports)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        names: list[str] = []
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package_parts[: len(package_parts) - node.level + 1]
                names = [".".join((*base, node.module) if node.module else base)]
            elif node.module:
                names = [node.module]
        for name in names:
            package = top_level(name)
            if package is not None:
                found.add(package)
    return found


def owner(path: Path) -> str:
    return path.relative_to(SOURCE).parts[0].removesuffix(".py")


def test_every_package_is_in_the_table_once() -> None:
    listed = [name for row in layer_table() for name in row]
    assert len(listed) == len(set(listed)), f"listed twice: {listed}"
    packages = {
        owner(path) for path in SOURCE.glob("*") if path.suffix == ".py" or path.is_dir()
    } - {"__init__", "__pycache__", "py"}
    assert packages == set(listed), f"not in {LAYOUT.name}'s table: {packages - set(listed)}"


def test_imports_point_down_the_table() -> None:
    rank = {name: index for index, row in enumerate(layer_table()) for name in row}
    upward: list[str] = []
    for path in sorted(SOURCE.rglob("*.py")):
        if path.name == "__init__.py" and path.parent == SOURCE:
            continue
        here = owner(path)
        parts = ("artiplan", *path.relative_to(SOURCE).parts[:-1])
        for target in imported_packages(path.read_text(encoding="utf-8"), parts):
            if rank[target] > rank[here]:
                upward.append(f"{path.relative_to(ROOT)} imports artiplan.{target}")
    assert not upward, f"imports running up {LAYOUT.name}'s table:\n" + "\n".join(upward)


def test_the_checker_sees_every_form_of_import() -> None:
    """Absolute, relative and function-level imports are all read, so none slips past."""
    source = (
        "import artiplan.errors\n"
        "from . import rotations\n"
        "from ..pddl import parser\n"
        "def f():\n    from artiplan.cli import main\n"
    )
    found = imported_packages(source, ("artiplan", "model"))
    assert found == {"errors", "model", "pddl", "cli"}
    rank = {name: index for index, row in enumerate(layer_table()) for name in row}
    assert rank["cli"] > rank["model"], "the table must put the CLI above the model"
