"""VAL's semantics for sequential plans, over ground atoms: the :class:`Simulator`.

A state is a frozenset of ground atoms ``("pred", "arg1", …)`` (closed world). Applying a
ground action reads every condition — its precondition and the conditions of its
conditional effects — in the state before the action, then removes the deletes and adds
the adds, so an atom both deleted and added stays true (as in VAL, which applies the
delete list first). Only the plan's own actions are grounded; quantifiers are evaluated
by joins (see :mod:`artiplan.validate.compiled`). Derived atoms are part of every state,
recomputed after each step (:mod:`artiplan.validate.derived`). A step's cost is its
``(increase (total-cost) …)`` amounts; a fluent amount without an initial value makes the
step fail, as VAL's "undefined expression" does.
"""

from __future__ import annotations

from dataclasses import dataclass

from artiplan.errors import ArtiplanError
from artiplan.pddl.syntax import (
    TOTAL_COST,
    Action,
    Atom,
    Domain,
    Problem,
    TypeRef,
    effect_literals,
)
from artiplan.pddl.typesets import objects_by_type
from artiplan.plan import PlanStep
from artiplan.validate.compiled import (
    Binder,
    Collect,
    Env,
    GroundAtom,
    StateView,
    Test,
    World,
    compile_effect,
    compile_formula,
    generators_of,
)
from artiplan.validate.costs import UndefinedValueError, action_cost, initial_values
from artiplan.validate.derived import Derivation

State = frozenset[GroundAtom]


class InvalidStepError(ArtiplanError):
    """A plan step that cannot be applied: ``kind`` says why (see :data:`STEP_ERRORS`)."""

    exit_code = 1

    def __init__(self, message: str, *, step: PlanStep, kind: str) -> None:
        super().__init__(message, line=step.line or None)
        self.step = step
        self.kind = kind


#: The kinds of :class:`InvalidStepError`.
STEP_ERRORS = (
    "unknown-action",
    "wrong-arity",
    "unknown-object",
    "type-mismatch",
    "precondition",
    "undefined-value",
)


@dataclass(frozen=True, slots=True)
class _Schema:
    action: Action
    parameters: tuple[str, ...]
    types: tuple[TypeRef, ...]
    precondition: Test
    effect: Collect
    binder: Binder


def _ground_init(atom: Atom) -> GroundAtom:
    return (atom.predicate, *(t.name for t in atom.args))


