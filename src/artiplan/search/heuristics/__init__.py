"""Heuristics: small callable classes built from a ground task, registered by name."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol

from artiplan.grounding.task import Task
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.goalcount import Blind, GoalCount
from artiplan.search.heuristics.lmcount import LMCount, LMSum
from artiplan.search.heuristics.projection import ProjectionMax, ProjectionSum
from artiplan.search.heuristics.relaxed import HAdd, HMax


class Heuristic(Protocol):
    """A state evaluator: an estimate of the goal distance, or None for a dead end.

    Values are in the costs of the task it was built from (the plan length on a unit-cost
    task; see :mod:`artiplan.search.costs` for adjusted costs). Every heuristic declares
    what the engines may rely on, instead of the engines probing for it: ``admissible``
    (never overestimates, so A* with it proves optimality and a bounded search may prune on
    g + h), ``preferred_mask`` (facts whose operators are the candidates for an improving
    step, for the lazy greedy expansion; 0 when it has none) and ``helpful`` (whether
    :meth:`preferred` names preferred operators, as h_FF's helpful actions do).
    """

    name: str
    admissible: bool
    preferred_mask: int
    helpful: bool

    def __call__(self, state: int) -> int | None: ...

    def preferred(self, state: int) -> Sequence[int]:
        """Indices into the task's operators preferred in ``state``, the state of the last
        call (empty for a heuristic that is not ``helpful``)."""
        ...


#: Heuristic name -> factory from a ground task. Add one line per heuristic.
HEURISTICS: dict[str, Callable[[Task], Heuristic]] = {
    "projection": ProjectionSum,
    "pmax": ProjectionMax,
    "hmax": HMax,
    "hadd": HAdd,
    "hff": HFF,
    "lmcount": LMCount,
    "lmsum": LMSum,
    "goalcount": GoalCount,
    "blind": Blind,
}
