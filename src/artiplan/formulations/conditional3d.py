"""The absolute 3D model: ``(orientation ?r l_i)`` is the orientation of ``l_i`` in the table
frame, an element of the cube group.

A step ``(turn ?link1 ?link2 ?joint ?q)`` holds ``?link2`` and turns ``?link1``'s side of
``?joint`` by the quarter turn ``?q`` about an axis of the table frame, the frame this
model's state is written in; a ``forall``/``when`` effect left-multiplies the orientation
of every link that ``(affected ?l ?link1 ?joint)`` lists by Q through the ``compose`` table.
The ``affected`` facts are the exact pattern of the planar model (docs/explanation/models.md):
turning ``l_i`` about ``j_i`` moves ``l_i … l_n``, turning ``l_{i−1}`` moves ``l_1 … l_{i−1}``;
``l0`` never turns.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations.formulation import REQUIREMENTS
from artiplan.formulations.kinds import Model
from artiplan.formulations.spatial import SpatialFormulation, step_turn
from artiplan.formulations.terms import GroundAtom, atom, joint_links, signature
from artiplan.model import ArticulatedObject, Side
from artiplan.model.rotations import QuarterTurn
from artiplan.model.spatial import AxisFrame, SpatialConfiguration, SpatialTurn
from artiplan.pddl.syntax import (
    Action,
    And,
    AndEffect,
    Constant,
    Equals,
    ForAllEffect,
    Literal,
    Not,
    Predicate,
    TypedName,
    Variable,
    When,
)
from artiplan.plan import PlanStep

_MEANING = (
    "absolute 3D model: (orientation ?r l_i) is the orientation of l_i in the table frame.",
    "?link1 turns about ?joint while ?link2 is held, by the quarter turn ?q about an axis",
    "of the table; every link (affected ?l ?link1 ?joint) lists is left-multiplied by Q",
    "(compose).",
)


def affected_links(obj: ArticulatedObject) -> list[GroundAtom]:
    """``(affected l_k l_turning j_i)`` for every link that turns with a side of a joint."""
    facts: list[GroundAtom] = []
    for i in range(1, obj.joints + 1):
        facts += [("affected", f"l{k}", f"l{i}", f"j{i}") for k in obj.moving_links(i,
                                                                                  Side.DOWNSTREAM)]
        if i >= 2:
            facts += [("affected", f"l{k}", f"l{i - 1}", f"j{i}")
                      for k in obj.moving_links(i, Side.UPSTREAM)]
    return facts


@dataclass(frozen=True, slots=True)
class Conditional3DFormulation(SpatialFormulation):
    """Absolute link orientations; one operator turns a whole side of a joint."""

    model = Model.CONDITIONAL3D
    requirements = REQUIREMENTS | {":conditional-effects"}
    state_predicate = "orientation"

    def comments(self) -> tuple[str, ...]:
        """What the model means."""
        return _MEANING

    def constants(self) -> tuple[TypedName, ...]:
        """``l0``, the table: never turned, always held still."""
        return (TypedName("l0", "link"),)

    def extra_predicates(self) -> tuple[Predicate, ...]:
        """Topology, state and the cascade."""
        return (
            signature("connected", ("?joint", "joint"), ("?link", "link")),
            signature("orientation", ("?r", "rotation"), ("?link", "link")),
            signature("affected", ("?l", "link"), ("?link1", "link"), ("?joint", "joint")),
        )

    def action(self) -> Action:
        """``turn``: hold ``?link2``, turn ``?link1``'s side, cascade over ``affected``."""
        parameters = (
            TypedName("?link1", "link"), TypedName("?link2", "link"),
            TypedName("?joint", "joint"), TypedName("?q", "quarter-turn"),
        )
        precondition = And((
            atom("connected", "?joint", "?link1"),
            atom("connected", "?joint", "?link2"),
            Not(Equals(Variable("?link1"), Variable("?link2"))),
            Not(Equals(Variable("?link1"), Constant("l0"))),
        ))
        moved = AndEffect((Literal(atom("orientation", "?r1", "?l"), negated=True),
                           Literal(atom("orientation", "?r2", "?l"))))
        condition = And((atom("affected", "?l", "?link1", "?joint"),
                         atom("orientation", "?r1", "?l"),
                         atom("compose", "?q", "?r1", "?r2")))
        # One forall over (?l ?r1 ?r2), not a forall nested in a forall: LAPKT's grounder
        # instantiates no action at all from the nested form (docs/explanation/spatial.md).
        variables = (TypedName("?l", "link"), TypedName("?r1", "rotation"),
                     TypedName("?r2", "rotation"))
        effect = ForAllEffect(variables, When(condition, moved))
        return Action("turn", parameters, precondition, effect)

    def extra_static_atoms(self, obj: ArticulatedObject) -> list[GroundAtom]:
        """Topology and ``affected``."""
        connections = [fact for i in range(1, obj.joints + 1)
                       for fact in (("connected", f"j{i}", f"l{i - 1}"),
                                    ("connected", f"j{i}", f"l{i}"))]
        return [*connections, *affected_links(obj)]

    def extra_static_count(self, joints: int) -> int:
        """2n ``connected`` facts and at most n² ``affected`` facts."""
        return 2 * joints + joints * joints

    def state_objects(self, obj: ArticulatedObject) -> list[str]:
        """The real links ``l1 … ln``."""
        return obj.link_names()[1:]

    def values(self, configuration: SpatialConfiguration) -> tuple[int, ...]:
        """The absolute orientations."""
        return configuration.orientations

    def from_values(self, values: Sequence[int]) -> SpatialConfiguration:
        """From absolute orientations."""
        return SpatialConfiguration(tuple(values))

    def physical_turn(self, obj: ArticulatedObject, step: PlanStep) -> SpatialTurn:
        """``?link1`` turns: downstream if it is ``l_i``, upstream if ``l_{i−1}`` (not ``l0``)."""
        if step.action != "turn" or len(step.args) != 4:
            raise InputError(f"{step} is not a conditional3d turn step")
        joint, turning, _held = joint_links(obj, step)
        if turning == 0:
            raise InputError(f"{step}: the table l0 cannot be turned")
        side = Side.DOWNSTREAM if turning == joint else Side.UPSTREAM
        return SpatialTurn(joint, side, step_turn(step, 3), AxisFrame.TABLE)

    def encode_step(self, obj: ArticulatedObject, configuration: SpatialConfiguration,
                    turn: SpatialTurn) -> PlanStep:
        """``?link1`` the turning link, ``?link2`` the held one, ``?q`` in the table frame."""
        obj.moving_links(turn.joint, turn.side)  # validates the joint and l0
        return PlanStep("turn", (f"l{turn.turned}", f"l{turn.held}", f"j{turn.joint}",
                                 configuration.table_turn(turn).value))

    def moves(self, joints: int) -> tuple[SpatialTurn, ...]:
        """Both sides of every joint (not the table's), six quarter turns each."""
        sides = [(i, Side.DOWNSTREAM) for i in range(1, joints + 1)]
        sides += [(i, Side.UPSTREAM) for i in range(2, joints + 1)]
        return tuple(SpatialTurn(i, side, q, AxisFrame.TABLE)
                     for i, side in sides for q in QuarterTurn)
