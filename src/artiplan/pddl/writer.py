"""PDDL text from the syntax tree (a formatter, not ``__str__``): ``parse(format(x)) == x``.

Formulas and effects print on one line (:func:`format_formula`, :func:`format_effect`);
whole domains and problems print one conjunct, fact or predicate per line. This module is
the one place that decides how requirements are written.
"""

from __future__ import annotations

from collections.abc import Sequence

from artiplan.pddl.syntax import (
    OBJECT,
    TOTAL_COST,
    Action,
    And,
    AndEffect,
    Atom,
    DerivedPredicate,
    Domain,
    Effect,
    Equals,
    Exists,
    ForAllEffect,
    Formula,
    Imply,
    Increase,
    Literal,
    Not,
    Or,
    Predicate,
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


#: The requirements printed first, in this order (the generated domains' order since
#: version 1); any others follow alphabetically.
REQUIREMENT_ORDER = (":strips", ":typing", ":equality", ":negative-preconditions")


def format_requirements(requirements: frozenset[str]) -> str:
    """``(:requirements …)`` in :data:`REQUIREMENT_ORDER`; empty when there are none."""
    rank = {name: k for k, name in enumerate(REQUIREMENT_ORDER)}
    ordered = sorted(requirements, key=lambda r: (rank.get(r, len(rank)), r))
    return f"(:requirements {' '.join(ordered)})" if ordered else ""


# --- block layout: one conjunct per line, closing parentheses on the last line -----------
#
# A node that opens a block (and, forall, when) prints its head, then its children two
# columns further in. A block that follows a keyword or ``(when`` on the same line keeps
# the indentation it would have on a line of its own, so its children line up below it.

Block = list[str]


def _close(lines: Block) -> Block:
    lines[-1] += ")"
    return lines


def _block(head: str, children: Sequence[Block], indent: int) -> Block:
    if not children:
        return [" " * indent + head + ")"]
    return _close([" " * indent + head, *(line for child in children for line in child)])


def _hoist(prefix: str, lines: Block) -> Block:
    """``prefix`` followed, on its line, by the first line of ``lines``."""
    return [prefix + lines[0].lstrip(), *lines[1:]]


def _formula_block(formula: Formula, indent: int) -> Block:
    if isinstance(formula, And):
        return _block("(and", [_formula_block(p, indent + 2) for p in formula.parts], indent)
    return [" " * indent + format_formula(formula)]


def _effect_block(effect: Effect, indent: int) -> Block:
    if isinstance(effect, AndEffect):
        return _block("(and", [_effect_block(p, indent + 2) for p in effect.parts], indent)
    if isinstance(effect, ForAllEffect):
        head = f"(forall ({format_typed(effect.variables)})"
        return _block(head, [_effect_block(effect.body, indent + 2)], indent)
    if isinstance(effect, When):
        condition = _formula_block(effect.condition, indent + 2)
        lines = _hoist(" " * indent + "(when ", condition)
        return _close(lines + _effect_block(effect.effect, indent + 2))
    return [" " * indent + format_effect(effect)]


def _typed_lines(names: Sequence[TypedName], indent: int) -> Block:
    """One line per run of names of one type."""
    groups: list[list[TypedName]] = []
    for name in names:
        if groups and groups[-1][0].type == name.type:
            groups[-1].append(name)
        else:
            groups.append([name])
    return [" " * indent + format_typed(group) for group in groups]


def _types(types: Sequence[TypedName]) -> str:
    """``a b - t c d``: a last run of ``object`` types needs no ``- object``."""
    text = format_typed(types)
    suffix = f" - {OBJECT}"
    return text[: -len(suffix)] if types and types[-1].type == OBJECT else text


def _signature(predicate: Predicate) -> str:
    """``(p ?x - t ?y - t)``: a signature gives every argument its own type."""
    return (
        "("
        + " ".join([predicate.name, *(f"{p.name} - {p.type}" for p in predicate.parameters)])
        + ")"
    )


def _comments(comments: Sequence[str]) -> Block:
    return [f"; {line}".rstrip() for line in comments]


def format_increase(increase: Increase) -> str:
    """``(increase (total-cost) amount)``."""
    return f"(increase ({TOTAL_COST}) {increase.amount})"


def _action_effect_block(action: Action, indent: int) -> Block:
    """The effect, with the cost effects last in its top-level ``and``."""
    if not action.costs:
        return _effect_block(action.effect, indent)
    effect = action.effect
    parts = effect.parts if isinstance(effect, AndEffect) else (effect,)
    children = [_effect_block(p, indent + 2) for p in parts]
    children += [[" " * (indent + 2) + format_increase(c)] for c in action.costs]
    return _block("(and", children, indent)


def _action_block(action: Action) -> Block:
    return _close(
        [
            f"  (:action {action.name}",
            f"    :parameters ({format_typed(action.parameters)})",
            *_hoist("    :precondition ", _formula_block(action.precondition, 4)),
            *_hoist("    :effect ", _action_effect_block(action, 4)),
        ]
    )


def _derived_block(rule: DerivedPredicate) -> Block:
    head = " ".join([rule.name, format_typed(rule.parameters)]).strip()
    return _close([f"  (:derived ({head})", *_formula_block(rule.condition, 4)])


def _function_line(function: Predicate) -> str:
    head = " ".join([function.name, format_typed(function.parameters)]).strip()
    return f"    ({head}) - number"


def format_domain(domain: Domain, *, comments: Sequence[str] = ()) -> str:
    """The domain as PDDL text, after ``comments`` (one ``;`` line each)."""
    lines = [*_comments(comments), f"(define (domain {domain.name})"]
    if domain.requirements:
        lines.append("  " + format_requirements(domain.requirements))
    if domain.types:
        lines.append(f"  (:types {_types(domain.types)})")
    if domain.constants:
        lines.append(f"  (:constants {format_typed(domain.constants)})")
    predicates = [[f"    {_signature(pred)}"] for pred in domain.predicates]
    lines += _block("(:predicates", predicates, 2)
    if domain.functions:
        lines += _block("(:functions", [[_function_line(f) for f in domain.functions]], 2)
    for action in domain.actions:
        lines += _action_block(action)
    for rule in domain.derived:
        lines += _derived_block(rule)
    return "\n".join(_close(lines)) + "\n"


def format_problem(problem: Problem, *, comments: Sequence[str] = ()) -> str:
    """The problem as PDDL text, after ``comments``; one initial fact per line."""
    lines = [
        *_comments(comments),
        f"(define (problem {problem.name})",
        f"  (:domain {problem.domain_name})",
    ]
    if problem.requirements:
        lines.append("  " + format_requirements(problem.requirements))
    if problem.objects:
        lines += _block("(:objects", [_typed_lines(problem.objects, 4)], 2)
    values = [f"    (= ({' '.join([v.name, *v.args])}) {v.value})" for v in problem.values]
    lines += _block("(:init", [[f"    {atom}" for atom in problem.init] + values], 2)
    lines += _close(_hoist("  (:goal ", _formula_block(problem.goal, 2)))
    if problem.metric is not None:
        lines.append(f"  (:metric minimize ({TOTAL_COST}))")
    return "\n".join(_close(lines)) + "\n"


__all__ = [
    "OBJECT",
    "REQUIREMENT_ORDER",
    "format_domain",
    "format_effect",
    "format_formula",
    "format_increase",
    "format_problem",
    "format_requirements",
]
