"""Negated axioms: relaxed facts for "derived fact d is false", as Fast Downward's translator.

Ignoring the negative conditions of axioms loses everything a derived predicate defined by a
universal quantifier says: ``(forall (?t) (or (not (trans …)) (blocked-trans ?p ?t)))`` is a
negated auxiliary fact, so without this every state of IPC's optical-telegraphs is a
relaxed goal state and h_FF is 0. Here a negative condition ``¬d`` on a
derived fact becomes a relaxed fact of its own, derived by the negated axioms: ``d`` holds
iff one of its rules' bodies does, so ``¬d`` holds iff every body has a false literal, the
product over the rules of one negated literal each. A negated fluent fact ``¬f`` is true
where ``f`` is false and reached by the relaxed actions that delete ``f`` (the compilation of
negative conditions into positive ones).

Where that is not an over-approximation or too large, ``¬d`` is left out (the condition is
ignored, as before): a derived fact of a recursive stratum (a cycle of negated rules would
support nothing, though ``¬d`` may hold), and a product over :data:`MAX_RULES` conjunctions
(FD's translator has the same blow-up). Leaving out is always sound for a relaxation.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from artiplan.grounding.axioms import Axiom

#: The most negated rules one derived fact may get; beyond it ``¬d`` is left out.
MAX_RULES = 64

#: A literal of a negated rule's body: (fact, True) is the fact itself, (fact, False) its
#: negation.
Literal = tuple[int, bool]


@dataclass(frozen=True, slots=True)
class NegatedRule:
    """``¬head`` holds when every literal of ``body`` does."""

    head: int
    body: frozenset[Literal]


@dataclass(frozen=True, slots=True)
class Negations:
    """The negated facts a relaxation needs: which, and the rules deriving the derived ones.

    ``fluent`` are negated fluent facts (reached by deleting the fact); ``derived`` the
    negated derived facts that have negated rules, ``rules`` those rules. A negated fact in
    neither is left out.
    """

    fluent: tuple[int, ...]
    derived: tuple[int, ...]
    rules: tuple[NegatedRule, ...]

    def facts(self) -> tuple[int, ...]:
        """Every fact whose negation is a relaxed fact: fluent ones first."""
        return self.fluent + self.derived


def _bits(mask: int) -> Iterator[int]:
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


def _product(rules: Sequence[Axiom]) -> list[frozenset[Literal]] | None:
    """The bodies of ``¬head``: one false literal from every rule (None: over MAX_RULES)."""
    bodies: list[frozenset[Literal]] = [frozenset()]
    for rule in rules:
        options = [(f, False) for f in _bits(rule.pre)] + [(f, True) for f in _bits(rule.neg)]
        if len(bodies) * len(options) > 4 * MAX_RULES:  # bounds the pruning's cost too
            return None
        grown = {body | {lit} for body in bodies for lit in options
                 if (lit[0], not lit[1]) not in body}
        # A body that contains another is never the cheaper way: keep the minimal ones.
        ordered = sorted(grown, key=len)
        bodies = []
        for body in ordered:
            if not any(kept <= body for kept in bodies):
                bodies.append(body)
        if len(bodies) > MAX_RULES:
            return None
    return bodies


def negations(axioms: Sequence[Axiom], derived_mask: int) -> Negations:
    """The negated facts the negative conditions of ``axioms`` need, with their rules."""
    rules_of: dict[int, list[Axiom]] = {}
    stratum_heads: dict[int, int] = {}
    for axiom in axioms:
        rules_of.setdefault(axiom.head.bit_length() - 1, []).append(axiom)
        stratum_heads[axiom.stratum] = stratum_heads.get(axiom.stratum, 0) | axiom.head
    fluent: list[int] = []
    derived: list[int] = []
    rules: list[NegatedRule] = []
    known: dict[int, bool] = {}  # fact -> whether its negation is kept

    def need(fact: int) -> bool:
        if fact in known:
            return known[fact]
        if not derived_mask >> fact & 1:
            known[fact] = True
            fluent.append(fact)
            return True
        known[fact] = False  # provisional: a derived fact never needs its own negation
        own = rules_of.get(fact, [])
        if any(r.pre & stratum_heads[r.stratum] for r in own):
            return False
        bodies = _product(own)
        if bodies is None:
            return False
        kept = [frozenset(lit for lit in body if lit[1] or need(lit[0])) for body in bodies]
        known[fact] = True
        derived.append(fact)
        rules.extend(NegatedRule(fact, body) for body in kept)
        return True

    for axiom in axioms:
        for fact in _bits(axiom.neg):
            need(fact)
    return Negations(tuple(fluent), tuple(derived), tuple(rules))
