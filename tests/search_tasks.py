"""Ground tasks from the PDDL fixtures (or text), for the search tests."""

from __future__ import annotations

import heapq
import random
from pathlib import Path

from artiplan.grounding.ground import ground
from artiplan.grounding.task import SuccessorGenerator, Task
from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem

FIXTURES = Path(__file__).parent / "fixtures" / "pddl"

# Two independent goals; (b) needs (a) first. A useless operator makes (z).
CHAIN = """
(define (domain chain) (:requirements :strips)
  (:predicates (a) (b) (c) (z))
  (:action make-a :parameters () :precondition (and) :effect (a))
  (:action make-b :parameters () :precondition (a) :effect (b))
  (:action make-c :parameters () :precondition (and) :effect (c))
  (:action make-z :parameters () :precondition (and) :effect (z)))
"""

# Painting destroys cleanliness: (painted) must come before (clean), reasonably.
PAINT = """
(define (domain paint) (:requirements :strips)
  (:predicates (painted) (clean))
  (:action paint :parameters () :precondition (and) :effect (and (painted) (not (clean))))
  (:action wash :parameters () :precondition (and) :effect (clean)))
"""


def fixture_task(name: str, problem: str = "p01") -> Task:
    """The ground task of ``tests/fixtures/pddl/NAME/PROBLEM.pddl``."""
    domain = load_domain(FIXTURES / name / "domain.pddl")
    return ground(domain, load_problem(FIXTURES / name / f"{problem}.pddl", domain))


def text_task(domain_text: str, problem_text: str) -> Task:
    """The ground task of PDDL text."""
    domain = parse_domain(domain_text)
    return ground(domain, parse_problem(problem_text, domain=domain))


def cheapest_cost(task: Task) -> int:
    """Dijkstra over the reachable states: the optimum the tests compare against."""
    generator = SuccessorGenerator(task)
    best = {task.init: 0}
    heap = [(0, 0, task.init)]
    order = 1
    while heap:
        g, _, state = heapq.heappop(heap)
        if task.goal_reached(state):
            return g
        if g > best[state]:
            continue
        for op in generator.applicable(state):
            child = op.apply(state)
            if g + op.cost < best.get(child, 1 << 60):
                best[child] = g + op.cost
                heapq.heappush(heap, (g + op.cost, order, child))
                order += 1
    raise AssertionError("no plan")


def sample_states(task: Task, seed: int, walk: int = 8, random_sets: int = 6) -> list[int]:
    """A random walk's states from the initial state, then random sets of facts (states no
    walk reaches), for tests that compare two implementations state by state."""
    generator, rng, state, found = SuccessorGenerator(task), random.Random(seed), task.init, []
    for _ in range(walk):
        found.append(state)
        ops = generator.applicable(state)
        if not ops:
            break
        state = rng.choice(ops).apply(state)
    for _ in range(random_sets):
        found.append(rng.getrandbits(len(task.facts)) & rng.getrandbits(len(task.facts)))
    return found
