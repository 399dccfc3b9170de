"""Consistency checks of a problem against its domain (names, arities, types)."""

from __future__ import annotations

from dataclasses import dataclass

from artiplan.errors import PDDLSemanticError
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    Atom,
    Constant,
    Domain,
    Equals,
    Exists,
    ForAll,
    Formula,
    Imply,
    Not,
    Or,
    Problem,
    Term,
    TypeRef,
    type_names,
)


def domain_mismatch(domain: Domain, problem: Problem) -> str | None:
    """The warning when the problem's ``(:domain …)`` names another domain, else None."""
    if problem.domain_name == domain.name:
        return None
    return f"problem names domain '{problem.domain_name}' but the domain is '{domain.name}'"


def _check_terms(
    terms: tuple[Term, ...], names: set[str], bound: frozenset[str], problem: Problem, line: int
) -> None:
    for term in terms:
        if isinstance(term, Constant):
            if term.name not in names:
                raise PDDLSemanticError(
                    f"unknown object '{term.name}'", file=problem.source, line=line
                )
        elif term.name not in bound:
            raise PDDLSemanticError(
                f"undeclared variable '{term.name}'", file=problem.source, line=line
            )


def _check_atom(
    atom: Atom, arities: dict[str, int], names: set[str], bound: frozenset[str], problem: Problem
) -> None:
    arity = arities.get(atom.predicate)
    if arity is None:
        raise PDDLSemanticError(
            f"unknown predicate '{atom.predicate}'", file=problem.source, line=atom.line
        )
    if arity != len(atom.args):
        raise PDDLSemanticError(
            f"predicate '{atom.predicate}' takes {arity} argument(s) but is given "
            f"{len(atom.args)}",
            file=problem.source,
            line=atom.line,
        )
    _check_terms(atom.args, names, bound, problem, atom.line)


@dataclass(frozen=True, slots=True)
class _Names:
    arities: dict[str, int]
    objects: set[str]
    types: set[str]
    problem: Problem


def _check_formula(formula: Formula, names: _Names, bound: frozenset[str]) -> None:
    problem = names.problem
    if isinstance(formula, Atom):
        _check_atom(formula, names.arities, names.objects, bound, problem)
    elif isinstance(formula, Equals):
        _check_terms((formula.left, formula.right), names.objects, bound, problem, formula.line)
    elif isinstance(formula, Not):
        _check_formula(formula.arg, names, bound)
    elif isinstance(formula, And | Or):
        for part in formula.parts:
            _check_formula(part, names, bound)
    elif isinstance(formula, Imply):
        _check_formula(formula.antecedent, names, bound)
        _check_formula(formula.consequent, names, bound)
    elif isinstance(formula, Exists | ForAll):
        for var in formula.variables:
            for kind in type_names(var.type):
                if kind not in names.types:
                    raise PDDLSemanticError(
                        f"unknown type '{kind}'", file=problem.source, line=var.line
                    )
        _check_formula(formula.body, names, bound | {v.name for v in formula.variables})


def check_problem(domain: Domain, problem: Problem) -> None:
    """Raise PDDLSemanticError if ``problem`` uses names its ``domain`` does not declare.

    A different ``(:domain name)`` is not an error here (VAL only warns); the validator
    reports it as a warning.
    """
    types = {OBJECT, *(t.name for t in domain.types)}
    declared: dict[str, TypeRef] = {c.name: c.type for c in domain.constants}
    for obj in problem.objects:
        for kind in type_names(obj.type):
            if kind not in types:
                raise PDDLSemanticError(
                    f"unknown type '{kind}' of object '{obj.name}'",
                    file=problem.source,
                    line=obj.line,
                )
        previous = declared.get(obj.name)
        if previous is not None and previous != obj.type and obj.name not in {
            c.name for c in domain.constants
        }:
            raise PDDLSemanticError(
                f"object '{obj.name}' declared as both '{previous}' and '{obj.type}'",
                file=problem.source,
                line=obj.line,
            )
        declared.setdefault(obj.name, obj.type)
    arities = {p.name: p.arity for p in domain.predicates}
    names = set(declared)
    derived = domain.derived_predicates
    for atom in problem.init:
        _check_atom(atom, arities, names, frozenset(), problem)
        if atom.predicate in derived:
            raise PDDLSemanticError(
                f"derived predicate '{atom.predicate}' appears in ':init' (derived atoms "
                "are never given, only derived)",
                file=problem.source,
                line=atom.line,
            )
    _check_values(domain, problem, names)
    _check_formula(problem.goal, _Names(arities, names, types, problem), frozenset())


def _check_values(domain: Domain, problem: Problem, names: set[str]) -> None:
    """Initial numeric values: declared functions, known objects, one value each."""
    functions = {f.name: f.arity for f in domain.functions}
    seen: dict[tuple[str, ...], int] = {}
    for value in problem.values:
        arity = functions.get(value.name)
        if arity is None or arity != len(value.args):
            cause = (
                f"unknown function '{value.name}'"
                if arity is None
                else f"function '{value.name}' takes {arity} argument(s) but is given "
                f"{len(value.args)}"
            )
            raise PDDLSemanticError(cause, file=problem.source, line=value.line)
        for arg in value.args:
            if arg not in names:
                raise PDDLSemanticError(
                    f"unknown object '{arg}'", file=problem.source, line=value.line
                )
        key = (value.name, *value.args)
        if seen.get(key, value.value) != value.value:
            raise PDDLSemanticError(
                f"conflicting initial values for ({' '.join(key)})",
                file=problem.source,
                line=value.line,
            )
        seen[key] = value.value
