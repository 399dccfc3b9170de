"""Derived predicates in the validator: the atoms the ``:derived`` rules make true in a state.

VAL's semantics: a derived atom is true iff a rule derives it from the state's other atoms
(negation by failure), with the stratified meaning of recursion and negation
(:mod:`artiplan.pddl.derived`). Computed stratum by stratum as a fixpoint over the plan's
states only; each rule is split at a top-level ``or`` and its ``exists`` variables are
joined with the head's, so candidate bindings come from joins, not from every object.
"""

from __future__ import annotations

from collections.abc import Set as AbstractSet
from dataclasses import dataclass

from artiplan.pddl.derived import strata
from artiplan.pddl.syntax import Domain, Formula, Or, TypedName
from artiplan.validate.compiled import (
    Binder,
    GroundAtom,
    StateView,
    Test,
    World,
    compile_formula,
    generators_of,
    lift_existentials,
)


@dataclass(frozen=True, slots=True)
class _Alternative:
    """One way to derive ``predicate(parameters)``: bindings to try and the test."""

    predicate: str
    parameters: tuple[str, ...]
    binder: Binder
    test: Test


def _alternatives(
    name: str, parameters: tuple[TypedName, ...], condition: Formula, world: World
) -> list[_Alternative]:
    if isinstance(condition, Or):
        return [
            alt for part in condition.parts for alt in _alternatives(name, parameters, part, world)
        ]
    # The head's bindings and those of its existentials are joined together.
    variables, body = lift_existentials(parameters, condition)
    binder = Binder(variables, generators_of(body), world)
    names = tuple(p.name for p in parameters)
    return [_Alternative(name, names, binder, compile_formula(body, world))]


class Derivation:
    """The derived atoms of a state, from the domain's ``:derived`` rules."""

    def __init__(self, domain: Domain, world: World) -> None:
        self.predicates = domain.derived_predicates
        self._world = world
        by_name: dict[str, list[_Alternative]] = {}
        for rule in domain.derived:
            by_name.setdefault(rule.name, []).extend(
                _alternatives(rule.name, rule.parameters, rule.condition, world)
            )
        self._strata = tuple(
            tuple(alt for name in layer for alt in by_name.get(name, ()))
            for layer in strata(domain)
        )

    def derive(self, atoms: AbstractSet[GroundAtom], static: StateView) -> set[GroundAtom]:
        """The derived atoms that hold where ``atoms`` (no derived atom among them) hold."""
        derived: set[GroundAtom] = set()
        static_preds = self._world.static_predicates
        for layer in self._strata:
            changed = bool(layer)
            while changed:
                changed = False
                view = StateView(atoms | derived, static, static_preds)
                for alt in layer:
                    for env in alt.binder.bindings(view, {}):
                        head = (alt.predicate, *(env[p] for p in alt.parameters))
                        if head not in derived and alt.test(view, env):
                            derived.add(head)
                            changed = True
        return derived
