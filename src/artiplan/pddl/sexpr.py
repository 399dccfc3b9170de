"""S-expression reader for PDDL text: tokens with line numbers, nested lists, no semantics.

One regular expression scans each line (``;`` comments cut off); the reader turns the
tokens into :class:`SList` nodes holding :class:`Token` leaves, each with its 1-based line,
so that the PDDL reader can name the line of every error. Nodes are named tuples because
the reader builds tens of thousands of them for a large problem.

Lists nest at most :func:`depth_limit` deep (:data:`MAX_DEPTH` in the ``artiplan``
command). The reader itself is iterative, but every later pass (formula reading,
normalization, grounding, the validator, the writer) walks formula trees recursively; the
bound keeps them within the recursion limit, so that a deeply nested file is one
``file:line`` error instead of a crash (docs/how-to/validate.md).
"""

from __future__ import annotations

import re
import sys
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

#: Python frames the recursive passes may take per list level (measured: under four
#: through solve and validate), with room to spare.
FRAMES_PER_LEVEL = 12

#: The interpreter's recursion limit that :data:`MAX_DEPTH` needs; ``artiplan.cli`` raises
#: the limit to it. Since Python 3.11 such frames live on the heap.
RECURSION_LIMIT = FRAMES_PER_LEVEL * MAX_DEPTH


def depth_limit() -> int:
    """The nesting accepted under the current recursion limit: :data:`MAX_DEPTH` in the
    ``artiplan`` command, less where a library caller kept Python's default (so that a deep
    file is still one ``file:line`` error there, never a ``RecursionError`` later)."""
    return min(MAX_DEPTH, sys.getrecursionlimit() // FRAMES_PER_LEVEL)


def read_sexpr(text: str, source: str) -> SList:
    """The single top-level list of ``text``; PDDLSyntaxError on unbalanced parentheses."""
    stack: list[tuple[list[SExpr], int]] = []
    deepest = depth_limit()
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
                if len(stack) >= deepest:
                    raise PDDLSyntaxError(
                        f"parentheses nest deeper than {deepest} levels (the limit; "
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
