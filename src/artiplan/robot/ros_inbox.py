"""What the ROS node accepts from its topics, checked before the session sees it.

A ``link_poses`` message with the wrong number of poses or a non-finite value, malformed
``action_feedback`` JSON, and feedback for an action that is not in flight are refused with
a ``rejected`` status on ``plan_status`` (topic and reason); the node keeps serving. Under a
flood, a reason is announced at most once per :data:`QUIET_SECONDS` and the next
announcement counts what was suppressed, so ``plan_status`` stays readable (README, *Robot
loop*, ROS 2).
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Sequence

from artiplan.robot.ros_session import (
    NodeStatus,
    Outgoing,
    PlanningSession,
    StatusMessage,
    TagPoses,
    yaw_degrees,
)

#: Seconds between two announcements of the same rejection.
QUIET_SECONDS = 1.0
#: One pose as the node reads it: position x, y and the quaternion's z, w.
RawPose = tuple[float, float, float, float]


class Inbox:
    """The node's incoming messages: checked, then handed to the session."""

    def __init__(self, session: PlanningSession,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.session = session
        self.clock = clock
        self._last: dict[tuple[str, str], float] = {}
        self._suppressed: dict[tuple[str, str], int] = {}

    def reject(self, topic: str, kind: str, reason: str) -> list[Outgoing]:
        """A ``rejected`` status, unless the same kind was announced within the quiet time."""
        key, now = (topic, kind), self.clock()
        last = self._last.get(key)
        if last is not None and now - last < QUIET_SECONDS:
            self._suppressed[key] = self._suppressed.get(key, 0) + 1
            return []
        self._last[key] = now
        details: list[tuple[str, object]] = [("topic", topic), ("reason", reason)]
        suppressed = self._suppressed.pop(key, 0)
        if suppressed:
            details.append(("suppressed", suppressed))
        return [StatusMessage(NodeStatus.REJECTED, tuple(details))]

    def poses(self, raw: Sequence[RawPose]) -> list[Outgoing]:
        """A ``link_poses`` message: one finite pose per link, else rejected."""
        joints = self.session.config.obj.joints
        if len(raw) != joints:
            return self.reject("link_poses", "count",
                               f"expected {joints} poses (one per link), got {len(raw)}")
        for number, values in enumerate(raw, 1):
            if not all(math.isfinite(v) for v in values):
                return self.reject("link_poses", "not-finite",
                                   f"pose {number} has a value that is not finite: {values}")
        tags = TagPoses(tuple(yaw_degrees(qz, qw) for _, _, qz, qw in raw),
                        tuple((x, y) for x, y, _, _ in raw))
        return self.session.on_poses(tags)

    def feedback(self, text: str) -> list[Outgoing]:
        """An ``action_feedback`` message: ``{"id": N, "status": "…"}`` for the action in
        flight, else rejected."""
        try:
            message = json.loads(text)
        except (ValueError, RecursionError) as exc:
            return self.reject("action_feedback", "json", f"malformed JSON: {exc}"[:200])
        if not isinstance(message, dict) or not isinstance(message.get("status"), str) or (
                isinstance(message.get("id"), bool) or not isinstance(message.get("id"), int)):
            return self.reject("action_feedback", "shape",
                               'expected {"id": <action number>, "status": "<text>"}')
        in_flight = self.session.in_flight()
        if message["id"] != in_flight:
            now = f"action {in_flight} is" if in_flight is not None else "none is"
            return self.reject("action_feedback", "not-in-flight",
                               f"action {message['id']} is not in flight ({now})")
        return self.session.on_feedback(message["id"], message["status"])
