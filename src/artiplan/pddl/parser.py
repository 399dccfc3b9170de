"""PDDL domain and problem parser: a hand-written reader producing :mod:`artiplan.pddl.syntax`.

Why not AI-Planning's ``pddl`` library (the tests' reference for structure): measured in one
run on this machine (medians of 5), a 1000-joint basic problem (4004 atoms) takes 0.19 s with
``pddl.parse_problem`` and 0.027 s here (7×); a domain 0.053 s against 0.0002 s (≈250×,
``pddl`` builds its Lark parser per call). The parser sits on every planner's and the
validator's path, so it is hand-written and tested against ``pddl``
(``tests/unit/pddl/test_parser_reference.py``).
This module reads sections; :mod:`artiplan.pddl.formulas` reads formulas and effects, and
:mod:`artiplan.pddl.sexpr` tokenises.
"""

from __future__ import annotations

from pathlib import Path

from artiplan.errors import UnsupportedError
from artiplan.fileio import read_text
from artiplan.pddl.checks import check_problem
from artiplan.pddl.derived import check_derived
from artiplan.pddl.formulas import (
    Scope,
    expect_list,
    head_of,
    name_of,
    read_atom,
    read_formula,
    read_typed_list,
)
from artiplan.pddl.numeric import (
    read_action_effect,
    read_functions,
    read_metric,
    read_value,
)
from artiplan.pddl.sexpr import SExpr, SList, Token, read_sexpr
from artiplan.pddl.syntax import (
    OBJECT,
    TRUE,
    Action,
    AndEffect,
    Atom,
    DerivedPredicate,
    Domain,
    Effect,
    Formula,
    FunctionValue,
    Increase,
    Metric,
    Predicate,
    Problem,
    TypedName,
    type_names,
)

#: Requirements inside the fragment: exactly the ones Fast Downward's translator accepts.
SUPPORTED_REQUIREMENTS = frozenset(
    {
        ":strips",
        ":typing",
        ":equality",
        ":negation",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":adl",
        ":derived-predicates",
        ":action-costs",
    }
)

#: Section keywords outside the fragment, with the requirement they belong to.
_UNSUPPORTED_SECTIONS = {
    ":durative-action": ":durative-actions",
    ":constraints": ":constraints",
}

_DOMAIN_SECTIONS = (
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":derived",
)


def _unsupported_section(keyword: str, node: SList, source: str) -> UnsupportedError:
    requirement = _UNSUPPORTED_SECTIONS[keyword]
    return UnsupportedError(
        f"'({keyword} ...)' needs {requirement}, which artiplan does not support",
        requirement=requirement,
        file=source,
        line=node.line,
    )


def _read_requirements(node: SList, scope: Scope) -> frozenset[str]:
    names = []
    for item in node.items[1:]:
        name = name_of(item, scope, "a requirement")
        line = item.line
        if not name.startswith(":"):
            raise scope.syntax(f"expected a requirement ':name' but found {name!r}", line)
        if name not in SUPPORTED_REQUIREMENTS:
            raise UnsupportedError(
                f"requirement {name} is not supported (artiplan reads "
                ":strips :typing :equality :negative-preconditions :adl and their parts, "
                ":derived-predicates and :action-costs)",
                requirement=name,
                file=scope.source,
                line=line,
            )
        names.append(name)
    return frozenset(names)


def _header(root: SList, kind: str, scope: Scope) -> tuple[str, tuple[SExpr, ...]]:
    """Check ``(define (kind name) ...)`` and return the name and the remaining sections."""
    if head_of(root, scope, "'define'") != "define":
        raise scope.syntax(f"expected '(define ({kind} ...)' at the start", root.line)
    if len(root.items) < 2:
        raise scope.syntax(f"expected '({kind} name)' after 'define'", root.line)
    header = expect_list(root.items[1], scope, f"'({kind} name)'")
    found = head_of(header, scope, f"'{kind}'")
    if found != kind or len(header.items) != 2:
        raise scope.syntax(f"expected '({kind} name)' after 'define'", header.line)
    return name_of(header.items[1], scope, f"the {kind} name"), root.items[2:]


def _sections(items: tuple[SExpr, ...], scope: Scope) -> list[tuple[str, SList]]:
    result = []
    for item in items:
        section = expect_list(item, scope, "a section such as '(:predicates ...)'")
        keyword = head_of(section, scope, "a section keyword")
        if not keyword.startswith(":"):
            raise scope.syntax(
                f"expected a section keyword ':...' but found {keyword!r}", item.line
            )
        result.append((keyword, section))
    return result


