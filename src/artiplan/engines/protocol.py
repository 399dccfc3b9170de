"""The one interface every planner shares: ``solve(domain, problem, limits) -> PlanResult``."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol, runtime_checkable

from artiplan.plan import Plan


class Status(enum.Enum):
    """How a planner run ended."""

    SOLVED = "solved"
    #: The planner proved that no plan exists.
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    UNSUPPORTED = "unsupported"
    ERROR = "error"
    #: An incomplete search gave up without a plan, and without a proof that none exists
    #: (unified-planning's ``UNSOLVABLE_INCOMPLETELY``).
    INCOMPLETE = "incomplete"


@dataclass(frozen=True, slots=True)
class Limits:
    """Resource limits for one run. ``cpu_seconds`` is the paper's cutoff (300 CPU-s)."""

    cpu_seconds: float | None = 300.0
    wall_seconds: float | None = None
    memory_mb: int | None = None

    def describe(self) -> str:
        """The limits for a message: ``CPU 2 s, wall 2 s, memory 500 MB`` (or ``none``)."""
        parts = [f"{label} {value:g} {unit}" for label, value, unit in (
            ("CPU", self.cpu_seconds, "s"), ("wall", self.wall_seconds, "s"),
            ("memory", self.memory_mb, "MB")) if value is not None]
        return ", ".join(parts) or "none"


@dataclass(frozen=True, slots=True)
class PlanResult:
    """What a planner run produced. ``plan`` is set (and validated) iff status is SOLVED."""

    status: Status
    planner: str
    plan: Plan | None = None
    cpu_seconds: float = 0.0
    wall_seconds: float = 0.0
    peak_memory_mb: float = 0.0
    log_path: Path | None = None
    message: str = ""
    stats: Mapping[str, float | int | str] = field(default_factory=dict)
    optimal: bool = False


@dataclass(frozen=True, slots=True)
class Availability:
    """Whether a planner can run on this machine, and if not why (binary missing, …)."""

    usable: bool
    reason: str = ""


@runtime_checkable
class Planner(Protocol):
    """A planner: built-in search, the exact solver, or an external binary."""

    @property
    def name(self) -> str:
        """Short identifier, e.g. ``builtin``, ``exact``, ``fd-lama-first``."""
        ...

    def availability(self) -> Availability:
        """Usable or not on this machine (an external binary can be missing), with the reason."""
        ...

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Plan for the task given as PDDL files, within ``limits``; never raises on failure
        (options that cannot make any run, such as ``fd`` without a search, are InputError)."""
        ...
