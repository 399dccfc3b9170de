"""One object per PDDL model of the articulated object (docs/explanation/models.md).

A :class:`Formulation` builds its domain and problems as :mod:`artiplan.pddl.syntax` trees,
printed by :mod:`artiplan.pddl.writer`, and owns what its states and steps mean physically:
:meth:`~Formulation.decode_state`, :meth:`~Formulation.physical_rotation` and its inverse
:meth:`~Formulation.encode_step`, the :class:`~artiplan.formulations.frames.AngleFrame` of
its joint values (which is also the frame the robot reads its tags in), and its ground
operators as shifts of the state vector (:meth:`~Formulation.moves`, for the exact solver).

The shared parts here are those of the paper's planar models: links ``l0 … ln``, joints
``j1 … jn``, angles named by degrees on a grid, and the two operators ``increase-angle`` /
``decrease-angle (?link1 ?link2 - link ?joint - joint ?a1 ?a2 - angle)``.
"""

from __future__ import annotations

import abc
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Protocol

from artiplan.errors import InputError
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.kinds import Model, ProblemSpec, TaskSpec, Variant, domain_name
from artiplan.formulations.terms import (
    GroundAtom,
    Move,
    Rotation,
    atom,
    index_of,
    joint_links,
    signature,
)
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.model.limits import BendLimits
from artiplan.pddl.syntax import (
    Action,
    And,
    AndEffect,
    Atom,
    Domain,
    Effect,
    Equals,
    Formula,
    Literal,
    Not,
    Predicate,
    Problem,
    TypedName,
    Variable,
)
from artiplan.pddl.writer import format_domain, format_problem
from artiplan.plan import PlanStep

if TYPE_CHECKING:
    from artiplan.formulations.limit_encoding import LimitEncoding

#: The two operators and the direction (±δ) each turns.
ACTIONS = {"increase-angle": 1, "decrease-angle": -1}

REQUIREMENTS = frozenset({":strips", ":typing", ":equality", ":negative-preconditions"})
TYPES = (TypedName("link"), TypedName("joint"), TypedName("angle"))
PARAMETERS = (
    TypedName("?link1", "link"),
    TypedName("?link2", "link"),
    TypedName("?joint", "joint"),
    TypedName("?a1", "angle"),
    TypedName("?a2", "angle"),
)


class AngleDynamics(Protocol):
    """What a model contributes to the ``angle-joint`` fluents: a :class:`Formulation`
    itself, or :data:`DERIVED_ANGLES` where a limit encoding derives them instead."""

    def effect(self, direction: int) -> Effect: ...

    def extra_predicates(self) -> tuple[Predicate, ...]: ...

    def extra_static_atoms(self, spec: TaskSpec) -> list[GroundAtom]: ...

    def extra_static_count(self, joints: int) -> int: ...

    def listed_state_atoms(self, configuration: Configuration) -> frozenset[GroundAtom]: ...


class _DerivedAngles:
    """The model's part when ``angle-joint`` is derived: no effect, no static facts of its
    own (the ``affected`` cascade), and no ``angle-joint`` atom listed in a problem."""

    def effect(self, direction: int) -> Effect:
        del direction
        return AndEffect(())

    def extra_predicates(self) -> tuple[Predicate, ...]:
        return ()

    def extra_static_atoms(self, spec: TaskSpec) -> list[GroundAtom]:
        del spec
        return []

    def extra_static_count(self, joints: int) -> int:
        del joints
        return 0

    def listed_state_atoms(self, configuration: Configuration) -> frozenset[GroundAtom]:
        del configuration
        return frozenset()


#: The model's contribution under a limit encoding with ``:derived`` rules of ``angle-joint``.
DERIVED_ANGLES: AngleDynamics = _DerivedAngles()


