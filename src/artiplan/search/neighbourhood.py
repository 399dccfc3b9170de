"""Plan neighbourhood graph search (Nakhost & Müller, ICAPS 2010): plan improvement.

The graph holds every state within ``depth`` steps of a state the plan visits (breadth-first
from each plan state, in plan order); a cheapest path from the initial state to a goal state
of that graph is a plan no costlier than the one it was built around, since the plan's own
steps are its edges. The graph is kept from one call to the next, so growing it around a
shorter plan generates only the states that are new.

Why it is the articulated pipeline's improvement: on the conditional model the first plan's
waste is mostly pairs of turns that cancel out with other turns between them (a joint turned
on one side and back on the other side, for instance). Action elimination cannot drop such a
pair, since the turns between them change what the first one's partner finds; the states of
the plan without the pair are each one turn away from a plan state, so depth 2 finds them
(docs/reference/solving.md, "Plan improvement"). The budget counts generated states, not
seconds, so a plan is the same on a loaded machine as on an idle one.
"""

from __future__ import annotations

import heapq
import itertools

from artiplan.grounding.task import Operator, SuccessorGenerator, Task
from artiplan.search.common import Budget, Progress, SearchLimits, no_progress
from artiplan.search.costs import plan_cost
from artiplan.search.postprocess import eliminate_actions

#: Generated states one improvement may make (about half a CPU second on the paper's grid).
GENERATED_BUDGET = 100_000
#: Depth 2 is where the conditional model's cancelling pairs are found; 3 costs b³ per state.
DEPTH = 2


class PlanNeighbourhood:
    """The growing graph of states around plans of one task, within a budget."""

    def __init__(
        self,
        task: Task,
        max_generated: int = GENERATED_BUDGET,
        limits: SearchLimits | None = None,
        progress: Progress = no_progress,
    ) -> None:
        self.task = task
        self.max_generated = max_generated
        self.generated = 0
        self._generator = SuccessorGenerator(task)
        self._edges: dict[int, list[tuple[Operator, int]]] = {}
        self._budget = None if limits is None else Budget(limits, progress, "pngs")
        self._out_of_time = False

    @property
    def exhausted(self) -> bool:
        """True once the budget (states or the limits) stopped the graph from growing."""
        return self.generated >= self.max_generated or self._out_of_time

    def _successors(self, state: int) -> list[tuple[Operator, int]] | None:
        edges = self._edges.get(state)
        if edges is not None:
            return edges
        if self.exhausted:
            return None
        if self._budget is not None and self._budget.exceeded() is not None:
            self._out_of_time = True
            return None
        edges = [(op, op.apply(state)) for op in self._generator.applicable(state)]
        self.generated += len(edges)
        self._edges[state] = edges
        return edges

    def grow(self, plan: tuple[Operator, ...], depth: int) -> None:
        """Expand every state within ``depth - 1`` steps of a state ``plan`` visits (so the
        graph holds those within ``depth``), plan states first, until the budget ends."""
        states = [self.task.init]
        for op in plan:
            states.append(op.apply(states[-1]))
        for state in dict.fromkeys(states):
            level, seen = [state], {state}
            for _ in range(depth):
                following: list[int] = []
                for node in level:
                    edges = self._successors(node)
                    if edges is None:
                        return
                    for _, child in edges:
                        if child not in seen:
                            seen.add(child)
                            following.append(child)
                level = following

    def cheapest_plan(self) -> tuple[Operator, ...] | None:
        """A cheapest path of the graph from the initial state to a goal state (Dijkstra)."""
        task = self.task
        init = task.init
        cost = {init: 0}
        parent: dict[int, tuple[int, Operator]] = {}
        order = itertools.count()
        heap = [(0, next(order), init)]
        while heap:
            g, _, state = heapq.heappop(heap)
            if g > cost[state]:
                continue
            if task.goal_reached(state):
                steps: list[Operator] = []
                while state in parent:
                    state, op = parent[state]
                    steps.append(op)
                return tuple(reversed(steps))
            for op, child in self._edges.get(state, ()):
                child_g = g + op.cost
                if child_g < cost.get(child, child_g + 1):
                    cost[child] = child_g
                    parent[child] = (state, op)
                    heapq.heappush(heap, (child_g, next(order), child))
        return None


def improve(
    task: Task,
    plan: tuple[Operator, ...],
    *,
    depth: int = DEPTH,
    max_generated: int = GENERATED_BUDGET,
    limits: SearchLimits | None = None,
) -> tuple[tuple[Operator, ...], int]:
    """``plan`` improved by neighbourhood search at depths 1..``depth`` (each repeated while
    it finds a cheaper plan), with action elimination after each find; never costlier than
    ``plan``. Returns the plan and the number of states generated."""
    graph = PlanNeighbourhood(task, max_generated, limits)
    best = plan
    for radius in range(1, depth + 1):
        while True:
            graph.grow(best, radius)
            found = graph.cheapest_plan()
            if found is None or plan_cost(found) >= plan_cost(best):
                break
            best = eliminate_actions(task, found, seconds=0.5)
        if graph.exhausted:
            break
    return best, graph.generated
