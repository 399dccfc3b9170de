"""Immutable syntax tree of the PDDL fragment artiplan reads.

The fragment: ``:strips :typing :equality :negative-preconditions :disjunctive-preconditions
:existential-preconditions :universal-preconditions :quantified-preconditions
:conditional-effects :adl``, with a type hierarchy and constants.

All names are lower-cased at parse time (PDDL is case-insensitive). Variables keep their
leading ``?``. Every node that can be named in an error message carries ``line``, which is
excluded from equality so that trees compare by meaning.
"""

from __future__ import annotations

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
class TypedName:
    """A typed parameter, object or constant: ``?l - link`` or ``l3 - link``."""

    name: str
    type: str = OBJECT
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

    def type_parents(self) -> dict[str, str]:
        """Each type's parent; ``object`` is its own root and is always present."""
        parents = {t.name: t.type for t in self.types}
        parents.setdefault(OBJECT, OBJECT)
        return parents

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
