"""PDDL text from the syntax tree (a formatter, not ``__str__``): ``parse(format(x)) == x``."""

from __future__ import annotations

from collections.abc import Sequence

from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Atom,
    Domain,
    Effect,
    Equals,
    Exists,
    ForAllEffect,
    Formula,
    Imply,
    Literal,
    Not,
    Or,
    Problem,
    TypedName,
    When,
)


def format_typed(names: Sequence[TypedName], *, typed: bool = True) -> str:
    """``a b - t c - u``: consecutive names of one type share one ``- type``."""
    chunks: list[str] = []
    i = 0
    while i < len(names):
        j = i
        while j + 1 < len(names) and names[j + 1].type == names[i].type:
            j += 1
        group = " ".join(n.name for n in names[i : j + 1])
        chunks.append(f"{group} - {names[i].type}" if typed else group)
        i = j + 1
    return " ".join(chunks)


def format_formula(formula: Formula) -> str:
    """One formula on one line."""
    if isinstance(formula, Atom):
        return str(formula)
    if isinstance(formula, Equals):
        return f"(= {formula.left} {formula.right})"
    if isinstance(formula, Not):
        return f"(not {format_formula(formula.arg)})"
    if isinstance(formula, And | Or):
        head = "and" if isinstance(formula, And) else "or"
        return "(" + " ".join([head, *(format_formula(p) for p in formula.parts)]) + ")"
    if isinstance(formula, Imply):
        return f"(imply {format_formula(formula.antecedent)} {format_formula(formula.consequent)})"
    head = "exists" if isinstance(formula, Exists) else "forall"
    return f"({head} ({format_typed(formula.variables)}) {format_formula(formula.body)})"


def format_effect(effect: Effect) -> str:
    """One effect on one line."""
    if isinstance(effect, Literal):
        return f"(not {effect.atom})" if effect.negated else str(effect.atom)
    if isinstance(effect, AndEffect):
        return "(" + " ".join(["and", *(format_effect(p) for p in effect.parts)]) + ")"
    if isinstance(effect, ForAllEffect):
        return f"(forall ({format_typed(effect.variables)}) {format_effect(effect.body)})"
    if isinstance(effect, When):
        return f"(when {format_formula(effect.condition)} {format_effect(effect.effect)})"
    raise TypeError(f"not an effect: {effect!r}")


def _requirements(requirements: frozenset[str]) -> list[str]:
    if not requirements:
        return []
    return [f"  (:requirements {' '.join(sorted(requirements))})"]


def format_domain(domain: Domain) -> str:
    """The domain as PDDL text."""
    lines = [f"(define (domain {domain.name})", *_requirements(domain.requirements)]
    if domain.types:
        lines.append(f"  (:types {format_typed(domain.types)})")
    if domain.constants:
        lines.append(f"  (:constants {format_typed(domain.constants)})")
    lines.append("  (:predicates")
    for pred in domain.predicates:
        params = format_typed(pred.parameters)
        lines.append(f"    ({pred.name}{' ' + params if params else ''})")
    lines.append("  )")
    for action in domain.actions:
        lines += [
            f"  (:action {action.name}",
            f"    :parameters ({format_typed(action.parameters)})",
            f"    :precondition {format_formula(action.precondition)}",
            f"    :effect {format_effect(action.effect)}",
            "  )",
        ]
    lines.append(")")
    return "\n".join(lines) + "\n"


def format_problem(problem: Problem) -> str:
    """The problem as PDDL text, one initial fact per line."""
    lines = [
        f"(define (problem {problem.name})",
        f"  (:domain {problem.domain_name})",
        *_requirements(problem.requirements),
    ]
    if problem.objects:
        lines.append(f"  (:objects {format_typed(problem.objects)})")
    lines.append("  (:init")
    lines += [f"    {atom}" for atom in problem.init]
    lines.append("  )")
    lines.append(f"  (:goal {format_formula(problem.goal)})")
    lines.append(")")
    return "\n".join(lines) + "\n"


__all__ = ["OBJECT", "format_domain", "format_effect", "format_formula", "format_problem"]
