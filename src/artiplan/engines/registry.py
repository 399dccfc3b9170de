"""The planners artiplan knows, by name: an explicit table, imported lazily.

Each entry maps a planner name to ``"module:factory"``; the factory takes keyword options
(e.g. ``search=`` for the built-in planner) and returns a :class:`Planner`.
"""

from __future__ import annotations

import importlib
from typing import Any

from artiplan.engines.protocol import Planner
from artiplan.errors import InputError

#: Planner name -> "module:factory". Add one line per planner.
PLANNERS: dict[str, str] = {
    "builtin": "artiplan.engines.builtin:BuiltinPlanner",
    "exact": "artiplan.engines.exact:ExactPlanner",
    "fd-lama-first": "artiplan.engines.fd:lama_first",
    "fd-lama": "artiplan.engines.fd:lama",
    "fd": "artiplan.engines.fd:search",
    "lpg": "artiplan.engines.lpg:create",
    "bfws": "artiplan.engines.lapkt:bfws",
    "siw": "artiplan.engines.lapkt:siw",
    "command": "artiplan.engines.command:create",
}


def planner_names() -> list[str]:
    """Every registered planner name, in table order."""
    return list(PLANNERS)


def create(name: str, **options: Any) -> Planner:
    """Instantiate planner ``name`` with ``options``; an unknown name is a clear error."""
    try:
        target = PLANNERS[name]
    except KeyError:
        known = ", ".join(PLANNERS) or "none"
        raise InputError(f"unknown planner {name!r} (known: {known})") from None
    module_name, _, factory_name = target.partition(":")
    factory = getattr(importlib.import_module(module_name), factory_name)
    try:
        planner: Planner = factory(**options)
    except TypeError as exc:
        # An option the planner does not take: the user's mistake, said in one line.
        given = ", ".join(sorted(options)) or "none"
        raise InputError(f"planner {name!r} does not take these options ({given}): {exc}") from None
    return planner
