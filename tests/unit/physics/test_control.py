"""The six primitives on a real MuJoCo world: a grasp, one rotation, a slip, no reach."""

from __future__ import annotations

import math

import mujoco
import pytest

from artiplan.model import Side
from artiplan.physics.control import Executor
from artiplan.physics.ik import GripperTarget, IkStatus
from artiplan.physics.manipulation import (
    Faults,
    GraspSpots,
    ManipulationResult,
    Outcome,
    Primitive,
    manipulation_for,
)
from artiplan.physics.motion import grasp_height, plan_motion
from artiplan.physics.world import ChainPose, ContactKind, PhysicsWorld


def _joint2(pose: ChainPose) -> float:
    return pose.orientations[1] - pose.orientations[0]


def _start(world: PhysicsWorld) -> ChainPose:
    world.place(ChainPose((-0.3, 0.0), (0.0, 0.0, 0.0)))
    world.step(100)
    return world.pose()


def test_grasp_rotate_release_turns_the_joint_by_one_step(three_stiff: PhysicsWorld) -> None:
    before = _start(three_stiff)
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 90.0), "right", "left"
    )
    result = Executor(three_stiff).execute(manipulation)
    after = three_stiff.pose()
    assert result.outcome is Outcome.DONE, result.message
    assert [r.primitive for r in result.primitives] == list(Primitive)
    assert abs(_joint2(after) - _joint2(before) - 90.0) <= 3.0
    assert abs(after.orientations[0] - before.orientations[0]) <= 3.0  # l1 was held
    # Released: no weld left on, fingers open again.
    assert three_stiff.welded() == []
    assert three_stiff.finger_opening("right") > 0.03


def test_a_slip_leaves_the_link_short_of_the_target(three_stiff: PhysicsWorld) -> None:
    before = _start(three_stiff)
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, -90.0), "left", "right"
    )
    result = Executor(three_stiff).execute(manipulation, Faults(slip_at=0.4))
    turned = _joint2(three_stiff.pose()) - _joint2(before)
    assert result.outcome is Outcome.SLIPPED
    assert -70.0 < turned < -10.0


def test_a_failing_gripper_is_an_outcome(three_stiff: PhysicsWorld) -> None:
    before = _start(three_stiff)
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 90.0), "right", "left"
    )
    result = Executor(three_stiff).execute(
        manipulation, Faults(failed_grippers=frozenset({"left"}))
    )
    assert result.outcome is Outcome.GRIPPER_FAILED
    assert abs(_joint2(three_stiff.pose()) - _joint2(before)) < 3.0


def test_an_object_out_of_reach_is_unreachable_and_nothing_moves(
    three_stiff: PhysicsWorld,
) -> None:
    three_stiff.place(ChainPose((1.3, 0.0), (0.0, 0.0, 0.0)))  # beyond the table end
    before = three_stiff.pose()
    start = three_stiff.time
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 90.0), "right", "left"
    )
    result = Executor(three_stiff).execute(manipulation)
    assert result.outcome is Outcome.UNREACHABLE
    assert result.ik_status is IkStatus.UNREACHABLE
    assert "cannot reach" in result.message
    assert three_stiff.time == start
    assert three_stiff.pose() == before


def test_a_grasp_by_the_arm_s_own_base_is_found_on_another_ik_branch(
    three_stiff: PhysicsWorld,
) -> None:
    # l1 points at the right arm with its grasp point 26 cm from the left arm's base.
    three_stiff.place(ChainPose((0.0, -0.74), (90.0, 90.0, 90.0)))
    three_stiff.step(100)
    pose = three_stiff.pose()
    m = manipulation_for(three_stiff.obj, pose, (1, Side.DOWNSTREAM, 90.0), "left", None)
    kin = three_stiff.kinematics["left"]
    target = GripperTarget(*m.turn.point, grasp_height(three_stiff), m.turn.link_deg + 90.0)
    from_home = kin.solve(target, kin.home)
    assert from_home.status is IkStatus.SOLVED  # but the forearm lies on the base
    folded = three_stiff.contacts_at({"left": from_home.q}, {"left": 1})
    assert any(e.kind is ContactKind.ARM_SELF for e in folded)
    plan = plan_motion(three_stiff, m)
    assert not isinstance(plan, ManipulationResult), plan.message
    for q in (plan.high["left"], plan.above["left"], plan.at["left"], *plan.arc):
        assert not three_stiff.contacts_at({"left": q}, {"left": 1})


def test_a_stop_asked_at_a_phase_boundary_releases_and_retreats_before_rotating(
        three_stiff: PhysicsWorld) -> None:
    before = _start(three_stiff)
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 90.0), "right", "left"
    )
    told: list[Primitive] = []

    def on_phase(primitive: Primitive) -> bool:
        told.append(primitive)
        return primitive is Primitive.CLOSE  # stop with both hands closed on the links

    executor = Executor(three_stiff)
    executor.on_phase = on_phase
    result = executor.execute(manipulation)
    assert result.outcome is Outcome.STOPPED, result.message
    assert told == [Primitive.APPROACH, Primitive.DESCEND, Primitive.CLOSE, Primitive.OPEN,
                    Primitive.RETREAT]
    assert Primitive.ROTATE not in [r.primitive for r in result.primitives]
    assert abs(_joint2(three_stiff.pose()) - _joint2(before)) <= 3.0  # nothing turned
    assert three_stiff.welded() == []
    assert three_stiff.finger_opening("right") > 0.03


def test_the_dragged_side_turns_about_its_joint(three_stiff: PhysicsWorld) -> None:
    before = _start(three_stiff)
    points = before.points(three_stiff.obj)
    saved = three_stiff.data.qpos.copy()
    try:
        # Downstream of j2: l2 and l3 turn, j1 stays; upstream of j3: l1 and l2 turn
        # about j3, which carries j1 round it.
        for pivot, expected in ((points[1], (0.0, 30.0, 30.0)), (points[2], (30.0, 30.0, 0.0))):
            three_stiff.data.qpos[:] = three_stiff.dragged(2, pivot, 30.0)
            mujoco.mj_forward(three_stiff.model, three_stiff.data)
            turned = three_stiff.pose()
            three_stiff.data.qpos[:] = saved
            mujoco.mj_forward(three_stiff.model, three_stiff.data)
            assert turned.orientations == pytest.approx(expected, abs=0.5)
            moved = turned.points(three_stiff.obj)
            assert math.dist(moved[1 if pivot is points[1] else 2], pivot) < 0.003
    finally:
        three_stiff.data.qpos[:] = saved
        mujoco.mj_forward(three_stiff.model, three_stiff.data)


def test_the_arc_sweeps_the_dragged_link_against_the_holding_hand(
    three_stiff: PhysicsWorld,
) -> None:
    before = _start(three_stiff)
    # The holding hand near j2: folding l2 back by 120° sweeps it through those fingers,
    # though every hand pose along the arc is free and the hands never meet.
    manipulation = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 120.0), "right", "left",
        spots=GraspSpots(0.75, 0.3),
    )
    refused = plan_motion(three_stiff, manipulation)
    assert isinstance(refused, ManipulationResult)
    assert refused.outcome is Outcome.COLLISION
    assert "l2 touches left" in refused.message
    # Turned a quarter of the way, nothing touches: the check is the sweep's.
    small = manipulation_for(
        three_stiff.obj, before, (2, Side.DOWNSTREAM, 30.0), "right", "left",
        spots=GraspSpots(0.75, 0.3),
    )
    assert not isinstance(plan_motion(three_stiff, small), ManipulationResult)
