"""Checked numbers for the CLI: :mod:`artiplan.values` readers as ``argparse`` types or as
one-line :class:`~artiplan.errors.InputError` checks (docs/explanation/limits.md)."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import TypeVar

from artiplan import values
from artiplan.errors import InputError

T = TypeVar("T")


def argtype(parse: Callable[[str], T]) -> Callable[[str], T]:
    """``parse`` as an argparse ``type``: its ValueError message becomes the usage error."""
    def convert(text: str) -> T:
        try:
            return parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    convert.__name__ = getattr(parse, "__name__", "value")
    return convert


def checked(parse: Callable[[str], T], text: str, option: str) -> T:
    """``parse(text)``, or an InputError ``OPTION must be …, got …`` (exit 2)."""
    try:
        return parse(text)
    except ValueError as exc:
        raise InputError(f"{option} {exc}") from None


SECONDS = argtype(values.seconds)
MEGABYTES = argtype(values.megabytes)
