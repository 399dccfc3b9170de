"""Heuristics: small callable classes built from a ground task, registered by name."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from artiplan.grounding.task import Task
from artiplan.search.heuristics.goalcount import Blind, GoalCount
from artiplan.search.heuristics.projection import ProjectionMax, ProjectionSum
from artiplan.search.heuristics.relaxed import HFF, HAdd, HMax


class Heuristic(Protocol):
    """A state evaluator: an estimate of the goal distance, or None for a dead end.

    Every heuristic declares what the engines may rely on, instead of the engines probing
    for it: ``admissible`` (never overestimates, so A* with it proves optimality and a
    bounded search may prune on g + h) and ``preferred_mask`` (facts whose operators are the
    candidates for an improving step, for the lazy greedy expansion; 0 when it has none).
    """

    name: str
    admissible: bool
    preferred_mask: int

    def __call__(self, state: int) -> int | None: ...


#: Heuristic name -> factory from a ground task. Add one line per heuristic.
HEURISTICS: dict[str, Callable[[Task], Heuristic]] = {
    "projection": ProjectionSum,
    "pmax": ProjectionMax,
    "hmax": HMax,
    "hadd": HAdd,
    "hff": HFF,
    "goalcount": GoalCount,
    "blind": Blind,
}
