"""Recognising the two operators of an articulated-object domain, whoever wrote it.

An operator matches if, up to names, parameter order and conjunct order, its precondition
is ``(connected ?j ?l1) (connected ?j ?l2) (angle-joint ?a1 ?j) (angle-before ?a1 ?a2)``
(or ``?a2 ?a1``), optionally with ``(not (= ?l1 ?l2))`` and ``(not (= ?l c))`` for
constants ``c``; and its effect is the direct change of ``?j`` (Fig. 3), a cascade
``(forall (?js ?a3 ?a4) (when (and (affected ?js ?l ?j) … ) …))`` (Fig. 5), or both.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.errors import NotArticulatedError
from artiplan.pddl.syntax import (
    Action,
    And,
    AndEffect,
    Atom,
    Constant,
    Effect,
    Equals,
    ForAllEffect,
    Formula,
    Literal,
    Not,
    Variable,
    When,
)


@dataclass(frozen=True, slots=True)
class OperatorShape:
    """Where each role sits among an operator's parameters, and what the operator does.

    ``turning``/``held``: the link that turns about ``joint`` and the one held (in the
    basic model they are interchangeable). ``current`` is ``?a1`` (the angle of
    ``joint``), ``following`` is ``?a2``, the successor of ``?a1`` on the cycle if
    ``following_is_next`` else its predecessor. ``direction`` is +1 (increase) or −1.
    ``direct``: the effect changes ``joint`` itself; ``cascade``: a forall over
    ``affected``, skipping ``joint`` if ``skips_joint``. ``forbidden`` lists constants the
    turning link may not be (e.g. ``l0``).
    """

    name: str
    arity: int
    turning: int
    held: int
    joint: int
    current: int
    following: int
    following_is_next: bool
    direction: int
    direct: bool
    cascade: bool
    skips_joint: bool
    forbidden: frozenset[str] = frozenset()
    forbidden_held: frozenset[str] = frozenset()

    def arguments(self, turning: str, held: str, joint: str, a1: str, a2: str) -> tuple[str, ...]:
        """The ground arguments in this operator's parameter order."""
        args = [""] * self.arity
        for index, value in (
            (self.turning, turning),
            (self.held, held),
            (self.joint, joint),
            (self.current, a1),
            (self.following, a2),
        ):
            args[index] = value
        return tuple(args)


def _reject(action: Action, why: str) -> NotArticulatedError:
    return NotArticulatedError(f"operator {action.name}: {why}", line=action.line or None)


def _conjuncts(formula: Formula) -> Iterator[Formula]:
    if isinstance(formula, And):
        for part in formula.parts:
            yield from _conjuncts(part)
    else:
        yield formula


def _effects(effect: Effect) -> Iterator[Effect]:
    if isinstance(effect, AndEffect):
        for part in effect.parts:
            yield from _effects(part)
    else:
        yield effect


def _var(term: object) -> str | None:
    return term.name if isinstance(term, Variable) else None


@dataclass
class _Pre:
    """The roles read off a precondition (mutable while reading)."""

    joint: str | None = None
    links: tuple[str, ...] = ()
    current: str | None = None
    following: str | None = None
    following_is_next: bool = True
    forbidden: dict[str, set[str]] | None = None


def _read_precondition(action: Action) -> _Pre:
    pre = _Pre(forbidden={})
    forbidden: dict[str, set[str]] = {}
    connected: list[tuple[str, str]] = []
    angles: list[tuple[str, str]] = []
    before: list[tuple[str, str]] = []
    distinct: list[tuple[str, str]] = []
    for part in _conjuncts(action.precondition):
        if isinstance(part, Atom) and all(_var(a) for a in part.args) and len(part.args) == 2:
            first, second = (_var(a) or "" for a in part.args)
            table = {"connected": connected, "angle-joint": angles, "angle-before": before}
            if part.predicate in table:
                table[part.predicate].append((first, second))
                continue
        if isinstance(part, Not) and isinstance(part.arg, Equals):
            left, right = part.arg.left, part.arg.right
            if isinstance(left, Variable) and isinstance(right, Variable):
                distinct.append((left.name, right.name))
                continue
            if isinstance(left, Constant) and isinstance(right, Variable):
                left, right = right, left
            if isinstance(left, Variable) and isinstance(right, Constant):
                forbidden.setdefault(left.name, set()).add(right.name)
                continue
        raise _reject(action, f"precondition part {_describe(part)} is not in the chain pattern")
    if len(connected) != 2 or connected[0][0] != connected[1][0]:
        raise _reject(action, "needs exactly two (connected ?joint ?link) on one joint")
    pre.joint = connected[0][0]
    pre.links = (connected[0][1], connected[1][1])
    if pre.links[0] == pre.links[1]:
        raise _reject(action, "its two connected links are the same parameter")
    if len(angles) != 1 or angles[0][1] != pre.joint or len(before) != 1:
        raise _reject(action, "needs one (angle-joint ?a1 ?joint) and one angle-before")
    pre.current = angles[0][0]
    if before[0][0] == pre.current:
        pre.following, pre.following_is_next = before[0][1], True
    elif before[0][1] == pre.current:
        pre.following, pre.following_is_next = before[0][0], False
    else:
        raise _reject(action, "its angle-before does not mention the joint's current angle")
    for pair in distinct:
        if set(pair) != set(pre.links):
            raise _reject(action, f"(not (= {pair[0]} {pair[1]})) is not in the chain pattern")
    for name in forbidden:
        if name not in pre.links:
            raise _reject(action, f"{name} is compared with a constant but is not a link")
    pre.forbidden = forbidden
    return pre


