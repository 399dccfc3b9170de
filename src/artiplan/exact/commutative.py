"""Recognising a commutative task on the ground task, whatever its PDDL looks like.

The test (docs/explanation/exactness.md), on the ground task and its exactly-one groups:

1. no derived facts; the goal is a conjunction of positive facts;
2. every fact an operator changes is a value of a multi-valued variable, and an operator's
   new value of a variable depends only on that variable's old value (and on variables its
   precondition fixes) — :mod:`artiplan.exact.transitions`;
3. each variable's values form **one cycle**, recovered from the operators: a map that is a
   single cycle through all values, or else the changes (old ≠ new) joining each value to
   exactly two others; values are then numbered along it;
4. every operator adds one **fixed shift** (mod the cycle length) to each variable it
   changes, the same for every value its precondition allows;
5. **state independence**: the operators with the same shift vector — a *transformation* —
   together apply in every state: the union of their precondition boxes covers every
   assignment (checked by splitting on one variable at a time, which also finds a state
   where none applies), and the cheapest of them alone do so (else the cost depends on
   the state).

Then all assignments are valid states, each transformation adds its vector in every state,
and :mod:`artiplan.exact.abelian` applies. Each failure is a :class:`Refusal` naming the
operator and the variable.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from artiplan.errors import InternalError, UnsolvableError
from artiplan.exact.transitions import (
    Reason,
    Refusal,
    Transition,
    TransitionReader,
    ValueMap,
)
from artiplan.grounding.task import Operator, Task, bits

#: Nodes of the state-independence check before it gives up (a refusal, not a long run).
MAX_COVER_NODES = 200_000


@dataclass(frozen=True, slots=True)
class Member:
    """One operator of a transformation: the cycle positions its precondition allows."""

    operator: Operator
    allowed: tuple[tuple[int, frozenset[int]], ...]


@dataclass(frozen=True, slots=True)
class Transformation:
    """A state-independent effect: ``(variable, shift)`` pairs, its cost, its operators."""

    shift: tuple[tuple[int, int], ...]
    cost: int
    members: tuple[Member, ...]
    #: When every member fixes exactly the same variables: those, and a member per value.
    keys: tuple[int, ...] = ()
    by_key: Mapping[tuple[int, ...], Operator] = field(default_factory=dict)

    def operator_at(self, values: Sequence[int]) -> Operator:
        """A member applicable in the state ``values`` (cycle positions)."""
        if self.by_key:
            return self.by_key[tuple(values[v] for v in self.keys)]
        for member in self.members:
            if all(values[v] in allowed for v, allowed in member.allowed):
                return member.operator
        raise InternalError(f"no member of {self.members[0].operator}'s family applies")


@dataclass(frozen=True, slots=True)
class CommutativeTask:
    """A task in the class, in cycle positions (see :mod:`artiplan.exact.abelian`)."""

    variables: tuple[str, ...]
    sizes: tuple[int, ...]
    initial: tuple[int, ...]
    goal: tuple[int | None, ...]
    transformations: tuple[Transformation, ...]


def _single_cycle(values: ValueMap) -> list[int] | None:
    if -1 in values:
        return None
    order, x = [0], values[0]
    while x != 0 and len(order) <= len(values):
        order.append(x)
        x = values[x]
    return order if len(order) == len(values) and x == 0 else None


def _cycle(
    name: str, maps: Sequence[ValueMap], size: int, fact: Sequence[str]
) -> list[int] | Refusal:
    """The values of one variable in cycle order, recovered from the operators' maps."""
    for values in maps:
        if (order := _single_cycle(values)) is not None:
            return order
    near: list[set[int]] = [set() for _ in range(size)]
    for values in maps:
        for x, y in enumerate(values):
            if y >= 0 and y != x:
                near[x].add(y)
                near[y].add(x)
    wanted = 1 if size == 2 else 2
    for x, others in enumerate(near):
        if len(others) != wanted:
            return Refusal(
                Reason.NO_CYCLE,
                f"the values of {name} do not form one cycle: operators change {fact[x]} "
                f"{'into or from ' if others else ''}{len(others)} other values, not 2",
            )
    order, previous = [0], 0
    current = min(near[0])
    while current != 0:
        order.append(current)
        previous, current = current, min(near[current] - {previous}) if size > 2 else 0
    if len(order) != size:
        return Refusal(
            Reason.NO_CYCLE, f"the values of {name} form several cycles, not one"
        )
    return order