class Simulator:
    """Initial state, goal test, applicability and successors of a (domain, problem) task."""

    def __init__(self, domain: Domain, problem: Problem) -> None:
        self.domain = domain
        self.problem = problem
        #: Object name -> declared type; domain constants first, as VAL lists them.
        self.objects: dict[str, TypeRef] = {}
        for typed in (*domain.constants, *problem.objects):
            self.objects.setdefault(typed.name, typed.type)
        of_type = objects_by_type(domain, problem)
        kinds: dict[str, set[TypeRef]] = {name: set() for name in self.objects}
        for kind, members in of_type.items():
            for name in members:
                kinds[name].add(kind)
        object_types = {name: frozenset(found) for name, found in kinds.items()}
        fluent = {e.atom.predicate for a in domain.actions for e in effect_literals(a.effect)}
        derived = domain.derived_predicates
        static = frozenset(p.name for p in domain.predicates) - fluent - derived
        self.world = World(of_type, object_types, static)
        #: The static atoms, indexed once for all states.
        self.static_view = StateView(
            frozenset(_ground_init(a) for a in problem.init if a.predicate in static)
        )
        self.derivation = Derivation(domain, self.world) if domain.derived else None
        self._init: State = self.with_derived(frozenset(_ground_init(a) for a in problem.init))
        self._schemas = {a.name: self._compile(a) for a in domain.actions}
        self._goal = compile_formula(problem.goal, self.world)
        self._values = initial_values(problem)
        #: VAL's value of the metric before the plan: total-cost's initial value (0 if unset).
        self.initial_cost = self._values.get((TOTAL_COST,), 0)

    def with_derived(self, state: State) -> State:
        """``state`` with its derived atoms recomputed from the others."""
        if self.derivation is None:
            return state
        derived = self.derivation.predicates
        base = frozenset(a for a in state if a[0] not in derived)
        return base | self.derivation.derive(base, self.static_view)

    def step_cost(self, step: PlanStep) -> int:
        """What ``step`` adds to total-cost; InvalidStepError if a fluent has no value."""
        action, env = self.bind(step)
        try:
            return action_cost(action, env, self._values)
        except UndefinedValueError as exc:
            raise InvalidStepError(
                f"the cost of {step} is {exc}, which has no value in the initial state",
                step=step,
                kind="undefined-value",
            ) from None

    def _compile(self, action: Action) -> _Schema:
        return _Schema(
            action,
            tuple(p.name for p in action.parameters),
            tuple(p.type for p in action.parameters),
            compile_formula(action.precondition, self.world),
            compile_effect(action.effect, self.world),
            Binder(action.parameters, generators_of(action.precondition), self.world),
        )

    def view(self, state: State) -> StateView:
        """``state`` with lazily built indexes (static predicates share one index)."""
        return StateView(state, self.static_view, self.world.static_predicates)

    def initial_state(self) -> State:
        """The problem's initial state."""
        return self._init

    def goal_holds(self, state: State) -> bool:
        """Whether the goal formula is true in ``state``."""
        return self._goal(self.view(state), {})

    def goal_test(self, view: StateView) -> bool:
        """Whether the goal formula is true in an indexed state."""
        return self._goal(view, {})

    def bind(self, step: PlanStep) -> tuple[Action, Env]:
        """The schema of ``step`` and its parameter binding; InvalidStepError if malformed."""
        schema = self._schemas.get(step.action)
        if schema is None:
            raise InvalidStepError(
                f"unknown action '{step.action}'", step=step, kind="unknown-action"
            )
        if len(step.args) != len(schema.parameters):
            raise InvalidStepError(
                f"action '{step.action}' takes {len(schema.parameters)} argument(s) but "
                f"{step} gives {len(step.args)}",
                step=step,
                kind="wrong-arity",
            )
        types = self.world.object_types
        for arg, param, kind in zip(step.args, schema.parameters, schema.types, strict=True):
            found = types.get(arg)
            if found is None:
                raise InvalidStepError(f"unknown object '{arg}'", step=step, kind="unknown-object")
            if kind not in found:
                raise InvalidStepError(
                    f"'{arg}' is a {self.objects[arg]}, but parameter {param} of "
                    f"'{step.action}' needs a {kind}",
                    step=step,
                    kind="type-mismatch",
                )
        return schema.action, dict(zip(schema.parameters, step.args, strict=True))

    def is_applicable(self, state: State, step: PlanStep) -> bool:
        """Whether ``step``'s precondition holds in ``state`` (InvalidStepError if malformed)."""
        action, env = self.bind(step)
        return self._schemas[action.name].precondition(self.view(state), env)

    def effects(self, state: State, step: PlanStep) -> tuple[set[GroundAtom], set[GroundAtom]]:
        """The ground (adds, deletes) of ``step`` in ``state``, preconditions not checked."""
        action, env = self.bind(step)
        adds: set[GroundAtom] = set()
        deletes: set[GroundAtom] = set()
        self._schemas[action.name].effect(self.view(state), env, adds, deletes)
        return adds, deletes

    def successor(self, state: State, step: PlanStep) -> State:
        """The state after ``step``; InvalidStepError (kind ``precondition``) if inapplicable."""
        adds, deletes = self._step_effects(step, self.view(state))
        # Deletes first, then adds: an atom both deleted and added stays true.
        return self.with_derived((state - deletes) | adds)

    def execution(self) -> Execution:
        """A plan execution from the initial state that updates one state in place."""
        return Execution(self)

    def apply_in_place(self, execution: Execution, step: PlanStep) -> None:
        """Apply ``step`` to ``execution`` (InvalidStepError, state unchanged, if it fails)."""
        adds, deletes = self._step_effects(step, execution.view())
        cost = self.step_cost(step)
        execution.update(adds, deletes)
        execution.cost += cost

    def _step_effects(
        self, step: PlanStep, view: StateView
    ) -> tuple[set[GroundAtom], set[GroundAtom]]:
        """Adds and deletes of ``step``, every condition read in ``view`` (the old state)."""
        action, env = self.bind(step)
        schema = self._schemas[action.name]
        if not schema.precondition(view, env):
            raise InvalidStepError(
                f"the precondition of {step} is false", step=step, kind="precondition"
            )
        adds: set[GroundAtom] = set()
        deletes: set[GroundAtom] = set()
        schema.effect(view, env, adds, deletes)
        return adds, deletes

    def applicable(self, state: State) -> list[PlanStep]:
        """Every applicable ground action in ``state`` (for small tasks and tests).

        An action whose cost has no value is left out: applying it fails (VAL), and Fast
        Downward does not ground it.
        """
        view = self.view(state)
        result = []
        for name, schema in self._schemas.items():
            for env in schema.binder.bindings(view, {}):
                if schema.precondition(view, env):
                    step = PlanStep(name, tuple(env[p] for p in schema.parameters))
                    if schema.action.costs:
                        try:
                            action_cost(schema.action, env, self._values)
                        except UndefinedValueError:
                            continue
                    result.append(step)
        return result


