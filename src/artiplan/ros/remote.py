"""The executive's view of the other nodes: the robot loop's world and planner made of
ROS calls (:mod:`artiplan.ros.executive` runs the loop on them).

:class:`RemoteWorld` is the loop's backend: a look is a frame captured by the world and read
by the perception node (:class:`Sensing` hears the states), reach is the world's ``Reach``,
each step is a ``Manipulate`` goal, to which a cancel of the task is passed on as it comes;
a slide of the object toward the arms is a ``Slide`` goal (:mod:`artiplan.ros.sliding`).
:class:`ServicePlanner` is the planner node's ``Plan`` service. A node that does not answer
within the timeout is :class:`~artiplan.ros.node.NodeLost`.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import ArtiplanError
from artiplan.formulations import AngleFrame, Model
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import Plan, PlanStep
from artiplan.robot.backend import Execution, Frame, Outcome, PrimitiveRecord, TagLook
from artiplan.robot.dispatch import ArmChoice, Kind, Manipulation, Primitive
from artiplan.robot.perception import in_frame, unwrapped
from artiplan.robot.reposition import Slide
from artiplan.robot.scene import Point, Pose
from artiplan.ros import convert
from artiplan.ros.node import NodeLost, call, wait_future
from artiplan.ros.planner import STATUSES

#: Seconds between two requests of a frame while none comes back (perception restarting).
RECAPTURE_SECONDS = 10.0


class Aborted(ArtiplanError):
    """The task's goal was cancelled."""


def nanoseconds(stamp: Any) -> int:
    """A ``builtin_interfaces/Time`` as integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def table_of(physics: bool) -> Point | None:
    """The world's table half-sizes (``None``: the kinematic world has no edges). Asked
    once while the executive comes up: it imports the physics scene (MuJoCo, OpenCV)."""
    if not physics:
        return None
    from artiplan.physics.scene import DEFAULT_CONFIG

    return DEFAULT_CONFIG.table_half_size


class Sensing:
    """What the executive hears: the latest object state and the world's truth."""

    def __init__(self, joints: int) -> None:
        self.joints = joints
        self.changed = threading.Condition()
        self.state: Any = None
        self.truth: Any = None

    def on_state(self, msg: Any) -> None:
        """An ``object_state`` message (a malformed one is the caller's to reject)."""
        convert.check_object_state(msg, self.joints)
        with self.changed:
            if self.state is None or nanoseconds(msg.header.stamp) >= nanoseconds(
                    self.state.header.stamp):
                self.state = msg
            self.changed.notify_all()

    def on_truth(self, msg: Any) -> None:
        """A ``world/truth`` message."""
        convert.check_object_state(msg, self.joints)
        with self.changed:
            self.truth = msg
            self.changed.notify_all()

    def state_since(self, stamp_ns: int, seconds: float) -> Any:
        """The first state of a frame taken at ``stamp_ns`` or later, or ``None``."""
        def fresh() -> bool:
            return self.state is not None and nanoseconds(self.state.header.stamp) >= stamp_ns

        with self.changed:
            return self.state if self.changed.wait_for(fresh, seconds) else None


