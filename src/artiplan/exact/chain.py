"""Reading a PDDL task (or an instance) as an articulated chain: the exact solver's input.

The recognised :class:`Chain` names the links upstream first (``l0`` is the hidden
reference link), the joints ``j1 … jn``, the angle cycle in ``angle-before`` order, the
initial and goal angle indices (``None``: no goal for that joint), and the two operators.
Anything that is not such a chain raises :class:`NotArticulatedError` with the reason.
"""

from __future__ import annotations

import functools
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from artiplan.errors import NotArticulatedError, UnsolvableError
from artiplan.exact.operators import OperatorShape, read_operator
from artiplan.formulations import Model, Variant, formulation
from artiplan.formulations.conditional import affected_facts
from artiplan.formulations.limits import EXACT_REFUSAL, LIMIT_PREDICATES
from artiplan.pddl.syntax import (
    OBJECT,
    And,
    Atom,
    Constant,
    Domain,
    Formula,
    Problem,
    TypeRef,
    type_names,
)

#: The predicates the chain is read from; an operator changes only ``angle-joint``.
CHAIN_PREDICATES = ("connected", "angle-joint", "angle-before", "affected")

Fact = tuple[str, ...]


@dataclass(frozen=True, slots=True)
class Chain:
    """An articulated-object task in the solver's terms (see the module docstring)."""

    model: Model
    variant: Variant | None  # None: basic model, where both variants have one domain
    links: tuple[str, ...]
    joints: tuple[str, ...]
    angles: tuple[str, ...]
    initial: tuple[int, ...]
    goal: tuple[int | None, ...]
    increase: OperatorShape
    decrease: OperatorShape

    @property
    def size(self) -> int:
        """Number of orientations ``g`` (the angle cycle's length)."""
        return len(self.angles)


def _angle_cycle(facts: list[Fact]) -> tuple[str, ...]:
    successor: dict[str, str] = {}
    predecessor: dict[str, str] = {}
    for _, a, b in facts:
        if successor.setdefault(a, b) != b or predecessor.setdefault(b, a) != a:
            raise NotArticulatedError(f"angle {a if successor[a] != b else b} has two neighbours")
    if not successor or set(successor) != set(predecessor):
        raise NotArticulatedError("the angle-before facts do not form a cycle of angles")
    start = "d0" if "d0" in successor else min(successor)
    cycle = [start]
    while (following := successor[cycle[-1]]) != start:
        cycle.append(following)
    if len(cycle) != len(successor):
        raise NotArticulatedError(
            f"the angle-before facts form several cycles ({len(cycle)} of {len(successor)} "
            "angles are on the cycle through " + start + ")"
        )
    return tuple(cycle)


def _path(connected: list[Fact]) -> tuple[list[str], list[str]]:
    """Links and joints in path order from one end (which end is decided by the caller)."""
    ends: dict[str, list[str]] = defaultdict(list)
    for _, joint, link in connected:
        if link not in ends[joint]:
            ends[joint].append(link)
    if not ends:
        raise NotArticulatedError("there are no connected facts")
    by_link: dict[str, list[str]] = defaultdict(list)
    for joint, links in ends.items():
        if len(links) != 2:
            raise NotArticulatedError(f"joint {joint} connects {len(links)} links, not 2")
        for link in links:
            by_link[link].append(joint)
    for link, joints in by_link.items():
        if len(joints) > 2:
            raise NotArticulatedError(f"link {link} has {len(joints)} joints: not a chain")
    tips = sorted(link for link, joints in by_link.items() if len(joints) == 1)
    if len(tips) != 2:
        raise NotArticulatedError("the connected facts do not form a single open chain")
    links, joints = [tips[0]], []
    while len(joints) < len(ends):
        options = [j for j in by_link[links[-1]] if j not in joints]
        if not options:
            raise NotArticulatedError("the connected facts form more than one chain")
        joints.append(options[0])
        links.append(next(x for x in ends[options[0]] if x != links[-1]))
    return links, joints


def expected_affected(links: list[str], joints: list[str], variant: Variant) -> set[Fact]:
    """The ``affected`` facts of the paper or exact variant for a chain in this order."""
    return affected_facts(links, joints, variant)


