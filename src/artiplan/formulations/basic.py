"""The basic formulation (paper, Fig. 3): ``(angle-joint a j_i)`` is the relative joint angle.

The gripper rule (docs/explanation/models.md): a step on ``j_i`` holds
``l_{i−1}`` (nothing for ``j1``: the table holds ``l0``) and turns ``l_i … l_n``, whichever
link ``?link1`` names. Under that rule every operator is exact, so both variants have the
paper's operators and differ only in their header comment.
"""

from __future__ import annotations

from dataclasses import dataclass

from artiplan.formulations.formulation import Formulation
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.kinds import Model, Variant
from artiplan.formulations.terms import Move
from artiplan.model import Side
from artiplan.pddl.syntax import AndEffect, Effect
from artiplan.plan import PlanStep

_MEANING = (
    "basic formulation (Fig. 3): (angle-joint ?a j_i) is the RELATIVE joint angle",
    "theta(l_i) - theta(l_{i-1}). A step on ?joint j_i means: hold l_{i-1} (the table",
    "for j1) and turn l_i ... l_n by one step, whichever link ?link1 names.",
)

_VARIANT = {
    Variant.PAPER: ("paper variant: Fig. 3 literally.",),
    Variant.EXACT: (
        "exact variant: identical to the paper's operators; the gripper rule above makes",
        "every ground operator exact.",
    ),
}


@dataclass(frozen=True, slots=True)
class BasicFormulation(Formulation):
    """Relative joint angles; one operator changes one joint's angle by ±δ."""

    model = Model.BASIC
    frame = AngleFrame.RELATIVE
    sides = (Side.DOWNSTREAM,)

    def comments(self) -> tuple[str, ...]:
        """What the model and the variant mean."""
        return (*_MEANING, *_VARIANT[self.variant])

    def effect(self, direction: int) -> Effect:
        """Only ``?joint`` changes."""
        return AndEffect(self.direct_effect())

    def turning_side(self, step: PlanStep, turning: int, joint: int) -> Side:
        """Always the downstream side (the gripper rule)."""
        return Side.DOWNSTREAM

    def moves(self, joints: int) -> tuple[Move, ...]:
        """Either binding of ``j_i``'s links shifts the angle of ``j_i`` alone."""
        return tuple(
            move
            for i in range(1, joints + 1)
            for move in (Move(i, i, i, i - 1, i), Move(i, i, i - 1, i, i))
        )
