"""Heuristics: small callable classes built from a ground task, by name."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from artiplan.grounding.task import Task


class Heuristic(Protocol):
    """A state evaluator: an estimate of the goal distance, or None for a dead end."""

    name: str

    def __call__(self, state: int) -> int | None: ...


def _projection(task: Task) -> Heuristic:
    from artiplan.search.heuristics.projection import ProjectionSum

    return ProjectionSum(task)


def _projection_max(task: Task) -> Heuristic:
    from artiplan.search.heuristics.projection import ProjectionMax

    return ProjectionMax(task)


def _relaxed(kind: str) -> Callable[[Task], Heuristic]:
    def build(task: Task) -> Heuristic:
        from artiplan.search.heuristics import relaxed

        if kind == "hmax":
            return relaxed.HMax(task)
        if kind == "hadd":
            return relaxed.HAdd(task)
        return relaxed.HFF(task)

    return build


def _goalcount(task: Task) -> Heuristic:
    from artiplan.search.heuristics.goalcount import GoalCount

    return GoalCount(task)


def _blind(task: Task) -> Heuristic:
    from artiplan.search.heuristics.goalcount import Blind

    return Blind(task)


#: Heuristic name -> factory from a task. Explicit; add one line per heuristic.
HEURISTICS: dict[str, Callable[[Task], Heuristic]] = {
    "projection": _projection,
    "pmax": _projection_max,
    "hmax": _relaxed("hmax"),
    "hadd": _relaxed("hadd"),
    "hff": _relaxed("hff"),
    "goalcount": _goalcount,
    "blind": _blind,
}
