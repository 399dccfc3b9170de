"""Normalization pass: a parsed task becomes conjunctive schemas with flat effects.

Types become static unary facts (``type:link``, with the whole hierarchy; an ``either`` type
gets its own), conditions become disjunctions of literal conjunctions
(:mod:`artiplan.grounding.conditions`: ``imply`` and negations pushed to literals, small
universal conditions expanded over the objects, existential variables as extra (hidden)
parameters, disjunctions split into operator copies, auxiliary derived predicates where
that would blow up), ``forall``/``when`` effects are flattened into :class:`NormalEffect`
rules with their own quantified variables, and ``:derived`` rules become
:class:`NormalAxiom` rules, each derived predicate with its stratum. Equality stays as
binding constraints that the grounding pass checks.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field

from artiplan.errors import UnsupportedError
from artiplan.grounding.conditions import (
    ConditionNormalizer,
    Conjunction,
    NormalAxiom,
    conjunction,
    type_predicate,
)
from artiplan.pddl.derived import stratify
from artiplan.pddl.substitution import substitute_effect
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Atom,
    Domain,
    Effect,
    ForAllEffect,
    Formula,
    Increase,
    Literal,
    Problem,
    TypedName,
    TypeRef,
    When,
)
from artiplan.pddl.typesets import objects_by_type

__all__ = ["Conjunction", "NormalAction", "NormalAxiom", "NormalEffect", "NormalTask"]


@dataclass(frozen=True, slots=True)
class NormalEffect:
    """A flat effect rule: for every binding of ``variables`` where ``condition`` holds."""

    variables: tuple[str, ...]
    condition: Conjunction
    adds: tuple[Atom, ...]
    deletes: tuple[Atom, ...]


@dataclass(frozen=True, slots=True)
class NormalAction:
    """A conjunctive schema; ``hidden`` are existential variables not printed in plans.

    ``costs`` are the schema's ``(increase (total-cost) …)`` amounts; a fluent amount's
    value is required by the precondition (``@value:f`` atoms), as Fast Downward requires
    it to be defined.
    """

    name: str
    parameters: tuple[str, ...]
    hidden: tuple[str, ...]
    precondition: Conjunction
    effects: tuple[NormalEffect, ...]
    costs: tuple[Increase, ...] = ()


@dataclass(frozen=True, slots=True)
class NormalTask:
    """The normalized task: objects, static type facts folded into ``init``, schemas, goal.

    ``axioms`` are the rules of the derived predicates (the domain's and the auxiliary
    ones), ``strata`` each derived predicate's stratum; ``values`` the initial numeric
    values; ``metric`` whether the problem minimises total-cost.
    """

    objects: tuple[str, ...]
    init: frozenset[tuple[str, ...]]
    actions: tuple[NormalAction, ...]
    goal: tuple[Conjunction, ...]
    fluent_predicates: frozenset[str]
    source: str
    axioms: tuple[NormalAxiom, ...] = ()
    strata: Mapping[str, int] = field(default_factory=dict)
    values: Mapping[tuple[str, ...], int] = field(default_factory=dict)
    metric: bool = False


def value_predicate(function: str) -> str:
    """The static predicate saying a numeric fluent has an initial value."""
    return f"@value:{function}"


# --- effects ---------------------------------------------------------------------------

_FlatEffect = tuple[tuple[TypedName, ...], tuple[Formula, ...], Literal]


def _flatten_effect(
    norm: ConditionNormalizer,
    effect: Effect,
    variables: tuple[TypedName, ...],
    condition: tuple[Formula, ...],
) -> Iterator[_FlatEffect]:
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


def _normal_effects(
    norm: ConditionNormalizer, effect: Effect, types: Mapping[str, TypeRef]
) -> tuple[NormalEffect, ...]:
    """Flat effect rules, literals sharing variables and condition grouped in one rule."""
    groups: dict[tuple[tuple[str, ...], Conjunction], tuple[list[Atom], list[Atom]]] = {}
    for variables, condition, literal in _flatten_effect(norm, effect, (), ()):
        scope = {**types, **{v.name: v.type for v in variables}}
        for extra, lits in norm.dnf(And(condition), True, scope):
            conj = conjunction(variables + extra, lits)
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


def _strata(axioms: Sequence[NormalAxiom], source: str) -> dict[str, int]:
    """Each derived predicate's stratum; UnsupportedError if compiling made a negative cycle."""
    derived = {a.predicate for a in axioms}
    deps: dict[str, set[tuple[str, bool]]] = {name: set() for name in derived}
    for axiom in axioms:
        deps[axiom.predicate].update(
            (a.predicate, True) for a in axiom.condition.atoms if a.predicate in derived
        )
        deps[axiom.predicate].update(
            (a.predicate, False) for a in axiom.condition.negated if a.predicate in derived
        )
    found = stratify(deps)
    if isinstance(found, list):
        raise UnsupportedError(
            "derived predicates that recurse through a universal condition are not supported "
            f"(as in Fast Downward): {' -> '.join(found)}",
            file=source,
        )
    return found


