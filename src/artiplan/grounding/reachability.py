"""Relaxed reachability: a Datalog-style fixpoint over the normalized schemas.

Every schema is a rule ``body atoms → binding``; every effect is a rule whose body is a
projection of the schema's bindings onto the effect's OWN variables (a virtual atom) plus
its condition atoms. Facts are processed one at a time from a queue; a new fact triggers
the rules with a matching body atom, and the rest of the body is joined through
per-predicate argument indexes against the facts processed so far, so that each binding
is found exactly once and no Cartesian product of parameter domains is ever built.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

from artiplan.grounding.normalize import Conjunction, NormalAction, NormalTask
from artiplan.pddl.syntax import Atom, Term, Variable
from artiplan.usage import current_memory_mb

Fact = tuple[str, ...]
# An argument of a rule atom: (True, variable index) or (False, object name).
_Arg = tuple[bool, int | str]


@dataclass(slots=True)
class _Step:
    """Match one body atom; then check the filters whose variables are now all bound.

    ``key`` are the argument positions already fixed when the step runs (constants and
    variables bound by earlier steps): the candidates are looked up by all of them at once
    in an index of that pattern, so a join never scans facts that differ in a bound
    argument. ``free`` are the (position, variable) pairs the step binds.
    """

    predicate: str
    args: tuple[_Arg, ...]
    filters: tuple[tuple[str, tuple[_Arg, ...]], ...] = ()
    key: tuple[int, ...] = ()
    free: tuple[tuple[int, int], ...] = ()


@dataclass(slots=True)
class Rule:
    """A body (atoms over numbered variables) and what a binding of it produces."""

    kind: str  # "action", "effect" or "axiom" (then ``action`` is the axiom's index)
    action: int
    effect: int
    variables: tuple[str, ...]
    body: tuple[tuple[str, tuple[_Arg, ...]], ...]
    filters: tuple[tuple[str, tuple[_Arg, ...]], ...]
    plans: list[list[_Step]] = field(default_factory=list)


def _arg(term: Term, index: dict[str, int]) -> _Arg:
    return (True, index[term.name]) if isinstance(term, Variable) else (False, term.name)


def _filters(
    cond: Conjunction, index: dict[str, int], static: frozenset[str]
) -> list[tuple[str, tuple[_Arg, ...]]]:
    """Equality, inequality and static negated atoms, checked as soon as they are bound."""
    result: list[tuple[str, tuple[_Arg, ...]]] = []
    for left, right in cond.equal:
        result.append(("=", (_arg(left, index), _arg(right, index))))
    for left, right in cond.distinct:
        result.append(("!=", (_arg(left, index), _arg(right, index))))
    for atom in cond.negated:
        if atom.predicate in static:
            result.append(("!" + atom.predicate, tuple(_arg(t, index) for t in atom.args)))
    return result


def _vars_of(args: Sequence[_Arg]) -> set[int]:
    return {int(v) for is_var, v in args if is_var}


def _plan(rule: Rule, trigger: int) -> list[_Step]:
    """Join order when body atom ``trigger`` is the new fact: most-bound atom first."""
    rest = [i for i in range(len(rule.body)) if i != trigger]
    order = [trigger, *_greedy_order(rule, rest, _vars_of(rule.body[trigger][1]))]
    return _steps(rule, order, set())


def _greedy_order(rule: Rule, remaining: list[int], bound: set[int]) -> list[int]:
    """Body atoms ``remaining`` in join order, ``bound`` known before: most-bound first."""
    remaining, bound, order = list(remaining), set(bound), []
    while remaining:
        best = max(
            remaining,
            key=lambda i: (
                sum(1 for is_var, v in rule.body[i][1] if not is_var or int(v) in bound),
                -len(_vars_of(rule.body[i][1]) - bound),
                not rule.body[i][0].startswith("type:"),
            ),
        )
        remaining.remove(best)
        order.append(best)
        bound |= _vars_of(rule.body[best][1])
    return order


def _steps(rule: Rule, order: list[int], bound: set[int]) -> list[_Step]:
    """The steps joining ``rule``'s body atoms in ``order``, ``bound`` fixed beforehand."""
    steps: list[_Step] = []
    pending = list(rule.filters)
    for i in order:
        pred, args = rule.body[i]
        key = tuple(p for p, (is_var, v) in enumerate(args) if not is_var or int(v) in bound)
        free = tuple((p, int(v)) for p, (is_var, v) in enumerate(args) if p not in key)
        bound |= _vars_of(args)
        ready = tuple(f for f in pending if _vars_of(f[1]) <= bound)
        pending = [f for f in pending if f not in ready]
        steps.append(_Step(pred, args, ready, key, free))
    if pending:  # variables never bound by an atom: cannot happen (types bind them all)
        steps[-1].filters = steps[-1].filters + tuple(pending)
    return steps


