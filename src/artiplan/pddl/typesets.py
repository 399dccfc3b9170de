"""The objects of each type, with subtypes and ``either`` unions: what a typed variable ranges over.

An object belongs to its declared type (both members of an ``(either a b)`` declaration)
and all their ancestors; an ``(either a b)`` parameter or quantified variable ranges over
the objects of ``a`` and of ``b``. Domain constants come first, then the problem's objects
(VAL's order); a name declared in both files is one object.
"""

from __future__ import annotations

from collections.abc import Sequence

from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Domain,
    Effect,
    Either,
    Exists,
    ForAll,
    ForAllEffect,
    Formula,
    Imply,
    Not,
    Or,
    Problem,
    TypedName,
    TypeRef,
    When,
    type_names,
)


def objects_by_type(domain: Domain, problem: Problem) -> dict[TypeRef, tuple[str, ...]]:
    """Objects of every declared type (subtypes included) and of every ``either`` in use."""
    ancestors = domain.type_ancestors()
    members: dict[TypeRef, list[str]] = {t: [] for t in ancestors}
    for obj in (*domain.constants, *problem.objects):
        for kind in type_names(obj.type):
            for ancestor in sorted(ancestors.get(kind, {kind, OBJECT})):
                group = members.setdefault(ancestor, [])
                if obj.name not in group:
                    group.append(obj.name)
    for either in either_types(domain, problem):
        union = [o for kind in either.types for o in members.get(kind, [])]
        members[either] = list(dict.fromkeys(union))
    return {t: tuple(objs) for t, objs in members.items()}


def either_types(domain: Domain, problem: Problem | None = None) -> set[Either]:
    """The ``either`` types of parameters and quantified variables (the ones bound)."""
    found: set[Either] = set()

    def note(names: Sequence[TypedName]) -> None:
        found.update(n.type for n in names if isinstance(n.type, Either))

    def formula(f: Formula) -> None:
        if isinstance(f, And | Or):
            for part in f.parts:
                formula(part)
        elif isinstance(f, Not):
            formula(f.arg)
        elif isinstance(f, Imply):
            formula(f.antecedent)
            formula(f.consequent)
        elif isinstance(f, Exists | ForAll):
            note(f.variables)
            formula(f.body)

    def effect(e: Effect) -> None:
        if isinstance(e, AndEffect):
            for part in e.parts:
                effect(part)
        elif isinstance(e, ForAllEffect):
            note(e.variables)
            effect(e.body)
        elif isinstance(e, When):
            formula(e.condition)
            effect(e.effect)

    for action in domain.actions:
        note(action.parameters)
        formula(action.precondition)
        effect(action.effect)
    for rule in domain.derived:
        note(rule.parameters)
        formula(rule.condition)
    if problem is not None:
        formula(problem.goal)
    return found
