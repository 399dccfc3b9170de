"""The exact solver on real PDDL: BFS through the validator's simulator, recognition of
hand-edited tasks, and clear refusals of tasks that are not articulated chains."""

from __future__ import annotations

import dataclasses
import random
import re
from pathlib import Path

import pytest

from artiplan.errors import NotArticulatedError, UnsolvableError
from artiplan.exact import (
    instance_chain,
    optimal_length,
    optimal_moves,
    recognise,
    solve_exact,
    solve_instance,
)
from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.instances import generate_instance
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.pddl.syntax import And, Atom, Constant, Domain, Not, Problem
from artiplan.validate import validate
from commutative_tasks import simulator_distances

COMBOS = [(m, v) for m in Model.planar() for v in Variant]


def texts(model: Model, variant: Variant, joints: int, step: int, seed: int) -> tuple[str, str]:
    instance = generate_instance(model, joints, step, seed, variant=variant)
    return domain_pddl(model, variant), problem_pddl(instance)


def parse(domain_text: str, problem_text: str) -> tuple[Domain, Problem]:
    domain = parse_domain(domain_text, "domain.pddl")
    return domain, parse_problem(problem_text, "problem.pddl", domain)


def with_goal(problem: Problem, atoms: list[tuple[str, str]]) -> Problem:
    goal = And(tuple(Atom("angle-joint", (Constant(a), Constant(j))) for a, j in atoms))
    return dataclasses.replace(problem, goal=goal)


def angles_of(state: frozenset[tuple[str, ...]]) -> list[tuple[str, str]]:
    return sorted((atom[1], atom[2]) for atom in state if atom[0] == "angle-joint")


