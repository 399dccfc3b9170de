"""The depth camera on ROS: a rendered, noisy frame through its three messages and back,
and the perception node's depth path fitting the chain to it (no graph)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("artiplan_interfaces", reason="the ROS 2 interfaces are not built "
                                                  "(make setup)")

from artiplan_interfaces.msg import ObjectState
from builtin_interfaces.msg import Time
from sensor_msgs.msg import Image

from artiplan.physics.depth import DepthCamera, DepthNoise
from artiplan.physics.scene import JointCharacter
from artiplan.physics.world import ChainPose, PhysicsWorld
from artiplan.robot.scene import Pose
from artiplan.ros import convert
from artiplan.ros.depth import depth_array, frame_messages, frame_of
from artiplan.ros.perception import DepthPerception
from artiplan.ros.settings import Settings

pytestmark = pytest.mark.slow

POSE = ChainPose((-0.45, -0.25), (15.0, 100.0, 20.0))


def test_a_depth_frame_survives_its_messages_and_the_chain_is_fitted_to_it() -> None:
    perception = DepthPerception(Settings(preset="three-loose", backend="physics",
                                          perception="depth"))
    world = PhysicsWorld(perception.obj, JointCharacter.LOOSE)
    world.place(POSE)
    camera = DepthCamera(world.model, DepthNoise(), np.random.default_rng(3))
    try:
        frame = camera.frame(world.data)
    finally:
        camera.close()
    image, info, pose = frame_messages(frame, Time(sec=7))
    assert (image.encoding, image.header.frame_id) == ("32FC1", "depth_optical_frame")
    back = frame_of(image, info, pose)
    np.testing.assert_array_equal(back.depth, frame.depth)  # NaN where no return, too
    assert back.intrinsics == frame.intrinsics
    assert np.allclose(back.pose.rotation, frame.pose.rotation, atol=1e-9)
    assert np.allclose(back.pose.position, frame.pose.position)
    # The last estimate, a bin away from the truth, tells which end is l1.
    perception.track.orientations = [0.0, 90.0, 0.0]
    state = perception.state(ObjectState, back)
    assert state.source == ObjectState.SOURCE_DEPTH
    found = [link.orientation_deg for link in state.links]
    assert all(link.seen and 0.6 <= link.confidence <= 1.0 for link in state.links)
    assert found == pytest.approx(list(POSE.orientations), abs=1.5)
    assert perception.track.orientations == pytest.approx(found)  # the next look's prior
    convert.check_object_state(state, perception.obj.joints)


def test_the_executive_s_expectation_is_the_next_prior_and_never_a_perception() -> None:
    perception = DepthPerception(Settings(preset="three-loose", backend="physics"))
    obj = perception.obj
    expected = convert.state_of_pose(ObjectState, obj, Pose((0.3, -0.2), (10.0, 100.0, 20.0)),
                                     ObjectState.SOURCE_EXPECTED)
    perception.expect(expected)
    assert perception.track.orientations == pytest.approx([10.0, 100.0, 20.0])
    assert perception.track.base == pytest.approx((0.3, -0.2))
    # An expectation is no perception, and a perception no expectation.
    with pytest.raises(convert.Rejected, match="a perceived state was wanted"):
        convert.check_object_state(expected, obj.joints)
    seen = convert.state_of_pose(ObjectState, obj, Pose((0.0, 0.0), (0.0, 0.0, 0.0)),
                                 ObjectState.SOURCE_DEPTH)
    with pytest.raises(convert.Rejected, match="an expected state was wanted"):
        perception.expect(seen)
    assert perception.track.orientations == pytest.approx([10.0, 100.0, 20.0])  # prior stays


def test_a_bad_depth_message_is_rejected_with_its_reason() -> None:
    perception = DepthPerception(Settings(preset="three-loose", backend="physics"))
    good = Image(height=2, width=3, encoding="32FC1", step=12)
    good.data = bytes(24)
    with pytest.raises(convert.Rejected, match="no camera_info"):
        perception.frame(good)
    colour = Image(height=2, width=3, encoding="rgb8", step=9)
    colour.data = bytes(18)
    with pytest.raises(convert.Rejected, match="expected 32FC1 for the depth image"):
        depth_array(colour)
    short = Image(height=2, width=3, encoding="32FC1", step=12)
    short.data = bytes(20)
    with pytest.raises(convert.Rejected, match="20 bytes, expected 24"):
        depth_array(short)
    assert depth_array(good).shape == (2, 3)
