"""Approximate reasonable orderings (Hoffmann, Porteous and Sebastia, JAIR 2004), and the
landmark graph LAMA searches with: RHW landmarks plus these orderings.

A → B is reasonable when B *interferes* with A — A cannot be achieved while B holds — so
achieving B first would only mean undoing it: A and B are mutex (values of one SAS+
variable), or every achiever of A adds a fact mutex with B, or every achiever of A deletes
B. The pairs tried are Fast Downward's approximation: every other fact landmark before a
goal landmark B; for another landmark B, the landmarks ordered (naturally or more strongly)
before something B is greedy-necessary for, and their ancestors. A reasonable ordering
against an existing stronger one in the other direction is not added (it would only make a
cycle).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

from artiplan.grounding.invariants import sas_variables
from artiplan.grounding.task import Task
from artiplan.search.landmarks.graph import LandmarkGraph, Ordering, OrderingKind
from artiplan.search.landmarks.rhw import rhw_graph


class _Interference:
    """Whether one fact landmark interferes with another (cached per landmark)."""

    def __init__(self, task: Task, graph: LandmarkGraph, var_of: dict[int, int]) -> None:
        self.task = task
        self.graph = graph
        self.var_of = var_of
        self._shared: dict[int, tuple[int, int]] = {}

    def mutex(self, a: int, b: int) -> bool:
        """Two facts that are different values of one SAS+ variable."""
        var = self.var_of.get(a)
        return a != b and var is not None and var == self.var_of.get(b)

    def shared_effects(self, index: int) -> tuple[int, int]:
        """The facts every achiever of landmark ``index`` adds, and those every one deletes
        (unconditionally)."""
        found = self._shared.get(index)
        if found is None:
            ops = self.task.operators
            achievers = self.graph.landmarks[index].achievers
            adds = deletes = -1 if achievers else 0
            for i in achievers:
                adds &= ops[i].add
                deletes &= ops[i].delete
            found = self._shared[index] = (adds, deletes)
        return found

    def interferes(self, a_index: int, b_index: int) -> bool:
        """Whether B (landmark ``b_index``) holding makes achieving A impossible."""
        a = self.graph.landmarks[a_index].facts[0]
        b = self.graph.landmarks[b_index].facts[0]
        if self.mutex(a, b):
            return True
        adds, deletes = self.shared_effects(a_index)
        if deletes >> b & 1:
            return True
        while adds:
            low = adds & -adds
            adds ^= low
            e = low.bit_length() - 1
            if e not in (a, b) and self.mutex(e, b):
                return True
        return False


def _ancestors(index: int, parents: list[dict[int, OrderingKind]], into: set[int]) -> None:
    """Add every landmark ordered (naturally or more strongly) before ``index``."""
    stack = [index]
    while stack:
        node = stack.pop()
        for parent, kind in parents[node].items():
            if kind >= OrderingKind.NATURAL and parent not in into:
                into.add(parent)
                stack.append(parent)


def add_reasonable_orders(
    task: Task, graph: LandmarkGraph, var_of: dict[int, int],
    deadline: float | None = None, clock: Callable[[], float] = time.process_time,
) -> LandmarkGraph:
    """``graph`` with the approximate reasonable orderings added (those found by
    ``deadline``, a reading of ``clock``)."""
    count = len(graph.landmarks)
    kinds: dict[tuple[int, int], OrderingKind] = {
        (o.before, o.after): o.kind for o in graph.orderings}
    children: list[dict[int, OrderingKind]] = [{} for _ in range(count)]
    parents: list[dict[int, OrderingKind]] = [{} for _ in range(count)]
    for o in graph.orderings:
        children[o.before][o.after] = o.kind
        parents[o.after][o.before] = o.kind
    check = _Interference(task, graph, var_of)
    simple = [not lm.disjunctive for lm in graph.landmarks]
    for b, lm in enumerate(graph.landmarks):
        if not simple[b]:
            continue
        if deadline is not None and clock() > deadline:
            break
        if lm.goal:
            candidates: set[int] = set(range(count))
        else:
            candidates = set()
            for child, kind in children[b].items():
                if kind < OrderingKind.GREEDY_NECESSARY:
                    continue
                for parent, parent_kind in parents[child].items():
                    if parent != b and simple[parent] and parent_kind >= OrderingKind.NATURAL:
                        candidates.add(parent)
                        _ancestors(parent, parents, candidates)
        for a in sorted(candidates):
            if a == b or not simple[a] or (a, b) in kinds or (b, a) in kinds:
                continue
            if check.interferes(a, b):
                kinds[(a, b)] = OrderingKind.REASONABLE
    orderings = tuple(sorted(Ordering(a, b, kind) for (a, b), kind in kinds.items()))
    return replace(graph, orderings=orderings)


def lama_landmarks(
    task: Task,
    deadline: float | None = None,
    clock: Callable[[], float] = time.process_time,
    *,
    reasonable: bool = True,
) -> LandmarkGraph:
    """RHW landmarks with their orderings and (``reasonable``) the reasonable ones, as LAMA's
    ``lm_reasonable_orders_hps(lm_rhw())``; back-chaining and the orderings stop at
    ``deadline`` (fewer landmarks and orderings, all of them sound)."""
    variables = sas_variables(task)
    graph, _ = rhw_graph(task, variables, deadline, clock)
    if not reasonable:
        return graph
    var_of = {f: i for i, var in enumerate(variables) for f in var.facts}
    return add_reasonable_orders(task, graph, var_of, deadline, clock)
