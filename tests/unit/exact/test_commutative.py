"""The ground route: CAP-style chains against breadth-first search through the validator's
simulator, disguised and cost variants, the paper's models, and the reasons for refusals."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.errors import NotArticulatedError
from artiplan.exact.abelian import Method
from artiplan.exact.commutative import recognise_commutative
from artiplan.exact.solve import Route, commutative_task, solve_ground, solve_task
from artiplan.exact.transitions import Reason, Refusal
from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.grounding.ground import ground
from artiplan.instances import generate_instance
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.pddl.syntax import Domain, Problem
from artiplan.validate import validate
from commutative_tasks import (
    CAP_DOMAIN,
    FIXTURES,
    cap_problem,
    disguised,
    limited,
    limited_problem,
    parse,
    simulator_distances,
    with_costs,
)


def fixture(name: str) -> tuple[Domain, Problem]:
    domain = load_domain(FIXTURES / name / "domain.pddl")
    return domain, load_problem(FIXTURES / name / "p01.pddl", domain)


def angles(state: frozenset[tuple[str, ...]]) -> dict[str, int]:
    return {a[1]: int(a[2][1:]) for a in state if a[0] == "angleof"}


def test_the_cap_fixture_is_recognised_on_the_ground_task() -> None:
    found = commutative_task(*fixture("cap-simplified"))
    assert found.sizes == (36,) * 4
    assert sorted(found.variables) == sorted(f"(angleof {n} ?)" for n in
                                             ("upper", "fore", "hand", "finger"))
    # Turning link k, either way: a suffix of the chain, one step, cost 1.
    assert len(found.transformations) == 8
    assert sorted(len(t.shift) for t in found.transformations) == [1, 1, 2, 2, 3, 3, 4, 4]
    solution = solve_task(*fixture("cap-simplified"))
    assert solution.route is Route.GROUND and solution.methods == (Method.INTERVALS,)
    assert validate(*fixture("cap-simplified"), solution.plan).valid
    assert {s.action for s in solution.plan} == {"increase_angle", "decrease_angle"}


@pytest.mark.parametrize(("links", "step"), [(1, 10), (2, 10), (3, 60)])
def test_cap_optimum_equals_bfs_over_the_simulator(links: int, step: int) -> None:
    domain, problem = parse(CAP_DOMAIN, cap_problem(links, step, [0] * links, [0] * links))
    dist = simulator_distances(domain, problem)
    assert len(dist) == (360 // step) ** links  # every assignment is a reachable state
    rng = random.Random(links * step)
    for state in rng.sample(sorted(dist, key=sorted), 10):
        goal = angles(state)
        task = parse(CAP_DOMAIN, cap_problem(links, step, [0] * links, [
            goal[f"m{i}"] // step for i in range(1, links + 1)]))
        solution = solve_ground(*task)
        assert solution.cost == len(solution.plan) == dist[state]
        assert validate(*task, solution.plan).valid


@pytest.mark.parametrize(("links", "step", "seed"), [(3, 10, 0), (4, 30, 1), (5, 45, 2)])
def test_cap_optimum_equals_admissible_astar(
    tmp_path: Path, links: int, step: int, seed: int
) -> None:
    rng = random.Random(seed)
    size = 360 // step
    text = cap_problem(links, step, [rng.randrange(size) for _ in range(links)],
                       [rng.randrange(size) for _ in range(links)])
    (tmp_path / "domain.pddl").write_text(CAP_DOMAIN)
    (tmp_path / "problem.pddl").write_text(text)
    astar = create("builtin", search="astar").solve(
        tmp_path / "domain.pddl", tmp_path / "problem.pddl", Limits(60)
    )
    assert astar.status is Status.SOLVED and astar.optimal and astar.plan is not None
    exact = create("exact").solve(tmp_path / "domain.pddl", tmp_path / "problem.pddl", Limits())
    assert exact.status is Status.SOLVED and exact.plan is not None
    assert len(exact.plan) == len(astar.plan) == solve_task(*parse(CAP_DOMAIN, text)).cost
    assert exact.stats["route"] == "ground"


def test_free_links_and_costs_match_uniform_cost_search() -> None:
    costly = with_costs(CAP_DOMAIN, 1, 3)
    for goal in ([5, 1, None], [None, 7, 2], [3, None, None]):
        for domain_text, metric in ((CAP_DOMAIN, False), (costly, True)):
            task = parse(domain_text, cap_problem(3, 45, [0, 2, 4], goal, metric=metric))
            dist = simulator_distances(*task)
            wanted = {f"m{i}": g * 45 for i, g in enumerate(goal, 1) if g is not None}
            best = min(d for s, d in dist.items() if wanted.items() <= angles(s).items())
            solution = solve_task(*task)
            assert solution.cost == best
            report = validate(*task, solution.plan)
            assert report.valid and report.cost == best


def test_renamed_and_reordered_tasks_have_the_same_optimum() -> None:
    rng = random.Random(7)
    for links, step in [(4, 10), (6, 30)]:
        size = 360 // step
        start = [rng.randrange(size) for _ in range(links)]
        goal = [rng.randrange(size) for _ in range(links)]
        plain = parse(CAP_DOMAIN, cap_problem(links, step, start, goal))
        expected = solve_task(*plain).cost
        domain_text, problem_text = disguised(CAP_DOMAIN, cap_problem(links, step, start, goal),
                                              rng)
        assert "angleof" not in domain_text.lower() and "m1" not in problem_text.split("(:init")[1]
        task = parse(domain_text, problem_text)
        solution = solve_task(*task)
        assert solution.cost == expected and validate(*task, solution.plan).valid


def test_links_that_carry_others_in_a_ring_take_the_group_search() -> None:
    # Turning m1 carries m2, m2 carries m3, m3 carries m1: no prefix/suffix order exists.
    ring = [(2, 1), (3, 2), (1, 3)]
    task = parse(CAP_DOMAIN, cap_problem(3, 60, [0, 0, 0], [0, 0, 0], affected=ring))
    dist = simulator_distances(*task)
    for state in random.Random(1).sample(sorted(dist, key=sorted), 8):
        goal = angles(state)
        text = cap_problem(3, 60, [0, 0, 0], [goal[f"m{i}"] // 60 for i in (1, 2, 3)],
                           affected=ring)
        solution = solve_task(*parse(CAP_DOMAIN, text))
        assert solution.methods == (Method.QUOTIENT,) and solution.cost == dist[state]


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize("variant", list(Variant))
def test_the_paper_models_agree_on_both_routes(model: Model, variant: Variant) -> None:
    for joints, step, seed in [(1, 90, 0), (3, 60, 1), (6, 30, 2), (9, 10, 3)]:
        instance = generate_instance(model, joints, step, seed, variant=variant)
        task = parse(domain_pddl(model, variant), problem_pddl(instance))
        chain, grounded = solve_task(*task), solve_ground(*task)
        assert chain.route is Route.CHAIN and grounded.route is Route.GROUND
        assert grounded.cost == chain.cost and validate(*task, grounded.plan).valid


def test_action_costs_are_honoured_not_ignored() -> None:
    # The chain route would take one decrease (cost 5) for j2 d0 → d270; three increases
    # cost 3. A metric sends the task to the ground route, which weighs the costs.
    domain, problem = fixture("arm-costs")
    text = (FIXTURES / "arm-costs" / "domain.pddl").read_text().replace(
        "(increase (total-cost) 3)", "(increase (total-cost) 5)")
    task = parse(text, (FIXTURES / "arm-costs" / "p01.pddl").read_text())
    solution = solve_task(*task)
    assert solution.route is Route.GROUND and solution.cost == 1 + 3
    assert [s.action for s in solution.plan].count("increase-angle") == 4
    assert solve_task(domain, problem).cost == 4


def refusal(domain: Domain, problem: Problem) -> Refusal:
    found = recognise_commutative(ground(domain, problem))
    assert isinstance(found, Refusal)
    return found


def test_a_joint_limited_chain_is_refused_as_state_dependent() -> None:
    task = parse(limited(CAP_DOMAIN), limited_problem(3, 30, [0, 0, 0], [1, 2, 3], limit=2))
    found = refusal(*task)
    assert found.reason is Reason.STATE_DEPENDENT
    assert "(angleof m2 ?)" in found.why and "does not apply in every state" in found.why
    with pytest.raises(NotArticulatedError, match="--search astar"):
        solve_task(*task)
    # Limits wide enough to allow every bend leave the task commutative again.
    wide = parse(limited(CAP_DOMAIN), limited_problem(3, 30, [0, 0, 0], [1, 2, 3], limit=6))
    assert solve_task(*wide).cost == solve_task(*parse(
        CAP_DOMAIN, cap_problem(3, 30, [0, 0, 0], [1, 2, 3]))).cost


def test_refusals_name_the_operator_and_the_variable(teriyaki: Path) -> None:
    depot = refusal(*fixture("depot-typed"))
    assert depot.reason is Reason.NOT_A_VARIABLE and "operator (" in depot.why
    courier = refusal(*fixture("courier-costs"))
    assert courier.reason is Reason.NOT_A_VARIABLE and "(parcel-at " in courier.why
    assert refusal(*fixture("circuit-derived")).reason is Reason.DERIVED
    gripper = load_domain(teriyaki / "domains" / "domain_m_0.pddl")
    found = refusal(gripper, load_problem(teriyaki / "problems" / "p00001.pddl", gripper))
    assert found.reason is Reason.NOT_A_VARIABLE and "(free g" in found.why
    # A "reset" operator sets a link to a0 whatever its angle: not a shift.
    reset = CAP_DOMAIN.replace("(NextAngle ?a1 ?a2 - angle))",
                               "(NextAngle ?a1 ?a2 - angle) (Zero ?a - angle))")
    reset = reset.replace("  (:action decrease_angle", """  (:action reset
    :parameters (?l - link ?a ?z - angle)
    :precondition (and (AngleOf ?l ?a) (Zero ?z))
    :effect (and (not (AngleOf ?l ?a)) (AngleOf ?l ?z)))
  (:action decrease_angle""")
    problem = cap_problem(2, 90, [0, 1], [2, 3]).replace("(:init ", "(:init (Zero a0) ")
    found = refusal(*parse(reset, problem))
    assert found.reason is Reason.NO_CYCLE and "(angleof m" in found.why
    negative = cap_problem(2, 90, [0, 1], [2, 3]).replace(
        "(:goal (and ", "(:goal (and (not (AngleOf m1 a90)) ")
    assert refusal(*parse(CAP_DOMAIN, negative)).reason is Reason.GOAL


def test_a_state_dependent_cost_is_refused() -> None:
    # A cheap way to turn a link, but only from a0: the same shift costs 1 or 2 by state.
    costly = with_costs(CAP_DOMAIN, 2, 2).replace(
        "(NextAngle ?a1 ?a2 - angle))", "(NextAngle ?a1 ?a2 - angle) (Zero ?a - angle))")
    start = costly.index("  (:action increase_angle")
    end = costly.index("  (:action decrease_angle")
    quick = costly[start:end].replace("increase_angle", "quick_turn").replace(
        "(increase (total-cost) 2)", "(increase (total-cost) 1)").replace(
        "(AngleOf ?child_link ?a1) (NextAngle", "(Zero ?a1) (AngleOf ?child_link ?a1) (NextAngle",
        1)
    problem = cap_problem(2, 90, [0, 1], [2, 3], metric=True).replace(
        "(:init ", "(:init (Zero a0) ")
    task = parse(costly[:end] + quick + costly[end:], problem)
    found = refusal(*task)
    assert found.reason is Reason.COST_DEPENDS and "depends on the state" in found.why
