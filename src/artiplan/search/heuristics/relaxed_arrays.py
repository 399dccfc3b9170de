"""The relaxed exploration of large tasks in numpy: one cost bucket at a time, exactly.

:meth:`~artiplan.search.heuristics.relaxed.RelaxedGraph.explore` settles nodes one by one
in a Python loop over precondition edges (about 0.1 µs each in CPython). This does the
same generalised Dijkstra a bucket at a time: every node of the cheapest bucket is settled
together, its trigger edges are gathered from CSR arrays, the actions they enable are
found with one scatter and their effects are lowered with one ``np.minimum.at``. The results are the
loop's, supporters included: each node's supporter is the first action, in the loop's
order, that reaches its final cost, and the loop's order is recomputed here — a bucket is
popped last in, first out, so its nodes are taken in reverse order of the pushes that put
them there (``pushkey``), and an action is enabled at its last precondition's trigger
edge. That holds only while no action enabled in a bucket can push into the same bucket,
i.e. every relaxed action with preconditions costs more than 0 (``relaxed.applies``); tasks
with free effect groups, conditional effects or axioms keep the loop.

Per bucket it costs a dozen numpy calls (tens of µs), so it wins only on tasks with many
edges: ``RelaxedGraph`` picks it by size (``relaxed.MIN_EDGES``).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import numpy.typing as npt

from artiplan.grounding.applicable import csr, fact_values

Ints = npt.NDArray[np.int64]


class RelaxedGraph(Protocol):
    """What this module reads of :class:`artiplan.search.heuristics.relaxed.RelaxedGraph`."""

    nnodes: int
    nfacts: int
    pre: list[list[int]]
    eff: list[list[int]]
    cost: list[int]
    precount: list[int]
    trigger: list[list[int]]
    free: list[int]
    negated: list[tuple[int, int]]
    goal_set: set[int]


#: Above every key of :meth:`_Run._relax`.
_NONE = np.iinfo(np.int64).max


def _gather(ptr: Ints, rows: Ints) -> Ints:
    """The positions of the CSR entries of ``rows``, row after row."""
    starts = ptr[rows]
    lengths = ptr[rows + 1] - starts
    offsets = np.cumsum(lengths) - lengths
    first: Ints = np.repeat(starts - offsets, lengths)
    return first + np.arange(int(lengths.sum()), dtype=np.int64)


class ArrayExploration:
    """The relaxed graph as arrays, and the bucket-wise exploration over them."""

    def __init__(self, graph: RelaxedGraph, inf: int) -> None:
        self.inf = inf
        self.nnodes = graph.nnodes
        self.nfacts = graph.nfacts
        self.trig_ptr, self.trig_act = csr(graph.trigger)
        self.eff_ptr, self.eff_node = csr(graph.eff)
        # Each effect edge's place in its action's effect list: the loop pushes in that order.
        self.eff_index = np.arange(len(self.eff_node), dtype=np.int64) - np.repeat(
            self.eff_ptr[:-1], np.diff(self.eff_ptr))
        self.eff_count = np.diff(self.eff_ptr)
        self.max_eff = int(self.eff_count.max(initial=0)) + 1
        self.cost = np.array(graph.cost, dtype=np.int64)
        self.precount = np.array(graph.precount, dtype=np.int64)
        self.count_bits = int(self.precount.max(initial=0)).bit_length() + 1
        self.count_mask = (1 << self.count_bits) - 1
        self.free = list(graph.free)
        self.free_eff = [list(graph.eff[j]) for j in graph.free]
        self.neg_fact = np.array([b.bit_length() - 1 for b, _ in graph.negated], dtype=np.int64)
        self.neg_node = np.array([n for _, n in graph.negated], dtype=np.int64)
        self.goal = np.array(sorted(graph.goal_set), dtype=np.int64)
        self.is_goal = np.zeros(self.nnodes, dtype=bool)
        self.is_goal[self.goal] = True

    def explore(self, state: int, additive: bool) -> tuple[Ints, Ints]:
        """Node costs and best supporters, as ``RelaxedGraph.explore`` gives them for every
        node a relaxed plan can reach (the settled ones)."""
        run = _Run(self, additive)
        run.start(fact_values(state, self.nfacts))
        if len(self.goal):
            run.settle()
        return run.value, run.support


class _Run:
    """One exploration: the arrays it changes.

    There is no bucket queue: the next bucket is the cheapest unsettled value, found by a
    scan of the nodes (a few thousand, against a hundred thousand edges).
    """

    def __init__(self, arrays: ArrayExploration, additive: bool) -> None:
        self.a = arrays
        self.additive = additive
        n = arrays.nnodes
        self.value = np.full(n, arrays.inf, dtype=np.int64)
        self.support = np.full(n, -1, dtype=np.int64)
        self.pushkey = np.zeros(n, dtype=np.int64)
        self.open = np.ones(n, dtype=bool)  # not settled yet
        self.packed = arrays.precount.copy()
        self.last = np.full(len(arrays.precount), -1, dtype=np.int64)
        self.best = np.full(n, _NONE, dtype=np.int64)
        self.pushes = 0  # the keys of the start's pushes; the buckets' come after them

    def start(self, true: npt.NDArray[np.bool_]) -> None:
        """The loop's start: the free actions' effects, then the true facts and the true
        negations, in that push order, the true ones at cost 0 without a supporter."""
        value, support, pushkey = self.value, self.support, self.pushkey
        order = 0
        for j, targets in zip(self.a.free, self.a.free_eff, strict=True):
            c = int(self.a.cost[j])
            for t in targets:
                if c < value[t]:
                    value[t], support[t], pushkey[t] = c, j, order
                    order += 1
        for nodes in (np.flatnonzero(true), self.a.neg_node[~true[self.a.neg_fact]]):
            fresh = nodes[value[nodes] != 0]
            pushkey[fresh] = order + np.arange(len(fresh), dtype=np.int64)
            order += len(fresh)
            value[nodes] = 0
            support[nodes] = -1
        self.pushes = order

    def settle(self) -> None:
        """Settle the buckets in cost order until every goal node is settled (or the
        cheapest unsettled value is unreached)."""
        a, value, is_open = self.a, self.value, self.open
        goal_left = len(a.goal)
        done = 0  # trigger edges followed so far: what orders the pushes of later buckets
        while True:
            v = int(np.min(value, where=is_open, initial=a.inf))
            if v >= a.inf:
                return
            nodes = np.flatnonzero((value == v) & is_open)
            nodes = nodes[np.argsort(-self.pushkey[nodes])]  # last in, first out
            is_open[nodes] = False
            goal_left -= int(a.is_goal[nodes].sum())
            if not goal_left:
                return
            done += self._bucket(v, nodes, done)

    def _bucket(self, v: int, nodes: Ints, done: int) -> int:
        """Follow the trigger edges of the nodes of bucket ``v`` (in pop order) and relax
        the effects of the actions they enable; the number of edges followed."""
        a = self.a
        acts = a.trig_act[_gather(a.trig_ptr, nodes)]
        if not len(acts):
            return 0
        # As the loop's packed counters: the settled preconditions' cost sum above the
        # count of unsettled ones (one scatter per bucket instead of two).
        np.add.at(self.packed, acts, (v << a.count_bits) - 1 if self.additive else -1)
        at = np.flatnonzero((self.packed[acts] & a.count_mask) == 0)
        if not len(at):
            return len(acts)
        # An action is enabled at the last of its edges in this bucket.
        enabled = acts[at]
        np.maximum.at(self.last, enabled, at)
        keep = self.last[enabled] == at
        enabled, at = enabled[keep], at[keep]
        self.last[enabled] = -1
        c = a.cost[enabled] + (self.packed[enabled] >> a.count_bits if self.additive else v)
        self._relax(enabled, c, done + at, len(acts) + done)
        return len(acts)

    def _relax(self, enabled: Ints, c: Ints, rank: Ints, ranks: int) -> None:
        """Lower the effects of the enabled actions (in enabling order) to their costs: per
        node the cheapest, the earliest enabled among equals, as the loop's strict test."""
        a, value = self.a, self.value
        where = _gather(a.eff_ptr, enabled)
        owner = np.repeat(np.arange(len(enabled), dtype=np.int64), a.eff_count[enabled])
        # Most effects are reached already: drop them before anything else is gathered.
        keep = np.flatnonzero(c[owner] < value[a.eff_node[where]])
        if not len(keep):
            return
        where, owner = where[keep], owner[keep]
        targets, cost = a.eff_node[where], c[owner]
        # (cost, enabling rank, effect index) as one integer, smallest first per node.
        push = rank[owner] * a.max_eff + a.eff_index[where]
        span = ranks * a.max_eff
        if int(cost.max()) < _NONE // span:
            key = cost * span + push
            best = self.best
            np.minimum.at(best, targets, key)
            win = best[targets] == key
            best[targets] = _NONE
        else:  # costs too large for one integer key: sort by the pair instead
            order = np.lexsort((push, cost))
            win = order[np.unique(targets[order], return_index=True)[1]]
        targets, cost, owner, push = targets[win], cost[win], owner[win], push[win]
        value[targets] = cost
        self.support[targets] = enabled[owner]
        self.pushkey[targets] = self.pushes + push