def _orient_conditional(
    links: list[str], joints: list[str], affected: set[Fact], variant: Variant
) -> tuple[list[str], list[str]]:
    options = [(links, joints), (links[::-1], joints[::-1])]
    for ls, js in options:
        if expected_affected(ls, js, variant) == affected:
            return ls, js
    other = Variant.PAPER if variant is Variant.EXACT else Variant.EXACT
    if any(expected_affected(ls, js, other) == affected for ls, js in options):
        raise NotArticulatedError(
            f"the affected facts follow the {other.value} pattern but the operators are "
            f"the {variant.value} variant's"
        )
    ls, js = min(options, key=lambda o: len(expected_affected(o[0], o[1], variant) ^ affected))
    missing = sorted(expected_affected(ls, js, variant) - affected)
    extra = sorted(affected - expected_affected(ls, js, variant))
    example = f"missing ({' '.join(missing[0])})" if missing else f"extra ({' '.join(extra[0])})"
    raise NotArticulatedError(
        f"the affected facts match neither end of the chain as l0 ({example})"
    )


def _orient_basic(
    links: list[str], joints: list[str], domain: Domain, problem: Problem
) -> tuple[list[str], list[str]]:
    """The hidden link: a domain constant, else the end named ``l0``, else either end."""
    constants = {c.name for c in domain.constants} - {o.name for o in problem.objects}
    last = links[-1]
    if (last in constants and links[0] not in constants) or (last == "l0" != links[0]):
        return links[::-1], joints[::-1]
    return links, joints


def operator_links(
    chain: Chain, shape: OperatorShape, first: int, last: int
) -> tuple[int, int, int]:
    """``(turning link, held link, joint)`` indices of the ground action shifting ``first..last``.

    Links are indexed ``0 … n`` (``0`` = ``l0``), joints ``1 … n``.
    """
    options = _bindings(chain.model, chain.variant, len(chain.joints))[(first, last)]
    for turning, held, joint in options:
        if (
            chain.links[turning] not in shape.forbidden
            and chain.links[held] not in shape.forbidden_held
        ):
            return turning, held, joint
    raise NotArticulatedError(
        f"{shape.name} may not turn {chain.links[options[0][0]]}, which shifting "
        f"joints {chain.joints[first - 1]}..{chain.joints[last - 1]} needs"
    )


@functools.lru_cache(maxsize=32)
def _bindings(
    model: Model, variant: Variant | None, joints: int
) -> dict[tuple[int, int], list[tuple[int, int, int]]]:
    """The formulation's ground operators by the shift they make, preferred first."""
    # The basic model's variants share one domain: either gives the same moves.
    moves = formulation(model, variant or Variant.EXACT).moves(joints)
    options: dict[tuple[int, int], list[tuple[int, int, int]]] = {}
    for m in moves:
        options.setdefault((m.first, m.last), []).append((m.turning, m.held, m.joint))
    return options


def _check_bindings(chain: Chain) -> None:
    for shape in (chain.increase, chain.decrease):
        for first, last in _bindings(chain.model, chain.variant, len(chain.joints)):
            operator_links(chain, shape, first, last)


def known_refusal(domain: Domain) -> str | None:
    """Why the exact solver refuses a formulation it knows to be outside its class (joint
    limits), said in the formulation's terms; None for any other domain."""
    if any(p.name in LIMIT_PREDICATES for p in domain.predicates):
        return EXACT_REFUSAL
    return None


def recognise(domain: Domain, problem: Problem) -> Chain:
    """The chain a parsed task describes, or :class:`NotArticulatedError` saying why not.

    An unreachable goal (two angles for one joint, a false static goal fact) raises
    :class:`UnsolvableError`.
    """
    reason = known_refusal(domain)
    if reason is not None:
        raise NotArticulatedError(reason)
    increase, decrease = _operators(domain)
    model, variant = _model(increase, decrease)
    facts: dict[str, list[Fact]] = defaultdict(list)
    for atom in problem.init:
        facts[atom.predicate].append((atom.predicate, *(a.name for a in atom.args)))
    angles = _angle_cycle(facts["angle-before"])
    links, joints = _path(facts["connected"])
    affected = set(facts["affected"])
    if variant is None:  # affected facts, if any, are read by no operator: harmless
        links, joints = _orient_basic(links, joints, domain, problem)
    else:
        links, joints = _orient_conditional(links, joints, affected, variant)
    index = {name: k for k, name in enumerate(angles)}
    every = {f for group in facts.values() for f in group}
    chain = Chain(
        model=model,
        variant=variant,
        links=tuple(links),
        joints=tuple(joints),
        angles=angles,
        initial=_initial(facts["angle-joint"], joints, index),
        goal=_goal(problem.goal, joints, index, every),
        increase=increase,
        decrease=decrease,
    )
    _check_types(chain, domain, problem)
    _check_bindings(chain)
    return chain


