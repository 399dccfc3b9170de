"""Turning optimal moves into ground PDDL actions: a chain's shifts (tracking the state for
``?a1``/``?a2``) and a commutative task's transformation counts."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from artiplan.exact.chain import Chain, operator_links
from artiplan.exact.moves import Shift
from artiplan.plan import Plan, PlanStep

if TYPE_CHECKING:  # the ground route's modules load only when it runs
    from artiplan.exact.commutative import CommutativeTask


def plan_steps(chain: Chain, moves: Sequence[Shift]) -> Plan:
    """A plan applying ``moves`` in order from ``chain.initial`` (every order is valid).

    ``?a1`` is the current angle of the operator's ``?joint`` (which, in the exact variant's
    upstream turns, the operator does not change) and ``?a2`` its neighbour on the cycle.
    """
    size = chain.size
    state = np.array(chain.initial, dtype=np.int64)
    steps: list[PlanStep] = []
    angles = chain.angles
    for move in moves:
        shape = chain.increase if move.amount > 0 else chain.decrease
        turning, held, joint = operator_links(chain, shape, move.first, move.last)
        template = shape.arguments(
            chain.links[turning], chain.links[held], chain.joints[joint - 1], "", ""
        )
        start = int(state[joint - 1])
        # The bound joint itself moves with the shift unless it lies outside first..last.
        drift = shape.direction if move.first <= joint <= move.last else 0
        offset = 1 if shape.following_is_next else -1
        current, following = shape.current, shape.following
        for t in range(abs(move.amount)):
            a1 = (start + t * drift) % size
            args = list(template)
            args[current], args[following] = angles[a1], angles[(a1 + offset) % size]
            steps.append(PlanStep(shape.name, tuple(args)))
        state[move.first - 1 : move.last] += shape.direction * abs(move.amount)
        state %= size
    return Plan(tuple(steps))


def commutative_plan(task: CommutativeTask, counts: Sequence[int]) -> Plan:
    """A plan applying each transformation ``counts[t]`` times, in order (any order is valid).

    Each step takes the member operator whose precondition holds in the current state.
    """
    values = list(task.initial)
    steps: list[PlanStep] = []
    for transformation, count in zip(task.transformations, counts, strict=True):
        for _ in range(count):
            op = transformation.operator_at(values)
            steps.append(PlanStep(op.name, op.args))
            for var, amount in transformation.shift:
                values[var] = (values[var] + amount) % task.sizes[var]
    return Plan(tuple(steps))
