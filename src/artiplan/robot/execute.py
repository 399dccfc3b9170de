"""The kinematic executor: runs a primitive sequence on the simulated continuous object.

Fault model (all drawn from the run's one ``random.Random``):

* actuation error: every rotation is off by ``N(0, actuation_deg)``;
* grasp slip: with probability ``slip`` (or for sure on the action numbers in
  ``forced_slips``) the turning gripper slips and only a fraction ``U(0, 0.5)`` of the
  rotation happens (0.25 for forced slips) — often none that the camera can tell;
* a failing gripper: from action ``gripper_fails_at`` on, the named arm's gripper does not
  close; the grasp fails and the action does nothing;
* a missed grasp: the gripper goes to the link's *estimated* midpoint; if the real link is
  farther than ``grasp_tolerance`` from there, it closes on nothing (perception error
  becomes execution error here, and grows along the chain in the basic model);
* contact: the real motion is swept; if the chain would touch itself, the links jam and the
  motion stops where it was.

Dragged links follow through their joints with the preset's drift (loose vs stiff).
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from dataclasses import dataclass, field

from artiplan.model import ArticulatedObject, Side
from artiplan.robot.backend import (
    ContactRecord,
    Execution,
    Faults,
    Frame,
    Outcome,
    PrimitiveRecord,
    Record,
)
from artiplan.robot.dispatch import Kind, Manipulation, Primitive
from artiplan.robot.geometry import self_contact
from artiplan.robot.scene import JointKind, Point, Pose

FORCED_SLIP_FRACTION = 0.25
_SWEEP_DEG = 5.0


def _distance_to_link(obj: ArticulatedObject, pose: Pose, link: int, point: Point) -> float:
    a, b = pose.points(obj)[link - 1], pose.points(obj)[link]
    dx, dy = b[0] - a[0], b[1] - a[1]
    t = max(0.0, min(1.0, ((point[0] - a[0]) * dx + (point[1] - a[1]) * dy) / (dx * dx + dy * dy)))
    return math.hypot(point[0] - a[0] - t * dx, point[1] - a[1] - t * dy)


def _dragged_joints(obj: ArticulatedObject, m: Manipulation) -> range:
    """Joints inside the turning side that the gripper does not hold directly."""
    if m.side is Side.DOWNSTREAM:
        return range(m.joint + 1, obj.joints + 1)
    return range(2, m.joint - 1)


@dataclass(slots=True)
class _Run:
    """An execution in progress."""

    pose: Pose
    m: Manipulation
    outcome: Outcome = Outcome.DONE
    records: list[Record] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)
    grippers: dict[str, Point] = field(default_factory=dict)
    failed_arm: str | None = None
    slipped: bool = False

    def picture(self, caption: str) -> None:
        grippers = tuple(sorted(self.grippers.items()))
        self.frames.append(Frame(self.pose, caption, self.m.held, self.m.turned, grippers))

    def result(self) -> Execution:
        return Execution(
            self.pose, self.outcome, tuple(self.records), tuple(self.frames), self.failed_arm
        )


@dataclass(frozen=True, slots=True)
class Executor:
    """Runs primitives on the true pose of ``obj`` (joints of ``kind``) under ``faults``."""

    obj: ArticulatedObject
    kind: JointKind
    faults: Faults

    def _rotate(self, run: _Run, degrees: float, arm: str, caption: str) -> None:
        """Sweep the rotation; a contact jams the links where they were."""
        m, start = run.m, run.pose
        steps = max(1, math.ceil(abs(degrees) / _SWEEP_DEG))
        for s in range(1, steps + 1):
            candidate = start.turned(self.obj, m.joint, m.side, degrees * s / steps)
            contact = self_contact(self.obj, candidate)
            if contact is not None:
                run.outcome = Outcome.BLOCKED
                run.records.append(ContactRecord(contact, s / steps))
                break
            run.pose = candidate
            if (s in (steps // 3, 2 * steps // 3, steps) and steps >= 3) or s == steps:
                run.grippers[arm] = run.pose.midpoints(self.obj)[m.turned - 1]
                run.picture(caption)

    def _grasp(
        self,
        run: _Run,
        primitive: Primitive,
        estimate: Pose,
        action_number: int,
        rng: random.Random,
    ) -> bool:
        """Close a gripper on the estimated grasp point; ``False`` if that ends the action."""
        faults, arm = self.faults, primitive.arm
        target = estimate.midpoints(self.obj)[primitive.link - 1]
        if faults.failing_gripper == arm and action_number >= faults.gripper_fails_at:
            run.outcome, run.failed_arm = Outcome.GRIPPER_FAILED, arm
        elif _distance_to_link(self.obj, run.pose, primitive.link, target) > faults.grasp_tolerance:
            run.outcome = Outcome.MISSED
        if run.outcome is not Outcome.DONE:
            run.records.append(PrimitiveRecord(primitive, target, outcome=run.outcome))
            return False
        run.records.append(PrimitiveRecord(primitive, target))
        run.grippers[arm] = target
        if primitive.kind is Kind.GRASP:
            run.slipped = action_number in faults.forced_slips or rng.random() < faults.slip
        run.picture(f"{arm} {primitive.kind.value}s l{primitive.link}")
        return True

    def _turn(
        self,
        run: _Run,
        primitive: Primitive,
        command_deg: float,
        action_number: int,
        rng: random.Random,
    ) -> None:
        """Rotate by the command (a part of it after a slip), then let dragged links drift."""
        fraction = 1.0
        if run.slipped:
            forced = action_number in self.faults.forced_slips
            fraction = FORCED_SLIP_FRACTION if forced else rng.uniform(0.0, 0.5)
            run.outcome = Outcome.SLIPPED
        actual = command_deg * fraction + rng.gauss(0.0, self.faults.actuation_deg)
        slipped = Outcome.SLIPPED if run.slipped else None
        run.records.append(PrimitiveRecord(primitive, None, command_deg, actual, slipped))
        about = f"l{primitive.link} about j{primitive.joint}"
        caption = f"{primitive.arm} turns {about} ({command_deg:+.0f}°)"
        self._rotate(run, actual, primitive.arm, caption)
        if run.outcome is not Outcome.BLOCKED:
            for joint in _dragged_joints(self.obj, run.m):
                drift = rng.gauss(0.0, self.kind.drift_deg)
                run.pose = run.pose.turned(self.obj, joint, run.m.side, drift)

    def execute(
        self,
        pose: Pose,
        m: Manipulation,
        sequence: Sequence[Primitive],
        *,
        estimate: Pose,
        command_deg: float,
        action_number: int,
        rng: random.Random,
    ) -> Execution:
        """Execute ``sequence`` (from the dispatcher) from the true ``pose``.

        ``estimate`` is where the robot believes the object is (grasp targets);
        ``command_deg`` is the rotation it commands, to bring the turned link to its target.
        """
        run = _Run(pose, m)
        for primitive in sequence:
            if primitive.kind in (Kind.HOLD, Kind.GRASP):
                if not self._grasp(run, primitive, estimate, action_number, rng):
                    break
            elif primitive.kind is Kind.ROTATE:
                self._turn(run, primitive, command_deg, action_number, rng)
            else:
                run.grippers.pop(primitive.arm, None)
                run.records.append(PrimitiveRecord(primitive))
                run.picture(f"{primitive.arm} releases l{primitive.link}")
        return run.result()
