"""Grounding pass: reachable schema bindings become :class:`Operator` masks.

Static facts are folded in (checked during the fixpoint, dropped from preconditions);
negated fluent atoms become "must be false" masks; each schema effect is instantiated once
per binding of its own variables and the resulting :class:`EffectGroup` is shared by every
ground operator with that binding. Reachable axiom bindings become :class:`Axiom` masks for
the task's :class:`AxiomEvaluator`; operator costs come from the cost effects and the
initial numeric values when the problem has a metric (Fast Downward's rule).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from dataclasses import replace

from artiplan.errors import UnsolvableError
from artiplan.grounding.axioms import Axiom, AxiomEvaluator
from artiplan.grounding.conditions import AUXILIARY
from artiplan.grounding.inline import Inliner, needed_axioms
from artiplan.grounding.normalize import (
    Conjunction,
    NormalAction,
    NormalEffect,
    NormalTask,
    normalize,
)
from artiplan.grounding.reachability import (
    Fact,
    GroundingTimeout,
    Reachability,
    build_rules,
    effect_key_variables,
    explore,
)
from artiplan.grounding.relevance import prune_derived
from artiplan.grounding.task import CondEffect, EffectGroup, Operator, Task
from artiplan.pddl.syntax import Atom, Domain, Problem, Term, Variable
from artiplan.usage import current_memory_mb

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
    def __init__(self, task: NormalTask, reach: Reachability, deadline: float | None = None,
                 clock: Callable[[], float] = time.perf_counter,
                 memory_mb: float | None = None) -> None:
        self.task = task
        self.reach = reach
        self.deadline = deadline
        self.clock = clock
        self.memory_mb = memory_mb
        self.work = 0
        fluent = sorted(
            f for f in reach.facts if f[0] in task.fluent_predicates and not f[0].startswith("@a")
        )
        self.facts = tuple(fluent)
        self.bit = {f: 1 << i for i, f in enumerate(fluent)}
        self.groups: dict[
            tuple[int, int, tuple[str, ...]], tuple[int, int, EffectGroup | None]
        ] = {}
        #: Set once the axioms are ground: conditions then lose inlinable auxiliary facts.
        self.inliner: Inliner | None = None

    def mask_of(self, predicates: Iterable[str]) -> int:
        """The bits of every reached fact of these predicates."""
        wanted = set(predicates)
        return sum(bit for fact, bit in self.bit.items() if fact[0] in wanted)

    def inline(self, pre: int, neg: int) -> tuple[int, int] | None:
        """The condition with inlinable auxiliary facts replaced (None: contradictory)."""
        if pre & neg:
            return None
        return (pre, neg) if self.inliner is None else self.inliner.condition(pre, neg)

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
            if self.inliner is not None:
                condition = self.inliner.condition(pre, neg)
                if condition is None:
                    continue
                pre, neg = condition
            if not pre and not neg:
                add_all |= add
                del_all |= delete
            else:
                conditional.add(CondEffect(pre, neg, add, delete))
        group = _index_group(conditional) if conditional else None
        result = (add_all, del_all, group)
        self.groups[memo_key] = result
        return result

    def cost(self, action: NormalAction, index: dict[str, int], values: tuple[str, ...]) -> int:
        """The operator's cost: Fast Downward's (0 without cost effects) under a metric."""
        if action.name == GOAL_ACTION:
            return 0  # a compiled helper, not an action of the plan
        if not self.task.metric:
            return 1
        total = 0
        for increase in action.costs:
            amount = increase.amount
            if isinstance(amount, int):
                total += amount
            else:
                key = (amount.name, *(_value(t, index, values) for t in amount.args))
                total += self.task.values[key]  # defined: the precondition requires it
        return total

    def axioms(self) -> list[Axiom]:
        """Every reachable ground axiom that can derive something."""
        found: dict[Axiom, None] = {}
        for xi, axiom in enumerate(self.task.axioms):
            names = axiom.parameters + axiom.hidden
            index = {n: i for i, n in enumerate(names)}
            stratum = self.task.strata.get(axiom.predicate, 0)
            cond = axiom.condition
            for values in self.reach.axiom_bindings[xi]:
                self.tick()
                pre = self.atom_mask(cond.atoms, index, values, strict=True)
                neg = self.atom_mask(cond.negated, index, values, strict=False)
                head = self.bit[(axiom.predicate, *values[: len(axiom.parameters)])]
                assert neg is not None
                # An axiom needing its own head derives nothing new.
                if pre is None or pre & neg or pre & head:
                    continue
                found[Axiom(pre, neg, head, stratum)] = None
        return list(found)

    def tick(self) -> None:
        """GroundingTimeout once the deadline has passed, MemoryError above the memory limit
        (both read every 256 calls)."""
        self.work += 1
        if self.work & 0xFF:
            return
        if self.deadline is not None and self.clock() > self.deadline:
            raise GroundingTimeout
        if self.memory_mb is not None and current_memory_mb() > self.memory_mb:
            raise MemoryError("memory limit reached while grounding")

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
                self.tick()
                pre = self.atom_mask(cond.atoms, index, values, strict=True)
                neg = self.atom_mask(cond.negated, index, values, strict=False)
                assert pre is not None and neg is not None
                if pre & neg:
                    continue
                if self.inliner is not None:
                    condition = self.inliner.condition(pre, neg)
                    if condition is None:
                        continue
                    pre, neg = condition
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
                        cost=self.cost(action, index, values),
                    )
                )
        return ops


def _condition_facts(operators: Iterable[Operator]) -> int:
    """Every fact some precondition or effect condition reads."""
    found = 0
    seen: set[int] = set()
    for op in operators:
        found |= op.pre | op.neg
        for group in op.groups:
            if id(group) not in seen:
                seen.add(id(group))
                for effect in group.effects():
                    found |= effect.pre | effect.neg
    return found


def _value(term: Term, index: dict[str, int], values: tuple[str, ...]) -> str:
    return values[index[term.name]] if isinstance(term, Variable) else term.name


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
    condition = builder.inline(goal, neg)
    if condition is None:
        raise UnsolvableError("the goal contradicts itself", file=task.source)
    return condition


def ground(domain: Domain, problem: Problem, deadline: float | None = None,
           clock: Callable[[], float] = time.perf_counter,
           memory_mb: float | None = None) -> Task:
    """Normalize and ground a parsed task; raises UnsolvableError if the goal is unreachable.

    ``deadline`` (a reading of ``clock``: the wall clock by default, or
    :func:`time.process_time`) stops the fixpoint and the instantiation of the operators with
    GroundingTimeout; ``memory_mb`` of resident memory stops them with MemoryError.
    """
    started = time.perf_counter()
    normal, _compiled = _with_goal_action(normalize(domain, problem))
    normalized = time.perf_counter()
    reach = prune_derived(normal, explore(normal, build_rules(normal), deadline, clock, memory_mb))
    explored = time.perf_counter()
    builder = _Builder(normal, reach, deadline, clock, memory_mb)
    axioms = builder.axioms()
    derived = builder.mask_of(normal.strata)
    if axioms:
        auxiliary = builder.mask_of(p for p in normal.strata if p.startswith(AUXILIARY))
        builder.inliner = Inliner(axioms, auxiliary, derived)
    operators = builder.operators()
    goal, goal_neg = _goal_masks(normal, builder)
    init = 0
    for fact in normal.init:
        init |= builder.bit.get(fact, 0)
    if axioms:
        axioms = needed_axioms(axioms, _condition_facts(operators) | goal | goal_neg)
    evaluator = None
    if axioms:
        evaluator = AxiomEvaluator(axioms, derived)
        operators = [replace(op, axioms=evaluator) for op in operators]
        init = evaluator.close(init)
    finished = time.perf_counter()
    task = Task(
        builder.facts, tuple(operators), init, goal, goal_neg, metric=normal.metric,
        axioms=evaluator,
    )
    stats: dict[str, float | int] = {
        "facts": len(builder.facts),
        "operators": len(operators),
        "axioms": len(axioms),
        "conditional_effects": task.conditional_effect_count(),
        "normalize_seconds": round(normalized - started, 4),
        "reachability_seconds": round(explored - normalized, 4),
        "instantiate_seconds": round(finished - explored, 4),
        "ground_seconds": round(finished - started, 4),
    }
    return replace(task, stats=stats)
