"""Relevance of derived facts: which reached axiom heads some operator or the goal can read.

The fixpoint derives every reachable fact of a derived predicate, but an auxiliary one
(a negated ``exists`` or a ``forall`` compiled into an axiom) is read only where an
operator's precondition or effect condition mentions it. Airport-adl's last problem
derives 466 000 such facts of which the operators read 15 000; giving every one a bit
made every mask a 60 KB integer. As Fast Downward's translator does (``axiom_rules``),
only the facts read by an operator, the goal, or a needed axiom's condition are kept,
with the axiom bindings that derive them.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

from artiplan.grounding.normalize import Conjunction, NormalTask
from artiplan.grounding.reachability import Fact, Reachability, effect_key_variables
from artiplan.pddl.syntax import Atom, Variable


def _derived_atoms(condition: Conjunction, derived: set[str]) -> list[Atom]:
    return [a for a in (*condition.atoms, *condition.negated) if a.predicate in derived]


def _ground(atoms: list[Atom], index: dict[str, int], values: tuple[str, ...]) -> Iterator[Fact]:
    for atom in atoms:
        yield (
            atom.predicate,
            *(values[index[t.name]] if isinstance(t, Variable) else t.name for t in atom.args),
        )


def _read_by_operators(task: NormalTask, reach: Reachability, derived: set[str]) -> set[Fact]:
    """Derived facts some reachable operator binding or effect binding reads."""
    read: set[Fact] = set()
    for ai, action in enumerate(task.actions):
        names = action.parameters + action.hidden
        atoms = _derived_atoms(action.precondition, derived)
        if atoms:
            index = {n: i for i, n in enumerate(names)}
            for values in reach.action_bindings[ai]:
                read.update(_ground(atoms, index, values))
        for ei, effect in enumerate(action.effects):
            atoms = _derived_atoms(effect.condition, derived)
            if not atoms:
                continue
            enames = effect_key_variables(action, ei) + effect.variables
            eindex = {n: i for i, n in enumerate(enames)}
            for key, rests in reach.effect_bindings.get((ai, ei), {}).items():
                for rest in rests:
                    read.update(_ground(atoms, eindex, key + rest))
    for conj in task.goal:
        read.update(_ground(_derived_atoms(conj, derived), {}, ()))
    return read


def prune_derived(task: NormalTask, reach: Reachability) -> Reachability:
    """``reach`` without the derived facts (and their axiom bindings) nothing can read; the
    lazy axioms' bindings derived here, for the heads something reads."""
    derived = set(task.strata)
    if not derived or not task.axioms:
        return reach
    by_head: dict[Fact, list[tuple[int, tuple[str, ...]]]] = {}
    lazy_of: dict[str, list[int]] = {}
    for xi, axiom in enumerate(task.axioms):
        if xi in reach.lazy:
            lazy_of.setdefault(axiom.predicate, []).append(xi)
            continue
        arity = len(axiom.parameters)
        for values in reach.axiom_bindings[xi]:
            by_head.setdefault((axiom.predicate, *values[:arity]), []).append((xi, values))
    needed = _read_by_operators(task, reach, derived)
    # Sorted, and first in first out, so that the ground task does not depend on hashing.
    queue = deque(sorted(needed))
    kept: list[set[tuple[str, ...]]] = [set() for _ in task.axioms]
    lazy_bindings: list[list[tuple[str, ...]]] = [[] for _ in task.axioms]
    derived_heads: set[Fact] = set()
    while queue:
        head = queue.popleft()
        found = by_head.get(head, [])
        if reach.derive is not None:
            for xi in lazy_of.get(head[0], ()):
                answers = reach.derive(xi, head[1:])
                lazy_bindings[xi].extend(answers)
                found = found + [(xi, values) for values in answers]
        if found and head[0] in lazy_of:
            derived_heads.add(head)
        for xi, values in found:
            kept[xi].add(values)
            axiom = task.axioms[xi]
            index = {n: i for i, n in enumerate(axiom.parameters + axiom.hidden)}
            for fact in _ground(_derived_atoms(axiom.condition, derived), index, values):
                if fact not in needed:
                    needed.add(fact)
                    queue.append(fact)
    facts = {f for f in reach.facts if f[0] not in derived or f in needed} | derived_heads
    # The fixpoint's order, not the queue's, for the same reason.
    axiom_bindings = [
        lazy_bindings[xi] if xi in reach.lazy else [v for v in fixpoint if v in kept[xi]]
        for xi, fixpoint in enumerate(reach.axiom_bindings)
    ]
    return Reachability(facts, reach.action_bindings, reach.effect_bindings, axiom_bindings)
