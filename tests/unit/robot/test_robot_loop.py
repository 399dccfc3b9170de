"""The robot loop end to end with the real exact planner: slips replan, traces record
everything, runs are deterministic, faults and blocked motions abort with a reason."""

from __future__ import annotations

from dataclasses import replace

import pytest

from artiplan.engines import registry
from artiplan.engines.protocol import Limits, Planner
from artiplan.formulations import Model
from artiplan.model import Configuration, Grid
from artiplan.robot.backend import Faults
from artiplan.robot.loop import RunConfig, run_loop
from artiplan.robot.scene import JointKind, Preset, preset

SEVEN = preset("seven-stiff")


@pytest.fixture(scope="module")
def planner() -> Planner:
    return registry.create("exact")


def _strip_times(events: object) -> object:
    if isinstance(events, dict):
        return {k: _strip_times(v) for k, v in events.items() if k != "wall_seconds"}
    if isinstance(events, list):
        return [_strip_times(v) for v in events]
    return events


@pytest.mark.parametrize("model", list(Model.planar()))
def test_injected_slip_is_detected_replanned_and_the_goal_reached(
    model: Model, planner: Planner
) -> None:
    config = RunConfig(SEVEN, model=model, noise_deg=2, seed=3, faults=Faults(forced_slips=(1,)))
    result = run_loop(config, planner)
    assert result.success and result.believed_goal
    assert result.replans >= 1
    events = result.trace["events"]
    assert isinstance(events, list)
    first = next(e for e in events if e["event"] == "action")
    assert first["outcome"] == "slipped" and first["match"] is False
    assert first["observed_deg"] != first["expected_deg"]
    replan = next(e for e in events if e["event"] == "replan")
    assert "slipped" in replan["reason"]
    assert sum(e["event"] == "plan" for e in events) == result.replans + 1
    assert result.final_error_deg < 45.0


def test_trace_records_primitives_perception_and_states(planner: Planner) -> None:
    result = run_loop(RunConfig(SEVEN, noise_deg=1, seed=2), planner)
    trace = result.trace
    assert trace["format"] == "artiplan-trace"
    assert trace["config"]["planner"] == "exact"
    actions = [e for e in trace["events"] if e["event"] == "action"]
    assert len(actions) == result.actions > 0
    for action in actions:
        kinds = [p["kind"] for p in action["primitives"]]
        if action["outcome"] == "done":
            assert kinds[-3:-1] == ["rotate", "release"] or kinds[-2:] == ["rotate", "release"]
            assert kinds.count("grasp") == 1 and "rotate" in kinds
        for key in ("expected_deg", "observed_deg", "true_deg", "perception", "arms"):
            assert key in action
    summary = trace["summary"]
    assert summary["actions"] == result.actions
    assert summary["final_error_deg"] == round(result.final_error_deg, 2)
    # frames: the initial picture, one per primitive (rotations several), the final one
    primitives = sum(len(a["primitives"]) for a in actions)
    assert len(result.frames) >= primitives + 2


def test_same_seed_same_run_different_seed_different_task(planner: Planner) -> None:
    config = RunConfig(SEVEN, noise_deg=4, seed=5, faults=Faults(slip=0.3))
    a, b = run_loop(config, planner), run_loop(config, planner)
    assert _strip_times(a.trace) == _strip_times(b.trace)
    c = run_loop(replace(config, seed=6), planner)
    assert (
        c.trace["initial_deg"] != a.trace["initial_deg"]
        or c.trace["goal_deg"] != a.trace["goal_deg"]
    )


def test_replans_are_bounded(planner: Planner) -> None:
    config = RunConfig(SEVEN, seed=1, max_replans=2, faults=Faults(slip=1.0))
    result = run_loop(config, planner)
    assert not result.success
    assert result.replans == 2
    assert "replan limit" in result.reason


def test_failing_gripper_is_taken_out_of_service(planner: Planner) -> None:
    result = run_loop(RunConfig(SEVEN, seed=2, faults=Faults(failing_gripper="left")), planner)
    events = result.trace["events"]
    failed = [e for e in events if e.get("outcome") == "gripper-failed"]
    assert failed
    later = events[events.index(failed[0]) + 1 :]
    used = {p["arm"] for e in later if e["event"] == "action" for p in e["primitives"]}
    assert "left" not in used
    # one arm cannot hold and turn at once: the loop stops with a reason, not a crash
    assert not result.success and result.reason.startswith("blocked")


