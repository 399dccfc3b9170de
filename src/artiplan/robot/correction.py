"""Success by measured angles, and the correction primitive (README "Robot loop").

The planner sees the grid: a link a few degrees short of its goal, inside the goal's bin,
is at the goal for it. The loop judges the goal by the measured orientations instead:
every link within ``tolerance_deg`` of its goal orientation. When the belief is at the
goal but a link is not within the tolerance, a *correction* turns the first such link's
joint by the measured residual (the downstream side, the upstream link held): the
lower-level control the paper leaves to roboticians. It is dispatched like a plan step
(reach, self-contact and table checks on the estimate) but has no PDDL effect: the belief
stays the goal's bin.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.model import Configuration, Side
from artiplan.plan import PlanStep
from artiplan.robot.dispatch import Dispatch, Dispatcher, Manipulation, Primitive, primitives
from artiplan.robot.geometry import sweep_contact, sweep_off_table
from artiplan.robot.scene import Pose, angle_error

#: The name a correction carries where a plan step's would be (trace, events).
CORRECT = "correct-angle"


@dataclass(frozen=True, slots=True)
class Tolerance:
    """Each link's orientation must be within ``degrees`` of its goal."""

    degrees: float = 10.0

    def residuals(self, orientations: Sequence[float], goal: Configuration) -> tuple[float, ...]:
        """Signed residual of every link (measured − goal, degrees in (−180, 180])."""
        return tuple(
            (theta - target + 180.0) % 360.0 - 180.0
            for theta, target in zip(orientations, goal.degrees(), strict=True)
        )

    def met(self, orientations: Sequence[float], goal: Configuration) -> bool:
        """Whether every link is within the tolerance of its goal orientation."""
        return all(
            angle_error(theta, target) <= self.degrees
            for theta, target in zip(orientations, goal.degrees(), strict=True)
        )

    def residuals_to(self, orientations: Sequence[float], target: Sequence[float]
                     ) -> tuple[float, ...]:
        """Signed residual of every link against ``target`` orientations (degrees)."""
        return tuple(
            (theta - goal + 180.0) % 360.0 - 180.0
            for theta, goal in zip(orientations, target, strict=True)
        )


def correction(
    dispatcher: Dispatcher,
    estimate: Pose,
    goal: Configuration,
    tolerance: Tolerance,
    available: Sequence[str],
    *,
    target: Sequence[float] | None = None,
) -> Dispatch | None:
    """The correction of the first link outside the tolerance, or ``None`` when every
    link is within it or no arm pair can make it (or it would touch or leave the table).
    The residuals are against ``goal``'s orientations, or ``target``'s when given (a
    shape goal's own, :class:`~artiplan.robot.backend.ShapeGoal`)."""
    obj = dispatcher.obj
    residuals = (
        tolerance.residuals(estimate.orientations, goal) if target is None
        else tolerance.residuals_to(estimate.orientations, target)
    )
    link = next((i for i, r in enumerate(residuals, start=1) if abs(r) > tolerance.degrees), None)
    if link is None:
        return None
    command = -residuals[link - 1]
    m = Manipulation(link, Side.DOWNSTREAM, 1 if command > 0 else -1, link, link - 1 or None)

    def motion(fraction: float) -> Pose:
        return estimate.turned(obj, link, Side.DOWNSTREAM, command * fraction)

    if sweep_contact(obj, motion, command) is not None:
        return None
    table = dispatcher.table
    if table is not None and sweep_off_table(obj, motion, command, table) is not None:
        return None
    arms = dispatcher.reach(m, estimate, available, command)
    if arms is None:
        return None
    sequence = [
        Primitive(p.kind, p.arm, p.link, p.joint, round(command, 2)) if p.joint else p
        for p in primitives(m, arms, 0)
    ]
    step = PlanStep(CORRECT, (f"l{link}", f"j{link}", f"{command:+.1f}"))
    return Dispatch(-1, step, m, arms, command, tuple(sequence))
