"""Exactly-one groups (SAS+ variables) found on the ground task.

Candidates are the facts of one predicate that agree on all arguments but one (for
``angle-joint ?a ?j``: one group per joint). A group is kept when the initial state has
exactly one of its facts and every effect that adds a fact of the group requires one fact
of the group (in its condition or the operator's precondition) and deletes it, no effect
deletes a group fact without adding another, and the effects of one operator that require
the same group fact agree on what they add. By induction exactly one fact stays true.
"""

from __future__ import annotations

from dataclasses import dataclass

from artiplan.grounding.task import EffectGroup, Task, bits


@dataclass(frozen=True, slots=True)
class Variable:
    """An exactly-one group: its facts (the values) and their union mask."""

    facts: tuple[int, ...]
    mask: int


def _candidates(task: Task) -> list[list[int]]:
    """Facts grouped by (predicate, counted position, the other arguments).

    Derived facts are left out: axioms, not effects, change them, so the effect checks
    below would say nothing about them.
    """
    groups: dict[tuple[str, int, tuple[str, ...]], list[int]] = {}
    derived = task.derived_mask
    for index, fact in enumerate(task.facts):
        if derived >> index & 1:
            continue
        pred, args = fact[0], fact[1:]
        for pos in range(len(args)):
            key = (pred, pos, args[:pos] + args[pos + 1 :])
            groups.setdefault(key, []).append(index)
    return [g for g in groups.values() if len(g) >= 2]


class _Checker:
    def __init__(self, task: Task, group_of: dict[int, list[int]], masks: list[int]) -> None:
        self.group_of = group_of
        self.masks = masks
        self.bad: set[int] = set()
        self.task = task

    def unit(self, pre: int, add: int, delete: int, required: dict[tuple[int, int], int]) -> None:
        """Check one effect: adds need a required, deleted group fact; deletes need an add."""
        touched = add | delete
        for f in bits(touched):
            for g in self.group_of.get(f, ()):
                if g in self.bad:
                    continue
                mask = self.masks[g]
                g_add = add & mask
                g_del = delete & mask & ~add
                req = pre & mask
                if req & (req - 1):
                    continue  # requires two facts of the group: never fires (induction)
                if g_add & ~pre:  # something new becomes true
                    if g_add & (g_add - 1) or not req or not req & delete:
                        self.bad.add(g)
                        continue
                    previous = required.setdefault((g, req), g_add)
                    if previous != g_add:
                        self.bad.add(g)
                elif g_del and not g_add:
                    self.bad.add(g)

    def group(self, group: EffectGroup, op_pre: int) -> None:
        required: dict[tuple[int, int], int] = {}
        for eff in group.effects():
            self.unit(op_pre | eff.pre, eff.add, eff.delete, required)


def sas_variables(task: Task) -> list[Variable]:
    """Disjoint exactly-one groups of facts, largest first (a fact is in one at most)."""
    candidates = _candidates(task)
    masks = []
    for facts in candidates:
        mask = 0
        for f in facts:
            mask |= 1 << f
        masks.append(mask)
    group_of: dict[int, list[int]] = {}
    for g, facts in enumerate(candidates):
        for f in facts:
            group_of.setdefault(f, []).append(g)
    checker = _Checker(task, group_of, masks)
    for g, mask in enumerate(masks):
        true = task.init & mask
        if not true or true & (true - 1):
            checker.bad.add(g)
    checked: set[tuple[int, int]] = set()
    self_guarded: dict[int, bool] = {}
    for op in task.operators:
        required: dict[tuple[int, int], int] = {}
        checker.unit(op.pre, op.add, op.delete, required)
        for group in op.groups:
            # Groups are shared. If every effect requires its own group fact, the operator
            # precondition cannot matter: check the group once. Otherwise once per
            # (group, precondition) pair.
            guarded = self_guarded.get(id(group))
            if guarded is None:
                before = set(checker.bad)
                checker.group(group, 0)
                guarded = checker.bad == before
                checker.bad = before
                self_guarded[id(group)] = guarded
            if not guarded and (id(group), op.pre) not in checked:
                checked.add((id(group), op.pre))
                checker.group(group, op.pre)
    chosen: list[Variable] = []
    used = 0
    order = sorted(
        (g for g in range(len(candidates)) if g not in checker.bad),
        key=lambda g: (-len(candidates[g]), candidates[g]),
    )
    for g in order:
        if masks[g] & used:
            continue
        used |= masks[g]
        chosen.append(Variable(tuple(candidates[g]), masks[g]))
    return chosen
