"""The ``executive`` node: the ``ExecuteTask`` action server (``/artiplan/execute_task``).

It runs the robot loop of :mod:`artiplan.robot.loop` — the same monitor, dispatcher and
replanning as ``artiplan run`` — against the other nodes: its world is
:class:`RemoteWorld` (a look is a frame captured by the world and read by the perception
node, reach is the world's ``Reach``, each step is a ``Manipulate`` goal) and its planner
:class:`ServicePlanner` (the planner node's ``Plan``, given the problem the loop's
knowledge base generates from the belief, with the steps the robot found it cannot do
forbidden). Replanning is the executive's own job. Cancelling the goal is the designer's
abort: it is passed on to the step in flight, which stops at its next phase boundary (the
hands open and the arms go home; a rotation under way ends first), and the result says
aborted.
A node that does not answer within the timeout ends the task with ``node lost``.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from artiplan.engines import registry
from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import ArtiplanError
from artiplan.formulations import AngleFrame, Model
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import Plan, PlanStep
from artiplan.robot.backend import Execution, Frame, Outcome, PrimitiveRecord, TagLook
from artiplan.robot.dispatch import ArmChoice, Kind, Manipulation, Primitive
from artiplan.robot.events import (
    ActionEvent,
    BlockedEvent,
    Event,
    PerceiveEvent,
    PlanEvent,
    ReplanEvent,
)
from artiplan.robot.loop import RobotLoop, RunResult, Stop
from artiplan.robot.perception import in_frame, unwrapped
from artiplan.robot.scene import Point, Pose, preset
from artiplan.ros import convert
from artiplan.ros.node import (
    NodeLost,
    call,
    callback_group,
    make_base,
    settings_of,
    spin,
    wait_future,
)
from artiplan.ros.planner import STATUSES
from artiplan.ros.settings import Settings, topic

#: How the loop's endings are told in the result.
OUTCOME_CODES = {
    Stop.GOAL_REACHED: 0,
    Stop.PLANNER_FAILED: 1,
    Stop.REPLAN_LIMIT: 2,
    Stop.ACTION_LIMIT: 3,
    Stop.BLOCKED: 4,
    Stop.WRONG_BELIEF: 5,
}
ABORTED, NODE_LOST, REJECTED = 6, 7, 8
#: Seconds between two requests of a frame while none comes back (perception restarting).
RECAPTURE_SECONDS = 10.0


class Aborted(ArtiplanError):
    """The task's goal was cancelled."""


