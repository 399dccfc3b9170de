"""Articulated objects on a table: links, joints, the angle grid, configurations, kinematics."""

from artiplan.model.chain import ArticulatedObject, Grid, Side
from artiplan.model.configuration import Configuration
from artiplan.model.kinematics import joint_positions, link_orientations_from_positions

__all__ = [
    "ArticulatedObject",
    "Configuration",
    "Grid",
    "Side",
    "joint_positions",
    "link_orientations_from_positions",
]