def test_motion_into_self_contact_is_refused(planner: Planner) -> None:
    four = Preset("four", 4, 0.2, JointKind.STIFF)
    grid = Grid(90)
    # l4 points west; the goal turns it south, onto j1: the end pose touches l1.
    initial = Configuration.from_degrees((0, 90, 180, 180), grid)
    goal = Configuration.from_degrees((0, 90, 180, 270), grid)
    # The goal itself touches, so planning around the refusal cannot help: without it the
    # loop stops at once.
    config = RunConfig(four, noise_deg=0, seed=1, initial=initial, goal=goal, plan_around=False)
    result = run_loop(config, planner)
    assert result.actions == 0 and not result.success
    blocked = [e for e in result.trace["events"] if e["event"] == "blocked"]
    assert blocked and "self-intersection" in blocked[0]["refusals"][0]["refused"]
    assert result.reason.startswith("blocked")


def test_a_step_no_arm_pair_reaches_is_planned_around(planner: Planner) -> None:
    grid = Grid(90)
    # The last step turns l6 back from north to east while l5 points west: l6's midpoint
    # is then beyond the left arm's band (x > 0.8 m) and l5's beyond the right arm's, so no
    # arm pair can hold l5 and turn l6; turning the whole chain first brings them in reach.
    initial = Configuration.from_degrees((0, 0, 0, 0, 0, 0, 90), grid)
    goal = Configuration.from_degrees((0, 90, 180, 180, 180, 90, 180), grid)
    config = RunConfig(SEVEN, noise_deg=0, seed=1, initial=initial, goal=goal)
    stuck = run_loop(replace(config, plan_around=False), planner)
    assert not stuck.success and "no free arm pair" in stuck.reason
    result = run_loop(config, planner)
    assert result.success
    events = result.trace["events"]
    blocked = [e for e in events if e["event"] == "blocked"]
    assert blocked and blocked[0]["excluded"]
    excluded = {step for e in blocked for step in e["excluded"]}
    done = [e["step"] for e in events if e["event"] == "action"]
    later = done[len([e for e in events[: events.index(blocked[0])] if e["event"] == "action"]) :]
    assert later and not excluded & set(later)
    # The exact solver takes no exclusions: the replan is the built-in planner's optimal A*.
    plans = [e for e in events if e["event"] == "plan"]
    assert plans[0]["planner"] == "exact" and plans[-1]["planner"] == "builtin-astar"
    assert result.trace["config"]["plan_around"] is True
    # Planning around executes nothing: it does not use up the monitor's replans.
    assert run_loop(replace(config, max_replans=0), planner).success


def test_planning_around_forbids_both_bindings_of_a_basic_step(planner: Planner) -> None:
    grid = Grid(90)
    # As above, but the basic model can change j6 only by turning l6..l7 about it: both
    # bindings of that turn are refused, in the state it was refused in only, so the
    # replan changes the pose first (turning j1) and tries the turn of j6 from there. The
    # dispatcher's reorders never walk back into the refused pose, so the run gets there.
    initial = Configuration.from_degrees((0, 0, 0, 0, 0, 0, 90), grid)
    goal = Configuration.from_degrees((0, 90, 180, 180, 180, 90, 180), grid)
    config = RunConfig(SEVEN, model=Model.BASIC, noise_deg=0, seed=1, initial=initial, goal=goal)
    result = run_loop(config, planner)
    events = result.trace["events"]
    blocked = next(e for e in events if e["event"] == "blocked")
    assert set(blocked["excluded"]) == {
        "(decrease-angle l6 l5 j6 d0 d270)", "(decrease-angle l5 l6 j6 d0 d270)"
    }
    replanned = [e for e in events if e["event"] == "plan"][1]["steps"]
    assert replanned[0].endswith("j1 d0 d90)") and "(decrease-angle l6 l5 j6 d0 d270)" in replanned
    # Each action with the belief it was sent from: no refused step from the refused pose.
    belief, blocked_in, sent_from = list(initial.degrees()), None, []
    for e in events:
        if e is blocked:
            blocked_in = belief
        if e["event"] == "action":
            sent_from.append((e["step"], belief))
            belief = e["observed_deg"]
    assert blocked_in is not None
    assert not [s for s, b in sent_from if s in blocked["excluded"] and b == blocked_in]
    assert result.success, result.reason


