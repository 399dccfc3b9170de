"""The conditional formulation (paper, Fig. 5): ``(angle-joint a j_i)`` is the absolute
orientation of ``l_i``; ``?link1`` turns about ``?joint`` while ``?link2`` is held, and a
``forall``/``when`` effect moves every joint that ``(affected ?js ?link1 ?joint)`` lists.

``paper`` is Fig. 5 literally; ``exact`` is the smallest change under which every ground
operator moves exactly the links that physically move: the ``forall`` loses
``(not (= ?js ?joint))``, the direct effect on ``?joint`` goes, the problem lists the self
facts ``(affected j_i l_i j_i)``, and ``(not (= ?link1 l0))`` stops the table turning
(docs/explanation/models.md). ``decrease-angle`` mirrors ``increase-angle`` with
``(angle-before ?a2 ?a1)`` and ``?a4 ?a3``, as the paper says in words.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations.formulation import REQUIREMENTS, Formulation
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.kinds import Model, TaskSpec, Variant
from artiplan.formulations.terms import GroundAtom, Move, atom, signature
from artiplan.model import Side
from artiplan.pddl.syntax import (
    And,
    AndEffect,
    Constant,
    Effect,
    Equals,
    ForAllEffect,
    Formula,
    Literal,
    Not,
    Predicate,
    TypedName,
    Variable,
    When,
)
from artiplan.plan import PlanStep

_MEANING = (
    "conditional formulation (Fig. 5): (angle-joint ?a j_i) is the ABSOLUTE orientation",
    "of l_i. ?link1 turns about ?joint while ?link2 is held; (affected ?js ?link1 ?joint)",
    "lists the joints whose link orientation that rotation changes.",
)

_VARIANT = {
    Variant.PAPER: (
        "paper variant: Fig. 5 literally (turning the upstream side also changes ?joint,",
        "and the hidden link l0 may turn).",
    ),
    Variant.EXACT: (
        "exact variant: no direct effect on ?joint, no (not (= ?js ?joint)) in the forall,",
        "self facts (affected j_i l_i j_i) in the problem, and l0 never turns.",
    ),
}


def affected_facts(
    links: Sequence[str], joints: Sequence[str], variant: Variant
) -> set[GroundAtom]:
    """The ``affected`` facts of a chain named ``links[0]`` (hidden) … and ``joints``."""
    return set(_affected(links, joints, variant))


def _affected(links: Sequence[str], joints: Sequence[str], variant: Variant) -> list[GroundAtom]:
    # Turning l_i about j_i affects every joint downstream of j_i; turning l_{i-1} about j_i
    # every joint upstream of it; the exact variant also lists j_i itself for l_i.
    n = len(joints)
    facts: list[GroundAtom] = []
    for i in range(1, n + 1):
        if variant is Variant.EXACT:
            facts.append(("affected", joints[i - 1], links[i], joints[i - 1]))
        facts.extend(
            ("affected", joints[k - 1], links[i], joints[i - 1]) for k in range(i + 1, n + 1)
        )
        if i >= 2:
            facts.extend(
                ("affected", joints[k - 1], links[i - 1], joints[i - 1]) for k in range(1, i)
            )
    return facts


@dataclass(frozen=True, slots=True)
class ConditionalFormulation(Formulation):
    """Absolute link orientations; one operator moves a whole side of a joint."""

    model = Model.CONDITIONAL
    frame = AngleFrame.ABSOLUTE
    requirements = REQUIREMENTS | {":conditional-effects"}

    @property
    def exact(self) -> bool:
        """Whether this is the exact variant."""
        return self.variant is Variant.EXACT

    def comments(self) -> tuple[str, ...]:
        """What the model and the variant mean."""
        return (*_MEANING, *_VARIANT[self.variant])

    def constants(self) -> tuple[TypedName, ...]:
        """``l0`` is a constant of the exact domain, which forbids turning it."""
        return (TypedName("l0", "link"),) if self.exact else ()

    def extra_predicates(self) -> tuple[Predicate, ...]:
        """``(affected ?j1 ?l ?j2)``."""
        return (signature("affected", ("?j1", "joint"), ("?l", "link"), ("?j2", "joint")),)

    def guards(self) -> tuple[Formula, ...]:
        """The exact variant never turns ``l0``."""
        return (Not(Equals(Variable("?link1"), Constant("l0"))),) if self.exact else ()

    def effect(self, direction: int) -> Effect:
        """The cascade over ``affected`` (and, in the paper variant, ``?joint`` directly)."""
        before = ("?a3", "?a4") if direction == 1 else ("?a4", "?a3")
        condition: list[Formula] = [atom("affected", "?js", "?link1", "?joint")]
        if not self.exact:
            condition.append(Not(Equals(Variable("?js"), Variable("?joint"))))
        condition += [atom("angle-joint", "?a3", "?js"), atom("angle-before", *before)]
        moved = AndEffect(
            (
                Literal(atom("angle-joint", "?a3", "?js"), negated=True),
                Literal(atom("angle-joint", "?a4", "?js")),
            )
        )
        variables = (
            TypedName("?js", "joint"),
            TypedName("?a3", "angle"),
            TypedName("?a4", "angle"),
        )
        cascade = ForAllEffect(variables, When(And(tuple(condition)), moved))
        direct = () if self.exact else self.direct_effect()
        return AndEffect((*direct, cascade))

    def extra_static_atoms(self, spec: TaskSpec) -> list[GroundAtom]:
        """The ``affected`` facts, in a fixed order."""
        return _affected(spec.obj.link_names(), spec.obj.joint_names(), self.variant)

    def extra_static_count(self, joints: int) -> int:
        """n² ``affected`` facts (exact: n per joint; paper: n − 1 per joint)."""
        return joints * joints

    def turning_side(self, step: PlanStep, turning: int, joint: int) -> Side:
        """``?link1`` turns: downstream if it is ``l_i``, upstream if ``l_{i−1}`` (not ``l0``)."""
        if turning == joint:
            return Side.DOWNSTREAM
        if joint == 1:
            raise InputError(f"{step}: the hidden reference link l0 cannot be turned")
        return Side.UPSTREAM

    def moves(self, joints: int) -> tuple[Move, ...]:
        """Downstream turns shift suffixes; upstream turns shift prefixes
        (docs/explanation/models.md, "Why optimal plan lengths agree")."""
        n = joints
        downstream = [Move(i, n, i, i - 1, i) for i in range(1, n + 1)]
        if self.exact:  # turning l_{i-1} about j_i moves l_1 … l_{i-1}
            upstream = [Move(1, i - 1, i - 1, i, i) for i in range(2, n + 1)]
        else:  # … and the direct effect moves l_i too; l0 may turn about j1
            upstream = [Move(1, i, i - 1, i, i) for i in range(1, n + 1)]
        return (*downstream, *upstream)
