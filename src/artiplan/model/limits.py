"""Joint limits: how far each joint may bend from straight (docs/explanation/joint-limits.md).

The bend of ``j_i`` is its relative angle θ(l_i) − θ(l_{i−1}), read as a signed number of
grid steps in (−g/2, g/2]. A limit ``L_i`` keeps it in [−L_i, +L_i]; ``None`` leaves the
joint free (every angle, all the way round). ``j1`` joins ``l1`` to the table frame ``l0``,
not to another link: it places the object on the table, has no bend, and is always free.
Presets give every other joint the same range in degrees, rounded down to whole steps.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.model.chain import Grid
from artiplan.model.configuration import Configuration


def signed_steps(index: int, grid: Grid) -> int:
    """A grid index (mod g) as a signed number of steps in (−g/2, g/2]."""
    value = index % grid.size
    return value - grid.size if 2 * value > grid.size else value


class LimitPreset(enum.Enum):
    """Named bend ranges of the joints ``j2 … jn``, in degrees either side of straight."""

    FREE = "free"  # the paper's models: every joint turns all the way round
    WOODEN = "wooden"  # ±90°
    STIFF_CABLE = "stiff-cable"  # ±30°
    ROPE = "rope"  # ±δ: one step, whatever the grid

    @classmethod
    def parse(cls, text: str) -> LimitPreset:
        """The preset named ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(p.value for p in cls)
            raise InputError(f"unknown joint-limit preset {text!r} (known: {known})") from None

    def degrees(self, grid: Grid) -> int | None:
        """The range either side of straight on ``grid``, in degrees (None: free)."""
        return {
            LimitPreset.FREE: None,
            LimitPreset.WOODEN: 90,
            LimitPreset.STIFF_CABLE: 30,
            LimitPreset.ROPE: grid.step,
        }[self]

    def limits(self, joints: int, grid: Grid, encoding: str | None = None) -> BendLimits | None:
        """The limits of a ``joints``-joint object on ``grid`` (None for ``free``).

        A range narrower than one step would leave the joints rigid: that is an error.
        """
        degrees = self.degrees(grid)
        if degrees is None:
            return None
        steps = degrees // grid.step
        if steps < 1:
            raise InputError(
                f"joint-limit preset {self.value} (±{degrees}°) allows no bend on a "
                f"{grid.step}-degree grid: use a step of at most {degrees}°"
            )
        return BendLimits((None, *([steps] * (joints - 1))), grid, self.value, encoding)


@dataclass(frozen=True, slots=True)
class BendLimits:
    """Per-joint bend limits on ``grid``: ``steps[i−1]`` is ``L_i`` for ``j_i`` (None: free).

    ``preset`` names where they came from (a :class:`LimitPreset` value, or ``custom``);
    ``encoding`` names how a formulation writes them in PDDL (None: its frame's default;
    the names are :mod:`artiplan.formulations.limits`'s).
    """

    steps: tuple[int | None, ...]
    grid: Grid
    preset: str = "custom"
    encoding: str | None = None

    def __post_init__(self) -> None:
        if not self.steps:
            raise InputError("joint limits need at least one joint")
        if self.steps[0] is not None:
            raise InputError("j1 places the object on the table and has no bend limit")
        for i, limit in enumerate(self.steps[1:], start=2):
            if limit is None:
                continue
            if isinstance(limit, bool) or not isinstance(limit, int) or limit < 0:
                raise InputError(f"bend limit of j{i} must be a whole number of steps ≥ 0")

    @property
    def joints(self) -> int:
        """Number of joints the limits are for."""
        return len(self.steps)

    def limit(self, joint: int) -> int | None:
        """``L_joint`` in steps, or None when the joint is free (or its range is the circle)."""
        limit = self.steps[joint - 1]
        if limit is None or 2 * limit + 1 >= self.grid.size:  # the range is the whole circle
            return None
        return limit

    def allows(self, joint: int, bend: int) -> bool:
        """Whether relative angle ``bend`` (a grid index) is within ``joint``'s range."""
        limit = self.limit(joint)
        return limit is None or abs(signed_steps(bend, self.grid)) <= limit

    def degrees(self) -> tuple[int | None, ...]:
        """Every joint's range in degrees either side of straight (None: free)."""
        return tuple(None if s is None else s * self.grid.step for s in self.steps)

    def violation(self, configuration: Configuration) -> str | None:
        """Why ``configuration`` leaves the limits (the first joint that does), or None."""
        if configuration.joints != self.joints:
            return (f"the limits are for {self.joints} joints, the configuration has "
                    f"{configuration.joints}")
        for joint, bend in enumerate(configuration.relative, start=1):
            if not self.allows(joint, bend):
                degrees = signed_steps(bend, self.grid) * self.grid.step
                limit = (self.steps[joint - 1] or 0) * self.grid.step  # free joints allow all
                return f"j{joint} bends {degrees:+d}°, outside its ±{limit}° limit"
        return None
