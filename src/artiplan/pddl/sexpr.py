"""S-expression reader for PDDL text: tokens with line numbers, nested lists, no semantics.

One regular expression scans each line (``;`` comments cut off); the reader turns the
tokens into :class:`SList` nodes holding :class:`Token` leaves, each with its 1-based line,
so that the PDDL reader can name the line of every error. Nodes are named tuples because
the reader builds tens of thousands of them for a large problem.

Lists nest at most :data:`MAX_DEPTH` deep. The reader itself is iterative, but every later
pass (formula reading, normalization, grounding, the validator, the writer) walks formula
trees recursively; the bound keeps them below :data:`RECURSION_LIMIT`, so that a deeply
nested file is one ``file:line`` error instead of a crash (README, *Validating plans*).
"""

from __future__ import annotations

import re
from typing import NamedTuple, TypeAlias

from artiplan.errors import PDDLSyntaxError

#: A '?' always starts a token, as in Fast Downward's reader: IPC zenotravel writes
#: ``(aircraft?a)`` for ``(aircraft ?a)``.
_TOKEN = re.compile(r"[()]|\??[^\s()?]+|\?")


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

#: The deepest list nesting accepted. Real domains stay under 20 (the deepest of the
#: authors' TERIYAKI files and of IPC-style ADL domains is about 8); generated or
#: machine-written formulas may go far deeper, and 400 levels always worked.
MAX_DEPTH = 1000

#: The Python frames that the recursive passes need at :data:`MAX_DEPTH` (measured: under
#: four a level through solve and validate), with room to spare; ``artiplan.cli`` raises
#: the interpreter's limit to it. Since Python 3.11 such frames live on the heap.
RECURSION_LIMIT = 12 * MAX_DEPTH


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
                if len(stack) >= MAX_DEPTH:
                    raise PDDLSyntaxError(
                        f"parentheses nest deeper than {MAX_DEPTH} levels (the limit; "
                        "real domains nest under 20)",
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
