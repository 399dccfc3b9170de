"""Exactly where the paper's conditional model (Fig. 5 literally) differs from physics.

Downstream turns (``?link1`` = l_i about j_i) are right. Upstream turns (``?link1`` =
l_{i-1} about j_i, i ≥ 2) change l_1 … l_{i-1} as they should, and ALSO l_i through the
direct effect on ``?joint``, although l_i is held. And l0 may turn about j1, which changes
l1 alone. Nothing else differs.
"""

from __future__ import annotations

import pytest
from formulation_checks import simulate, tasks
from hypothesis import given, settings

from artiplan.formulations import Model, Variant, decode_state, domain_pddl
from artiplan.instances import Instance, generate_instance
from artiplan.model import Configuration, Side


def _turn(config: Configuration, links: range, direction: int) -> Configuration:
    size = config.grid.size
    return Configuration(
        tuple(
            (o + direction) % size if k in links else o
            for k, o in enumerate(config.orientations, start=1)
        ),
        config.grid,
    )


@settings(max_examples=60, deadline=None)
@given(tasks(Model.CONDITIONAL, Variant.PAPER))
def test_conditional_paper_differences(instance: Instance) -> None:
    simulator, state = simulate(instance)
    obj, initial, n = instance.obj, instance.initial, instance.obj.joints
    steps = simulator.applicable(state)
    assert len(steps) == 4 * n  # includes the two l0 turns about j1
    wrong = 0
    for step in steps:
        link1, joint = int(step.args[0][1:]), int(step.args[2][1:])
        direction = 1 if step.action == "increase-angle" else -1
        got = decode_state(instance, simulator.successor(state, step))
        if link1 == joint:  # downstream: exact
            assert got == initial.rotated(obj, joint, Side.DOWNSTREAM, direction)
        elif joint == 1:  # l0 turns: only l1 changes
            assert got == _turn(initial, range(1, 2), direction)
            wrong += 1
        else:  # upstream: l_1 … l_{i-1} turn as they should, and the held l_i turns too
            physical = initial.rotated(obj, joint, Side.UPSTREAM, direction)
            assert got == _turn(physical, range(joint, joint + 1), direction)
            assert got != physical
            wrong += 1
    assert wrong == 2 * n  # every non-downstream ground operator is wrong


def test_basic_variants_differ_only_in_their_comments() -> None:
    def code(variant: Variant) -> list[str]:
        return [
            line
            for line in domain_pddl(Model.BASIC, variant).splitlines()
            if not line.startswith(";") and "(define (domain" not in line
        ]

    assert code(Variant.PAPER) == code(Variant.EXACT)


def _optimal_length(instance: Instance) -> int:
    """Breadth-first search over the simulator's state space, goal by goal configuration."""
    simulator, start = simulate(instance)
    frontier, seen, depth = [start], {start}, 0
    while frontier:
        if any(simulator.goal_holds(state) for state in frontier):
            return depth
        next_frontier = []
        for state in frontier:
            for step in simulator.applicable(state):
                successor = simulator.successor(state, step)
                if successor not in seen:
                    seen.add(successor)
                    next_frontier.append(successor)
        frontier, depth = next_frontier, depth + 1
    raise AssertionError("goal unreachable")


@pytest.mark.parametrize(("joints", "step", "seed"), [(3, 90, 1), (3, 90, 2), (2, 60, 3)])
def test_optimal_lengths_agree_between_variants(joints: int, step: int, seed: int) -> None:
    lengths = {
        variant: _optimal_length(generate_instance(Model.CONDITIONAL, joints, step, seed, variant))
        for variant in Variant
    }
    assert lengths[Variant.PAPER] == lengths[Variant.EXACT] > 0
