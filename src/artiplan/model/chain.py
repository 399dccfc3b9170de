"""The articulated object and the discrete angle grid.

Naming follows the paper (section 4.1): ``l0`` is the hidden reference link (the table
frame), ``j1`` the end-point joint joining ``l0`` to ``l1``, and ``j_i`` joins ``l_{i-1}``
(upstream) to ``l_i`` (downstream). An object with ``n`` joints has real links
``l1 … ln``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from artiplan.errors import InputError


class Side(enum.Enum):
    """Which side of a joint turns while the other side is held still."""

    DOWNSTREAM = "downstream"  # l_i … l_n turn about j_i; l_{i-1} is held
    UPSTREAM = "upstream"  # l_1 … l_{i-1} turn about j_i; l_i is held


@dataclass(frozen=True, slots=True)
class Grid:
    """The granularity δ (the paper's g*) in whole degrees; it must divide 360."""

    step: int

    def __post_init__(self) -> None:
        if isinstance(self.step, bool) or not isinstance(self.step, int):
            raise InputError(f"angle step must be a whole number of degrees, got {self.step!r}")
        if not 0 < self.step <= 360 or 360 % self.step:
            raise InputError(f"angle step {self.step} does not divide 360")

    @property
    def size(self) -> int:
        """Number of orientations on the grid (360 / δ)."""
        return 360 // self.step

    def degrees(self, index: int) -> int:
        """Degrees of grid index ``index`` (taken mod the grid size)."""
        return (index % self.size) * self.step

    def index(self, degrees: int) -> int:
        """Grid index of a whole multiple of δ; anything else is an error."""
        if degrees % self.step:
            raise InputError(f"{degrees} degrees is not on the {self.step}-degree grid")
        return (degrees // self.step) % self.size

    def nearest(self, degrees: float) -> int:
        """Grid index nearest to a continuous angle in degrees."""
        return round(degrees / self.step) % self.size

    def angle_name(self, index: int) -> str:
        """PDDL constant for grid index ``index``: ``d0``, ``d90``, …"""
        return f"d{self.degrees(index)}"

    def distance(self, a: int, b: int) -> int:
        """Circular distance between two grid indices, in steps."""
        d = (a - b) % self.size
        return min(d, self.size - d)


@dataclass(frozen=True, slots=True)
class ArticulatedObject:
    """An ordered chain of rigid links ``l1 … ln`` with lengths in metres.

    ``base`` is where the end-point joint ``j1`` lies on the table (metres).
    """

    lengths: tuple[float, ...]
    base: tuple[float, float] = (0.0, 0.0)
    name: str = "object"

    def __post_init__(self) -> None:
        if len(self.lengths) < 1:
            raise InputError("an articulated object needs at least one joint")
        for i, length in enumerate(self.lengths, start=1):
            if not (isinstance(length, int | float) and math.isfinite(length) and length > 0):
                raise InputError(f"link l{i} must have a positive length, got {length!r}")

    @classmethod
    def uniform(cls, joints: int, length: float = 0.2, name: str = "object") -> ArticulatedObject:
        """A chain of ``joints`` links, all of the same length."""
        if isinstance(joints, bool) or not isinstance(joints, int) or joints < 1:
            raise InputError(f"number of joints must be at least 1, got {joints!r}")
        return cls(tuple([float(length)] * joints), name=name)

    @property
    def joints(self) -> int:
        """Number of joints ``n`` (equal to the number of real links)."""
        return len(self.lengths)

    def link_names(self) -> list[str]:
        """``l0 … ln``, the hidden reference link first."""
        return [f"l{i}" for i in range(self.joints + 1)]

    def joint_names(self) -> list[str]:
        """``j1 … jn``."""
        return [f"j{i}" for i in range(1, self.joints + 1)]

    def moving_links(self, joint: int, side: Side) -> range:
        """Indices of the links that turn when ``side`` of joint ``joint`` is rotated."""
        if not 1 <= joint <= self.joints:
            raise InputError(f"no joint j{joint} on a {self.joints}-joint object")
        if side is Side.DOWNSTREAM:
            return range(joint, self.joints + 1)
        if joint == 1:
            raise InputError("the hidden reference link l0 cannot be rotated")
        return range(1, joint)
