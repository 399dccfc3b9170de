"""Joint limits of the conditional model with derived orientations: the state holds bends,
and each link's absolute orientation is a derived predicate, so no effect cascades.

The ``affected`` cascade gives each ground turn one conditional effect per downstream
joint and angle, of order j*² · 360/δ in all, which is what stops FD's translator on ropes
(docs/explanation/ropes.md). Here the state is ``l1``'s orientation ``(placement a)`` and the bend
of every joint, ``(bend b j_i)`` as in the ``bends`` encoding (``j1`` keeps ``b0``); a turn
about ``j_i`` changes the bend at ``j_i`` by one step (``bend-step``, within the limit) and,
if it moves ``l1`` (a turn of ``l1`` about ``j1`` or of ``l_{i−1}`` about ``j_i``, listed by
``moves-first``), the placement by ±δ. ``(angle-joint a j_i)``, the absolute orientation of
``l_i``, is derived: ``l1``'s is the placement, and ``l_i``'s is ``l_{i−1}``'s plus the bend
at ``j_i`` through the static table ``bend-sum``. The goal is stated on ``angle-joint``
exactly as in the conditional model, and the grounded size is linear in j*.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.formulations.limit_encoding import range_widths
from artiplan.formulations.limits_bends import BendFluents, bend_name, bend_values
from artiplan.formulations.terms import GroundAtom, atom, signature
from artiplan.model import ArticulatedObject, Configuration
from artiplan.model.limits import BendLimits
from artiplan.pddl.syntax import (
    And,
    AndEffect,
    DerivedPredicate,
    Effect,
    Exists,
    ForAllEffect,
    Literal,
    Predicate,
    TypedName,
    When,
)


@dataclass(frozen=True, slots=True)
class DerivedAngles(BendFluents):
    """Bends and ``l1``'s placement as fluents; ``angle-joint`` derived from them."""

    name = "derived"

    def comments(self) -> tuple[str, ...]:
        """What ``placement``, ``bend``, ``bend-step`` and the derived ``angle-joint`` mean."""
        return (
            "joint limits (derived orientations), replacing the affected cascade above:",
            "no forall over joints, no affected facts. The state is (placement a), l1's",
            "orientation, and (bend b j), the bend of j = j_i, theta(l_i) - theta(l_{i-1}),",
            "in signed steps (bp1 = +1, bm1 = -1; j1 keeps b0). (bend-step l j b1 b2):",
            "turning l about j by +delta relative to the other link takes the bend from b1",
            "to b2 within the limit; decrease-angle asks it of ?link2. (moves-first l j):",
            "turning l about j moves l1, so the placement turns too. (angle-joint a j_i), the",
            "ABSOLUTE orientation of l_i, is derived: l1's is the placement, l_i's is",
            "l_{i-1}'s plus the bend of j_i (bend-sum). The goal is every orientation.",
        )

    def predicates(self) -> tuple[Predicate, ...]:
        """``bend`` and ``bend-step`` (as ``bends``), the placement and the static tables."""
        return (
            *BendFluents.predicates(self),
            signature("placement", ("?a", "angle")),
            signature("moves-first", ("?l", "link"), ("?j", "joint")),
            signature("first-joint", ("?j", "joint")),
            signature("upstream", ("?j1", "joint"), ("?j2", "joint")),
            signature("bend-sum", ("?a1", "angle"), ("?b", "bend-value"), ("?a2", "angle")),
        )

    def effects(self, direction: int) -> tuple[Effect, ...]:
        """The bend of ``?joint`` steps; the placement turns if ``?link1``'s side holds l1."""
        before = ("?p1", "?p2") if direction == 1 else ("?p2", "?p1")
        condition = And((atom("moves-first", "?link1", "?joint"), atom("placement", "?p1"),
                         atom("angle-before", *before)))
        turned = AndEffect((Literal(atom("placement", "?p1"), negated=True),
                            Literal(atom("placement", "?p2"))))
        variables = (TypedName("?p1", "angle"), TypedName("?p2", "angle"))
        return (*BendFluents.effects(self, direction),
                ForAllEffect(variables, When(condition, turned)))

    def derived(self) -> tuple[DerivedPredicate, ...]:
        """``(angle-joint ?a ?j)``: the placement for ``j1``, else upstream plus bend."""
        head = (TypedName("?a", "angle"), TypedName("?j", "joint"))
        first = And((atom("first-joint", "?j"), atom("placement", "?a")))
        chained = Exists(
            (TypedName("?ju", "joint"), TypedName("?au", "angle"), TypedName("?b", "bend-value")),
            And((atom("upstream", "?ju", "?j"), atom("angle-joint", "?au", "?ju"),
                 atom("bend", "?b", "?j"), atom("bend-sum", "?au", "?b", "?a"))),
        )
        return (DerivedPredicate("angle-joint", head, first),
                DerivedPredicate("angle-joint", head, chained))

    def fact_count(self, limits: BendLimits) -> int:
        """``bends``' count, ``bend-sum`` per angle and bend value, the chain tables, the
        placement."""
        # j1 has the one bend b0 however free its placement is.
        bends = max(range_widths(limits)[1:], default=1)
        return (BendFluents.fact_count(self, limits) + limits.grid.size * bends
                + 3 * limits.joints + 1)

    def facts(self, obj: ArticulatedObject, limits: BendLimits) -> Iterator[GroundAtom]:
        """``bend-step`` (as ``bends``), the chain, which turns move l1, and ``bend-sum``."""
        yield from BendFluents.facts(self, obj, limits)
        grid = limits.grid
        yield ("first-joint", "j1")
        yield ("moves-first", "l1", "j1")
        for joint in range(2, obj.joints + 1):
            yield ("upstream", f"j{joint - 1}", f"j{joint}")
            yield ("moves-first", f"l{joint - 1}", f"j{joint}")
        values = sorted({b for j in range(1, obj.joints + 1) for b in bend_values(j, limits)})
        for angle in range(grid.size):
            for bend in values:
                yield ("bend-sum", grid.angle_name(angle), bend_name(bend),
                       grid.angle_name(angle + bend))

    def state(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """Every joint's bend and ``l1``'s placement."""
        grid = configuration.grid
        placement = ("placement", grid.angle_name(configuration.orientations[0]))
        return BendFluents.state(self, configuration) | {placement}

    def goal(self, configuration: Configuration) -> frozenset[GroundAtom] | None:
        """None: the goal is every (derived) orientation, as in the conditional model."""
        return None


@dataclass(frozen=True, slots=True)
class DerivedAnglesBendGoal(DerivedAngles):
    """:class:`DerivedAngles` with the goal of ``bends``: ``l1``'s orientation and every bend
    (the same states, but a goal heuristics read per joint; docs/explanation/ropes.md)."""

    name = "derived-bends"

    def comments(self) -> tuple[str, ...]:
        """:class:`DerivedAngles`' lines, the goal in bends."""
        return (*DerivedAngles.comments(self)[:-1],
                "l_{i-1}'s plus the bend of j_i (bend-sum). The goal is l1's orientation and",
                "every bend.")

    def goal(self, configuration: Configuration) -> frozenset[GroundAtom] | None:
        """``l1``'s (derived) orientation and the bends of ``j2 … jn``, as ``bends``."""
        bends = BendFluents.state(self, configuration)  # without the placement
        first = ("angle-joint", configuration.grid.angle_name(configuration.orientations[0]),
                 "j1")
        return frozenset({first, *(a for a in bends if a[2] != "j1")})
