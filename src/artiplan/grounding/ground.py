"""Grounding pass: reachable schema bindings become :class:`Operator` masks.

Static facts are folded in (checked during the fixpoint, dropped from preconditions);
negated fluent atoms become "must be false" masks; each schema effect is instantiated once
per binding of its own variables and the resulting :class:`EffectGroup` is shared by every
ground operator with that binding.
"""

from __future__ import annotations

import time
from dataclasses import replace

from artiplan.errors import UnsolvableError
from artiplan.grounding.normalize import (
    Conjunction,
    NormalAction,
    NormalEffect,
    NormalTask,
    normalize,
)
from artiplan.grounding.reachability import (
    Fact,
    Reachability,
    build_rules,
    effect_key_variables,
    explore,
)
from artiplan.grounding.task import CondEffect, EffectGroup, Operator, Task
from artiplan.pddl.syntax import Atom, Domain, Problem, Variable

#: Name of the compiled operator that reaches a disjunctive or quantified goal.
GOAL_ACTION = "@goal"
GOAL_FACT: Fact = ("@goal-reached",)


def _with_goal_action(task: NormalTask) -> tuple[NormalTask, bool]:
    """A single ground conjunction stays the goal; anything else gets a goal operator."""
    if len(task.goal) == 1 and not task.goal[0].variables():
        return task, False
    goal_atom = Atom(GOAL_FACT[0])
    extra: list[NormalAction] = []
    for conj in task.goal:
        hidden = tuple(sorted(conj.variables()))
        effect = NormalEffect((), Conjunction(), (goal_atom,), ())
        extra.append(NormalAction(GOAL_ACTION, (), hidden, conj, (effect,)))
    compiled = replace(
        task,
        actions=task.actions + tuple(extra),
        goal=(Conjunction(atoms=(goal_atom,)),),
        fluent_predicates=task.fluent_predicates | {GOAL_FACT[0]},
    )
    return compiled, True


class _Builder:
    def __init__(self, task: NormalTask, reach: Reachability) -> None:
        self.task = task
        self.reach = reach
        fluent = sorted(
            f for f in reach.facts if f[0] in task.fluent_predicates and not f[0].startswith("@a")
        )
        self.facts = tuple(fluent)
        self.bit = {f: 1 << i for i, f in enumerate(fluent)}
        self.groups: dict[
            tuple[int, int, tuple[str, ...]], tuple[int, int, EffectGroup | None]
        ] = {}

    def atom_mask(
        self, atoms: tuple[Atom, ...], index: dict[str, int], values: tuple[str, ...], strict: bool
    ) -> int | None:
        """Mask of the fluent atoms; None if ``strict`` and one is unreachable."""
        mask = 0
        for atom in atoms:
            fact = (
                atom.predicate,
                *(values[index[t.name]] if isinstance(t, Variable) else t.name for t in atom.args),
            )
            bit = self.bit.get(fact)
            if bit is not None:
                mask |= bit
            elif strict and atom.predicate in self.task.fluent_predicates:
                return None
        return mask

    def effect_group(
        self, ai: int, ei: int, key: tuple[str, ...]
    ) -> tuple[int, int, EffectGroup | None]:
        """(unconditional add, delete, shared group) of effect ``ei`` for its own binding."""
        memo_key = (ai, ei, key)
        found = self.groups.get(memo_key)
        if found is not None:
            return found
        action = self.task.actions[ai]
        effect = action.effects[ei]
        names = effect_key_variables(action, ei) + effect.variables
        index = {n: i for i, n in enumerate(names)}
        add_all = del_all = 0
        conditional: set[CondEffect] = set()
        for rest in self.reach.effect_bindings.get((ai, ei), {}).get(key, ()):
            values = key + rest
            pre = self.atom_mask(effect.condition.atoms, index, values, strict=True)
            neg = self.atom_mask(effect.condition.negated, index, values, strict=False)
            add = self.atom_mask(effect.adds, index, values, strict=False)
            delete = self.atom_mask(effect.deletes, index, values, strict=False)
            assert pre is not None and neg is not None and add is not None and delete is not None
            if pre & neg:
                continue
            if not pre and not neg:
                add_all |= add
                del_all |= delete
            else:
                conditional.add(CondEffect(pre, neg, add, delete))
        group = _index_group(conditional) if conditional else None
        result = (add_all, del_all, group)
        self.groups[memo_key] = result
        return result

    def operators(self) -> list[Operator]:
        ops: list[Operator] = []
        for ai, action in enumerate(self.task.actions):
            names = action.parameters + action.hidden
            index = {n: i for i, n in enumerate(names)}
            keys = [
                tuple(index[n] for n in effect_key_variables(action, ei))
                for ei in range(len(action.effects))
            ]
            cond = action.precondition
            for values in self.reach.action_bindings[ai]:
                pre = self.atom_mask(cond.atoms, index, values, strict=True)
                neg = self.atom_mask(cond.negated, index, values, strict=False)
                assert pre is not None and neg is not None
                if pre & neg:
                    continue
                add = delete = 0
                groups: list[EffectGroup] = []
                for ei, key_index in enumerate(keys):
                    a, d, group = self.effect_group(ai, ei, tuple(values[i] for i in key_index))
                    add |= a
                    delete |= d
                    if group is not None:
                        groups.append(group)
                ops.append(
                    Operator(
                        action.name,
                        values[: len(action.parameters)],
                        pre,
                        neg,
                        add,
                        delete,
                        tuple(groups),
                        visible=action.name != GOAL_ACTION,
                    )
                )
        return ops


