"""One manipulation executed as the six primitives, with a typed outcome.

A manipulation turns one side of a joint by ±δ while the other side is held (README
"Robot loop", "Dispatcher"). In physics it is: **approach** (both hands above their grasp
points), **descend**, **close** (fingers around the link; the grasp counts only if both
fingers touch it), **rotate** (the turning hand follows the arc about the joint axis,
its yaw turning with it), **open**, **retreat** (up, then home). Every IK target of the
whole manipulation is solved before anything moves, so an unreachable grasp or an IK
failure is an outcome with the world untouched, never an exception.

While closed, the hand is welded to the link (a MuJoCo weld equality switched on after
both fingers are seen touching it, and off when the fingers open). Why: the fingers alone
pinch the wood through soft contacts, which creep under the torque a stiff joint needs to
turn (several N·m), so every rotation would look like a small slip; the weld keeps the
grasp rigid while the decision *whether* there is a grasp stays physical.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from artiplan.model import ArticulatedObject, Side
from artiplan.physics.ik import GripperTarget, IkStatus
from artiplan.physics.world import ChainPose, ContactEvent, ContactKind, PhysicsWorld

Point = tuple[float, float]
FrameHook = Callable[[PhysicsWorld], None]

_APPROACH_HEIGHT = 0.12  # metres above the grasp point
_ARC_STEP_DEG = 5.0
_SECONDS_PER_90_DEG = 2.0
_FRAME_EVERY = 0.2  # simulated seconds between video frames (rendering is the cost)


class Primitive(enum.Enum):
    """The six motions of one manipulation."""

    APPROACH = "approach"
    DESCEND = "descend"
    CLOSE = "close"
    ROTATE = "rotate"
    OPEN = "open"
    RETREAT = "retreat"


class Outcome(enum.Enum):
    """How a manipulation ended."""

    DONE = "done"
    SLIPPED = "slipped"  # the turning grasp let go during the rotation
    MISSED_GRASP = "missed grasp"  # the fingers closed without the link between them
    GRIPPER_FAILED = "gripper failed"  # a gripper did not close
    JAMMED = "jammed"  # links touched during the rotation; the motion stopped there
    UNREACHABLE = "unreachable"  # a grasp pose is outside an arm's reach
    IK_FAILURE = "ik failure"  # a pose along the rotation arc has no IK solution


@dataclass(frozen=True, slots=True)
class Grasp:
    """Where an arm takes a link: the link, the point on the table, the link's believed
    orientation (degrees; the fingers close across it)."""

    arm: str
    link: int
    point: Point
    link_deg: float


@dataclass(frozen=True, slots=True)
class Manipulation:
    """Turn the link grasped by ``turn`` by ``degrees`` about ``pivot`` (the believed
    joint position) while ``hold`` keeps the other side still (``None``: the table does)."""

    turn: Grasp
    hold: Grasp | None
    pivot: Point
    degrees: float


@dataclass(frozen=True, slots=True)
class Faults:
    """Faults to inject into one manipulation: the turning grasp slips after this fraction
    of the arc (``None``: no slip); these arms' grippers do not close."""

    slip_at: float | None = None
    failed_grippers: frozenset[str] = frozenset()


@dataclass(frozen=True, slots=True)
class PrimitiveRecord:
    """One primitive as executed: which, by which arm(s), when it ended (simulated s)."""

    primitive: Primitive
    arms: tuple[str, ...]
    time: float


@dataclass(frozen=True, slots=True)
class ManipulationResult:
    """What happened: the outcome, a one-line reason, the IK status of the plan, the
    primitives run, the contacts seen, and the simulated duration."""

    outcome: Outcome
    message: str
    ik_status: IkStatus
    primitives: tuple[PrimitiveRecord, ...] = ()
    contacts: tuple[ContactEvent, ...] = ()
    seconds: float = 0.0


@dataclass
class _Plan:
    """Joint-space waypoints of every arm involved, solved before moving."""

    high: dict[str, tuple[float, ...]] = field(default_factory=dict)
    above: dict[str, tuple[float, ...]] = field(default_factory=dict)
    at: dict[str, tuple[float, ...]] = field(default_factory=dict)
    arc: list[tuple[float, ...]] = field(default_factory=list)
    lifted: tuple[float, ...] = ()


#: Where the hands take the links, as a fraction of the link's length from the joint being
#: turned: the turning hand far out (a longer lever, and clear of the holding hand when
#: the links come to a right angle), the holding hand in the middle of its link.
TURN_GRASP, HOLD_GRASP = 0.75, 0.5


