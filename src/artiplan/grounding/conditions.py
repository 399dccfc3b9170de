"""Conditions to disjunctions of literal conjunctions, without a DNF explosion.

As in Fast Downward's translator (``normalize.py``), a condition that would be too large
in disjunctive normal form is not expanded: a universal sub-condition whose expansion over
the objects would multiply disjuncts becomes ``(not @subN(free variables))`` with the
auxiliary derived predicate ``@subN :- exists vars: (not body)``, and a conjunction whose
product of disjuncts passes :data:`MAX_DISJUNCTS` replaces its disjunctive parts by
auxiliary derived predicates, one rule per disjunct. Small disjunctions are still split
into operator copies (cheaper to search than axioms), and conjunctive universal
conditions are still expanded over the objects (heuristics see their atoms).
Existential variables become extra (hidden) variables of the enclosing rule.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from artiplan.errors import UnsupportedError
from artiplan.pddl.substitution import free_variables, substitute
from artiplan.pddl.syntax import (
    And,
    Atom,
    Constant,
    Equals,
    Exists,
    ForAll,
    Formula,
    Imply,
    Not,
    Or,
    Term,
    TypedName,
    TypeRef,
    Variable,
)

#: A conjunction whose DNF would have more disjuncts than this gets auxiliary axioms.
MAX_DISJUNCTS = 64

#: A universal condition over more combinations than this is never expanded.
MAX_EXPANSION = 4096

#: Prefix of auxiliary derived predicates (``@`` cannot start a PDDL name).
AUXILIARY = "@sub"


def type_predicate(kind: TypeRef) -> str:
    """The static unary predicate for a type (``:`` cannot occur in PDDL names)."""
    return f"type:{kind}"


@dataclass(frozen=True, slots=True)
class Conjunction:
    """A conjunction of literals: positive atoms, negated atoms, (in)equalities."""

    atoms: tuple[Atom, ...] = ()
    negated: tuple[Atom, ...] = ()
    equal: tuple[tuple[Term, Term], ...] = ()
    distinct: tuple[tuple[Term, Term], ...] = ()

    def variables(self) -> set[str]:
        """Every variable the conjunction mentions."""
        names: set[str] = set()
        for atom in (*self.atoms, *self.negated):
            names.update(t.name for t in atom.args if isinstance(t, Variable))
        for left, right in (*self.equal, *self.distinct):
            names.update(t.name for t in (left, right) if isinstance(t, Variable))
        return names


@dataclass(frozen=True, slots=True)
class NormalAxiom:
    """One rule of a derived predicate: ``predicate(parameters)`` where ``condition`` holds.

    ``hidden`` are the rule's existential variables. Auxiliary predicates (``@sub…``) are
    made here; the domain's ``:derived`` rules become NormalAxioms too.
    """

    predicate: str
    parameters: tuple[str, ...]
    hidden: tuple[str, ...]
    condition: Conjunction


#: One disjunct: the new (existential) variables it binds, and its literals.
Disjunct = tuple[tuple[TypedName, ...], tuple[Formula, ...]]


def conjunction(variables: Sequence[TypedName], literals: Sequence[Formula]) -> Conjunction | None:
    """Literals (plus type atoms for ``variables``) as a Conjunction; None if trivially false."""
    atoms: list[Atom] = [Atom(type_predicate(v.type), (Variable(v.name),)) for v in variables]
    negated: list[Atom] = []
    equal: list[tuple[Term, Term]] = []
    distinct: list[tuple[Term, Term]] = []
    for lit in literals:
        positive = not isinstance(lit, Not)
        inner = lit.arg if isinstance(lit, Not) else lit
        if isinstance(inner, Equals):
            pair = (inner.left, inner.right)
            if isinstance(inner.left, Constant) and isinstance(inner.right, Constant):
                if (inner.left == inner.right) != positive:
                    return None
                continue
            (equal if positive else distinct).append(pair)
        elif isinstance(inner, Atom):
            (atoms if positive else negated).append(inner)
    if set(atoms) & set(negated):
        return None
    return Conjunction(
        tuple(dict.fromkeys(atoms)), tuple(dict.fromkeys(negated)), tuple(equal), tuple(distinct)
    )


class ConditionNormalizer:
    """Turns formulas into disjuncts, collecting the auxiliary axioms it introduces.

    ``types`` passed to :meth:`dnf` maps every variable in scope to its type, so that an
    auxiliary predicate can type its parameters.
    """

    def __init__(self, objects_by_type: Mapping[TypeRef, tuple[str, ...]], source: str) -> None:
        self.objects_by_type = objects_by_type
        self.source = source
        self.fresh = itertools.count()
        self.auxiliaries = itertools.count()
        self.axioms: list[NormalAxiom] = []

    def rename(self, names: Sequence[TypedName]) -> tuple[tuple[TypedName, ...], dict[str, Term]]:
        """Fresh names for quantified variables, so they never clash with parameters."""
        renamed = tuple(TypedName(f"{n.name}#{next(self.fresh)}", n.type, n.line) for n in names)
        return renamed, {o.name: Variable(r.name) for o, r in zip(names, renamed, strict=True)}

    def objects_of(self, kind: TypeRef, line: int) -> tuple[str, ...]:
        if kind not in self.objects_by_type:
            raise UnsupportedError(f"unknown type '{kind}'", file=self.source, line=line)
        return self.objects_by_type[kind]

    def dnf(
        self, formula: Formula, positive: bool, types: Mapping[str, TypeRef]
    ) -> list[Disjunct]:
        """Disjuncts of ``formula`` (negated when not ``positive``)."""
        if isinstance(formula, Atom | Equals):
            return [((), (formula if positive else Not(formula, formula.line),))]
        if isinstance(formula, Not):
            return self.dnf(formula.arg, not positive, types)
        if isinstance(formula, Imply):
            as_or = Or((Not(formula.antecedent), formula.consequent), formula.line)
            return self.dnf(as_or, positive, types)
        if isinstance(formula, And | Or):
            parts = [self.dnf(p, positive, types) for p in formula.parts]
            if isinstance(formula, And) != positive:
                return [d for part in parts for d in part]
            return self._product(formula, parts, positive, types)
        if isinstance(formula, Exists) == positive:
            renamed, mapping = self.rename(formula.variables)
            inner = {**types, **{v.name: v.type for v in renamed}}
            body = substitute(formula.body, mapping)
            return [(renamed + v, lits) for v, lits in self.dnf(body, positive, inner)]
        return self._universal(formula, positive, types)

    def _product(
        self,
        formula: And | Or,
        parts: list[list[Disjunct]],
        positive: bool,
        types: Mapping[str, TypeRef],
    ) -> list[Disjunct]:
        size = 1
        for part in parts:
            size *= len(part)
        if size > MAX_DISJUNCTS:
            parts = [
                part if len(part) == 1 else [self._auxiliary(sub, positive, types, part)]
                for sub, part in zip(formula.parts, parts, strict=True)
            ]
        result: list[Disjunct] = [((), ())]
        for part in parts:
            result = [(v1 + v2, l1 + l2) for v1, l1 in result for v2, l2 in part]
        return result

    def estimate(self, formula: Formula, positive: bool) -> int:
        """How many disjuncts :meth:`dnf` gives, capped just above :data:`MAX_DISJUNCTS`."""
        cap = MAX_DISJUNCTS + 1
        if isinstance(formula, Atom | Equals):
            return 1
        if isinstance(formula, Not):
            return self.estimate(formula.arg, not positive)
        if isinstance(formula, Imply):
            return self.estimate(Or((Not(formula.antecedent), formula.consequent)), positive)
        if isinstance(formula, And | Or):
            counts = [self.estimate(p, positive) for p in formula.parts]
            if isinstance(formula, And) != positive:
                return min(sum(counts), cap)
            product = 1
            for count in counts:
                product = min(product * count, cap)
            return product if product <= MAX_DISJUNCTS else 1  # else: auxiliary axioms
        per_binding = self.estimate(formula.body, positive)
        if isinstance(formula, Exists) == positive:
            return per_binding
        combinations = self._combinations(formula)
        if combinations <= MAX_EXPANSION and (
            per_binding == 1 or int(per_binding**combinations) <= MAX_DISJUNCTS
        ):
            return int(per_binding**combinations)
        return 1

    def _combinations(self, formula: Exists | ForAll) -> int:
        combinations = 1
        for v in formula.variables:
            combinations *= len(self.objects_of(v.type, formula.line))
        return combinations

    def _universal(
        self, formula: Exists | ForAll, positive: bool, types: Mapping[str, TypeRef]
    ) -> list[Disjunct]:
        """A condition true for every binding: expanded when small, else an axiom."""
        combinations = self._combinations(formula)
        per_binding = self.estimate(formula.body, positive)
        # Expansion multiplies disjuncts: per_binding ** combinations of them.
        if combinations <= MAX_EXPANSION and (
            per_binding == 1 or int(per_binding**combinations) <= MAX_DISJUNCTS
        ):
            domains = [self.objects_of(v.type, formula.line) for v in formula.variables]
            instances = tuple(
                substitute(
                    formula.body,
                    {v.name: Constant(o) for v, o in zip(formula.variables, combo, strict=True)},
                )
                for combo in itertools.product(*domains)
            )
            whole: Formula = (
                And(instances, formula.line)
                if isinstance(formula, ForAll)
                else Or(instances, formula.line)
            )
            return self.dnf(whole, positive, types)
        # forall x: phi  ==  not exists x: not phi; the existential is the axiom's body.
        body = Not(formula.body, formula.line) if positive else formula.body
        counter = Exists(formula.variables, body, formula.line)
        atom = self._auxiliary(counter, True, types, None)
        return [((), (Not(atom[1][0], formula.line),))]

    def _auxiliary(
        self,
        formula: Formula,
        positive: bool,
        types: Mapping[str, TypeRef],
        disjuncts: list[Disjunct] | None,
    ) -> Disjunct:
        """A new derived predicate for ``formula`` (in polarity ``positive``), as a literal."""
        free = sorted(free_variables(formula))
        name = f"{AUXILIARY}{next(self.auxiliaries)}"
        head = tuple(TypedName(v, types[v]) for v in free)
        if disjuncts is None:
            disjuncts = self.dnf(formula, positive, types)
        for extra, literals in disjuncts:
            condition = conjunction(head + extra, literals)
            if condition is not None:
                self.axioms.append(
                    NormalAxiom(name, tuple(free), tuple(v.name for v in extra), condition)
                )
        return ((), (Atom(name, tuple(Variable(v) for v in free)),))
