"""What a joint's value means in a formulation: relative to the upstream link, or absolute.

The same choice fixes what the robot's tag sensor reports (docs/tutorials/robot-loop.md): a
relative formulation reads each tag in the frame of its upstream neighbour's tag, an
absolute one reads every tag in the table frame (paper, section 4).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence

from artiplan.model import Configuration, Grid, Side


class AngleFrame(enum.Enum):
    """The frame of ``(angle-joint a j_i)`` and of the reading of tag ``l_i``."""

    RELATIVE = "relative"  # θ(l_i) − θ(l_{i−1}), θ(l_0) = 0: the basic model
    ABSOLUTE = "absolute"  # θ(l_i) in the table frame: the conditional model

    def values(self, configuration: Configuration) -> tuple[int, ...]:
        """Every joint's value in this frame, as grid indices."""
        if self is AngleFrame.RELATIVE:
            return configuration.relative
        return configuration.orientations

    def degrees(self, configuration: Configuration) -> tuple[int, ...]:
        """Every joint's value in this frame, in degrees."""
        if self is AngleFrame.RELATIVE:
            return configuration.relative_degrees()
        return configuration.degrees()

    def configuration(self, values: Sequence[int], grid: Grid) -> Configuration:
        """The configuration whose joint values (grid indices) in this frame are ``values``."""
        if self is AngleFrame.RELATIVE:
            return Configuration.from_relative(values, grid)
        return Configuration(tuple(values), grid)

    def readings(self, orientations: Sequence[float]) -> tuple[float, ...]:
        """Continuous link orientations (table frame, degrees) expressed in this frame."""
        if self is AngleFrame.ABSOLUTE:
            return tuple(orientations)
        previous, result = 0.0, []
        for theta in orientations:
            result.append(theta - previous)
            previous = theta
        return tuple(result)

    def orientations(self, readings: Sequence[float]) -> tuple[float, ...]:
        """The table-frame link orientations of readings in this frame (inverse of the above).

        A relative reading of ``l_i`` is the sum of ``i`` readings: its error grows as
        ``σ·√i``, the accumulation the paper warns about.
        """
        if self is AngleFrame.ABSOLUTE:
            return tuple(readings)
        total, result = 0.0, []
        for reading in readings:
            total += reading
            result.append(total)
        return tuple(result)

    def controlled(self, joint: int, side: Side) -> int:
        """Which value (0-based) a turn of ``side`` about ``joint`` changes by exactly ±δ.

        Absolute: the orientation of the turned link (``l_i`` downstream, ``l_{i−1}``
        upstream); relative: the angle of the joint itself.
        """
        if self is AngleFrame.ABSOLUTE and side is Side.UPSTREAM:
            return joint - 2
        return joint - 1