def _describe(part: object) -> str:
    if isinstance(part, Atom):
        return str(part)
    return type(part).__name__.lower()


def _angle_update(effect: Effect, old: str, new: str, joint: str) -> tuple[bool, bool]:
    """Whether ``effect`` is the delete of (angle-joint old joint) or the add of new."""
    if not isinstance(effect, Literal) or effect.atom.predicate != "angle-joint":
        return False, False
    args = tuple(_var(a) for a in effect.atom.args)
    return (effect.negated and args == (old, joint)), (not effect.negated and args == (new, joint))


@dataclass(frozen=True, slots=True)
class _Cascade:
    turning: str
    direction: int
    skips_joint: bool


def _read_cascade(action: Action, effect: ForAllEffect, joint: str) -> _Cascade:
    variables = {v.name for v in effect.variables}
    body: Effect = effect.body
    while isinstance(body, ForAllEffect):  # nested foralls bind more variables
        variables |= {v.name for v in body.variables}
        body = body.body
    if not isinstance(body, When):
        raise _reject(action, "its forall effect is not a single when")
    affected: list[tuple[str, ...]] = []
    angle: list[tuple[str, str]] = []
    before: list[tuple[str, str]] = []
    distinct: list[set[str | None]] = []
    for part in _conjuncts(body.condition):
        args = tuple(_var(a) or "" for a in part.args) if isinstance(part, Atom) else ()
        if isinstance(part, Atom) and part.predicate == "affected" and len(args) == 3:
            affected.append(args)
        elif isinstance(part, Atom) and part.predicate == "angle-joint" and len(args) == 2:
            angle.append((args[0], args[1]))
        elif isinstance(part, Atom) and part.predicate == "angle-before" and len(args) == 2:
            before.append((args[0], args[1]))
        elif isinstance(part, Not) and isinstance(part.arg, Equals):
            distinct.append({_var(part.arg.left), _var(part.arg.right)})
        else:
            raise _reject(action, f"when-condition part {_describe(part)} is not in the pattern")
    if len(affected) != 1 or len(angle) != 1 or len(before) != 1:
        raise _reject(action, "its when needs one affected, one angle-joint, one angle-before")
    moved, turning, about = affected[0]
    if moved not in variables or about != joint:
        raise _reject(action, "its affected condition is not (affected ?js ?link ?joint)")
    old, of = angle[0]
    if of != moved or old not in variables:
        raise _reject(action, "its when reads the angle of something other than ?js")
    if before[0][0] == old:
        new, direction = before[0][1], 1
    elif before[0][1] == old:
        new, direction = before[0][0], -1
    else:
        raise _reject(action, "its when's angle-before does not start from ?js's angle")
    if any(pair != {moved, joint} for pair in distinct):
        raise _reject(action, "its when compares something other than ?js and ?joint")
    updates = [_angle_update(e, old, new, moved) for e in _effects(body.effect)]
    if sorted(updates) != [(False, True), (True, False)]:
        raise _reject(action, "its when must delete the old angle of ?js and add the new one")
    return _Cascade(turning, direction, bool(distinct))


def read_operator(action: Action) -> OperatorShape:
    """The roles and effect of ``action``, or :class:`NotArticulatedError` saying why not."""
    pre = _read_precondition(action)
    joint, current, following = pre.joint or "", pre.current or "", pre.following or ""
    direct = [_angle_update(e, current, following, joint) for e in _effects(action.effect)]
    cascades = [e for e in _effects(action.effect) if isinstance(e, ForAllEffect)]
    others = [
        e
        for e, kind in zip(_effects(action.effect), direct, strict=True)
        if kind == (False, False) and not isinstance(e, ForAllEffect)
    ]
    if others:
        raise _reject(action, "an effect is neither the joint's angle update nor a forall")
    has_direct = bool([k for k in direct if k != (False, False)])
    if has_direct and sorted(k for k in direct if k != (False, False)) != [
        (False, True),
        (True, False),
    ]:
        raise _reject(action, "its direct effect must delete ?a1 and add ?a2 of ?joint")
    if len(cascades) > 1 or not (has_direct or cascades):
        raise _reject(action, "needs a direct angle update or one forall over affected")
    direction = 1 if pre.following_is_next else -1
    turning, held = pre.links
    skips = False
    if cascades:
        cascade = _read_cascade(action, cascades[0], joint)
        if cascade.turning not in pre.links:
            raise _reject(action, "its affected condition names no link parameter")
        if has_direct and cascade.direction != direction:
            raise _reject(action, "its direct and cascaded effects turn opposite ways")
        direction, skips = cascade.direction, cascade.skips_joint
        turning, held = cascade.turning, pre.links[1 - pre.links.index(cascade.turning)]
    names = [p.name for p in action.parameters]
    roles = [turning, held, joint, current, following]
    if sorted(names) != sorted(roles) or len(set(names)) != len(names):
        raise _reject(
            action, f"parameters {' '.join(names)} are not two links, a joint, two angles"
        )
    forbidden = pre.forbidden or {}
    return OperatorShape(
        name=action.name,
        arity=len(names),
        turning=names.index(turning),
        held=names.index(held),
        joint=names.index(joint),
        current=names.index(current),
        following=names.index(following),
        following_is_next=pre.following_is_next,
        direction=direction,
        direct=has_direct,
        cascade=bool(cascades),
        skips_joint=skips,
        forbidden=frozenset(forbidden.get(turning, ())),
        forbidden_held=frozenset(forbidden.get(held, ())),
    )
