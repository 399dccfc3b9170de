"""One manipulation executed as the six primitives, with a typed outcome.

In physics a manipulation (:mod:`artiplan.physics.manipulation`) is: **approach** (both
hands above their grasp points), **descend**, **close** (fingers around the link; the grasp
counts only if both fingers touch it), **rotate** (the turning hand follows the arc about
the joint axis, its yaw turning with it; in a slide both hands move along one line),
**open**, **retreat** (up, then home). Every IK target is solved first
(:mod:`artiplan.physics.motion`), so an unreachable grasp or an IK failure is an outcome
with the world untouched, never an exception.

While closed, the hand is welded to the link (a MuJoCo weld equality switched on after
both fingers are seen touching it, and off when the fingers open). Why: the fingers alone
pinch the wood through soft contacts, which creep under the torque a stiff joint needs to
turn (several N·m), so every rotation would look like a small slip; the weld keeps the
grasp rigid while the decision *whether* there is a grasp stays physical.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from artiplan.physics.ik import GripperTarget, IkStatus
from artiplan.physics.manipulation import (
    NO_FAULTS,
    Faults,
    Grasp,
    Manipulation,
    ManipulationResult,
    Outcome,
    Primitive,
    PrimitiveRecord,
)
from artiplan.physics.motion import MotionPlan, continuous, plan_motion
from artiplan.physics.world import ArmWorld, ContactEvent, ContactKind

FrameHook = Callable[[ArmWorld], None]
#: Told as each primitive ends; ``True`` asks the manipulation to stop there.
PhaseHook = Callable[[Primitive], bool]

_SECONDS_PER_90_DEG = 2.0
_SECONDS_PER_METRE = 10.0  # a slide: 10 cm/s, slow enough for the dragged links to follow
_SETTLE_SECONDS = 0.3
_FRAME_EVERY = 0.4  # simulated seconds between video frames (rendering is the cost)


class Executor:
    """Runs manipulations in a :class:`~artiplan.physics.world.ArmWorld`, calling ``on_frame`` every
    ``_FRAME_EVERY`` simulated seconds (for video)."""

    def __init__(self, world: ArmWorld, on_frame: FrameHook | None = None) -> None:
        self.world = world
        self._on_frame = on_frame
        self._steps_per_frame = max(1, round(_FRAME_EVERY / world.config.timestep))
        self._grasped: dict[str, int] = {}
        self._contacts: list[ContactEvent] = []
        self._records: list[PrimitiveRecord] = []
        #: Told as each primitive ends (a ROS action's live feedback, a cancel's chance).
        self.on_phase: PhaseHook | None = None

    def execute(self, manipulation: Manipulation, faults: Faults = NO_FAULTS) -> ManipulationResult:
        """Execute ``manipulation`` through the six primitives (``on_phase`` told as each
        ends; a stop it asks for before the rotation opens the hands and retreats)."""
        self._contacts, self._records, self._grasped = [], [], {}
        start = self.world.time
        plan = plan_motion(self.world, manipulation)
        if isinstance(plan, ManipulationResult):
            return plan
        grasps = [g for g in (manipulation.hold, manipulation.turn) if g is not None]
        arms = tuple(g.arm for g in grasps)
        # Over the grasp point high up first: a joint-space path from home could dip.
        self._move({g.arm: plan.high[g.arm] for g in grasps}, 1.0, None)
        self._move({g.arm: plan.above[g.arm] for g in grasps}, 0.6, Primitive.APPROACH)
        outcome = Outcome.STOPPED if self._phase(Primitive.APPROACH) else None
        if outcome is None:
            # From here the fingers touching their link are intended, not contacts to report.
            self._grasped = {g.arm: g.link for g in grasps}
            self._move({g.arm: plan.at[g.arm] for g in grasps}, 0.6, Primitive.DESCEND)
            outcome = Outcome.STOPPED if self._phase(Primitive.DESCEND) else None
        if outcome is None:
            # Let the arms settle on the grasp pose: a UR10 under way still lags its
            # set-point by a few millimetres, enough for a finger to land on the link's top.
            self._tick(round(_SETTLE_SECONDS / self.world.config.timestep))
            outcome = self._close(grasps, faults)
            if self._phase(Primitive.CLOSE) and outcome is None:
                outcome = Outcome.STOPPED
        if outcome is None:
            outcome = self._rotate(manipulation, plan, faults)
            self._phase(Primitive.ROTATE)  # a stop asked for now is the release that follows
        self._open(arms)
        self._phase(Primitive.OPEN)
        self._retreat(arms, plan)
        self._phase(Primitive.RETREAT)
        result = self._result(outcome, IkStatus.SOLVED, start)
        if manipulation.slides and outcome is Outcome.DONE:
            result = replace(result, message="slide done")
        return result

    def _phase(self, primitive: Primitive) -> bool:
        """Tell ``on_phase`` that ``primitive`` ended; whether it asks to stop."""
        return self.on_phase is not None and self.on_phase(primitive)

    def clear_view(self) -> bool:
        """Raise both arms from home out of the overhead camera's view (their ``clear``
        pose); ``False``, and nothing moves, if the arm model has no such pose."""
        kinematics = self.world.kinematics
        poses = {arm: kin.clear for arm, kin in kinematics.items()}
        if any(q is None for q in poses.values()):
            return False
        self._move({arm: q for arm, q in poses.items() if q is not None}, 0.8, None)
        self._tick(round(0.2 / self.world.config.timestep))  # still, for a sharp picture
        return True

    def go_home(self) -> None:
        """Bring both arms back to their retreated pose, where every manipulation starts."""
        self._move({arm: kin.home for arm, kin in self.world.kinematics.items()}, 0.8, None)
        self._tick(round(0.2 / self.world.config.timestep))

    def _result(self, outcome: Outcome, ik: IkStatus, start: float) -> ManipulationResult:
        messages = {
            Outcome.DONE: "rotation done",
            Outcome.SLIPPED: "the turning grasp slipped",
            Outcome.MISSED_GRASP: "a gripper closed on air",
            Outcome.GRIPPER_FAILED: "a gripper failed to close",
            Outcome.JAMMED: "links touched during the rotation",
            Outcome.STOPPED: "stopped on request before the rotation: hands opened, arms home",
        }
        return ManipulationResult(
            outcome,
            messages.get(outcome, outcome.value),
            ik,
            tuple(self._records),
            tuple(self._contacts),
            self.world.time - start,
        )

    # -- planning ---------------------------------------------------------------------

    # -- motion -----------------------------------------------------------------------

    def _move(
        self,
        targets: dict[str, tuple[float, ...]],
        seconds: float,
        primitive: Primitive | None,
        stop_on: Callable[[], bool] | None = None,
    ) -> bool:
        """Drive the arms to ``targets`` in joint space (smooth-step interpolation of the
        position actuators' set-points); ``False`` if ``stop_on`` stopped it early."""
        world = self.world
        # From the last set-point, not the measured angles: consecutive moves then make one
        # continuous trajectory, and tracking lag under load does not pile up.
        starts = {arm: np.array(world.arm_command(arm)) for arm in targets}
        steps = max(1, round(seconds / world.config.timestep))
        stopped = False
        for k in range(1, steps + 1):
            s = k / steps
            s = s * s * (3 - 2 * s)
            for arm, goal in targets.items():
                q = starts[arm] + s * (np.array(goal) - starts[arm])
                world.set_arm(arm, tuple(float(v) for v in q))
            self._tick()
            if stop_on is not None and stop_on():
                stopped = True
                break
        if primitive is not None:
            self._records.append(PrimitiveRecord(primitive, tuple(targets), world.time))
        return not stopped

    def _tick(self, steps: int = 1) -> None:
        for _ in range(steps):
            self.world.step()
            if self._on_frame is not None and self.world.data.time % _FRAME_EVERY < 1e-9 + (
                self.world.config.timestep
            ):
                self._on_frame(self.world)
        for event in self.world.contacts(self._grasped):
            if not self._contacts or (event.kind, event.first, event.second) != (
                self._contacts[-1].kind,
                self._contacts[-1].first,
                self._contacts[-1].second,
            ):
                self._contacts.append(event)

    def _fingers(self, arms: tuple[str, ...], opening: float, seconds: float) -> None:
        for arm in arms:
            self.world.set_fingers(arm, opening)
        for _ in range(max(1, round(seconds / self.world.config.timestep))):
            self._tick()

    def _close(self, grasps: list[Grasp], faults: Faults) -> Outcome | None:
        closing = tuple(g.arm for g in grasps if g.arm not in faults.failed_grippers)
        self._fingers(closing, 0.0, 0.5)
        self._records.append(PrimitiveRecord(Primitive.CLOSE, closing, self.world.time))
        if len(closing) < len(grasps):
            return Outcome.GRIPPER_FAILED
        for grasp in grasps:
            if not self.world.fingers_on(grasp.arm, grasp.link):
                return Outcome.MISSED_GRASP
        for grasp in grasps:
            body = self.world.held_body(grasp.arm, grasp.link)
            self._grasped[grasp.arm] = body
            self.world.weld(grasp.arm, body, True)
        return None

    def _rotate(self, m: Manipulation, plan: MotionPlan, faults: Faults) -> Outcome:
        arm = m.turn.arm
        seconds = _SECONDS_PER_90_DEG * abs(m.degrees) / 90.0 / max(1, len(plan.arc))
        if m.slides:
            seconds = _SECONDS_PER_METRE * math.hypot(*m.shift) / max(1, len(plan.arc))
        slip_index = None
        if faults.slip_at is not None:
            slip_index = min(len(plan.arc) - 1, int(faults.slip_at * len(plan.arc)))
        jammed = False

        def self_contact() -> bool:
            return any(e.kind is ContactKind.SELF for e in self._contacts)

        for index, q in enumerate(plan.arc):
            if index == slip_index:
                # The grip gives: the link stays where it is and the hand comes away.
                self.world.weld(arm, self._grasped.get(arm, m.turn.link), False)
                self._grasped.pop(arm, None)
                self._fingers((arm,), self.world.arm.finger_open, 0.2)
                self._move({arm: plan.above[arm]}, 0.5, None)
                break
            targets = {arm: q}
            if m.hold is not None and plan.hold_arc:
                targets[m.hold.arm] = plan.hold_arc[index]
            if not self._move(targets, seconds, None, stop_on=self_contact):
                jammed = True
                break
        if not jammed:
            self._tick(round(0.4 / self.world.config.timestep))  # let the actuators converge
        self._records.append(PrimitiveRecord(Primitive.ROTATE, (arm,), self.world.time))
        if jammed:
            return Outcome.JAMMED
        return Outcome.SLIPPED if slip_index is not None else Outcome.DONE

    def _open(self, arms: tuple[str, ...]) -> None:
        # The weld goes only once the fingers have come off the link: switched off while
        # they still pinch it, the pull of the dragged links twists the link inside the
        # pinch, and the lift that follows can flip it out of the table's plane.
        self._fingers(arms, self.world.arm.finger_open, 0.15)
        for arm in arms:
            link = self._grasped.get(arm)
            if link is not None:
                self.world.weld(arm, link, False)
        self._fingers(arms, self.world.arm.finger_open, 0.25)
        self._grasped = {}
        self._records.append(PrimitiveRecord(Primitive.OPEN, arms, self.world.time))

    def _retreat(self, arms: tuple[str, ...], plan: MotionPlan) -> None:
        lift = {arm: self._lifted(arm) for arm in arms}
        self._move(lift, 0.5, None)
        self._move({arm: plan.high[arm] for arm in arms}, 0.6, None)
        self._move({arm: self.world.kinematics[arm].home for arm in arms}, 1.0, Primitive.RETREAT)
        self._tick(round(0.3 / self.world.config.timestep))

    def _lifted(self, arm: str) -> tuple[float, ...]:
        """The arm's joints with the open hand straight up from where it is (10 cm, else
        5 cm), on the same IK branch: another branch would swing the fingers, still around
        the link, through it. Where neither lift has such a solution the hand stays."""
        kin = self.world.kinematics[arm]
        current = self.world.arm_q(arm)
        tcp, rotation = kin.tcp(current)
        for rise in (0.1, 0.05):
            target = GripperTarget(
                float(tcp[0]), float(tcp[1]), float(tcp[2]) + rise, _yaw_of(rotation)
            )
            up = kin.solve_from(target, current)
            if up.status is IkStatus.SOLVED and continuous(up.q, current, _LIFT_JOINT_STEP):
                return up.q
        return current


_LIFT_JOINT_STEP = 1.0  # radians: a 10 cm lift turns a UR10 joint by a few tenths at most


def _yaw_of(rotation: np.ndarray) -> float:
    """The finger-axis yaw (degrees) of a top-down tool rotation."""
    return math.degrees(math.atan2(float(rotation[1, 1]), float(rotation[0, 1])))
