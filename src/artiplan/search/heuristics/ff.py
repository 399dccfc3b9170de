"""h_FF with helpful actions (Hoffmann & Nebel's FF), on h_add's best supporters.

The relaxed plan is extracted backwards from the goal through each fact's cheapest
supporter in the h_add exploration of :class:`~artiplan.search.heuristics.relaxed.RelaxedGraph`
(as Fast Downward's ``ff()`` does), through effect groups and conditional effects to the
operators that own them. The value is the sum of the chosen operators' costs (each counted
once); the chosen operators whose preconditions hold in the state are its preferred
operators (FF's helpful actions), which lazy search tries first.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from artiplan.grounding.task import Task
from artiplan.search.heuristics.relaxed import INF, RelaxedGraph

if TYPE_CHECKING:
    from artiplan.search.heuristics.relaxed import Values


class HFF:
    """h_FF: the cost of a relaxed plan; its applicable operators are preferred."""

    name = "hff"
    admissible = False
    preferred_mask = 0
    helpful = True

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)
        self._pre_masks = [op.pre for op in task.operators]
        self._op_costs = [op.cost for op in task.operators]
        self._last: tuple[int, tuple[int, ...]] = (-1, ())

    def __call__(self, state: int) -> int | None:
        graph = self.graph
        value, support = graph.explore(state, additive=True)
        if any(value[g] >= INF for g in graph.goal):
            self._last = (state, ())
            return None
        chosen = self._relaxed_plan(support)
        pre = self._pre_masks
        self._last = (state, tuple(o for o in chosen if state & pre[o] == pre[o]))
        costs = self._op_costs
        return sum(costs[o] for o in chosen)

    def _relaxed_plan(self, support: Values) -> set[int]:
        """The operators of the relaxed plan: supporters followed back from the goal.

        Of the nodes a relaxed plan reaches, exactly those not true in the state have a
        supporter (a true fact or negation has none, an effect group node always has
        one), so the supporters alone say where to stop.
        """
        graph = self.graph
        owner, pre = graph.owner, graph.pre
        up = support if isinstance(support, list) else support.tolist()
        chosen: set[int] = set()
        seen: set[int] = set()
        stack = [g for g in graph.goal if up[g] >= 0]
        while stack:
            node = stack.pop()
            if node in seen:
                continue
            seen.add(node)
            j = up[node]
            if owner[j] >= 0:
                chosen.add(owner[j])
            stack.extend(p for p in pre[j] if up[p] >= 0)
        return chosen

    def preferred(self, state: int) -> Sequence[int]:
        """The relaxed plan's operators applicable in ``state`` (evaluated on demand)."""
        if self._last[0] != state:
            self(state)
        return self._last[1]
