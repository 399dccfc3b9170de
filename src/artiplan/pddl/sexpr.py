"""S-expression reader for PDDL text: tokens with line numbers, nested lists, no semantics.

One regular expression scans each line (``;`` comments cut off); the reader turns the
tokens into :class:`SList` nodes holding :class:`Token` leaves, each with its 1-based line,
so that the PDDL reader can name the line of every error. Nodes are named tuples because
the reader builds tens of thousands of them for a large problem.
"""

from __future__ import annotations

import re
from typing import NamedTuple, TypeAlias

from artiplan.errors import PDDLSyntaxError

_TOKEN = re.compile(r"[()]|[^\s()]+")


class Token(NamedTuple):
    """A symbol, lower-cased (PDDL is case-insensitive), and its line."""

    text: str
    line: int


class SList(NamedTuple):
    """A parenthesised list; ``line`` is the line of its ``(``, ``end_line`` of its ``)``."""

    items: tuple[SExpr, ...]
    line: int
    end_line: int


SExpr: TypeAlias = "Token | SList"


def read_sexpr(text: str, source: str) -> SList:
    """The single top-level list of ``text``; PDDLSyntaxError on unbalanced parentheses."""
    stack: list[tuple[list[SExpr], int]] = []
    result: SList | None = None
    line = 0
    # Line by line: cutting comments and counting lines is cheaper than a token per newline.
    for line, raw in enumerate(text.lower().split("\n"), 1):
        cut = raw.find(";")
        for tok in _TOKEN.findall(raw if cut < 0 else raw[:cut]):
            if tok == "(":
                if result is not None:
                    raise PDDLSyntaxError(
                        "unexpected text after the closing ')' of the definition",
                        file=source,
                        line=line,
                    )
                stack.append(([], line))
            elif tok == ")":
                if not stack:
                    raise PDDLSyntaxError(
                        "unexpected ')' with no open '('", file=source, line=line
                    )
                items, start = stack.pop()
                node = SList(tuple(items), start, line)
                if stack:
                    stack[-1][0].append(node)
                else:
                    result = node
            elif stack:
                stack[-1][0].append(Token(tok, line))
            else:
                raise PDDLSyntaxError(f"expected '(' but found {tok!r}", file=source, line=line)
    if stack:
        raise PDDLSyntaxError(
            f"expected ')' to close the '(' opened on line {stack[-1][1]} "
            "before the end of the file",
            file=source,
            line=line,
        )
    if result is None:
        raise PDDLSyntaxError("expected '(define ...)' but the file is empty", file=source, line=1)
    return result
