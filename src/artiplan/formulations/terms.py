"""The small terms every planar formulation shares (docs/explanation/models.md): ground atoms,
schema atoms and declarations, link and joint names, and what a ground step means physically
(:class:`Rotation`) and as a shift of the state vector (:class:`Move`)."""

from __future__ import annotations

from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Side
from artiplan.pddl.syntax import Atom, Constant, Predicate, Term, TypedName, Variable
from artiplan.plan import PlanStep

#: A ground atom ``("predicate", "arg1", …)``, lower-case: the validator's state shape.
GroundAtom = tuple[str, ...]


def atom(predicate: str, *args: str) -> Atom:
    """An atom of a schema: names starting with ``?`` are variables, others constants."""
    terms: list[Term] = [Variable(a) if a.startswith("?") else Constant(a) for a in args]
    return Atom(predicate, tuple(terms))


def signature(name: str, *parameters: tuple[str, str]) -> Predicate:
    """A predicate declaration from ``(parameter, type)`` pairs."""
    return Predicate(name, tuple(TypedName(p, t) for p, t in parameters))


def index_of(name: str, prefix: str, what: str) -> int:
    """``3`` for ``l3`` (prefix ``l``); anything else is an :class:`InputError`."""
    if len(name) < 2 or name[0] != prefix or not name[1:].isdigit():
        raise InputError(f"{name!r} is not a {what} name ({prefix}0, {prefix}1, …)")
    return int(name[1:])


def joint_links(obj: ArticulatedObject, step: PlanStep) -> tuple[int, int, int]:
    """``(joint, link1, link2)`` of a step whose arguments start ``?link1 ?link2 ?joint``;
    the two links must be the two of that joint of ``obj``, else an :class:`InputError`."""
    link1, link2, joint_name = step.args[:3]
    joint = index_of(joint_name, "j", "joint")
    first, second = index_of(link1, "l", "link"), index_of(link2, "l", "link")
    if not 1 <= joint <= obj.joints or {first, second} != {joint - 1, joint}:
        raise InputError(f"{step}: {link1} and {link2} are not the links of {joint_name}")
    return joint, first, second


@dataclass(frozen=True, slots=True)
class Rotation:
    """One manipulation: turn ``side`` of joint ``joint`` by ``direction`` × δ (±1).

    The dispatch rule follows from it: the gripper turns :attr:`turned` and the other holds
    :attr:`held` (``None``: ``l0``, which the table keeps still).
    """

    joint: int
    side: Side
    direction: int

    @property
    def turned(self) -> int:
        """The link the turning gripper grasps: the turning side's link at the joint."""
        return self.joint if self.side is Side.DOWNSTREAM else self.joint - 1

    @property
    def held(self) -> int | None:
        """The link kept still: the other link at the joint (``None`` for ``l0``)."""
        if self.side is Side.DOWNSTREAM:
            return self.joint - 1 or None
        return self.joint


@dataclass(frozen=True, slots=True)
class Move:
    """A ground operator as a shift: turning ``turning`` about ``joint`` while ``held`` is held
    adds ±1 to the state values ``first … last`` (1-based; links are 0 … n)."""

    first: int
    last: int
    turning: int
    held: int
    joint: int
