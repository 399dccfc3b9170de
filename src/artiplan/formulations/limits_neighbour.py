"""Joint limits of the conditional model (absolute frame) as the paper's kind of PDDL: a
local precondition on the upstream neighbour's absolute angle and a static ``bend-ok``.

A turn about ``j_i`` changes the bend at ``j_i`` alone (a suffix turn moves ``l_i … l_n``, a
prefix turn ``l_1 … l_{i−1}``; the bend at ``j1`` is the object's placement, always free).
The bend is θ(l_i) − θ(l_{i−1}) = ``?a1`` minus the angle ``?aup`` of the upstream
neighbour ``?jup`` (``(upstream ?jup ?joint)``; the table ``l0`` is the pseudo-joint
``j0``, fixed at ``d0``). ``(bend-ok ?l j_i a b)`` says: with θ(l_i) = a and θ(l_{i−1}) = b,
turning ``?l`` about ``j_i`` by +δ relative to the other link keeps the bend in range
(``l_i`` opens it by one step, ``l_{i−1}`` closes it). ``increase-angle`` asks it of
``?link1``; ``decrease-angle`` of ``?link2``, because turning ``?link1`` by −δ changes the
bend exactly as turning ``?link2`` by +δ would.

``?jup ?aup`` are action parameters, not an ``exists``: LAPKT's front end returns wrong
plans for existential and disjunctive preconditions here.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.limit_encoding import LimitEncoding, range_widths
from artiplan.formulations.terms import GroundAtom, Rotation, atom, signature
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits
from artiplan.pddl.syntax import Formula, Predicate, TypedName

#: The table frame ``l0`` as the joint whose angle is its orientation.
TABLE_JOINT = "j0"


@dataclass(frozen=True, slots=True)
class NeighbourAngle(LimitEncoding):
    """The conditional model's local precondition on the upstream neighbour's angle."""

    name = "neighbour"
    frame = AngleFrame.ABSOLUTE

    def comments(self) -> tuple[str, ...]:
        """What ``upstream`` and ``bend-ok`` mean."""
        return (
            "joint limits: (upstream ?jup ?joint) names the joint whose angle is the",
            "orientation of the upstream link (j0: the table, at d0); (bend-ok l j a b):",
            "with l_i at a and l_{i-1} at b, turning l about j = j_i by +delta relative",
            "to the other link keeps the bend of j within its limit. decrease-angle asks",
            "it of ?link2: turning ?link1 by -delta bends j as turning ?link2 by +delta.",
        )

    def predicates(self) -> tuple[Predicate, ...]:
        """``upstream`` and ``bend-ok``."""
        return (
            signature("upstream", ("?j1", "joint"), ("?j2", "joint")),
            signature("bend-ok", ("?l", "link"), ("?j", "joint"), ("?a1", "angle"),
                       ("?a2", "angle")),
        )

    def parameters(self) -> tuple[TypedName, ...]:
        """``?jup - joint ?aup - angle``: the upstream neighbour and its angle."""
        return (TypedName("?jup", "joint"), TypedName("?aup", "angle"))

    def guards(self, direction: int) -> tuple[Formula, ...]:
        """The upstream neighbour's angle, and ``bend-ok`` of the link that opens the bend."""
        opener = "?link1" if direction == 1 else "?link2"
        return (
            atom("upstream", "?jup", "?joint"),
            atom("angle-joint", "?aup", "?jup"),
            atom("bend-ok", opener, "?joint", "?a1", "?aup"),
        )

    def objects(self, limits: BendLimits) -> tuple[TypedName, ...]:
        """The table's pseudo-joint."""
        return (TypedName(TABLE_JOINT, "joint"),)

    def fact_count(self, limits: BendLimits) -> int:
        """Per joint two links × upstream angles × bends of ``bend-ok``; the chain of
        ``upstream``; ``j0``."""
        size = limits.grid.size
        return 2 + limits.joints + sum(
            2 * (size if joint > 1 else 1) * width
            for joint, width in enumerate(range_widths(limits), start=1))

    def facts(self, obj: ArticulatedObject, limits: BendLimits) -> Iterator[GroundAtom]:
        """``j0`` at ``d0``, the upstream chain, and ``bend-ok`` for every bend in range."""
        grid = limits.grid
        yield ("angle-joint", grid.angle_name(0), TABLE_JOINT)
        for joint in range(1, obj.joints + 1):
            yield ("upstream", f"j{joint - 1}", f"j{joint}")
        for joint in range(1, obj.joints + 1):
            yield from _bend_facts(joint, limits, grid)

    def arguments(self, configuration: Configuration, rotation: Rotation) -> tuple[str, ...]:
        """``j_{i−1}`` and its current angle (``j0``, ``d0`` for ``j1``)."""
        grid, joint = configuration.grid, rotation.joint
        upstream = configuration.orientations[joint - 2] if joint > 1 else 0
        return (f"j{joint - 1}", grid.angle_name(upstream))

    def pseudo_joints(self) -> frozenset[str]:
        """``j0``."""
        return frozenset({TABLE_JOINT})


def _bend_facts(joint: int, limits: BendLimits, grid: Grid) -> Iterator[GroundAtom]:
    # l0 never moves (it is the table), so j1's upstream angle is always d0.
    upstream_angles = range(grid.size) if joint > 1 else range(1)
    for up in upstream_angles:
        for down in range(grid.size):
            bend = down - up
            if not limits.allows(joint, bend):
                continue
            pair = (grid.angle_name(down), grid.angle_name(up))
            if limits.allows(joint, bend + 1):
                yield ("bend-ok", f"l{joint}", f"j{joint}", *pair)
            if limits.allows(joint, bend - 1):
                yield ("bend-ok", f"l{joint - 1}", f"j{joint}", *pair)
