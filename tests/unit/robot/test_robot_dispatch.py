"""The dispatcher: which link is held and which turns, the primitive sequence, arm choice."""

from __future__ import annotations

from artiplan.formulations import Encoding, Model, Rotation, Variant, formulation
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.plan import PlanStep
from artiplan.robot.dispatch import (
    MAX_SWEEP_DEG,
    Dispatch,
    Dispatcher,
    Kind,
    WorkspaceReach,
    choose_arms,
    from_first_end,
    manipulation_of,
    meets_refused,
    primitives,
)
from artiplan.robot.perception import belief_readings
from artiplan.robot.scene import Pose, Workspace, preset

OBJ = ArticulatedObject.uniform(4, 0.2)
GRID = Grid(90)


def _spec(model: Model) -> Encoding:
    return Encoding(model, Variant.EXACT, OBJ, GRID)


def test_basic_step_holds_upstream_and_turns_downstream_whatever_the_binding() -> None:
    for args in (("l3", "l2", "j3", "d0", "d90"), ("l2", "l3", "j3", "d0", "d90")):
        m = manipulation_of(_spec(Model.BASIC), PlanStep("increase-angle", args))
        assert (m.joint, m.side, m.direction, m.turned, m.held) == (
            3,
            Side.DOWNSTREAM,
            1,
            3,
            2,
        )


def test_j1_needs_no_hold_the_table_keeps_l0_still() -> None:
    m = manipulation_of(
        _spec(Model.BASIC), PlanStep("decrease-angle", ("l1", "l0", "j1", "d90", "d0"))
    )
    assert m.held is None and m.turned == 1 and m.direction == -1
    sequence = primitives(
        m, choose_arms(m, [(-0.3, 0), (0, 0), (0.2, 0), (0.4, 0)], Workspace()), 90
    )
    assert [p.kind for p in sequence] == [Kind.GRASP, Kind.ROTATE, Kind.RELEASE]
    assert sequence[1].degrees == -90.0


def test_conditional_upstream_turn_holds_the_downstream_link() -> None:
    step = PlanStep("increase-angle", ("l2", "l3", "j3", "d0", "d90"))
    m = manipulation_of(_spec(Model.CONDITIONAL), step)
    assert (m.side, m.turned, m.held) == (Side.UPSTREAM, 2, 3)
    arms = choose_arms(m, [(-0.6, 0), (-0.4, 0), (0.0, 0), (0.3, 0)], Workspace())
    assert arms is not None
    sequence = primitives(m, arms, 90)
    assert [(p.kind, p.link) for p in sequence] == [
        (Kind.HOLD, 3),
        (Kind.GRASP, 2),
        (Kind.ROTATE, 2),
        (Kind.RELEASE, 2),
        (Kind.RELEASE, 3),
    ]
    # l2 is on the left of l3: the left arm turns it, the right arm holds l3.
    assert (arms.turn, arms.hold) == ("left", "right")
    assert sequence[2].joint == 3


def test_arm_choice_follows_reach() -> None:
    m = manipulation_of(
        _spec(Model.CONDITIONAL), PlanStep("increase-angle", ("l4", "l3", "j4", "d0", "d90"))
    )
    workspace = Workspace(half_width=1.0, band=0.4)  # shared band |x| <= 0.2
    # l3 far left (left arm only), l4 in the band: left holds, right turns.
    arms = choose_arms(m, [(0, 0), (0, 0), (-0.5, 0), (0.1, 0)], workspace)
    assert arms is not None and (arms.turn, arms.hold) == ("right", "left")
    # both far right: one arm cannot hold and turn at once.
    assert choose_arms(m, [(0, 0), (0, 0), (0.5, 0), (0.7, 0)], workspace) is None
    # a failed left gripper leaves no pair at all.
    assert choose_arms(m, [(0, 0), (0, 0), (0.0, 0), (0.1, 0)], workspace, ["right"]) is None


def test_a_reorder_neither_sends_a_step_refused_here_nor_walks_back_into_a_refused_pose() -> None:
    made = formulation(Model.CONDITIONAL)
    belief = Configuration.from_degrees((0, 0, 90, 90), GRID)
    dispatcher = Dispatcher(made, OBJ, GRID, WorkspaceReach(OBJ, Workspace(half_width=2.0)))
    plan = [
        PlanStep("increase-angle", ("l2", "l1", "j2", "d0", "d90")),
        PlanStep("decrease-angle", ("l4", "l3", "j4", "d90", "d0")),
    ]
    queue = [made.physical_rotation(OBJ, step) for step in plan]
    estimate = Pose.of(OBJ, belief)
    readings = belief_readings(made.frame, belief)

    def chosen(excluded: dict[tuple[PlanStep, Configuration], None]) -> PlanStep | None:
        pick = dispatcher.select(queue, belief, readings, estimate, ["left", "right"], excluded)
        return None if pick.chosen is None else pick.chosen.step

    assert chosen({}) == plan[0]
    # The first step was refused in this very belief: the second goes instead.
    here = {(plan[0], belief): None}
    assert chosen(here) == plan[1]
    # ... unless the second leads into a pose where something was refused: nothing goes.
    elsewhere = made.successor(OBJ, belief, plan[1])
    assert chosen({**here, (plan[0], elsewhere): None}) is None


