"""The simulated table scene: an articulated object with real lengths, its joints' stiffness,
its true continuous pose, and a dual-arm robot whose arms each reach part of the table.

Loose vs stiff (our definition): when a link is turned, the links it drags along (the rest
of the turning side) follow through their joints. A *stiff* joint carries the rotation
cleanly (a small drift, ``drift_deg`` ≈ 0.3°); a *loose* joint lets the dragged neighbour
lag or overshoot by a random drift (≈ 3° per joint), so errors pile up on long turning sides.
"""

from __future__ import annotations

import enum
import itertools
import math
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Configuration, Grid, Side

Point = tuple[float, float]


class JointKind(enum.Enum):
    """How a joint transmits a rotation to the links dragged along."""

    LOOSE = "loose"
    STIFF = "stiff"
    FLEXIBLE = "flexible"  # a rope: its links are an abstraction (docs/rope.md)

    @property
    def drift_deg(self) -> float:
        """Standard deviation of a dragged link's lag, per joint, in degrees (a rope in
        the kinematic world: a loose chain)."""
        return 0.3 if self is JointKind.STIFF else 3.0


@dataclass(frozen=True, slots=True)
class Preset:
    """One of the paper's two wooden objects (section 3)."""

    name: str
    joints: int
    link_length: float
    kind: JointKind
    tagged: bool = True  # tags on its links (the paper's seven-link object); else depth

    def object(self) -> ArticulatedObject:
        """The object, with its first joint at the table origin."""
        return ArticulatedObject.uniform(self.joints, self.link_length, name=self.name)

    def with_joints(self, joints: int) -> Preset:
        """The preset with ``joints`` links: a rope keeps its length (its links are an
        abstraction), a wooden object its links' length."""
        if joints == self.joints:
            return self
        length = self.link_length * self.joints / joints if self.kind is JointKind.FLEXIBLE \
            else self.link_length
        return Preset(f"{joints}-link-{self.kind.value}", joints, length, self.kind)


#: The paper's objects: three 40 cm links (loose joints), seven 20 cm links (stiff joints).
PRESETS: dict[str, Preset] = {
    # The paper's three-link wooden object carried no tags: it is perceived by depth.
    "three-loose": Preset("three-loose", 3, 0.40, JointKind.LOOSE, tagged=False),
    "seven-stiff": Preset("seven-stiff", 7, 0.20, JointKind.STIFF),
    # A 1 m MuJoCo cable seen as 10 links (physics backend; docs/rope.md).
    "rope": Preset("rope", 10, 0.10, JointKind.FLEXIBLE),
}


def preset(name: str) -> Preset:
    """The preset called ``name``; an unknown name is an :class:`InputError`."""
    try:
        return PRESETS[name]
    except KeyError:
        raise InputError(f"unknown preset {name!r} (known: {', '.join(PRESETS)})") from None


@dataclass(frozen=True, slots=True)
class Arm:
    """One arm: it reaches the table strip ``x_min ≤ x ≤ x_max`` (metres)."""

    name: str
    x_min: float
    x_max: float

    def reaches(self, point: Point) -> bool:
        """Whether the gripper can be brought to ``point``."""
        return self.x_min <= point[0] <= self.x_max


@dataclass(frozen=True, slots=True)
class Workspace:
    """The table in front of the robot and its two arms.

    The robot faces the table along +y; the left arm reaches its half (x < 0) plus the
    shared middle band ``|x| ≤ band / 2``, the right arm likewise.
    """

    half_width: float = 1.0
    band: float = 1.6

    @property
    def arms(self) -> tuple[Arm, Arm]:
        """The left and the right arm."""
        w, b = self.half_width, self.band / 2
        return Arm("left", -w, b), Arm("right", -b, w)

    def arm(self, name: str) -> Arm:
        """The arm called ``name`` (``left`` or ``right``)."""
        for arm in self.arms:
            if arm.name == name:
                return arm
        raise InputError(f"no arm called {name!r} (arms: left, right)")


@dataclass(frozen=True, slots=True)
class Pose:
    """The true continuous state of the object: where ``j1`` is and every link's
    absolute orientation in degrees (floats, any range)."""

    base: Point
    orientations: tuple[float, ...]

    @classmethod
    def of(cls, obj: ArticulatedObject, configuration: Configuration) -> Pose:
        """The exact pose of a grid configuration, with ``j1`` at the object's base."""
        return cls(obj.base, tuple(float(d) for d in configuration.degrees()))

    def points(self, obj: ArticulatedObject) -> list[Point]:
        """``j1 … jn`` and the free end of ``ln``."""
        x, y = self.base
        points = [(x, y)]
        for length, theta in zip(obj.lengths, self.orientations, strict=True):
            x += length * math.cos(math.radians(theta))
            y += length * math.sin(math.radians(theta))
            points.append((x, y))
        return points

    def midpoints(self, obj: ArticulatedObject) -> list[Point]:
        """Grasp points: the midpoint of every link ``l1 … ln``."""
        pts = self.points(obj)
        return [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in itertools.pairwise(pts)]

    def turned(self, obj: ArticulatedObject, joint: int, side: Side, degrees: float) -> Pose:
        """The pose after rigidly turning ``side`` of ``joint`` by ``degrees`` about ``joint``.

        Turning the upstream side moves ``j1`` too: the base swings about the joint.
        """
        moving = set(obj.moving_links(joint, side))
        orientations = tuple(
            t + degrees if link in moving else t
            for link, t in enumerate(self.orientations, start=1)
        )
        base = self.base
        if side is Side.UPSTREAM:
            cx, cy = self.points(obj)[joint - 1]
            c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
            dx, dy = base[0] - cx, base[1] - cy
            base = (cx + c * dx - s * dy, cy + s * dx + c * dy)
        return Pose(base, orientations)

    def nearest(self, grid: Grid) -> Configuration:
        """The grid configuration nearest to this pose."""
        return Configuration(tuple(grid.nearest(t) for t in self.orientations), grid)


def angle_error(a: float, b: float) -> float:
    """Circular distance between two angles in degrees, in [0, 180]."""
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


def final_error(pose: Pose, goal: Configuration) -> float:
    """The largest circular error, in degrees, between the pose's links and the goal's."""
    return max(angle_error(t, g) for t, g in zip(pose.orientations, goal.degrees(), strict=True))
