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
  ``replanned``, ``goal reached``, ``failed``, and ``blocked`` with the refusals when no
  remaining rotation can be executed — no arm pair reaches, or the motion would touch);
  ``rejected`` with the topic and reason for a malformed or stray message
  (:mod:`artiplan.robot.ros_inbox`).

The logic is :class:`~artiplan.robot.ros_session.PlanningSession`; this module only wires
it to rclpy.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from artiplan.engines import registry
from artiplan.robot.ros_inbox import Inbox, RawPose
from artiplan.robot.ros_session import (
    ActionMessage,
    NodeConfig,
    Outgoing,
    PlanningSession,
    perceived_configuration,
    yaw_degrees,
)

TOPIC = "/artiplan"

__all__ = ["TOPIC", "NodeConfig", "make_node", "perceived_configuration", "yaw_degrees"]


def _raw_poses(msg: Any) -> list[RawPose]:
    return [(p.position.x, p.position.y, p.orientation.z, p.orientation.w) for p in msg.poses]


class _Wiring:
    """The node's topics and services around one session."""

    def __init__(self, node: Any, session: PlanningSession) -> None:
        from geometry_msgs.msg import PoseArray
        from std_msgs.msg import String
        from std_srvs.srv import Trigger

        self.node, self.session, self.string = node, session, String
        self.inbox = Inbox(session)
        node.create_subscription(PoseArray, f"{TOPIC}/link_poses", self.on_poses, 10)
        node.create_subscription(String, f"{TOPIC}/action_feedback", self.on_feedback, 10)
        self.dispatch_pub = node.create_publisher(String, f"{TOPIC}/action_dispatch", 10)
        self.status_pub = node.create_publisher(String, f"{TOPIC}/plan_status", 10)
        node.create_service(Trigger, f"{TOPIC}/plan", self.on_plan)
        node.create_service(Trigger, f"{TOPIC}/dispatch", self.on_dispatch)

    def publish(self, messages: Sequence[Outgoing]) -> None:
        for message in messages:
            topic = self.dispatch_pub if isinstance(message, ActionMessage) else self.status_pub
            topic.publish(self.string(data=message.to_json()))

    def on_poses(self, msg: Any) -> None:
        self.publish(self.inbox.poses(_raw_poses(msg)))

    def on_feedback(self, msg: Any) -> None:
        self.publish(self.inbox.feedback(msg.data))

    def _respond(self, response: Any, answer: tuple[bool, str, list[Outgoing]]) -> Any:
        response.success, response.message, messages = answer
        self.publish(messages)
        return response

    def on_plan(self, request: Any, response: Any) -> Any:
        return self._respond(response, self.session.on_plan())

    def on_dispatch(self, request: Any, response: Any) -> Any:
        return self._respond(response, self.session.on_dispatch())


def make_node(config: NodeConfig) -> Any:
    """Create the rclpy node (rclpy must be initialised by the caller)."""
    from rclpy.node import Node

    node = Node("artiplan_planner")
    session = PlanningSession(config, registry.create(config.planner))
    _Wiring(node, session)  # the node's subscriptions and services hold its callbacks
    return node
