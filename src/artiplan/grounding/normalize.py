"""Normalization pass: a parsed task becomes conjunctive schemas with flat effects.

Types become static unary facts (``type:link``, with the whole hierarchy), ``imply`` and
negations are pushed down to literals, universal preconditions are expanded over the
objects, existential variables become extra (hidden) parameters, disjunctions are split
into operator copies (DNF), and ``forall``/``when`` effects are flattened into
:class:`NormalEffect` rules with their own quantified variables. Equality stays as
binding constraints that the grounding pass checks.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

from artiplan.errors import UnsupportedError
from artiplan.pddl.substitution import substitute, substitute_effect
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Atom,
    Constant,
    Domain,
    Effect,
    Equals,
    Exists,
    ForAll,
    ForAllEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Problem,
    Term,
    TypedName,
    Variable,
    When,
)

#: DNF expansion beyond this many disjuncts is refused rather than exhausting memory.
MAX_DISJUNCTS = 4096


def type_predicate(type_name: str) -> str:
    """The static unary predicate for a type (``:`` cannot occur in PDDL names)."""
    return f"type:{type_name}"


@dataclass(frozen=True, slots=True)
class Conjunction:
    """A conjunction of literals: positive atoms, negated atoms, (in)equalities."""

    atoms: tuple[Atom, ...] = ()
    negated: tuple[Atom, ...] = ()
    equal: tuple[tuple[Term, Term], ...] = ()
    distinct: tuple[tuple[Term, Term], ...] = ()

    def variables(self) -> set[str]:
        """Every variable the conjunction mentions."""
        names: set[str] = set()
        for atom in (*self.atoms, *self.negated):
            names.update(t.name for t in atom.args if isinstance(t, Variable))
        for left, right in (*self.equal, *self.distinct):
            names.update(t.name for t in (left, right) if isinstance(t, Variable))
        return names


@dataclass(frozen=True, slots=True)
class NormalEffect:
    """A flat effect rule: for every binding of ``variables`` where ``condition`` holds."""

    variables: tuple[str, ...]
    condition: Conjunction
    adds: tuple[Atom, ...]
    deletes: tuple[Atom, ...]


@dataclass(frozen=True, slots=True)
class NormalAction:
    """A conjunctive schema; ``hidden`` are existential variables not printed in plans."""

    name: str
    parameters: tuple[str, ...]
    hidden: tuple[str, ...]
    precondition: Conjunction
    effects: tuple[NormalEffect, ...]


@dataclass(frozen=True, slots=True)
class NormalTask:
    """The normalized task: objects, static type facts folded into ``init``, schemas, goal."""

    objects: tuple[str, ...]
    init: frozenset[tuple[str, ...]]
    actions: tuple[NormalAction, ...]
    goal: tuple[Conjunction, ...]
    fluent_predicates: frozenset[str]
    source: str


# --- formulas --------------------------------------------------------------------------

_Disjunct = tuple[tuple[TypedName, ...], tuple[Formula, ...]]


class _Normalizer:
    def __init__(self, objects_by_type: Mapping[str, tuple[str, ...]], source: str) -> None:
        self.objects_by_type = objects_by_type
        self.source = source
        self.fresh = itertools.count()

    def rename(self, names: Sequence[TypedName]) -> tuple[tuple[TypedName, ...], dict[str, Term]]:
        """Fresh names for quantified variables, so they never clash with parameters."""
        renamed = tuple(TypedName(f"{n.name}#{next(self.fresh)}", n.type, n.line) for n in names)
        return renamed, {o.name: Variable(r.name) for o, r in zip(names, renamed, strict=True)}

    def objects_of(self, type_name: str, line: int) -> tuple[str, ...]:
        if type_name not in self.objects_by_type:
            raise UnsupportedError(f"unknown type {type_name!r}", file=self.source, line=line)
        return self.objects_by_type[type_name]

    def dnf(self, formula: Formula, positive: bool) -> list[_Disjunct]:
        """DNF of ``formula`` (negated when not ``positive``): (new variables, literals)."""
        if isinstance(formula, Atom | Equals):
            return [((), (formula if positive else Not(formula, formula.line),))]
        if isinstance(formula, Not):
            return self.dnf(formula.arg, not positive)
        if isinstance(formula, Imply):
            as_or = Or((Not(formula.antecedent), formula.consequent), formula.line)
            return self.dnf(as_or, positive)
        if isinstance(formula, And | Or):
            conjunctive = isinstance(formula, And) == positive
            parts = [self.dnf(p, positive) for p in formula.parts]
            if not conjunctive:
                return [d for part in parts for d in part]
            result: list[_Disjunct] = [((), ())]
            for part in parts:
                result = [(v1 + v2, l1 + l2) for v1, l1 in result for v2, l2 in part]
                if len(result) > MAX_DISJUNCTS:
                    raise UnsupportedError(
                        "condition too large in disjunctive normal form",
                        file=self.source,
                        line=formula.line,
                    )
            return result
        if isinstance(formula, Exists | ForAll):
            existential = isinstance(formula, Exists) == positive
            if existential:
                renamed, mapping = self.rename(formula.variables)
                return [(renamed + v, lits) for v, lits in self.dnf(
                    substitute(formula.body, mapping), positive)]
            # Universal: expand over the finite set of objects of each type.
            domains = [self.objects_of(v.type, formula.line) for v in formula.variables]
            instances = [
                substitute(
                    formula.body,
                    {v.name: Constant(o) for v, o in zip(formula.variables, combo, strict=True)},
                )
                for combo in itertools.product(*domains)
            ]
            return self.dnf(And(tuple(instances), formula.line), positive)
        raise UnsupportedError(f"unsupported formula {formula!r}", file=self.source)


def _conjunction(
    variables: Sequence[TypedName], literals: Sequence[Formula]
) -> Conjunction | None:
    """Literals (plus type atoms for ``variables``) as a Conjunction; None if trivially false."""
    atoms: list[Atom] = [Atom(type_predicate(v.type), (Variable(v.name),)) for v in variables]
    negated: list[Atom] = []
    equal: list[tuple[Term, Term]] = []
    distinct: list[tuple[Term, Term]] = []
    for lit in literals:
        positive = not isinstance(lit, Not)
        inner = lit.arg if isinstance(lit, Not) else lit
        if isinstance(inner, Equals):
            pair = (inner.left, inner.right)
            if isinstance(inner.left, Constant) and isinstance(inner.right, Constant):
                if (inner.left == inner.right) != positive:
                    return None
                continue
            (equal if positive else distinct).append(pair)
        elif isinstance(inner, Atom):
            (atoms if positive else negated).append(inner)
    if set(atoms) & set(negated):
        return None
    return Conjunction(
        tuple(dict.fromkeys(atoms)), tuple(dict.fromkeys(negated)), tuple(equal), tuple(distinct)
    )


# --- effects ---------------------------------------------------------------------------


def _flatten_effect(
    norm: _Normalizer,
    effect: Effect,
    variables: tuple[TypedName, ...],
    condition: tuple[Formula, ...],
) -> Iterator[tuple[tuple[TypedName, ...], tuple[Formula, ...], Literal]]:
    if isinstance(effect, Literal):
        yield variables, condition, effect
    elif isinstance(effect, AndEffect):
        for part in effect.parts:
            yield from _flatten_effect(norm, part, variables, condition)
    elif isinstance(effect, ForAllEffect):
        renamed, mapping = norm.rename(effect.variables)
        body = substitute_effect(effect.body, mapping)
        yield from _flatten_effect(norm, body, variables + renamed, condition)
    elif isinstance(effect, When):
        yield from _flatten_effect(norm, effect.effect, variables, (*condition, effect.condition))
    else:  # pragma: no cover - the syntax tree has no other effect kinds
        raise UnsupportedError(f"unsupported effect {effect!r}", file=norm.source)


def _normal_effects(norm: _Normalizer, effect: Effect) -> tuple[NormalEffect, ...]:
    """Flat effect rules, literals sharing variables and condition grouped in one rule."""
    groups: dict[tuple[tuple[str, ...], Conjunction], tuple[list[Atom], list[Atom]]] = {}
    for variables, condition, literal in _flatten_effect(norm, effect, (), ()):
        for extra, lits in norm.dnf(And(condition), True):
            conj = _conjunction(variables + extra, lits)
            if conj is None:
                continue
            key = (tuple(v.name for v in variables + extra), conj)
            adds, deletes = groups.setdefault(key, ([], []))
            (deletes if literal.negated else adds).append(literal.atom)
    return tuple(
        NormalEffect(names, conj, tuple(dict.fromkeys(adds)), tuple(dict.fromkeys(dels)))
        for (names, conj), (adds, dels) in groups.items()
    )


# --- the pass --------------------------------------------------------------------------


def _objects_by_type(domain: Domain, problem: Problem) -> dict[str, tuple[str, ...]]:
    parents = domain.type_parents()
    members: dict[str, list[str]] = {t: [] for t in parents}
    for obj in (*domain.constants, *problem.objects):
        kind, seen = obj.type, set()
        while kind not in seen:
            seen.add(kind)
            members.setdefault(kind, [])
            if obj.name not in members[kind]:
                members[kind].append(obj.name)
            kind = parents.get(kind, OBJECT)
    members.setdefault(OBJECT, [])
    return {t: tuple(objs) for t, objs in members.items()}


def _fluent_predicates(domain: Domain, actions: Sequence[NormalAction]) -> frozenset[str]:
    names = {a.predicate for act in actions for e in act.effects for a in (*e.adds, *e.deletes)}
    return frozenset(names)


def normalize(domain: Domain, problem: Problem) -> NormalTask:
    """Normalize a parsed domain and problem into a :class:`NormalTask`."""
    objects_by_type = _objects_by_type(domain, problem)
    norm = _Normalizer(objects_by_type, domain.source)
    actions: list[NormalAction] = []
    for action in domain.actions:
        effects = _normal_effects(norm, action.effect)
        for extra, lits in norm.dnf(action.precondition, True):
            conj = _conjunction(action.parameters + extra, lits)
            if conj is None:
                continue
            actions.append(
                NormalAction(
                    action.name,
                    tuple(p.name for p in action.parameters),
                    tuple(v.name for v in extra),
                    conj,
                    effects,
                )
            )
    init = {(a.predicate, *(str(t) for t in a.args)) for a in problem.init}
    for type_name, objs in objects_by_type.items():
        init.update((type_predicate(type_name), o) for o in objs)
    goal_norm = _Normalizer(objects_by_type, problem.source)
    goal = tuple(
        conj
        for extra, lits in goal_norm.dnf(problem.goal, True)
        if (conj := _conjunction(extra, lits)) is not None
    )
    return NormalTask(
        objects=objects_by_type.get(OBJECT, ()),
        init=frozenset(init),
        actions=tuple(actions),
        goal=goal,
        fluent_predicates=_fluent_predicates(domain, actions),
        source=problem.source,
    )
