"""Success by measured angles, and the correction primitive (docs/tutorials/robot-loop.md).

The planner sees the grid: a link a few degrees short of its goal, inside the goal's bin,
is at the goal for it. The loop judges the goal by the measured orientations instead:
every link within ``tolerance_deg`` of its goal orientation. When the belief is at the
goal but a link is not within the tolerance, a *correction* turns that link by its
measured residual, about its upstream joint (the links after it turning too, the one
before held) or its downstream joint (the links before it turning, the one after held),
whichever leaves the smaller residuals and can be made: the lower-level control the paper
leaves to roboticians. It is dispatched like a plan step (reach, self-contact and table
checks on the estimate) but has no PDDL effect: the belief stays the goal's bin.

The loop aims inside the tolerance (:meth:`Tolerance.aim`): a link measured 9.8° off a
10° tolerance may truly be 10.1° off, since the perception errs by a few tenths, so it is
corrected too while a correction can be made. A correction about a joint farther out
moves links that were fine; it is made only when it leaves every residual smaller than
the largest one now, and never to undo the correction just made (turning ``l5`` about
``j5`` pushes ``l6`` and ``l7`` out; turning them back about ``j5`` pushes ``l5`` out
again: the oscillation that loses its corrections).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.model import Configuration, Side, angle_difference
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

    def aim(self, margin: float) -> Tolerance:
        """The tolerance the loop aims at: ``margin`` degrees inside this one (never below
        zero), so that the perception's error does not decide the run at the edge."""
        return Tolerance(max(self.degrees - margin, 0.0))

    def worst(self, residuals: Sequence[float]) -> float:
        """The largest absolute residual (degrees)."""
        return max((abs(r) for r in residuals), default=0.0)

    def residuals(self, orientations: Sequence[float], goal: Configuration) -> tuple[float, ...]:
        """Signed residual of every link (measured − goal, degrees in [−180, 180))."""
        return tuple(
            angle_difference(theta, target)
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
            angle_difference(theta, goal)
            for theta, goal in zip(orientations, target, strict=True)
        )


def at_shape(
    configuration: Configuration,
    orientations: Sequence[float],
    target: Sequence[float],
    goal: Configuration,
    tolerance: Tolerance,
) -> Configuration:
    """``configuration`` with every link whose measured orientation is within the
    tolerance of a shape goal's own ``target`` believed at its ``goal`` bin: the shape is
    the goal and the bins only guide the plan, so a link laid on its target but across
    its bin's edge (the S's l3: 68° against the bin of 75°) is not turned again and
    again by the few degrees a rope does not follow."""
    values = tuple(
        want if angle_error(theta, aim) <= tolerance.degrees else have
        for theta, aim, have, want in zip(
            orientations, target, configuration.orientations, goal.orientations, strict=True
        )
    )
    return Configuration(values, configuration.grid)


#: Corrections tried before giving up (each is a reach check: in physics, motion plans).
CORRECTION_TRIES = 4


def correction(
    dispatcher: Dispatcher,
    estimate: Pose,
    goal: Configuration,
    tolerance: Tolerance,
    available: Sequence[str],
    *,
    target: Sequence[float] | None = None,
    far: bool = True,
    last: Manipulation | None = None,
) -> Dispatch | None:
    """A correction of a link outside the tolerance, or ``None`` when every link is within
    it or none of the candidates can be made (no arm pair, or it would touch or leave the
    table). A link's residual is turned away about one of its own joints first: downstream
    (the link and those after it turn about its upstream joint, the link before held) or
    upstream (the link and those before it turn about its downstream joint, the link after
    held); when neither can be made and ``far`` is set, about a joint farther out that
    moves it too (the whole chain about ``j1``, say, which no hand holds), if that leaves
    every residual below the largest one now and does not undo ``last`` (the correction
    just made). Each time the candidates go in the order of the largest residual they
    leave, the smallest first. The residuals are against ``goal``'s orientations, or
    ``target``'s when given (a shape goal's own, :class:`~artiplan.robot.backend.ShapeGoal`)."""
    residuals = (
        tolerance.residuals(estimate.orientations, goal) if target is None
        else tolerance.residuals_to(estimate.orientations, target)
    )
    worst = tolerance.worst(residuals)
    for near in (True, False) if far else (True,):
        candidates = _candidates(residuals, tolerance, near)
        if not near:
            candidates = [
                (m, command, left) for m, command, left in candidates
                if left < worst and not _undoes(m, last)
            ]
        for m, command, _ in candidates[:CORRECTION_TRIES]:
            chosen = _checked(dispatcher, estimate, m, command, available)
            if chosen is not None:
                return chosen
    return None


def _undoes(m: Manipulation, last: Manipulation | None) -> bool:
    """Whether ``m`` turns back what ``last`` turned (same joint and side, other way)."""
    return (
        last is not None and m.joint == last.joint and m.side is last.side
        and m.direction != last.direction
    )


def _candidates(
    residuals: Sequence[float], tolerance: Tolerance, near: bool = True
) -> list[tuple[Manipulation, float, float]]:
    """The corrections of each link outside the tolerance about its own joints (``near``)
    or about the joints beyond them, with their commands and the largest residual each
    leaves (degrees), best first (that residual, then the link's place in the chain)."""
    n = len(residuals)
    ranked: list[tuple[float, int, Manipulation, float]] = []
    for link, r in enumerate(residuals, start=1):
        if abs(r) <= tolerance.degrees:
            continue
        command, sign = -r, 1 if r < 0 else -1
        downs = [link] if near else list(range(1, link))
        ups = ([link + 1] if link < n else []) if near else list(range(link + 2, n + 1))
        for joint in downs:  # l_joint … l_n turn, l_{joint-1} held (j1: the table holds)
            m = Manipulation(joint, Side.DOWNSTREAM, sign, joint, joint - 1 or None)
            left = [abs(x - r) if i >= joint else abs(x) for i, x in enumerate(residuals, 1)]
            ranked.append((max(left), link, m, command))
        for joint in ups:  # l_1 … l_{joint-1} turn, l_joint held
            m = Manipulation(joint, Side.UPSTREAM, sign, joint - 1, joint)
            left = [abs(x - r) if i < joint else abs(x) for i, x in enumerate(residuals, 1)]
            ranked.append((max(left), link, m, command))
    ranked.sort(key=lambda c: (c[0], c[1]))
    return [(m, command, left) for left, _, m, command in ranked]


def _checked(
    dispatcher: Dispatcher,
    estimate: Pose,
    m: Manipulation,
    command: float,
    available: Sequence[str],
) -> Dispatch | None:
    """The correction ``m`` by ``command`` as a dispatch, or ``None`` if its sweep touches
    the chain or leaves the table, or no arm pair can make it."""
    obj = dispatcher.obj

    def motion(fraction: float) -> Pose:
        return estimate.turned(obj, m.joint, m.side, command * fraction)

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
    step = PlanStep(CORRECT, (f"l{m.turned}", f"j{m.joint}", f"{command:+.1f}"))
    return Dispatch(-1, step, m, arms, command, tuple(sequence))