def _read_types(node: SList, scope: Scope) -> tuple[TypedName, ...]:
    declared = read_typed_list(node.items[1:], scope, variables=False, what="':types'")
    parents = {t.name: type_names(t.type) for t in declared}
    result = list(declared)
    # A parent named only after '-' is declared implicitly, as Fast Downward and VAL do.
    for typed in declared:
        for parent in type_names(typed.type):
            if parent not in parents and parent != OBJECT:
                parents[parent] = (OBJECT,)
                result.append(TypedName(parent, OBJECT, typed.line))
    for typed in result:
        # Depth-first over the parents (several under 'either'): a type met again on the
        # current path is its own ancestor.
        path: list[tuple[str, list[str]]] = [(typed.name, list(parents.get(typed.name, ())))]
        while path:
            todo = path[-1][1]
            if not todo:
                path.pop()
                continue
            parent = todo.pop()
            if parent == OBJECT:
                continue
            if any(parent == name for name, _ in path):
                raise scope.semantic(f"type '{typed.name}' is its own ancestor", typed.line)
            path.append((parent, list(parents.get(parent, ()))))
    return tuple(t for t in result if t.name != OBJECT)


def _read_action(node: SList, scope: Scope) -> Action:
    if len(node.items) < 2:
        raise scope.syntax("expected an action name after ':action'", node.line)
    name = name_of(node.items[1], scope, "the action name")
    fields: dict[str, SExpr] = {}
    rest = node.items[2:]
    if len(rest) % 2:
        raise scope.syntax(f"action '{name}': every ':keyword' needs a value", rest[-1].line)
    for key_node, value in zip(rest[::2], rest[1::2], strict=True):
        key = name_of(key_node, scope, "':parameters', ':precondition' or ':effect'")
        if key not in (":parameters", ":precondition", ":effect"):
            raise scope.syntax(
                f"action '{name}': expected ':parameters', ':precondition' or ':effect' "
                f"but found {key!r}",
                key_node.line,
            )
        fields[key] = value
    parameters: tuple[TypedName, ...] = ()
    if ":parameters" in fields:
        plist = expect_list(fields[":parameters"], scope, "the parameter list")
        parameters = read_typed_list(plist.items, scope, variables=True, what="':parameters'")
    inner = scope.with_variables(parameters)
    precondition: Formula = TRUE
    if ":precondition" in fields:
        precondition = read_formula(fields[":precondition"], inner)
    effect: Effect = AndEffect(())
    costs: tuple[Increase, ...] = ()
    if ":effect" in fields:
        effect, costs = read_action_effect(fields[":effect"], inner)
    return Action(name, parameters, precondition, effect, node.line, costs)


def _read_derived(node: SList, scope: Scope) -> DerivedPredicate:
    """``(:derived (name ?x - t …) condition)``, head checked against ``:predicates``."""
    if len(node.items) != 3:
        raise scope.syntax("expected '(:derived (name ?x ...) condition)'", node.line)
    head = expect_list(node.items[1], scope, "the derived predicate '(name ?x ...)'")
    name = head_of(head, scope, "a predicate name")
    params = read_typed_list(head.items[1:], scope, variables=True, what=f"'{name}'")
    arity = (scope.predicates or {}).get(name)
    if arity is None:
        raise scope.semantic(
            f"derived predicate '{name}' is not declared in ':predicates'", head.line
        )
    if arity != len(params):
        raise scope.semantic(
            f"predicate '{name}' takes {arity} argument(s) but its rule has {len(params)}",
            head.line,
        )
    condition = read_formula(node.items[2], scope.with_variables(params))
    return DerivedPredicate(name, params, condition, node.line)


def _read_predicates(sections: list[SList], scope: Scope) -> tuple[Predicate, ...]:
    predicates: list[Predicate] = []
    seen: set[str] = set()
    for section in sections:
        for item in section.items[1:]:
            decl = expect_list(item, scope, "a predicate declaration '(name ?x ...)'")
            pname = head_of(decl, scope, "a predicate name")
            params = read_typed_list(
                decl.items[1:], scope, variables=True, what=f"'{pname}'", placeholders=True
            )
            if pname in seen:
                raise scope.semantic(f"predicate '{pname}' is declared twice", decl.line)
            seen.add(pname)
            predicates.append(Predicate(pname, params, decl.line))
    return tuple(predicates)


def _domain_sections(items: tuple[SExpr, ...], scope: Scope) -> dict[str, list[SList]]:
    by_kind: dict[str, list[SList]] = {}
    for keyword, section in _sections(items, scope):
        if keyword in _UNSUPPORTED_SECTIONS:
            raise _unsupported_section(keyword, section, scope.source)
        if keyword not in _DOMAIN_SECTIONS:
            raise scope.syntax(f"unknown domain section {keyword!r}", section.line)
        by_kind.setdefault(keyword, []).append(section)
    return by_kind