@pytest.mark.parametrize(("model", "variant"), COMBOS)
@pytest.mark.parametrize(("joints", "step"), [(2, 90), (3, 90), (2, 60), (3, 120)])
def test_dp_equals_bfs_over_the_simulator_state_space(
    model: Model, variant: Variant, joints: int, step: int
) -> None:
    domain, problem = parse(*texts(model, variant, joints, step, seed=joints * step))
    dist = simulator_distances(domain, problem)
    assert len(dist) == (360 // step) ** joints  # the whole group is reachable
    chain = recognise(domain, problem)
    for state, distance in dist.items():  # every goal, through the chain's own indices
        values = {j: a for a, j in angles_of(state)}
        goal = tuple(chain.angles.index(values[j]) for j in chain.joints)
        moves = optimal_moves(dataclasses.replace(chain, goal=goal))
        assert sum(abs(m.amount) for m in moves) == distance
    rng = random.Random(joints)
    for state in rng.sample(sorted(dist, key=sorted), 12):
        task = with_goal(problem, angles_of(state))
        plan = solve_exact(domain, task)
        assert len(plan) == dist[state] == optimal_length(domain, task)
        assert validate(domain, task, plan).valid


@pytest.mark.parametrize(("model", "variant"), COMBOS)
def test_generated_tasks_get_valid_plans_of_the_optimal_length(
    model: Model, variant: Variant
) -> None:
    for joints, step in [(1, 90), (4, 30), (9, 10), (20, 45)]:
        instance = generate_instance(model, joints, step, seed=11, variant=variant)
        domain, problem = parse(domain_pddl(model, variant), problem_pddl(instance))
        plan = solve_exact(domain, problem)
        assert validate(domain, problem, plan).valid
        assert plan == solve_instance(instance)
        assert recognise(domain, problem) == instance_chain(instance)


def _rename(text: str, mapping: dict[str, str]) -> str:
    pattern = re.compile(r"(?<![\w?-])(" + "|".join(map(re.escape, mapping)) + r")(?![\w-])")
    return pattern.sub(lambda m: mapping[m.group(1)], text)


@pytest.mark.parametrize(("model", "variant"), COMBOS)
def test_hand_edited_pddl_is_recognised(model: Model, variant: Variant) -> None:
    joints, step = 6, 30
    domain_text, problem_text = texts(model, variant, joints, step, seed=5)
    domain, problem = parse(domain_text, problem_text)
    expected = optimal_length(domain, problem)
    rng = random.Random(3)
    names = [f"d{k * step}" for k in range(360 // step)]
    shuffled = rng.sample(names, len(names))
    mapping = {name: f"angle-{new[1:]}x" for name, new in zip(names, shuffled, strict=True)}
    # Links named backwards, so the chain is read from its far end first.
    mapping |= {f"l{i}": f"seg-{joints - i}" for i in range(joints + 1)}
    mapping |= {f"j{i}": f"hinge-{rng.randrange(10**6)}-{i}" for i in range(1, joints + 1)}
    mapping |= {"increase-angle": "turn-ccw", "decrease-angle": "turn-cw"}
    edited_domain = _rename(domain_text, mapping).replace(
        "(?link1 ?link2 - link ?joint - joint ?a1 ?a2 - angle)",
        "(?a2 - angle ?joint - joint ?link2 ?link1 - link ?a1 - angle)",
    )
    domain, problem = parse(edited_domain, _rename(problem_text, mapping))
    init = list(problem.init)
    rng.shuffle(init)
    actions = tuple(
        dataclasses.replace(a, precondition=And(tuple(reversed(a.precondition.parts))))
        for a in domain.actions
        if isinstance(a.precondition, And)
    )
    domain = dataclasses.replace(domain, actions=actions[::-1])
    problem = dataclasses.replace(problem, init=tuple(init))
    plan = solve_exact(domain, problem)
    assert len(plan) == expected
    assert validate(domain, problem, plan).valid
    assert {s.action for s in plan} <= {"turn-ccw", "turn-cw"}


@pytest.mark.parametrize(("model", "variant"), COMBOS)
def test_joints_without_a_goal_are_free(model: Model, variant: Variant) -> None:
    domain, problem = parse(*texts(model, variant, 3, 90, seed=8))
    dist = simulator_distances(domain, problem)
    goal = angles_of(next(s for s in dist if dist[s] == max(dist.values())))
    for keep in ([0], [1], [2], [0, 2], []):
        partial = [goal[k] for k in keep]
        task = with_goal(problem, partial)
        plan = solve_exact(domain, task)
        best = min(d for s, d in dist.items() if set(partial) <= set(angles_of(s)))
        assert len(plan) == best
        assert validate(domain, task, plan).valid


def refusal(domain_text: str, problem_text: str) -> str:
    domain, problem = parse(domain_text, problem_text)
    with pytest.raises(NotArticulatedError) as caught:
        recognise(domain, problem)
    message = str(caught.value)
    assert message.startswith("not an articulated-object problem: ")
    return message


def test_the_teriyaki_gripper_domain_is_refused(teriyaki: Path) -> None:
    domain_text = (teriyaki / "domains" / "domain_m_0.pddl").read_text()
    problem_text = (teriyaki / "problems" / "p00001.pddl").read_text()
    assert "operators" in refusal(domain_text, problem_text)


def test_broken_chains_are_refused_with_the_reason() -> None:
    domain_text, problem_text = texts(Model.CONDITIONAL, Variant.EXACT, 3, 90, seed=1)
    branch = problem_text.replace("(connected j3 l3)", "(connected j3 l3)\n    (connected j3 l1)")
    assert "j3 connects 3 links" in refusal(domain_text, branch)
    no_wrap = problem_text.replace("(angle-before d270 d0)", "")
    assert "cycle" in refusal(domain_text, no_wrap)
    missing = problem_text.replace("(affected j3 l2 j2)", "")
    assert "affected facts" in refusal(domain_text, missing)
    paper_domain = domain_pddl(Model.CONDITIONAL, Variant.PAPER)
    message = refusal(
        paper_domain.replace("(:types", "(:constants l0 - link)\n  (:types"), problem_text
    )
    assert "exact pattern but the operators are the paper" in message
    extra = domain_text.replace(
        "(angle-before ?a1 ?a2))", "(angle-before ?a1 ?a2)\n (connected ?joint ?joint))", 1
    )
    assert "connected" in refusal(
        extra.replace("?joint - joint ?link - link", "?joint ?link - object"), problem_text
    )


def test_goals_outside_the_pattern() -> None:
    domain, problem = parse(*texts(Model.BASIC, Variant.PAPER, 2, 90, seed=2))
    negated = dataclasses.replace(
        problem, goal=Not(Atom("angle-joint", (Constant("d0"), Constant("j1"))))
    )
    with pytest.raises(NotArticulatedError, match="goal has a not condition"):
        recognise(domain, negated)
    twice = with_goal(problem, [("d0", "j1"), ("d90", "j1")])
    with pytest.raises(UnsolvableError, match="two different angles"):
        recognise(domain, twice)
    static = dataclasses.replace(
        problem, goal=And((Atom("connected", (Constant("j1"), Constant("l2"))),))
    )
    with pytest.raises(UnsolvableError, match="static fact"):
        recognise(domain, static)
    true_static = dataclasses.replace(
        problem, goal=And((Atom("connected", (Constant("j1"), Constant("l1"))),))
    )
    assert len(solve_exact(domain, true_static)) == 0