def manipulation_for(
    obj: ArticulatedObject,
    believed: ChainPose,
    rotation: tuple[int, Side, float],
    turn_arm: str,
    hold_arm: str | None,
) -> Manipulation:
    """The manipulation turning ``side`` of joint ``j_joint`` by ``degrees`` (the
    ``rotation`` triple), with grasp points and pivot taken from the ``believed`` pose."""
    joint, side, degrees = rotation
    points = believed.points(obj)
    pivot = points[joint - 1]
    if side is Side.DOWNSTREAM:
        turned, turned_at, held = joint, TURN_GRASP, joint - 1
    else:
        turned, turned_at, held = joint - 1, 1.0 - TURN_GRASP, joint
    turn = Grasp(
        turn_arm, turned, believed.along(obj, turned, turned_at), believed.orientations[turned - 1]
    )
    hold = None
    if held >= 1 and hold_arm is not None:
        hold = Grasp(
            hold_arm, held, believed.along(obj, held, HOLD_GRASP), believed.orientations[held - 1]
        )
    return Manipulation(turn, hold, pivot, degrees)


class Executor:
    """Runs manipulations in a :class:`PhysicsWorld`, calling ``on_frame`` every
    ``_FRAME_EVERY`` simulated seconds (for video)."""

    def __init__(self, world: PhysicsWorld, on_frame: FrameHook | None = None) -> None:
        self.world = world
        self._on_frame = on_frame
        self._steps_per_frame = max(1, round(_FRAME_EVERY / world.config.timestep))
        self._grasped: dict[str, int] = {}
        self._contacts: list[ContactEvent] = []
        self._records: list[PrimitiveRecord] = []

    def grasp_height(self) -> float:
        """Tool-centre height for a grasp: fingertips 4 mm above the table, so the finger
        pads close on the link's sides."""
        return 0.006 + self.world.arm.tips_below_tcp

    def execute(self, manipulation: Manipulation, faults: Faults = Faults()) -> ManipulationResult:
        """Execute ``manipulation`` through the six primitives."""
        self._contacts, self._records, self._grasped = [], [], {}
        start = self.world.time
        plan, failure = self._plan(manipulation)
        if failure is not None:
            return failure
        grasps = [g for g in (manipulation.hold, manipulation.turn) if g is not None]
        arms = tuple(g.arm for g in grasps)
        # Over the grasp point high up first: a joint-space path from home could dip.
        self._move({g.arm: plan.high[g.arm] for g in grasps}, 1.0, None)
        self._move({g.arm: plan.above[g.arm] for g in grasps}, 0.6, Primitive.APPROACH)
        # From here the fingers touching their link are intended, not contacts to report.
        self._grasped = {g.arm: g.link for g in grasps}
        self._move({g.arm: plan.at[g.arm] for g in grasps}, 0.6, Primitive.DESCEND)
        outcome = self._close(grasps, faults)
        if outcome is None:
            outcome = self._rotate(manipulation, plan, faults)
        self._open(arms)
        self._retreat(arms, plan)
        return self._result(outcome, IkStatus.SOLVED, start)

    def _result(self, outcome: Outcome, ik: IkStatus, start: float) -> ManipulationResult:
        messages = {
            Outcome.DONE: "rotation done",
            Outcome.SLIPPED: "the turning grasp slipped",
            Outcome.MISSED_GRASP: "a gripper closed on air",
            Outcome.GRIPPER_FAILED: "a gripper failed to close",
            Outcome.JAMMED: "links touched during the rotation",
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

    def _plan(self, m: Manipulation) -> tuple[_Plan, ManipulationResult | None]:
        plan = _Plan()
        z = self.grasp_height()
        for grasp in (m.hold, m.turn):
            if grasp is None:
                continue
            kin = self.world.kinematics[grasp.arm]
            best = None
            for yaw in (grasp.link_deg + 90.0, grasp.link_deg - 90.0):
                at = kin.solve(GripperTarget(*grasp.point, z, yaw), kin.home)
                if at.status is not IkStatus.SOLVED:
                    continue
                above = kin.solve(GripperTarget(*grasp.point, z + _APPROACH_HEIGHT, yaw), at.q)
                high = kin.solve(
                    GripperTarget(*grasp.point, z + 3 * _APPROACH_HEIGHT, yaw), above.q
                )
                arc = self._arc(m, yaw, at.q) if grasp is m.turn else []
                solved = above.status is IkStatus.SOLVED and high.status is IkStatus.SOLVED
                if solved and arc is not None:
                    best = (high.q, above.q, at.q, arc)
                    break
            if best is None:
                failed = self._unreachable(grasp, m)
                return plan, failed
            plan.high[grasp.arm], plan.above[grasp.arm], plan.at[grasp.arm], arc_q = best
            if grasp is m.turn:
                plan.arc = arc_q
        return plan, None

    def _unreachable(self, grasp: Grasp, m: Manipulation) -> ManipulationResult:
        kin = self.world.kinematics[grasp.arm]
        z = self.grasp_height()
        reach = any(
            kin.solve(GripperTarget(*grasp.point, z, y), kin.home).status is IkStatus.SOLVED
            for y in (grasp.link_deg + 90.0, grasp.link_deg - 90.0)
        )
        outcome = Outcome.IK_FAILURE if reach and grasp is m.turn else Outcome.UNREACHABLE
        where = f"({grasp.point[0]:.2f}, {grasp.point[1]:.2f})"
        message = (
            f"the {grasp.arm} arm cannot follow the arc turning l{grasp.link}"
            if outcome is Outcome.IK_FAILURE
            else f"the {grasp.arm} arm cannot reach l{grasp.link} at {where}"
        )
        return ManipulationResult(outcome, message, IkStatus.UNREACHABLE)

    def _arc(
        self, m: Manipulation, yaw: float, q0: tuple[float, ...]
    ) -> list[tuple[float, ...]] | None:
        """IK along the arc of the turning hand, every ``_ARC_STEP_DEG``; ``None`` if any
        pose along it has no solution."""
        kin = self.world.kinematics[m.turn.arm]
        steps = max(1, math.ceil(abs(m.degrees) / _ARC_STEP_DEG))
        px, py = m.pivot
        dx, dy = m.turn.point[0] - px, m.turn.point[1] - py
        z = self.grasp_height()
        q, waypoints = q0, []
        for k in range(1, steps + 1):
            a = math.radians(m.degrees * k / steps)
            c, s = math.cos(a), math.sin(a)
            target = GripperTarget(
                px + c * dx - s * dy, py + s * dx + c * dy, z, yaw + math.degrees(a)
            )
            solution = kin.solve(target, q)
            if solution.status is not IkStatus.SOLVED:
                return None
            q = solution.q
            waypoints.append(q)
        return waypoints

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
            self.world.weld(grasp.arm, grasp.link, True)
        return None

    def _rotate(self, m: Manipulation, plan: _Plan, faults: Faults) -> Outcome:
        arm = m.turn.arm
        seconds = _SECONDS_PER_90_DEG * abs(m.degrees) / 90.0 / max(1, len(plan.arc))
        slip_index = None
        if faults.slip_at is not None:
            slip_index = min(len(plan.arc) - 1, int(faults.slip_at * len(plan.arc)))
        jammed = False

        def self_contact() -> bool:
            return any(e.kind is ContactKind.SELF for e in self._contacts)

        for index, q in enumerate(plan.arc):
            if index == slip_index:
                # The grip gives: the link stays where it is and the hand comes away.
                self.world.weld(arm, m.turn.link, False)
                self._grasped.pop(arm, None)
                self._fingers((arm,), self.world.arm.finger_open, 0.2)
                self._move({arm: plan.above[arm]}, 0.5, None)
                break
            if not self._move({arm: q}, seconds, None, stop_on=self_contact):
                jammed = True
                break
        if not jammed:
            self._tick(round(0.4 / self.world.config.timestep))  # let the actuators converge
        self._records.append(PrimitiveRecord(Primitive.ROTATE, (arm,), self.world.time))
        if jammed:
            return Outcome.JAMMED
        return Outcome.SLIPPED if slip_index is not None else Outcome.DONE

    def _open(self, arms: tuple[str, ...]) -> None:
        for arm in arms:
            link = self._grasped.get(arm)
            if link is not None:
                self.world.weld(arm, link, False)
        self._fingers(arms, self.world.arm.finger_open, 0.4)
        self._grasped = {}
        self._records.append(PrimitiveRecord(Primitive.OPEN, arms, self.world.time))

    def _retreat(self, arms: tuple[str, ...], plan: _Plan) -> None:
        lift = {}
        for arm in arms:
            kin = self.world.kinematics[arm]
            tcp, _ = kin.tcp(self.world.arm_q(arm))
            current = self.world.arm_q(arm)
            up = kin.solve(
                GripperTarget(
                    float(tcp[0]), float(tcp[1]), float(tcp[2]) + 0.1, _yaw_of(kin.tcp(current)[1])
                ),
                current,
            )
            lift[arm] = up.q if up.status is IkStatus.SOLVED else plan.above[arm]
        self._move(lift, 0.5, None)
        self._move({arm: plan.high[arm] for arm in arms}, 0.6, None)
        self._move({arm: self.world.kinematics[arm].home for arm in arms}, 1.0, Primitive.RETREAT)
        self._tick(round(0.3 / self.world.config.timestep))


def _yaw_of(rotation: np.ndarray) -> float:
    """The finger-axis yaw (degrees) of a top-down tool rotation."""
    return math.degrees(math.atan2(float(rotation[1, 1]), float(rotation[0, 1])))
