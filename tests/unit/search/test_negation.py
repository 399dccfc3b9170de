"""Negated axioms: what a relaxation knows about a derived fact that must be false."""

from __future__ import annotations

from artiplan.grounding.axioms import Axiom
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.negation import MAX_RULES, NegatedRule, negations
from artiplan.search.heuristics.relaxed import HAdd
from search_tasks import fixture_task, text_task

# (all-clean) is a universal: grounded, the negation of "some room is dirty".
SWEEP = """
(define (domain sweep) (:requirements :typing :derived-predicates :universal-preconditions)
  (:types room)
  (:predicates (dirty ?r - room) (all-clean))
  (:derived (all-clean) (forall (?r - room) (not (dirty ?r))))
  (:action clean :parameters (?r - room) :precondition (dirty ?r) :effect (not (dirty ?r))))
"""
SWEEP_PROBLEM = """
(define (problem three) (:domain sweep) (:objects a b c - room)
  (:init (dirty a) (dirty b) (dirty c)) (:goal (all-clean)))
"""


def test_negated_rules_are_one_false_literal_per_rule() -> None:
    # d (bit 3) <- f0 ; d <- f1 and not f2 ; e (bit 4) <- not d.
    axioms = [Axiom(1 << 0, 0, 1 << 3), Axiom(1 << 1, 1 << 2, 1 << 3),
              Axiom(0, 1 << 3, 1 << 4, stratum=1)]
    found = negations(axioms, derived_mask=(1 << 3) | (1 << 4))
    assert found.derived == (3,)
    assert sorted(found.fluent) == [0, 1, 2]  # 0, 1 for not d; 2 for the rule of d itself
    assert set(found.rules) == {NegatedRule(3, frozenset({(0, False), (1, False)})),
                                NegatedRule(3, frozenset({(0, False), (2, True)}))}


def test_recursive_and_oversized_negations_are_left_out() -> None:
    # d <- f0 ; d <- d' ; d' <- d (one recursive stratum): not d is not derivable by rules.
    recursive = [Axiom(1 << 0, 0, 1 << 5), Axiom(1 << 6, 0, 1 << 5), Axiom(1 << 5, 0, 1 << 6),
                 Axiom(0, 1 << 5, 1 << 7, stratum=1)]
    assert negations(recursive, (1 << 5) | (1 << 6) | (1 << 7)).facts() == ()
    # Seven rules of two literals each: 2**7 bodies, over the bound.
    wide = [Axiom((1 << (2 * i)) | (1 << (2 * i + 1)), 0, 1 << 20) for i in range(7)]
    assert MAX_RULES < 2 ** 7
    assert negations([*wide, Axiom(0, 1 << 20, 1 << 21, stratum=1)],
                     (1 << 20) | (1 << 21)).facts() == ()


def test_a_universal_goal_counts_what_is_left_to_do() -> None:
    task = text_task(SWEEP, SWEEP_PROBLEM)
    # Without negated axioms the goal was a relaxed consequence of nothing: h = 0.
    assert HFF(task)(task.init) == 3
    assert HAdd(task)(task.init) == 3
    clean = {op.args[0]: op for op in task.operators if op.name == "clean"}
    assert HFF(task)(clean["a"].apply(clean["b"].apply(task.init))) == 1


def test_recursive_derived_facts_keep_the_relaxation_sound() -> None:
    # circuit-derived reads (powered) negatively, one stratum up, and powered is recursive.
    task = fixture_task("circuit-derived")
    assert HFF(task)(task.init) is not None
