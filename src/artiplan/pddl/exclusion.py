"""Forbidding ground actions in a task (docs/tutorials/robot-loop.md, reach-aware replanning).

The robot loop learns that some ground manipulations cannot be done where the object lies
(no arm pair reaches their grasp points, or the motion would bring the chain into contact
with itself) and must plan around them. :func:`exclude` writes that into the task, for any
domain: each action schema with an excluded ground action gains the precondition
``(not (excluded-NAME ?p1 … ?pk))`` over all its parameters, the predicate is declared
with the action's parameter types, and the problem lists the excluded ground actions as
its static facts. Nothing else changes, so a plan of the new task is a plan of the old one
that uses none of the excluded actions; with nothing excluded the task is returned as it
is, and the PDDL written for it stays byte-identical.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import replace

from artiplan.errors import InputError
from artiplan.pddl.syntax import (
    Action,
    And,
    Atom,
    Constant,
    DerivedPredicate,
    Domain,
    Formula,
    Not,
    Predicate,
    Problem,
    Variable,
)

#: A ground action: the schema's name and its arguments (object names), as in a plan.
GroundAction = tuple[str, tuple[str, ...]]

PREFIX = "excluded-"


def exclusion_predicate(domain: Domain, action: str) -> str:
    """The name of the predicate that lists ``action``'s excluded ground actions: ``excluded-``
    and the action's name, with ``-`` appended until no declared predicate has that name."""
    return _fresh(domain, PREFIX + action)


def exclude(
    domain: Domain, problem: Problem, actions: Collection[GroundAction]
) -> tuple[Domain, Problem]:
    """``domain`` and ``problem`` with ``actions`` forbidden (see the module docstring).

    An action name the domain does not have, or arguments of the wrong number, is an
    :class:`InputError`.
    """
    if not actions:
        return domain, problem
    by_name: dict[str, list[tuple[str, ...]]] = {}
    for name, args in actions:
        _check(domain, name, args)
        by_name.setdefault(name, []).append(tuple(args))
    predicates = {name: exclusion_predicate(domain, name) for name in by_name}
    new_actions = tuple(
        _guarded(a, predicates[a.name]) if a.name in predicates else a for a in domain.actions
    )
    declarations = tuple(
        Predicate(predicates[a.name], a.parameters) for a in domain.actions if a.name in predicates
    )
    new_domain = replace(
        domain,
        requirements=domain.requirements | {":negative-preconditions"},
        predicates=(*domain.predicates, *declarations),
        actions=new_actions,
    )
    facts = tuple(
        Atom(predicates[name], tuple(Constant(a) for a in args))
        for name in sorted(by_name)
        for args in sorted(set(by_name[name]))
    )
    return new_domain, replace(problem, init=(*problem.init, *facts))


def _guarded(action: Action, predicate: str) -> Action:
    """``action`` with ``(not (predicate ?p1 … ?pk))`` added to its precondition."""
    return _with(action, [Not(Atom(predicate, tuple(Variable(p.name) for p in action.parameters)))])


#: A ground action refused in one state: the action, and the fluents of that state.
ScopedAction = tuple[GroundAction, frozenset[tuple[str, ...]]]


def exclude_in_states(
    domain: Domain, problem: Problem, scoped: Collection[ScopedAction]
) -> tuple[Domain, Problem]:
    """``domain`` and ``problem`` with each ground action forbidden only in the state it
    was refused in (docs/tutorials/robot-loop.md). The k-th refusal of action NAME is a static fact
    ``(excluded-NAME-k c1 … ck)`` of the problem and a ``:derived`` rule
    ``(refused-NAME ?p1 … ?pk) ← (and (excluded-NAME-k ?p1 … ?pk) f1 … fm)`` over the
    fluents ``f1 … fm`` of its state; the action gains ``(not (refused-NAME ?p1 … ?pk))``.
    The same action stays open wherever a fluent has changed. The static fact binds
    every parameter, so a validator or grounder joins on it first; the objects the rules
    name move from the problem's objects to the domain's constants (a domain may name
    only those)."""
    if not scoped:
        return domain, problem
    by_name: dict[str, list[tuple[tuple[str, ...], frozenset[tuple[str, ...]]]]] = {}
    for (name, args), fluents in scoped:
        _check(domain, name, args)
        by_name.setdefault(name, []).append((tuple(args), fluents))
    actions, declarations, derived, facts = [], [], [], []
    for action in domain.actions:
        if action.name not in by_name:
            actions.append(action)
            continue
        head = _fresh(domain, "refused-" + action.name)
        params = tuple(Variable(p.name) for p in action.parameters)
        actions.append(_with(action, [Not(Atom(head, params))]))
        declarations.append(Predicate(head, action.parameters))
        for k, (args, fluents) in enumerate(by_name[action.name], start=1):
            marker = _fresh(domain, f"{PREFIX}{action.name}-{k}")
            declarations.append(Predicate(marker, action.parameters))
            state = [Atom(f[0], tuple(Constant(t) for t in f[1:])) for f in sorted(fluents)]
            body = And((Atom(marker, params), *state))
            derived.append(DerivedPredicate(head, action.parameters, body))
            facts.append(Atom(marker, tuple(Constant(a) for a in args)))
    named = {x for _, fluents in scoped for f in fluents for x in f[1:]}
    known = {c.name for c in domain.constants}
    moved = tuple(o for o in problem.objects if o.name in named and o.name not in known)
    new_domain = replace(
        domain,
        requirements=domain.requirements | {":negative-preconditions", ":derived-predicates"},
        predicates=(*domain.predicates, *declarations),
        derived=(*domain.derived, *derived),
        actions=tuple(actions),
        constants=(*domain.constants, *moved),
    )
    objects = tuple(o for o in problem.objects if o not in moved)
    return new_domain, replace(problem, objects=objects, init=(*problem.init, *facts))


def _check(domain: Domain, name: str, args: tuple[str, ...]) -> None:
    """An action the domain has, with as many arguments as it takes (else InputError)."""
    schema = domain.action(name)
    if schema is None:
        raise InputError(f"cannot exclude ({name} …): the domain has no action {name!r}")
    if len(args) != len(schema.parameters):
        raise InputError(
            f"cannot exclude ({name} {' '.join(args)}): {name} takes "
            f"{len(schema.parameters)} arguments"
        )


def _fresh(domain: Domain, name: str) -> str:
    declared = {p.name for p in domain.predicates} | domain.derived_predicates
    while name in declared:
        name += "-"
    return name


def _with(action: Action, guards: list[Formula]) -> Action:
    parts = action.precondition.parts if isinstance(action.precondition, And) else (
        action.precondition,
    )
    return replace(action, precondition=And((*parts, *guards)))
