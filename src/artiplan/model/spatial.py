"""Configurations of a chain in space at δ = 90°: each link's orientation in the cube group.

*Absolute*: the orientation ``R_i`` of every link ``l1 … ln`` in the table frame (the
``conditional3d`` model's state). *Relative*: each joint's rotation ``R_{i−1}ᵀ R_i``, the
downstream link in the frame of the upstream one, with ``R_0`` the identity (the table;
the ``basic3d`` model's state). The two are exact inverses.

A manipulation (:class:`SpatialTurn`) holds one link at a joint and turns the other side by
a quarter turn about an axis of the held link's frame or of the table's (:class:`AxisFrame`;
each model names its turns in the frame its state is written in: docs/explanation/spatial.md).
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.model.chain import ArticulatedObject, Side
from artiplan.model.rotations import (
    CUBE_GROUP,
    IDENTITY,
    INVERSE,
    PRODUCT,
    QuarterTurn,
    conjugate,
    link_direction,
    rotation_name,
    rotation_named,
)

Point3 = tuple[float, float, float]


def absolute_to_relative(orientations: Sequence[int]) -> tuple[int, ...]:
    """Joint rotations ``R_{i−1}ᵀ R_i`` from absolute orientations (group indices)."""
    previous, result = IDENTITY, []
    for r in orientations:
        result.append(PRODUCT[INVERSE[previous]][r])
        previous = r
    return tuple(result)


def relative_to_absolute(rotations: Sequence[int]) -> tuple[int, ...]:
    """Absolute orientations from joint rotations: ``R_i = R_{i−1} · rel_i``."""
    total, result = IDENTITY, []
    for r in rotations:
        total = PRODUCT[total][r]
        result.append(total)
    return tuple(result)


class AxisFrame(enum.Enum):
    """Whose axes a quarter turn is about. At δ = 90° every link axis is parallel to a table
    axis, so both frames name the same six motions, in a different order."""

    HELD_LINK = "held-link"  # the link the robot holds still (for l0: the table)
    TABLE = "table"


@dataclass(frozen=True, slots=True)
class SpatialTurn:
    """Hold the link on the other side of ``joint`` and turn ``side`` by ``turn``, a quarter
    turn about an axis of ``frame``."""

    joint: int
    side: Side
    turn: QuarterTurn
    frame: AxisFrame = AxisFrame.HELD_LINK

    @property
    def turned(self) -> int:
        """The link the turning gripper grasps: the turning side's link at the joint."""
        return self.joint if self.side is Side.DOWNSTREAM else self.joint - 1

    @property
    def held(self) -> int:
        """The link kept still: the other link at the joint (0 is the table, ``l0``)."""
        return self.joint - 1 if self.side is Side.DOWNSTREAM else self.joint


@dataclass(frozen=True, slots=True)
class SpatialConfiguration:
    """Absolute orientations of ``l1 … ln`` as indices into the cube group (0 … 23)."""

    orientations: tuple[int, ...]

    def __post_init__(self) -> None:
        if not self.orientations:
            raise InputError("a configuration needs at least one link")
        for i, value in enumerate(self.orientations, start=1):
            if isinstance(value, bool) or not isinstance(value, int):
                raise InputError(f"orientation of l{i} must be a group index, got {value!r}")
            if not 0 <= value < len(CUBE_GROUP):
                raise InputError(f"orientation index {value} of l{i} is not one of the 24")

    @classmethod
    def from_relative(cls, rotations: Sequence[int]) -> SpatialConfiguration:
        """The configuration whose joint rotations are ``rotations``."""
        return cls(relative_to_absolute(rotations))

    @classmethod
    def from_names(cls, names: Sequence[str]) -> SpatialConfiguration:
        """From absolute orientation names (``px-py`` …)."""
        return cls(tuple(rotation_named(n) for n in names))

    @property
    def joints(self) -> int:
        """The number of joints (= links)."""
        return len(self.orientations)

    @property
    def relative(self) -> tuple[int, ...]:
        """Joint rotations ``rel_1 … rel_n`` as group indices."""
        return absolute_to_relative(self.orientations)

    def names(self) -> tuple[str, ...]:
        """Absolute orientation names."""
        return tuple(rotation_name(r) for r in self.orientations)

    def relative_names(self) -> tuple[str, ...]:
        """Joint rotation names."""
        return tuple(rotation_name(r) for r in self.relative)

    def orientation(self, link: int) -> int:
        """The orientation of ``l_link``; ``l0`` (the table) is the identity."""
        return IDENTITY if link == 0 else self.orientations[link - 1]

    def table_turn(self, turn: SpatialTurn) -> QuarterTurn:
        """``turn``'s quarter turn named in the table frame, from this configuration."""
        if turn.frame is AxisFrame.TABLE:
            return turn.turn
        return conjugate(self.orientation(turn.held), turn.turn)

    def turned(self, obj: ArticulatedObject, turn: SpatialTurn) -> SpatialConfiguration:
        """The configuration after ``turn``: the physical rotation.

        The turning side rotates rigidly by W, the quarter turn in the table frame (for a
        turn about the held link's axes, W = H·Q·Hᵀ with ``H`` the held link's orientation):
        every moving link's orientation becomes W·R; the held side keeps its orientations.
        """
        if obj.joints != self.joints:
            raise InputError(f"object has {obj.joints} joints, configuration {self.joints}")
        moving = set(obj.moving_links(turn.joint, turn.side))
        world = self.table_turn(turn).rotation
        return SpatialConfiguration(
            tuple(PRODUCT[world][r] if link in moving else r
                  for link, r in enumerate(self.orientations, start=1))
        )


def spatial_joint_positions(
    obj: ArticulatedObject, configuration: SpatialConfiguration
) -> list[Point3]:
    """Positions of ``j1 … jn`` and of the free end of ``ln`` (``n + 1`` points, metres).

    ``j1`` is at the object's base on the table plane (z = 0); each link extends along its
    own x axis.
    """
    if configuration.joints != obj.joints:
        raise InputError(f"object has {obj.joints} joints, configuration {configuration.joints}")
    x, y, z = obj.base[0], obj.base[1], 0.0
    points = [(x, y, z)]
    for length, r in zip(obj.lengths, configuration.orientations, strict=True):
        dx, dy, dz = link_direction(r)
        x, y, z = x + length * dx, y + length * dy, z + length * dz
        points.append((x, y, z))
    return points
