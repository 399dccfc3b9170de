"""Planners behind one small protocol: built-in, exact, and adapters to external binaries."""

from artiplan.engines.protocol import Availability, Limits, Planner, PlanResult, Status

__all__ = ["Availability", "Limits", "PlanResult", "Planner", "Status"]
