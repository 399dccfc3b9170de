"""Perception: from tag looks (a backend's sensor) to a belief on the grid.

What a reading is depends on the formulation's angle frame, as in the paper (section 4):

* conditional (absolute): each link's tag is read in the table frame, ``θ_i + N(0, σ)``;
  the error on every link orientation is bounded by σ.
* basic (relative): the primitive information is the joint angle; each tag is read in the
  frame of its upstream neighbour's tag, ``θ_i − θ_{i−1} + N(0, σ)`` (``θ_0 = 0``: the
  table). The robot-frame orientation of ``l_i``, needed to grasp and to command a rotation,
  is the forward-kinematics sum of ``i`` noisy readings: its error grows as ``σ·√i``.
  (Differences of independent absolute readings would telescope back to a bounded error;
  the accumulation the paper warns about is that of a relative sensor.)

The backend's sensor makes the readings (:meth:`~artiplan.robot.backend.RobotBackend.look`;
the kinematic one adds that noise). A tag not detected keeps the previous estimate: the
reading falls back to the knowledge base's belief and is marked stale. A reading within
``margin_deg`` of a bin boundary is *ambiguous*; the robot then looks again (up to
``looks`` times) and averages what it saw, which shrinks the noise by √k.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from artiplan.formulations import AngleFrame
from artiplan.model import Configuration, Grid, angle_difference
from artiplan.perception.chain import ChainPrior
from artiplan.robot.backend import TagLook, TagSighting
from artiplan.robot.scene import Point, Pose

#: One look of a tag sensor, readings in the given frame.
Look = Callable[[AngleFrame], TagLook]


@dataclass(frozen=True, slots=True)
class Percept:
    """What the robot believes after looking: readings in degrees, their grid values, flags."""

    frame: AngleFrame
    readings: tuple[float, ...]  # in the formulation's frame, degrees
    configuration: Configuration
    ambiguous: tuple[bool, ...]
    stale: tuple[bool, ...]
    looks: int
    base: Point  # where j1 was seen
    sightings: tuple[TagSighting, ...] = ()  # the tags found in the last look, if imaged

    @property
    def orientations(self) -> tuple[float, ...]:
        """Robot-frame orientation estimate of every link, in degrees."""
        return self.frame.orientations(self.readings)

    @property
    def estimate(self) -> Pose:
        """The continuous pose the robot believes: grasp points and motion checks use it."""
        return Pose(self.base, self.orientations)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        return {
            "readings_deg": [round(r, 2) for r in self.readings],
            "orientations_deg": [round(o, 2) for o in self.orientations],
            "configuration_deg": list(self.configuration.degrees()),
            "ambiguous": [i + 1 for i, a in enumerate(self.ambiguous) if a],
            "stale": [i + 1 for i, s in enumerate(self.stale) if s],
            "looks": self.looks,
            "base": [round(self.base[0], 4), round(self.base[1], 4)],
            **({"tags": [t.to_dict() for t in self.sightings]} if self.sightings else {}),
        }


def unwrapped(theta: float, previous: float | None) -> float:
    """``theta`` (degrees, any turn) as the value nearest ``previous``, so that averaged
    looks and successive readings stay continuous."""
    if previous is None:
        return theta
    return previous + angle_difference(theta, previous)


def base_from_first(centre: Point, orientation_deg: float, length: float) -> Point:
    """Where ``j1`` is, from the centre and orientation of ``l1`` (``length`` long)."""
    rad = math.radians(orientation_deg)
    return (centre[0] - length / 2 * math.cos(rad), centre[1] - length / 2 * math.sin(rad))


@dataclass(slots=True)
class ChainTrack:
    """What a camera perception carries from one look to the next: each link's last
    orientation seen (unwrapped, so continuous across ±180°), where ``j1`` was, and the
    task's stated orientations, which tell a symmetric chain's ends apart before the
    first look."""

    orientations: list[float | None]
    base: Point
    stated: tuple[float, ...] | None = None
    # Where the last look saw the chain, kept while the prior is an expected pose.
    last_seen: tuple[Point, tuple[float, ...]] | None = None

    def seen(self, thetas: Sequence[float | None]) -> list[float | None]:
        """``thetas`` (``None``: not seen) unwrapped against the last orientations, which
        they replace where seen."""
        out = [None if t is None else unwrapped(t, self.orientations[i])
               for i, t in enumerate(thetas)]
        for i, theta in enumerate(out):
            if theta is not None:
                self.orientations[i] = theta
        self.last_seen = None
        return out

    def expect(self, pose: Pose) -> None:
        """Where a step (or a slide) should have left the chain: the next look's prior (a
        turn of the upstream side swings ``j1`` far, and the pose before it would tell a
        symmetric chain's ends apart the wrong way round)."""
        known = tuple(t for t in self.orientations if t is not None)
        if len(known) == len(self.orientations):
            self.last_seen = (self.base, known)
        self.base, self.orientations = pose.base, list(pose.orientations)

    def prior(self) -> ChainPrior:
        """The depth chain fit's prior: the stated orientations before any link was seen,
        then the last orientations and base."""
        if all(theta is None for theta in self.orientations) and self.stated is not None:
            return ChainPrior(None, self.stated)
        also = () if self.last_seen is None else (self.last_seen,)
        return ChainPrior(self.base, tuple(self.orientations), also)


