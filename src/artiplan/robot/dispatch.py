"""The dispatcher: a ground plan action becomes the paper's primitive sequence (section 3).

For a step on joint ``j_i`` the robot (1) grasps and holds the link that must keep still,
(2) grasps the link to rotate, (3) rotates it by ±δ about ``j_i``, (4) releases both. Which
link turns follows the model's semantics (contract 5): basic — hold ``l_{i−1}``, turn the
downstream side from ``l_i``; conditional — ``?link1`` turns, ``?link2`` is held. Nothing is
held when the held link would be ``l0``: the table keeps it still. Arms are chosen by reach
on the grasp points (link midpoints) of the robot's current estimate.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.formulations import TaskSpec, physical_rotation
from artiplan.model import Side
from artiplan.plan import PlanStep
from artiplan.robot.scene import Point, Workspace


class Kind(enum.Enum):
    """The robot's primitive motions."""

    HOLD = "hold"
    GRASP = "grasp"
    ROTATE = "rotate"
    RELEASE = "release"


@dataclass(frozen=True, slots=True)
class Manipulation:
    """What one plan step means physically: turn ``side`` of ``joint`` by ``direction`` × δ.

    ``turned`` is the link the gripper turns; ``held`` the link kept still (``None``: the
    table, when it would be ``l0``).
    """

    joint: int
    side: Side
    direction: int
    turned: int
    held: int | None

    def __str__(self) -> str:
        sign = "+" if self.direction > 0 else "−"
        hold = f"hold l{self.held}, " if self.held is not None else ""
        return f"{hold}turn l{self.turned} about j{self.joint} by {sign}δ ({self.side.value})"


@dataclass(frozen=True, slots=True)
class Primitive:
    """One motion of one arm: ``kind`` on link ``link`` (rotations: about ``joint``)."""

    kind: Kind
    arm: str
    link: int
    joint: int = 0
    degrees: float = 0.0

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        out: dict[str, object] = {"kind": self.kind.value, "arm": self.arm, "link": f"l{self.link}"}
        if self.kind is Kind.ROTATE:
            out["joint"] = f"j{self.joint}"
            out["degrees"] = self.degrees
        return out

    def __str__(self) -> str:
        about = f" about j{self.joint} by {self.degrees:+g}°" if self.kind is Kind.ROTATE else ""
        return f"{self.arm}: {self.kind.value} l{self.link}{about}"


def manipulation_of(spec: TaskSpec, step: PlanStep) -> Manipulation:
    """What ground step ``step`` makes the robot do (the formulation's physical rotation)."""
    rotation = physical_rotation(spec, step)
    i = rotation.joint
    if rotation.side is Side.DOWNSTREAM:
        return Manipulation(i, rotation.side, rotation.direction, i, i - 1 or None)
    return Manipulation(i, rotation.side, rotation.direction, i - 1, i)


@dataclass(frozen=True, slots=True)
class ArmChoice:
    """Which arm turns and which holds (``None``: nothing to hold)."""

    turn: str
    hold: str | None


def choose_arms(
    rotation: Manipulation,
    midpoints: Sequence[Point],
    workspace: Workspace,
    available: Sequence[str] = ("left", "right"),
) -> ArmChoice | None:
    """Arms for ``rotation`` by reach on the grasp points; ``None`` if no arm pair reaches.

    Between feasible choices the arm on the grasp point's own side is preferred, so the
    arms do not cross.
    """
    arms = [arm for arm in workspace.arms if arm.name in available]
    turn_point = midpoints[rotation.turned - 1]
    if rotation.held is None:
        reaching = [arm for arm in arms if arm.reaches(turn_point)]
        reaching.sort(key=lambda arm: (turn_point[0] < 0) != (arm.name == "left"))
        return ArmChoice(reaching[0].name, None) if reaching else None
    hold_point = midpoints[rotation.held - 1]
    options: list[tuple[bool, ArmChoice]] = []
    for turn_arm in arms:
        for hold_arm in arms:
            if turn_arm is hold_arm:
                continue
            if turn_arm.reaches(turn_point) and hold_arm.reaches(hold_point):
                crossed = (turn_point[0] < hold_point[0]) != (turn_arm.name == "left")
                options.append((crossed, ArmChoice(turn_arm.name, hold_arm.name)))
    options.sort(key=lambda option: option[0])
    return options[0][1] if options else None


def primitives(rotation: Manipulation, arms: ArmChoice, step_deg: int) -> list[Primitive]:
    """The primitive sequence of one rotation: hold, grasp, rotate ±δ, release both."""
    sequence = []
    if rotation.held is not None and arms.hold is not None:
        sequence.append(Primitive(Kind.HOLD, arms.hold, rotation.held))
    sequence += [
        Primitive(Kind.GRASP, arms.turn, rotation.turned),
        Primitive(
            Kind.ROTATE,
            arms.turn,
            rotation.turned,
            rotation.joint,
            float(rotation.direction * step_deg),
        ),
        Primitive(Kind.RELEASE, arms.turn, rotation.turned),
    ]
    if rotation.held is not None and arms.hold is not None:
        sequence.append(Primitive(Kind.RELEASE, arms.hold, rotation.held))
    return sequence