def parse_domain(text: str, source: str = "<string>") -> Domain:
    """Parse a domain; PDDLSyntaxError, PDDLSemanticError or UnsupportedError with its line."""
    scope = Scope(source, None, None, None)
    name, items = _header(read_sexpr(text, source), "domain", scope)
    by_kind = _domain_sections(items, scope)
    requirements: frozenset[str] = frozenset()
    types: tuple[TypedName, ...] = ()
    for section in by_kind.get(":requirements", []):
        requirements |= _read_requirements(section, scope)
    for section in by_kind.get(":types", []):
        types += _read_types(section, scope)
    scope.types = frozenset({OBJECT, *(t.name for t in types)})
    constants: tuple[TypedName, ...] = ()
    for section in by_kind.get(":constants", []):
        constants += read_typed_list(section.items[1:], scope, variables=False, what="':constants'")
    predicates = _read_predicates(by_kind.get(":predicates", []), scope)
    functions: tuple[Predicate, ...] = ()
    for section in by_kind.get(":functions", []):
        functions += read_functions(section, scope)
    scope.predicates = {p.name: p.arity for p in predicates}
    scope.constants = frozenset(c.name for c in constants)
    scope.functions = {f.name: f.arity for f in functions}
    actions: list[Action] = []
    for section in by_kind.get(":action", []):
        action = _read_action(section, scope)
        if any(a.name == action.name for a in actions):
            raise scope.semantic(f"action '{action.name}' is defined twice", section.line)
        actions.append(action)
    derived = tuple(_read_derived(section, scope) for section in by_kind.get(":derived", []))
    domain = Domain(
        name, requirements, types, constants, predicates, tuple(actions), source,
        functions, derived,
    )
    if derived:
        check_derived(domain)
    return domain


def _read_init(
    node: SList, scope: Scope
) -> tuple[tuple[Atom, ...], tuple[FunctionValue, ...]]:
    atoms = []
    values = []
    for item in node.items[1:]:
        fact = expect_list(item, scope, "an initial fact '(pred obj ...)'")
        head = head_of(fact, scope, "a predicate name")
        first = fact.items[1] if len(fact.items) > 1 else None
        if head == "at" and isinstance(first, Token) and _is_number(first.text):
            raise UnsupportedError(
                "'(at TIME fact)' needs :timed-initial-literals, which artiplan does not support",
                requirement=":timed-initial-literals",
                file=scope.source,
                line=fact.line,
            )
        if head == "not":
            raise scope.semantic(
                "':init' lists true facts only (closed world); drop '(not ...)'", fact.line
            )
        if head == "=" and isinstance(first, SList):
            values.append(read_value(fact, scope))
            continue
        atom = read_atom(fact, scope)
        if not isinstance(atom, Atom):
            raise scope.syntax("'(= a b)' cannot be an initial fact", fact.line)
        atoms.append(atom)
    return tuple(atoms), tuple(values)


def _is_number(text: str) -> bool:
    return text.replace(".", "", 1).isdigit()


def parse_problem(text: str, source: str = "<string>", domain: Domain | None = None) -> Problem:
    """Parse a problem; with ``domain``, also check its names against it (PDDLSemanticError)."""
    scope = Scope(source, None, None, None)
    if domain is not None:
        scope.functions = {f.name: f.arity for f in domain.functions}
    name, items = _header(read_sexpr(text, source), "problem", scope)
    domain_name = ""
    requirements: frozenset[str] = frozenset()
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()
    values: tuple[FunctionValue, ...] = ()
    goal = None
    metric: Metric | None = None
    for keyword, section in _sections(items, scope):
        if keyword in _UNSUPPORTED_SECTIONS:
            raise _unsupported_section(keyword, section, source)
        if keyword == ":domain":
            if len(section.items) != 2:
                raise scope.syntax("expected '(:domain name)'", section.line)
            domain_name = name_of(section.items[1], scope, "the domain name")
        elif keyword == ":requirements":
            requirements |= _read_requirements(section, scope)
        elif keyword == ":objects":
            objects += read_typed_list(
                section.items[1:], scope, variables=False, what="':objects'"
            )
        elif keyword == ":init":
            atoms, more = _read_init(section, scope)
            init += atoms
            values += more
        elif keyword == ":goal":
            if len(section.items) != 2:
                raise scope.syntax("expected '(:goal condition)' with one condition", section.line)
            goal = read_formula(section.items[1], scope)
        elif keyword == ":metric":
            metric = read_metric(section, scope)
        else:
            raise scope.syntax(f"unknown problem section {keyword!r}", section.line)
    if not domain_name:
        raise scope.syntax("the problem has no '(:domain name)'", 1)
    if goal is None:
        raise scope.syntax("the problem has no '(:goal ...)'", 1)
    problem = Problem(
        name, domain_name, objects, init, goal, requirements, source, values, metric
    )
    if domain is not None:
        check_problem(domain, problem)
    return problem


def load_domain(path: str | Path) -> Domain:
    """Read and parse a domain file (errors name the file and line)."""
    return parse_domain(read_text(path, "PDDL file"), str(path))


def load_problem(path: str | Path, domain: Domain | None = None) -> Problem:
    """Read and parse a problem file, checked against ``domain`` when given."""
    return parse_problem(read_text(path, "PDDL file"), str(path), domain)


__all__ = [
    "SUPPORTED_REQUIREMENTS",
    "check_problem",
    "load_domain",
    "load_problem",
    "parse_domain",
    "parse_problem",
]
