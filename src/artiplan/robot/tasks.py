"""Tasks for the simulated robot: an object lying spread out on the table, and a goal a
few bends away, placed where both arms reach."""

from __future__ import annotations

import random
from collections.abc import Sequence
from typing import Any

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.perception.centreline import abstraction
from artiplan.robot.geometry import self_contact
from artiplan.robot.scene import Pose

_TASK_DRAWS = 1000
_BENDS = (0, 1, -1)


def _free(obj: ArticulatedObject, config: Configuration) -> bool:
    return self_contact(obj, Pose.of(obj, config)) is None


def lying_task(
    obj: ArticulatedObject, grid: Grid, rng: random.Random
) -> tuple[Configuration, Configuration]:
    """A random task for an object lying spread out on the table, as in the paper's pictures.

    Initial: ``l1`` points anywhere, each joint is straight (60 %) or bent by one step
    either way (20 % each). Goal: ``l1`` turned by one step (a third of the time) and every
    joint bent by at most one more step, never past one step either way, so that no plan
    needs to fold a joint back onto its neighbour.
    Both are free of self-contact (redrawn otherwise).
    """
    for _ in range(_TASK_DRAWS):
        start = [rng.randrange(grid.size)]
        start += [rng.choices(_BENDS, weights=(3, 1, 1))[0] for _ in range(obj.joints - 1)]
        end = [start[0] + rng.choices(_BENDS, weights=(4, 1, 1))[0]]
        end += [max(-1, min(1, a + rng.choice(_BENDS))) for a in start[1:]]
        initial = Configuration.from_relative(start, grid)
        goal = Configuration.from_relative(end, grid)
        if goal != initial and _free(obj, initial) and _free(obj, goal):
            return initial, goal
    raise InputError(f"no self-avoiding task found for {obj.joints} links")


def centred_pose(obj: ArticulatedObject, config: Configuration) -> Pose:
    """The exact pose of ``config`` placed so that the chain's extent is centred at x = 0
    in front of the robot, where both arms reach."""
    pose = Pose.of(obj, config)
    xs = [x for x, _ in pose.points(obj)]
    ys = [y for _, y in pose.points(obj)]
    shift_x, shift_y = -(min(xs) + max(xs)) / 2, -(min(ys) + max(ys)) / 2
    return Pose((pose.base[0] + shift_x, pose.base[1] + shift_y), pose.orientations)


def rope_limits() -> dict[str, Any]:
    """A rope run's limits, :class:`~artiplan.robot.loop.RunConfig` fields (``artiplan
    run --preset rope``, ``bench physics --parts rope``): a rotation drags the rest of the
    cable, so the loop replans often; the goal is the shape
    (:class:`~artiplan.robot.backend.ShapeGoal`), and at the goal's bins the corrections
    turn each link still more than 5° off the goal centreline's own orientation (the bins
    alone leave up to δ/2 a link: ~5 cm of shape error at k = 10). As many replans as
    actions: a sweep's drag leaves some link of the cable in another bin than planned
    after nearly every action (40 replans ended the U at 47 actions, still laying it), so
    a replan an action is the loop at work, and the actions are the budget."""
    return {"max_replans": 60, "max_actions": 60, "tolerance_deg": 5.0, "max_corrections": 12}


def rope_task(
    goal_line: Sequence[tuple[float, float]], links: int, grid: Grid
) -> tuple[Configuration, Configuration]:
    """A rope's task: laid straight along +x, to the abstraction of ``goal_line`` (``links``
    links of equal arc length, each orientation on the grid)."""
    goal = abstraction(goal_line, links)
    return (
        Configuration(tuple(0 for _ in range(links)), grid),
        Configuration(tuple(grid.nearest(t) for t in goal.orientations), grid),
    )
