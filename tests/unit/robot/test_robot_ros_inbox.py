"""The ROS node's checks of incoming traffic, without ROS: wrong pose counts, non-finite
values, malformed feedback JSON, stray feedback, and floods (issue 11)."""

from __future__ import annotations

import json
import math

from artiplan.engines import registry
from artiplan.formulations import Model
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.robot.ros_inbox import QUIET_SECONDS, Inbox, RawPose
from artiplan.robot.ros_session import (
    ActionMessage,
    NodeConfig,
    NodeStatus,
    PlanningSession,
    StatusMessage,
)
from artiplan.robot.scene import Pose

GRID = Grid(90)
OBJ = ArticulatedObject.uniform(3, 0.2)
INITIAL = Configuration.from_degrees((0, 0, 0), GRID)
GOAL = Configuration.from_degrees((0, 90, 90), GRID)


class Clock:
    """A clock the test moves by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _raw(pose: Pose) -> list[RawPose]:
    return [(x, y, math.sin(math.radians(t) / 2), math.cos(math.radians(t) / 2))
            for (x, y), t in zip(pose.midpoints(OBJ), pose.orientations, strict=True)]


def _inbox(clock: Clock) -> Inbox:
    config = NodeConfig(OBJ, GRID, Model.CONDITIONAL, GOAL, planner="exact")
    return Inbox(PlanningSession(config, registry.create("exact")), clock)


def _rejected(messages: list[object]) -> dict[str, object]:
    assert len(messages) == 1 and isinstance(messages[0], StatusMessage)
    assert messages[0].status is NodeStatus.REJECTED
    return dict(json.loads(messages[0].to_json()))


POSE = Pose((-0.3, 0.0), tuple(float(d) for d in INITIAL.degrees()))


def test_a_wrong_pose_count_is_rejected_and_the_old_poses_kept() -> None:
    clock = Clock()
    inbox = _inbox(clock)
    assert inbox.poses(_raw(POSE)) == []
    message = _rejected(inbox.poses(_raw(POSE)[:2]))
    assert message == {"status": "rejected", "topic": "link_poses",
                       "reason": "expected 3 poses (one per link), got 2"}
    assert inbox.session.on_plan()[0]  # the first message's poses still plan


def test_nan_and_inf_poses_are_rejected() -> None:
    clock = Clock()
    inbox = _inbox(clock)
    for bad in (math.nan, math.inf, -math.inf):
        raw = _raw(POSE)
        raw[1] = (raw[1][0], bad, raw[1][2], raw[1][3])
        reason = _rejected(inbox.poses(raw))["reason"]
        assert isinstance(reason, str) and reason.startswith("pose 2 has a value that is not")
        clock.now += QUIET_SECONDS
    assert inbox.session.tags is None


def test_malformed_feedback_is_rejected() -> None:
    clock = Clock()
    inbox = _inbox(clock)
    for text, kind in (("{not json", "malformed JSON"), ("[1, 2]", "expected {"),
                       ('{"id": "1", "status": "achieved"}', "expected {"),
                       ("[" * 100_000, "malformed JSON")):
        reason = _rejected(inbox.feedback(text))["reason"]
        assert isinstance(reason, str) and reason.startswith(kind)
        clock.now += QUIET_SECONDS


def test_feedback_for_an_action_not_in_flight_is_rejected() -> None:
    clock = Clock()
    inbox = _inbox(clock)
    inbox.poses(_raw(POSE))
    assert _rejected(inbox.feedback('{"id": 7, "status": "achieved"}'))["reason"] == (
        "action 7 is not in flight (none is)")
    inbox.session.on_plan()
    action = inbox.session.on_dispatch()[2][0]
    assert isinstance(action, ActionMessage) and inbox.session.in_flight() == action.id
    clock.now += QUIET_SECONDS
    assert _rejected(inbox.feedback('{"id": 99, "status": "achieved"}'))["reason"] == (
        f"action 99 is not in flight (action {action.id} is)")


def test_a_flood_is_announced_once_a_second_with_a_count() -> None:
    clock = Clock()
    inbox = _inbox(clock)
    announced = [m for _ in range(1000) for m in inbox.feedback("{oops")]
    assert len(announced) == 1
    clock.now += QUIET_SECONDS
    again = _rejected(inbox.feedback("{oops"))
    assert again["suppressed"] == 999
    inbox.poses(_raw(POSE))
    assert inbox.session.on_plan()[0]  # still serving
