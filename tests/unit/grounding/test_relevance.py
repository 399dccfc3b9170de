"""Derived facts no operator reads are not ground; lazy axioms are derived on demand.

The domain is airport's pattern: a move needs its target free of other planes (a negated
``exists``) and the segments the target guards not blocked by the plane (a ``forall``),
both large enough to become auxiliary axioms, whose heads are only read negatively.
"""

from __future__ import annotations

import random

from artiplan.grounding.conditions import AUXILIARY
from artiplan.grounding.ground import ground
from artiplan.grounding.normalize import normalize
from artiplan.grounding.reachability import lazy_axioms
from artiplan.grounding.task import SuccessorGenerator
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.pddl.syntax import Variable
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator

DOMAIN = """
(define (domain gates) (:requirements :adl)
 (:types plane segment)
 (:predicates (at ?p - plane ?s - segment) (link ?a ?b - segment)
              (blocked ?s - segment ?p - plane) (guards ?g ?b - segment))
 (:action move :parameters (?p - plane ?a ?b - segment)
  :precondition (and (at ?p ?a) (link ?a ?b)
    (not (exists (?q - plane) (and (not (= ?q ?p)) (blocked ?b ?q))))
    (forall (?g - segment) (imply (and (guards ?g ?b) (not (= ?g ?a)))
                                  (not (blocked ?g ?p)))))
  :effect (and (at ?p ?b) (not (at ?p ?a)) (blocked ?b ?p) (not (blocked ?a ?p)))))
"""


def _problem(planes: int, segments: int) -> str:
    ps = " ".join(f"p{i}" for i in range(planes))
    ss = " ".join(f"s{i}" for i in range(segments))
    links = " ".join(
        f"(link s{i} s{(i + 1) % segments}) (link s{(i + 1) % segments} s{i})"
        for i in range(segments)
    )
    guards = " ".join(f"(guards s{(i + 2) % segments} s{i})" for i in range(segments))
    at = " ".join(f"(at p{i} s{2 * i}) (blocked s{2 * i} p{i})" for i in range(planes))
    return f"""(define (problem g) (:domain gates)
 (:objects {ps} - plane {ss} - segment)
 (:init {links} {guards} {at})
 (:goal (at p0 s{segments - 1})))"""


def test_auxiliary_axioms_are_lazy_and_only_read_heads_are_ground() -> None:
    domain = parse_domain(DOMAIN)
    problem = parse_problem(_problem(7, 16), domain=domain)
    normal = normalize(domain, problem)
    lazy = lazy_axioms(normal)
    assert lazy and all(normal.axioms[i].predicate.startswith(AUXILIARY) for i in lazy)
    task = ground(domain, problem)
    move = next(a for a in normal.actions if a.name == "move")
    read = set()
    for op in task.operators:
        values = dict(zip(move.parameters, op.args, strict=True))
        for atom in move.precondition.negated:
            if atom.predicate.startswith(AUXILIARY):
                read.add((atom.predicate, *(values[t.name] for t in atom.args
                                            if isinstance(t, Variable))))
    derived = {f for f in task.facts if f[0].startswith(AUXILIARY)}
    # Every head over (plane, segment) pairs or (segment, segment, plane) triples is
    # relaxed-reachable; only those of reachable moves may be ground.
    assert derived <= read
    assert len(task.operators) > 0


def test_lazy_axioms_agree_with_the_simulator_on_a_random_walk() -> None:
    domain = parse_domain(DOMAIN)
    problem = parse_problem(_problem(7, 16), domain=domain)
    task = ground(domain, problem)
    sim = Simulator(domain, problem)
    generator = SuccessorGenerator(task)
    rng = random.Random(3)
    state, sim_state = task.init, sim.initial_state()
    for _ in range(40):
        ours = {PlanStep(op.name, op.args) for op in generator.applicable(state)}
        assert ours == set(sim.applicable(sim_state))
        if not ours:
            break
        op = rng.choice(sorted(generator.applicable(state), key=str))
        state = op.apply(state)
        sim_state = sim.successor(sim_state, PlanStep(op.name, op.args))
