"""Immutable syntax tree of the PDDL fragment artiplan reads.

The fragment is what Fast Downward's translator accepts: ``:strips :typing :equality
:negative-preconditions :disjunctive-preconditions :existential-preconditions
:universal-preconditions :quantified-preconditions :conditional-effects :adl
:derived-predicates :action-costs``, with a type hierarchy, ``either`` types and constants.

All names are lower-cased at parse time (PDDL is case-insensitive). Variables keep their
leading ``?``. Every node that can be named in an error message carries ``line``, which is
excluded from equality so that trees compare by meaning.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import TypeAlias

#: The root type every untyped object and parameter belongs to.
OBJECT = "object"


@dataclass(frozen=True, slots=True)
class Variable:
    """A parameter or quantified variable, e.g. ``?link1``."""

    name: str

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Constant:
    """An object or domain constant, e.g. ``l3``."""

    name: str

    def __str__(self) -> str:
        return self.name


Term: TypeAlias = Variable | Constant


@dataclass(frozen=True, slots=True)
class Either:
    """``(either t1 t2 …)``: the objects of any of the named types."""

    types: tuple[str, ...]

    def __str__(self) -> str:
        return "(either " + " ".join(self.types) + ")"


#: A declared type: one type name, or a union of them.
TypeRef: TypeAlias = str | Either


def type_names(kind: TypeRef) -> tuple[str, ...]:
    """The type names a declared type stands for (one, or the members of an ``either``)."""
    return kind.types if isinstance(kind, Either) else (kind,)


@dataclass(frozen=True, slots=True)
class TypedName:
    """A typed parameter, object or constant: ``?l - link`` or ``l3 - link``."""

    name: str
    type: TypeRef = OBJECT
    line: int = field(default=0, compare=False)


# --- formulas (preconditions, goals, effect conditions) -----------------------------------


@dataclass(frozen=True, slots=True)
class Atom:
    """A predicate applied to terms: ``(angle-joint ?a1 ?joint)``."""

    predicate: str
    args: tuple[Term, ...] = ()
    line: int = field(default=0, compare=False)

    def __str__(self) -> str:
        inner = " ".join([self.predicate, *(str(a) for a in self.args)])
        return f"({inner})"


@dataclass(frozen=True, slots=True)
class Equals:
    """``(= t1 t2)``: both terms denote the same object."""

    left: Term
    right: Term
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Not:
    """Negation of a formula."""

    arg: Formula
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class And:
    """Conjunction; ``And(())`` is the empty (true) condition."""

    parts: tuple[Formula, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Or:
    """Disjunction; ``Or(())`` is false."""

    parts: tuple[Formula, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Imply:
    """``(imply a b)``."""

    antecedent: Formula
    consequent: Formula
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Exists:
    """``(exists (?x - t) body)``."""

    variables: tuple[TypedName, ...]
    body: Formula
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class ForAll:
    """``(forall (?x - t) body)`` as a condition."""

    variables: tuple[TypedName, ...]
    body: Formula
    line: int = field(default=0, compare=False)


Formula: TypeAlias = Atom | Equals | Not | And | Or | Imply | Exists | ForAll

TRUE = And(())


# --- effects -------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Literal:
    """An add effect (``negated=False``) or a delete effect (``negated=True``)."""

    atom: Atom
    negated: bool = False
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class AndEffect:
    """A conjunction of effects."""

    parts: tuple[Effect, ...] = ()
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class ForAllEffect:
    """``(forall (?x - t) effect)``: the effect for every binding of the variables."""

    variables: tuple[TypedName, ...]
    body: Effect
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class When:
    """``(when condition effect)``: a conditional effect."""

    condition: Formula
    effect: Effect
    line: int = field(default=0, compare=False)


Effect: TypeAlias = Literal | AndEffect | ForAllEffect | When


def effect_literals(effect: Effect) -> Iterator[Literal]:
    """Every add and delete literal of ``effect``, under any ``and``/``forall``/``when``."""
    if isinstance(effect, Literal):
        yield effect
    elif isinstance(effect, AndEffect):
        for part in effect.parts:
            yield from effect_literals(part)
    elif isinstance(effect, ForAllEffect):
        yield from effect_literals(effect.body)
    else:
        yield from effect_literals(effect.effect)


# --- action costs (:action-costs) ------------------------------------------------------


@dataclass(frozen=True, slots=True)
class FunctionTerm:
    """A numeric fluent applied to terms: ``(road-length ?from ?to)`` or ``(total-cost)``."""

    name: str
    args: tuple[Term, ...] = ()
    line: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return "(" + " ".join([self.name, *(str(a) for a in self.args)]) + ")"


#: The only numeric fluent an effect may change, as in Fast Downward.
TOTAL_COST = "total-cost"


@dataclass(frozen=True, slots=True)
class Increase:
    """``(increase (total-cost) amount)``: a non-negative integer or a static fluent."""

    amount: int | FunctionTerm
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class FunctionValue:
    """An initial numeric value ``(= (road-length a b) 5)``; arguments are objects."""

    name: str
    args: tuple[str, ...]
    value: int
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Metric:
    """``(:metric minimize (total-cost))``, the one metric of :action-costs."""

    line: int = field(default=0, compare=False)


# --- domain and problem -----------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Predicate:
    """A predicate declaration with typed parameters."""

    name: str
    parameters: tuple[TypedName, ...] = ()
    line: int = field(default=0, compare=False)

    @property
    def arity(self) -> int:
        return len(self.parameters)


@dataclass(frozen=True, slots=True)
class Action:
    """An action schema (operator)."""

    name: str
    parameters: tuple[TypedName, ...]
    precondition: Formula
    effect: Effect
    line: int = field(default=0, compare=False)
    #: The action's ``(increase (total-cost) …)`` effects (summed, as VAL does).
    costs: tuple[Increase, ...] = ()


@dataclass(frozen=True, slots=True)
class DerivedPredicate:
    """``(:derived (name ?x - t …) condition)``: one rule of a derived predicate.

    Several rules of one predicate are alternatives (their disjunction defines it).
    """

    name: str
    parameters: tuple[TypedName, ...]
    condition: Formula
    line: int = field(default=0, compare=False)


@dataclass(frozen=True, slots=True)
class Domain:
    """A parsed domain. ``types`` maps each declared type to its parent type."""

    name: str
    requirements: frozenset[str]
    types: tuple[TypedName, ...]
    constants: tuple[TypedName, ...]
    predicates: tuple[Predicate, ...]
    actions: tuple[Action, ...]
    source: str = field(default="<string>", compare=False)
    #: Numeric fluent declarations (``(:functions …)``), e.g. ``total-cost``.
    functions: tuple[Predicate, ...] = ()
    derived: tuple[DerivedPredicate, ...] = ()

    def type_parents(self) -> dict[str, str]:
        """Each type's parent; ``object`` is its own root and is always present.

        A type declared ``- (either a b)`` has several parents: see :meth:`type_ancestors`;
        here it maps to ``object``.
        """
        parents = {t.name: t.type if isinstance(t.type, str) else OBJECT for t in self.types}
        parents.setdefault(OBJECT, OBJECT)
        return parents

    def type_ancestors(self) -> dict[str, frozenset[str]]:
        """Each declared type with all its ancestors (itself and ``object`` included)."""
        parents = {t.name: type_names(t.type) for t in self.types}
        result: dict[str, frozenset[str]] = {}
        for start in (*parents, OBJECT):
            seen = {start, OBJECT}
            stack = [start]
            while stack:
                for parent in parents.get(stack.pop(), ()):
                    if parent not in seen:
                        seen.add(parent)
                        stack.append(parent)
            result[start] = frozenset(seen)
        return result

    @property
    def derived_predicates(self) -> frozenset[str]:
        """Names of the predicates defined by ``:derived`` rules."""
        return frozenset(d.name for d in self.derived)

    def predicate(self, name: str) -> Predicate | None:
        """The declaration of ``name``, or None."""
        for pred in self.predicates:
            if pred.name == name:
                return pred
        return None

    def action(self, name: str) -> Action | None:
        """The schema called ``name``, or None."""
        for act in self.actions:
            if act.name == name:
                return act
        return None


@dataclass(frozen=True, slots=True)
class Problem:
    """A parsed problem. ``init`` holds ground atoms only (closed-world assumption)."""

    name: str
    domain_name: str
    objects: tuple[TypedName, ...]
    init: tuple[Atom, ...]
    goal: Formula
    requirements: frozenset[str] = frozenset()
    source: str = field(default="<string>", compare=False)
    #: Initial numeric values ``(= (f a …) n)``, e.g. ``(= (total-cost) 0)``.
    values: tuple[FunctionValue, ...] = ()
    metric: Metric | None = None
