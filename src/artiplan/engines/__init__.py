"""Planners behind one small protocol: built-in, exact, and adapters to external binaries."""

from artiplan.engines.protocol import Limits, Planner, PlanResult, Status

__all__ = ["Limits", "PlanResult", "Planner", "Status"]
