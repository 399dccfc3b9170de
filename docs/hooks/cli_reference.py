"""MkDocs hook: the CLI reference page, made from the ``argparse`` parsers at build time.

``reference/cli.md`` is generated from :func:`artiplan.cli.main.build_parser` every time the
site is built, so a new command or option is documented the moment it exists, and a
removed one disappears: the page cannot fall behind the code. The same text is what
``tests/unit/test_docs.py`` checks covers every command and option.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from typing import Any

PAGE = "reference/cli.md"

_INTRO = """\
# Command-line reference

Every command and option of `artiplan`, generated from its `argparse` parsers when this
site is built (`docs/hooks/cli_reference.py`), so it is always the installed version's.
Exit codes are on [Exit codes](exit-codes.md); numbers are checked as
[Limits and bad values](../explanation/limits.md) says.
"""


def _escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ").replace("<", "&lt;").replace(">", "&gt;")


def _help_text(action: argparse.Action, parser: argparse.ArgumentParser) -> str:
    if action.help is None or action.help == argparse.SUPPRESS:
        return ""
    params: dict[str, Any] = {**vars(action), "prog": parser.prog}
    for name, value in list(params.items()):
        if hasattr(value, "__name__"):
            params[name] = value.__name__
    if params.get("choices") is not None:
        params["choices"] = ", ".join(map(str, params["choices"]))
    try:
        return str(action.help) % params
    except (KeyError, TypeError, ValueError):
        return str(action.help)


def _flags(action: argparse.Action) -> str:
    if not action.option_strings:
        return f"`{action.metavar or action.dest}`"
    metavar = ""
    if action.nargs != 0:
        shown = action.metavar or (action.dest.upper() if action.option_strings else action.dest)
        metavar = f" {' '.join(shown) if isinstance(shown, tuple) else shown}"
    return ", ".join(f"`{flag}{metavar}`" for flag in action.option_strings)


def _default(action: argparse.Action) -> str:
    if action.nargs == 0 or action.default in (None, argparse.SUPPRESS, (), []):
        return ""
    return f"`{action.default}`"


def _option_rows(parser: argparse.ArgumentParser) -> list[str]:
    rows = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction | argparse._HelpAction):
            continue
        if action.help == argparse.SUPPRESS:
            continue
        meaning = _help_text(action, parser)
        choices = [str(c) for c in action.choices or ()]
        if choices and not all(c in meaning for c in choices):  # unless the help lists them
            meaning += f" (one of: {', '.join(f'`{c}`' for c in choices)})"
        rows.append(f"| {_flags(action)} | {_escape(meaning)} | {_default(action)} |")
    return rows


def _subcommands(parser: argparse.ArgumentParser) -> Iterator[tuple[str, str, Any]]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help for choice in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name) or "", sub


def _section(parser: argparse.ArgumentParser, title: str, summary: str,
             depth: int) -> Iterator[str]:
    yield f"{'#' * depth} `{title}`\n"
    if summary:
        yield f"{_escape(summary)}\n"
    if parser.description and parser.description != summary:
        yield f"{parser.description}\n"
    usage = " ".join(parser.format_usage().split())
    yield f"```text\n{usage}\n```\n"
    rows = _option_rows(parser)
    if rows:
        yield "| argument | meaning | default |\n| --- | --- | --- |\n" + "\n".join(rows) + "\n"
    for name, helped, sub in _subcommands(parser):
        yield from _section(sub, f"{title} {name}", helped, min(depth + 1, 4))


def cli_reference(parser: argparse.ArgumentParser | None = None) -> str:
    """The markdown of the CLI reference page for ``parser`` (default: ``artiplan``'s)."""
    if parser is None:
        from artiplan.cli.main import build_parser

        parser = build_parser()
    parts = [_INTRO]
    for name, helped, sub in _subcommands(parser):
        parts.extend(_section(sub, f"artiplan {name}", helped, 2))
    return "\n".join(parts)


def on_files(files: Any, config: Any) -> Any:
    """Add the generated page to the site's files (MkDocs ≥ 1.6's ``File.generated``)."""
    from mkdocs.structure.files import File

    files.append(File.generated(config, PAGE, content=cli_reference()))
    return files
