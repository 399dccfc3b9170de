"""The ``artiplan`` unified-planning engine, on problems built with the UP API."""

from __future__ import annotations

from typing import Any

import pytest
import unified_planning.shortcuts as ups
from unified_planning.engines import PlanGenerationResultStatus as UPStatus

from artiplan.engines.protocol import Status
from artiplan.up import solve_up_problem, solve_up_problem_mapped  # registers the engine
from artiplan.up.engine import ArtiplanEngine


def _rotate(name: str, increase: bool, fluents: dict[str, Any], types: dict[str, Any]) -> Any:
    """The conditional ``increase-angle`` / ``decrease-angle`` (exact variant), in UP."""
    act = ups.InstantaneousAction(
        name, l1=types["link"], l2=types["link"], j=types["joint"], a1=types["angle"],
        a2=types["angle"],
    )
    l1, l2, j, a1, a2 = act.parameters
    connected, angle, before, affected = (
        fluents[k] for k in ("connected", "angle-joint", "angle-before", "affected")
    )
    act.add_precondition(connected(j, l1))
    act.add_precondition(connected(j, l2))
    act.add_precondition(ups.Not(ups.Equals(l1, l2)))
    act.add_precondition(angle(a1, j))
    act.add_precondition(before(a1, a2) if increase else before(a2, a1))
    js = ups.Variable("js", types["joint"])
    a3 = ups.Variable("a3", types["angle"])
    a4 = ups.Variable("a4", types["angle"])
    step = before(a3, a4) if increase else before(a4, a3)
    condition = ups.And(affected(js, l1, j), angle(a3, js), step)
    act.add_effect(angle(a3, js), False, condition, forall=[js, a3, a4])
    act.add_effect(angle(a4, js), True, condition, forall=[js, a3, a4])
    return act


def arm_problem(goal: tuple[int, int] = (1, 2)) -> Any:
    """Two joints on a 90° grid, absolute orientations, built with the UP API."""
    types = {name: ups.UserType(name) for name in ("link", "joint", "angle")}
    link, joint, angle_t = types["link"], types["joint"], types["angle"]
    fluents = {
        "connected": ups.Fluent("connected", ups.BoolType(), j=joint, l=link),
        "angle-joint": ups.Fluent("angle-joint", ups.BoolType(), a=angle_t, j=joint),
        "angle-before": ups.Fluent("angle-before", ups.BoolType(), a1=angle_t, a2=angle_t),
        "affected": ups.Fluent("affected", ups.BoolType(), js=joint, l=link, j=joint),
    }
    problem = ups.Problem("arm")
    for fluent in fluents.values():
        problem.add_fluent(fluent, default_initial_value=False)
    problem.add_action(_rotate("increase-angle", True, fluents, types))
    problem.add_action(_rotate("decrease-angle", False, fluents, types))
    links = [ups.Object(f"l{i}", link) for i in range(3)]
    joints = [ups.Object(f"j{i}", joint) for i in (1, 2)]
    angles = [ups.Object(f"d{d}", angle_t) for d in (0, 90, 180, 270)]
    problem.add_objects(links + joints + angles)
    for i, a in enumerate(angles):
        problem.set_initial_value(fluents["angle-before"](a, angles[(i + 1) % 4]), True)
    for i, j in enumerate(joints):
        problem.set_initial_value(fluents["connected"](j, links[i]), True)
        problem.set_initial_value(fluents["connected"](j, links[i + 1]), True)
        problem.set_initial_value(fluents["angle-joint"](angles[0], j), True)
    # Turning l1 about j1 moves l1, l2; l2 about j2 moves l2; l1 about j2 moves l1.
    for js, moved, about in [(0, 1, 0), (1, 1, 0), (1, 2, 1), (0, 1, 1)]:
        fact = fluents["affected"](joints[js], links[moved], joints[about])
        problem.set_initial_value(fact, True)
    problem.add_goal(fluents["angle-joint"](angles[goal[0]], joints[0]))
    problem.add_goal(fluents["angle-joint"](angles[goal[1]], joints[1]))
    return problem


def mutex_goal_problem() -> Any:
    """:func:`arm_problem` with both goals on j1 at once, d90 and d180: no plan."""
    problem = arm_problem()
    problem.clear_goals()
    angle = problem.fluent("angle-joint")
    problem.add_goal(angle(problem.object("d90"), problem.object("j1")))
    problem.add_goal(angle(problem.object("d180"), problem.object("j1")))
    return problem


@pytest.fixture(autouse=True)
def _quiet_credits() -> None:
    ups.get_environment().credits_stream = None


def _check_with_up(problem: Any, plan: Any) -> None:
    with ups.PlanValidator(name="sequential_plan_validator") as validator:
        assert validator.validate(problem, plan).status.name == "VALID"


#: The planner behind the engine in these tests (the engine's default is ``builtin``).
PLANNER = "fd-lama-first"


