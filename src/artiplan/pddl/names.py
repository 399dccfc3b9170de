"""ASCII names for planners that read only ASCII PDDL (Fast Downward, LAPKT, LPG, …).

artiplan's reader takes any Unicode symbol (``λ1``); other planners' parsers stop at the
first non-ASCII character. :func:`ascii_renaming` gives every such name an ASCII alias
(each non-ASCII character becomes ``x<hex>x``, made unique against every other token), the
task is written with the aliases (:meth:`Renaming.rename`), and the planner's plan is read
back with the original names (:meth:`Renaming.restore`). The text is handled token by
token as :mod:`artiplan.pddl.sexpr` reads it (lower case, ``;`` comments cut), so no
syntax is needed beyond what the reader already checks (docs/reference/planners.md).
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

_SYMBOL = re.compile(r"[^\s()]+")
#: Prefixes glued to a name: a variable's ``?``, the authors' typed-list ``-joint``.
_PREFIXES = ("?", "-")


def _bare(token: str) -> tuple[str, str]:
    """``(prefix, name)`` of a token: ``?λ`` → (``?``, ``λ``)."""
    for prefix in _PREFIXES:
        if token.startswith(prefix) and len(token) > 1:
            return prefix, token[1:]
    return "", token


def _tokens(text: str) -> set[str]:
    names: set[str] = set()
    for raw in text.lower().split("\n"):
        cut = raw.find(";")
        names.update(_SYMBOL.findall(raw if cut < 0 else raw[:cut]))
    return names


def _transliterate(name: str) -> str:
    return "".join(ch if ord(ch) < 128 else f"x{ord(ch):x}x" for ch in name)


@dataclass(frozen=True, slots=True)
class Renaming:
    """Original name → ASCII alias, for the names that need one."""

    aliases: Mapping[str, str]

    def rename(self, text: str) -> str:
        """``text`` (lower-cased, comments cut) with every renamed name replaced."""
        def replace(match: re.Match[str]) -> str:
            prefix, name = _bare(match.group(0))
            return prefix + self.aliases.get(name, name)

        lines = []
        for raw in text.lower().split("\n"):
            cut = raw.find(";")
            lines.append(_SYMBOL.sub(replace, raw if cut < 0 else raw[:cut]))
        return "\n".join(lines)

    def restore(self, plan_text: str) -> str:
        """A plan written with the aliases, with the original names back."""
        back = {alias: name for name, alias in self.aliases.items()}

        def replace(match: re.Match[str]) -> str:
            return back.get(match.group(0).lower(), match.group(0))

        return _SYMBOL.sub(replace, plan_text)


def ascii_renaming(*texts: str) -> Renaming | None:
    """The renaming the texts need, or None when every name is ASCII already."""
    tokens = set().union(*(_tokens(text) for text in texts))
    names = {_bare(token)[1] for token in tokens}
    taken = set(names)
    aliases: dict[str, str] = {}
    for name in sorted(n for n in names if not n.isascii()):
        alias, number = _transliterate(name), 0
        while alias in taken:
            number += 1
            alias = f"{_transliterate(name)}-{number}"
        taken.add(alias)
        aliases[name] = alias
    return Renaming(aliases) if aliases else None
