"""Shared by the 3D tests (``tests/`` is on the path, beside ``conftest.py``): random 3D
tasks and the physical rotation computed with floats.

The physics here is independent of the package's group tables: a link's frame is a float
matrix, a turn is Rodrigues' rotation about a unit axis through the joint, and the result is
rounded back to an orientation only at the end.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from artiplan.formulations import Model
from artiplan.instances import SpatialInstance
from artiplan.model import CUBE_GROUP, ArticulatedObject, Side, SpatialConfiguration

AXES = {"x": 0, "y": 1, "z": 2}


@st.composite
def spatial_tasks(draw: st.DrawFn, model: Model, max_joints: int = 5) -> SpatialInstance:
    """A random object (1..max_joints joints, random lengths and base) in a random state."""
    joints = draw(st.integers(1, max_joints))
    length = st.floats(0.05, 1.0, allow_nan=False, allow_infinity=False)
    coord = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
    obj = ArticulatedObject(tuple(draw(st.lists(length, min_size=joints, max_size=joints))),
                            (draw(coord), draw(coord)))
    orientation = st.integers(0, len(CUBE_GROUP) - 1)
    configs = [SpatialConfiguration(tuple(draw(st.lists(orientation, min_size=joints,
                                                        max_size=joints))))
               for _ in range(2)]
    return SpatialInstance("task", obj, configs[0], configs[1], model)


def frames(config: SpatialConfiguration) -> list[np.ndarray]:
    """Float frames of l0 (the table) … ln."""
    return [np.eye(3), *(np.array(CUBE_GROUP[r].matrix, dtype=float)
                         for r in config.orientations)]


def points(obj: ArticulatedObject, link_frames: list[np.ndarray]) -> list[np.ndarray]:
    """Joint positions from float frames: each link runs along its own x axis."""
    p = [np.array([obj.base[0], obj.base[1], 0.0])]
    for length, frame in zip(obj.lengths, link_frames[1:], strict=True):
        p.append(p[-1] + length * frame[:, 0])
    return p


def rodrigues(axis: np.ndarray, degrees: float) -> np.ndarray:
    """The rotation by ``degrees`` about unit vector ``axis`` (right-hand rule)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = math.radians(degrees)
    return np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * (k @ k)


def physical_turn(obj: ArticulatedObject, config: SpatialConfiguration, joint: int, side: Side,
                  *, turn: str, held_frame: bool
                  ) -> tuple[SpatialConfiguration, list[np.ndarray]]:
    """Turn ``side`` of ``joint`` by ``turn`` (``x-plus`` …) about the held link's axis or
    the table's, holding the other side; the new configuration and joint positions (the
    held side's points stay where they were)."""
    link_frames = frames(config)
    p = points(obj, link_frames)
    held = joint - 1 if side is Side.DOWNSTREAM else joint
    axis = np.eye(3)[:, AXES[turn[0]]]
    if held_frame:
        axis = link_frames[held] @ axis
    rotation = rodrigues(axis, 90.0 if turn.endswith("plus") else -90.0)
    moving = range(joint, obj.joints + 1) if side is Side.DOWNSTREAM else range(1, joint)
    pivot = p[joint - 1]
    for k in moving:
        link_frames[k] = rotation @ link_frames[k]
    moved_points = list(p)
    point_indices = range(joint, obj.joints + 1) if side is Side.DOWNSTREAM else range(joint - 1)
    for k in point_indices:
        moved_points[k] = pivot + rotation @ (p[k] - pivot)
    index = {r.matrix: i for i, r in enumerate(CUBE_GROUP)}
    rounded = [tuple(tuple(int(v) for v in row) for row in np.rint(f)) for f in link_frames[1:]]
    return SpatialConfiguration(tuple(index[m] for m in rounded)), moved_points
