"""Which registered planners can run on this machine, and why the others cannot."""

from __future__ import annotations

from artiplan.engines.protocol import Availability
from artiplan.engines.registry import PLANNERS, create
from artiplan.errors import ArtiplanError


def planner_availability(name: str) -> Availability:
    """Usable or not, with the reason: a missing binary, package or option."""
    try:
        planner = create(name)
    except ArtiplanError as exc:
        return Availability(False, str(exc))
    return planner.availability()


def all_availability() -> dict[str, Availability]:
    """Every registered planner, in registry order, with its availability."""
    return {name: planner_availability(name) for name in PLANNERS}