class _Recogniser:
    def __init__(self, task: Task) -> None:
        self.task = task
        self.reader = TransitionReader(task)
        self.names = tuple(v.name for v in self.reader.variables)
        self.sizes = tuple(len(v.facts) for v in self.reader.variables)
        self.position: list[dict[int, int]] = []  # value → place on the cycle
        self.order: list[list[int]] = []  # place on the cycle → value
        self._steps: dict[tuple[int, int], dict[int, int]] = {}  # shift → first value seen

    def fact(self, var: int, value: int) -> str:
        return self.task.fact_name(self.reader.variables[var].facts[value])

    def transitions(self) -> list[Transition] | Refusal:
        found = []
        for op in self.task.operators:
            if not op.visible:
                return Refusal(Reason.GOAL, "the goal is not a conjunction of facts")
            transition = self.reader.read(op)
            if isinstance(transition, Refusal):
                return transition
            if transition is not None:
                found.append(transition)
        return found

    def cycles(self, transitions: list[Transition]) -> Refusal | None:
        maps: list[dict[int, ValueMap]] = [{} for _ in self.sizes]
        for t in transitions:
            for var, values in t.maps.items():
                maps[var].setdefault(id(values), values)
        for var, size in enumerate(self.sizes):
            facts = [self.fact(var, x) for x in range(size)]
            order = _cycle(self.names[var], list(maps[var].values()), size, facts)
            if isinstance(order, Refusal):
                return order
            self.order.append(order)
            self.position.append({value: k for k, value in enumerate(order)})
        return None

    def shift(self, t: Transition) -> tuple[tuple[int, int], ...] | Refusal:
        result = []
        for var, values in sorted(t.maps.items()):
            # Shared maps (one per effect group and variable) are measured once.
            seen = self._steps.get((var, id(values)))
            if seen is None:
                size, where = self.sizes[var], self.position[var]
                seen = {}
                for x, y in enumerate(values):
                    if y >= 0:
                        seen.setdefault((where[y] - where[x]) % size, x)
                self._steps[(var, id(values))] = seen
            if len(seen) > 1:
                (k1, x1), (k2, x2) = sorted(seen.items())[:2]
                return Refusal(
                    Reason.NOT_A_SHIFT,
                    f"operator {t.operator} moves {self.names[var]} {k1} steps along its "
                    f"cycle from {self.fact(var, x1)} but {k2} from {self.fact(var, x2)}",
                )
            if (k := next(iter(seen))) != 0:
                result.append((var, k))
        return tuple(result)

    def member(self, t: Transition) -> Member:
        allowed = tuple(
            (var, frozenset(self.position[var][x] for x in values))
            for var, values in sorted(t.allowed.items())
        )
        return Member(t.operator, allowed)


def _uncovered(
    boxes: list[dict[int, frozenset[int]]], sizes: Sequence[int], budget: list[int]
) -> dict[int, int] | None:
    """A partial state no box contains (every completion is outside all), or None."""
    budget[0] -= 1
    if budget[0] < 0:
        raise _TooManyCases
    if not boxes:
        return {}
    if any(not box for box in boxes):
        return None
    var = Counter(v for box in boxes for v in box).most_common(1)[0][0]
    for x in range(sizes[var]):
        sub = [
            {v: a for v, a in box.items() if v != var}
            for box in boxes
            if var not in box or x in box[var]
        ]
        witness = _uncovered(sub, sizes, budget)
        if witness is not None:
            witness[var] = x
            return witness
    return None


class _TooManyCases(Exception):
    """The state-independence check ran out of nodes."""


def _keyed(members: list[Member]) -> tuple[tuple[int, ...], dict[tuple[int, ...], Operator]]:
    """The common fixed variables of the members and a member per value, if they have them."""
    keys = tuple(v for v, _ in members[0].allowed)
    by_key: dict[tuple[int, ...], Operator] = {}
    for m in members:
        if tuple(v for v, _ in m.allowed) != keys or any(len(a) != 1 for _, a in m.allowed):
            return (), {}
        by_key.setdefault(tuple(next(iter(a)) for _, a in m.allowed), m.operator)
    return keys, by_key