def _shape_dispatch(target: tuple[float, ...], steps: int) -> Dispatch | None:
    """The dispatch of a queue of ``steps`` turns of j1 by +15° on a straight chain, for
    a shape goal whose link orientations are ``target``."""
    made, grid = formulation(Model.CONDITIONAL), Grid(15)
    reach = WorkspaceReach(OBJ, Workspace(half_width=2.0))
    dispatcher = Dispatcher(made, OBJ, grid, reach, target=target)
    belief = Configuration((0, 0, 0, 0), grid)
    queue = [Rotation(1, Side.DOWNSTREAM, 1)] * steps + [Rotation(3, Side.DOWNSTREAM, 1)]
    readings = belief_readings(made.frame, belief)
    estimate = Pose.of(OBJ, belief)
    return dispatcher.select(queue, belief, readings, estimate, ["left", "right"]).chosen


def test_a_shape_goal_sweeps_a_joint_s_planned_steps_at_once_to_the_target() -> None:
    chosen = _shape_dispatch((40.0, 40.0, 40.0, 40.0), 3)
    assert chosen is not None
    # One sweep to the shape's own 40° (3° inside the bin of 45°), doing the plan's
    # three steps of j1 (not j3's).
    assert chosen.command_deg == 40.5
    assert chosen.indices == (0, 1, 2)
    assert [s.args[-2:] for s in chosen.steps] == [("d0", "d15"), ("d15", "d30"), ("d30", "d45")]
    rotate = next(p for p in chosen.primitives if p.kind is Kind.ROTATE)
    assert rotate.degrees == 40.5


def test_a_merged_sweep_goes_no_farther_than_its_steps_nor_the_longest_sweep() -> None:
    short = _shape_dispatch((90.0, 90.0, 90.0, 90.0), 2)
    assert short is not None
    assert (short.command_deg, len(short.steps)) == (30.0, 2)  # its two steps
    long = _shape_dispatch((170.0,) * 4, 11)
    assert long is not None
    assert (long.command_deg, len(long.steps)) == (MAX_SWEEP_DEG, 4)


def test_a_target_near_the_link_still_takes_it_into_the_next_bin() -> None:
    chosen = _shape_dispatch((1.0,) * 4, 3)
    assert chosen is not None
    assert (chosen.command_deg, chosen.merged) == (10.5, ())  # 3° past the edge at 7.5°


def test_a_target_the_other_way_leaves_the_single_step() -> None:
    chosen = _shape_dispatch((-10.0,) * 4, 3)
    assert chosen is not None
    assert (chosen.command_deg, chosen.merged) == (15.0, ())


def test_a_shape_plan_is_laid_from_the_first_end_with_the_same_net_turns() -> None:
    up, down = Side.UPSTREAM, Side.DOWNSTREAM
    # j3 down twice (l3, l4 +2), then l1, l2 back by one upstream of j3 (net l1, l2 −1).
    plan = [Rotation(3, down, 1), Rotation(3, down, 1), Rotation(3, up, -1)]
    assert from_first_end(plan, 4) == [
        Rotation(1, down, -1), Rotation(3, down, 1), Rotation(3, down, 1), Rotation(3, down, 1)
    ]
    assert from_first_end([Rotation(2, down, 1), Rotation(2, down, -1)], 4) == []


def test_the_first_link_is_put_back_about_j2_not_by_sweeping_the_whole_object() -> None:
    up, down = Side.UPSTREAM, Side.DOWNSTREAM
    # l1 swung one step by a sweep of j2; the plan turns it back with j1 and j2 again.
    plan = [Rotation(1, down, -1), Rotation(2, down, 1), Rotation(4, down, 1)]
    assert from_first_end(plan, 4) == plan  # downstream only: two sweeps of the object
    assert from_first_end(plan, 4, first_upstream=True) == [
        Rotation(2, up, -1), Rotation(4, down, 1)
    ]
    # l1 turned against l2 (net turns 1, -1): about j2 on its own, then l2… back.
    against = [Rotation(1, down, 1), Rotation(2, down, -1), Rotation(2, down, -1)]
    assert from_first_end(against, 4, first_upstream=True) == [
        Rotation(2, up, 1), Rotation(2, down, -1)
    ]
    # l1 and l2 turned together (net 2, 2, 1, 1): j1 is the fewer steps.
    both = [Rotation(1, down, 1), Rotation(1, down, 1), Rotation(3, down, -1)]
    assert from_first_end(both, 4, first_upstream=True) == both
    assert from_first_end([Rotation(1, down, 1)], 1, first_upstream=True) == [Rotation(1, down, 1)]


def test_a_plan_laid_from_the_first_end_is_checked_against_the_refused_steps() -> None:
    made = formulation(Model.CONDITIONAL)
    obj = preset("rope").with_joints(4).object()
    grid = Grid(15)
    start = Configuration((0,) * 4, grid)
    down = Side.DOWNSTREAM
    laid = [Rotation(2, down, 1), Rotation(3, down, 1)]
    after_first = made.successor(obj, start, made.encode_step(obj, start, laid[0]))
    second = made.encode_step(obj, after_first, laid[1])
    assert not meets_refused(made, obj, start, laid, {})
    # The second step, refused where the first leads: met.
    assert meets_refused(made, obj, start, laid, {(second, after_first): None})
    # The same step refused elsewhere: not met.
    assert not meets_refused(made, obj, start, laid, {(second, start): None})
