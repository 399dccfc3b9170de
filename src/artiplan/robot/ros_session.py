"""What the ROS 2 node does, without ROS: knowledge base, planning, dispatch and feedback.

:mod:`artiplan.robot.ros_node` wires a :class:`PlanningSession` to topics and services;
every handler here returns the messages to publish. Dispatch is the robot loop's own
:class:`~artiplan.robot.dispatch.Dispatcher` (contact sweep and reach on the estimate
from the tags); when no remaining rotation can go, the session reports ``blocked`` with
the refusals instead of dispatching.
"""

from __future__ import annotations

import enum
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from artiplan.engines.protocol import Limits, Planner, Status
from artiplan.formulations import Model, Rotation, formulation
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.robot.dispatch import Dispatch, Dispatcher, WorkspaceReach
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.scene import Point, Pose, Workspace

#: The robot's arms; the node does not track failed grippers.
ARMS = ("left", "right")


@dataclass(frozen=True, slots=True)
class NodeConfig:
    """What the node plans for: the object, grid, model, goal and planner."""

    obj: ArticulatedObject
    grid: Grid
    model: Model
    goal: Configuration
    planner: str = "builtin"
    max_replans: int = 5
    workspace: Workspace = field(default_factory=Workspace)


class NodeStatus(enum.Enum):
    """What ``plan_status`` announces."""

    PLANNED = "planned"
    REPLANNED = "replanned"
    GOAL_REACHED = "goal reached"
    FAILED = "failed"
    BLOCKED = "blocked"  # no remaining rotation can be executed: nothing is dispatched
    REJECTED = "rejected"  # a malformed or stray message (artiplan.robot.ros_inbox)


@dataclass(frozen=True, slots=True)
class StatusMessage:
    """One ``plan_status`` message."""

    status: NodeStatus
    details: tuple[tuple[str, object], ...] = ()

    def to_json(self) -> str:
        """The message text."""
        return json.dumps({"status": self.status.value, **dict(self.details)})


@dataclass(frozen=True, slots=True)
class ActionMessage:
    """One ``action_dispatch`` message: the action, its primitives and expected state."""

    id: int
    dispatch: Dispatch
    expected: Configuration

    def to_json(self) -> str:
        """The message text."""
        m = self.dispatch.manipulation
        return json.dumps(
            {
                "id": self.id,
                "step": str(self.dispatch.step),
                "joint": m.joint,
                "side": m.side.value,
                "direction": m.direction,
                "turned": m.turned,
                "held": m.held,
                "primitives": [p.to_dict() for p in self.dispatch.primitives],
                "expected_deg": list(self.expected.degrees()),
            }
        )


Outgoing = StatusMessage | ActionMessage


@dataclass(frozen=True, slots=True)
class TagPoses:
    """One ``link_poses`` message: each link's tag yaw (degrees) and position (metres)."""

    yaws: tuple[float, ...]
    midpoints: tuple[Point, ...]


def yaw_degrees(qz: float, qw: float) -> float:
    """The rotation about z of a planar quaternion ``(0, 0, qz, qw)``, in degrees."""
    return math.degrees(2.0 * math.atan2(qz, qw)) % 360.0


def perceived_configuration(model: Model, grid: Grid, yaws: Sequence[float]) -> Configuration:
    """Discretise tag yaws in the model's frame (absolute, or differences for basic)."""
    frame = formulation(model).frame
    return frame.configuration([grid.nearest(r) for r in frame.readings(yaws)], grid)


def tag_estimate(obj: ArticulatedObject, tags: TagPoses) -> Pose:
    """The pose the tags show: ``j1`` half a link behind the first tag, every yaw."""
    (x, y), theta = tags.midpoints[0], math.radians(tags.yaws[0])
    half = obj.lengths[0] / 2
    return Pose((x - half * math.cos(theta), y - half * math.sin(theta)), tags.yaws)


