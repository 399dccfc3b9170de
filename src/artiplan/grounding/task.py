"""The ground task: integer facts, states as ``int`` bitsets, operators as masks.

Fact ``i`` is bit ``1 << i`` of a state. An operator has positive and negative precondition
masks, unconditional add/delete masks and shared :class:`EffectGroup` objects holding its
conditional effects, indexed by one condition fact each, so that applying an operator costs
time in the number of relevant TRUE facts, not in the number of effects. Semantics are
VAL's: every condition is read in the old state, deletes are applied before adds.

Derived facts (``:derived`` predicates and the auxiliary ones of complex conditions) are
bits of the state too, never added or deleted by an operator: ``Operator.apply`` ends with
the task's :class:`~artiplan.grounding.axioms.AxiomEvaluator`, and the initial state is
closed already, so every state a search makes has its derived facts and preconditions,
effect conditions and the goal read them like any other fact.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from artiplan.grounding.axioms import AxiomEvaluator

if TYPE_CHECKING:
    from artiplan.grounding.applicable import ApplicableArrays

#: Operators from which :class:`SuccessorGenerator` tests applicability with arrays: its
#: index loop wins below (IPC tasks, docs/landmarks.md "Speed of the search").
MIN_ARRAY_OPERATORS = 5000
#: How much cheaper an operator's array test is than the loop's (see SuccessorGenerator).
ARRAY_SPEEDUP = 8


@dataclass(frozen=True, slots=True)
class CondEffect:
    """``when pre ∧ ¬neg: add, delete`` (masks over facts)."""

    pre: int
    neg: int
    add: int
    delete: int


@dataclass(frozen=True, slots=True)
class EffectGroup:
    """Conditional effects of one schema effect for one binding of its own variables.

    ``simple`` maps a fact index to the merged (add, delete) of the effects whose whole
    condition is that one fact (the common case: ``angle-joint ?a3 ?js`` once statics are
    folded); ``triggers`` maps a fact index to the other effects whose condition contains
    it; ``always`` have no positive condition. The masks are the unions of the keys. Ground
    operators that agree on the effect's variables share the same group object.
    """

    mask: int
    triggers: Mapping[int, tuple[CondEffect, ...]]
    always: tuple[CondEffect, ...] = ()
    simple_mask: int = 0
    simple: Mapping[int, tuple[int, int]] = field(default_factory=dict)

    def __len__(self) -> int:
        general = sum(len(v) for v in self.triggers.values())
        return general + len(self.simple) + len(self.always)

    def effects(self) -> Iterator[CondEffect]:
        """Every conditional effect of the group (each simple fact's effects merged)."""
        for index, (add, delete) in self.simple.items():
            yield CondEffect(1 << index, 0, add, delete)
        for group in self.triggers.values():
            yield from group
        yield from self.always


@dataclass(frozen=True, slots=True)
class Operator:
    """A ground operator; ``visible`` is False for compiled helper operators (goal).

    ``cost`` is its non-negative integer cost (see :attr:`Task.metric`); ``axioms`` the
    task's evaluator of derived facts, run on every successor (None: no derived facts).
    """

    name: str
    args: tuple[str, ...]
    pre: int
    neg: int
    add: int
    delete: int
    groups: tuple[EffectGroup, ...] = ()
    visible: bool = True
    cost: int = 1
    axioms: AxiomEvaluator | None = field(default=None, compare=False, repr=False)

    def __str__(self) -> str:
        return "(" + " ".join([self.name, *self.args]) + ")"

    def applicable(self, state: int) -> bool:
        """Whether the precondition holds in ``state``."""
        return state & self.pre == self.pre and not state & self.neg

    def apply(self, state: int) -> int:
        """The successor of ``state`` (the operator must be applicable)."""
        if not self.groups:
            if self.axioms is not None:
                return self.axioms.close((state & ~self.delete) | self.add)
            return (state & ~self.delete) | self.add
        add, delete = self.add, self.delete
        for group in self.groups:
            hits = state & group.simple_mask
            simple = group.simple
            while hits:
                bit = hits & -hits
                hits ^= bit
                a, d = simple[bit.bit_length() - 1]
                add |= a
                delete |= d
            hits = state & group.mask
            triggers = group.triggers
            while hits:
                bit = hits & -hits
                hits ^= bit
                for eff in triggers[bit.bit_length() - 1]:
                    if state & eff.pre == eff.pre and not state & eff.neg:
                        add |= eff.add
                        delete |= eff.delete
            for eff in group.always:
                if state & eff.pre == eff.pre and not state & eff.neg:
                    add |= eff.add
                    delete |= eff.delete
        if self.axioms is not None:
            return self.axioms.close((state & ~delete) | add)
        return (state & ~delete) | add


@dataclass(frozen=True, slots=True)
class Task:
    """A ground STRIPS task with negative preconditions, conditional effects and axioms.

    ``metric`` is True when the problem minimises total-cost: operator costs are then the
    actions' cost effects (0 where an action has none, as in Fast Downward); otherwise every
    visible operator costs 1. ``axioms`` evaluates the derived facts (``derived_mask``).
    """

    facts: tuple[tuple[str, ...], ...]
    operators: tuple[Operator, ...]
    init: int
    goal: int
    goal_neg: int = 0
    stats: Mapping[str, float | int] = field(default_factory=dict)
    metric: bool = False
    axioms: AxiomEvaluator | None = None

    @property
    def derived_mask(self) -> int:
        """The bits of the derived facts (0 without derived predicates)."""
        return self.axioms.derived_mask if self.axioms is not None else 0

    def goal_reached(self, state: int) -> bool:
        """Whether ``state`` satisfies the goal."""
        return state & self.goal == self.goal and not state & self.goal_neg

    def fact_name(self, index: int) -> str:
        """``(pred arg …)`` for fact ``index``."""
        return "(" + " ".join(self.facts[index]) + ")"

    def state_atoms(self, state: int) -> frozenset[tuple[str, ...]]:
        """The true fluent atoms of ``state``."""
        return frozenset(self.facts[i] for i in bits(state))

    def conditional_effect_count(self) -> int:
        """Distinct conditional effects (shared groups counted once)."""
        seen: dict[int, int] = {}
        for op in self.operators:
            for group in op.groups:
                seen[id(group)] = len(group)
        return sum(seen.values())


def bits(mask: int) -> Iterator[int]:
    """Indices of the set bits of ``mask``, lowest first."""
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


class SuccessorGenerator:
    """Applicable operators of a state, found through one indexed precondition fact each."""

    def __init__(self, task: Task, arrays: bool | None = None) -> None:
        """``arrays``: test applicability with arrays (True), with the index loop (False),
        or as the initial state suggests (None)."""
        counts: dict[int, int] = {}
        for op in task.operators:
            for i in bits(op.pre):
                counts[i] = counts.get(i, 0) + 1
        by_fact: dict[int, list[Operator]] = {}
        always: list[Operator] = []
        for op in task.operators:
            if op.pre:
                # Index by the precondition fact fewest operators share: the most selective.
                key = min(bits(op.pre), key=lambda i: (counts[i], i))
                by_fact.setdefault(key, []).append(op)
            else:
                always.append(op)
        self._by_fact = {k: tuple(v) for k, v in by_fact.items()}
        self._mask = sum(1 << k for k in self._by_fact)
        self._always = tuple(always)
        self._arrays: ApplicableArrays[Operator] | None = None
        # The loop tests every operator indexed by a true fact (about 0.12 µs each), the
        # arrays every operator (about 12 ns each): the initial state says which is less.
        candidates = sum(len(ops) for k, ops in self._by_fact.items() if task.init >> k & 1)
        if arrays is None:
            arrays = len(task.operators) >= MIN_ARRAY_OPERATORS and (
                candidates * ARRAY_SPEEDUP >= len(task.operators))
        if arrays:
            # The same operators in the same order, tested all at once; imported here, as
            # numpy costs 0.16 s of start-up that small tasks would pay for nothing.
            from artiplan.grounding.applicable import ApplicableArrays

            ordered = [*always, *(op for k in sorted(by_fact) for op in by_fact[k])]
            self._arrays = ApplicableArrays(ordered, len(task.facts), len(always))

    def applicable_through(self, state: int, facts: int) -> Iterator[Operator]:
        """Applicable operators indexed by a true fact in ``facts``, lazily, lowest fact first."""
        hits = state & facts & self._mask
        by_fact = self._by_fact
        while hits:
            bit = hits & -hits
            hits ^= bit
            for op in by_fact[bit.bit_length() - 1]:
                if state & op.pre == op.pre and not state & op.neg:
                    yield op

    def applicable(self, state: int) -> list[Operator]:
        """Every operator applicable in ``state``, in a fixed order."""
        if self._arrays is not None:
            return self._arrays.applicable(state)
        result = [op for op in self._always if not state & op.neg]
        hits = state & self._mask
        by_fact = self._by_fact
        while hits:
            bit = hits & -hits
            hits ^= bit
            for op in by_fact[bit.bit_length() - 1]:
                if state & op.pre == op.pre and not state & op.neg:
                    result.append(op)
        return result
