"""Why a condition is false: the smallest false sub-formulas, ground, and what holds instead.

Only run after a check failed, so it walks the syntax tree directly instead of the
compiled closures.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from artiplan.pddl.substitution import substitute as substitute_terms
from artiplan.pddl.syntax import (
    And,
    Atom,
    Constant,
    ForAll,
    Formula,
    Imply,
    Variable,
)
from artiplan.pddl.writer import format_formula
from artiplan.validate.compiled import Binder, StateView, World, compile_formula, conjuncts
from artiplan.validate.compiled import counterexample_generators as _falsifiers

#: At most this many atoms are listed under "holds instead".
MAX_INSTEAD = 6


@dataclass(frozen=True, slots=True)
class FalseCondition:
    """One false sub-formula, ground: its text, its domain line, and related true atoms."""

    condition: str
    line: int
    holds_instead: tuple[str, ...] = ()
    binding: tuple[tuple[str, str], ...] = ()  # quantified variables that falsify it

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "condition": self.condition,
            "line": self.line,
            "holds_instead": list(self.holds_instead),
            "binding": dict(self.binding),
        }


def substitute(formula: Formula, env: Mapping[str, str]) -> Formula:
    """``formula`` with the variables bound in ``env`` replaced by their objects."""
    return substitute_terms(formula, {name: Constant(obj) for name, obj in env.items()})


def holds_instead(atom: tuple[str, ...], view: StateView) -> tuple[str, ...]:
    """True atoms of the same predicate that differ from ``atom`` in exactly one argument.

    Of the argument positions, the one with the fewest such atoms wins (ties: all of them):
    for a false ``(angle-joint d90 j2)`` that is j2's actual angle, not every joint at d90.
    """
    groups: dict[int, list[str]] = {}
    for fact in view.of_predicate(atom[0]):
        differing = [i for i, (a, b) in enumerate(zip(fact, atom, strict=True)) if a != b]
        if len(differing) == 1:
            groups.setdefault(differing[0], []).append("(" + " ".join(fact) + ")")
    if not groups:
        return ()
    fewest = min(len(g) for g in groups.values())
    found = sorted(a for g in groups.values() if len(g) == fewest for a in g)
    return tuple(found[:MAX_INSTEAD])


def explain(
    formula: Formula, env: Mapping[str, str], view: StateView, world: World
) -> list[FalseCondition]:
    """The smallest false sub-formulas of ``formula``, which must be false under ``env``."""
    if isinstance(formula, And):
        found = []
        for part in conjuncts(formula):
            if not compile_formula(part, world)(view, dict(env)):
                found += explain(part, env, view, world)
        return found
    if isinstance(formula, Imply):
        return explain(formula.consequent, env, view, world)
    if isinstance(formula, Atom):
        args = tuple(env[t.name] if isinstance(t, Variable) else t.name for t in formula.args)
        key = (formula.predicate, *args)
        text = "(" + " ".join(key) + ")"
        return [FalseCondition(text, formula.line, holds_instead(key, view))]
    if isinstance(formula, ForAll):
        binder = Binder(formula.variables, _falsifiers(formula.body), world)
        body = compile_formula(formula.body, world)
        names = [v.name for v in formula.variables]
        # The first counterexample in name order, so that reports are reproducible.
        falsifying = sorted(
            tuple(b[n] for n in names)
            for b in binder.bindings(view, dict(env))
            if not body(view, b)
        )
        if falsifying:
            pairs = tuple(zip(names, falsifying[0], strict=True))
            inner = explain(formula.body, {**env, **dict(pairs)}, view, world)
            return [
                FalseCondition(f.condition, f.line, f.holds_instead, pairs + f.binding)
                for f in inner
            ]
    return [FalseCondition(format_formula(substitute(formula, env)), formula.line)]
