"""h_add and h_max: the exploration's values against a plain fixpoint of the same graph."""

from __future__ import annotations

import pytest

from artiplan.grounding.task import bits
from artiplan.search.heuristics.relaxed import INF, HAdd, HMax, RelaxedGraph
from search_tasks import fixture_task, sample_states


def fixpoint(graph: RelaxedGraph, state: int, additive: bool) -> list[int]:
    """Bellman-Ford over the relaxed actions until nothing changes (slow, obviously right)."""
    value = [INF] * graph.nnodes
    for f in bits(state):
        value[f] = 0
    for bit, node in graph.negated:
        if not state & bit:
            value[node] = 0
    changed = True
    while changed:
        changed = False
        for pre, eff, cost in zip(graph.pre, graph.eff, graph.cost, strict=True):
            parts = [value[p] for p in pre]
            if any(v >= INF for v in parts):
                continue
            c = cost + (sum(parts) if additive else max(parts, default=0))
            for node in eff:
                if c < value[node]:
                    value[node] = c
                    changed = True
    return value


@pytest.mark.parametrize("name", ["lights-adl", "courier-costs", "circuit-derived", "workshop-adl"])
def test_the_exploration_gives_the_fixpoints_values(name: str) -> None:
    task = fixture_task(name)
    hadd, hmax = HAdd(task), HMax(task)
    graph = hadd.graph
    for state in sample_states(task, seed=len(name), walk=12, random_sets=0):
        for h, additive in ((hadd, True), (hmax, False)):
            goal = [fixpoint(graph, state, additive)[g] for g in graph.goal]
            expected = None if any(v >= INF for v in goal) else (
                sum(goal) if additive else max(goal, default=0))
            assert h(state) == expected
