"""A ROS 2 node in the style of ROSPlan: knowledge base, problem generation, planning and
dispatch with feedback, for the articulated object (optional extra ``ros``).

Interface (all names under ``/artiplan``):

* ``link_poses`` (``geometry_msgs/PoseArray``, subscribed): one pose per link ``l1 … ln``,
  the QR tag at the link's midpoint; its yaw is the link's absolute orientation.
* ``plan`` (``std_srvs/Trigger``, served): regenerate the problem from the latest poses
  and the goal, plan; the response message is the plan in IPC format.
* ``dispatch`` (``std_srvs/Trigger``, served): start executing the current plan.
* ``action_dispatch`` (``std_msgs/String``, published): one JSON object per action — id,
  ground step, the physical rotation and the primitive sequence with arms.
* ``action_feedback`` (``std_msgs/String``, subscribed): JSON ``{"id", "status"}``; on
  ``achieved`` the node compares the perceived state with the expected one and dispatches
  the next action or replans; on anything else it replans.
* ``plan_status`` (``std_msgs/String``, published): JSON status changes (``planned``,
  ``replanned``, ``goal reached``, ``failed``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

from artiplan.engines import registry
from artiplan.engines.protocol import Limits, Status
from artiplan.errors import InternalError
from artiplan.formulations import Encoding, Model, Variant
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import PlanStep
from artiplan.robot.dispatch import choose_arms, manipulation_of, primitives
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.scene import Workspace

TOPIC = "/artiplan"


@dataclass(frozen=True, slots=True)
class NodeConfig:
    """What the node plans for: the object, grid, model, goal and planner."""

    obj: ArticulatedObject
    grid: Grid
    model: Model
    goal: Configuration
    planner: str = "builtin"
    max_replans: int = 5


def yaw_degrees(qz: float, qw: float) -> float:
    """The rotation about z of a planar quaternion ``(0, 0, qz, qw)``, in degrees."""
    return math.degrees(2.0 * math.atan2(qz, qw)) % 360.0


def perceived_configuration(model: Model, grid: Grid, yaws: list[float]) -> Configuration:
    """Discretise tag yaws: absolute orientations (conditional) or their differences (basic)."""
    if model is Model.CONDITIONAL:
        return Configuration(tuple(grid.nearest(y) for y in yaws), grid)
    previous, angles = 0.0, []
    for yaw in yaws:
        angles.append(grid.nearest(yaw - previous))
        previous = yaw
    return Configuration.from_relative(angles, grid)


def make_node(config: NodeConfig) -> Any:
    """Create the rclpy node (rclpy must be initialised by the caller)."""
    from geometry_msgs.msg import PoseArray
    from rclpy.node import Node
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    class ArtiplanNode(Node):
        """The knowledge base, planner and dispatcher behind the topics above."""

        def __init__(self) -> None:
            super().__init__("artiplan_planner")
            self.config = config
            self.spec = Encoding(config.model, Variant.EXACT, config.obj, config.grid)
            self.planner = registry.create(config.planner)
            self.yaws: list[float] | None = None
            self.midpoints: list[tuple[float, float]] = []
            self.kb: KnowledgeBase | None = None
            self.queue: list[PlanStep] = []
            self.current: tuple[int, PlanStep, Configuration] | None = None
            self.next_id = 1
            self.replans = 0
            # Feedback is judged on poses perceived after the action: feedback that arrives
            # before any new poses waits for them.
            self.fresh_poses = False
            self.waiting_feedback: Any = None
            self.create_subscription(PoseArray, f"{TOPIC}/link_poses", self._on_poses, 10)
            self.create_subscription(String, f"{TOPIC}/action_feedback", self._on_feedback, 10)
            self.dispatch_pub = self.create_publisher(String, f"{TOPIC}/action_dispatch", 10)
            self.status_pub = self.create_publisher(String, f"{TOPIC}/plan_status", 10)
            self.create_service(Trigger, f"{TOPIC}/plan", self._on_plan)
            self.create_service(Trigger, f"{TOPIC}/dispatch", self._on_dispatch)

        # -- knowledge base and planning ---------------------------------------------
        def _on_poses(self, msg: Any) -> None:
            if len(msg.poses) != config.obj.joints:
                self.get_logger().warn(f"expected {config.obj.joints} link poses")
                return
            self.yaws = [yaw_degrees(p.orientation.z, p.orientation.w) for p in msg.poses]
            self.midpoints = [(p.position.x, p.position.y) for p in msg.poses]
            self.fresh_poses = True
            if self.waiting_feedback is not None:
                feedback, self.waiting_feedback = self.waiting_feedback, None
                self._on_feedback(feedback)

        def _perceived(self) -> Configuration:
            if self.yaws is None:
                raise InternalError("no link poses to perceive")
            return perceived_configuration(config.model, config.grid, self.yaws)

        def _plan_now(self) -> tuple[bool, str]:
            if self.yaws is None:
                return False, "no link poses received yet"
            self.kb = KnowledgeBase(
                config.obj, config.grid, config.model, config.goal, self._perceived()
            )
            _, result = self.kb.plan(self.planner, Limits(cpu_seconds=60.0))
            if result.status is not Status.SOLVED or result.plan is None:
                self._status("failed", reason=f"planner: {result.status.value}")
                return False, f"{result.planner}: {result.status.value} {result.message}"
            self.queue = list(result.plan.steps)
            return True, result.plan.to_ipc()

        def _on_plan(self, request: Any, response: Any) -> Any:
            response.success, response.message = self._plan_now()
            if response.success:
                self._status("planned", steps=len(self.queue))
            return response

        # -- dispatch and feedback ------------------------------------------------------
        def _on_dispatch(self, request: Any, response: Any) -> Any:
            if self.kb is None:
                response.success, response.message = False, "no plan: call plan first"
                return response
            response.success = True
            response.message = f"dispatching {len(self.queue)} actions"
            self._dispatch_next()
            return response

        def _dispatch_next(self) -> None:
            if self.kb is None:
                return
            if self.kb.at_goal:
                self.current = None
                self._status("goal reached", replans=self.replans)
                return
            if not self.queue:
                self._replan("plan exhausted before the goal")
                return
            step = self.queue.pop(0)
            expected = self.kb.expected(step)
            m = manipulation_of(self.spec, step)
            arms = choose_arms(m, self.midpoints, Workspace())
            sequence = primitives(m, arms, config.grid.step) if arms is not None else []
            self.current = (self.next_id, step, expected)
            self.fresh_poses = False
            message = {
                "id": self.next_id,
                "step": str(step),
                "joint": m.joint,
                "side": m.side.value,
                "direction": m.direction,
                "turned": m.turned,
                "held": m.held,
                "primitives": [p.to_dict() for p in sequence],
                "expected_deg": list(expected.degrees()),
            }
            self.next_id += 1
            self.dispatch_pub.publish(String(data=json.dumps(message)))

        def _on_feedback(self, msg: Any) -> None:
            feedback = json.loads(msg.data)
            if self.current is None or feedback.get("id") != self.current[0] or self.kb is None:
                return
            if not self.fresh_poses:
                self.waiting_feedback = msg
                return
            _, _, expected = self.current
            perceived = self._perceived()
            if feedback.get("status") == "achieved" and perceived == expected:
                self.kb.belief = expected
                self._dispatch_next()
                return
            self._replan(
                f"action {feedback.get('id')} {feedback.get('status')}: observed "
                f"{list(perceived.degrees())}, expected {list(expected.degrees())}"
            )

        def _replan(self, reason: str) -> None:
            if self.replans >= config.max_replans:
                self._status("failed", reason=f"replan limit: {reason}")
                return
            self.replans += 1
            ok, _ = self._plan_now()
            if ok:
                self._status("replanned", reason=reason, replans=self.replans)
                self._dispatch_next()

        def _status(self, status: str, **details: object) -> None:
            self.status_pub.publish(String(data=json.dumps({"status": status, **details})))

    return ArtiplanNode()