class Execution:
    """One mutable state that a plan runs in: O(effects) per step instead of O(state).

    ``validate`` uses it; the frozenset API of :class:`Simulator` stays for search and tests.
    """

    def __init__(self, simulator: Simulator) -> None:
        self._simulator = simulator
        static = simulator.world.static_predicates
        self.atoms: set[GroundAtom] = set(simulator.initial_state())
        self._fluent: dict[str, set[GroundAtom]] = {}
        for atom in self.atoms:
            if atom[0] not in static:
                self._fluent.setdefault(atom[0], set()).add(atom)
        #: total-cost so far (its initial value plus every applied step's cost).
        self.cost = simulator.initial_cost

    def view(self) -> StateView:
        """The current state with lazily built indexes."""
        sim = self._simulator
        return StateView(self.atoms, sim.static_view, sim.world.static_predicates, self._fluent)

    def update(self, adds: set[GroundAtom], deletes: set[GroundAtom]) -> None:
        """Remove ``deletes``, then add ``adds`` (an atom in both stays true)."""
        self.atoms -= deletes
        for atom in deletes:
            group = self._fluent.get(atom[0])
            if group is not None:
                group.discard(atom)
        self.atoms |= adds
        for atom in adds:
            self._fluent.setdefault(atom[0], set()).add(atom)
        derivation = self._simulator.derivation
        if derivation is not None:
            self._rederive(derivation)

    def _rederive(self, derivation: Derivation) -> None:
        old = {a for a in self.atoms if a[0] in derivation.predicates}
        self.atoms -= old
        new = derivation.derive(self.atoms, self._simulator.static_view)
        self.atoms |= new
        for name in derivation.predicates:
            self._fluent.pop(name, None)
        for atom in new:
            self._fluent.setdefault(atom[0], set()).add(atom)

    def apply(self, step: PlanStep) -> None:
        """Apply ``step``; InvalidStepError (and no change) if it is malformed or inapplicable."""
        self._simulator.apply_in_place(self, step)

    def goal_holds(self) -> bool:
        """Whether the goal holds in the current state."""
        return self._simulator.goal_test(self.view())

    def state(self) -> State:
        """A frozen copy of the current state."""
        return frozenset(self.atoms)
