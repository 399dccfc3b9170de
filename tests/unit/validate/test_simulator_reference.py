"""The Simulator's joins agree with a naive interpreter that enumerates every binding.

The reference below walks the syntax tree and ranges each quantified variable over all
objects of its type: slow, but obviously VAL's semantics. Random walks compare applicable
actions and successor states step by step.
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest

from artiplan.formulations import Model, Variant
from artiplan.instances import generate_instance, write_instance_files
from artiplan.pddl.parser import load_domain, load_problem
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Atom,
    Domain,
    Effect,
    Equals,
    Exists,
    ForAll,
    ForAllEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Problem,
    Term,
    TypedName,
    Variable,
)
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"
Fact = tuple[str, ...]
State = frozenset[Fact]


class Naive:
    def __init__(self, domain: Domain, problem: Problem) -> None:
        parents = domain.type_parents()
        self.objects: dict[str, list[str]] = {}
        for obj in (*domain.constants, *problem.objects):
            kind = obj.type
            while True:
                members = self.objects.setdefault(kind, [])
                if obj.name not in members:
                    members.append(obj.name)
                if kind == OBJECT:
                    break
                kind = parents.get(kind, OBJECT)
        self.domain = domain

    def bindings(
        self, variables: tuple[TypedName, ...], env: Mapping[str, str]
    ) -> Iterator[dict[str, str]]:
        for values in itertools.product(*(self.objects.get(v.type, []) for v in variables)):
            yield {**env, **{v.name: x for v, x in zip(variables, values, strict=True)}}

    def value(self, term: Term, env: Mapping[str, str]) -> str:
        return env[term.name] if isinstance(term, Variable) else term.name

    def holds(self, f: Formula, state: State, env: Mapping[str, str]) -> bool:
        if isinstance(f, Atom):
            return (f.predicate, *(self.value(t, env) for t in f.args)) in state
        if isinstance(f, Equals):
            return self.value(f.left, env) == self.value(f.right, env)
        if isinstance(f, Not):
            return not self.holds(f.arg, state, env)
        if isinstance(f, And):
            return all(self.holds(p, state, env) for p in f.parts)
        if isinstance(f, Or):
            return any(self.holds(p, state, env) for p in f.parts)
        if isinstance(f, Imply):
            return not self.holds(f.antecedent, state, env) or self.holds(f.consequent, state, env)
        if isinstance(f, Exists):
            return any(self.holds(f.body, state, b) for b in self.bindings(f.variables, env))
        assert isinstance(f, ForAll)
        return all(self.holds(f.body, state, b) for b in self.bindings(f.variables, env))

    def collect(
        self, e: Effect, state: State, env: Mapping[str, str], adds: set[Fact], dels: set[Fact]
    ) -> None:
        if isinstance(e, Literal):
            atom = (e.atom.predicate, *(self.value(t, env) for t in e.atom.args))
            (dels if e.negated else adds).add(atom)
        elif isinstance(e, AndEffect):
            for part in e.parts:
                self.collect(part, state, env, adds, dels)
        elif isinstance(e, ForAllEffect):
            for b in self.bindings(e.variables, env):
                self.collect(e.body, state, b, adds, dels)
        elif self.holds(e.condition, state, env):
            self.collect(e.effect, state, env, adds, dels)

    def applicable(self, state: State) -> set[PlanStep]:
        found = set()
        for action in self.domain.actions:
            for env in self.bindings(action.parameters, {}):
                if self.holds(action.precondition, state, env):
                    found.add(PlanStep(action.name, tuple(env[p.name] for p in action.parameters)))
        return found

    def successor(self, state: State, step: PlanStep) -> State:
        action = self.domain.action(step.action)
        assert action is not None
        env = {p.name: a for p, a in zip(action.parameters, step.args, strict=True)}
        adds: set[tuple[str, ...]] = set()
        dels: set[tuple[str, ...]] = set()
        self.collect(action.effect, state, env, adds, dels)
        return (state - dels) | adds


def compare_walks(domain: Domain, problem: Problem, walks: int, length: int) -> int:
    sim, naive = Simulator(domain, problem), Naive(domain, problem)
    rng = random.Random(5)
    compared = 0
    for _ in range(walks):
        state = sim.initial_state()
        for _ in range(length):
            ours = set(sim.applicable(state))
            assert ours == naive.applicable(state)
            if not ours:
                break
            step = rng.choice(sorted(ours, key=str))
            assert sim.successor(state, step) == naive.successor(state, step), step
            state = sim.successor(state, step)
            compared += 1
    return compared


@pytest.mark.parametrize("variant", list(Variant), ids=lambda v: v.value)
@pytest.mark.parametrize("model", list(Model.planar()), ids=lambda m: m.value)
def test_generated_instances(model: Model, variant: Variant, tmp_path: Path) -> None:
    folder = write_instance_files(generate_instance(model, 3, 90, 1, variant), tmp_path / "t")
    domain = load_domain(folder / "domain.pddl")
    problem = load_problem(folder / "problem.pddl", domain)
    assert compare_walks(domain, problem, walks=2, length=8) == 16


@pytest.mark.parametrize("fixture", ["depot-typed", "lights-adl"])
def test_fixtures(fixture: str) -> None:
    domain = load_domain(FIXTURES / fixture / "domain.pddl")
    problem = load_problem(FIXTURES / fixture / "p01.pddl", domain)
    assert compare_walks(domain, problem, walks=3, length=6) > 0


def test_teriyaki_domain(teriyaki: Path) -> None:
    domain = load_domain(teriyaki / "domains" / "domain_m_0.pddl")
    problem = load_problem(teriyaki / "problems" / "p00003.pddl", domain)
    sim, naive = Simulator(domain, problem), Naive(domain, problem)
    # Full enumeration of applicable actions is too slow for the naive side here; compare
    # successors along Probe's own plan instead (its forall effects have 1728 bindings).
    from artiplan.validate.planfile import load_plan

    state = sim.initial_state()
    for step in load_plan(teriyaki / "plans" / "probe-nomacro" / "p00003.plan"):
        assert sim.is_applicable(state, step)
        after = sim.successor(state, step)
        assert after == naive.successor(state, step), step
        state = after
    assert sim.goal_holds(state)