@pytest.mark.integration
def test_oneshot_planner_by_name_solves_a_conditional_problem() -> None:
    problem = arm_problem()
    assert ArtiplanEngine.supports(problem.kind)
    with ups.OneshotPlanner(name="artiplan", params={"planner": PLANNER}) as planner:
        result = planner.solve(problem)
    assert result.status is UPStatus.SOLVED_SATISFICING
    assert result.plan is not None and len(result.plan.actions) >= 2
    assert {a.action.name for a in result.plan.actions} <= {"increase-angle", "decrease-angle"}
    _check_with_up(problem, result.plan)
    assert float(result.metrics["cpu_seconds"]) >= 0


def test_supported_kind_is_honest_about_numbers() -> None:
    numeric = ups.Problem("counter")
    count = ups.Fluent("count", ups.IntType(0, 10))
    numeric.add_fluent(count, default_initial_value=0)
    bump = ups.InstantaneousAction("bump")
    bump.add_increase_effect(count, 1)
    numeric.add_action(bump)
    numeric.add_goal(ups.Equals(count, 3))
    assert not ArtiplanEngine.supports(numeric.kind)
    assert ArtiplanEngine.supports(arm_problem().kind)


@pytest.mark.integration
def test_unsolvable_up_problem() -> None:
    result = solve_up_problem(mutex_goal_problem(), PLANNER)
    assert result.status is Status.UNSOLVABLE
    assert result.plan is None


@pytest.mark.integration
def test_up_problem_through_an_artiplan_planner_maps_back_to_up_actions() -> None:
    problem = arm_problem(goal=(3, 1))
    solution = solve_up_problem_mapped(problem, "bfws")
    assert solution.result.status is Status.SOLVED, solution.result.message
    assert solution.up_plan is not None
    assert len(solution.up_plan.actions) == len(solution.result.plan or ())
    _check_with_up(problem, solution.up_plan)


def test_default_engine_is_the_builtin_planner() -> None:
    problem = arm_problem(goal=(2, 3))
    with ups.OneshotPlanner(name="artiplan") as planner:
        assert planner.name == "artiplan"
        result = planner.solve(problem)
    assert result.status is UPStatus.SOLVED_SATISFICING
    _check_with_up(problem, result.plan)
    unsolvable = arm_problem()
    angle = unsolvable.fluent("angle-joint")
    unsolvable.add_goal(angle(unsolvable.object("d180"), unsolvable.object("j1")))
    assert solve_up_problem(unsolvable).status is Status.UNSOLVABLE


def test_every_status_has_a_up_status_and_incomplete_is_not_a_proof() -> None:
    from artiplan.up.engine import STATUS

    assert set(STATUS) == set(Status)
    assert STATUS[Status.INCOMPLETE] is UPStatus.UNSOLVABLE_INCOMPLETELY
    assert STATUS[Status.UNSOLVABLE] is UPStatus.UNSOLVABLE_PROVEN


@pytest.mark.integration
def test_an_incomplete_search_that_gives_up_is_unsolvable_incompletely() -> None:
    # SIW's incomplete search gives up with an empty plan.
    with ups.OneshotPlanner(name="artiplan", params={"planner": "siw"}) as planner:
        result = planner.solve(mutex_goal_problem())
    assert result.status is UPStatus.UNSOLVABLE_INCOMPLETELY
    assert result.plan is None


def _toll_problem() -> Any:
    """From a to c: a toll road (cost 5, one step) or two roads through b (cost 1 each)."""
    problem = ups.Problem("toll")
    place = ups.UserType("place")
    at = ups.Fluent("at", ups.BoolType(), p=place)
    problem.add_fluent(at, default_initial_value=False)
    a, b, c = (ups.Object(n, place) for n in "abc")
    problem.add_objects([a, b, c])
    costs = {}
    for name, price, links in (("drive", 1, ((a, b), (b, c))), ("toll-drive", 5, ((a, c),))):
        link = ups.Fluent(f"{name}-link", ups.BoolType(), x=place, y=place)
        problem.add_fluent(link, default_initial_value=False)
        for x, y in links:
            problem.set_initial_value(link(x, y), True)
        act = ups.InstantaneousAction(name, x=place, y=place)
        x, y = act.parameters
        act.add_precondition(at(x))
        act.add_precondition(link(x, y))
        act.add_effect(at(x), False)
        act.add_effect(at(y), True)
        problem.add_action(act)
        costs[act] = ups.Int(price)
    problem.set_initial_value(at(a), True)
    problem.add_goal(at(c))
    problem.add_quality_metric(ups.MinimizeActionCosts(costs))
    return problem


def test_integer_action_costs_are_supported_and_minimised() -> None:
    problem = _toll_problem()
    assert ArtiplanEngine.supports(problem.kind)
    solution = solve_up_problem_mapped(problem, "builtin", search="astar")
    assert solution.result.status is Status.SOLVED and solution.result.optimal
    # The shortest plan is the toll road; the cheapest is the two roads (2 < 5).
    assert [a.action.name for a in solution.up_plan.actions] == ["drive", "drive"]