def nanoseconds(stamp: Any) -> int:
    """A ``builtin_interfaces/Time`` as integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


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

    def __init__(self, node: ExecutiveNode, obj: ArticulatedObject, grid: Grid,
                 cancelled: Callable[[], bool], on_dispatch: Callable[[int, Any], None]) -> None:
        self.node, self._obj, self.grid = node, obj, grid
        self.cancelled, self.on_dispatch = cancelled, on_dispatch
        self.timeout = node.settings.timeout
        self._orientations: list[float | None] = [None] * obj.joints
        self._base: Point = obj.base
        physics = node.settings.backend == "physics"
        if physics:
            from artiplan.physics.scene import DEFAULT_CONFIG

            self._table: Point | None = DEFAULT_CONFIG.table_half_size
        else:
            self._table = None
        self.physics = physics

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

    def _estimate(self, estimate: Pose) -> Any:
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
                                          estimate=self._estimate(estimate),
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
        goal = Manipulate.Goal(step=step, estimate=self._estimate(estimate), turn_arm=turn,
                               hold_arm=hold, command_deg=float(command_deg),
                               action_number=action_number)
        self.on_dispatch(action_number, step)
        client = self.node.manipulate
        if not client.wait_for_server(timeout_sec=self.timeout):
            raise NodeLost("manipulate: the world's action server is not available")
        handle = wait_future(client.send_goal_async(goal), self.timeout, "manipulate")
        if not handle.accepted:
            raise NodeLost("manipulate: the world refused the goal")
        result = self._result_of(handle)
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

    def _result_of(self, handle: Any) -> Any:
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

    def __init__(self, node: ExecutiveNode, name: str, model: Model,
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


def task_goal(settings: Settings, goal: Any) -> tuple[Configuration | None, Model, str]:
    """An ``ExecuteTask`` goal checked: the goal configuration (``None``: the task's own),
    model and planner; :class:`convert.Rejected` for a malformed one."""
    obj, grid = preset(settings.preset).object(), Grid(settings.step)
    try:
        model = Model.parse(goal.model or settings.model)
    except ArtiplanError as exc:
        raise convert.Rejected(str(exc)) from None
    planner = goal.planner or settings.planner
    if planner not in registry.PLANNERS:
        raise convert.Rejected(f"unknown planner {planner!r}")
    angles = list(goal.goal_angles_deg)
    if not angles:
        return None, model, planner
    if len(angles) != obj.joints:
        raise convert.Rejected(f"expected {obj.joints} goal angles, got {len(angles)}")
    if not all(math.isfinite(a) and a == round(a) and round(a) % grid.step == 0
               for a in angles):
        raise convert.Rejected(f"goal angles must be whole multiples of {grid.step}°")
    return Configuration.from_relative([int(a) // grid.step for a in angles], grid), model, planner


class ExecutiveNode(make_base()):  # type: ignore[misc]
    """The executive as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("executive", namespace="/artiplan")
        self.settings = settings_of(self)
        self.obj = preset(self.settings.preset).object()
        self.sensing = Sensing(self.obj.joints)
        self.busy = threading.Lock()  # one task at a time: there is one robot
        self.on_cancel: Callable[[], None] | None = None
        from artiplan.ros.node import rejection

        self._reject = rejection(self, "the executive's inputs")

    def on_configure(self, state: Any) -> Any:
        from artiplan_interfaces.action import ExecuteTask, Manipulate
        from artiplan_interfaces.msg import ObjectState
        from artiplan_interfaces.msg import PlanStep as PlanStepMsg
        from artiplan_interfaces.srv import Capture, Plan, Reach
        from rclpy.action.client import ActionClient
        from rclpy.action.server import ActionServer, CancelResponse, GoalResponse
        from rclpy.lifecycle import TransitionCallbackReturn

        self.ObjectState, self.PlanStepMsg = ObjectState, PlanStepMsg
        self.Capture, self.Reach, self.PlanSrv = Capture, Reach, Plan
        self.ExecuteTask = ExecuteTask
        g = callback_group()
        self.capture = self.create_client(Capture, topic("world/capture"), callback_group=g)
        self.reach = self.create_client(Reach, topic("world/reach"), callback_group=g)
        self.planning = self.create_client(Plan, topic("plan"), callback_group=g)
        self.manipulate: Any = ActionClient(self, Manipulate, topic("manipulate"), callback_group=g)
        self.create_subscription(ObjectState, topic("object_state"),
                                 self._guarded(self.sensing.on_state, "object_state"), 50,
                                 callback_group=g)
        from rclpy.qos import DurabilityPolicy, QoSProfile

        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.create_subscription(ObjectState, topic("world/truth"),
                                 self._guarded(self.sensing.on_truth, "world/truth"), latched,
                                 callback_group=g)

        def accept(goal: Any) -> Any:
            if not self.active or self.busy.locked():
                return GoalResponse.REJECT
            return GoalResponse.ACCEPT

        def cancel(goal: Any) -> Any:
            wake = self.on_cancel  # a step in flight hears of it now, not at its end
            if wake is not None:
                wake()
            return CancelResponse.ACCEPT

        self.server = ActionServer(self, ExecuteTask, topic("execute_task"), self._execute,
                                   goal_callback=accept, callback_group=g,
                                   cancel_callback=cancel)
        self._warm_up()
        return TransitionCallbackReturn.SUCCESS

    def _warm_up(self) -> None:
        """Build the task's knowledge base and its problem once: what the loop's first
        look loads (the ontology, its rules and queries) is then loaded while the nodes
        come up, not while the first task waits."""
        import random

        from artiplan.robot.knowledge import KnowledgeBase
        from artiplan.robot.tasks import lying_task

        s = self.settings
        grid = Grid(s.step)
        initial, goal = lying_task(self.obj, grid, random.Random(s.seed))
        KnowledgeBase(self.obj, grid, Model.parse(s.model), goal, initial).problem_text()

    def _guarded(self, handler: Callable[[Any], None], where: str) -> Callable[[Any], None]:
        def guarded(msg: Any) -> None:
            try:
                handler(msg)
            except convert.Rejected as exc:
                self._reject(f"{where}: {exc}")

        return guarded

    def world_alive(self) -> bool:
        """Whether the world's action server is still there."""
        return bool(self.manipulate.server_is_ready())

    def _execute(self, handle: Any) -> Any:
        with self.busy:
            return self._run(handle)

    def _run(self, handle: Any) -> Any:
        ExecuteTask = self.ExecuteTask
        result = ExecuteTask.Result()
        try:
            goal, model, planner = task_goal(self.settings, handle.request)
        except convert.Rejected as exc:
            self._reject(f"execute_task: {exc}")
            result.outcome, result.reason = REJECTED, str(exc)
            handle.abort()
            return result
        config = self.settings.run_config()
        from dataclasses import replace

        config = replace(config, goal=goal, model=model)

        def cancelled() -> bool:
            return bool(handle.is_cancel_requested)

        def feedback(event: int, dispatch_id: int = 0, step: Any = None,
                     belief: Configuration | None = None, message: str = "") -> None:
            fb = ExecuteTask.Feedback(event=event, dispatch_id=dispatch_id, message=message)
            if step is not None:
                fb.step = step
            if belief is not None:
                fb.belief_deg = [float(d) for d in belief.relative_degrees()]
            handle.publish_feedback(fb)

        def on_event(event: Event) -> None:
            fb = ExecuteTask.Feedback
            if isinstance(event, PlanEvent):
                steps = len(event.steps or ())
                feedback(fb.EVENT_PLANNED, belief=event.initial,
                         message=f"{event.planner}: {event.status.value}, {steps} steps")
            elif isinstance(event, ActionEvent):
                kind = fb.EVENT_ACHIEVED if event.match else fb.EVENT_MISMATCH
                text = "as expected" if event.match else event.mismatch()
                feedback(kind, event.number, belief=event.percept.configuration, message=text)
            elif isinstance(event, ReplanEvent):
                feedback(fb.EVENT_REPLANNED, message=event.reason)
            elif isinstance(event, BlockedEvent):
                feedback(fb.EVENT_BLOCKED, message="; ".join(map(str, event.refusals)))
            elif isinstance(event, PerceiveEvent):
                feedback(fb.EVENT_PERCEIVED, belief=event.percept.configuration)

        def on_dispatch(number: int, step: Any) -> None:
            feedback(ExecuteTask.Feedback.EVENT_DISPATCHED, number, step,
                     message=f"action {number}")

        world = RemoteWorld(self, self.obj, Grid(config.step), cancelled, on_dispatch)
        service = ServicePlanner(self, planner, model, cancelled)
        try:
            run = RobotLoop(config, service, backend=world, on_event=on_event).run()
        except Aborted as exc:
            result.outcome, result.reason = ABORTED, str(exc)
            handle.canceled()
            return result
        except NodeLost as exc:
            self.get_logger().error(f"task ended: {exc}")
            result.outcome, result.reason = NODE_LOST, str(exc)
            handle.abort()
            return result
        return self._result(handle, run, result)

    def _result(self, handle: Any, run: RunResult, result: Any) -> Any:
        result.success, result.outcome = run.success, OUTCOME_CODES[run.stop]
        result.reason = run.reason or "goal reached"
        result.actions, result.replans = run.actions, run.replans
        result.final_error_deg = float(run.final_error_deg)
        if run.success:
            handle.succeed()
        else:
            handle.abort()
        return result


def main(args: list[str] | None = None) -> int:
    """Run the executive node in this process."""
    return spin(ExecutiveNode, args)