class RemoteWorld:
    """The robot loop's backend made of the world and perception nodes (module docstring)."""

    def __init__(self, node: Any, obj: ArticulatedObject, grid: Grid,
                 cancelled: Callable[[], bool], on_dispatch: Callable[[int, Any], None]) -> None:
        self.node, self._obj, self.grid = node, obj, grid
        self.cancelled, self.on_dispatch = cancelled, on_dispatch
        self.timeout = node.settings.timeout
        self._orientations: list[float | None] = [None] * obj.joints
        self._base: Point = obj.base
        self.physics = node.settings.backend == "physics"
        self._table: Point | None = table_of(self.physics)

    @property
    def obj(self) -> ArticulatedObject:
        """The object manipulated."""
        return self._obj

    @property
    def table(self) -> Point | None:
        """The physics table's half-sizes; the kinematic world has no edges."""
        return self._table

    @property
    def pose(self) -> Pose:
        """The world's truth (for judging and traces only)."""
        sensing = self.node.sensing
        with sensing.changed:
            if not sensing.changed.wait_for(lambda: sensing.truth is not None, self.timeout):
                raise NodeLost("world/truth: nothing heard from the world")
            return convert.pose_of_state(sensing.truth)

    def reset(self, configuration: Configuration, goal: Configuration) -> None:
        """Nothing to do: the world node laid the object for its task when configured."""
        del configuration, goal

    def _check(self) -> None:
        if self.cancelled():
            raise Aborted("the task was cancelled")

    def _capture(self, clear_view: bool) -> Any:
        """A fresh object state: a frame taken now, read by the perception node."""
        deadline = time.monotonic() + self.timeout
        while True:
            self._check()
            request = self.node.Capture.Request(clear_view=clear_view)
            answer = call(self.node.capture, request, self.timeout, "world/capture")
            if not answer.success:
                raise NodeLost(f"world/capture: {answer.message}")
            state = self.node.sensing.state_since(nanoseconds(answer.stamp), RECAPTURE_SECONDS)
            if state is not None:
                return state
            if time.monotonic() > deadline:
                raise NodeLost(f"object_state: no perception of a new frame within "
                               f"{self.timeout:g} s")
            self.node.get_logger().warning("no object state for the frame yet: asking again")

    def look(self, frame: AngleFrame) -> TagLook:
        """One look: a captured frame's state, in ``frame`` (a tag hidden by the arms: the
        world raises them out of view and the frame is taken again)."""
        state = self._capture(clear_view=False)
        if self.physics and any(o is None for o in convert.orientations(state)):
            state = self._capture(clear_view=True)
        seen: list[float | None] = []
        for i, raw in enumerate(convert.orientations(state)):
            theta = None if raw is None else unwrapped(raw, self._orientations[i])
            if theta is not None:
                self._orientations[i] = theta
            seen.append(theta)
        if state.links[0].seen:
            self._base = (state.base_x, state.base_y)
        return TagLook(self._base, in_frame(frame, seen))

    def estimate_message(self, estimate: Pose) -> Any:
        """A pose the robot believes, as the ``ObjectState`` a goal carries."""
        return convert.state_of_pose(self.node.ObjectState, self._obj, estimate, 0)

    def _step(self, m: Manipulation, dispatch_id: int = 0) -> Any:
        step = PlanStep("manipulate", (f"j{m.joint}",))
        return convert.plan_step(self.node.PlanStepMsg, 0, step, m, step_deg=self.grid.step,
                                 dispatch_id=dispatch_id)

    def reach(self, manipulation: Manipulation, estimate: Pose, available: Sequence[str],
              command_deg: float) -> ArmChoice | None:
        """The world's answer to which arms reach."""
        self._check()
        request = self.node.Reach.Request(step=self._step(manipulation),
                                          estimate=self.estimate_message(estimate),
                                          available_arms=list(available),
                                          command_deg=float(command_deg))
        answer = call(self.node.reach, request, self.timeout, "world/reach")
        return ArmChoice(answer.turn_arm, answer.hold_arm or None) if answer.reachable else None

    def execute(self, manipulation: Manipulation, primitives: Sequence[Primitive], *,
                estimate: Pose, command_deg: float, action_number: int) -> Execution:
        """One ``Manipulate`` goal, to its result."""
        from artiplan_interfaces.action import Manipulate

        self._check()
        turn = next(p.arm for p in primitives if p.kind is Kind.GRASP)
        hold = next((p.arm for p in primitives if p.kind is Kind.HOLD), "")
        step = self._step(manipulation, action_number)
        goal = Manipulate.Goal(step=step, estimate=self.estimate_message(estimate), turn_arm=turn,
                               hold_arm=hold, command_deg=float(command_deg),
                               action_number=action_number)
        self.on_dispatch(action_number, step)
        result = self.run_goal(self.node.manipulate, goal, "manipulate")
        self.expect(estimate.turned(self._obj, manipulation.joint, manipulation.side,
                                     command_deg))
        if result.outcome == convert.MANIPULATE_ABORTED and self.cancelled():
            raise Aborted(f"the task was cancelled: {result.message}")
        outcome = convert.OUTCOMES.get(result.outcome, Outcome.IK_FAILED)
        records = tuple(
            PrimitiveRecord(p, None, command_deg, result.turned_deg,
                            None if outcome is Outcome.DONE else outcome)
            if p.kind is Kind.ROTATE else PrimitiveRecord(p)
            for p in primitives)
        return Execution(self.pose, outcome, records, (), result.failed_arm or None,
                         {"message": result.message})

    def slide(self, estimate: Pose, available: Sequence[str],
              action_number: int) -> tuple[Slide, Execution] | None:
        """The world's slide toward the arms (``None``: none helps, or this world cannot
        slide — the kinematic world, as in process)."""
        self._check()
        if not self.physics:
            return None
        from artiplan.ros.sliding import remote_slide

        done = remote_slide(self, estimate, available, action_number)
        if self.cancelled():
            raise Aborted("the task was cancelled")
        return done

    def expect(self, pose: Pose) -> None:
        """Tell perception where the step should have left the object: the next look's
        prior, as the in-process loop's (a turn of the upstream side swings ``j1`` far,
        and the pose before it would tell a symmetric chain's ends apart the wrong way)."""
        msg = convert.state_of_pose(self.node.ObjectState, self._obj, pose,
                                    convert.SOURCE_EXPECTED)
        msg.header.stamp, msg.header.frame_id = self.node.get_clock().now().to_msg(), "table"
        self.node.expected_pub.publish(msg)

    def run_goal(self, client: Any, goal: Any, what: str) -> Any:
        """Send ``goal`` to the world's action ``what`` and wait for its result (the task's
        cancel passed on); :class:`NodeLost` when the world is not there or refuses it."""
        if not client.wait_for_server(timeout_sec=self.timeout):
            raise NodeLost(f"{what}: the world's action server is not available")
        handle = wait_future(client.send_goal_async(goal), self.timeout, what)
        if not handle.accepted:
            raise NodeLost(f"{what}: the world refused the goal")
        return self.result_of(handle)

    def result_of(self, handle: Any) -> Any:
        """The ``Manipulate`` goal's result; the task's cancel is passed on to it as it
        comes (the world stops the step at its next phase boundary). A step takes as long
        as its motion: the world is lost only when it stops being."""
        future = handle.get_result_async()
        woken = threading.Event()
        future.add_done_callback(lambda _: woken.set())
        self.node.on_cancel = woken.set
        passed_on = False
        try:
            while not future.done():
                if self.cancelled() and not passed_on:
                    handle.cancel_goal_async()
                    passed_on = True
                if not woken.wait(self.timeout) and not self.node.world_alive():
                    raise NodeLost("manipulate: the world's action server is gone")
                woken.clear()
        finally:
            self.node.on_cancel = None
        answer = future.result()
        if answer is None:
            raise NodeLost("manipulate: no result")
        return answer.result

    def snapshot(self, caption: str) -> Frame:
        """The true pose (the world node has the pictures)."""
        return Frame(self.pose, caption)

    def judge(self) -> dict[str, object]:
        """Nothing beyond the configuration: the executive judges by the measured angles."""
        return {}


