"""Joint limits of the conditional model with bend fluents: the state also says how far each
joint is bent, the limit is a precondition on that fluent, and the goal is stated in bends.

``(angle-joint a j_i)`` stays the absolute orientation of ``l_i``, moved by the ``affected``
cascade as before; ``(bend b j_i)`` adds the bend θ(l_i) − θ(l_{i−1}) of ``j2 … jn`` as a
signed number of steps (objects ``b0``, ``bp1`` = +1 step, ``bm1`` = −1 step, …; ``j1`` has
no bend and keeps ``b0``). A turn about ``j_i`` changes the bend at ``j_i`` alone, by one
step, so each operator has one more direct effect; ``(bend-step ?l j_i b1 b2)`` lists the
steps within the limit: turning ``?l`` about ``j_i`` by +δ relative to the other link takes
the bend from b1 to b2 (``l_i`` opens it, ``l_{i−1}`` closes it). As in the ``neighbour``
encoding, ``increase-angle`` asks it of ``?link1`` and ``decrease-angle`` of ``?link2``.

The goal is ``l1``'s orientation and every bend: the same states as the orientations of all
links, but a goal that heuristics read per joint. The orientations of ``l2 … ln`` make
each bend fix look far from the goal, since it turns a whole side of the chain; the bends
do not (docs/explanation/ropes.md, for the measured difference).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.limit_encoding import LimitEncoding, range_widths
from artiplan.formulations.terms import GroundAtom, Rotation, atom, signature
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.model.limits import BendLimits, signed_steps
from artiplan.pddl.syntax import Effect, Formula, Literal, Predicate, TypedName


def bend_name(steps: int) -> str:
    """``b0``, ``bp2`` (+2 steps), ``bm1`` (−1 step)."""
    return "b0" if steps == 0 else f"b{'p' if steps > 0 else 'm'}{abs(steps)}"


def bend_values(joint: int, limits: BendLimits) -> list[int]:
    """The bends (signed steps) joint ``joint`` may have: 0 for ``j1``, else its range."""
    grid, limit = limits.grid, limits.limit(joint)
    if joint == 1:
        return [0]
    if limit is None:
        return sorted({signed_steps(k, grid) for k in range(grid.size)})
    return list(range(-limit, limit + 1))


def _after(bend: int, change: int, joint: int, limits: BendLimits) -> int | None:
    """The bend after a change of ``change`` steps, or None if it leaves the limit."""
    if joint == 1:
        return 0
    grid = limits.grid
    if not limits.allows(joint, bend + change):
        return None
    return signed_steps(bend + change, grid) if limits.limit(joint) is None else bend + change


@dataclass(frozen=True, slots=True)
class BendFluents(LimitEncoding):
    """``(bend b j)`` fluents, ``bend-step`` within the limits, the goal in bends."""

    name = "bends"
    frame = AngleFrame.ABSOLUTE

    def comments(self) -> tuple[str, ...]:
        """What ``bend`` and ``bend-step`` mean."""
        return (
            "joint limits (bend fluents): (bend b j) is the bend of j = j_i, theta(l_i) -",
            "theta(l_{i-1}), in signed steps (bp1 = +1, bm1 = -1; j1 keeps b0). (bend-step",
            "l j b1 b2): turning l about j by +delta relative to the other link takes the",
            "bend from b1 to b2 within the limit; decrease-angle asks it of ?link2. The goal",
            "is l1's orientation and every bend.",
        )

    def types(self) -> tuple[TypedName, ...]:
        """``bend-value`` (not ``bend``: tarski, LAPKT's front end, refuses a type named as a
        predicate)."""
        return (TypedName("bend-value"),)

    def predicates(self) -> tuple[Predicate, ...]:
        """``bend`` and ``bend-step``."""
        return (
            signature("bend", ("?b", "bend-value"), ("?j", "joint")),
            signature("bend-step", ("?l", "link"), ("?j", "joint"), ("?b1", "bend-value"),
                      ("?b2", "bend-value")),
        )

    def parameters(self) -> tuple[TypedName, ...]:
        """``?b1 ?b2 - bend-value``: the bend of ``?joint`` before and after."""
        return (TypedName("?b1", "bend-value"), TypedName("?b2", "bend-value"))

    def guards(self, direction: int) -> tuple[Formula, ...]:
        """The current bend, and a step of it within the limit."""
        opener = "?link1" if direction == 1 else "?link2"
        return (atom("bend", "?b1", "?joint"), atom("bend-step", opener, "?joint", "?b1", "?b2"))

    def effects(self, direction: int) -> tuple[Effect, ...]:
        """The bend of ``?joint`` moves from ``?b1`` to ``?b2``."""
        return (Literal(atom("bend", "?b1", "?joint"), negated=True),
                Literal(atom("bend", "?b2", "?joint")))

    def objects(self, limits: BendLimits) -> tuple[TypedName, ...]:
        """One object per bend any joint may have."""
        values = sorted({b for j in range(1, limits.joints + 1) for b in bend_values(j, limits)})
        return tuple(TypedName(bend_name(b), "bend-value") for b in values)

    def fact_count(self, limits: BendLimits) -> int:
        """Two ``bend-step`` per bend of each joint, the bend objects and fluents."""
        widths = range_widths(limits)
        return 2 * sum(widths) + max(widths) + limits.joints

    def facts(self, obj: ArticulatedObject, limits: BendLimits) -> Iterator[GroundAtom]:
        """Every step of every bend that stays within the limit."""
        for joint in range(1, obj.joints + 1):
            for bend in bend_values(joint, limits):
                for link, change in ((joint, 1), (joint - 1, -1)):
                    after = _after(bend, change, joint, limits)
                    if after is not None:
                        yield ("bend-step", f"l{link}", f"j{joint}", bend_name(bend),
                               bend_name(after))

    def state(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """Every joint's bend (``b0`` for ``j1``)."""
        bends = _bends(configuration)
        return frozenset(("bend", bend_name(b), f"j{i}") for i, b in enumerate(bends, start=1))

    def goal(self, configuration: Configuration) -> frozenset[GroundAtom] | None:
        """``l1``'s orientation and the bends of ``j2 … jn``."""
        first = ("angle-joint", configuration.grid.angle_name(configuration.orientations[0]),
                 "j1")
        return frozenset({first, *(a for a in self.state(configuration) if a[2] != "j1")})

    def arguments(self, configuration: Configuration, rotation: Rotation) -> tuple[str, ...]:
        """The bend of the turned joint before and after the turn."""
        if rotation.joint == 1:
            return ("b0", "b0")
        bend = _bends(configuration)[rotation.joint - 1]
        change = rotation.direction if rotation.side is Side.DOWNSTREAM else -rotation.direction
        after = signed_steps(bend + change, configuration.grid)
        return (bend_name(bend), bend_name(after))


def _bends(configuration: Configuration) -> list[int]:
    grid: Grid = configuration.grid
    return [0, *(signed_steps(b, grid) for b in configuration.relative[1:])]
