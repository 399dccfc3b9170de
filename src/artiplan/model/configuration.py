"""Configurations on the discrete grid, in both of the paper's forms.

*Absolute*: the orientation of every link ``l1 … ln`` in the table frame (the conditional
model's ``angle-joint`` of ``j_i`` is the orientation of ``l_i``).
*Relative*: the joint angles ``θ_{j_i} = θ_{l_i} − θ_{l_{i−1}}`` with ``θ_{l0} = 0`` (the
basic model). The two are exact inverses modulo 360.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.model.chain import ArticulatedObject, Grid, Side


def angle_difference(a: float, b: float) -> float:
    """``a − b`` in degrees, wrapped to [−180, 180): the signed turn from ``b`` to ``a``."""
    return (a - b + 180.0) % 360.0 - 180.0


def absolute_to_relative(orientations: Sequence[int], size: int) -> tuple[int, ...]:
    """Joint angles (grid indices) from absolute link orientations (grid indices)."""
    previous = 0
    angles = []
    for theta in orientations:
        angles.append((theta - previous) % size)
        previous = theta
    return tuple(angles)


def relative_to_absolute(angles: Sequence[int], size: int) -> tuple[int, ...]:
    """Absolute link orientations from joint angles: a cumulative sum modulo the grid."""
    total = 0
    orientations = []
    for angle in angles:
        total = (total + angle) % size
        orientations.append(total)
    return tuple(orientations)


@dataclass(frozen=True, slots=True)
class Configuration:
    """Absolute orientations of ``l1 … ln`` as grid indices on ``grid``."""

    orientations: tuple[int, ...]
    grid: Grid

    def __post_init__(self) -> None:
        for i, value in enumerate(self.orientations, start=1):
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"orientation of l{i} must be a grid index, got {value!r}")
            if not 0 <= value < self.grid.size:
                raise InputError(
                    f"orientation index {value} of l{i} is outside the {self.grid.size}-step grid"
                )

    @classmethod
    def from_relative(cls, angles: Sequence[int], grid: Grid) -> Configuration:
        """The configuration whose joint angles are ``angles`` (grid indices)."""
        return cls(relative_to_absolute([a % grid.size for a in angles], grid.size), grid)

    @classmethod
    def from_degrees(cls, orientations: Sequence[int], grid: Grid) -> Configuration:
        """From absolute orientations in whole degrees on the grid."""
        return cls(tuple(grid.index(d) for d in orientations), grid)

    @property
    def joints(self) -> int:
        return len(self.orientations)

    @property
    def relative(self) -> tuple[int, ...]:
        """Joint angles ``θ_{j1} … θ_{jn}`` as grid indices."""
        return absolute_to_relative(self.orientations, self.grid.size)

    def degrees(self) -> tuple[int, ...]:
        """Absolute orientations in degrees."""
        return tuple(self.grid.degrees(o) for o in self.orientations)

    def relative_degrees(self) -> tuple[int, ...]:
        """Joint angles in degrees."""
        return tuple(self.grid.degrees(a) for a in self.relative)

    def rotated(
        self, obj: ArticulatedObject, joint: int, side: Side, direction: int
    ) -> Configuration:
        """The configuration after turning ``side`` of ``joint`` by ``direction`` × δ.

        ``direction`` is +1 (counter-clockwise) or −1. This is the physical rotation: the
        links of the turning side change orientation, the held side does not.
        """
        if direction not in (1, -1):
            raise InputError(f"rotation direction must be +1 or -1, got {direction!r}")
        if obj.joints != self.joints:
            raise InputError(f"object has {obj.joints} joints, configuration {self.joints}")
        moving = set(obj.moving_links(joint, side))
        size = self.grid.size
        return Configuration(
            tuple(
                (theta + direction) % size if link in moving else theta
                for link, theta in enumerate(self.orientations, start=1)
            ),
            self.grid,
        )
