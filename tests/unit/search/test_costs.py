"""Fast Downward's cost types on ground tasks, and plan cost."""

from __future__ import annotations

from artiplan.search.costs import CostType, adapt_costs, is_unit_cost, plan_cost
from artiplan.validate import validate_files
from artiplan.validate.planfile import load_plan
from search_tasks import FIXTURES, fixture_task


def test_cost_types_keep_the_operators_and_their_order() -> None:
    task = fixture_task("courier-costs")
    assert task.metric and not is_unit_cost(task)
    one, plus = adapt_costs(task, CostType.ONE), adapt_costs(task, CostType.PLUSONE)
    assert adapt_costs(task, CostType.NORMAL) is task
    for op, a, b in zip(task.operators, one.operators, plus.operators, strict=True):
        assert (a.name, a.args) == (b.name, b.args) == (op.name, op.args)
        assert (a.cost, b.cost) == ((1, op.cost + 1) if op.visible else (op.cost, op.cost))
    assert {op.cost for op in task.operators if op.name == "drive"} == {2, 3, 9}


def test_a_unit_cost_task_is_left_alone() -> None:
    task = fixture_task("stacker-either")
    assert is_unit_cost(task)
    assert adapt_costs(task, CostType.PLUSONE) is task


def test_plan_cost_is_what_the_validator_reports() -> None:
    task = fixture_task("courier-costs")
    folder = FIXTURES / "courier-costs"
    plan = load_plan(folder / "p01.plan")
    report = validate_files(folder / "domain.pddl", folder / "p01.pddl", plan)
    by_name = {(op.name, op.args): op for op in task.operators}
    ops = [by_name[(step.action, tuple(step.args))] for step in plan]
    assert report.valid and plan_cost(ops) == report.cost == 20
