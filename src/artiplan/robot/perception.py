"""Simulated perception: QR-tag readings of the true continuous pose, with noise and dropout.

What a reading is depends on the formulation, as in the paper (section 4):

* conditional (absolute): each link's tag is read in the table frame, ``θ_i + N(0, σ)``;
  the error on every link orientation is bounded by σ.
* basic (relative): the primitive information is the joint angle; each tag is read in the
  frame of its upstream neighbour's tag, ``θ_i − θ_{i−1} + N(0, σ)`` (``θ_0 = 0``: the
  table). The robot-frame orientation of ``l_i``, needed to grasp and to command a rotation,
  is the forward-kinematics sum of ``i`` noisy readings: its error grows as ``σ·√i``.
  (Differences of independent absolute readings would telescope back to a bounded error;
  the accumulation the paper warns about is that of a relative sensor.)

A missing tag (probability ``dropout``) keeps the previous estimate: the reading falls
back to the knowledge base's belief and is marked stale. A reading within ``margin_deg``
of a bin boundary is *ambiguous*; the robot then looks again (up to ``looks`` times) and
averages what it saw, which shrinks the noise by √k.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations.kinds import Model
from artiplan.model import Configuration, Grid
from artiplan.robot.scene import Pose


@dataclass(frozen=True, slots=True)
class Percept:
    """What the robot believes after looking: readings in degrees, their grid values, flags."""

    model: Model
    readings: tuple[float, ...]  # absolute (conditional) or joint angles (basic), degrees
    configuration: Configuration
    ambiguous: tuple[bool, ...]
    stale: tuple[bool, ...]
    looks: int

    @property
    def orientations(self) -> tuple[float, ...]:
        """Robot-frame orientation estimate of every link, in degrees."""
        if self.model is Model.CONDITIONAL:
            return self.readings
        total, result = 0.0, []
        for reading in self.readings:
            total += reading
            result.append(total)
        return tuple(result)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        return {
            "readings_deg": [round(r, 2) for r in self.readings],
            "orientations_deg": [round(o, 2) for o in self.orientations],
            "configuration_deg": list(self.configuration.degrees()),
            "ambiguous": [i + 1 for i, a in enumerate(self.ambiguous) if a],
            "stale": [i + 1 for i, s in enumerate(self.stale) if s],
            "looks": self.looks,
        }


def true_readings(model: Model, pose: Pose) -> tuple[float, ...]:
    """The noise-free readings of ``pose`` for ``model``."""
    if model is Model.CONDITIONAL:
        return pose.orientations
    previous, result = 0.0, []
    for theta in pose.orientations:
        result.append(theta - previous)
        previous = theta
    return tuple(result)


def belief_readings(model: Model, configuration: Configuration) -> tuple[float, ...]:
    """The readings the knowledge base expects for a grid configuration (the fallback)."""
    values = (
        configuration.degrees() if model is Model.CONDITIONAL else configuration.relative_degrees()
    )
    return tuple(float(v) for v in values)


@dataclass(frozen=True, slots=True)
class Perception:
    """The sensor model: noise σ (degrees), tag dropout probability, ambiguity margin."""

    model: Model
    grid: Grid
    sigma: float = 0.0
    dropout: float = 0.0
    margin_deg: float = 5.0
    looks: int = 3

    def __post_init__(self) -> None:
        if not self.sigma >= 0:
            raise InputError(f"perception noise must be ≥ 0 degrees, got {self.sigma}")
        if not 0 <= self.dropout < 1:
            raise InputError(f"tag dropout must be in [0, 1), got {self.dropout}")

    def _ambiguous(self, degrees: float) -> bool:
        step = self.grid.step
        offset = (degrees / step) % 1.0  # position within a bin, boundaries at 0.5
        return abs(offset - 0.5) * step < self.margin_deg

    def observe(self, pose: Pose, rng: random.Random, fallback: Sequence[float] | None) -> Percept:
        """Look at ``pose`` (more than once while a reading is ambiguous or stale).

        ``fallback`` is the belief a missing tag keeps; ``None`` (the first look, when
        there is no belief yet) keeps looking until every tag has been seen.
        """
        truth = true_readings(self.model, pose)
        n = len(truth)
        sums = [0.0] * n
        seen = [0] * n
        looks = 0
        limit = self.looks if fallback is not None else 10 * self.looks
        while True:
            looks += 1
            for i, value in enumerate(truth):
                if rng.random() < self.dropout:
                    continue
                sums[i] += value + rng.gauss(0.0, self.sigma)
                seen[i] += 1
            readings = [
                sums[i] / seen[i] if seen[i] else (fallback[i] if fallback else 0.0)
                for i in range(n)
            ]
            stale = [seen[i] == 0 for i in range(n)]
            ambiguous = [self._ambiguous(r) for r in readings]
            if looks >= limit or not any(a or s for a, s in zip(ambiguous, stale, strict=True)):
                break
        grid = self.grid
        grid_values = [grid.nearest(r) for r in readings]
        if self.model is Model.CONDITIONAL:
            configuration = Configuration(tuple(grid_values), grid)
        else:
            configuration = Configuration.from_relative(grid_values, grid)
        return Percept(
            self.model, tuple(readings), configuration, tuple(ambiguous), tuple(stale), looks
        )