def _condition_rule(
    kind: str, number: int, names: tuple[str, ...], condition: Conjunction, static: frozenset[str]
) -> Rule:
    """The rule of a schema's precondition or an axiom's condition over ``names``."""
    index = {n: i for i, n in enumerate(names)}
    body = tuple((a.predicate, tuple(_arg(t, index) for t in a.args)) for a in condition.atoms)
    return Rule(kind, number, -1, names, body, tuple(_filters(condition, index, static)))


def build_rules(task: NormalTask) -> list[Rule]:
    """One rule per schema, one per schema effect and one per axiom."""
    static = frozenset(
        p for p in {a[0] for a in task.init} if p not in task.fluent_predicates
    )
    rules: list[Rule] = []
    for ai, action in enumerate(task.actions):
        rules.append(
            _condition_rule("action", ai, action.parameters + action.hidden, action.precondition,
                            static)
        )
        for ei, effect in enumerate(action.effects):
            used = effect_key_variables(action, ei)
            all_vars = used + effect.variables
            eindex = {n: i for i, n in enumerate(all_vars)}
            virtual = (virtual_predicate(ai, ei), tuple((True, i) for i in range(len(used))))
            ebody = (
                virtual,
                *(
                    (a.predicate, tuple(_arg(t, eindex) for t in a.args))
                    for a in effect.condition.atoms
                ),
            )
            rules.append(
                Rule(
                    "effect", ai, ei, all_vars, ebody,
                    tuple(_filters(effect.condition, eindex, static)),
                )
            )
    for xi, axiom in enumerate(task.axioms):
        rules.append(
            _condition_rule("axiom", xi, axiom.parameters + axiom.hidden, axiom.condition, static)
        )
    for rule in rules:
        rule.plans = [_plan(rule, i) for i in range(len(rule.body))]
    return rules


def virtual_predicate(action: int, effect: int) -> str:
    """Name of the projection of schema ``action``'s bindings onto effect ``effect``."""
    return f"@a{action}e{effect}"


def effect_key_variables(action: NormalAction, effect_index: int) -> tuple[str, ...]:
    """The schema parameters an effect mentions: its memoisation key."""
    effect = action.effects[effect_index]
    mentioned = effect.condition.variables()
    for atom in (*effect.adds, *effect.deletes):
        mentioned.update(t.name for t in atom.args if isinstance(t, Variable))
    return tuple(n for n in action.parameters + action.hidden if n in mentioned)


class GroundingTimeout(Exception):
    """The fixpoint passed its deadline (the caller reports a TIMEOUT status)."""


Derive = Callable[[int, tuple[str, ...]], list[tuple[str, ...]]]


@dataclass(slots=True)
class Reachability:
    """Result of the fixpoint: reached facts and the bindings of every rule.

    The axioms in ``lazy`` (those whose head no condition reads positively, so that they
    cannot make anything else reachable) are left out of the fixpoint: ``derive(axiom,
    head arguments)`` enumerates, over the reached facts, the bindings deriving one head,
    for the heads an operator reads (:mod:`artiplan.grounding.relevance`).
    """

    facts: set[Fact]
    action_bindings: list[list[tuple[str, ...]]]
    effect_bindings: dict[tuple[int, int], dict[tuple[str, ...], list[tuple[str, ...]]]]
    axiom_bindings: list[list[tuple[str, ...]]] = field(default_factory=list)
    lazy: frozenset[int] = frozenset()
    derive: Derive | None = None


def lazy_axioms(task: NormalTask) -> frozenset[int]:
    """Axioms whose head predicate occurs in no positive condition atom."""
    positive = {a.predicate for act in task.actions for a in act.precondition.atoms}
    positive |= {a.predicate for act in task.actions for e in act.effects
                 for a in e.condition.atoms}
    positive |= {a.predicate for ax in task.axioms for a in ax.condition.atoms}
    positive |= {a.predicate for conj in task.goal for a in conj.atoms}
    return frozenset(i for i, ax in enumerate(task.axioms) if ax.predicate not in positive)


def query_plan(rule: Rule, bound: int) -> list[_Step]:
    """Join order for the whole body when variables ``0 .. bound-1`` are given."""
    order = _greedy_order(rule, list(range(len(rule.body))), set(range(bound)))
    return _steps(rule, order, set(range(bound)))


def _check(kind: str, values: list[str], facts: set[Fact]) -> bool:
    if kind == "=":
        return values[0] == values[1]
    if kind == "!=":
        return values[0] != values[1]
    return (kind[1:], *values) not in facts


