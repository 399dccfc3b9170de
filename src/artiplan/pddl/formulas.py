"""Reading formulas, effects and typed lists from s-expressions (the parser's inner half).

A :class:`Scope` knows the declared predicates, constants and types, so that each unknown
name, wrong arity or undeclared variable is reported at its own line while reading.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from artiplan.errors import PDDLSemanticError, PDDLSyntaxError, UnsupportedError
from artiplan.pddl.sexpr import SExpr, SList, Token
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    AndEffect,
    Atom,
    Constant,
    Effect,
    Either,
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
    TypedName,
    TypeRef,
    Variable,
    When,
)

#: Heads of constructs outside the fragment, with the requirement that introduces them.
#: (``(increase (total-cost) …)`` directly in an action's effect is :action-costs and is
#: read by :mod:`artiplan.pddl.numeric`; anywhere else it is a numeric fluent.)
UNSUPPORTED_HEADS: dict[str, str] = {
    "increase": ":numeric-fluents",
    "decrease": ":numeric-fluents",
    "assign": ":numeric-fluents",
    "scale-up": ":numeric-fluents",
    "scale-down": ":numeric-fluents",
    "<": ":numeric-fluents",
    ">": ":numeric-fluents",
    "<=": ":numeric-fluents",
    ">=": ":numeric-fluents",
    "preference": ":preferences",
}


@dataclass(slots=True)
class Scope:
    """What names a formula may use; ``None`` fields are not checked (problem without domain)."""

    source: str
    predicates: Mapping[str, int] | None
    constants: frozenset[str] | None
    types: frozenset[str] | None
    variables: frozenset[str] = frozenset()
    #: Declared numeric fluents and their arities (``:functions``).
    functions: Mapping[str, int] | None = None

    def with_variables(self, names: Sequence[TypedName]) -> Scope:
        """This scope with quantified or parameter variables added."""
        return Scope(
            self.source,
            self.predicates,
            self.constants,
            self.types,
            self.variables | {n.name for n in names},
            self.functions,
        )

    def syntax(self, message: str, line: int) -> PDDLSyntaxError:
        return PDDLSyntaxError(message, file=self.source, line=line)

    def semantic(self, message: str, line: int) -> PDDLSemanticError:
        return PDDLSemanticError(message, file=self.source, line=line)


def name_of(node: SExpr, scope: Scope, what: str) -> str:
    """The lower-cased symbol ``node`` must be."""
    if isinstance(node, Token):
        return node.text.lower()
    raise scope.syntax(f"expected {what} but found a '(' list", node.line)


def head_of(node: SList, scope: Scope, what: str) -> str:
    """The lower-cased first symbol of a list; syntax error for ``()`` or ``((...``."""
    if not node.items:
        raise scope.syntax(f"expected {what} but found '()'", node.line)
    return name_of(node.items[0], scope, what)


def expect_list(node: SExpr, scope: Scope, what: str) -> SList:
    """``node`` as a list, or a syntax error naming what was expected."""
    if isinstance(node, SList):
        return node
    raise scope.syntax(f"expected '(' to start {what} but found {node.text!r}", node.line)


def _unsupported(head: str, line: int, scope: Scope) -> UnsupportedError:
    requirement = UNSUPPORTED_HEADS[head]
    return UnsupportedError(
        f"'({head} ...)' needs {requirement}, which artiplan does not support",
        requirement=requirement,
        file=scope.source,
        line=line,
    )


def _read_type(items: Sequence[SExpr], i: int, scope: Scope, what: str) -> tuple[TypeRef, int]:
    """The type after the ``-`` at ``items[i]`` and the index after it."""
    node = items[i]
    assert isinstance(node, Token)
    if len(node.text) > 1:  # "-link", as some hand-written domains have it
        kind: TypeRef = node.text[1:].lower()
        names: tuple[str, ...] = (node.text[1:].lower(),)
        end = i + 1
    else:
        if i + 1 >= len(items):
            raise scope.syntax(f"expected a type name after '-' in {what}", node.line)
        type_node = items[i + 1]
        end = i + 2
        if isinstance(type_node, SList):
            if head_of(type_node, scope, "a type") != "either" or len(type_node.items) < 2:
                raise scope.syntax(
                    "expected a type name or '(either type …)' after '-'", type_node.line
                )
            names = tuple(name_of(t, scope, "a type name") for t in type_node.items[1:])
            kind = Either(names) if len(names) > 1 else names[0]
        else:
            kind = type_node.text.lower()
            names = (kind,)
    if scope.types is not None:
        for name in names:
            if name not in scope.types:
                raise scope.semantic(f"unknown type '{name}'", node.line)
    return kind, end


def read_typed_list(
    items: Sequence[SExpr],
    scope: Scope,
    *,
    variables: bool,
    what: str,
    placeholders: bool = False,
) -> tuple[TypedName, ...]:
    """``a b - t c`` → typed names; untyped names get ``object``. Checks variable syntax.

    ``placeholders`` (predicate declarations) allows a variable name twice, as Fast Downward
    and VAL do: there the names only count the arguments.
    """
    result: list[TypedName] = []
    pending: list[Token] = []
    i = 0
    while i < len(items):
        node = items[i]
        if isinstance(node, SList):
            if node.items and isinstance(node.items[0], Token):
                head = node.items[0].text.lower()
                if head in UNSUPPORTED_HEADS:
                    raise _unsupported(head, node.line, scope)
            raise scope.syntax(f"expected a name in {what} but found a '(' list", node.line)
        text = node.text.lower()
        if text.startswith("-"):
            kind, i = _read_type(items, i, scope, what)
            if not pending:
                raise scope.syntax(f"'- {kind}' with no name before it in {what}", node.line)
            result.extend(TypedName(t.text.lower(), kind, t.line) for t in pending)
            pending = []
            continue
        if variables and not text.startswith("?"):
            raise scope.syntax(
                f"expected a variable '?name' in {what} but found {text!r}", node.line
            )
        if not variables and text.startswith("?"):
            raise scope.syntax(f"expected a name in {what} but found variable {text!r}", node.line)
        pending.append(node)
        i += 1
    result.extend(TypedName(t.text.lower(), OBJECT, t.line) for t in pending)
    if variables and not placeholders:
        seen: set[str] = set()
        for typed in result:
            if typed.name in seen:
                raise scope.semantic(
                    f"variable '{typed.name}' declared twice in {what}", typed.line
                )
            seen.add(typed.name)
    return tuple(result)


def read_term(node: SExpr, scope: Scope) -> Term:
    """A variable (must be in scope) or a constant (must be declared, when checked)."""
    if isinstance(node, SList):
        head = head_of(node, scope, "a term")
        if head in UNSUPPORTED_HEADS or scope.predicates is None or head not in scope.predicates:
            raise UnsupportedError(
                f"function term '({head} ...)' needs :object-fluents, which artiplan does not "
                "support",
                requirement=":object-fluents",
                file=scope.source,
                line=node.line,
            )
        raise scope.syntax(f"expected a term but found the atom '({head} ...)'", node.line)
    text = node.text.lower()
    if text.startswith("?"):
        if text not in scope.variables:
            raise scope.semantic(f"undeclared variable '{text}'", node.line)
        return Variable(text)
    if scope.constants is not None and text not in scope.constants:
        raise scope.semantic(f"unknown object or constant '{text}'", node.line)
    return Constant(text)


def read_atom(node: SList, scope: Scope) -> Atom | Equals:
    """``(pred t1 … tn)`` or ``(= t1 t2)`` with the predicate and arity checked."""
    head = head_of(node, scope, "a predicate name")
    if head in UNSUPPORTED_HEADS and (scope.predicates is None or head not in scope.predicates):
        raise _unsupported(head, node.line, scope)
    if head == "=":
        if len(node.items) != 3:
            raise scope.syntax("'(= ...)' takes exactly two terms", node.line)
        if any(isinstance(arg, SList) for arg in node.items[1:]):
            raise UnsupportedError(
                "'(= (function) value)' needs :numeric-fluents, which artiplan does not support",
                requirement=":numeric-fluents",
                file=scope.source,
                line=node.line,
            )
        return Equals(read_term(node.items[1], scope), read_term(node.items[2], scope), node.line)
    if head.startswith(":") or head.startswith("?"):
        raise scope.syntax(f"expected a predicate name but found {head!r}", node.line)
    args = tuple(read_term(arg, scope) for arg in node.items[1:])
    if scope.predicates is not None:
        arity = scope.predicates.get(head)
        if arity is None:
            raise scope.semantic(f"unknown predicate '{head}'", node.line)
        if arity != len(args):
            raise scope.semantic(
                f"predicate '{head}' takes {arity} argument(s) but is given {len(args)}",
                node.line,
            )
    return Atom(head, args, node.line)


def _quantified(node: SList, scope: Scope, head: str) -> tuple[tuple[TypedName, ...], Scope]:
    if len(node.items) != 3:
        raise scope.syntax(f"'({head} (variables) body)' takes exactly two parts", node.line)
    var_list = expect_list(node.items[1], scope, f"the variables of '{head}'")
    variables = read_typed_list(
        var_list.items, scope, variables=True, what=f"the variables of '{head}'"
    )
    return variables, scope.with_variables(variables)


def read_formula(node: SExpr, scope: Scope) -> Formula:
    """A goal or precondition formula of the ADL fragment."""
    slist = expect_list(node, scope, "a condition")
    if not slist.items:
        return And((), slist.line)  # "()" is the empty condition, as in many domains
    head = head_of(slist, scope, "a condition")
    rest = slist.items[1:]
    if head == "and":
        return And(tuple(read_formula(p, scope) for p in rest), slist.line)
    if head == "or":
        return Or(tuple(read_formula(p, scope) for p in rest), slist.line)
    if head == "not":
        if len(rest) != 1:
            raise scope.syntax("'(not ...)' takes exactly one condition", slist.line)
        return Not(read_formula(rest[0], scope), slist.line)
    if head == "imply":
        if len(rest) != 2:
            raise scope.syntax("'(imply a b)' takes exactly two conditions", slist.line)
        return Imply(read_formula(rest[0], scope), read_formula(rest[1], scope), slist.line)
    if head in ("exists", "forall"):
        variables, inner = _quantified(slist, scope, head)
        body = read_formula(slist.items[2], inner)
        if head == "exists":
            return Exists(variables, body, slist.line)
        return ForAll(variables, body, slist.line)
    return read_atom(slist, scope)


def read_effect(node: SExpr, scope: Scope) -> Effect:
    """An effect: literals, ``and``, ``forall`` and ``when``."""
    slist = expect_list(node, scope, "an effect")
    if not slist.items:
        return AndEffect((), slist.line)
    head = head_of(slist, scope, "an effect")
    rest = slist.items[1:]
    if head == "and":
        return AndEffect(tuple(read_effect(p, scope) for p in rest), slist.line)
    if head == "forall":
        variables, inner = _quantified(slist, scope, head)
        return ForAllEffect(variables, read_effect(slist.items[2], inner), slist.line)
    if head == "when":
        if len(rest) != 2:
            raise scope.syntax("'(when condition effect)' takes exactly two parts", slist.line)
        return When(read_formula(rest[0], scope), read_effect(rest[1], scope), slist.line)
    if head == "increase":
        raise UnsupportedError(
            "a cost effect under 'when' or 'forall' is not supported (Fast Downward's "
            "translator refuses it too); put '(increase (total-cost) ...)' in the action's "
            "top-level effect",
            requirement=":numeric-fluents",
            file=scope.source,
            line=slist.line,
        )
    negated = head == "not"
    target = slist
    if negated:
        if len(rest) != 1:
            raise scope.syntax("'(not ...)' takes exactly one atom", slist.line)
        target = expect_list(rest[0], scope, "the atom to delete")
    atom = read_atom(target, scope)
    if isinstance(atom, Equals):
        raise scope.syntax("'(= ...)' cannot be an effect", target.line)
    return Literal(atom, negated, slist.line)
