"""Success by measured angles: the tolerance check and the correction primitive."""

from __future__ import annotations

import pytest

from artiplan.engines import registry
from artiplan.formulations import Model, formulation
from artiplan.model import Configuration, Grid, Side
from artiplan.robot.backend import Faults
from artiplan.robot.correction import CORRECT, Tolerance, at_shape, correction
from artiplan.robot.dispatch import Dispatcher, Kind, Manipulation, WorkspaceReach
from artiplan.robot.loop import RunConfig, Stop, run_loop
from artiplan.robot.scene import Pose, Workspace, preset

GRID = Grid(90)
SEVEN = preset("seven-stiff")


def test_the_tolerance_is_judged_on_every_link_s_measured_orientation() -> None:
    goal = Configuration.from_degrees((0, 90, 90), GRID)
    tolerance = Tolerance(10.0)
    assert tolerance.met((3.0, 95.0, 81.0), goal)
    # Inside the goal's grid bin (±45°), but 38° off: not at the goal any more.
    assert not tolerance.met((3.0, 95.0, 52.0), goal)
    assert tolerance.residuals((359.0, 95.0, 52.0), goal) == pytest.approx((-1.0, 5.0, -38.0))


def test_a_link_on_its_shape_target_is_believed_at_its_goal_bin_across_a_bin_edge() -> None:
    grid = Grid(15)
    goal = Configuration.from_degrees((0, 75, 165), grid)
    seen = Configuration.from_degrees((0, 60, 150), grid)  # l2 at 66°, l3 at 150°
    target = (0.0, 68.0, 158.0)
    believed = at_shape(seen, (1.0, 66.0, 150.0), target, goal, Tolerance(5.0))
    # l2 is 2° off its target (its bin 60°, the goal's 75°): at the goal; l3 is 8° off.
    assert believed.degrees() == (0, 75, 150)


def _three_loose(model: Model) -> tuple[Configuration, Dispatcher]:
    """The goal (0°, 90°, 90°) of the three-link preset, and a dispatcher by workspace reach."""
    obj = preset("three-loose").object()
    goal = Configuration.from_degrees((0, 90, 90), GRID)
    return goal, Dispatcher(formulation(model), obj, GRID, WorkspaceReach(obj, Workspace()))


def test_the_correction_turns_the_first_link_outside_the_tolerance_by_its_residual() -> None:
    goal, dispatcher = _three_loose(Model.CONDITIONAL)
    estimate = Pose((-0.5, -0.2), (2.0, 72.0, 80.0))  # l2 18° short, l3 10° short
    chosen = correction(dispatcher, estimate, goal, Tolerance(10.0), ("left", "right"))
    assert chosen is not None and chosen.step.action == CORRECT
    m = chosen.manipulation
    assert (m.joint, m.side, m.turned, m.held) == (2, Side.DOWNSTREAM, 2, 1)
    assert chosen.command_deg == pytest.approx(18.0)
    rotate = next(p for p in chosen.primitives if p.kind is Kind.ROTATE)
    assert rotate.degrees == pytest.approx(18.0)
    # Within the tolerance everywhere: nothing to correct.
    fine = Pose((-0.5, -0.2), (2.0, 95.0, 88.0))
    assert correction(dispatcher, fine, goal, Tolerance(10.0), ("left", "right")) is None


def test_the_correction_turns_the_side_that_leaves_the_smaller_residuals() -> None:
    goal, dispatcher = _three_loose(Model.BASIC)
    # l2 15° over, l1 8° over: turning l1 and l2 back about j3 leaves 7° on l1; turning
    # l2 and l3 about j2 would leave l3 15° off.
    estimate = Pose((-0.5, -0.2), (8.0, 105.0, 90.0))
    chosen = correction(dispatcher, estimate, goal, Tolerance(10.0), ("left", "right"))
    assert chosen is not None
    m = chosen.manipulation
    assert (m.joint, m.side, m.turned, m.held) == (3, Side.UPSTREAM, 2, 3)
    assert chosen.command_deg == pytest.approx(-15.0)
    assert str(chosen.step) == "(correct-angle l2 j3 -15.0)"
    # One arm cannot hold and turn; turning the whole chain about j1 (the table holding
    # it) would leave l3 15° off instead of l2: no better, so not made.
    assert correction(dispatcher, estimate, goal, Tolerance(10.0), ("left",)) is None
    assert correction(dispatcher, estimate, goal, Tolerance(10.0), ()) is None


def test_a_correction_farther_out_must_lower_the_worst_residual_and_not_undo_the_last() -> None:
    goal, dispatcher = _three_loose(Model.BASIC)
    # l1 8°, l2 15°, l3 12° over; one arm: only the whole chain about j1 can turn.
    estimate = Pose((-0.5, -0.2), (8.0, 105.0, 102.0))
    alone = correction(dispatcher, estimate, goal, Tolerance(10.0), ("left",))
    assert alone is not None
    m = alone.manipulation
    assert (m.joint, m.side, m.turned, m.held) == (1, Side.DOWNSTREAM, 1, None)
    # l3's residual turned away leaves 4° on l1 and 3° on l2 (l2's would leave 7° on l1).
    assert str(alone.step) == "(correct-angle l1 j1 -12.0)"
    # Just turned the other way about j1: turning back is the oscillation, not a fix.
    last = Manipulation(1, Side.DOWNSTREAM, 1, 1, None)
    assert correction(dispatcher, estimate, goal, Tolerance(10.0), ("left",), last=last) is None
    # Only a link's own joints (far unset): nothing for one arm.
    assert correction(dispatcher, estimate, goal, Tolerance(10.0), ("left",), far=False) is None


def test_the_loop_aims_inside_the_tolerance() -> None:
    goal, dispatcher = _three_loose(Model.CONDITIONAL)
    aim = Tolerance(10.0).aim(2.0)
    assert aim.degrees == pytest.approx(8.0) and Tolerance(1.0).aim(2.0).degrees == 0.0
    # l3 9° short: within the tolerance, but a 0.3° perception error from its edge.
    estimate = Pose((-0.5, -0.2), (1.0, 92.0, 81.0))
    assert Tolerance(10.0).met(estimate.orientations, goal)
    assert correction(dispatcher, estimate, goal, Tolerance(10.0), ("left", "right")) is None
    chosen = correction(dispatcher, estimate, goal, aim, ("left", "right"))
    assert chosen is not None and chosen.command_deg == pytest.approx(9.0)
    assert chosen.manipulation.turned == 3


@pytest.mark.slow
def test_the_loop_corrects_until_every_link_is_within_the_tolerance() -> None:
    # Large actuation errors leave links inside their goal's bin but far from the goal.
    planner = registry.create("exact")
    corrected = 0
    for seed in range(1, 5):
        config = RunConfig(SEVEN, model=Model.CONDITIONAL, noise_deg=0.5, seed=seed,
                           faults=Faults(actuation_deg=12.0), record_frames=False)
        result = run_loop(config, planner)
        steps = [e["step"] for e in result.trace["events"] if e["event"] == "action"]
        corrected += any(s.startswith(f"({CORRECT}") for s in steps)
        if result.success:
            assert result.final_error_deg <= 10.0
        else:
            assert result.stop is not Stop.GOAL_REACHED
    assert corrected >= 1
    assert result.trace["config"]["tolerance_deg"] == 10.0
    assert result.trace["config"]["aim_margin_deg"] == 2.0
