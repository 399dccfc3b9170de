"""Delete-relaxation heuristics extended to conditional effects: h_max, h_add, h_FF.

The relaxed graph keeps the sharing of the ground task: each operator is a node costing 1
plus its precondition; each shared :class:`EffectGroup` is a node costing the cheapest
operator that owns it; each conditional effect costs its group plus its own condition.
That is exactly the per-(operator, effect) cost, min-ed over the operators sharing the
group, without materialising one relaxed action per pair.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence

from artiplan.grounding.task import EffectGroup, Operator, Task, bits

INF = float("inf")


class RelaxedGraph:
    """Unit-cost relaxed actions over facts: operators, effect groups and effects."""

    def __init__(self, task: Task) -> None:
        self.task = task
        nfacts = len(task.facts)
        self.operators: Sequence[Operator] = task.operators
        # Relaxed action j: preconditions (fact or pseudo-fact nodes), effects, cost, owner.
        pre: list[list[int]] = []
        eff: list[list[int]] = []
        cost: list[int] = []
        owner: list[int] = []  # operator index for operator actions, -1 otherwise
        group_node: dict[int, int] = {}
        group_objects: list[EffectGroup] = []
        for oi, op in enumerate(task.operators):
            nodes = []
            for group in op.groups:
                if id(group) not in group_node:
                    group_node[id(group)] = nfacts + len(group_node)
                    group_objects.append(group)
                nodes.append(group_node[id(group)])
            pre.append(list(bits(op.pre)))
            eff.append(list(bits(op.add)) + nodes)
            cost.append(1)
            owner.append(oi)
        self.group_supporters: dict[int, list[int]] = {}
        for oi, op in enumerate(task.operators):
            for group in op.groups:
                self.group_supporters.setdefault(group_node[id(group)], []).append(oi)
        for group in group_objects:
            node = group_node[id(group)]
            for e in group.effects():
                pre.append([node, *bits(e.pre)])
                eff.append(list(bits(e.add)))
                cost.append(0)
                owner.append(-1)
        # Derived facts: each axiom is a free relaxed action (negative conditions ignored).
        for axiom in task.axioms.axioms if task.axioms is not None else ():
            pre.append(list(bits(axiom.pre)))
            eff.append(list(bits(axiom.head)))
            cost.append(0)
            owner.append(-1)
        self.nnodes = nfacts + len(group_node)
        self.pre = pre
        self.eff = eff
        self.cost = cost
        self.owner = owner
        self.precount = [len(p) for p in pre]
        self.trigger: list[list[int]] = [[] for _ in range(self.nnodes)]
        for j, p in enumerate(pre):
            for node in p:
                self.trigger[node].append(j)
        self.free = [j for j, p in enumerate(pre) if not p]
        self.goal = list(bits(task.goal))
        self.goal_set = set(self.goal)

    def explore(self, state: int, additive: bool) -> tuple[list[float], list[int]]:
        """Generalised Dijkstra: node costs and each node's best supporter (action index)."""
        value = [INF] * self.nnodes
        support = [-1] * self.nnodes
        remaining = list(self.precount)
        acc = [0.0] * len(self.pre)
        heap: list[tuple[float, int]] = []
        for f in bits(state):
            value[f] = 0.0
            heap.append((0.0, f))
        for j in self.free:
            c = float(self.cost[j])
            for node in self.eff[j]:
                if c < value[node]:
                    value[node] = c
                    support[node] = j
                    heapq.heappush(heap, (c, node))
        heapq.heapify(heap)
        goal_left = len(self.goal_set)
        done = [False] * self.nnodes
        goal_set = self.goal_set
        while heap and goal_left:
            v, node = heapq.heappop(heap)
            if done[node] or v > value[node]:
                continue
            done[node] = True
            if node in goal_set:
                goal_left -= 1
            for j in self.trigger[node]:
                acc[j] = acc[j] + v if additive else max(acc[j], v)
                remaining[j] -= 1
                if remaining[j] == 0:
                    c = acc[j] + self.cost[j]
                    for target in self.eff[j]:
                        if c < value[target]:
                            value[target] = c
                            support[target] = j
                            heapq.heappush(heap, (c, target))
        return value, support


class HMax:
    """h_max: admissible; the costliest goal fact in the relaxation."""

    name = "hmax"
    admissible = True
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)

    def __call__(self, state: int) -> int | None:
        value, _ = self.graph.explore(state, additive=False)
        h = max((value[g] for g in self.graph.goal), default=0.0)
        return None if h == INF else int(h)


class HAdd:
    """h_add: the sum of the goal facts' relaxed costs (inadmissible, informative)."""

    name = "hadd"
    admissible = False
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)

    def __call__(self, state: int) -> int | None:
        value, _ = self.graph.explore(state, additive=True)
        h = sum(value[g] for g in self.graph.goal)
        return None if h == INF else int(h)


class HFF:
    """h_FF: the number of operators in a relaxed plan extracted from h_add supporters."""

    name = "hff"
    admissible = False
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)

    def __call__(self, state: int) -> int | None:
        graph = self.graph
        value, support = graph.explore(state, additive=True)
        if any(value[g] == INF for g in graph.goal):
            return None
        chosen_ops: set[int] = set()
        seen: set[int] = set()
        stack = [g for g in graph.goal if not state >> g & 1]
        while stack:
            node = stack.pop()
            if node in seen:
                continue
            seen.add(node)
            j = support[node]
            if j < 0:
                continue
            if graph.owner[j] >= 0:
                chosen_ops.add(graph.owner[j])
            else:
                # An effect: its group node's cheapest owner is the operator it counts.
                pass
            for p in graph.pre[j]:
                if p >= len(graph.task.facts):
                    best = min(
                        graph.group_supporters[p], key=lambda o: (self._op_cost(value, o), o)
                    )
                    chosen_ops.add(best)
                    stack.extend(q for q in graph.pre[best] if not state >> q & 1)
                elif not state >> p & 1:
                    stack.append(p)
        return len(chosen_ops)

    def _op_cost(self, value: list[float], op_index: int) -> float:
        return sum(value[p] for p in self.graph.pre[op_index])