def _index_group(effects: set[CondEffect]) -> EffectGroup:
    """Merge single-fact conditions; index the rest by the lowest fact of their condition."""
    simple: dict[int, tuple[int, int]] = {}
    triggers: dict[int, list[CondEffect]] = {}
    always: list[CondEffect] = []
    for eff in sorted(effects, key=lambda e: (e.pre, e.neg, e.add, e.delete)):
        low = eff.pre & -eff.pre
        if eff.pre and eff.pre == low and not eff.neg:
            a, d = simple.get(low.bit_length() - 1, (0, 0))
            simple[low.bit_length() - 1] = (a | eff.add, d | eff.delete)
        elif eff.pre:
            triggers.setdefault(low.bit_length() - 1, []).append(eff)
        else:
            always.append(eff)
    return EffectGroup(
        sum(1 << i for i in triggers),
        {k: tuple(v) for k, v in triggers.items()},
        tuple(always),
        sum(1 << i for i in simple),
        simple,
    )


def _goal_masks(task: NormalTask, builder: _Builder) -> tuple[int, int]:
    conj = task.goal[0] if task.goal else None
    if conj is None:
        raise UnsolvableError("the goal is unsatisfiable (false)", file=task.source)
    goal = neg = 0
    for atom in conj.atoms:
        fact = (atom.predicate, *(t.name for t in atom.args))
        if fact in builder.bit:
            goal |= builder.bit[fact]
        elif atom.predicate in task.fluent_predicates or fact not in task.init:
            raise UnsolvableError(
                f"goal fact ({' '.join(fact)}) is unreachable even in the relaxed task",
                file=task.source,
                line=atom.line or None,
            )
    for atom in conj.negated:
        fact = (atom.predicate, *(t.name for t in atom.args))
        if fact in builder.bit:
            neg |= builder.bit[fact]
        elif fact in task.init:
            raise UnsolvableError(
                f"goal requires static fact ({' '.join(fact)}) to be false", file=task.source
            )
    return goal, neg


def ground(domain: Domain, problem: Problem, deadline: float | None = None) -> Task:
    """Normalize and ground a parsed task; raises UnsolvableError if the goal is unreachable.

    ``deadline`` (a ``time.perf_counter()`` value) stops the fixpoint with GroundingTimeout.
    """
    started = time.perf_counter()
    normal, _compiled = _with_goal_action(normalize(domain, problem))
    normalized = time.perf_counter()
    reach = explore(normal, build_rules(normal), deadline)
    explored = time.perf_counter()
    builder = _Builder(normal, reach)
    operators = builder.operators()
    goal, goal_neg = _goal_masks(normal, builder)
    init = 0
    for fact in normal.init:
        init |= builder.bit.get(fact, 0)
    finished = time.perf_counter()
    task = Task(builder.facts, tuple(operators), init, goal, goal_neg)
    stats: dict[str, float | int] = {
        "facts": len(builder.facts),
        "operators": len(operators),
        "conditional_effects": task.conditional_effect_count(),
        "normalize_seconds": round(normalized - started, 4),
        "reachability_seconds": round(explored - normalized, 4),
        "instantiate_seconds": round(finished - explored, 4),
        "ground_seconds": round(finished - started, 4),
    }
    return replace(task, stats=stats)
