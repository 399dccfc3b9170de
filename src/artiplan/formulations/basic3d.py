"""The relative 3D model: ``(joint-rotation ?r j_i)`` is the rotation of ``l_i`` in the frame
of ``l_{i−1}`` (``l0``: the table), an element of the cube group.

A step ``(turn j_i ?q ?r1 ?r2)`` holds ``l_{i−1}`` and turns ``l_i … l_n`` by the quarter
turn ``?q`` about an axis of the held link's frame. In that frame the joint's rotation is
left-multiplied, ``r2 = Q·r1`` (a ``compose`` fact), and no other joint's rotation changes:
the downstream links ride along rigidly. As in the planar basic model, only the downstream
side turns (docs/explanation/models.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations.kinds import Model
from artiplan.formulations.spatial import SpatialFormulation, step_turn
from artiplan.formulations.terms import atom, index_of, signature
from artiplan.model import ArticulatedObject, Side
from artiplan.model.rotations import PRODUCT, QuarterTurn, rotation_name
from artiplan.model.spatial import SpatialConfiguration, SpatialTurn
from artiplan.pddl.syntax import Action, And, AndEffect, Literal, Predicate, TypedName
from artiplan.plan import PlanStep

_MEANING = (
    "relative 3D model: (joint-rotation ?r j_i) is the rotation of l_i in the frame of",
    "l_{i-1} (the table for j1). (turn j_i ?q ?r1 ?r2) holds l_{i-1} and turns l_i ... l_n",
    "by the quarter turn ?q about an axis of the held link: r2 = Q r1 (compose).",
)


@dataclass(frozen=True, slots=True)
class Basic3DFormulation(SpatialFormulation):
    """Relative joint rotations; one operator left-multiplies one joint's rotation."""

    model = Model.BASIC3D
    requirements = frozenset({":strips", ":typing"})
    state_predicate = "joint-rotation"
    link_objects = False

    def comments(self) -> tuple[str, ...]:
        """What the model means."""
        return _MEANING

    def extra_predicates(self) -> tuple[Predicate, ...]:
        """``(joint-rotation ?r ?joint)``."""
        return (signature("joint-rotation", ("?r", "rotation"), ("?joint", "joint")),)

    def action(self) -> Action:
        """``turn``: one joint's rotation goes from ``?r1`` to ``Q·?r1``."""
        parameters = (TypedName("?joint", "joint"), TypedName("?q", "quarter-turn"),
                      TypedName("?r1", "rotation"), TypedName("?r2", "rotation"))
        precondition = And((atom("joint-rotation", "?r1", "?joint"),
                            atom("compose", "?q", "?r1", "?r2")))
        effect = AndEffect((Literal(atom("joint-rotation", "?r1", "?joint"), negated=True),
                            Literal(atom("joint-rotation", "?r2", "?joint"))))
        return Action("turn", parameters, precondition, effect)

    def state_objects(self, obj: ArticulatedObject) -> list[str]:
        """The joints."""
        return obj.joint_names()

    def values(self, configuration: SpatialConfiguration) -> tuple[int, ...]:
        """The joint rotations."""
        return configuration.relative

    def from_values(self, values: Sequence[int]) -> SpatialConfiguration:
        """From joint rotations."""
        return SpatialConfiguration.from_relative(values)

    def physical_turn(self, obj: ArticulatedObject, step: PlanStep) -> SpatialTurn:
        """Hold ``l_{i−1}``, turn the downstream side of ``j_i`` by ``?q``."""
        if step.action != "turn" or len(step.args) != 4:
            raise InputError(f"{step} is not a basic3d turn step")
        joint = index_of(step.args[0], "j", "joint")
        if not 1 <= joint <= obj.joints:
            raise InputError(f"{step}: no joint {step.args[0]} on a {obj.joints}-joint object")
        return SpatialTurn(joint, Side.DOWNSTREAM, step_turn(step, 1))

    def encode_step(self, obj: ArticulatedObject, configuration: SpatialConfiguration,
                    turn: SpatialTurn) -> PlanStep:
        """``(turn j_i q r1 r2)`` with ``r1`` the joint's current rotation."""
        if turn.side is not Side.DOWNSTREAM:
            raise InputError("the basic3d model turns only the downstream side of a joint")
        obj.moving_links(turn.joint, turn.side)  # validates the joint
        current = configuration.relative[turn.joint - 1]
        after = PRODUCT[turn.turn.rotation][current]
        return PlanStep("turn", (f"j{turn.joint}", turn.turn.value, rotation_name(current),
                                 rotation_name(after)))

    def moves(self, joints: int) -> tuple[SpatialTurn, ...]:
        """Six quarter turns of each joint's downstream side."""
        return tuple(SpatialTurn(i, Side.DOWNSTREAM, q)
                     for i in range(1, joints + 1) for q in QuarterTurn)
