"""Derived predicates (``:derived``): where they may appear, and their strata.

A derived atom is false unless a rule derives it (negation by failure), so a rule may use
another derived predicate negatively only if that predicate is complete first: the
predicates are split into strata, each depending positively on its own stratum and lower
ones, negatively only on lower ones (PDDL 2.2's stratification, which Fast Downward and
VAL require). Polarity is read in negation normal form: ``imply`` flips its antecedent,
quantifiers keep it.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from artiplan.errors import PDDLSemanticError
from artiplan.pddl.syntax import (
    And,
    Atom,
    Domain,
    Equals,
    Exists,
    ForAll,
    Formula,
    Imply,
    Not,
    Or,
    effect_literals,
)

#: ``p -> {(q, positive)}``: the predicates a rule for ``p`` reads, with their polarity.
Dependencies = Mapping[str, set[tuple[str, bool]]]


def atom_polarities(formula: Formula, positive: bool = True) -> Iterator[tuple[Atom, bool]]:
    """Every atom of ``formula`` with its polarity in negation normal form."""
    if isinstance(formula, Atom):
        yield formula, positive
    elif isinstance(formula, Not):
        yield from atom_polarities(formula.arg, not positive)
    elif isinstance(formula, And | Or):
        for part in formula.parts:
            yield from atom_polarities(part, positive)
    elif isinstance(formula, Imply):
        yield from atom_polarities(formula.antecedent, not positive)
        yield from atom_polarities(formula.consequent, positive)
    elif isinstance(formula, Exists | ForAll):
        yield from atom_polarities(formula.body, positive)
    elif not isinstance(formula, Equals):  # pragma: no cover - no other formula kinds
        raise TypeError(f"not a formula: {formula!r}")


def stratify(dependencies: Dependencies) -> dict[str, int] | list[str]:
    """Each predicate's stratum (0 = lowest), or a cycle through a negative dependency.

    Strata are the longest paths in the dependency graph where a negative edge counts 1 and
    a positive one 0; they exist iff no cycle has a negative edge (with n predicates a
    stratum above n - 1 can only come from such a cycle).
    """
    names = sorted(dependencies)
    stratum = dict.fromkeys(names, 0)
    changed = True
    # Every change raises a stratum by at least 1; without a negative cycle none exceeds
    # n - 1, so the loop ends either way.
    while changed:
        changed = False
        for name in names:
            for other, positive in dependencies[name]:
                if other not in stratum:
                    continue
                needed = stratum[other] + (0 if positive else 1)
                if needed > stratum[name]:
                    if needed >= len(names):
                        return _negative_cycle(dependencies)
                    stratum[name] = needed
                    changed = True
    return stratum


def _negative_cycle(dependencies: Dependencies) -> list[str]:
    """A cycle ``a -> b -> … -> a`` whose first edge is negative, as names."""
    for name in sorted(dependencies):
        for other, positive in sorted(dependencies[name]):
            if not positive:
                path = _path(dependencies, other, name)
                if path is not None:
                    return [name, *path]
    return []  # pragma: no cover - only called when such a cycle exists


def _path(dependencies: Dependencies, source: str, target: str) -> list[str] | None:
    """Some dependency path ``source … target`` (breadth first), or None."""
    parent: dict[str, str | None] = {source: None}
    queue = [source]
    for node in queue:
        if node == target:
            path: list[str] = []
            current: str | None = node
            while current is not None:
                path.append(current)
                current = parent[current]
            return path[::-1]
        for other, _ in sorted(dependencies.get(node, ())):
            if other not in parent:
                parent[other] = node
                queue.append(other)
    return None


def dependencies(domain: Domain) -> dict[str, set[tuple[str, bool]]]:
    """The derived predicates each derived predicate reads, with polarity."""
    derived = domain.derived_predicates
    result: dict[str, set[tuple[str, bool]]] = {name: set() for name in derived}
    for rule in domain.derived:
        for atom, positive in atom_polarities(rule.condition):
            if atom.predicate in derived:
                result[rule.name].add((atom.predicate, positive))
    return result


def strata(domain: Domain) -> tuple[tuple[str, ...], ...]:
    """The derived predicates stratum by stratum, lowest first (the domain must be checked)."""
    found = stratify(dependencies(domain))
    if isinstance(found, list):
        raise PDDLSemanticError(
            "derived predicates are not stratified", file=domain.source
        )  # pragma: no cover - check_derived refuses such domains at parse time
    layers: dict[int, list[str]] = {}
    for name, layer in found.items():
        layers.setdefault(layer, []).append(name)
    return tuple(tuple(sorted(layers[k])) for k in sorted(layers))


def check_derived(domain: Domain) -> None:
    """PDDLSemanticError unless derived predicates are only derived and are stratified."""
    derived = domain.derived_predicates
    for action in domain.actions:
        for literal in effect_literals(action.effect):
            if literal.atom.predicate in derived:
                raise PDDLSemanticError(
                    f"derived predicate '{literal.atom.predicate}' appears in an effect of "
                    f"action '{action.name}' (derived predicates are never changed by actions)",
                    file=domain.source,
                    line=literal.line or action.line,
                )
    found = stratify(dependencies(domain))
    if isinstance(found, list):
        rule = next(r for r in domain.derived if r.name == found[0])
        raise PDDLSemanticError(
            "derived predicates are not stratified: "
            + " -> ".join(f"'{name}'" for name in found)
            + " depends on itself through a negation",
            file=domain.source,
            line=rule.line,
        )