def _model(increase: OperatorShape, decrease: OperatorShape) -> tuple[Model, Variant | None]:
    kind = (increase.direct, increase.cascade, increase.skips_joint)
    if kind != (decrease.direct, decrease.cascade, decrease.skips_joint):
        raise NotArticulatedError(f"operators {increase.name} and {decrease.name} differ in kind")
    if kind == (True, False, False):
        return Model.BASIC, None
    if kind == (True, True, True):
        return Model.CONDITIONAL, Variant.PAPER
    if kind == (False, True, False):
        return Model.CONDITIONAL, Variant.EXACT
    raise NotArticulatedError(
        "a cascade over affected must either skip ?joint and update it directly (paper) "
        "or include it and not update it directly (exact)"
    )


def _operators(domain: Domain) -> tuple[OperatorShape, OperatorShape]:
    if len(domain.actions) != 2:
        names = ", ".join(a.name for a in domain.actions) or "none"
        raise NotArticulatedError(
            f"domain has {len(domain.actions)} operators ({names}); a chain has exactly an "
            "increase and a decrease operator"
        )
    shapes = [read_operator(a) for a in domain.actions]
    by_direction = {s.direction: s for s in shapes}
    if set(by_direction) != {1, -1}:
        raise NotArticulatedError("both operators turn the same way: no increase/decrease pair")
    return by_direction[1], by_direction[-1]


def _static_goal(atom: Atom, facts: set[Fact]) -> None:
    fact = (atom.predicate, *(a.name for a in atom.args))
    if fact not in facts:
        raise UnsolvableError(f"goal {atom} is a static fact that is false in the initial state")


def _goal(
    goal: Formula, joints: list[str], angle_index: Mapping[str, int], facts: set[Fact]
) -> tuple[int | None, ...]:
    parts: list[Formula] = [goal]
    values: dict[str, int] = {}
    while parts:
        part = parts.pop()
        if isinstance(part, And):
            parts.extend(part.parts)
            continue
        if not isinstance(part, Atom) or not all(isinstance(a, Constant) for a in part.args):
            raise NotArticulatedError(f"the goal has a {type(part).__name__.lower()} condition")
        if part.predicate != "angle-joint":
            _static_goal(part, facts)  # no operator changes any other predicate
            continue
        angle, joint = (a.name for a in part.args)
        if joint not in joints or angle not in angle_index:
            raise NotArticulatedError(f"goal {part} names no joint angle of the chain")
        if values.setdefault(joint, angle_index[angle]) != angle_index[angle]:
            raise UnsolvableError(f"the goal gives joint {joint} two different angles")
    return tuple(values.get(j) for j in joints)


def _initial(
    angle_facts: Iterable[Fact], joints: list[str], index: Mapping[str, int]
) -> tuple[int, ...]:
    values: dict[str, list[str]] = defaultdict(list)
    for _, angle, joint in angle_facts:
        if joint not in joints or angle not in index:
            raise NotArticulatedError(f"(angle-joint {angle} {joint}) is not on the chain")
        values[joint].append(angle)
    for joint in joints:
        if len(values[joint]) != 1:
            raise NotArticulatedError(
                f"joint {joint} has {len(values[joint])} angle-joint facts initially, not 1"
            )
    return tuple(index[values[j][0]] for j in joints)


def _subtype(kind: TypeRef, ancestor: TypeRef, parents: Mapping[str, str]) -> bool:
    # An ``either`` on either side: some member of ``kind`` under some member of ``ancestor``.
    return any(
        _subtype_name(k, a, parents) for k in type_names(kind) for a in type_names(ancestor)
    )


def _subtype_name(kind: str, ancestor: str, parents: Mapping[str, str]) -> bool:
    while True:
        if ancestor in (kind, OBJECT):
            return True
        parent = parents.get(kind, OBJECT)
        if parent == kind:
            return False
        kind = parent


def _check_types(chain: Chain, domain: Domain, problem: Problem) -> None:
    parents = domain.type_parents()
    kinds = {t.name: t.type for t in (*domain.constants, *problem.objects)}
    for shape in (chain.increase, chain.decrease):
        action = domain.action(shape.name)
        params = action.parameters if action else ()
        roles = (
            (shape.turning, chain.links),
            (shape.held, chain.links),
            (shape.joint, chain.joints),
            (shape.current, chain.angles),
        )
        for position, names in roles:
            wanted = params[position].type
            for name in names:
                if not _subtype(kinds.get(name, OBJECT), wanted, parents):
                    raise NotArticulatedError(f"{name} is not of type {wanted} of {shape.name}")
