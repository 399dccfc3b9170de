"""Variables in formulas: the free ones, and replacing them by terms (quantifiers shadow)."""

from __future__ import annotations

from collections.abc import Mapping

from artiplan.pddl.syntax import (
    And,
    AndEffect,
    Atom,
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
    Term,
    Variable,
    When,
)


def free_variables(formula: Formula) -> set[str]:
    """The variables ``formula`` mentions and does not quantify."""
    if isinstance(formula, Atom):
        return {t.name for t in formula.args if isinstance(t, Variable)}
    if isinstance(formula, Equals):
        return {t.name for t in (formula.left, formula.right) if isinstance(t, Variable)}
    if isinstance(formula, Not):
        return free_variables(formula.arg)
    if isinstance(formula, And | Or):
        return set().union(*(free_variables(p) for p in formula.parts))
    if isinstance(formula, Imply):
        return free_variables(formula.antecedent) | free_variables(formula.consequent)
    return free_variables(formula.body) - {v.name for v in formula.variables}


def substitute(formula: Formula, mapping: Mapping[str, Term]) -> Formula:
    """``formula`` with variables replaced by ``mapping`` (quantified ones are shadowed)."""

    def term(t: Term) -> Term:
        return mapping.get(t.name, t) if isinstance(t, Variable) else t

    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(term(a) for a in formula.args), formula.line)
    if isinstance(formula, Equals):
        return Equals(term(formula.left), term(formula.right), formula.line)
    if isinstance(formula, Not):
        return Not(substitute(formula.arg, mapping), formula.line)
    if isinstance(formula, And):
        return And(tuple(substitute(p, mapping) for p in formula.parts), formula.line)
    if isinstance(formula, Or):
        return Or(tuple(substitute(p, mapping) for p in formula.parts), formula.line)
    if isinstance(formula, Imply):
        return Imply(
            substitute(formula.antecedent, mapping),
            substitute(formula.consequent, mapping),
            formula.line,
        )
    inner = {k: v for k, v in mapping.items() if k not in {n.name for n in formula.variables}}
    body = substitute(formula.body, inner)
    if isinstance(formula, Exists):
        return Exists(formula.variables, body, formula.line)
    return ForAll(formula.variables, body, formula.line)


def substitute_effect(effect: Effect, mapping: Mapping[str, Term]) -> Effect:
    """``effect`` with variables replaced by ``mapping``."""
    if isinstance(effect, Literal):
        atom = substitute(effect.atom, mapping)
        assert isinstance(atom, Atom)
        return Literal(atom, effect.negated, effect.line)
    if isinstance(effect, AndEffect):
        return AndEffect(tuple(substitute_effect(p, mapping) for p in effect.parts), effect.line)
    if isinstance(effect, ForAllEffect):
        inner = {k: v for k, v in mapping.items() if k not in {n.name for n in effect.variables}}
        return ForAllEffect(effect.variables, substitute_effect(effect.body, inner), effect.line)
    return When(
        substitute(effect.condition, mapping), substitute_effect(effect.effect, mapping),
        effect.line,
    )
