"""The six primitives on a real MuJoCo world: a grasp, one rotation, a slip, no reach."""

from __future__ import annotations

from artiplan.model import Side
from artiplan.physics.control import Executor
from artiplan.physics.ik import IkStatus
from artiplan.physics.manipulation import Faults, Outcome, Primitive, manipulation_for
from artiplan.physics.world import ChainPose, PhysicsWorld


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
