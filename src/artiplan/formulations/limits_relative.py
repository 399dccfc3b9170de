"""Joint limits of the basic model (relative frame): a static range on each joint's angle.

``(angle-joint a j_i)`` *is* the bend of ``j_i``, so ``(within-limit ?joint ?a2)`` — the
angles each joint may take — is the whole encoding (docs/explanation/joint-limits.md).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.limit_encoding import LimitEncoding, range_widths
from artiplan.formulations.terms import GroundAtom, atom, signature
from artiplan.model import ArticulatedObject
from artiplan.model.limits import BendLimits
from artiplan.pddl.syntax import Formula, Predicate


@dataclass(frozen=True, slots=True)
class WithinLimit(LimitEncoding):
    """``(within-limit j a)``: the angles a joint may move to."""

    name = "within-limit"
    frame = AngleFrame.RELATIVE

    def comments(self) -> tuple[str, ...]:
        """What ``within-limit`` means."""
        return ("joint limits: (within-limit j a) lists the angles a joint j may take;",
                "an operator moves ?joint only to one of them.")

    def predicates(self) -> tuple[Predicate, ...]:
        """``(within-limit ?joint ?angle)``."""
        return (signature("within-limit", ("?joint", "joint"), ("?angle", "angle")),)

    def guards(self, direction: int) -> tuple[Formula, ...]:
        """The new angle is within range."""
        return (atom("within-limit", "?joint", "?a2"),)

    def fact_count(self, limits: BendLimits) -> int:
        """One ``within-limit`` per allowed angle of each joint."""
        return sum(range_widths(limits))

    def facts(self, obj: ArticulatedObject, limits: BendLimits) -> Iterator[GroundAtom]:
        """Every allowed angle of every joint (all of them for a free joint)."""
        grid = limits.grid
        for joint in range(1, obj.joints + 1):
            for angle in range(grid.size):
                if limits.allows(joint, angle):
                    yield ("within-limit", f"j{joint}", grid.angle_name(angle))