def in_frame(frame: AngleFrame, orientations: Sequence[float | None]) -> tuple[float | None, ...]:
    """Absolute link orientations (``None``: not seen) as readings in ``frame``: relative
    readings need the upstream neighbour seen too."""
    if frame is AngleFrame.ABSOLUTE:
        return tuple(orientations)
    readings: list[float | None] = []
    previous: float | None = 0.0
    for theta in orientations:
        readings.append(None if theta is None or previous is None else theta - previous)
        previous = theta
    return tuple(readings)


def belief_readings(frame: AngleFrame, configuration: Configuration) -> tuple[float, ...]:
    """The readings the knowledge base expects for a grid configuration (the fallback)."""
    return tuple(float(v) for v in frame.degrees(configuration))


@dataclass(frozen=True, slots=True)
class Perception:
    """Averaging looks, discretisation and ambiguity, for readings in ``frame``."""

    frame: AngleFrame
    grid: Grid
    margin_deg: float = 5.0
    looks: int = 3
    # Bin the links' orientations rather than the frame's readings (a rope): a bend spread
    # along a cable is a few degrees at every joint, which joint-angle bins all read as 0.
    bin_absolute: bool = False

    def _ambiguous(self, degrees: float) -> bool:
        step = self.grid.step
        offset = (degrees / step) % 1.0  # position within a bin, boundaries at 0.5
        return abs(offset - 0.5) * step < self.margin_deg

    def observe(self, look: Look, fallback: Sequence[float] | None) -> Percept:
        """Look (more than once while a reading is ambiguous or stale) and discretise.

        ``fallback`` is the belief a missing tag keeps; ``None`` (the first look, when
        there is no belief yet) keeps looking until every tag has been seen.
        """
        sums: list[float] = []
        seen: list[int] = []
        looks = 0
        limit = self.looks if fallback is not None else 10 * self.looks
        while True:
            looks += 1
            seen_now = look(self.frame)
            if not sums:
                sums, seen = [0.0] * len(seen_now.readings), [0] * len(seen_now.readings)
            for i, reading in enumerate(seen_now.readings):
                if reading is not None:
                    sums[i] += reading
                    seen[i] += 1
            n = len(sums)
            readings = [
                sums[i] / seen[i] if seen[i] else (fallback[i] if fallback else 0.0)
                for i in range(n)
            ]
            stale = [seen[i] == 0 for i in range(n)]
            binned = self.frame.orientations(readings) if self.bin_absolute else readings
            ambiguous = [self._ambiguous(r) for r in binned]
            if looks >= limit or not any(a or s for a, s in zip(ambiguous, stale, strict=True)):
                break
        frame = AngleFrame.ABSOLUTE if self.bin_absolute else self.frame
        configuration = frame.configuration([self.grid.nearest(r) for r in binned], self.grid)
        return Percept(
            self.frame,
            tuple(readings),
            configuration,
            tuple(ambiguous),
            tuple(stale),
            looks,
            seen_now.base,
            seen_now.sightings,
        )
