"""The planners artiplan knows, by name: an explicit table of factories.

Each entry maps a planner name to a factory that takes keyword options (e.g. ``search=``
for the built-in planner) and returns a :class:`Planner`. :func:`create` checks the options
against the factory's signature before calling it, so an option the planner does not take
is the user's error, while a ``TypeError`` raised inside a planner is a bug and propagates.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from artiplan.engines import fd, lapkt
from artiplan.engines.builtin import BuiltinPlanner
from artiplan.engines.command import create as command_planner
from artiplan.engines.exact import ExactPlanner
from artiplan.engines.lpg import LPG
from artiplan.engines.protocol import Planner
from artiplan.errors import InputError

#: Planner name -> factory. Add one line per planner.
PLANNERS: dict[str, Callable[..., Planner]] = {
    "builtin": BuiltinPlanner,
    "exact": ExactPlanner,
    "fd-lama-first": fd.lama_first,
    "fd-lama": fd.lama,
    "fd": fd.search,
    "lpg": LPG,
    "bfws": lapkt.bfws,
    "siw": lapkt.siw,
    "command": command_planner,
}

#: The ``solve`` CLI's option names (``--planner-cmd``, ``--fd-search``) -> factory keywords.
OPTION_ALIASES = {"planner_cmd": "cmd", "fd_search": "search"}


def planner_names() -> list[str]:
    """Every registered planner name, in table order."""
    return list(PLANNERS)


def create(name: str, **options: Any) -> Planner:
    """Instantiate planner ``name`` with ``options``; an unknown name or option is an InputError.

    Options whose value is ``None`` are dropped (unset CLI options), and the CLI's option
    names are accepted for the factories' keywords (:data:`OPTION_ALIASES`). An unregistered
    ``name`` given a ``cmd`` template is a named command planner
    (:class:`~artiplan.engines.command.NamedCommand`).
    """
    chosen = {OPTION_ALIASES.get(k, k): v for k, v in options.items() if v is not None}
    factory = PLANNERS.get(name)
    if factory is None and chosen.get("cmd") is not None:
        # A named command planner (``--planner-cmd NAME=…``): the command planner, named so.
        factory, chosen = command_planner, {**chosen, "name": name}
    if factory is None:
        known = ", ".join(PLANNERS) or "none"
        raise InputError(f"unknown planner {name!r} (known: {known})")
    signature = inspect.signature(factory)
    try:
        signature.bind(**chosen)
    except TypeError as exc:
        given = ", ".join(sorted(chosen)) or "none"
        takes = ", ".join(signature.parameters) or "none"
        raise InputError(
            f"planner {name!r} does not take these options ({given}): {exc} (it takes: {takes})"
        ) from None
    return factory(**chosen)
