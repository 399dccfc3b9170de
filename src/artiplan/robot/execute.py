"""The executor: runs a primitive sequence on the simulated continuous object, with faults.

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
from dataclasses import dataclass, field

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Side
from artiplan.robot.dispatch import Kind, Manipulation, Primitive
from artiplan.robot.geometry import self_contact
from artiplan.robot.scene import JointKind, Point, Pose

FORCED_SLIP_FRACTION = 0.25
_SWEEP_DEG = 5.0


@dataclass(frozen=True, slots=True)
class Faults:
    """What can go wrong during execution (see the module docstring)."""

    actuation_deg: float = 1.0
    slip: float = 0.0
    forced_slips: tuple[int, ...] = ()
    failing_gripper: str | None = None
    gripper_fails_at: int = 1
    grasp_tolerance: float = 0.06

    def __post_init__(self) -> None:
        if not self.actuation_deg >= 0:
            raise InputError(f"actuation error must be ≥ 0 degrees, got {self.actuation_deg}")
        if not 0 <= self.slip <= 1:
            raise InputError(f"slip probability must be in [0, 1], got {self.slip}")
        if self.failing_gripper not in (None, "left", "right"):
            raise InputError(f"no gripper called {self.failing_gripper!r} (left, right)")


@dataclass(frozen=True, slots=True)
class Frame:
    """One picture of the execution: the true pose, highlighted links, gripper positions."""

    pose: Pose
    caption: str
    held: int | None = None
    turned: int | None = None
    grippers: tuple[tuple[str, Point], ...] = ()


@dataclass(slots=True)
class Execution:
    """What executing one action did: the new true pose, per-primitive events, frames."""

    pose: Pose
    outcome: str = "done"  # done | slipped | missed | gripper-failed | blocked
    events: list[dict[str, object]] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)
    failed_arm: str | None = None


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


@dataclass(frozen=True, slots=True)
class Executor:
    """Runs primitives on the true pose of ``obj`` (joints of ``kind``) under ``faults``."""

    obj: ArticulatedObject
    kind: JointKind
    faults: Faults

    def _rotate(
        self,
        pose: Pose,
        m: Manipulation,
        degrees: float,
        run: Execution,
        *,
        grippers: dict[str, Point],
        arm: str,
        caption: str,
    ) -> Pose:
        steps = max(1, math.ceil(abs(degrees) / _SWEEP_DEG))
        reached = pose
        for s in range(1, steps + 1):
            candidate = pose.turned(self.obj, m.joint, m.side, degrees * s / steps)
            contact = self_contact(self.obj, candidate)
            if contact is not None:
                run.outcome = "blocked"
                run.events.append({"contact": str(contact), "at_fraction": round(s / steps, 3)})
                break
            reached = candidate
            if (s in (steps // 3, 2 * steps // 3, steps) and steps >= 3) or s == steps:
                turned_at = reached.midpoints(self.obj)[m.turned - 1]
                grippers[arm] = turned_at
                run.frames.append(self._frame(reached, m, grippers, caption))
        return reached

    def _frame(
        self, pose: Pose, m: Manipulation, grippers: dict[str, Point], caption: str
    ) -> Frame:
        return Frame(pose, caption, m.held, m.turned, tuple(sorted(grippers.items())))

    def execute(
        self,
        pose: Pose,
        m: Manipulation,
        sequence: list[Primitive],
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
        faults = self.faults
        run = Execution(pose)
        grippers: dict[str, Point] = {}
        slipped = False
        for primitive in sequence:
            event: dict[str, object] = primitive.to_dict()
            run.events.append(event)
            arm = primitive.arm
            if primitive.kind in (Kind.HOLD, Kind.GRASP):
                target = estimate.midpoints(self.obj)[primitive.link - 1]
                event["target"] = [round(target[0], 3), round(target[1], 3)]
                fails = faults.failing_gripper == arm and action_number >= faults.gripper_fails_at
                if fails:
                    run.outcome, run.failed_arm = "gripper-failed", arm
                elif (
                    _distance_to_link(self.obj, run.pose, primitive.link, target)
                    > faults.grasp_tolerance
                ):
                    run.outcome = "missed"
                if run.outcome != "done":
                    event["outcome"] = run.outcome
                    break
                grippers[arm] = target
                if primitive.kind is Kind.GRASP:
                    slipped = action_number in faults.forced_slips or rng.random() < faults.slip
                run.frames.append(
                    self._frame(
                        run.pose, m, grippers, f"{arm} {primitive.kind.value}s l{primitive.link}"
                    )
                )
            elif primitive.kind is Kind.ROTATE:
                fraction = 1.0
                if slipped:
                    fraction = (
                        FORCED_SLIP_FRACTION
                        if action_number in faults.forced_slips
                        else rng.uniform(0.0, 0.5)
                    )
                    run.outcome = "slipped"
                actual = command_deg * fraction + rng.gauss(0.0, faults.actuation_deg)
                event.update(commanded=round(command_deg, 2), actual=round(actual, 2))
                if slipped:
                    event["outcome"] = "slipped"
                caption = (
                    f"{arm} turns l{primitive.link} about j{primitive.joint} ({command_deg:+.0f}°)"
                )
                run.pose = self._rotate(
                    run.pose, m, actual, run, grippers=grippers, arm=arm, caption=caption
                )
                if run.outcome != "blocked":
                    for joint in _dragged_joints(self.obj, m):
                        run.pose = run.pose.turned(
                            self.obj, joint, m.side, rng.gauss(0.0, self.kind.drift_deg)
                        )
            else:
                grippers.pop(arm, None)
                run.frames.append(
                    self._frame(run.pose, m, grippers, f"{arm} releases l{primitive.link}")
                )
        return run
