"""Forward kinematics of the planar chain, and its inverse for orientations."""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

from artiplan.model.chain import ArticulatedObject

Point = tuple[float, float]


def joint_positions(obj: ArticulatedObject, orientations_deg: Sequence[float]) -> list[Point]:
    """Positions of ``j1 … jn`` and of the free end of ``ln``: ``n + 1`` points.

    ``orientations_deg`` are the absolute link orientations in degrees (continuous values
    are allowed, for perception and execution).
    """
    if len(orientations_deg) != obj.joints:
        raise ValueError(f"expected {obj.joints} orientations, got {len(orientations_deg)}")
    x, y = obj.base
    points = [(x, y)]
    for length, theta in zip(obj.lengths, orientations_deg, strict=True):
        rad = math.radians(theta)
        x += length * math.cos(rad)
        y += length * math.sin(rad)
        points.append((x, y))
    return points


def link_orientations_from_positions(points: Sequence[Point]) -> list[float]:
    """Absolute orientation of each link, in degrees in [0, 360), from consecutive points."""
    result = []
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        result.append(math.degrees(math.atan2(y1 - y0, x1 - x0)) % 360.0)
    return result
