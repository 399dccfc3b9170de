"""The ``executive`` node: the ``ExecuteTask`` action server (``/artiplan/execute_task``).

It runs the robot loop of :mod:`artiplan.robot.loop` — the same monitor, dispatcher and
replanning as ``artiplan run`` — against the other nodes: its world is
:class:`~artiplan.ros.remote.RemoteWorld` (a look is a frame captured by the world and
read by the perception node, reach is the world's ``Reach``, each step is a
``Manipulate`` goal, a slide toward the arms a ``Slide`` goal) and its planner
:class:`~artiplan.ros.remote.ServicePlanner` (the
planner node's ``Plan``, given the problem the loop's knowledge base generates from the
belief, with the steps the robot found it cannot do
forbidden). Replanning is the executive's own job. Cancelling the goal is the designer's
abort: it is passed on to the step in flight, which stops at its next phase boundary (the
hands open and the arms go home; a rotation under way ends first), and the result says
aborted.
A node that does not answer within the timeout ends the task with ``node lost``.
"""

from __future__ import annotations

import contextlib
import math
import threading
from collections.abc import Callable
from typing import Any

from artiplan.engines import registry
from artiplan.errors import ArtiplanError
from artiplan.formulations import Model
from artiplan.model import Configuration, Grid
from artiplan.robot.events import (
    ActionEvent,
    BlockedEvent,
    Event,
    PerceiveEvent,
    PlanEvent,
    ReplanEvent,
)
from artiplan.robot.loop import RobotLoop, RunResult, Stop
from artiplan.robot.scene import preset
from artiplan.ros import convert
from artiplan.ros.node import (
    NodeLost,
    action_client,
    callback_group,
    make_base,
    settings_of,
    spin,
)
from artiplan.ros.remote import Aborted, RemoteWorld, Sensing, ServicePlanner, table_of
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


class Link:
    """The executive's side of the task's traffic (the world's services and actions, the
    planner, the states heard): a hidden node of its own (``_executive_link``) spun by a
    single-threaded executor on its own thread. The lifecycle node's multi-threaded
    executor, which the task's long callback needs, woke two threads per message: each
    answer took about 25 ms longer to reach the loop on the shared machine."""

    def __init__(self, owner: Any) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter

        # No clock of its own to keep: /clock would wake it five times a second.
        self.node = rclpy.create_node(
            "_executive_link", namespace="/artiplan", context=owner.context,
            parameter_overrides=[Parameter("use_sim_time", value=False)])
        self.executor = SingleThreadedExecutor(context=owner.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, name="executive-link", daemon=True)

    def start(self) -> None:
        """Spin the node (its entities made first: none joins a spinning wait set)."""
        self.thread.start()

    def _spin(self) -> None:
        from rclpy.executors import ExternalShutdownException

        with contextlib.suppress(ExternalShutdownException):  # the process is stopping
            self.executor.spin()

    def close(self) -> None:
        """Stop spinning and destroy the node."""
        self.executor.shutdown(timeout_sec=1.0)
        self.thread.join(2.0)
        self.node.destroy_node()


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
        from artiplan_interfaces.action import ExecuteTask, Manipulate, Slide
        from artiplan_interfaces.msg import ObjectState
        from artiplan_interfaces.msg import PlanStep as PlanStepMsg
        from artiplan_interfaces.srv import Capture, Plan, Reach
        from rclpy.action.server import ActionServer, CancelResponse, GoalResponse
        from rclpy.lifecycle import TransitionCallbackReturn

        self.ObjectState, self.PlanStepMsg = ObjectState, PlanStepMsg
        self.Capture, self.Reach, self.PlanSrv = Capture, Reach, Plan
        self.ExecuteTask = ExecuteTask
        g = callback_group()
        from rclpy.qos import DurabilityPolicy, QoSProfile

        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        link = self.link = Link(self)
        self.capture: Any = link.node.create_client(Capture, topic("world/capture"))
        self.reach: Any = link.node.create_client(Reach, topic("world/reach"))
        self.planning: Any = link.node.create_client(Plan, topic("plan"))
        self.manipulate: Any = action_client(link.node, Manipulate, topic("manipulate"))
        self.sliding: Any = action_client(link.node, Slide, topic("slide"))
        link.node.create_subscription(ObjectState, topic("object_state"),
                                      self._guarded(self.sensing.on_state, "object_state"), 50)
        link.node.create_subscription(ObjectState, topic("world/truth"),
                                      self._guarded(self.sensing.on_truth, "world/truth"),
                                      latched)
        link.start()
        # Latched: a perception node that restarts mid-task hears the last one.
        self.expected_pub = self.create_publisher(ObjectState, topic("expected_state"), latched)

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

    def destroy_node(self) -> None:
        """Destroy the link's node with this one."""
        link = getattr(self, "link", None)
        if link is not None:
            link.close()
        super().destroy_node()

    def _warm_up(self) -> None:
        """Build the task's knowledge base and its problem once, and the simulator of the
        expected effects, and the physics scene the table's edges come from: what the
        loop's first look and first step load (the ontology, its rules and queries, the
        PDDL parser and semantics, MuJoCo and OpenCV) is then loaded while the nodes come
        up, not while the first task waits."""
        import random

        from artiplan.pddl.parser import parse_domain, parse_problem
        from artiplan.robot.knowledge import KnowledgeBase
        from artiplan.robot.tasks import lying_task
        from artiplan.validate.semantics import Simulator

        s = self.settings
        table_of(s.backend == "physics")
        grid = Grid(s.step)
        initial, goal = lying_task(self.obj, grid, random.Random(s.seed))
        kb = KnowledgeBase(self.obj, grid, Model.parse(s.model), goal, initial)
        kb.problem_text()
        made = kb.formulation
        Simulator(parse_domain(made.domain_text(), "<warm-up>"),
                  parse_problem(made.problem_text(kb.instance()), "<warm-up>"))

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
