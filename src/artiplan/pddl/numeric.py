"""Reading the numeric part of :action-costs: ``:functions``, cost effects, values, metric.

The fragment is Fast Downward's: the only fluent an effect changes is ``(total-cost)``, by
``(increase (total-cost) N)`` or by a fluent whose values the problem's ``:init`` fixes
(``(increase (total-cost) (road-length ?from ?to))``), directly in the action's effect
(not under ``when`` or ``forall``); values are non-negative integers; the metric is
``(:metric minimize (total-cost))``. Anything else numeric is :numeric-fluents, refused.
"""

from __future__ import annotations

from artiplan.errors import UnsupportedError
from artiplan.pddl.formulas import (
    Scope,
    expect_list,
    head_of,
    name_of,
    read_effect,
    read_term,
    read_typed_list,
)
from artiplan.pddl.sexpr import SExpr, SList, Token
from artiplan.pddl.syntax import (
    TOTAL_COST,
    AndEffect,
    Effect,
    FunctionTerm,
    FunctionValue,
    Increase,
    Metric,
    Predicate,
)


def _numeric_fluents(what: str, line: int, scope: Scope) -> UnsupportedError:
    return UnsupportedError(
        f"{what} needs :numeric-fluents, which artiplan does not support "
        "(only :action-costs, as in Fast Downward)",
        requirement=":numeric-fluents",
        file=scope.source,
        line=line,
    )


#: The longest number literal read: costs beyond 10¹⁸ mean nothing to any planner, and
#: Python refuses to convert integers of over 4300 digits.
MAX_DIGITS = 18


def read_number(node: SExpr, scope: Scope, what: str) -> int:
    """A non-negative integer literal (Fast Downward refuses fractions and negatives)."""
    if isinstance(node, SList):
        raise scope.syntax(f"expected a number as {what} but found a '(' list", node.line)
    text = node.text
    if text.isascii() and text.lstrip("-").replace(".", "", 1).isdigit() and len(
            text) > MAX_DIGITS:
        raise scope.semantic(f"{what} has {len(text)} characters; numbers have at most "
                             f"{MAX_DIGITS} digits", node.line)
    if text.isascii() and text.isdigit():
        return int(text)
    if text.isascii() and text.lstrip("-").replace(".", "", 1).isdigit():
        if text.startswith("-"):
            raise scope.semantic(f"{what} must not be negative, but is {text}", node.line)
        number = float(text)
        if number.is_integer():
            return int(number)
        raise UnsupportedError(
            f"{what} {text} is fractional; action costs are integers (as in Fast Downward)",
            requirement=":numeric-fluents",
            file=scope.source,
            line=node.line,
        )
    raise scope.syntax(f"expected a number as {what} but found {text!r}", node.line)


def read_functions(node: SList, scope: Scope) -> tuple[Predicate, ...]:
    """``(:functions (total-cost) - number (f ?x - t) …)``: the numeric fluents."""
    result: list[Predicate] = []
    items = node.items[1:]
    i = 0
    while i < len(items):
        item = items[i]
        if isinstance(item, Token):
            if item.text == "-" and i + 1 < len(items):
                kind = items[i + 1]
                if not isinstance(kind, Token) or kind.text != "number":
                    raise UnsupportedError(
                        "a function of an object type needs :object-fluents, which artiplan "
                        "does not support",
                        requirement=":object-fluents",
                        file=scope.source,
                        line=item.line,
                    )
                i += 2
                continue
            if item.text == "-number":
                i += 1
                continue
            raise scope.syntax(
                f"expected a function declaration '(name ?x ...)' but found {item.text!r}",
                item.line,
            )
        name = head_of(item, scope, "a function name")
        params = read_typed_list(
            item.items[1:], scope, variables=True, what=f"'{name}'", placeholders=True
        )
        if any(f.name == name for f in result):
            raise scope.semantic(f"function '{name}' is declared twice", item.line)
        result.append(Predicate(name, params, item.line))
        i += 1
    return tuple(result)


