"""Operator costs as a search sees them: Fast Downward's cost types and plan cost.

A ground task's operators carry their real costs (docs/reference/solving.md: under a total-cost
metric an action costs its increases, else 1). Guidance often works better on adjusted
costs (Richter & Westphal's LAMA): ``ONE`` ignores the costs (plan length), ``PLUSONE``
adds 1 to every operator so that zero-cost actions are not free for the heuristic, which
would otherwise lead the search into long zero-cost detours. As in Fast Downward, both
leave a unit-cost task unchanged.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable
from dataclasses import replace

from artiplan.grounding.task import Operator, Task


class CostType(enum.Enum):
    """How operator costs are adjusted (Fast Downward's ``cost_type``)."""

    NORMAL = "normal"
    ONE = "one"
    PLUSONE = "plusone"


def is_unit_cost(task: Task) -> bool:
    """Whether every visible operator costs 1 (compiled helpers cost nothing anyway)."""
    return all(op.cost == 1 for op in task.operators if op.visible)


def adapt_costs(task: Task, cost_type: CostType) -> Task:
    """``task`` with its operators' costs adjusted; the same object when nothing changes.

    Operators keep their order, so index ``i`` names the same action in both tasks (the
    preferred operators a heuristic of the adjusted task reports are indices).
    """
    if cost_type is CostType.NORMAL or is_unit_cost(task):
        return task
    adjust = (lambda _c: 1) if cost_type is CostType.ONE else (lambda c: c + 1)
    operators = tuple(
        replace(op, cost=adjust(op.cost)) if op.visible else op for op in task.operators
    )
    return replace(task, operators=operators)


def plan_cost(plan: Iterable[Operator]) -> int:
    """The sum of the operators' costs (the total-cost VAL reports, or the length)."""
    return sum(op.cost for op in plan)
