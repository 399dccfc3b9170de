"""Mutations of a case's files: text, bytes, structure, whole files and plan steps.

A :class:`Mutation` is a kind, the file it targets and a few generic parameters (two
integers and some bytes) that each kind reads its own way, so that one ``hypothesis``
strategy (:mod:`artiplan.fuzz.strategies`) draws every kind. :func:`mutate` applies it to a
case's files; a file may also become a directory or go missing (:class:`Special`).
"""

from __future__ import annotations

import enum
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from artiplan.pddl.sexpr import MAX_DEPTH


class Special(enum.Enum):
    """A file that is not a file."""

    DIRECTORY = "directory"
    MISSING = "missing"


Content = bytes | Special
Files = dict[str, Content]


class Kind(enum.Enum):
    """What a mutation does (docs/how-to/fuzz.md)."""

    TOKEN_REPLACE = "token-replace"
    TOKEN_DELETE = "token-delete"
    TOKEN_DUPLICATE = "token-duplicate"
    LINE_DELETE = "line-delete"
    LINE_DUPLICATE = "line-duplicate"
    LINE_SWAP = "line-swap"
    PAREN_INSERT = "paren-insert"
    PAREN_DELETE = "paren-delete"
    RANDOM_BYTES = "random-bytes"
    OVERWRITE_BYTES = "overwrite-bytes"
    INVALID_UTF8 = "invalid-utf8"
    BOM = "bom"
    CRLF = "crlf"
    CR_ONLY = "cr-only"
    HUGE_NAME = "huge-name"
    HUGE_NUMBER = "huge-number"
    NUMBER_EDIT = "number-edit"
    DEEP_NESTING = "deep-nesting"
    MANY_OBJECTS = "many-objects"
    QUANTIFY = "quantify"
    TRUNCATE = "truncate"
    EMPTY = "empty"
    SWAP_FILES = "swap-files"
    OTHER_SEED = "other-seed"
    DIRECTORY = "directory"
    MISSING = "missing"
    PLAN_UNKNOWN_ACTION = "plan-unknown-action"
    PLAN_ARITY = "plan-arity"
    PLAN_TYPES = "plan-types"
    PLAN_GARBAGE = "plan-garbage"
    PLAN_REVERSE = "plan-reverse"
    PLAN_REPEAT_STEP = "plan-repeat-step"
    PLAN_LONG = "plan-long"


@dataclass(frozen=True, slots=True)
class Mutation:
    """One edit: ``kind`` on file ``target``, with generic parameters ``a``, ``b``, ``data``."""

    kind: Kind
    target: str
    a: int = 0
    b: int = 0
    data: bytes = b""


_TOKEN = re.compile(rb"[^\s()]+")
_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?")
_STEP = re.compile(rb"\(([^()]*)\)")
#: Replacement tokens: PDDL's keywords and the values that break naive readers.
VOCABULARY: tuple[bytes, ...] = (
    b":action", b":parameters", b":precondition", b":effect", b"and", b"or", b"not",
    b"forall", b"exists", b"when", b"imply", b"=", b"-", b"?x", b"?", b"object", b"either",
    b"define", b"domain", b"problem", b":domain", b":requirements", b":strips", b":typing",
    b":adl", b":types", b":constants", b":predicates", b":objects", b":init", b":goal",
    b":derived", b":functions", b"increase", b"total-cost", b":metric", b"minimize",
    b":action-costs", b":numeric-fluents", b":durative-actions", b"\xce\xbb1", b"-1", b"nan",
    b"inf", b"1e999", b"0", b";", b'"', b"\\", b"{", b"}", b"null", b"true", b"[]",
)
#: Numbers for a number's place: huge, negative, fractional, not numbers at all.
NUMBERS: tuple[bytes, ...] = (
    b"100000", b"-3", b"0", b"1e400", b"NaN", b"360", b"7", b"99999999999999999999",
    b"0.5", b"true", b"null", b"1" * 5000,
)
#: Nesting depths around the reader's bound, and far beyond it.
DEPTHS: tuple[int, ...] = (400, MAX_DEPTH - 10, MAX_DEPTH - 3, MAX_DEPTH + 1, 10 * MAX_DEPTH)


def _pick(items: list[re.Match[bytes]], index: int) -> re.Match[bytes] | None:
    return items[index % len(items)] if items else None


def _splice(text: bytes, start: int, end: int, new: bytes) -> bytes:
    return text[:start] + new + text[end:]


