"""The class, not the examples: the exact solver recognises commutative tasks however they
are written (names, types, constants, operator split, argument and fact order), and every
task it solves gets the optimum of a search through the validator's simulator; tasks
outside the class are refused with a reason, never given a wrong "optimal" plan."""

from __future__ import annotations

import itertools
import random
from collections import Counter
from pathlib import Path

import pytest

from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.errors import NotArticulatedError, SizeLimitError, UnsolvableError
from artiplan.exact.solve import Route, solve_task
from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.instances import generate_instance
from artiplan.instances.files import write_instance_files
from artiplan.instances.spatial import generate_spatial_instance
from artiplan.pddl.syntax import Domain, Problem
from artiplan.validate import validate
from commutative_tasks import CAP_DOMAIN, FIXTURES, cap_problem, parse, simulator_distances
from task_variants import Shape, cap_variant, random_ground_task, scramble

SHAPES = [
    Shape(typing, constants, operators, angle_first, parent_first)
    for typing, constants, operators, angle_first, parent_first in itertools.product(
        ("typed", "untyped", "deep"), (False, True), ("pair", "direction", "increase"),
        (False, True), (False, True))
]


def best_goal_cost(domain: Domain, problem: Problem) -> int | None:
    """The cheapest cost to a goal state, searched through the simulator (None: none)."""
    from artiplan.validate.semantics import Simulator

    sim = Simulator(domain, problem)
    costs = [c for s, c in simulator_distances(domain, problem).items() if sim.goal_holds(s)]
    return min(costs) if costs else None


def check_optimal(domain: Domain, problem: Problem) -> None:
    """Solved by the exact solver at the searched optimum, and the plan validates."""
    solution = solve_task(domain, problem)
    assert solution.cost == best_goal_cost(domain, problem)
    report = validate(domain, problem, solution.plan)
    assert report.valid
    assert (report.cost if problem.metric is not None else len(solution.plan)) == solution.cost


@pytest.mark.parametrize("shape", random.Random(14).sample(SHAPES, 12), ids=repr)
def test_a_cap_chain_written_any_way_gets_the_searched_optimum(shape: Shape) -> None:
    rng = random.Random(repr(shape))
    size = rng.choice((4, 5, 6))
    initial = [rng.randrange(size) for _ in range(3)]
    goal: list[int | None] = [rng.randrange(size) for _ in range(3)]
    goal[rng.randrange(3)] = None
    domain, problem = parse(*cap_variant(shape, size, initial, goal, rng=rng))
    check_optimal(domain, problem)


def test_every_way_of_writing_the_chain_is_recognised() -> None:
    # All 72 shapes of one task: the same transformations and optimum per operator set.
    rng = random.Random(3)
    start, goal = [0, 3, 7], [5, None, 2]
    found = set()
    for shape in SHAPES:
        solution = solve_task(*parse(*cap_variant(shape, 8, start, goal, rng=rng)))
        assert solution.route is Route.GROUND
        found.add((shape.operators != "increase", solution.stats["transformations"],
                   solution.cost))
    plain = solve_task(*parse(CAP_DOMAIN, cap_problem(3, 45, start, goal))).cost
    two_way = {f for f in found if f[0]}
    assert two_way == {(True, 6, plain)} and len(found) == 2


@pytest.mark.parametrize(("model", "variant"), [(m, v) for m in Model.planar() for v in Variant])
def test_a_scrambled_paper_task_takes_the_ground_route_to_the_same_optimum(
    model: Model, variant: Variant
) -> None:
    rng = random.Random(f"{model}{variant}")
    for joints, step in [(3, 60), (5, 30)]:
        instance = generate_instance(model, joints, step, rng.randrange(100), variant=variant)
        texts = domain_pddl(model, variant), problem_pddl(instance)
        expected = solve_task(*parse(*texts))
        task = parse(*scramble(*texts, rng))
        solution = solve_task(*task)
        assert solution.route is Route.GROUND and expected.route is Route.CHAIN
        assert solution.cost == expected.cost and validate(*task, solution.plan).valid


@pytest.mark.parametrize("name", ["cap-simplified", "one-operator", "arm-costs"])
def test_scrambled_fixtures_keep_their_optimum(name: str) -> None:
    folder = FIXTURES / name
    texts = (folder / "domain.pddl").read_text(), (folder / "p01.pddl").read_text()
    expected = solve_task(*parse(*texts)).cost
    for seed in range(2):
        task = parse(*scramble(*texts, random.Random(seed)))
        solution = solve_task(*task)
        assert solution.cost == expected
        report = validate(*task, solution.plan)
        assert report.valid and (report.cost or len(solution.plan)) == expected


def test_random_tasks_are_solved_at_the_optimum_or_refused() -> None:
    outcomes: Counter[str] = Counter()
    for seed in range(90):
        rng = random.Random(seed)
        domain_text, problem_text, in_class = random_ground_task(rng, metric=seed % 2 == 1)
        task = parse(domain_text, problem_text)
        best = best_goal_cost(*task)
        try:
            solution = solve_task(*task)
        except (NotArticulatedError, SizeLimitError) as exc:
            assert not in_class, (seed, str(exc))
            assert str(exc).startswith(("not an articulated-object problem: ", "too large"))
            outcomes["refused"] += 1
            continue
        except UnsolvableError:
            assert best is None, seed
            outcomes["unsolvable"] += 1
            continue
        assert solution.cost == best, (seed, domain_text, problem_text)
        report = validate(*task, solution.plan)
        assert report.valid, seed
        outcomes["in class" if in_class else "solved, not by construction"] += 1
    # Both sides of the border are exercised, not just one.
    assert outcomes["in class"] >= 20 and outcomes["refused"] >= 20, outcomes


def test_a_3d_instance_is_unsupported_with_the_reason(tmp_path: Path) -> None:
    instance = generate_spatial_instance(Model.BASIC3D, 2, 1)
    folder = write_instance_files(instance, tmp_path / "t")
    planner = create("exact")
    for domain in (folder / "instance.json", folder / "domain.pddl"):
        result = planner.solve(domain, folder / "instance.json", Limits())
        assert result.status is Status.UNSUPPORTED and result.plan is None
        assert "3D task: rotations in space do not commute" in result.message
    pddl = planner.solve(folder / "domain.pddl", folder / "problem.pddl", Limits())
    assert pddl.status is Status.UNSUPPORTED and "do not form one cycle" in pddl.message


def test_a_range_of_angles_is_refused_and_two_circles_are_two_groups() -> None:
    # A joint range, not a circle: no step from the last angle back to the first.
    text = cap_problem(2, 90, [0, 1], [2, 3]).replace(" (NextAngle a270 a0)", "")
    with pytest.raises(NotArticulatedError, match="do not form one cycle"):
        solve_task(*parse(CAP_DOMAIN, text))
    # Two circles of angles, a link on each: each link's reachable angles are one circle.
    text = cap_problem(2, 90, [0, 2], [1, 2]).replace(
        "(NextAngle a90 a180)", "(NextAngle a90 a0)").replace(
        "(NextAngle a270 a0)", "(NextAngle a270 a180)")
    check_optimal(*parse(CAP_DOMAIN, text))