def _function_term(node: SList, scope: Scope) -> FunctionTerm:
    name = head_of(node, scope, "a function name")
    functions = scope.functions or {}
    if name not in functions:
        raise scope.semantic(f"unknown function '{name}'", node.line)
    args = tuple(read_term(arg, scope) for arg in node.items[1:])
    if functions[name] != len(args):
        raise scope.semantic(
            f"function '{name}' takes {functions[name]} argument(s) but is given {len(args)}",
            node.line,
        )
    return FunctionTerm(name, args, node.line)


def read_increase(node: SList, scope: Scope) -> Increase:
    """``(increase (total-cost) N)`` or ``(increase (total-cost) (f ?x …))``."""
    if len(node.items) != 3:
        raise scope.syntax("'(increase (total-cost) amount)' takes exactly two parts", node.line)
    target = node.items[1]
    if not isinstance(target, SList) or head_of(target, scope, "a fluent") != TOTAL_COST:
        raise _numeric_fluents("an increase of a fluent other than (total-cost)", node.line, scope)
    if len(target.items) != 1:
        raise scope.semantic("'(total-cost)' takes no arguments", target.line)
    if scope.functions is not None and TOTAL_COST not in scope.functions:
        raise scope.semantic("'(total-cost)' is not declared in ':functions'", target.line)
    amount = node.items[2]
    if isinstance(amount, SList):
        return Increase(_function_term(amount, scope), node.line)
    return Increase(read_number(amount, scope, "a cost"), node.line)


def read_action_effect(node: SExpr, scope: Scope) -> tuple[Effect, tuple[Increase, ...]]:
    """An action's effect and its cost effects, which sit in its top-level ``and``."""
    slist = expect_list(node, scope, "an effect")
    if slist.items and name_of_head(slist) == "increase":
        return AndEffect((), slist.line), (read_increase(slist, scope),)
    if not slist.items or name_of_head(slist) != "and":
        return read_effect(slist, scope), ()
    parts: list[Effect] = []
    costs: list[Increase] = []
    for item in slist.items[1:]:
        effect, more = read_action_effect(item, scope)
        costs += more
        if not (more and isinstance(effect, AndEffect) and not effect.parts):
            parts.append(effect)
    return AndEffect(tuple(parts), slist.line), tuple(costs)


def name_of_head(node: SList) -> str:
    """The lower-cased first symbol of ``node``, or "" when it is a list."""
    first = node.items[0]
    return first.text if isinstance(first, Token) else ""


def read_value(node: SList, scope: Scope) -> FunctionValue:
    """An initial value ``(= (f a b) 5)``."""
    if len(node.items) != 3 or not isinstance(node.items[1], SList):
        raise scope.syntax("expected '(= (function args) number)'", node.line)
    head = node.items[1]
    name = head_of(head, scope, "a function name")
    if scope.functions is not None and name not in scope.functions:
        raise scope.semantic(f"unknown function '{name}'", head.line)
    args = tuple(name_of(a, scope, "an object") for a in head.items[1:])
    if scope.functions is not None and scope.functions[name] != len(args):
        raise scope.semantic(
            f"function '{name}' takes {scope.functions[name]} argument(s) but is given "
            f"{len(args)}",
            head.line,
        )
    return FunctionValue(name, args, read_number(node.items[2], scope, "a value"), node.line)


def read_metric(node: SList, scope: Scope) -> Metric:
    """``(:metric minimize (total-cost))``; any other metric is :numeric-fluents."""
    items = node.items
    direction = items[1] if len(items) == 3 else None
    target = items[2] if len(items) == 3 else None
    if (
        isinstance(direction, Token)
        and direction.text == "minimize"
        and isinstance(target, SList)
        and len(target.items) == 1
        and name_of_head(target) == TOTAL_COST
    ):
        return Metric(node.line)
    raise _numeric_fluents("a metric other than '(minimize (total-cost))'", node.line, scope)
