"""Cheapest generator counts by uniform-cost search over a whole finite abelian group.

The general exact method of :mod:`artiplan.exact.abelian` for generators without the
interval structure: the states are ``Z_{g_1} × … × Z_{g_n}`` (mixed radix, first entry
most significant), a generator ``v`` with cost ``c`` is an edge ``x → x + v`` of weight
``c``, and the cheapest count vector reaching ``target`` is a shortest path from 0
(commutativity: the path's order does not matter, only how often each edge is used).
Costs are non-negative integers, so the search settles whole cost levels at once
(Dial's buckets, one numpy step per level and generator); zero-cost generators are
closed within a level. Memory is ``O(Π g_i)``, hence :data:`MAX_STATES`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

IntArray = npt.NDArray[np.int64]

_EMPTY: IntArray = np.zeros(0, dtype=np.int64)

#: The largest group searched (about 40 MB of arrays); larger ones are refused.
MAX_STATES = 1 << 22


@dataclass(frozen=True, slots=True)
class QuotientPath:
    """A cheapest way to ``target``: its cost and how often each generator is used."""

    cost: int
    counts: tuple[int, ...]


def group_size(sizes: Sequence[int]) -> int:
    """``Π g_i``: the number of states the search may visit."""
    total = 1
    for g in sizes:
        total *= g
    return total


class _Codec:
    """Mixed-radix codes of group elements and the generators as array operations."""

    def __init__(self, sizes: Sequence[int]) -> None:
        self.sizes = np.array(sizes, dtype=np.int64)
        self.weights = np.ones(len(sizes), dtype=np.int64)
        for i in range(len(sizes) - 2, -1, -1):
            self.weights[i] = self.weights[i + 1] * self.sizes[i + 1]

    def encode(self, values: Sequence[int]) -> int:
        return int((np.asarray(values, dtype=np.int64) % self.sizes) @ self.weights)

    def step(self, codes: IntArray, vector: IntArray) -> IntArray:
        digits = (codes[:, None] // self.weights) % self.sizes
        result: IntArray = ((digits + vector) % self.sizes) @ self.weights
        return result

    def back(self, code: int, vector: IntArray) -> int:
        return int(self.step(np.array([code], dtype=np.int64), -vector)[0])


def shortest_counts(
    sizes: Sequence[int],
    target: Sequence[int],
    vectors: Sequence[Sequence[int]],
    costs: Sequence[int],
) -> QuotientPath | None:
    """The cheapest counts with ``Σ counts_t · vectors_t ≡ target``; None if unreachable.

    The caller checks :func:`group_size` against :data:`MAX_STATES` first.
    """
    codec = _Codec(sizes)
    states = group_size(sizes)
    goal = codec.encode(target)
    edges = [np.asarray(v, dtype=np.int64) for v in vectors]
    dist = np.full(states, np.iinfo(np.int64).max, dtype=np.int64)
    parent = np.full(states, -1, dtype=np.int32)
    dist[0] = 0
    buckets: dict[int, list[IntArray]] = {0: [np.array([0], dtype=np.int64)]}
    settled = np.zeros(states, dtype=bool)
    while buckets and not settled[goal]:
        level = min(buckets)
        frontier = np.unique(np.concatenate(buckets.pop(level)))
        while frontier.size:  # zero-cost generators may add states to this level
            frontier = frontier[(dist[frontier] == level) & ~settled[frontier]]
            settled[frontier] = True
            again: list[IntArray] = []
            for index, (vector, cost) in enumerate(zip(edges, costs, strict=True)):
                reached = codec.step(frontier, vector)
                better = reached[level + cost < dist[reached]]
                if not better.size:
                    continue
                dist[better], parent[better] = level + cost, index
                (again if cost == 0 else buckets.setdefault(level + cost, [])).append(better)
            frontier = np.unique(np.concatenate(again)) if again else _EMPTY
    if not settled[goal]:
        return None
    counts = [0] * len(edges)
    code = goal
    while code:
        index = int(parent[code])
        counts[index] += 1
        code = codec.back(code, edges[index])
    return QuotientPath(int(dist[goal]), tuple(counts))

