"""Ground axioms (derived predicates) and their evaluation: a stratified fixpoint per state.

A derived fact is false unless an axiom derives it (negation by failure, as in Fast
Downward and VAL). Axioms are evaluated stratum by stratum, lowest first; an axiom reads
fluent facts, derived facts of lower strata (positively or negatively) and derived facts
of its own stratum (positively only), so each stratum is a monotone fixpoint over complete
lower strata. Within a stratum, axioms without a same-stratum condition are found through
one indexed condition fact each (as the successor generator finds operators); the others
are re-checked only when one of their same-stratum condition facts becomes true.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Axiom:
    """``head`` (one derived fact's bit) holds when ``pre`` holds and ``neg`` does not."""

    pre: int
    neg: int
    head: int
    stratum: int = 0


def _bits(mask: int) -> Iterator[int]:
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


@dataclass(frozen=True, slots=True)
class _Stratum:
    """The axioms of one stratum, indexed for :meth:`AxiomEvaluator.close`."""

    mask: int  # the derived facts of this stratum
    unconditional: tuple[Axiom, ...]  # no positive condition
    base_mask: int
    base: Mapping[int, tuple[Axiom, ...]]  # by one condition fact outside the stratum
    recursive: Mapping[int, tuple[Axiom, ...]]  # by each same-stratum condition fact


def _index(axioms: Sequence[Axiom], mask: int) -> _Stratum:
    counts: dict[int, int] = {}
    for axiom in axioms:
        for i in _bits(axiom.pre & ~mask):
            counts[i] = counts.get(i, 0) + 1
    unconditional: list[Axiom] = []
    base: dict[int, list[Axiom]] = {}
    recursive: dict[int, list[Axiom]] = {}
    for axiom in axioms:
        inner = axiom.pre & mask
        if inner:
            for i in _bits(inner):
                recursive.setdefault(i, []).append(axiom)
        elif axiom.pre:
            # The condition fact fewest axioms share is the most selective key.
            key = min(_bits(axiom.pre), key=lambda i: (counts[i], i))
            base.setdefault(key, []).append(axiom)
        else:
            unconditional.append(axiom)
    return _Stratum(
        mask,
        tuple(unconditional),
        sum(1 << i for i in base),
        {k: tuple(v) for k, v in base.items()},
        {k: tuple(v) for k, v in recursive.items()},
    )


class AxiomEvaluator:
    """Computes the derived facts of a state: :meth:`close` after every state change."""

    def __init__(self, axioms: Sequence[Axiom], derived_mask: int) -> None:
        by_stratum: dict[int, list[Axiom]] = {}
        heads: dict[int, int] = {}
        for axiom in axioms:
            by_stratum.setdefault(axiom.stratum, []).append(axiom)
            heads[axiom.stratum] = heads.get(axiom.stratum, 0) | axiom.head
        #: Every derived fact (also those no axiom can derive: always false).
        self.derived_mask = derived_mask
        self.axioms = tuple(axioms)
        self._strata = tuple(
            _index(by_stratum[k], heads[k]) for k in sorted(by_stratum)
        )

    def close(self, state: int) -> int:
        """``state`` with its derived facts recomputed from its other facts."""
        state &= ~self.derived_mask
        for stratum in self._strata:
            new = 0
            for axiom in stratum.unconditional:
                if not state & axiom.neg:
                    new |= axiom.head
            hits = state & stratum.base_mask
            base = stratum.base
            while hits:
                bit = hits & -hits
                hits ^= bit
                for axiom in base[bit.bit_length() - 1]:
                    if state & axiom.pre == axiom.pre and not state & axiom.neg:
                        new |= axiom.head
            # Base axioms read only facts outside this stratum, so adding their heads now
            # changes none of their conditions.
            state |= new
            if stratum.recursive:
                state = _propagate(state, new, stratum.recursive)
        return state


def _propagate(state: int, pending: int, recursive: Mapping[int, tuple[Axiom, ...]]) -> int:
    """Fire the same-stratum axioms that newly derived facts enable, until nothing changes."""
    while pending:
        bit = pending & -pending
        pending ^= bit
        for axiom in recursive.get(bit.bit_length() - 1, ()):
            head = axiom.head
            if not state & head and state & axiom.pre == axiom.pre and not state & axiom.neg:
                state |= head
                pending |= head
    return state
