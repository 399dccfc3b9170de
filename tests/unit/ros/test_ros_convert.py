"""The ROS layer's checks and conversions, on the generated message classes (no graph)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("artiplan_interfaces", reason="the ROS 2 interfaces are not built "
                                                  "(make setup)")

from artiplan_interfaces.msg import ObjectState, PlanStep

from artiplan.model import ArticulatedObject, Side
from artiplan.plan import PlanStep as GroundStep
from artiplan.robot.dispatch import Manipulation
from artiplan.robot.scene import Pose
from artiplan.ros import convert
from artiplan.ros.graph import INTERFACES, full_name, table
from artiplan.ros.settings import Settings

OBJ = ArticulatedObject.uniform(3, 0.2)


def state(pose: Pose) -> ObjectState:
    return convert.state_of_pose(ObjectState, OBJ, pose, source=ObjectState.SOURCE_TAGS)


def test_a_pose_round_trips_through_an_object_state() -> None:
    pose = Pose((0.1, -0.2), (10.0, 100.0, 190.0))
    msg = state(pose)
    convert.check_object_state(msg, 3)
    assert [link.name for link in msg.links] == ["l1", "l2", "l3"]
    assert list(msg.joint_angles_deg) == pytest.approx([10.0, 90.0, 90.0])
    back = convert.pose_of_state(msg)
    assert back.base == pytest.approx(pose.base)
    assert back.orientations == pytest.approx(pose.orientations)


@pytest.mark.parametrize(("change", "reason"), [
    (lambda m: m.links.pop(), "expected 3 links, got 2"),
    (lambda m: setattr(m.links[1], "orientation_deg", math.nan), "link 2 has a value that"),
    (lambda m: setattr(m, "base_x", math.inf), "the base position is not finite"),
    (lambda m: setattr(m.links[0], "name", "l7"), "link 1 is called 'l7'"),
    (lambda m: setattr(m, "source", 9), "unknown source 9"),
])
def test_a_malformed_object_state_is_rejected_with_the_reason(change: object,
                                                               reason: str) -> None:
    msg = state(Pose((0.0, 0.0), (0.0, 0.0, 0.0)))
    change(msg)  # type: ignore[operator]
    with pytest.raises(convert.Rejected, match=re.escape(reason)):
        convert.check_object_state(msg, 3)


def test_a_link_not_seen_keeps_no_orientation_and_no_pose() -> None:
    msg = convert.object_state(ObjectState, OBJ, (0.0, 0.0), (0.0, None, 90.0),
                               (None, None, None), source=0)
    assert convert.orientations(msg) == (0.0, None, 90.0)
    with pytest.raises(convert.Rejected, match="not every link was seen"):
        convert.pose_of_state(msg)


@pytest.mark.parametrize("m", [
    Manipulation(2, Side.DOWNSTREAM, 1, 2, 1),
    Manipulation(1, Side.DOWNSTREAM, -1, 1, None),
    Manipulation(3, Side.UPSTREAM, 1, 2, 3),
])
def test_a_plan_step_means_the_manipulation_it_was_made_of(m: Manipulation) -> None:
    msg = convert.plan_step(PlanStep, 0, GroundStep("increase-angle", ("j2",)), m, step_deg=90)
    assert msg.rotation_deg == 90.0 * m.direction
    assert convert.manipulation_of_step(msg, OBJ) == m


@pytest.mark.parametrize(("fields", "reason"), [
    ({"joint": 9, "rotation_deg": 90.0}, "joint 9 is not a joint"),
    ({"joint": 1, "side": 1, "rotation_deg": 90.0}, "no upstream link"),
    ({"joint": 2, "rotation_deg": 0.0}, "not a finite, non-zero angle"),
    ({"joint": 2, "side": 4, "rotation_deg": 90.0}, "unknown side 4"),
    ({"joint": 2, "rotation_deg": 90.0, "turned_link": 3, "held_link": 1}, "do not match"),
])
def test_a_malformed_plan_step_is_rejected(fields: dict[str, object], reason: str) -> None:
    with pytest.raises(convert.Rejected, match=re.escape(reason)):
        convert.manipulation_of_step(PlanStep(**fields), OBJ)


def test_unwrapping_keeps_successive_readings_continuous() -> None:
    from artiplan.formulations import AngleFrame
    from artiplan.robot.perception import in_frame, unwrapped

    assert unwrapped(359.0, 1.0) == pytest.approx(-1.0)
    assert unwrapped(181.0, 170.0) == pytest.approx(181.0)
    assert unwrapped(5.0, None) == 5.0
    assert in_frame(AngleFrame.RELATIVE, (10.0, None, 30.0, 50.0)) == (10.0, None, None, 20.0)


def test_the_pinhole_of_camera_info_sees_what_the_physics_camera_sees() -> None:
    from artiplan.perception.cloud import Intrinsics
    from artiplan.ros.depth import quaternion_matrix
    from artiplan.ros.perception import Pinhole

    width, height, fovy, above, tag = 240, 160, 40.0, 2.2, 0.021
    pinhole = Intrinsics.from_fovy(width, height, fovy)
    focal = pinhole.fx
    k = [focal, 0.0, pinhole.cx, 0.0, pinhole.fy, pinhole.cy, 0.0, 0.0, 1.0]
    # The overhead camera looks straight down: MuJoCo's identity, the optical frame (x
    # right, y down, z forward) flipped from MuJoCo's camera axes (y up, looking along −z).
    rotation = np.eye(3) @ np.diag([1.0, -1.0, -1.0])
    to_table = Pinhole(k, np.array([0.0, 0.0, above]), rotation).to_plane(tag)
    for u, v in ((0.0, 0.0), (239.0, 159.0), (120.5, 40.25)):
        # The formula of artiplan.physics.camera.Cameras.observe.
        x = (u + 0.5 - width / 2) / focal * (above - tag)
        y = -(v + 0.5 - height / 2) / focal * (above - tag)
        assert to_table(u, v) == pytest.approx([x, y, tag])
    # A quaternion of that rotation (w=0, x=1: 180° about x) gives the same matrix.
    assert quaternion_matrix(0.0, 1.0, 0.0, 0.0) == pytest.approx(rotation)


def test_settings_pass_to_every_node_as_parameters() -> None:
    args = Settings(seed=4, forced_slips=(1, 3), noise_deg=0.5).arguments()
    assert args[0] == "--ros-args"
    pairs = dict(a.split(":=") for a in args[2::2])
    assert pairs["seed"] == "4" and pairs["forced_slips"] == "[1,3]"
    assert pairs["noise_deg"] == "0.5" and pairs["backend"] == "kinematic"


def test_an_unknown_backend_or_preset_is_refused() -> None:
    from artiplan.errors import InputError

    with pytest.raises(InputError, match="unknown robot backend 'gazebo'"):
        Settings(backend="gazebo")
    with pytest.raises(InputError, match="unknown preset"):
        Settings(preset="nine-soft")


def test_the_graph_table_names_every_interface_the_nodes_use() -> None:
    source = Path(__file__).resolve().parents[3] / "src" / "artiplan" / "ros"
    used: set[str] = set()
    for path in source.glob("*.py"):
        for found in re.findall(r'topic\(f?"([^"]+)"\)', path.read_text(encoding="utf-8")):
            name = found.replace("{CAMERA}", "overhead").replace("{child.name}", "<node>")
            used.add(f"/artiplan/{name}")
    assert len(used) >= 15
    listed = {full_name(i) for i in INTERFACES}
    assert used - listed == set()
    assert "/artiplan/execute_task" in listed and "| action |" in table()