def _tokens(text: bytes, m: Mutation) -> bytes:
    tokens = list(_TOKEN.finditer(text))
    token = _pick(tokens, m.a)
    if token is None:
        return text
    if m.kind is Kind.TOKEN_DELETE:
        return _splice(text, token.start(), token.end(), b"")
    if m.kind is Kind.TOKEN_DUPLICATE:
        return _splice(text, token.end(), token.end(), b" " + token.group(0))
    if m.b % 2:  # a token of the same file, or one of the vocabulary
        other = tokens[m.b // 2 % len(tokens)].group(0)
    else:
        other = VOCABULARY[m.b // 2 % len(VOCABULARY)]
    return _splice(text, token.start(), token.end(), other)


def _lines(text: bytes, m: Mutation) -> bytes:
    lines = text.split(b"\n")
    i, j = m.a % len(lines), m.b % len(lines)
    if m.kind is Kind.LINE_DELETE:
        del lines[i]
    elif m.kind is Kind.LINE_DUPLICATE:
        lines.insert(i, lines[i])
    else:
        lines[i], lines[j] = lines[j], lines[i]
    return b"\n".join(lines)


def _matching(text: bytes, start: int) -> int:
    """The index after the ``)`` closing the ``(`` at ``start`` (or the end)."""
    depth = 0
    for index in range(start, len(text)):
        depth += {40: 1, 41: -1}.get(text[index], 0)
        if depth == 0:
            return index + 1
    return len(text)


def _nest(text: bytes, m: Mutation) -> bytes:
    opens = [match.start() for match in re.finditer(rb"\(", text)]
    if not opens:
        return text
    start = opens[m.a % len(opens)]
    end = _matching(text, start)
    depth = DEPTHS[m.b % len(DEPTHS)]
    wrapper = (b"(and ", b"(not (not ")[m.b // len(DEPTHS) % 2]
    closing = b")" if wrapper == b"(and " else b"))"
    count = depth if wrapper == b"(and " else depth // 2
    return text[:start] + wrapper * count + text[start:end] + closing * count + text[end:]


#: How many objects MANY_OBJECTS adds, and how many variables QUANTIFY binds.
OBJECT_COUNTS: tuple[int, ...] = (60, 500, 5_000)
QUANTIFIED: tuple[int, ...] = (2, 3, 4)


def _many_objects(text: bytes, m: Mutation) -> bytes:
    """New objects of the first declared type, after ``(:objects``."""
    at = text.find(b"(:objects")
    if at < 0:
        return text
    count = OBJECT_COUNTS[m.b % len(OBJECT_COUNTS)]
    names = b" ".join(b"fz%d" % i for i in range(count))
    end = at + len(b"(:objects")
    return text[:end] + b" " + names + text[end:]


def _quantify(text: bytes, m: Mutation) -> bytes:
    """A list wrapped in ``forall`` over variables it does not use (nothing narrows them)."""
    opens = [match.start() for match in re.finditer(rb"\(", text)]
    if not opens:
        return text
    start = opens[m.a % len(opens)]
    end = _matching(text, start)
    names = b" ".join(b"?fz%d" % i for i in range(QUANTIFIED[m.b % len(QUANTIFIED)]))
    return text[:start] + b"(forall (" + names + b") " + text[start:end] + b")" + text[end:]


def _bytes(text: bytes, m: Mutation) -> bytes:
    at = m.a % (len(text) + 1)
    if m.kind is Kind.RANDOM_BYTES:
        return _splice(text, at, at, m.data or b"\x00")
    if m.kind is Kind.OVERWRITE_BYTES:
        return _splice(text, at, at + len(m.data), m.data)
    if m.kind is Kind.INVALID_UTF8:
        return _splice(text, at, at, (b"\xff", b"\xc3", b"\xed\xa0\x80", b"\xfe\xff")[m.b % 4])
    if m.kind is Kind.PAREN_INSERT:
        return _splice(text, at, at, b"()"[m.b % 2 : m.b % 2 + 1])
    if m.kind is Kind.TRUNCATE:
        return text[:at]
    if m.kind is Kind.HUGE_NAME:
        return _splice(text, at, at, b" " + b"n" * (1000 + m.b % 100_000) + b" ")
    return _splice(text, at, at, b" " + b"9" * (20 + m.b % 10_000) + b" ")


def _paren_delete(text: bytes, m: Mutation) -> bytes:
    parens = list(re.finditer(rb"[()]", text))
    paren = _pick(parens, m.a)
    return text if paren is None else _splice(text, paren.start(), paren.end(), b"")


def _number(text: bytes, m: Mutation) -> bytes:
    number = _pick(list(_NUMBER.finditer(text)), m.a)
    if number is None:
        return text
    return _splice(text, number.start(), number.end(), NUMBERS[m.b % len(NUMBERS)])


def _step(text: bytes, m: Mutation, problem: bytes) -> bytes:
    steps = list(_STEP.finditer(text))
    step = _pick(steps, m.a)
    if step is None:
        return text + b"\n(" + (m.data or b"zzz") + b")\n"
    words = step.group(1).split() or [b"()"]  # an empty step gets a word to edit
    if m.kind is Kind.PLAN_UNKNOWN_ACTION:
        words[:1] = [b"no-such-action"]
    elif m.kind is Kind.PLAN_ARITY:
        words = words[:-1] if m.b % 2 and len(words) > 1 else [*words, words[-1]]
    elif m.kind is Kind.PLAN_TYPES and len(words) > 1:
        names = _TOKEN.findall(problem) or [b"x"]
        words[1 + m.b % (len(words) - 1)] = names[m.b % len(names)]
    elif m.kind is Kind.PLAN_REPEAT_STEP:
        return _splice(text, step.end(), step.end(), b"\n" + step.group(0))
    elif m.kind is Kind.PLAN_GARBAGE:
        garbage = (b"garbage line", b"(a (b))", b"0.5: (x) [", b"()", m.data)[m.b % 5]
        return _splice(text, step.start(), step.start(), garbage + b"\n")
    return _splice(text, step.start(), step.end(), b"(" + b" ".join(words) + b")")


def _reverse(text: bytes, m: Mutation) -> bytes:
    del m
    return b"\n".join(reversed(text.split(b"\n")))


def _long(text: bytes, m: Mutation) -> bytes:
    return text * (10 + m.b % 1000)


_WHOLE_TEXT: dict[Kind, Callable[[bytes], bytes]] = {
    Kind.BOM: lambda text: b"\xef\xbb\xbf" + text,
    Kind.CRLF: lambda text: text.replace(b"\n", b"\r\n"),
    Kind.CR_ONLY: lambda text: text.replace(b"\n", b"\r"),
    Kind.EMPTY: lambda text: b"",
}
_EDITS: dict[Kind, Callable[[bytes, Mutation], bytes]] = {
    **dict.fromkeys((Kind.TOKEN_REPLACE, Kind.TOKEN_DELETE, Kind.TOKEN_DUPLICATE), _tokens),
    **dict.fromkeys((Kind.LINE_DELETE, Kind.LINE_DUPLICATE, Kind.LINE_SWAP), _lines),
    **dict.fromkeys((Kind.RANDOM_BYTES, Kind.OVERWRITE_BYTES, Kind.INVALID_UTF8,
                     Kind.PAREN_INSERT, Kind.TRUNCATE, Kind.HUGE_NAME, Kind.HUGE_NUMBER),
                    _bytes),
    Kind.PAREN_DELETE: _paren_delete,
    Kind.NUMBER_EDIT: _number,
    Kind.DEEP_NESTING: _nest,
    Kind.MANY_OBJECTS: _many_objects,
    Kind.QUANTIFY: _quantify,
    Kind.PLAN_REVERSE: _reverse,
    Kind.PLAN_LONG: _long,
}
_PLAN_STEPS = (Kind.PLAN_UNKNOWN_ACTION, Kind.PLAN_ARITY, Kind.PLAN_TYPES, Kind.PLAN_GARBAGE,
               Kind.PLAN_REPEAT_STEP)


def mutate(files: Files, m: Mutation, others: Mapping[str, bytes]) -> Files:
    """``files`` after ``m``; ``others`` are files of another seed (for OTHER_SEED)."""
    result = dict(files)
    names = sorted(result)
    target = m.target if m.target in result else names[m.a % len(names)]
    if m.kind in (*_PLAN_STEPS, Kind.PLAN_REVERSE, Kind.PLAN_LONG) and "plan" in result:
        target = "plan"
    content = result[target]
    if m.kind is Kind.DIRECTORY:
        result[target] = Special.DIRECTORY
    elif m.kind is Kind.MISSING:
        result[target] = Special.MISSING
    elif m.kind is Kind.SWAP_FILES:
        other = names[(names.index(target) + 1 + m.b) % len(names)]
        result[target], result[other] = result[other], content
    elif m.kind is Kind.OTHER_SEED:
        result[target] = others.get(target, b"")
    elif isinstance(content, Special):
        pass  # a directory or a missing file has no text to edit
    elif m.kind in _WHOLE_TEXT:
        result[target] = _WHOLE_TEXT[m.kind](content)
    elif m.kind in _PLAN_STEPS:
        problem = result.get("problem", b"")
        result[target] = _step(content, m, problem if isinstance(problem, bytes) else b"")
    else:
        result[target] = _EDITS[m.kind](content, m)
    return result
