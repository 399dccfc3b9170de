"""The sibling of :class:`~artiplan.formulations.formulation.Formulation` for chains in space.

A :class:`SpatialFormulation` writes a 3D model's domain and problems (docs/explanation/spatial.md)
and says what its states and steps mean, as the planar base does, but its state is a
:class:`~artiplan.model.spatial.SpatialConfiguration` (cube-group orientations, δ = 90° only) and a
step is a :class:`~artiplan.model.spatial.SpatialTurn`.

Shared here: the types ``link joint rotation quarter-turn``, the 24 orientations and 6
quarter turns as objects, the static product table ``(compose ?q ?r1 ?r2)`` (r2 = Q·r1, the
24 × 6 facts of the group), the problem layout and the goal (every state atom of the goal
configuration). Each model says which state atoms it keeps and what its one operator does.
"""

from __future__ import annotations

import abc
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import ClassVar, Protocol

from artiplan.errors import InputError
from artiplan.formulations.kinds import Model
from artiplan.formulations.terms import GroundAtom, atom, signature
from artiplan.model import ArticulatedObject
from artiplan.model.rotations import (
    CUBE_GROUP,
    PRODUCT,
    QuarterTurn,
    rotation_name,
    rotation_named,
)
from artiplan.model.spatial import SpatialConfiguration, SpatialTurn
from artiplan.pddl.syntax import Action, And, Domain, Predicate, Problem, TypedName
from artiplan.pddl.writer import format_domain, format_problem
from artiplan.plan import PlanStep

TYPES = (TypedName("link"), TypedName("joint"), TypedName("rotation"), TypedName("quarter-turn"))
COMPOSE = signature("compose", ("?q", "quarter-turn"), ("?r1", "rotation"), ("?r2", "rotation"))


class SpatialProblemSpec(Protocol):
    """What a 3D problem file needs from an instance."""

    @property
    def name(self) -> str: ...

    @property
    def model(self) -> Model: ...

    @property
    def obj(self) -> ArticulatedObject: ...

    @property
    def initial(self) -> SpatialConfiguration: ...

    @property
    def goal(self) -> SpatialConfiguration: ...

    @property
    def seed(self) -> int | None: ...


def compose_atoms() -> list[GroundAtom]:
    """``(compose q r1 r2)`` for every quarter turn and orientation: r2 = Q·r1."""
    return [
        ("compose", turn.value, rotation_name(r), rotation_name(PRODUCT[turn.rotation][r]))
        for turn in QuarterTurn
        for r in range(len(CUBE_GROUP))
    ]


def step_turn(step: PlanStep, position: int) -> QuarterTurn:
    """The quarter turn named by argument ``position`` of ``step``."""
    return QuarterTurn.parse(step.args[position])


