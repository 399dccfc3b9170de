"""Auxiliary derived facts put back into the conditions that use them, where that is exact.

An auxiliary predicate (:mod:`artiplan.grounding.conditions`) stands for a sub-condition
too large to expand before grounding; once ground, most of its instances are small, as
static facts leave few bindings: assembly's ``forall (?prev) (imply (assemble-order ?prev
?part ?whole) (incorporated ?prev ?whole))`` is ``(not @subN part whole)`` with one ground
axiom ``@subN part whole :- (not (incorporated prev whole))`` per predecessor. Inlined,
that is the precondition ``(incorporated prev whole)`` for each of them: plain STRIPS, which
every heuristic reads, and no axiom to evaluate. A fact required true inlines when it has
one axiom; a fact required false when each of its axioms has one literal (not (l1 or l2 …)
is not l1 and not l2 …); both only when those axioms read no derived fact.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from artiplan.grounding.axioms import Axiom


def _single_literal(axiom: Axiom) -> bool:
    return (axiom.pre.bit_count() + axiom.neg.bit_count()) == 1


class Inliner:
    """Rewrites ground conditions (``pre``, ``neg`` masks) without inlinable auxiliary facts."""

    def __init__(self, axioms: Sequence[Axiom], auxiliary: int, derived: int) -> None:
        rules: dict[int, list[Axiom]] = {}
        for axiom in axioms:
            if axiom.head & auxiliary:
                rules.setdefault(axiom.head, []).append(axiom)
        #: head bit -> (pre, neg) that replace it when the head must hold / must not hold
        self.when_true: dict[int, tuple[int, int]] = {}
        self.when_false: dict[int, tuple[int, int]] = {}
        for head, found in rules.items():
            if any((a.pre | a.neg) & derived for a in found):
                continue
            if len(found) == 1:
                self.when_true[head] = (found[0].pre, found[0].neg)
            if all(_single_literal(a) for a in found):
                # not (l1 or l2 …): each positive literal must be false, each negative true.
                self.when_false[head] = (
                    sum(a.neg for a in found),
                    sum(a.pre for a in found),
                )
        self.true_mask = sum(self.when_true)
        self.false_mask = sum(self.when_false)

    def condition(self, pre: int, neg: int) -> tuple[int, int] | None:
        """``pre``/``neg`` with inlinable auxiliary facts replaced; None if now contradictory."""
        true_hits = pre & self.true_mask
        false_hits = neg & self.false_mask
        if not true_hits and not false_hits:
            return None if pre & neg else (pre, neg)
        pre &= ~true_hits
        neg &= ~false_hits
        for hits, table in ((true_hits, self.when_true), (false_hits, self.when_false)):
            for head in _bits(hits):
                more_pre, more_neg = table[head]
                pre |= more_pre
                neg |= more_neg
        return None if pre & neg else (pre, neg)


def _bits(mask: int) -> Iterable[int]:
    """The single-bit masks of ``mask``."""
    while mask:
        low = mask & -mask
        yield low
        mask ^= low


def needed_axioms(axioms: Sequence[Axiom], referenced: int) -> list[Axiom]:
    """The axioms whose heads the task still reads (directly or through other axioms)."""
    needed = referenced
    while True:
        grown = needed
        for axiom in axioms:
            if axiom.head & needed:
                grown |= axiom.pre | axiom.neg
        if grown == needed:
            return [a for a in axioms if a.head & needed]
        needed = grown
