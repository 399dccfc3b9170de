"""Laying the object for a task, as a person who knows the task would (docs/explanation/physics.md).

The grasp points of an optimal plan of the task (the exact solver's, on the true initial
configuration) are centred on the arms' shared workspace, and the object is then moved the
least that keeps it on the table.
"""

from __future__ import annotations

import math

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration
from artiplan.physics.manipulation import Manipulation as PhysicsManipulation
from artiplan.physics.manipulation import manipulation_for
from artiplan.physics.world import ChainPose
from artiplan.robot.scene import Point, Pose
from artiplan.robot.tasks import centred_pose


def chain_pose(pose: Pose) -> ChainPose:
    """The physics layer's form of a robot pose (the same numbers)."""
    return ChainPose(pose.base, pose.orientations)


def plan_grasp_points(
    obj: ArticulatedObject, start: Pose, initial: Configuration, goal: Configuration, model: Model
) -> list[Point]:
    """Every grasp point (and arc end) of the exact solver's optimal plan from ``initial``
    to ``goal``, the object starting at ``start``."""
    from artiplan.exact import chain_plan, instance_chain

    grid = initial.grid
    instance = Instance("lay", obj, grid, initial, goal, model, Variant.EXACT)
    made = formulation(model)
    points: list[Point] = []
    pose = start
    for step in chain_plan(instance_chain(instance)):
        r = made.physical_rotation(obj, step)
        degrees = float(r.direction * grid.step)
        m = manipulation_for(obj, chain_pose(pose), (r.joint, r.side, degrees), "a", "b")
        points += [m.turn.point, _arc_end(m)]
        if r.held is not None and m.hold is not None:
            points.append(m.hold.point)
        pose = pose.turned(obj, r.joint, r.side, degrees)
    return points


def _arc_end(m: PhysicsManipulation) -> Point:
    a = math.radians(m.degrees)
    (px, py), (x, y) = m.pivot, m.turn.point
    return (
        px + math.cos(a) * (x - px) - math.sin(a) * (y - py),
        py + math.sin(a) * (x - px) + math.cos(a) * (y - py),
    )


def laid_for_task(
    obj: ArticulatedObject,
    initial: Configuration,
    goal: Configuration,
    model: Model,
    *,
    centre: Point,
    table: Point,
    strict: bool = False,
) -> Pose:
    """``initial`` laid with the grasp points of an optimal plan centred on ``centre``
    (the object's extent centred there when the task needs no motion), then moved the
    least that keeps it on the table (half-sizes ``table``, 5 cm from the edges); with
    ``strict``, a placement off the table is an :class:`InputError` instead."""
    start = centred_pose(obj, initial)
    points = plan_grasp_points(obj, start, initial, goal, model) or start.points(obj)
    xs, ys = [x for x, _ in points], [y for _, y in points]
    shift = [centre[0] - (min(xs) + max(xs)) / 2, centre[1] - (min(ys) + max(ys)) / 2]
    chain = start.points(obj)
    for axis in (0, 1):
        low = min(p[axis] for p in chain) + shift[axis]
        high = max(p[axis] for p in chain) + shift[axis]
        edge = table[axis] - 0.05
        correction = max(0.0, -edge - low) - max(0.0, high - edge)
        if strict and correction:
            raise InputError(
                f"the object laid at ({centre[0]:g}, {centre[1]:g}) would hang off the "
                f"table ({2 * table[0]:g} m × {2 * table[1]:g} m, centred at 0, 0)"
            )
        shift[axis] += correction
    return Pose((start.base[0] + shift[0], start.base[1] + shift[1]), start.orientations)
