"""Plan cost as VAL computes it: total-cost under ``(:metric minimize (total-cost))``, else length.

A step's cost is the sum of its action's ``(increase (total-cost) …)`` amounts, each a
number or a fluent with an initial value (static: only total-cost ever changes). Costs do
not depend on the state, so a plan's cost needs no simulation.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from artiplan.pddl.syntax import TOTAL_COST, Action, Domain, Problem, Variable
from artiplan.plan import Plan

Values = Mapping[tuple[str, ...], int]


class UndefinedValueError(Exception):
    """A cost fluent without an initial value (VAL: "undefined expression")."""

    def __init__(self, key: tuple[str, ...]) -> None:
        super().__init__(f"({' '.join(key)})")
        self.key = key


def initial_values(problem: Problem) -> dict[tuple[str, ...], int]:
    """The problem's numeric values by ``(function, arg, …)``."""
    return {(v.name, *v.args): v.value for v in problem.values}


def action_cost(action: Action, env: Mapping[str, str], values: Values) -> int:
    """What one ground action adds to total-cost (``env`` binds its parameters)."""
    total = 0
    for increase in action.costs:
        amount = increase.amount
        if isinstance(amount, int):
            total += amount
            continue
        args = (env[t.name] if isinstance(t, Variable) else t.name for t in amount.args)
        key = (amount.name, *args)
        value = values.get(key)
        if value is None:
            raise UndefinedValueError(key)
        total += value
    return total


@dataclass(frozen=True, slots=True)
class PlanCost:
    """A plan's value: total-cost under the metric (``metric``), else its length."""

    value: int
    metric: bool

    def comment(self, optimal: bool = False) -> str:
        """The IPC plan file's last line, as Fast Downward writes it."""
        if self.metric:
            return f"; cost = {self.value} (general cost)"
        return f"; cost = {self.value} ({'optimal' if optimal else 'unit cost'})"


def plan_cost(domain: Domain, problem: Problem, plan: Plan) -> PlanCost:
    """The cost of a plan (its steps must name the domain's actions with the right arity)."""
    if problem.metric is None:
        return PlanCost(len(plan), False)
    values = initial_values(problem)
    total = values.get((TOTAL_COST,), 0)
    for step in plan:
        action = domain.action(step.action)
        if action is None:
            raise KeyError(step.action)
        env = dict(zip((p.name for p in action.parameters), step.args, strict=True))
        total += action_cost(action, env, values)
    return PlanCost(total, True)
