"""What each ground operator does to each multi-valued variable (no cycles assumed yet).

From the ground :class:`~artiplan.grounding.task.Task` and its exactly-one groups (the SAS+
variables of :mod:`artiplan.grounding.invariants`), every operator becomes a
:class:`Transition`: the values its precondition allows per variable (a *box*), and for
each variable it changes a map ``old value → new value`` on the allowed values, computed
with VAL's semantics (conditions read in the old state, deletes before adds). A change
whose condition reads another variable the precondition does not fix, or a changed fact
that belongs to no variable, ends the recognition with a :class:`Refusal`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from enum import Enum

from artiplan.grounding.invariants import sas_variables
from artiplan.grounding.task import CondEffect, EffectGroup, Operator, Task, bits

#: A map on one variable's values: entry ``x`` is the new value, -1 where not applicable.
ValueMap = tuple[int, ...]


class Reason(Enum):
    """Why a ground task is not commutative (the kinds of :class:`Refusal`)."""

    DERIVED = "derived facts"
    GOAL = "goal shape"
    NOT_A_VARIABLE = "a changed fact outside every multi-valued variable"
    DEPENDENT_EFFECT = "an effect that reads another variable"
    NOT_ONE_VALUE = "an effect that leaves a variable without exactly one value"
    NO_CYCLE = "values that do not form one cycle"
    NOT_A_SHIFT = "a change that is not one fixed shift"
    STATE_DEPENDENT = "an operator that does not apply in every state"
    COST_DEPENDS = "a cost that depends on the state"
    TOO_MANY_CASES = "too many precondition combinations to check"


@dataclass(frozen=True, slots=True)
class Refusal:
    """A task outside the class: the kind, and a sentence naming operator and variable."""

    reason: Reason
    why: str


@dataclass(frozen=True, slots=True)
class MultiValued:
    """An exactly-one group: ``facts[k]`` is value ``k``; ``name`` like ``(angle-joint ? j1)``."""

    name: str
    facts: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Transition:
    """One ground operator: allowed values per constrained variable and maps per changed one."""

    operator: Operator
    allowed: Mapping[int, frozenset[int]]
    maps: Mapping[int, ValueMap]


def _name(task: Task, facts: tuple[int, ...]) -> str:
    atoms = [task.facts[f] for f in facts]
    parts = [a if len({t[i] for t in atoms}) == 1 else "?" for i, a in enumerate(atoms[0])]
    return "(" + " ".join(parts) + ")"


class TransitionReader:
    """Reads every operator of a task as a :class:`Transition` (group work is shared)."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.variables = [
            MultiValued(_name(task, v.facts), v.facts) for v in sas_variables(task)
        ]
        self.value_of: dict[int, tuple[int, int]] = {}
        for index, var in enumerate(self.variables):
            for value, fact in enumerate(var.facts):
                self.value_of[fact] = (index, value)
        changed = 0
        groups: dict[int, EffectGroup] = {}
        for op in task.operators:
            changed |= op.add | op.delete
            groups.update((id(group), group) for group in op.groups)
        for group in groups.values():
            changed |= _group_changes(group)
        self._changed = changed
        self._groups: dict[int, _Reading | Refusal] = {}
        self._maps: dict[tuple[int, int], ValueMap | Refusal] = {}

    def describe(self, fact: int) -> str:
        """``(pred args)`` of a fact."""
        return self.task.fact_name(fact)

    def _box(self, op: Operator) -> dict[int, frozenset[int]] | Refusal | None:
        """The allowed values per variable; None if a constant precondition fails."""
        literals = self._variable_literals(op.pre, op.neg, f"operator {op}")
        if not isinstance(literals, list):
            return literals
        allowed: dict[int, frozenset[int]] = {}
        for var, value, wanted in literals:
            values = allowed.get(var, self._all(var))
            allowed[var] = values & {value} if wanted else values - {value}
        return allowed

    def _variable_literals(
        self, pre: int, neg: int, reader: str
    ) -> list[tuple[int, int, bool]] | Refusal | None:
        """A condition as ``(variable, value, required true)``; None if a constant part fails.

        A fact outside every variable is constant unless operators change it (a refusal).
        """
        found: list[tuple[int, int, bool]] = []
        for fact, wanted in _literals(pre, neg):
            if fact in self.value_of:
                found.append((*self.value_of[fact], wanted))
            elif self._changed >> fact & 1:
                return Refusal(
                    Reason.NOT_A_VARIABLE,
                    f"{reader} reads {self.describe(fact)}, which operators change but "
                    "which is no value of a multi-valued variable",
                )
            elif bool(self.task.init >> fact & 1) != wanted:
                return None
        return found

    def _all(self, var: int) -> frozenset[int]:
        return frozenset(range(len(self.variables[var].facts)))

    def read(self, op: Operator) -> Transition | Refusal | None:
        """The transition of ``op``; None if it can never apply."""
        allowed = self._box(op)
        if isinstance(allowed, Refusal):
            return allowed
        if allowed is None or any(not values for values in allowed.values()):
            return None
        readings = [self._read_effects([CondEffect(0, 0, op.add, op.delete)], op)]
        for group in op.groups:
            cached = self._groups.get(id(group))
            if cached is None:
                cached = self._groups[id(group)] = self._read_effects(group.effects(), op)
            readings.append(cached)
        sources: dict[int, list[_Reading]] = {}
        for reading in readings:
            if isinstance(reading, Refusal):
                return reading
            for var in reading.by_var:
                sources.setdefault(var, []).append(reading)
        maps: dict[int, ValueMap] = {}
        for var, found in sources.items():
            # One shared group (not this operator's own effects, whose reading is made
            # afresh) that reads only this variable: the same map for every operator
            # using the group, so it is computed once.
            shared = (
                len(found) == 1 and found[0] is not readings[0] and var not in allowed
                and var in found[0].self_only
            )
            key = (id(found[0]), var)
            result = self._maps.get(key) if shared else None
            if result is None:
                parts = [part for reading in found for part in reading.by_var[var]]
                values = allowed.get(var, self._all(var))
                result = self._combine(op, var, parts, values, allowed)
                if shared:
                    self._maps[key] = result
            if isinstance(result, Refusal):
                return result
            maps[var] = result
        return Transition(op, allowed, maps)

    def _read_effects(self, effects: Iterable[CondEffect], op: Operator) -> _Reading | Refusal:
        """Each changed variable's parts of some conditional effects."""
        reading = _Reading({}, set())
        reads_others: set[int] = set()
        for effect in effects:
            touched: dict[int, tuple[int, int]] = {}
            for fact in bits(effect.add | effect.delete):
                if fact not in self.value_of:
                    return Refusal(
                        Reason.NOT_A_VARIABLE,
                        f"operator {op} changes {self.describe(fact)}, which is no value of "
                        "a multi-valued variable",
                    )
                var, value = self.value_of[fact]
                add, delete = touched.get(var, (0, 0))
                if effect.add >> fact & 1:
                    add |= 1 << value
                else:
                    delete |= 1 << value
                touched[var] = (add, delete)
            condition = self._condition(effect, op) if touched else None
            if isinstance(condition, Refusal):
                return condition
            if condition is None:
                continue
            for var, (add, delete) in touched.items():
                reading.by_var.setdefault(var, []).append(_Part(add, delete, condition))
                if any(cvar != var for cvar, _, _ in condition):
                    reads_others.add(var)
        reading.self_only.update(set(reading.by_var) - reads_others)
        return reading

    def _condition(
        self, effect: CondEffect, op: Operator
    ) -> tuple[tuple[int, int, bool], ...] | Refusal | None:
        """``(variable, value, required true)`` triples; None if a constant part fails."""
        found = self._variable_literals(effect.pre, effect.neg, f"an effect of operator {op}")
        return tuple(found) if isinstance(found, list) else found

    def _combine(
        self, op: Operator, var: int, parts: list[_Part], values: frozenset[int],
        allowed: Mapping[int, frozenset[int]],
    ) -> ValueMap | Refusal:
        """The new value of ``var`` for each allowed old value (VAL: deletes, then adds)."""
        name = self.variables[var].name
        at_value: dict[int, list[_Part]] = {}
        anywhere: list[_Part] = []
        for part in parts:  # index by a required value of var: it fires only there
            required = [c for c in part.condition if c[0] == var and c[2]]
            (at_value.setdefault(required[0][1], []) if required else anywhere).append(part)
        result = [-1] * len(self.variables[var].facts)
        for x in sorted(values):
            add = delete = 0
            for part in at_value.get(x, []) + anywhere:
                fires = True
                for cvar, cvalue, wanted in part.condition:
                    if cvar == var:
                        fires &= (cvalue == x) == wanted
                    elif len(allowed.get(cvar, ())) == 1:
                        fires &= (cvalue in allowed[cvar]) == wanted
                    else:
                        other = self.variables[cvar].name
                        return Refusal(
                            Reason.DEPENDENT_EFFECT,
                            f"operator {op}: its effect on {name} depends on {other}",
                        )
                if fires:
                    add, delete = add | part.add, delete | part.delete
            new = ((1 << x) & ~delete) | add
            if new & (new - 1) or not new:
                fact = self.describe(self.variables[var].facts[x])
                return Refusal(
                    Reason.NOT_ONE_VALUE,
                    f"operator {op} leaves {name} with {bin(new).count('1')} values "
                    f"when {fact} holds",
                )
            result[x] = new.bit_length() - 1
        return tuple(result)


@dataclass(frozen=True, slots=True)
class _Part:
    """A conditional change of one variable: value bitmasks added/deleted, its condition."""

    add: int
    delete: int
    condition: tuple[tuple[int, int, bool], ...]


@dataclass(slots=True)
class _Reading:
    """The parts of some effects by changed variable; ``self_only``: conditions read only it."""

    by_var: dict[int, list[_Part]]
    self_only: set[int]


def _literals(pre: int, neg: int) -> Iterator[tuple[int, bool]]:
    """``(fact, required true)`` for a condition's positive and negative masks."""
    for fact in bits(pre):
        yield fact, True
    for fact in bits(neg):
        yield fact, False


def _group_changes(group: EffectGroup) -> int:
    changed = 0
    for effect in group.effects():
        changed |= effect.add | effect.delete
    return changed
