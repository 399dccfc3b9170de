"""The repositioning primitive through ROS: the world's ``/artiplan/slide`` action
(``Slide``) and the executive's side of it.

When no remaining rotation can go because an arm pair does not reach its grasp points or
the object would leave the table, the robot loop first slides the object back toward the
arms (:mod:`artiplan.robot.reposition`), in process as through the nodes: the world runs
the backend's slide on the goal's estimate; the executive's
:class:`~artiplan.ros.remote.RemoteWorld` sends the goal and turns the result into the
loop's ``(Slide, Execution)``. A slide runs to its end once begun; a cancel of the task is
acted on after it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from artiplan.robot.backend import Execution, Outcome
from artiplan.robot.reposition import Repositioning, Slide
from artiplan.robot.scene import Pose
from artiplan.ros import convert
from artiplan.ros.node import NodeLost


def serve(world: Any, goal_handle: Any) -> Any:
    """The world node's answer to a ``Slide`` goal: the slide made and its outcome, or
    ``slid`` false when none helps (or the world cannot slide)."""
    from artiplan_interfaces.action import Slide as SlideAction

    goal, result = goal_handle.request, SlideAction.Result()
    try:
        if not world.active:
            raise convert.Rejected("the world is not active")
        arms = list(goal.available_arms)
        estimate = world.checked_estimate(goal.estimate, arms)
    except convert.Rejected as exc:
        world.reject(f"slide: {exc}")
        result.outcome, result.message = convert.MANIPULATE_REJECTED, str(exc)
        goal_handle.abort()
        return result
    backend = world.backend
    if not isinstance(backend, Repositioning):
        result.message = "this world cannot slide the object"
        goal_handle.succeed()
        return result

    def run() -> Any:
        world.clock.busy(True)
        try:
            return backend.slide(estimate, arms, int(goal.action_number))
        finally:
            world.clock.busy(False)

    done = world.on_world(run)
    world.publish_truth()
    if done is None:
        result.message = "no slide helps, or none can move freely"
    else:
        slide, execution = done
        result.slid, result.outcome = True, convert.OUTCOME_CODES[execution.outcome]
        result.message = str(execution.details.get("message", "")) or execution.outcome.value
        result.links, result.arms = list(slide.links), list(slide.arms)
        result.shift_m = [float(v) for v in slide.shift]
        result.failed_arm = execution.failed_arm or ""
    if goal_handle.is_cancel_requested:
        goal_handle.canceled()
    else:
        goal_handle.succeed()
    return result


def check_result(result: Any, joints: int) -> Slide | None:
    """The slide a ``Slide`` result says was made (``None``: none), or
    :class:`convert.Rejected` for a malformed one."""
    if not result.slid:
        return None
    links, arms, shift = list(result.links), list(result.arms), list(result.shift_m)
    if len(links) != 2 or len(arms) != 2 or len(shift) != 2:
        raise convert.Rejected("a slide takes two links with two arms and moves in x and y")
    if not all(1 <= link <= joints for link in links):
        raise convert.Rejected(f"slide links {links} not among l1..l{joints}")
    return Slide((links[0], links[1]), (arms[0], arms[1]), (float(shift[0]), float(shift[1])))


def remote_slide(remote: Any, estimate: Pose, available: Sequence[str],
                 action_number: int) -> tuple[Slide, Execution] | None:
    """The executive's slide: one ``Slide`` goal to the world, to its result (the
    :class:`~artiplan.robot.reposition.Repositioning` protocol of ``RemoteWorld``)."""
    from artiplan_interfaces.action import Slide as SlideAction

    goal = SlideAction.Goal(estimate=remote.estimate_message(estimate),
                            available_arms=list(available), action_number=action_number)
    result = remote.run_goal(remote.node.sliding, goal, "slide")
    try:
        slide = check_result(result, remote.obj.joints)
    except convert.Rejected as exc:
        raise NodeLost(f"slide: {exc}") from None
    if slide is None:
        return None
    # The next look's prior (depth): the chain where the slide should have left it.
    moved = (estimate.base[0] + slide.shift[0], estimate.base[1] + slide.shift[1])
    remote.expect(Pose(moved, estimate.orientations))
    outcome = convert.OUTCOMES.get(result.outcome, Outcome.IK_FAILED)
    return slide, Execution(remote.pose, outcome, (), (), result.failed_arm or None,
                            {"message": result.message})
