"""MkDocs hook: one Python API page per row of the layer table, made at build time.

The rows of the table in ``explanation/layout.md`` are the packages (a new package adds
one row there, and ``tests/unit/test_layers.py`` insists that every package has one), so
each package gets its reference page, rendered from its docstrings by mkdocstrings,
without anyone listing it twice.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

LAYOUT = "explanation/layout.md"
INDEX = "reference/api/index.md"


def layer_rows(text: str) -> list[tuple[list[str], str]]:
    """(module names, concern) of each row of the layer table, bottom first."""
    rows = []
    for line in text.splitlines():
        if line.startswith("| `artiplan."):
            cells = line.split("|")
            rows.append((re.findall(r"`(artiplan\.\w+)`", cells[1]), cells[2].strip()))
    return rows


def _page(modules: list[str]) -> str:
    title = ", ".join(f"`{m}`" for m in modules)
    # One module: the page title is its heading; several: each keeps its own.
    root = "true" if len(modules) > 1 else "false"
    body = "\n".join(f"::: {m}\n    options:\n      show_submodules: true\n"
                     f"      show_root_heading: {root}\n" for m in modules)
    return f"# {title}\n\n{body}"


def api_pages(layout_text: str) -> dict[str, str]:
    """Page path → markdown: the index (top layer first) and one page per row."""
    rows = layer_rows(layout_text)
    index = [
        "# Python API\n",
        "Generated from the docstrings (mkdocstrings), one page per layer of "
        "[the layout](../../explanation/layout.md), the top layer first: a layer uses only "
        "those below it.\n",
        "| package | concern |\n| --- | --- |",
    ]
    pages: dict[str, str] = {}
    for modules, concern in reversed(rows):
        name = modules[0].removeprefix("artiplan.")
        pages[f"reference/api/{name}.md"] = _page(modules)
        names = ", ".join(f"`{m}`" for m in modules)
        index.append(f"| [{names}]({name}.md) | {concern} |")
    pages[INDEX] = "\n".join(index) + "\n"
    return pages


def on_files(files: Any, config: Any) -> Any:
    """Add the generated API pages to the site's files."""
    from mkdocs.structure.files import File

    layout = Path(config["docs_dir"], LAYOUT).read_text(encoding="utf-8")
    for path, content in api_pages(layout).items():
        files.append(File.generated(config, path, content=content))
    return files


#: A Sphinx role before a code span, as the docstrings write cross-references
#: (``:class:`Model```, ``:meth:`~Formulation.decode_state```): mkdocstrings prints the
#: role as text, so it is dropped, and the ``~`` (Sphinx's "last name only") with it.
_ROLE = re.compile(r":(?:class|meth|func|data|mod|attr|exc|obj|const):(<code[^>]*>)~?")


#: The docstrings cite the manual's pages by their path in the repository
#: (``docs/explanation/joint-limits.md``), which reads as a path in the source and in
#: ``help()``; on the site each becomes a link to that page.
_CITATION = re.compile(r"\bdocs/([\w/.-]+?)\.md\b")


def on_page_content(html: str, page: Any, config: Any, files: Any) -> str:
    """Drop the Sphinx roles that the docstrings' cross-references print as text, and make
    their citations of the manual's pages links (a page that does not exist fails the
    build, as a broken link does)."""
    from mkdocs.exceptions import PluginError
    from mkdocs.utils import get_relative_url

    html = _ROLE.sub(r"\1", html)
    if not page.file.src_uri.startswith("reference/api/"):
        return html

    def link(match: re.Match[str]) -> str:
        target = files.get_file_from_path(f"{match.group(1)}.md")
        if target is None:
            raise PluginError(f"{page.file.src_uri}: a docstring cites {match.group(0)}, "
                              "which is not a page of the site")
        href = get_relative_url(target.url, page.url)
        return f'<a href="{href}">{match.group(0)}</a>'

    return _CITATION.sub(link, html)
