"""Formulas and effects compiled to closures, and quantifier bindings found by joins.

A compiled formula is ``test(view, env) -> bool``; a compiled effect is
``collect(view, env, adds, deletes)``. ``env`` maps variable names to objects. A
quantifier does not enumerate the product of its variables' types when its condition has
positive atoms: it joins those atoms against the state (``StateView.matching``), so the
macro domain's ``forall (?js ?a5 ?a6 ?a7 ?a8)`` costs a few lookups, not 24⁴ bindings.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass

from artiplan.errors import TooLargeError
from artiplan.pddl.substitution import free_variables
from artiplan.pddl.syntax import (
    And,
    AndEffect,
    Atom,
    Constant,
    Effect,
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

GroundAtom = tuple[str, ...]
Env = dict[str, str]


class StateView:
    """A state with per-(predicate, position, value) indexes, built lazily for joins."""

    __slots__ = ("_by_pred", "_fluent", "_index", "_static", "_static_preds", "atoms")

    def __init__(
        self,
        atoms: AbstractSet[GroundAtom],
        static: StateView | None = None,
        static_preds: frozenset[str] = frozenset(),
        fluent: Mapping[str, AbstractSet[GroundAtom]] | None = None,
    ) -> None:
        self.atoms = atoms
        # Static predicates hold the same atoms in every state: their indexes live in one
        # shared view built once, not rebuilt for each state.
        self._static = static
        self._static_preds = static_preds
        # An executing plan keeps its fluent atoms by predicate, so no view scans the state.
        self._fluent = fluent
        self._by_pred: dict[str, list[GroundAtom]] | None = None
        self._index: dict[tuple[str, int], dict[str, list[GroundAtom]]] = {}

    def of_predicate(self, pred: str) -> list[GroundAtom]:
        """Every atom of ``pred`` in the state."""
        if self._static is not None and pred in self._static_preds:
            return self._static.of_predicate(pred)
        if self._fluent is not None:
            if self._by_pred is None:
                self._by_pred = {}
            found = self._by_pred.get(pred)
            if found is None:
                found = self._by_pred[pred] = list(self._fluent.get(pred, ()))
            return found
        if self._by_pred is None:
            by_pred: dict[str, list[GroundAtom]] = {}
            for atom in self.atoms:
                by_pred.setdefault(atom[0], []).append(atom)
            self._by_pred = by_pred
        return self._by_pred.get(pred, [])

    def matching(self, pred: str, position: int, value: str) -> list[GroundAtom]:
        """Atoms of ``pred`` whose argument ``position`` (1-based, as in the tuple) is ``value``."""
        if self._static is not None and pred in self._static_preds:
            return self._static.matching(pred, position, value)
        key = (pred, position)
        table = self._index.get(key)
        if table is None:
            table = {}
            for atom in self.of_predicate(pred):
                table.setdefault(atom[position], []).append(atom)
            self._index[key] = table
        return table.get(value, [])


@dataclass(frozen=True, slots=True)
class World:
    """What compiled code needs to know: the objects of each type and the static predicates."""

    objects_of_type: Mapping[TypeRef, tuple[str, ...]]
    #: object -> its types and all their ancestors (and the ``either`` types it is in)
    object_types: Mapping[str, frozenset[TypeRef]]
    static_predicates: frozenset[str]


Test = Callable[[StateView, Env], bool]
Collect = Callable[[StateView, Env, set[GroundAtom], set[GroundAtom]], None]


def ground(atom: Atom, env: Mapping[str, str]) -> GroundAtom:
    """The ground tuple of ``atom`` under ``env``."""
    args = (env[t.name] if isinstance(t, Variable) else t.name for t in atom.args)
    return (atom.predicate, *args)


def term_value(term: Term, env: Mapping[str, str]) -> str:
    """The object a term denotes under ``env``."""
    return env[term.name] if isinstance(term, Variable) else term.name


def conjuncts(formula: Formula) -> list[Formula]:
    """The parts of nested conjunctions, flattened."""
    if isinstance(formula, And):
        return [p for part in formula.parts for p in conjuncts(part)]
    return [formula]


def lift_existentials(
    variables: tuple[TypedName, ...], body: Formula
) -> tuple[tuple[TypedName, ...], Formula]:
    """``∃x̄ (A ∧ ∃ȳ B)`` as ``∃x̄ȳ (A ∧ B)``: one join over all the atoms of A and B.

    Otherwise a conjunct ``(exists (?q) (exists (?m) …))`` (IPC optical-telegraphs) is tried
    for every binding of ``x̄`` the atoms of A allow and enumerates ``?q`` and ``?m`` by
    type. A part is lifted only when its variables are new names free nowhere else.
    """
    names = {v.name for v in variables}
    parts = conjuncts(body)
    i = 0
    while i < len(parts):
        part = parts[i]
        new = [v.name for v in part.variables] if isinstance(part, Exists) else []
        others = set().union(*(free_variables(p) for j, p in enumerate(parts) if j != i))
        if (isinstance(part, Exists) and len(set(new)) == len(new)
                and not set(new) & (names | others)):
            variables += part.variables
            names |= set(new)
            parts[i:i + 1] = conjuncts(part.body)
        else:
            i += 1
    return variables, parts[0] if len(parts) == 1 else And(tuple(parts))


def _atom_test(atom: Atom) -> Test:
    pred = atom.predicate
    spec = tuple((isinstance(t, Variable), t.name) for t in atom.args)
    if not any(is_var for is_var, _ in spec):
        key = (pred, *(name for _, name in spec))
        return lambda view, env: key in view.atoms
    if len(spec) == 2:
        (v0, n0), (v1, n1) = spec
        return lambda view, env: (
            pred,
            env[n0] if v0 else n0,
            env[n1] if v1 else n1,
        ) in view.atoms
    return lambda view, env: (pred, *(env[n] if v else n for v, n in spec)) in view.atoms


def compile_formula(formula: Formula, world: World) -> Test:
    """A closure that decides ``formula`` in a state under a variable binding."""
    if isinstance(formula, Atom):
        return _atom_test(formula)
    if isinstance(formula, Equals):
        left, right = formula.left, formula.right
        return lambda view, env: term_value(left, env) == term_value(right, env)
    if isinstance(formula, Not):
        inner = compile_formula(formula.arg, world)
        return lambda view, env: not inner(view, env)
    if isinstance(formula, And):
        parts = tuple(compile_formula(p, world) for p in conjuncts(formula))
        return lambda view, env: all(p(view, env) for p in parts)
    if isinstance(formula, Or):
        alternatives = tuple(compile_formula(p, world) for p in formula.parts)
        return lambda view, env: any(p(view, env) for p in alternatives)
    if isinstance(formula, Imply):
        ante = compile_formula(formula.antecedent, world)
        cons = compile_formula(formula.consequent, world)
        return lambda view, env: not ante(view, env) or cons(view, env)
    if isinstance(formula, Exists):
        variables, lifted = lift_existentials(formula.variables, formula.body)
        binder = Binder(variables, generators_of(lifted), world)
        body = compile_formula(lifted, world)
        return lambda view, env: any(body(view, b) for b in binder.bindings(view, env))
    if not isinstance(formula, ForAll):
        raise TypeError(f"not a formula: {formula!r}")
    binder = Binder(formula.variables, counterexample_generators(formula.body), world)
    body = compile_formula(formula.body, world)
    return lambda view, env: all(body(view, b) for b in binder.bindings(view, env))


def generators_of(condition: Formula) -> list[Atom]:
    """Positive atoms every satisfying binding makes true (the conjuncts that are atoms)."""
    return [p for p in conjuncts(condition) if isinstance(p, Atom)]


def counterexample_generators(body: Formula) -> list[Atom]:
    """Atoms true in every binding that falsifies ``body`` (so only those need checking)."""
    if isinstance(body, Imply):
        return generators_of(body.antecedent)
    if isinstance(body, Or):
        return [p.arg for p in body.parts if isinstance(p, Not) and isinstance(p.arg, Atom)]
    if isinstance(body, Not) and isinstance(body.arg, Atom):
        return [body.arg]
    return []


@dataclass(frozen=True, slots=True)
class _Level:
    """One join of a :class:`Binder`: positions known beforehand, positions it binds."""

    predicate: str
    fixed: tuple[tuple[int, str | None, str | None], ...]  # (position, constant, variable)
    binds: tuple[tuple[int, str, TypeRef, bool], ...]  # (position, variable, type, first use)


#: The most bindings a quantifier tries per evaluation when no state atom narrows them (a
#: few seconds of Python); ``forall (?a ?b ?c ?d)`` over 60 objects would try 13 million.
MAX_BINDINGS = 1_000_000


class Binder:
    """Enumerates bindings of quantified variables: joins over generator atoms, then types.

    Every binding it yields extends ``env``, has well-typed values, and every binding that
    makes all generator atoms true is among them; the caller still tests the full formula.
    """

    def __init__(self, variables: Sequence[TypedName], generators: list[Atom], world: World):
        self.variables = tuple(variables)
        self.world = world
        names = {v.name for v in variables}
        self._types = {v.name: v.type for v in variables}
        # Greedy order: next the atom with the most arguments already bound.
        useful = [a for a in generators if any(t.name in names for t in a.args)]
        ordered: list[Atom] = []
        bound: set[str] = set()
        while useful:
            best = max(
                useful,
                key=lambda a: sum(
                    isinstance(t, Constant) or t.name not in names or t.name in bound
                    for t in a.args
                ),
            )
            useful.remove(best)
            ordered.append(best)
            bound |= {t.name for t in best.args if t.name in names}
        self._rest = tuple(v for v in variables if v.name not in bound)
        self._names = names
        self._plan = tuple(self._level(atom, ordered[:k], names) for k, atom in enumerate(ordered))

    def _level(self, atom: Atom, earlier: list[Atom], names: set[str]) -> _Level:
        """Which positions of ``atom`` are known before it is joined, and which it binds."""
        known = {t.name for a in earlier for t in a.args if t.name in names}
        fixed: list[tuple[int, str | None, str | None]] = []
        binds: list[tuple[int, str, TypeRef, bool]] = []
        for pos, term in enumerate(atom.args, 1):
            if isinstance(term, Constant):
                fixed.append((pos, term.name, None))
            elif term.name not in names or term.name in known:
                fixed.append((pos, None, term.name))
            else:
                first = all(var != term.name for _, var, _, _ in binds)
                binds.append((pos, term.name, self._types[term.name], first))
        return _Level(atom.predicate, tuple(fixed), tuple(binds))

    def bindings(self, view: StateView, env: Env) -> Iterator[Env]:
        """Candidate bindings, each a new dict extending ``env``."""
        # A quantified variable shadows an outer one of the same name.
        outer = {k: v for k, v in env.items() if k not in self._names}
        yield from self._join(0, view, outer)

    def _join(self, i: int, view: StateView, env: Env) -> Iterator[Env]:
        if i == len(self._plan):
            yield from self._products(view, env)
            return
        level = self._plan[i]
        fixed = [(pos, env[var] if var else const) for pos, const, var in level.fixed]
        if fixed:
            candidates = view.matching(level.predicate, fixed[0][0], str(fixed[0][1]))
            rest = fixed[1:]
        else:
            candidates = view.of_predicate(level.predicate)
            rest = []
        types = self.world.object_types
        for fact in candidates:
            if rest and any(fact[pos] != value for pos, value in rest):
                continue
            extended = dict(env)
            for pos, var, kind, first in level.binds:
                value = fact[pos]
                if first:
                    if kind not in types.get(value, ()):
                        break
                    extended[var] = value
                elif extended[var] != value:
                    break
            else:
                yield from self._join(i + 1, view, extended)

    def _products(self, view: StateView, env: Env) -> Iterator[Env]:
        if not self._rest:
            yield env
            return
        domains = [self.world.objects_of_type.get(v.type, ()) for v in self._rest]
        if math.prod(len(d) for d in domains) > MAX_BINDINGS:
            names = " ".join(v.name for v in self._rest)
            raise TooLargeError(
                f"refused: the quantifier over {names} (line {self._rest[0].line}) would try "
                f"{math.prod(len(d) for d in domains):,} bindings that the state does not "
                f"narrow down; the limit is {MAX_BINDINGS:,}")
        for values in itertools.product(*domains):
            extended = dict(env)
            extended.update(zip((v.name for v in self._rest), values, strict=True))
            yield extended


def compile_effect(effect: Effect, world: World) -> Collect:
    """A closure that adds the effect's ground add and delete atoms to two sets."""
    if isinstance(effect, Literal):
        atom = effect.atom
        if effect.negated:
            return lambda view, env, adds, dels: dels.add(ground(atom, env))
        return lambda view, env, adds, dels: adds.add(ground(atom, env))
    if isinstance(effect, AndEffect):
        parts = tuple(compile_effect(p, world) for p in effect.parts)

        def collect_all(
            view: StateView, env: Env, adds: set[GroundAtom], dels: set[GroundAtom]
        ) -> None:
            for part in parts:
                part(view, env, adds, dels)

        return collect_all
    if isinstance(effect, ForAllEffect):
        body = effect.body
        generators = generators_of(body.condition) if isinstance(body, When) else []
        binder = Binder(effect.variables, generators, world)
        inner = compile_effect(body, world)

        def collect_each(
            view: StateView, env: Env, adds: set[GroundAtom], dels: set[GroundAtom]
        ) -> None:
            for binding in binder.bindings(view, env):
                inner(view, binding, adds, dels)

        return collect_each
    condition = compile_formula(effect.condition, world)
    then = compile_effect(effect.effect, world)

    def collect_when(
        view: StateView, env: Env, adds: set[GroundAtom], dels: set[GroundAtom]
    ) -> None:
        # The condition reads the state before the action, like every other condition.
        if condition(view, env):
            then(view, env, adds, dels)

    return collect_when
