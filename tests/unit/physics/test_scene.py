"""The MJCF scene: the object's bodies, masses and joint characters, the arm model."""

from __future__ import annotations

import math

import pytest

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject
from artiplan.physics.arms import ARM_MODELS, arm_model
from artiplan.physics.ik import GripperTarget, IkStatus
from artiplan.physics.scene import JointCharacter, SceneConfig
from artiplan.physics.world import ChainPose, PhysicsWorld


def test_links_weigh_what_their_wood_weighs(three_stiff: PhysicsWorld) -> None:
    config = SceneConfig()
    expected = 0.2 * config.link_width * config.link_thickness * config.wood_density
    for link in (1, 2, 3):
        assert three_stiff.model.body(f"l{link}").mass[0] == pytest.approx(expected, rel=1e-6)


def test_stiff_joints_resist_more_than_loose_ones() -> None:
    assert JointCharacter.STIFF.frictionloss > 10 * JointCharacter.LOOSE.frictionloss
    assert JointCharacter.STIFF.damping > JointCharacter.LOOSE.damping


def test_placing_and_reading_a_pose_round_trips(three_stiff: PhysicsWorld) -> None:
    pose = ChainPose((-0.2, 0.1), (30.0, 120.0, 75.0))
    three_stiff.place(pose)
    read = three_stiff.pose()
    assert read.base == pytest.approx(pose.base, abs=1e-9)
    assert read.orientations == pytest.approx(pose.orientations, abs=1e-6)


@pytest.mark.parametrize("name", list(ARM_MODELS))
def test_every_arm_model_mounts_twice_with_its_joints_and_actuators(name: str) -> None:
    world = PhysicsWorld(ArticulatedObject.uniform(2, 0.2), JointCharacter.LOOSE, arm=name)
    model = ARM_MODELS[name][1]
    for arm in ("left", "right"):
        for joint in (*model.arm_joints, *model.finger_joints):
            assert world.model.actuator(f"{arm}/{joint}").id >= 0
        tcp, _ = world.kinematics[arm].tcp(world.kinematics[arm].home)
        assert tcp[2] > 0.3  # the retreated hand is well above the table


def test_unknown_arm_model_is_an_input_error() -> None:
    with pytest.raises(InputError, match="unknown arm model"):
        arm_model("abb-yumi")


def test_ik_reaches_a_point_in_front_and_not_one_far_away(three_stiff: PhysicsWorld) -> None:
    kin = three_stiff.kinematics["left"]
    target = GripperTarget(-0.3, -0.1, 0.02, 90.0)
    solution = kin.solve(target, kin.home)
    assert solution.status is IkStatus.SOLVED
    position, _ = kin.tcp(solution.q)
    assert math.dist(position, (target.x, target.y, target.z)) < 0.005
    assert kin.solve(GripperTarget(-0.3, 0.9, 0.02, 90.0), kin.home).status is IkStatus.UNREACHABLE


def test_an_arm_folded_onto_its_own_base_is_a_contact(three_stiff: PhysicsWorld) -> None:
    from artiplan.physics.world import ContactKind

    home = {arm: kin.home for arm, kin in three_stiff.kinematics.items()}
    assert three_stiff.contacts_at(home, {}) == []
    # The elbow folded to 164°, as IK solves a grasp 26 cm from the UR10's base: the
    # forearm lies on the base, which the actuators cannot push through.
    folded = {**home, "left": (-0.68, -0.53, 2.87, -4.25, -1.57, 0.86)}
    kinds = {(e.kind, e.first, e.second) for e in three_stiff.contacts_at(folded, {})}
    assert (ContactKind.ARM_SELF, "left/base_link", "left/forearm_link") in kinds
