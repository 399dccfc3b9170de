"""The ROS node's logic without ROS: plan, dispatch through the loop's dispatcher, feedback,
and "blocked" (not empty primitives) when no arm pair reaches."""

from __future__ import annotations

import json

from artiplan.engines import registry
from artiplan.formulations import Model
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.robot.ros_session import (
    ActionMessage,
    NodeConfig,
    NodeStatus,
    PlanningSession,
    StatusMessage,
    TagPoses,
)
from artiplan.robot.scene import Pose, Workspace

GRID = Grid(90)
OBJ = ArticulatedObject.uniform(3, 0.2)
INITIAL = Configuration.from_degrees((0, 0, 0), GRID)
GOAL = Configuration.from_degrees((0, 90, 90), GRID)  # one turn: hold l1, turn l2 and l3


def _tags(pose: Pose) -> TagPoses:
    return TagPoses(pose.orientations, tuple(pose.midpoints(OBJ)))


def _session() -> PlanningSession:
    # a wide table: beyond x = 0.8 only the right arm reaches, and it cannot hold and turn
    wide = Workspace(half_width=2.0, band=1.6)
    config = NodeConfig(OBJ, GRID, Model.CONDITIONAL, GOAL, planner="exact", workspace=wide)
    return PlanningSession(config, registry.create("exact"))


def test_dispatch_feedback_and_goal() -> None:
    session = _session()
    pose = Pose((-0.3, 0.0), tuple(float(d) for d in INITIAL.degrees()))
    session.on_poses(_tags(pose))
    ok, plan, messages = session.on_plan()
    assert ok and "-angle" in plan
    assert [m.status for m in messages if isinstance(m, StatusMessage)] == [NodeStatus.PLANNED]
    ok, _, messages = session.on_dispatch()
    action = messages[0]
    assert ok and isinstance(action, ActionMessage)
    sent = json.loads(action.to_json())
    assert [p["kind"] for p in sent["primitives"]] == [
        "hold",
        "grasp",
        "rotate",
        "release",
        "release",
    ]
    assert (sent["joint"], sent["side"], sent["expected_deg"]) == (2, "downstream", [0, 90, 90])
    assert session.on_feedback(sent["id"], "achieved") == []  # waits for fresh poses
    moved = pose.turned(OBJ, 2, Side.DOWNSTREAM, 90.0)
    done = session.on_poses(_tags(moved))
    assert done == [StatusMessage(NodeStatus.GOAL_REACHED, (("replans", 0),))]


def test_no_arm_pair_reaching_is_a_blocked_status_not_empty_primitives() -> None:
    session = _session()
    far_right = Pose((0.85, 0.0), tuple(float(d) for d in INITIAL.degrees()))
    session.on_poses(_tags(far_right))
    assert session.on_plan()[0]
    ok, _, messages = session.on_dispatch()
    assert ok and not any(isinstance(m, ActionMessage) for m in messages)
    status = json.loads(messages[-1].to_json())
    assert status["status"] == "blocked"
    assert status["refusals"][0]["refused"] == "no free arm pair reaches the grasp points"
    assert session.current is None
