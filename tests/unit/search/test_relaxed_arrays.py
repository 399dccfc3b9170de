"""The numpy exploration against the loop: the same h_add, h_max, h_FF and preferred operators.

On IPC problems (the first of elevators, transport, sokoban and childsnack, copied into the
fixtures) and the fixtures' STRIPS tasks, on unit and real costs, along random walks and
on random fact sets (states no walk reaches): every node the loop settled below the
costliest goal has the same cost and the same supporter, so h_FF's relaxed plans and
helpful actions are the same too.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from artiplan.search.costs import CostType, adapt_costs
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.relaxed import INF, RelaxedGraph, applies
from search_tasks import fixture_task, sample_states

TASKS = ["ipc-elevators", "ipc-transport", "ipc-sokoban", "ipc-childsnack", "depot-typed",
         "pigeons"]


def settled_equal(loop: RelaxedGraph, arrays: RelaxedGraph, state: int, additive: bool) -> None:
    value, support = loop.explore(state, additive)
    got_value, got_support = arrays.explore(state, additive)
    goal = [value[g] for g in loop.goal]
    assert goal == [int(got_value[g]) for g in loop.goal]
    if any(v >= INF for v in goal):
        return
    top = max(goal, default=0)
    for node in range(loop.nnodes):
        if value[node] < top:  # settled by the loop before its last goal node
            assert (value[node], support[node]) == (got_value[node], got_support[node]), node


@pytest.mark.parametrize("name", TASKS)
@pytest.mark.parametrize("cost_type", [CostType.ONE, CostType.PLUSONE])
def test_the_numpy_exploration_is_the_loops(name: str, cost_type: CostType) -> None:
    task = adapt_costs(fixture_task(name), cost_type)
    loop, arrays = RelaxedGraph(task, arrays=False), RelaxedGraph(task, arrays=True)
    assert applies(arrays)
    for state in sample_states(task, seed=len(name)):
        for additive in (True, False):
            settled_equal(loop, arrays, state, additive)


@pytest.mark.parametrize("name", TASKS[:4])
def test_hff_and_its_helpful_actions_are_the_same(name: str) -> None:
    task = adapt_costs(fixture_task(name), CostType.ONE)
    loop, arrays = HFF(task), HFF(task)
    loop.graph, arrays.graph = RelaxedGraph(task, arrays=False), RelaxedGraph(task, arrays=True)
    helpful = 0
    for state in sample_states(task, seed=7):
        assert loop(state) == arrays(state)
        assert loop.preferred(state) == arrays.preferred(state)
        helpful += len(loop.preferred(state))
    assert helpful  # the walks' states have helpful actions to compare


def test_a_free_conditional_effect_keeps_the_loop() -> None:
    # lights-adl's conditional effects are free relaxed actions: a bucket could push into
    # itself, which the bucket-wise exploration does not order as the loop does.
    graph = RelaxedGraph(fixture_task("lights-adl"), arrays=True)
    assert not applies(graph)
    value, _ = graph.explore(graph.task.init, additive=True)
    assert isinstance(value, list)


def test_huge_costs_take_the_sorted_tie_break() -> None:
    # Costs near 2^50 leave no room for the (cost, order) key in one int64: the same
    # results must come from the sort by the pair.
    task = fixture_task("ipc-elevators")
    huge = tuple(replace(op, cost=(1 << 50) + op.cost) for op in task.operators)
    task = replace(task, operators=huge)
    loop, arrays = RelaxedGraph(task, arrays=False), RelaxedGraph(task, arrays=True)
    for state in sample_states(task, seed=5):
        settled_equal(loop, arrays, state, additive=True)
