"""The shell and Python examples of the docs: found here, run by ``tests/unit/test_docs.py``.

Every fenced block whose language is ``sh`` or ``python`` is an example, and the test runs
it unless the line just before its fence marks it::

    <!-- example: long (the full paper grid, hours) -->
    <!-- example: synopsis -->

``long`` is an example that takes more than seconds (or needs a program that is not part of
the install, such as the authors' Probe); ``synopsis`` is a command's shape with
placeholders (``DOMAIN PROBLEM``), not a command. As a MkDocs hook this module also adds
the page ``reference/examples.md`` that lists the long ones, so a reader sees which
commands were not run by the tests, and why.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

PAGE = "reference/examples.md"
LANGUAGES = ("sh", "python")
_FENCE = re.compile(r"^```(\w*)\s*$")
_MARK = re.compile(r"^<!--\s*example:\s*(long|synopsis)\b\s*(.*?)\s*-->\s*$")


@dataclass(frozen=True)
class Example:
    """One fenced example: where it is, its language, its text and its mark."""

    page: str
    line: int
    language: str
    code: str
    mark: str | None = None
    reason: str = ""

    @property
    def runs(self) -> bool:
        """Whether the test runs it (unmarked examples do)."""
        return self.mark is None


def examples(text: str, page: str) -> Iterator[Example]:
    """The ``sh`` and ``python`` blocks of the markdown ``text`` of ``page``."""
    lines = text.splitlines()
    index = 0
    while index < len(lines):
        fence = _FENCE.match(lines[index])
        if fence is None:
            index += 1
            continue
        end = index + 1
        while end < len(lines) and not lines[end].startswith("```"):
            end += 1
        if fence.group(1) in LANGUAGES:
            mark = _MARK.match(lines[index - 1]) if index else None
            yield Example(page, index + 1, fence.group(1), "\n".join(lines[index + 1:end]) + "\n",
                          mark.group(1) if mark else None,
                          mark.group(2).strip("()") if mark else "")
        index = end + 1


def all_examples(root: Path) -> list[Example]:
    """Every example of ``root``'s ``README.md`` and ``docs/`` pages, in path order."""
    pages = [root / "README.md", *sorted((root / "docs").rglob("*.md"))]
    found: list[Example] = []
    for path in pages:
        found.extend(examples(path.read_text(encoding="utf-8"), str(path.relative_to(root))))
    return found


def examples_page(found: list[Example]) -> str:
    """The markdown of :data:`PAGE`: the long examples, which the tests do not run."""
    rows = [
        f"| `{e.page}`, line {e.line} | `{e.code.splitlines()[0][:70]}` | {e.reason} |"
        for e in found if e.mark == "long"
    ]
    ran = sum(e.runs for e in found)
    return (
        "# Long examples\n\n"
        f"`make test` runs {ran} of the {len(found)} shell and Python examples of this site "
        "and the README (`tests/unit/test_docs.py`), each in a fresh directory; the ones "
        "below take longer than seconds, or need a program outside the install, and are "
        "not run. Synopses (a command's shape, with placeholders) are not run either.\n\n"
        "| where | first line | why not run |\n| --- | --- | --- |\n" + "\n".join(rows) + "\n"
    )


def on_files(files: Any, config: Any) -> Any:
    """Add :data:`PAGE` to the site's files."""
    from mkdocs.structure.files import File

    root = Path(config["docs_dir"]).parent
    files.append(File.generated(config, PAGE, content=examples_page(all_examples(root))))
    return files
