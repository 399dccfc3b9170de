"""The repositioning primitive: the whole object slid back toward the arms' shared workspace.

When no remaining rotation can go because an arm pair does not reach its grasp points or
the object would leave the table, the loop first tries a *slide* (docs/tutorials/robot-loop.md):
two arms take two links, the wider apart the better (the links between them then keep
their angles, the ends trail by little), and move together in a straight line that brings
the chain's centre toward the point of the table both arms reach best. The knowledge base
then re-perceives: the belief is the same bins, only further in; a slide that bent a joint
out of its bin makes the loop replan. A backend that can slide says so by implementing
:class:`Repositioning`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from artiplan.model import ArticulatedObject
from artiplan.plan import PlanStep
from artiplan.robot.backend import Execution
from artiplan.robot.geometry import off_table
from artiplan.robot.scene import Point, Pose

#: The name a slide carries where a plan step's would be (trace, events).
SLIDE = "slide-object"

SLIDE_MAX_M = 0.3  # the longest slide: the hands stay in reach along it
SLIDE_MIN_M = 0.03  # closer than this to the centre, a slide gains nothing


@dataclass(frozen=True, slots=True)
class Slide:
    """Arms ``arms[0]`` and ``arms[1]`` take links ``links[0]`` and ``links[1]`` at their
    middles and move the object by ``shift`` (metres on the table)."""

    links: tuple[int, int]
    arms: tuple[str, str]
    shift: Point

    @property
    def step(self) -> PlanStep:
        """The slide as the trace names it, beside the plan's steps."""
        (a, b), (dx, dy) = self.links, self.shift
        return PlanStep(SLIDE, (f"l{a}", f"l{b}", f"{dx:+.3f}", f"{dy:+.3f}"))


@runtime_checkable
class Repositioning(Protocol):
    """A backend that can slide the whole object (the physics backend)."""

    def slide(
        self, estimate: Pose, available: Sequence[str], action_number: int
    ) -> tuple[Slide, Execution] | None:
        """Slide the object, on its ``estimate``, toward the shared workspace with two of
        the ``available`` arms; ``None``, and nothing moves, when no slide helps or none
        can be made."""
        ...


def slide_shift(
    obj: ArticulatedObject,
    estimate: Pose,
    centre: Point,
    table: Point | None,
    limit: float = SLIDE_MAX_M,
) -> Point | None:
    """How far to move the object so that its centre (the mean of its links' middles)
    comes toward ``centre``, at most ``limit``; ``None`` when it is already within
    :data:`SLIDE_MIN_M` or the slid chain would not lie on the ``table`` (half-sizes)."""
    middles = estimate.midpoints(obj)
    cx = sum(p[0] for p in middles) / len(middles)
    cy = sum(p[1] for p in middles) / len(middles)
    dx, dy = centre[0] - cx, centre[1] - cy
    distance = math.hypot(dx, dy)
    if distance < SLIDE_MIN_M:
        return None
    scale = min(1.0, limit / distance)
    shift = (dx * scale, dy * scale)
    slid = Pose((estimate.base[0] + shift[0], estimate.base[1] + shift[1]), estimate.orientations)
    if table is not None and off_table(obj, slid, table) is not None:
        return None
    return shift


def slide_grips(
    obj: ArticulatedObject, estimate: Pose, available: Sequence[str]
) -> list[tuple[tuple[int, int], tuple[str, str]]]:
    """The links and arms to try for a slide, best first: the links farthest apart along
    the chain first, each pair with its arms uncrossed first (the left arm on the link
    with the smaller x)."""
    if len(available) < 2:
        return []
    middles = estimate.midpoints(obj)

    def order(grip: tuple[tuple[int, int], tuple[str, str]]) -> tuple[int, bool]:
        (a, b), (first, _) = grip
        return a - b, (middles[a - 1][0] < middles[b - 1][0]) != (first == "left")

    links = itertools.combinations(range(1, obj.joints + 1), 2)
    arms = list(itertools.permutations(available, 2))
    return sorted(((pair, pick) for pair in links for pick in arms), key=order)