@dataclass(frozen=True, slots=True)
class SpatialFormulation(abc.ABC):
    """A PDDL model of a chain in space (see the module docstring)."""

    model: ClassVar[Model]
    requirements: ClassVar[frozenset[str]]
    #: The predicate of the state atoms: ``(STATE rotation object)``.
    state_predicate: ClassVar[str]
    #: Whether the problem lists the links as objects (the relative model never names one).
    link_objects: ClassVar[bool] = True

    # -- what each model says ------------------------------------------------------------
    @abc.abstractmethod
    def comments(self) -> tuple[str, ...]:
        """The domain file's header comment: what the model means."""

    @abc.abstractmethod
    def action(self) -> Action:
        """The model's one operator, ``turn``."""

    @abc.abstractmethod
    def state_objects(self, obj: ArticulatedObject) -> list[str]:
        """The objects that carry a state atom ``(STATE rotation object)``, in file order."""

    @abc.abstractmethod
    def values(self, configuration: SpatialConfiguration) -> tuple[int, ...]:
        """The rotation (group index) of each state object in ``configuration``."""

    @abc.abstractmethod
    def from_values(self, values: Sequence[int]) -> SpatialConfiguration:
        """The configuration whose state objects have rotations ``values``."""

    @abc.abstractmethod
    def physical_turn(self, obj: ArticulatedObject, step: PlanStep) -> SpatialTurn:
        """The manipulation the robot performs for plan step ``step``."""

    @abc.abstractmethod
    def encode_step(self, obj: ArticulatedObject, configuration: SpatialConfiguration,
                    turn: SpatialTurn) -> PlanStep:
        """The ground action that performs ``turn`` from ``configuration``."""

    @abc.abstractmethod
    def moves(self, joints: int) -> tuple[SpatialTurn, ...]:
        """Every manipulation this model's operators can express on a ``joints``-joint chain."""

    def constants(self) -> tuple[TypedName, ...]:
        """Domain constants (the problem then does not list them as objects)."""
        return ()

    def extra_predicates(self) -> tuple[Predicate, ...]:
        """Predicates beyond the state predicate and ``compose``."""
        return ()

    def extra_static_atoms(self, obj: ArticulatedObject) -> list[GroundAtom]:
        """Static facts beyond the ``compose`` table."""
        return []

    def extra_static_count(self, joints: int) -> int:
        """How many facts :meth:`extra_static_atoms` gives for ``joints`` joints (at most),
        counted without making them: the size guard's estimate (docs/explanation/limits.md)."""
        del joints
        return 0

    def problem_size(self, joints: int) -> int:
        """Atoms and objects of a ``joints``-joint problem, counted without making it (an
        upper estimate): the ``compose`` table, the objects, the states, the extra facts."""
        table = len(QuarterTurn) * len(CUBE_GROUP)
        return table + len(CUBE_GROUP) + len(QuarterTurn) + 6 * joints + 2 + (
            self.extra_static_count(joints))

    # -- the domain ----------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The PDDL domain name, shared by the domain file and its problems."""
        return f"articulated-{self.model.value}"

    def domain(self) -> Domain:
        """The domain's syntax tree."""
        return Domain(self.name, self.requirements, TYPES, self.constants(),
                      (*self.extra_predicates(), COMPOSE), (self.action(),))

    def domain_text(self) -> str:
        """The domain file (deterministic)."""
        header = f"artiplan domain: model={self.model.value} (3D, delta = 90 degrees)"
        return format_domain(self.domain(), comments=(header, *self.comments()))

    # -- problems ------------------------------------------------------------------------
    def state_atoms(self, obj: ArticulatedObject, configuration: SpatialConfiguration
                    ) -> list[GroundAtom]:
        """The state atoms of ``configuration``, in file order."""
        return [(self.state_predicate, rotation_name(r), name) for name, r in
                zip(self.state_objects(obj), self.values(configuration), strict=True)]

    def static_atoms(self, obj: ArticulatedObject) -> list[GroundAtom]:
        """Facts no operator changes: the model's own, then the group's product table."""
        return [*self.extra_static_atoms(obj), *compose_atoms()]

    def problem(self, instance: SpatialProblemSpec) -> Problem:
        """The problem's syntax tree for ``instance``."""
        constants = {c.name for c in self.constants()}
        links = instance.obj.link_names() if self.link_objects else []
        objects = [
            *(TypedName(n, "link") for n in links if n not in constants),
            *(TypedName(n, "joint") for n in instance.obj.joint_names()),
            *(TypedName(r.name, "rotation") for r in CUBE_GROUP),
            *(TypedName(t.value, "quarter-turn") for t in QuarterTurn),
        ]
        obj = instance.obj
        init = [atom(*a) for a in (*self.static_atoms(obj),
                                   *self.state_atoms(obj, instance.initial))]
        goal = And(tuple(atom(*a) for a in self.state_atoms(obj, instance.goal)))
        return Problem(instance.name, self.name, tuple(objects), tuple(init), goal)

    def problem_text(self, instance: SpatialProblemSpec) -> str:
        """The problem file for ``instance`` (deterministic, byte-identical per input)."""
        seed = "none" if instance.seed is None else str(instance.seed)
        comments = (
            f"artiplan problem: {instance.name} model={self.model.value} seed={seed}",
            f"initial orientations (l1..ln): {' '.join(instance.initial.names())}",
            f"goal orientations (l1..ln): {' '.join(instance.goal.names())}",
            "an orientation px-py names where the link's x axis (along it) and y axis point",
        )
        return format_problem(self.problem(instance), comments=comments)

    # -- meaning -------------------------------------------------------------------------
    def decode_state(self, obj: ArticulatedObject, atoms: Iterable[GroundAtom]
                     ) -> SpatialConfiguration:
        """The configuration a PDDL state encodes; other predicates are ignored.

        Every object of the state predicate must have exactly one rotation.
        """
        objects = self.state_objects(obj)
        wanted = set(objects)
        values: dict[str, int] = {}
        for fact in atoms:
            if len(fact) != 3 or fact[0] != self.state_predicate or fact[2] not in wanted:
                continue
            if fact[2] in values:
                raise InputError(f"state gives {fact[2]} two rotations")
            values[fact[2]] = rotation_named(fact[1])
        missing = [name for name in objects if name not in values]
        if missing:
            raise InputError(f"state gives no rotation for {', '.join(missing)}")
        return self.from_values([values[name] for name in objects])

    def successor(self, obj: ArticulatedObject, configuration: SpatialConfiguration,
                  step: PlanStep) -> SpatialConfiguration:
        """The physical configuration after ``step``."""
        return configuration.turned(obj, self.physical_turn(obj, step))