class PlanningSession:
    """The node's state: the latest tags, knowledge base, remaining rotations, the action
    in flight, and the feedback waiting for poses perceived after it."""

    def __init__(self, config: NodeConfig, planner: Planner) -> None:
        self.config = config
        self.planner = planner
        self.formulation = formulation(config.model)
        reach = WorkspaceReach(config.obj, config.workspace)
        self.dispatcher = Dispatcher(self.formulation, config.obj, config.grid, reach)
        self.tags: TagPoses | None = None
        self.kb: KnowledgeBase | None = None
        self.queue: list[Rotation] = []
        self.current: tuple[int, Configuration] | None = None
        self.next_id = 1
        self.replans = 0
        # Feedback is judged on poses perceived after the action: feedback that arrives
        # before any new poses waits for them.
        self.fresh = False
        self.waiting: tuple[int, str] | None = None

    def on_poses(self, tags: TagPoses) -> list[Outgoing]:
        """New tag poses; feedback that waited for them is handled now."""
        self.tags, self.fresh = tags, True
        if self.waiting is None:
            return []
        (action_id, status), self.waiting = self.waiting, None
        return self.on_feedback(action_id, status)

    def in_flight(self) -> int | None:
        """The id of the action dispatched and not yet judged, if any."""
        return None if self.current is None else self.current[0]

    def _perceived(self, tags: TagPoses) -> Configuration:
        return perceived_configuration(self.config.model, self.config.grid, tags.yaws)

    def plan(self) -> tuple[bool, str, list[Outgoing]]:
        """Regenerate the problem from the latest poses and plan: ok, response, messages."""
        if self.tags is None:
            return False, "no link poses received yet", []
        c = self.config
        self.kb = KnowledgeBase(c.obj, c.grid, c.model, c.goal, self._perceived(self.tags))
        _, result = self.kb.plan(self.planner, Limits(cpu_seconds=60.0))
        if result.status is not Status.SOLVED or result.plan is None:
            failed = StatusMessage(
                NodeStatus.FAILED, (("reason", f"planner: {result.status.value}"),)
            )
            return False, f"{result.planner}: {result.status.value} {result.message}", [failed]
        self.queue = [self.formulation.physical_rotation(c.obj, s) for s in result.plan]
        return True, result.plan.to_ipc(), []

    def on_plan(self) -> tuple[bool, str, list[Outgoing]]:
        """The ``plan`` service."""
        ok, text, messages = self.plan()
        if ok:
            messages.append(StatusMessage(NodeStatus.PLANNED, (("steps", len(self.queue)),)))
        return ok, text, messages

    def on_dispatch(self) -> tuple[bool, str, list[Outgoing]]:
        """The ``dispatch`` service: start executing the current plan."""
        if self.kb is None:
            return False, "no plan: call plan first", []
        return True, f"dispatching {len(self.queue)} actions", self.dispatch_next()

    def dispatch_next(self) -> list[Outgoing]:
        """The next action, the goal, a replan, or ``blocked``."""
        if self.kb is None or self.tags is None:
            return []
        if self.kb.at_goal:
            self.current = None
            return [StatusMessage(NodeStatus.GOAL_REACHED, (("replans", self.replans),))]
        if not self.queue:
            return self.replan("plan exhausted before the goal")
        readings = self.formulation.frame.readings(self.tags.yaws)
        estimate = tag_estimate(self.config.obj, self.tags)
        selection = self.dispatcher.select(self.queue, self.kb.belief, readings, estimate, ARMS)
        if selection.chosen is None:
            self.current = None
            refusals = [r.to_dict() for r in selection.refusals]
            reason = "no remaining rotation can be executed"
            return [StatusMessage(NodeStatus.BLOCKED, (("reason", reason), ("refusals", refusals)))]
        chosen = selection.chosen
        self.queue.pop(chosen.index)
        expected = self.kb.expected(chosen.step)
        self.current, self.fresh = (self.next_id, expected), False
        self.next_id += 1
        return [ActionMessage(self.current[0], chosen, expected)]

    def on_feedback(self, action_id: object, status: object) -> list[Outgoing]:
        """``action_feedback``: on ``achieved`` and the expected state, the next action;
        otherwise a replan."""
        if self.current is None or action_id != self.current[0] or self.kb is None:
            return []
        if not self.fresh or self.tags is None:
            self.waiting = (self.current[0], str(status))
            return []
        expected = self.current[1]
        perceived = self._perceived(self.tags)
        if status == "achieved" and perceived == expected:
            self.kb.belief = expected
            return self.dispatch_next()
        return self.replan(
            f"action {action_id} {status}: observed "
            f"{list(perceived.degrees())}, expected {list(expected.degrees())}"
        )

    def replan(self, reason: str) -> list[Outgoing]:
        """Plan again from the latest poses (up to ``max_replans`` times)."""
        if self.replans >= self.config.max_replans:
            return [StatusMessage(NodeStatus.FAILED, (("reason", f"replan limit: {reason}"),))]
        self.replans += 1
        ok, _, messages = self.plan()
        if not ok:
            return messages
        details = (("reason", reason), ("replans", self.replans))
        return [*messages, StatusMessage(NodeStatus.REPLANNED, details), *self.dispatch_next()]
