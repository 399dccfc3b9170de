"""Option choices taken from a registry, imported only when they are needed.

Building the ``artiplan`` parser must not import the engines (``artiplan --help`` and
``artiplan generate`` stay fast), yet an option's choices should come from the registry
it names. :class:`RegistryChoices` is a container argparse accepts as ``choices=``: it
calls its loader on a membership test or a listing (a given value, or the help text).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator


class RegistryChoices:
    """The names ``load()`` returns (a registry's keys), loaded when first needed."""

    def __init__(self, load: Callable[[], Iterable[str]]) -> None:
        self._load = load

    def __iter__(self) -> Iterator[str]:
        return iter(list(self._load()))

    def __contains__(self, name: object) -> bool:
        return name in list(self._load())
