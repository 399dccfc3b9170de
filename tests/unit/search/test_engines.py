"""Search engines on small tasks: plans, exhausted spaces, limits."""

from __future__ import annotations

import pytest

from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.grounding.ground import ground
from artiplan.grounding.task import Task
from artiplan.instances import generate_instance
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.search import SearchLimits, SearchStatus, alternation, anytime, astar, no_progress
from artiplan.search.common import plan_is_valid
from artiplan.search.heuristics import HEURISTICS
from artiplan.search.postprocess import eliminate_actions

# Reachable in the relaxation (every fact can be added) but not for real: the only way to
# (q) deletes (p) for good, and the goal wants both.
TRAP = """
(define (domain trap) (:requirements :strips)
  (:predicates (p) (q) (r))
  (:action take-q :parameters () :precondition (and (p) (r)) :effect (and (q) (not (p))))
  (:action drop-r :parameters () :precondition (r) :effect (not (r))))
"""
TRAP_P = "(define (problem t) (:domain trap) (:init (p) (r)) (:goal (and (p) (q))))"


def _conditional(joints: int, step: int, seed: int) -> Task:
    domain = parse_domain(domain_pddl(Model.CONDITIONAL, Variant.EXACT))
    instance = generate_instance(Model.CONDITIONAL, joints, step, seed, Variant.EXACT)
    return ground(domain, parse_problem(problem_pddl(instance), domain=domain))


@pytest.mark.parametrize("engine", [alternation, astar, anytime])
@pytest.mark.parametrize("heuristic", ["projection", "hff", "hadd", "goalcount", "pmax"])
def test_exhausted_space_is_unsolvable(engine: object, heuristic: str) -> None:
    domain = parse_domain(TRAP)
    task = ground(domain, parse_problem(TRAP_P, domain=domain))
    search = engine.search  # type: ignore[attr-defined]
    result = search(task, HEURISTICS[heuristic](task), SearchLimits(10), no_progress)
    assert result.status is SearchStatus.UNSOLVABLE
    assert result.plan is None


@pytest.mark.parametrize("heuristic", ["projection", "hff", "hadd", "goalcount"])
def test_alternation_plans_are_valid(heuristic: str) -> None:
    task = _conditional(4, 90, 3)
    result = alternation.search(task, HEURISTICS[heuristic](task), SearchLimits(30), no_progress)
    assert result.status is SearchStatus.SOLVED and result.plan is not None
    assert plan_is_valid(task, result.plan)


def test_admissible_heuristics_give_the_same_optimum() -> None:
    task = _conditional(4, 60, 2)
    lengths = set()
    for name in ("pmax", "hmax", "blind"):
        result = astar.search(task, HEURISTICS[name](task), SearchLimits(30), no_progress)
        assert result.optimal and result.plan is not None
        lengths.add(len(result.plan))
    assert len(lengths) == 1


def test_timeout_is_a_status() -> None:
    task = _conditional(12, 30, 1)
    result = astar.search(task, HEURISTICS["blind"](task), SearchLimits(0.2), no_progress)
    assert result.status is SearchStatus.TIMEOUT


def test_memory_limit_is_a_status() -> None:
    task = _conditional(12, 30, 1)
    result = astar.search(task, HEURISTICS["blind"](task), SearchLimits(30, 1.0), no_progress)
    assert result.status is SearchStatus.MEMOUT


def test_action_elimination_keeps_plans_valid_and_drops_detours() -> None:
    from artiplan.grounding.task import SuccessorGenerator

    task = _conditional(3, 90, 5)
    heuristic = HEURISTICS["projection"](task)
    plan = alternation.search(task, heuristic, SearchLimits(30), no_progress).plan
    assert plan is not None
    # A turn and its inverse inserted up front are a detour the post-processing removes.
    generator = SuccessorGenerator(task)
    up = generator.applicable(task.init)[0]
    middle = up.apply(task.init)
    down = next(op for op in generator.applicable(middle) if op.apply(middle) == task.init)
    detour = (up, down, *plan)
    assert plan_is_valid(task, detour)
    shorter = eliminate_actions(task, detour)
    assert plan_is_valid(task, shorter)
    assert len(shorter) <= len(plan)


NEGATIVE_GOAL = """
(define (domain ng) (:requirements :strips :negative-preconditions)
  (:predicates (p ?x) (q))
  (:action clear :parameters (?x) :precondition (p ?x) :effect (and (not (p ?x)) (q))))
"""
NEGATIVE_GOAL_P = """
(define (problem ngp) (:domain ng) (:objects a b c) (:init (p a) (p b))
  (:goal (and (not (p a)) (not (p b)) (q))))
"""


@pytest.mark.parametrize(("engine", "heuristic"), [(alternation, "projection"), (astar, "pmax")])
def test_negative_goal_literals(engine: object, heuristic: str) -> None:
    domain = parse_domain(NEGATIVE_GOAL)
    task = ground(domain, parse_problem(NEGATIVE_GOAL_P, domain=domain))
    h = HEURISTICS[heuristic](task)
    # Two true facts the goal wants false, and (q) missing: 3 for the sum, 1 for the max.
    assert h(task.init) == (3 if heuristic == "projection" else 1)
    search = engine.search  # type: ignore[attr-defined]
    result = search(task, h, SearchLimits(10), no_progress)
    assert result.plan is not None and len(result.plan) == 2
    assert plan_is_valid(task, result.plan)


@pytest.mark.parametrize("weight", [1.0, 2.0])
def test_bounded_search_says_nothing_below_the_bound_not_unsolvable(weight: float) -> None:
    task = _conditional(4, 90, 2)
    optimum = astar.search(task, HEURISTICS["pmax"](task), SearchLimits(30), no_progress).plan
    assert optimum is not None
    for name in ("pmax", "projection"):  # pruning on g + h only with the admissible one
        h = HEURISTICS[name](task)
        below = astar.weighted_search(
            task, h, SearchLimits(30), no_progress, weight=weight, bound=len(optimum)
        )
        assert below.status is SearchStatus.NO_PLAN_BELOW_BOUND
        assert below.plan is None
        within = astar.weighted_search(
            task, h, SearchLimits(30), no_progress, weight=weight, bound=len(optimum) + 1
        )
        assert within.status is SearchStatus.SOLVED and within.plan is not None
        assert len(within.plan) == len(optimum)


def test_declared_admissible_heuristics_never_overestimate() -> None:
    task = _conditional(3, 90, 4)
    optimum = astar.search(task, HEURISTICS["blind"](task), SearchLimits(30), no_progress).plan
    assert optimum is not None
    # States along an optimal plan: the distance of the i-th is len(optimum) - i.
    states = [task.init]
    for op in optimum:
        states.append(op.apply(states[-1]))
    admissible = [name for name, make in HEURISTICS.items() if make(task).admissible]
    assert {"pmax", "hmax", "blind"} <= set(admissible)
    for name in admissible:
        h = HEURISTICS[name](task)
        for i, state in enumerate(states):
            value = h(state)
            assert value is not None and value <= len(optimum) - i, (name, i)


def test_only_a_heuristic_with_preferred_facts_switches_to_lazy_expansion() -> None:
    task = _conditional(4, 90, 1)
    assert HEURISTICS["projection"](task).preferred_mask != 0
    assert all(
        HEURISTICS[name](task).preferred_mask == 0 for name in HEURISTICS if name != "projection"
    )