class _Explorer:
    """The fixpoint's state: processed facts, their indexes, and the bindings found."""

    def __init__(self, task: NormalTask, rules: list[Rule]) -> None:
        self.task = task
        self.lazy = lazy_axioms(task)
        self.queries: dict[int, tuple[Rule, list[_Step]]] = {}
        for rule in rules:
            if rule.kind == "axiom" and rule.action in self.lazy:
                arity = len(task.axioms[rule.action].parameters)
                self.queries[rule.action] = (rule, query_plan(rule, arity))
        rules = [r for r in rules if not (r.kind == "axiom" and r.action in self.lazy)]
        self.init = set(task.init)
        self.reached: set[Fact] = set(self.init)
        self.queue: deque[Fact] = deque(sorted(self.init))
        # Per predicate, the argument positions some join step looks facts up by; per
        # (predicate, positions), the processed facts by their values there.
        self.patterns: dict[str, set[tuple[int, ...]]] = {}
        self.index: dict[tuple[str, tuple[int, ...]], dict[tuple[str, ...], list[Fact]]] = {}
        self.by_pred: dict[str, list[Fact]] = {}
        self.action_bindings: list[list[tuple[str, ...]]] = [[] for _ in task.actions]
        self.axiom_bindings: list[list[tuple[str, ...]]] = [[] for _ in task.axioms]
        self.effect_bindings: dict[
            tuple[int, int], dict[tuple[str, ...], list[tuple[str, ...]]]
        ] = {}
        self.keys = {
            (ai, ei): effect_key_variables(a, ei)
            for ai, a in enumerate(task.actions)
            for ei in range(len(a.effects))
        }
        self.triggers: dict[str, list[tuple[Rule, int]]] = {}
        # One join can enumerate millions of bindings (a forall over many objects), so the
        # deadline is also checked as the joins work, not only between facts.
        self.deadline: float | None = None
        self.clock: Callable[[], float] = time.perf_counter
        self.memory_mb: float | None = None
        self.work = 0
        for rule in rules:
            for i, (pred, _) in enumerate(rule.body):
                self.triggers.setdefault(pred, []).append((rule, i))
            for plan in rule.plans:
                for step in plan[1:]:
                    self.register(step)
        for _, plan in self.queries.values():
            for step in plan:
                self.register(step)

    def derive(self, axiom: int, head: tuple[str, ...]) -> list[tuple[str, ...]]:
        """The bindings of lazy axiom ``axiom`` deriving the head with arguments ``head``."""
        rule, steps = self.queries[axiom]
        binding: list[str | None] = [*head, *([None] * (len(rule.variables) - len(head)))]
        if not steps:
            return [tuple(head)] if self.passes(rule.filters, binding) else []
        return [tuple(str(b) for b in binding) for _ in self.join(steps, 0, binding)]

    def register(self, step: _Step) -> None:
        """Index facts of the step's predicate by its key positions from now on."""
        if step.key and step.key not in self.patterns.setdefault(step.predicate, set()):
            self.patterns[step.predicate].add(step.key)
            table = self.index.setdefault((step.predicate, step.key), {})
            for fact in self.by_pred.get(step.predicate, ()):
                table.setdefault(tuple(fact[p + 1] for p in step.key), []).append(fact)

    def add(self, fact: Fact) -> None:
        if fact not in self.reached:
            self.reached.add(fact)
            self.queue.append(fact)

    def join(self, steps: list[_Step], depth: int, binding: list[str | None]) -> Iterator[None]:
        """Extend ``binding`` over ``steps[depth:]``; yields once per complete binding."""
        if depth == len(steps):
            yield None
            return
        step = steps[depth]
        if step.key:
            args = step.args
            values = tuple(
                str(binding[int(args[p][1])]) if args[p][0] else str(args[p][1])
                for p in step.key
            )
            candidates = self.index[(step.predicate, step.key)].get(values, [])
        else:
            candidates = self.by_pred.get(step.predicate, [])
        free = step.free
        for fact in candidates:
            self.work += 1
            if not self.work & 0xFFF:
                self.check()
            assigned: list[int] = []
            ok = True
            for pos, var in free:
                current = binding[var]
                if current is None:
                    binding[var] = fact[pos + 1]
                    assigned.append(var)
                elif current != fact[pos + 1]:
                    ok = False
                    break
            if ok and step.filters:
                ok = self.passes(step.filters, binding)
            if ok:
                yield from self.join(steps, depth + 1, binding)
            for var in assigned:
                binding[var] = None

    def passes(
        self, filters: tuple[tuple[str, tuple[_Arg, ...]], ...], binding: list[str | None]
    ) -> bool:
        for kind, fargs in filters:
            values = [str(binding[int(v)]) if is_var else str(v) for is_var, v in fargs]
            if not _check(kind, values, self.init):
                return False
        return True

    def check(self) -> None:
        """GroundingTimeout past the deadline, MemoryError above the memory limit."""
        if self.deadline is not None and self.clock() > self.deadline:
            raise GroundingTimeout
        if self.memory_mb is not None and current_memory_mb() > self.memory_mb:
            raise MemoryError("memory limit reached while grounding")

    def run(self, rules: list[Rule], deadline: float | None = None,
            clock: Callable[[], float] = time.perf_counter,
            memory_mb: float | None = None) -> Reachability:
        self.deadline = deadline
        self.clock = clock
        self.memory_mb = memory_mb
        for rule in rules:
            # A rule without body atoms (no parameters, no positive precondition) fires once.
            lazy = rule.kind == "axiom" and rule.action in self.lazy
            if not rule.body and not lazy and self.passes(rule.filters, []):
                self.fire(rule, ())
        processed = 0
        while self.queue:
            processed += 1
            if not processed % 512:
                self.check()
            fact = self.queue.popleft()
            # The fact counts as processed before the join, so a rule using it twice works.
            self.by_pred.setdefault(fact[0], []).append(fact)
            for key in self.patterns.get(fact[0], ()):
                self.index[(fact[0], key)].setdefault(
                    tuple(fact[p + 1] for p in key), []
                ).append(fact)
            for rule, trigger in self.triggers.get(fact[0], ()):
                self.trigger(rule, trigger, fact)
        return Reachability(
            self.reached, self.action_bindings, self.effect_bindings, self.axiom_bindings,
            self.lazy, self.derive,
        )

    def trigger(self, rule: Rule, trigger: int, fact: Fact) -> None:
        steps = rule.plans[trigger]
        binding: list[str | None] = [None] * len(rule.variables)
        for (is_var, v), value in zip(steps[0].args, fact[1:], strict=True):
            if not is_var:
                if v != value:
                    return
            elif binding[int(v)] is None:
                binding[int(v)] = value
            elif binding[int(v)] != value:
                return
        if steps[0].filters and not self.passes(steps[0].filters, binding):
            return
        # A binding is found when its last-processed body fact is processed (every other
        # body fact is in the indexes by then); a fact matching several body atoms only
        # counts from the first of them.
        for _ in self.join(steps, 1, binding):
            values = tuple(str(b) for b in binding)
            if _is_first_trigger(rule, trigger, values, fact):
                self.fire(rule, values)

    def fire(self, rule: Rule, values: tuple[str, ...]) -> None:
        if rule.kind == "axiom":
            axiom = self.task.axioms[rule.action]
            self.axiom_bindings[rule.action].append(values)
            self.add((axiom.predicate, *values[: len(axiom.parameters)]))
            return
        action = self.task.actions[rule.action]
        if rule.kind == "action":
            self.action_bindings[rule.action].append(values)
            index = {n: i for i, n in enumerate(rule.variables)}
            for ei in range(len(action.effects)):
                key = self.keys[(rule.action, ei)]
                self.add((virtual_predicate(rule.action, ei), *(values[index[n]] for n in key)))
            return
        effect = action.effects[rule.effect]
        nkey = len(self.keys[(rule.action, rule.effect)])
        self.effect_bindings.setdefault((rule.action, rule.effect), {}).setdefault(
            values[:nkey], []
        ).append(values[nkey:])
        eindex = {n: i for i, n in enumerate(rule.variables)}
        for atom in effect.adds:
            self.add(_instantiate(atom, eindex, values))


def explore(task: NormalTask, rules: list[Rule], deadline: float | None = None,
            clock: Callable[[], float] = time.perf_counter,
            memory_mb: float | None = None) -> Reachability:
    """Run the fixpoint from the initial facts; GroundingTimeout past ``deadline`` (a
    reading of ``clock``), MemoryError above ``memory_mb`` of resident memory."""
    return _Explorer(task, rules).run(rules, deadline, clock, memory_mb)


def _ground_atom(args: tuple[_Arg, ...], pred: str, values: tuple[str, ...]) -> Fact:
    return (pred, *(values[int(v)] if is_var else str(v) for is_var, v in args))


def _is_first_trigger(rule: Rule, trigger: int, values: tuple[str, ...], fact: Fact) -> bool:
    """Count a binding once: only from the first body position its trigger fact matches."""
    for i in range(trigger):
        pred, args = rule.body[i]
        if pred == fact[0] and _ground_atom(args, pred, values) == fact:
            return False
    return True


def _instantiate(atom: Atom, index: dict[str, int], values: tuple[str, ...]) -> Fact:
    return (
        atom.predicate,
        *(values[index[t.name]] if isinstance(t, Variable) else t.name for t in atom.args),
    )
