"""The executor's fault model: slips, missed grasps, failing grippers, loose vs stiff."""

from __future__ import annotations

import random
import statistics

from artiplan.model import ArticulatedObject, Side
from artiplan.robot.backend import Execution, Faults, Outcome
from artiplan.robot.dispatch import ArmChoice, Kind, Manipulation, primitives
from artiplan.robot.execute import FORCED_SLIP_FRACTION, Executor
from artiplan.robot.scene import JointKind, Pose

OBJ = ArticulatedObject.uniform(5, 0.2)
START = Pose((0.0, 0.0), (0.0, 0.0, 0.0, 0.0, 0.0))
TURN_J2 = Manipulation(2, Side.DOWNSTREAM, 1, 2, 1)  # hold l1, turn l2…l5 by +δ
ARMS = ArmChoice("right", "left")
SEQUENCE = primitives(TURN_J2, ARMS, 90)


def _execute(
    executor: Executor, estimate: Pose = START, seed: int = 1, number: int = 1
) -> Execution:
    return executor.execute(
        START,
        TURN_J2,
        SEQUENCE,
        estimate=estimate,
        command_deg=90.0,
        action_number=number,
        rng=random.Random(seed),
    )


def test_clean_rotation_turns_the_downstream_side_and_keeps_the_held_link() -> None:
    run = _execute(Executor(OBJ, JointKind.STIFF, Faults(actuation_deg=0.0)))
    assert run.outcome is Outcome.DONE
    assert run.pose.orientations[0] == 0.0
    assert all(abs(t - 90.0) < 2.0 for t in run.pose.orientations[1:])
    assert [e.to_dict()["kind"] for e in run.records] == [p.kind.value for p in SEQUENCE]
    assert SEQUENCE[0].kind is Kind.HOLD and SEQUENCE[0].arm == "left"


def test_forced_slip_turns_only_part_of_the_step() -> None:
    faults = Faults(actuation_deg=0.0, forced_slips=(3,))
    run = _execute(Executor(OBJ, JointKind.STIFF, faults), number=3)
    assert run.outcome is Outcome.SLIPPED
    assert abs(run.pose.orientations[1] - 90.0 * FORCED_SLIP_FRACTION) < 2.0


def test_grasp_at_a_wrong_estimate_misses_and_nothing_moves() -> None:
    wrong = Pose((0.0, 0.0), (0.0, 60.0, 60.0, 60.0, 60.0))  # l2 believed 60° off
    run = _execute(Executor(OBJ, JointKind.STIFF, Faults()), estimate=wrong)
    assert run.outcome is Outcome.MISSED
    assert run.pose == START


def test_failing_gripper_fails_from_its_action_on() -> None:
    faults = Faults(failing_gripper="left", gripper_fails_at=2)
    executor = Executor(OBJ, JointKind.STIFF, faults)
    assert _execute(executor, number=1).outcome is Outcome.DONE
    failed = _execute(executor, number=2)
    assert failed.outcome is Outcome.GRIPPER_FAILED and failed.failed_arm == "left"
    assert failed.pose == START


def test_loose_joints_let_dragged_links_drift_more_than_stiff_ones() -> None:
    def spread(kind: JointKind) -> float:
        executor = Executor(OBJ, kind, Faults(actuation_deg=0.0))
        # l5 is dragged through j3, j4, j5; its error relative to l2 is the drift
        return statistics.pstdev(
            (run := _execute(executor, seed=s)).pose.orientations[4] - run.pose.orientations[1]
            for s in range(200)
        )

    loose, stiff = spread(JointKind.LOOSE), spread(JointKind.STIFF)
    assert loose > 5 * stiff
    assert 3.0 < loose < 8.0  # three joints of σ 3°: about 5.2°
