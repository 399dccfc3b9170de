"""The ground task agrees with the validator's Simulator (VAL semantics) on random walks.

For every state on a random walk: the applicable ground operators are exactly the
Simulator's applicable ground actions, and each successor has the same true atoms.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
from artiplan.grounding.ground import ground
from artiplan.grounding.task import SuccessorGenerator, Task
from artiplan.instances import generate_instance
from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem
from artiplan.pddl.syntax import Domain, Problem
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"


def _fluent(sim_state: frozenset[tuple[str, ...]], task: Task) -> frozenset[tuple[str, ...]]:
    predicates = {f[0] for f in task.facts}
    return frozenset(a for a in sim_state if a[0] in predicates)


def _declared(state: int, task: Task) -> frozenset[tuple[str, ...]]:
    """The true facts of the domain's own predicates (not the auxiliary ``@…`` ones)."""
    return frozenset(f for f in task.state_atoms(state) if not f[0].startswith("@"))


def _walk(domain: Domain, problem: Problem, steps: int, seed: int) -> int:
    task = ground(domain, problem)
    sim = Simulator(domain, problem)
    generator = SuccessorGenerator(task)
    rng = random.Random(seed)
    state, sim_state = task.init, sim.initial_state()
    checked = 0
    for _ in range(steps):
        assert _declared(state, task) == _fluent(sim_state, task)
        ours = {PlanStep(op.name, op.args) for op in generator.applicable(state) if op.visible}
        theirs = set(sim.applicable(sim_state))
        assert ours == theirs
        if not ours:
            break
        ops = sorted((o for o in generator.applicable(state) if o.visible), key=str)
        op = rng.choice(ops)
        step = PlanStep(op.name, op.args)
        assert op.cost == (sim.step_cost(step) if task.metric else 1)
        state = op.apply(state)
        sim_state = sim.successor(sim_state, step)
        checked += 1
    assert _declared(state, task) == _fluent(sim_state, task)
    return checked


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize("variant", list(Variant))
def test_formulations(model: Model, variant: Variant) -> None:
    instance = generate_instance(model, 3, 90, 4, variant)
    domain = parse_domain(domain_pddl(model, variant))
    problem = parse_problem(problem_pddl(instance), domain=domain)
    assert _walk(domain, problem, 25, seed=1) == 25


@pytest.mark.parametrize(
    ("folder", "problem_file"),
    [
        ("lights-adl", "p01.pddl"),
        ("depot-typed", "p01.pddl"),
        ("one-operator", "p01.pddl"),
        ("courier-costs", "p01.pddl"),
        ("courier-costs", "p02.pddl"),
        ("stacker-either", "p01.pddl"),
        ("circuit-derived", "p01.pddl"),
        ("circuit-derived", "p02.pddl"),
        ("workshop-adl", "p01.pddl"),
        ("workshop-adl", "p02.pddl"),
        ("relay-placeholders", "p01.pddl"),
    ],
)
def test_fixtures(folder: str, problem_file: str) -> None:
    domain = load_domain(FIXTURES / folder / "domain.pddl")
    problem = load_problem(FIXTURES / folder / problem_file, domain)
    assert _walk(domain, problem, 30, seed=2) > 0


def test_teriyaki_gripper_domain(teriyaki: Path) -> None:
    domain = load_domain(teriyaki / "domains" / "domain_m_0.pddl")
    problem = load_problem(teriyaki / "problems" / "p00001.pddl", domain)
    assert _walk(domain, problem, 40, seed=3) == 40
