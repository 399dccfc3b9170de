"""``artiplan bench NAME …``: one sub-command per suite of :data:`artiplan.bench.suites.SUITES`.

Each suite's options are the fields of its options dataclass (:mod:`artiplan.bench.options`);
this module turns them into ``argparse`` arguments, builds the options from the parsed
namespace, runs the suite with stderr as its log and prints its report on stdout.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import sys
import types
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Field types read as themselves; other types need the option's ``parse``.
_PLAIN_TYPES: tuple[type, ...] = (int, float, str, Path)


class _AppendTuple(argparse.Action):
    """Like ``append``, into a tuple: the options dataclass's value, default ``()``."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        setattr(namespace, self.dest, (*getattr(namespace, self.dest), values))


def _converter(name: str, hint: Any, parse: Callable[[str], Any] | None) -> Callable[[str], Any]:
    """The argparse ``type`` of a field: its parser (ValueError → a usage error) or its type."""
    if parse is not None:
        from artiplan.cli.values import argtype

        return argtype(parse)
    members = [t for t in typing.get_args(hint) if t is not type(None)]
    plain = members[0] if isinstance(hint, types.UnionType) and len(members) == 1 else hint
    if plain in _PLAIN_TYPES:
        converter: Callable[[str], Any] = plain
        return converter
    raise TypeError(f"bench option {name}: type {hint} needs parse=")


def add_options(parser: argparse.ArgumentParser, options_type: type[Any]) -> None:
    """One argument per field of ``options_type``, as ``--field-name`` (or positional)."""
    from artiplan.bench.options import option_of

    hints = typing.get_type_hints(options_type)
    for field in dataclasses.fields(options_type):
        declared = option_of(field.metadata)
        flags = [f"--{field.name.replace('_', '-')}", *declared.aliases]
        if declared.short:
            flags.insert(0, declared.short)
        if hints[field.name] is bool:
            parser.add_argument(*flags, dest=field.name, action="store_true",
                                help=declared.help)
            continue
        extra: dict[str, Any] = {"metavar": declared.metavar} if declared.metavar else {}
        if declared.positional:
            parser.add_argument(field.name, type=_converter(field.name, hints[field.name],
                                                            declared.parse),
                                help=declared.help, **extra)
            continue
        if declared.repeat:  # a tuple field: each use of the flag adds one value
            parser.add_argument(*flags, dest=field.name, action=_AppendTuple,
                                default=field.default,
                                type=_converter(field.name, str, declared.parse),
                                help=declared.help, **extra)
            continue
        parser.add_argument(*flags, dest=field.name, default=field.default,
                            type=_converter(field.name, hints[field.name], declared.parse),
                            choices=declared.choices, help=declared.help, **extra)


def _run(name: str, args: argparse.Namespace) -> int:
    from artiplan.bench.suites import SUITES

    suite = SUITES[name]
    options = suite.options(**{f.name: vars(args)[f.name]
                               for f in dataclasses.fields(suite.options)})
    report = suite.run(options, sys.stderr)
    sys.stdout.write(report)
    return 0


def add_parser(subparsers: Any) -> None:
    """Register ``bench`` and one sub-command per suite."""
    from artiplan.bench.suites import SUITES

    parser = subparsers.add_parser("bench", help="run a benchmark and report ratios")
    benches = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK", required=True)
    for name, suite in SUITES.items():
        sub = benches.add_parser(name, help=suite.help)
        add_options(sub, suite.options)
        sub.set_defaults(func=functools.partial(_run, name))
