"""Delete-relaxation heuristics extended to conditional effects: h_max and h_add.

The relaxed graph keeps the sharing of the ground task: each operator is a node costing
its cost plus its precondition; each shared :class:`EffectGroup` is a node costing the
cheapest operator that owns it; each conditional effect costs its group plus its own
condition. That is exactly the per-(operator, effect) cost, min-ed over the operators
sharing the group, without materialising one relaxed action per pair. Costs are the
task's operator costs (adjust them with :func:`artiplan.search.costs.adapt_costs`); h_FF
is :mod:`artiplan.search.heuristics.ff`.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from typing import TYPE_CHECKING

from artiplan.grounding.task import CondEffect, EffectGroup, Operator, Task, bits
from artiplan.search.heuristics.base import NoPreferredOperators
from artiplan.search.heuristics.negation import negations

if TYPE_CHECKING:
    from typing import TypeAlias

    import numpy as np
    import numpy.typing as npt

    from artiplan.search.heuristics.relaxed_arrays import ArrayExploration

    #: An exploration's node costs or supporters: a list (the loop) or an array (numpy).
    Values: TypeAlias = list[int] | npt.NDArray[np.int64]

#: The value of an unreached node (integer arithmetic throughout: costs are integers).
INF = 1 << 62
#: Precondition edges from which the bucket-wise numpy exploration beats the loop
#: (measured on IPC tasks, docs/landmarks.md "Speed of the search").
MIN_EDGES = 8000
#: Precondition edges per cost bucket below which the loop wins anyway (visitall p50: 9 800
#: edges in 51 buckets, the loop 1.3 × as fast; barman p06: 1 021 per bucket, even).
MIN_EDGES_PER_BUCKET = 800
#: Explorations made with the loop before a choice by size (see RelaxedGraph.explore).
WARM_UP = 32


def applies(graph: RelaxedGraph) -> bool:
    """Whether the bucket-wise exploration (:mod:`.relaxed_arrays`) gives the loop's result
    on ``graph``: no action with a precondition and an effect is free (a free one would
    push into its own bucket)."""
    return all(graph.cost[j] > 0 for j, p in enumerate(graph.pre) if p and graph.eff[j])


def edges(graph: RelaxedGraph) -> int:
    """The number of precondition edges the exploration follows."""
    return sum(len(t) for t in graph.trigger)


class RelaxedGraph:
    """Relaxed actions over facts: operators (their costs), effect groups and effects (free).

    Node ``i < len(task.facts)`` is fact ``i``; the nodes above are the effect groups.
    """

    def __init__(self, task: Task, arrays: bool | None = None) -> None:
        """``arrays``: explore in numpy (True, where :func:`.relaxed_arrays.applies`), with
        the loop (False), or chosen by size (None)."""
        self.task = task
        self.nfacts = nfacts = len(task.facts)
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
            cost.append(op.cost)
            owner.append(oi)
        self.group_supporters: dict[int, list[int]] = {}
        for oi, op in enumerate(task.operators):
            for group in op.groups:
                self.group_supporters.setdefault(group_node[id(group)], []).append(oi)
        self._effect_of: list[CondEffect] = []  # the conditional effect of each action
        for group in group_objects:
            node = group_node[id(group)]
            for e in group.effects():
                self._effect_of.append(e)
                pre.append([node, *bits(e.pre)])
                eff.append(list(bits(e.add)))
                cost.append(0)
                owner.append(-1)
        self.nnodes = nfacts + len(group_node)
        self._add_axioms(task, pre, eff, cost, owner)
        self.pre = pre
        self.eff = eff
        self.cost = cost
        self.owner = owner
        self.precount = [len(p) for p in pre]
        # The low bits of an action's packed exploration counter (see _settle): as few as
        # its precondition count needs, so that the counters stay one-digit integers.
        self.count_bits = max(self.precount, default=0).bit_length() + 1
        # An action adding nothing (a delete-only conditional effect: airport has 4 297 of
        # 19 104) can neither lower a value nor support a fact: it is never triggered.
        self.trigger: list[list[int]] = [[] for _ in range(self.nnodes)]
        for j, p in enumerate(pre):
            if eff[j]:
                for node in p:
                    self.trigger[node].append(j)
        self.free = [j for j, p in enumerate(pre) if not p and eff[j]]
        self.goal = list(bits(task.goal))
        self.goal_set = set(self.goal)
        self.is_goal = [False] * self.nnodes
        for g in self.goal:
            self.is_goal[g] = True
        self._arrays: ArrayExploration | None = None
        self._arrays_wanted = arrays
        self._decided = False  # whether explore has chosen between the loop and the arrays
        self._explorations = 0

    def _add_axioms(self, task: Task, pre: list[list[int]], eff: list[list[int]],
                    cost: list[int], owner: list[int]) -> None:
        """Each axiom and negated axiom is a free relaxed action (docs/reference/solving.md)."""
        self.negated: list[tuple[int, int]] = []  # (a fact's bit, its negation's node)
        if task.axioms is None:
            return
        found = negations(task.axioms.axioms, task.axioms.derived_mask)
        node_of = {f: self.nnodes + i for i, f in enumerate(found.facts())}
        self.nnodes += len(node_of)
        self.negated = [(1 << f, node) for f, node in node_of.items()]
        fluent = sum(1 << f for f in found.fluent)
        if fluent:
            # Deleting f reaches its negation, for operators and conditional effects alike.
            deletes = [op.delete for op in task.operators] + [e.delete for e in self._effect_of]
            for j, removes in enumerate(deletes):
                eff[j].extend(node_of[f] for f in bits(removes & fluent))
        for axiom in task.axioms.axioms:
            pre.append([*bits(axiom.pre), *(node_of[f] for f in bits(axiom.neg) if f in node_of)])
            eff.append(list(bits(axiom.head)))
            cost.append(0)
            owner.append(-1)
        for rule in found.rules:
            pre.append([f if positive else node_of[f] for f, positive in rule.body])
            eff.append([node_of[rule.head]])
            cost.append(0)
            owner.append(-1)

    def explore(self, state: int, additive: bool) -> tuple[Values, Values]:
        """Node costs and best supporters: :meth:`explore_loop`'s, computed bucket-wise in
        numpy on large tasks where that is exact (:mod:`.relaxed_arrays`), from the
        :data:`WARM_UP`-th exploration on when chosen by size."""
        if not self._decided and self._arrays_wanted is not None:
            self._choose(self._arrays_wanted)
        if self._arrays is not None:
            return self._arrays.explore(state, additive)
        found = self.explore_loop(state, additive)
        if not self._decided:
            # A few explorations (the default's rule at the initial state, an articulated
            # task's few h_FF calls) never repay numpy's 0.16 s import: wait for a search.
            self._explorations += 1
            if self._explorations >= WARM_UP:
                self._choose(self._worth_arrays(found[0]))
        return found

    def _worth_arrays(self, value: list[int]) -> bool:
        """Whether the bucket-wise exploration is likely faster, judged on one exploration's
        costs: many edges, and many per cost bucket (each bucket costs a dozen numpy calls)."""
        goal = [value[g] for g in self.goal]
        top = max(goal, default=0)
        if top >= INF:
            return False
        buckets = len({v for v in value if v <= top})
        many = edges(self)
        return many >= MIN_EDGES and many >= MIN_EDGES_PER_BUCKET * buckets

    def _choose(self, arrays: bool) -> None:
        """Settle the choice between the loop and the arrays."""
        self._decided = True
        if arrays and applies(self):
            from artiplan.search.heuristics.relaxed_arrays import ArrayExploration

            self._arrays = ArrayExploration(self, INF)

    def explore_loop(self, state: int, additive: bool) -> tuple[list[int], list[int]]:
        """Generalised Dijkstra: node costs and each node's best supporter (action index).

        An action's cost is its own plus the sum (``additive``, h_add) or the maximum
        (h_max) of its precondition nodes' costs. It stops once every goal fact is settled:
        the supporters of everything a relaxed plan for the goal uses are final by then.
        The queue holds one bucket per cost, popped last in, first out, as Fast Downward's
        bucket queue: which of several equally cheap supporters a fact gets follows from
        that order (the first to reach it wins), and so do h_FF's relaxed plan and its
        helpful actions.
        """
        value = [INF] * self.nnodes
        support = [-1] * self.nnodes
        costs, effects = self.cost, self.eff
        buckets: dict[int, list[int]] = {}
        for j in self.free:
            c = costs[j]
            for node in effects[j]:
                if c < value[node]:
                    value[node] = c
                    support[node] = j
                    buckets.setdefault(c, []).append(node)
        # Then the true facts, popped first (Fast Downward queues them after the effects
        # of the operators without preconditions); a true fact has no supporter.
        zero = buckets.setdefault(0, [])
        for f in bits(state):
            if value[f]:
                zero.append(f)
            value[f] = 0
            support[f] = -1
        for bit, node in self.negated:
            if not state & bit:
                if value[node]:
                    zero.append(node)
                value[node] = 0
                support[node] = -1
        if self.goal:
            self._settle(buckets, value, support, additive)
        return value, support

    def _settle(self, buckets: dict[int, list[int]], value: list[int], support: list[int],
                additive: bool) -> None:
        """The Dijkstra loop of :meth:`explore` (the hot path: everything local).

        Each action's count of unsettled preconditions and the sum of its settled ones'
        costs share one integer, ``sum << count_bits | count``: settling a precondition of
        cost v adds ``(v << count_bits) - 1`` (h_max adds -1 and takes v itself), one
        addition per precondition edge instead of two read-modify-writes. Summing the
        costs once an action is enabled (``sum(map(...))``) costs more: nearly every
        action is enabled before the last goal fact settles.
        """
        packed = self.precount[:]
        shift = self.count_bits
        mask = (1 << shift) - 1
        costs, effects, trigger, is_goal = self.cost, self.eff, self.trigger, self.is_goal
        goal_left = len(self.goal_set)
        keys = sorted(buckets)
        pop_key, push_key = heapq.heappop, heapq.heappush
        while keys:
            v = keys[0]
            bucket = buckets[v]
            pop, append = bucket.pop, bucket.append
            step = (v << shift) - 1 if additive else -1
            while bucket:
                node = pop()
                if value[node] < v:
                    continue  # reached more cheaply since: settled from that bucket
                if is_goal[node]:
                    goal_left -= 1
                    if not goal_left:
                        return
                for j in trigger[node]:
                    x = packed[j] + step
                    packed[j] = x
                    if x & mask:
                        continue
                    # Settled in order, so v is the largest precondition cost: h_max's.
                    c = (x >> shift if additive else v) + costs[j]
                    for target in effects[j]:
                        if c < value[target]:
                            value[target] = c
                            support[target] = j
                            if c == v:
                                append(target)
                            elif c in buckets:
                                buckets[c].append(target)
                            else:
                                buckets[c] = [target]
                                push_key(keys, c)
            pop_key(keys)
            del buckets[v]


class HMax(NoPreferredOperators):
    """h_max: admissible; the costliest goal fact in the relaxation."""

    name = "hmax"
    admissible = True
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)

    def __call__(self, state: int) -> int | None:
        value, _ = self.graph.explore(state, additive=False)
        h = int(max((value[g] for g in self.graph.goal), default=0))
        return None if h >= INF else h


class HAdd(NoPreferredOperators):
    """h_add: the sum of the goal facts' relaxed costs (inadmissible, informative)."""

    name = "hadd"
    admissible = False
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.graph = RelaxedGraph(task)

    def __call__(self, state: int) -> int | None:
        value, _ = self.graph.explore(state, additive=True)
        h = int(sum(value[g] for g in self.graph.goal))
        return None if h >= INF else h
