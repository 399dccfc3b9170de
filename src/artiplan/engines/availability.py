"""Which registered planners can run on this machine, and why the others cannot."""

from __future__ import annotations

from artiplan.engines.protocol import Availability, ReportsAvailability
from artiplan.engines.registry import PLANNERS, create
from artiplan.errors import ArtiplanError


def planner_availability(name: str) -> Availability:
    """Usable or not, with the reason: a missing module, binary, package or option."""
    try:
        planner = create(name)
    except ImportError as exc:
        return Availability(False, f"module not importable: {exc}")
    except ArtiplanError as exc:
        return Availability(False, str(exc))
    if isinstance(planner, ReportsAvailability):
        return planner.availability()
    return Availability(True, "pure Python, always available")


def all_availability() -> dict[str, Availability]:
    """Every registered planner, in registry order, with its availability."""
    return {name: planner_availability(name) for name in PLANNERS}