def _family(
    rec: _Recogniser, shift: tuple[tuple[int, int], ...], members: list[tuple[Member, int]]
) -> Transformation | Refusal:
    """The transformation of one shift vector, if its operators apply in every state."""
    cheapest = min(cost for _, cost in members)
    first = members[0][0].operator
    moves = ", ".join(f"{'+' if k > 0 else ''}{k} on {rec.names[v]}" for v, k in shift)
    chosen = [m for m, cost in members if cost == cheapest]
    try:
        witness = _uncovered([dict(m.allowed) for m in chosen], rec.sizes, [MAX_COVER_NODES])
        if witness is not None and len(chosen) < len(members):
            everyone = [dict(m.allowed) for m, _ in members]
            witness = _uncovered(everyone, rec.sizes, [MAX_COVER_NODES])
            if witness is None:
                return Refusal(
                    Reason.COST_DEPENDS,
                    f"operator {first} ({moves}): the cost of this shift depends on the state",
                )
    except _TooManyCases:
        return Refusal(
            Reason.TOO_MANY_CASES,
            f"operator {first} ({moves}): over {MAX_COVER_NODES} precondition cases",
        )
    if witness is not None:
        where = " ".join(
            rec.fact(v, rec.order[v][p]) for v, p in sorted(witness.items())
        )
        return Refusal(
            Reason.STATE_DEPENDENT,
            f"operator {first} ({moves}) does not apply in every state: no operator with "
            f"this effect applies when {where or 'anything holds'} (preconditions such as "
            "joint limits make moves state-dependent; for an optimal plan use "
            "--search astar)",
        )
    keys, by_key = _keyed(chosen)
    return Transformation(shift, cheapest, tuple(chosen), keys, by_key)


def _goal(rec: _Recogniser, task: Task) -> tuple[int | None, ...] | Refusal:
    goal: list[int | None] = [None] * len(rec.sizes)
    for fact in bits(task.goal):
        found = rec.reader.value_of.get(fact)
        if found is None:
            if not task.init >> fact & 1:
                raise UnsolvableError(f"goal {task.fact_name(fact)} never holds")
            continue
        var, value = found
        wanted = rec.position[var][value]
        if goal[var] not in (None, wanted):
            raise UnsolvableError(f"the goal gives {rec.names[var]} two different values")
        goal[var] = wanted
    for fact in bits(task.goal_neg):
        if fact not in rec.reader.value_of and task.init >> fact & 1:
            raise UnsolvableError(f"goal: {task.fact_name(fact)} always holds")
        if fact in rec.reader.value_of:
            return Refusal(
                Reason.GOAL, f"the goal requires {task.fact_name(fact)} to be false"
            )
    return tuple(goal)


def recognise_commutative(task: Task) -> CommutativeTask | Refusal:
    """The task as a commutative task, or the refusal that says why it is not one."""
    if task.axioms is not None:
        return Refusal(Reason.DERIVED, "the task has derived facts (axioms)")
    rec = _Recogniser(task)
    transitions = rec.transitions()
    if isinstance(transitions, Refusal):
        return transitions
    refusal = rec.cycles(transitions)
    if refusal is not None:
        return refusal
    families: dict[tuple[tuple[int, int], ...], list[tuple[Member, int]]] = {}
    for t in transitions:
        shift = rec.shift(t)
        if isinstance(shift, Refusal):
            return shift
        if shift:  # an operator that changes nothing is never needed (costs are ≥ 0)
            families.setdefault(shift, []).append((rec.member(t), t.operator.cost))
    transformations = []
    for shift, members in families.items():
        family = _family(rec, shift, members)
        if isinstance(family, Refusal):
            return family
        transformations.append(family)
    goal = _goal(rec, task)
    if isinstance(goal, Refusal):
        return goal
    initial = []
    for var, v in enumerate(rec.reader.variables):
        value = next(x for x, f in enumerate(v.facts) if task.init >> f & 1)
        initial.append(rec.position[var][value])
    return CommutativeTask(rec.names, rec.sizes, tuple(initial), goal, tuple(transformations))