class ServicePlanner:
    """A planner that is the planner node's ``Plan`` service (the Planner protocol)."""

    def __init__(self, node: Any, name: str, model: Model,
                 cancelled: Callable[[], bool]) -> None:
        self.node, self._name, self.model, self.cancelled = node, name, model, cancelled

    @property
    def name(self) -> str:
        """The planner the service is asked to use."""
        return self._name

    def availability(self) -> Availability:
        """The service's planners are the planner node's concern."""
        return Availability(True)

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Plan the task in the PDDL files through ``/artiplan/plan``."""
        if self.cancelled():
            raise Aborted("the task was cancelled")
        request = self.node.PlanSrv.Request(
            planner=self._name, model=self.model.value, cpu_seconds=limits.cpu_seconds or 0.0,
            memory_mb=limits.memory_mb or 0, domain_pddl=domain.read_text(encoding="utf-8"),
            problem_pddl=problem.read_text(encoding="utf-8"))
        cpu = limits.cpu_seconds or 300.0
        answer = call(self.node.planning, request, max(self.node.settings.timeout, 2 * cpu),
                      "plan")
        status = STATUSES.get(answer.status, Status.ERROR)
        plan = None
        if status is Status.SOLVED:
            plan = Plan(tuple(PlanStep(s.action, tuple(s.arguments)) for s in answer.steps))
        return PlanResult(status, answer.planner, plan, wall_seconds=answer.planning_time,
                          message=answer.message)
