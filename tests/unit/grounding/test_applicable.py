"""Applicable operators by array tests: the index loop's operators, in its order."""

from __future__ import annotations

import pytest

from artiplan.grounding.task import SuccessorGenerator
from search_tasks import fixture_task, sample_states


@pytest.mark.parametrize("name", ["ipc-transport", "ipc-childsnack", "workshop-adl",
                                  "lights-adl", "depot-typed", "circuit-derived"])
def test_the_arrays_give_the_loops_operators_in_its_order(name: str) -> None:
    task = fixture_task(name)
    loop, arrays = SuccessorGenerator(task, arrays=False), SuccessorGenerator(task, arrays=True)
    tested = 0
    states = sample_states(task, seed=3, walk=10, random_sets=10)
    for state in states:
        expected = loop.applicable(state)
        assert [id(op) for op in arrays.applicable(state)] == [id(op) for op in expected]
        tested += len(expected)
    assert tested  # some states had applicable operators to compare


def test_negative_preconditions_are_tested() -> None:
    task = fixture_task("lights-adl")
    negated = [op for op in task.operators if op.neg]
    assert negated
    arrays = SuccessorGenerator(task, arrays=True)
    blocked = negated[0].neg & -negated[0].neg  # one fact the operator needs false
    state = negated[0].pre | blocked
    assert negated[0] not in arrays.applicable(state)
    assert negated[0] in arrays.applicable(negated[0].pre)