@dataclass(frozen=True, slots=True)
class Formulation(abc.ABC):
    """A PDDL model of the articulated object in one ``variant`` (see the module docstring).

    ``limits`` is the encoding of joint limits in this model's frame (made by the registry,
    :mod:`artiplan.formulations.limits`), or None for the paper's free joints.
    """

    variant: Variant = Variant.EXACT
    limits: LimitEncoding | None = None

    model: ClassVar[Model]
    frame: ClassVar[AngleFrame]
    requirements: ClassVar[frozenset[str]] = REQUIREMENTS
    #: The sides of a joint this model's steps may turn.
    sides: ClassVar[tuple[Side, ...]] = (Side.DOWNSTREAM, Side.UPSTREAM)

    def __post_init__(self) -> None:
        if self.limits is not None and self.variant is not Variant.EXACT:
            # The paper variant's upstream turns move l_i too, so its bends are not the
            # physical ones that a limit constrains.
            raise InputError("joint limits are written for the exact variant only")

    # -- what each model says ------------------------------------------------------------
    @abc.abstractmethod
    def comments(self) -> tuple[str, ...]:
        """The domain file's header comment: what the model and the variant mean."""

    @abc.abstractmethod
    def effect(self, direction: int) -> Effect:
        """The effect of the operator turning by ``direction`` × δ."""

    @abc.abstractmethod
    def turning_side(self, step: PlanStep, turning: int, joint: int) -> Side:
        """Which side of ``joint`` the robot turns for ``step``, whose ``?link1`` is l_turning."""

    @abc.abstractmethod
    def moves(self, joints: int) -> tuple[Move, ...]:
        """Every ground operator of a ``joints``-joint object as a shift, preferred first."""

    def guards(self) -> tuple[Formula, ...]:
        """Preconditions beyond the paper's common ones (before the angle conditions)."""
        return ()

    def constants(self) -> tuple[TypedName, ...]:
        """Domain constants (the problem then does not list them as objects)."""
        return ()

    def extra_predicates(self) -> tuple[Predicate, ...]:
        """Predicates beyond ``connected``, ``angle-joint`` and ``angle-before``."""
        return ()

    def extra_static_atoms(self, spec: TaskSpec) -> list[GroundAtom]:
        """Static facts beyond the angle order and the topology."""
        return []

    def problem_size(self, joints: int, orientations: int,
                     bends: BendLimits | None = None) -> int:
        """Atoms and objects of a problem with ``joints`` joints on a grid of
        ``orientations`` angles (and the joint limits ``bends``, if this formulation has a
        limit encoding), counted without making it (an upper estimate)."""
        # angle-before and angle objects; connected ×2, init, goal, link and joint objects.
        size = 2 * orientations + 6 * joints + 2
        size += self.dynamics.extra_static_count(joints)
        if self.limits is not None and bends is not None:
            size += self.limits.fact_count(bends)
        return size

    def extra_static_count(self, joints: int) -> int:
        """How many facts :meth:`extra_static_atoms` gives for ``joints`` joints (at most),
        counted without making them: the size guard's estimate (docs/explanation/limits.md)."""
        del joints
        return 0

    @property
    def dynamics(self) -> AngleDynamics:
        """What moves ``angle-joint``: this model's own effect, predicates and static facts,
        or none of them where the limit encoding derives ``angle-joint`` (``limits_derived``)."""
        if self.limits is not None and self.limits.derived():
            return DERIVED_ANGLES
        return self

    def listed_state_atoms(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """The ``angle-joint`` atoms a problem lists for ``configuration``: all of them."""
        return self.state_atoms(configuration)

    # -- the domain --------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The PDDL domain name, shared by the domain file and its problems."""
        suffix = f"-limited-{self.limits.name}" if self.limits is not None else ""
        return domain_name(self.model, self.variant) + suffix

    @property
    def parameters(self) -> tuple[TypedName, ...]:
        """The operators' parameters: the paper's five, then the limit encoding's."""
        return PARAMETERS + (self.limits.parameters() if self.limits is not None else ())

    def domain(self) -> Domain:
        """The domain's syntax tree."""
        predicates = (
            signature("connected", ("?joint", "joint"), ("?link", "link")),
            signature("angle-joint", ("?angle", "angle"), ("?joint", "joint")),
            signature("angle-before", ("?a1", "angle"), ("?a2", "angle")),
            *self.dynamics.extra_predicates(),
            *(self.limits.predicates() if self.limits is not None else ()),
        )
        actions = tuple(self._action(name, d) for name, d in ACTIONS.items())
        if self.limits is None:
            return Domain(self.name, self.requirements, TYPES, self.constants(), predicates,
                          actions)
        derived = self.limits.derived()
        requirements = self.requirements | ({":derived-predicates"} if derived else set())
        return Domain(self.name, requirements, TYPES + self.limits.types(), self.constants(),
                      predicates, actions, derived=derived)

    def _action(self, name: str, direction: int) -> Action:
        before = ("?a1", "?a2") if direction == 1 else ("?a2", "?a1")
        precondition = And(
            (
                atom("connected", "?joint", "?link1"),
                atom("connected", "?joint", "?link2"),
                Not(Equals(Variable("?link1"), Variable("?link2"))),
                *self.guards(),
                atom("angle-joint", "?a1", "?joint"),
                atom("angle-before", *before),
                *(self.limits.guards(direction) if self.limits is not None else ()),
            )
        )
        effect = self.dynamics.effect(direction)
        if self.limits is not None and self.limits.effects(direction):
            parts = effect.parts if isinstance(effect, AndEffect) else (effect,)
            effect = AndEffect((*self.limits.effects(direction), *parts))
        return Action(name, self.parameters, precondition, effect)

    def direct_effect(self) -> tuple[Literal, Literal]:
        """``?joint`` moves from ``?a1`` to ``?a2``."""
        return (
            Literal(atom("angle-joint", "?a1", "?joint"), negated=True),
            Literal(atom("angle-joint", "?a2", "?joint")),
        )

    def domain_comments(self) -> tuple[str, ...]:
        """The domain file's comment lines: model and variant, then :meth:`comments`."""
        header = f"artiplan domain: model={self.model.value} variant={self.variant.value}"
        if self.limits is None:
            return (header, *self.comments())
        return (f"{header} joint-limits", *self.comments(), *self.limits.comments())

    def domain_text(self) -> str:
        """The domain file (deterministic)."""
        return format_domain(self.domain(), comments=self.domain_comments())

    # -- problems ----------------------------------------------------------------------
    def state_atoms(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """The ``angle-joint`` atoms of ``configuration``, in this model's frame."""
        grid = configuration.grid
        return frozenset(
            ("angle-joint", grid.angle_name(v), f"j{i}")
            for i, v in enumerate(self.frame.values(configuration), start=1)
        )

    def static_atoms(self, spec: TaskSpec) -> list[GroundAtom]:
        """Facts no operator changes: angle order, topology, the model's own, the limits'."""
        facts = [*_angle_order(spec.grid), *_connections(spec.obj)]
        facts += self.dynamics.extra_static_atoms(spec)
        if self.limits is not None:
            facts += self.limits.facts(spec.obj, self._bend_limits(spec))
        return facts

    @staticmethod
    def _bend_limits(spec: TaskSpec) -> BendLimits:
        # A task without limits written in a limited domain: every joint free.
        return spec.limits or BendLimits((None,) * spec.obj.joints, spec.grid)

    def fluent_atoms(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """Every fluent true in ``configuration``: its ``angle-joint`` atoms and those of the
        limit encoding (e.g. bends)."""
        extra = self.limits.state(configuration) if self.limits is not None else frozenset()
        return self.state_atoms(configuration) | extra

    def initial_atoms(self, instance: ProblemSpec) -> frozenset[GroundAtom]:
        """Every atom true in the initial state."""
        return frozenset(self.static_atoms(instance)) | self.fluent_atoms(instance.initial)

    def goal_atoms(self, instance: ProblemSpec) -> frozenset[GroundAtom]:
        """The goal: one ``angle-joint`` atom for every joint (or the limit encoding's)."""
        stated = self.limits.goal(instance.goal) if self.limits is not None else None
        return self.state_atoms(instance.goal) if stated is None else stated

    @staticmethod
    def _ordered(atoms: Iterable[GroundAtom]) -> list[Atom]:
        # By joint, then predicate: angle-joint before the limit encoding's fluents; an
        # atom without a joint (l1's placement) first.
        ordered = sorted(atoms, key=lambda a: (int(a[-1][1:]) if len(a) > 2 else 0,
                                               a[0] != "angle-joint", a))
        return [atom(*a) for a in ordered]

    def problem(self, instance: ProblemSpec) -> Problem:
        """The problem's syntax tree for ``instance``."""
        constants = {c.name for c in self.constants()}
        grid = instance.grid
        objects = [
            *(TypedName(n, "link") for n in instance.obj.link_names() if n not in constants),
            *(self.limits.objects(self._bend_limits(instance)) if self.limits else ()),
            *(TypedName(n, "joint") for n in instance.obj.joint_names()),
            *(TypedName(grid.angle_name(k), "angle") for k in range(grid.size)),
        ]
        extra = self.limits.state(instance.initial) if self.limits is not None else frozenset()
        state = self.dynamics.listed_state_atoms(instance.initial) | extra
        init = [*(atom(*a) for a in self.static_atoms(instance)), *self._ordered(state)]
        goal = And(tuple(self._ordered(self.goal_atoms(instance))))
        return Problem(instance.name, self.name, tuple(objects), tuple(init), goal)

    def problem_comments(self, instance: ProblemSpec) -> tuple[str, ...]:
        """The problem file's comment lines: the instance, its initial and goal orientations."""
        seed = "none" if instance.seed is None else str(instance.seed)
        comments: tuple[str, ...] = (
            f"artiplan problem: {instance.name} model={self.model.value} "
            f"variant={self.variant.value} step={instance.grid.step} seed={seed}",
            f"initial orientations (deg, l1..ln): {' '.join(map(str, instance.initial.degrees()))}",
            f"goal orientations (deg, l1..ln): {' '.join(map(str, instance.goal.degrees()))}",
        )
        if instance.limits is not None:
            ranges = " ".join("free" if d is None else str(d) for d in instance.limits.degrees())
            comments += (f"bend limits {instance.limits.preset} (+-deg, j1..jn): {ranges}",)
        return comments

    def problem_text(self, instance: ProblemSpec) -> str:
        """The problem file for ``instance`` (deterministic, byte-identical per input)."""
        return format_problem(self.problem(instance), comments=self.problem_comments(instance))

    # -- meaning -----------------------------------------------------------------------
    def decode_state(
        self, obj: ArticulatedObject, grid: Grid, atoms: Iterable[GroundAtom]
    ) -> Configuration:
        """The configuration a PDDL state encodes; atoms other than ``angle-joint`` are ignored.

        Every joint must have exactly one angle.
        """
        n = obj.joints
        values: dict[int, int] = {}
        pseudo = self.limits.pseudo_joints() if self.limits is not None else frozenset()
        for fact in atoms:
            if len(fact) != 3 or fact[0] != "angle-joint" or fact[2] in pseudo:
                continue
            joint = index_of(fact[2], "j", "joint")
            degrees = index_of(fact[1], "d", "angle")
            if not 1 <= joint <= n:
                raise InputError(f"state names joint {fact[2]} of a {n}-joint object")
            if joint in values:
                raise InputError(f"state gives joint {fact[2]} two angles")
            values[joint] = grid.index(degrees)
        missing = [f"j{i}" for i in range(1, n + 1) if i not in values]
        if missing:
            raise InputError(f"state gives no angle for {', '.join(missing)}")
        return self.frame.configuration([values[i] for i in range(1, n + 1)], grid)

    def physical_rotation(self, obj: ArticulatedObject, step: PlanStep) -> Rotation:
        """The manipulation the robot performs for plan step ``step``.

        Both variants give the same answer: they differ in what the PDDL effect claims, not
        in what the robot does.
        """
        if step.action not in ACTIONS or len(step.args) != len(self.parameters):
            raise InputError(f"{step} is not an increase-angle/decrease-angle step")
        joint, first, _second = joint_links(obj, step)
        return Rotation(joint, self.turning_side(step, first, joint), ACTIONS[step.action])

    def same_manipulation(self, obj: ArticulatedObject, step: PlanStep) -> tuple[PlanStep, ...]:
        """``step`` and every other ground action the robot performs as the same rotation:
        in the basic model both bindings of a joint's links turn its downstream side, so
        forbidding a manipulation forbids both (docs/tutorials/robot-loop.md, planning around)."""
        rotation = self.physical_rotation(obj, step)
        link1, link2, *rest = step.args
        twin = PlanStep(step.action, (link2, link1, *rest))
        try:
            same = self.physical_rotation(obj, twin) == rotation
        except InputError:  # the twin would turn l0, the table
            same = False
        return (step, twin) if same else (step,)

    def encode_step(
        self, obj: ArticulatedObject, configuration: Configuration, rotation: Rotation
    ) -> PlanStep:
        """The ground action that performs ``rotation`` from ``configuration``.

        ``?link1`` is the turning link and ``?link2`` the held one; ``?a1``/``?a2`` are the
        current and next ``angle-joint`` value of ``?joint``.
        """
        i, grid = rotation.joint, configuration.grid
        if rotation.side not in self.sides:
            allowed = " or ".join(side.value for side in self.sides)
            raise InputError(
                f"the {self.model.value} model turns only the {allowed} side of a joint"
            )
        obj.moving_links(i, rotation.side)  # validates the joint and l0
        if rotation.direction not in (1, -1):
            raise InputError(f"rotation direction must be +1 or -1, got {rotation.direction!r}")
        current = self.frame.values(configuration)[i - 1]
        action = "increase-angle" if rotation.direction == 1 else "decrease-angle"
        turning, held = (i, i - 1) if rotation.side is Side.DOWNSTREAM else (i - 1, i)
        args = (f"l{turning}", f"l{held}", f"j{i}")
        angles = (grid.angle_name(current), grid.angle_name(current + rotation.direction))
        extra = self.limits.arguments(configuration, rotation) if self.limits is not None else ()
        return PlanStep(action, (*args, *angles, *extra))

    def successor(
        self, obj: ArticulatedObject, configuration: Configuration, step: PlanStep
    ) -> Configuration:
        """The physical configuration after ``step`` (the robot meaning, either variant)."""
        rotation = self.physical_rotation(obj, step)
        return configuration.rotated(obj, rotation.joint, rotation.side, rotation.direction)


def _angle_order(grid: Grid) -> Iterator[GroundAtom]:
    for k in range(grid.size):
        # Circular: the last angle precedes d0.
        yield ("angle-before", grid.angle_name(k), grid.angle_name((k + 1) % grid.size))


def _connections(obj: ArticulatedObject) -> Iterator[GroundAtom]:
    for i in range(1, obj.joints + 1):
        yield ("connected", f"j{i}", f"l{i - 1}")
        yield ("connected", f"j{i}", f"l{i}")