def test_the_problem_is_the_formulation_s_own_until_a_step_is_excluded() -> None:
    from artiplan.plan import PlanStep
    from artiplan.robot.knowledge import KnowledgeBase

    grid = Grid(90)
    obj = SEVEN.object()
    start = Configuration.from_degrees((0,) * 7, grid)
    goal = Configuration.from_degrees((0, 0, 0, 0, 0, 0, 90), grid)
    kb = KnowledgeBase(obj, grid, Model.CONDITIONAL, goal, start)
    instance = kb.instance()
    made = kb.formulation
    assert kb.texts(instance) == (made.domain_text(), made.problem_text(instance))
    step = PlanStep("increase-angle", ("l7", "l6", "j7", "d0", "d90"))
    assert kb.exclude([step, step]) == (step,) and kb.exclude([step]) == ()
    domain, problem = kb.texts(instance)
    # Forbidden only in the state it was refused in: these arguments and these angles.
    assert "(excluded-increase-angle-1 l7 l6 j7 d0 d90)" in problem
    guard = domain.split("(:derived (refused-increase-angle", 1)[1].split("(:action", 1)[0]
    assert "(excluded-increase-angle-1 ?" in guard and "(angle-joint d0 j7)" in guard
    assert "(:constants" in domain  # where the objects the rule names are declared
    assert domain.startswith(made.domain_text().split("(define")[0])  # same header comments
    assert "1 ground actions excluded in the states they were refused in" in domain
    # Once the object has moved, what was refused where it lay before may be possible.
    assert not kb.forget_elsewhere()
    kb.belief = goal
    later = PlanStep("decrease-angle", ("l7", "l6", "j7", "d90", "d0"))
    assert kb.exclude([later]) == (later,)
    assert kb.forget_elsewhere() and set(kb.excluded) == {(later, goal)}


def test_a_refused_step_is_planned_again_once_the_pose_has_changed() -> None:
    """Basic model: a turn of j2 refused while l1 lies at 0° is the same ground action
    after l1 has turned, where it may go: the plan turns l1 first, then j2."""
    from artiplan.engines.registry import create
    from artiplan.robot.knowledge import KnowledgeBase

    grid = Grid(90)
    three = Preset("three", 3, 0.2, JointKind.STIFF)
    start = Configuration.from_degrees((0, 0, 0), grid)
    goal = Configuration.from_degrees((90, 180, 180), grid)
    kb = KnowledgeBase(three.object(), grid, Model.BASIC, goal, start)
    planner = create("builtin", search="astar")
    _, first = kb.plan(planner, Limits(cpu_seconds=30.0))
    assert first.plan is not None
    refused = first.plan.steps[0]
    assert len(first.plan.steps) == 2
    # Refused as the loop refuses it: every binding that is the same manipulation.
    twins = kb.formulation.same_manipulation(three.object(), refused)
    assert kb.exclude(twins)
    _, second = kb.plan(planner, Limits(cpu_seconds=30.0))
    # Still two steps: the other joint first, then the refused turn from the state it
    # was not refused in (a global exclusion would need a longer way round).
    assert second.plan is not None and len(second.plan.steps) == 2
    assert second.plan.steps[0].args[2] != refused.args[2]
    assert second.plan.steps[1] in twins


def test_a_shape_goal_plans_around_refused_steps_with_the_satisficing_search() -> None:
    """The S at k = 10 from the straight rope, its sweeps of j2 refused: optimal A*
    runs out of its time there; the shape goal's fallback plans round them."""
    from artiplan.formulations import Rotation, formulation
    from artiplan.instances.rope_goals import GoalShape, goal_centreline
    from artiplan.model import Side
    from artiplan.robot.knowledge import KnowledgeBase
    from artiplan.robot.loop import around_planner
    from artiplan.robot.tasks import rope_task

    grid, model = Grid(15), Model.CONDITIONAL
    obj = preset("rope").with_joints(10).object()
    start, goal = rope_task(goal_centreline(GoalShape.parse("s"), 1.0, 1), 10, grid)
    kb = KnowledgeBase(obj, grid, model, goal, start)
    made = formulation(model)
    refused = [made.encode_step(obj, start, Rotation(2, Side.DOWNSTREAM, d)) for d in (1, -1)]
    assert kb.exclude(twin for step in refused for twin in made.same_manipulation(obj, step))
    assert around_planner(shape=False).name == "builtin-astar"
    _, result = kb.plan(around_planner(shape=True), Limits(cpu_seconds=40.0))
    assert result.status.value == "solved" and result.plan is not None, result.message
    assert not {step for step, _ in kb.excluded} & {result.plan.steps[0]}
    # The plan is applicable (the planner validates it) and ends at the goal.
    state = start
    for step in result.plan:
        state = made.successor(obj, state, step)
    assert state == goal