def _cost_atoms(action_costs: Sequence[Increase]) -> tuple[Atom, ...]:
    """``@value:f(args)`` for every fluent cost: the operator exists only where it is defined."""
    return tuple(
        Atom(value_predicate(c.amount.name), c.amount.args)
        for c in action_costs
        if not isinstance(c.amount, int)
    )


def _conjunctions(
    norm: ConditionNormalizer,
    parameters: tuple[TypedName, ...],
    condition: Formula,
    extra_atoms: tuple[Atom, ...] = (),
) -> Iterator[tuple[tuple[str, ...], Conjunction]]:
    """(hidden variables, conjunction) per satisfiable disjunct of a schema's condition."""
    types = {p.name: p.type for p in parameters}
    for extra, lits in norm.dnf(condition, True, types):
        conj = conjunction(parameters + extra, lits + extra_atoms)
        if conj is not None:
            yield tuple(v.name for v in extra), conj


def _normal_actions(domain: Domain, norm: ConditionNormalizer) -> list[NormalAction]:
    actions: list[NormalAction] = []
    for action in domain.actions:
        names = tuple(p.name for p in action.parameters)
        effects = _normal_effects(norm, action.effect, {p.name: p.type for p in action.parameters})
        for hidden, conj in _conjunctions(
            norm, action.parameters, action.precondition, _cost_atoms(action.costs)
        ):
            actions.append(NormalAction(action.name, names, hidden, conj, effects, action.costs))
    return actions


def _normal_axioms(domain: Domain, norm: ConditionNormalizer) -> list[NormalAxiom]:
    axioms: list[NormalAxiom] = []
    for rule in domain.derived:
        names = tuple(p.name for p in rule.parameters)
        for hidden, conj in _conjunctions(norm, rule.parameters, rule.condition):
            axioms.append(NormalAxiom(rule.name, names, hidden, conj))
    return axioms


def normalize(domain: Domain, problem: Problem) -> NormalTask:
    """Normalize a parsed domain and problem into a :class:`NormalTask`."""
    objects = objects_by_type(domain, problem)
    norm = ConditionNormalizer(objects, domain.source)
    actions = _normal_actions(domain, norm)
    axioms = _normal_axioms(domain, norm)
    norm.source = problem.source
    goal = tuple(
        conj
        for extra, lits in norm.dnf(problem.goal, True, {})
        if (conj := conjunction(extra, lits)) is not None
    )
    axioms += norm.axioms
    init = {(a.predicate, *(str(t) for t in a.args)) for a in problem.init}
    for type_name, objs in objects.items():
        init.update((type_predicate(type_name), o) for o in objs)
    values = {(v.name, *v.args): v.value for v in problem.values}
    init.update((value_predicate(key[0]), *key[1:]) for key in values)
    effect_predicates = {
        a.predicate for act in actions for e in act.effects for a in (*e.adds, *e.deletes)
    }
    derived = {a.predicate for a in axioms} | domain.derived_predicates
    return NormalTask(
        objects=objects.get(OBJECT, ()),
        init=frozenset(init),
        actions=tuple(actions),
        goal=goal,
        fluent_predicates=frozenset(effect_predicates | derived),
        source=problem.source,
        axioms=tuple(axioms),
        strata=_strata(axioms, domain.source) if axioms else {},
        values=values,
        metric=problem.metric is not None,
    )

