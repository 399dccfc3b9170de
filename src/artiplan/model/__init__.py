"""Articulated objects on a table: links, joints, the angle grid, configurations, kinematics;
in space: the cube rotation group and 3D configurations."""

from artiplan.model.chain import ArticulatedObject, Grid, Side
from artiplan.model.configuration import Configuration, angle_difference
from artiplan.model.kinematics import joint_positions, link_orientations_from_positions
from artiplan.model.rotations import CUBE_GROUP, CubeRotation, QuarterTurn
from artiplan.model.spatial import (
    AxisFrame,
    SpatialConfiguration,
    SpatialTurn,
    spatial_joint_positions,
)

__all__ = [
    "CUBE_GROUP",
    "ArticulatedObject",
    "AxisFrame",
    "Configuration",
    "CubeRotation",
    "Grid",
    "QuarterTurn",
    "Side",
    "SpatialConfiguration",
    "SpatialTurn",
    "angle_difference",
    "joint_positions",
    "link_orientations_from_positions",
    "spatial_joint_positions",
]
