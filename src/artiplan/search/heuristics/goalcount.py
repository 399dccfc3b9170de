"""The goal-count heuristic and the blind heuristic (0 on goals, the cheapest step elsewhere)."""

from __future__ import annotations

from artiplan.grounding.task import Task
from artiplan.search.heuristics.base import NoPreferredOperators


class GoalCount(NoPreferredOperators):
    """Number of goal literals not satisfied."""

    name = "goalcount"
    admissible = False  # one operator may achieve several goal literals
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.goal = task.goal
        self.goal_neg = task.goal_neg

    def __call__(self, state: int) -> int | None:
        return (self.goal & ~state).bit_count() + (self.goal_neg & state).bit_count()


class Blind(NoPreferredOperators):
    """Admissible and uninformed: 0 in goal states, the cheapest operator's cost elsewhere
    (1 on a unit-cost task)."""

    name = "blind"
    admissible = True
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.task = task
        self.floor = min((op.cost for op in task.operators), default=1)

    def __call__(self, state: int) -> int | None:
        return 0 if self.task.goal_reached(state) else self.floor
