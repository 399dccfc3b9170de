r"""Optimal plans of commutative tasks: cheapest generator multisets over ``Z_{g_1} × … × Z_{g_n}``.

The class (recognised on the ground task by :mod:`artiplan.exact.commutative`): ``n``
variables, variable ``i`` ranging over a cycle of ``g_i`` values (written ``0 … g_i − 1``
along the cycle); every state, i.e. every assignment, is valid; each distinct operator
effect is a *generator* ``v_t ∈ Z_{g_1} × … × Z_{g_n}`` of cost ``c_t ≥ 0`` that applies in
every state and adds ``v_t`` to it. The goal fixes some variables (the others are free).

**Proof sketch.** (1) *Commutativity*: a plan from ``s`` ends in ``s + Σ v`` in any order,
and every order is applicable, so a plan is a multiset ``n ∈ ℕ^T`` of cost ``Σ n_t c_t``
and, with ``d = goal − init`` on the constrained entries ``C``, the optimum is

    L = min { Σ_t c_t n_t : n ∈ ℕ^T, (Σ_t n_t v_t)_i ≡ d_i for i ∈ C }.

(2) *Projection*: free entries impose nothing, so every ``v_t`` is cut to ``C``; a generator
that becomes 0 is never needed (``c ≥ 0``) and of equal cut vectors only the cheapest is.
(3) *Components*: link two constrained variables when one generator moves both; each
generator lies in one component and each constraint reads one component, so ``L`` is the
sum of the components' optima, each solved alone (0 where ``d`` is already 0 there).
(4) *Interval lines* (the paper's models): if in some order of the component's variables
(all of one size ``g``) every generator is ``k·1_I`` with ``I`` a prefix ``[1..m]`` or a
suffix ``[i..n]``, group the generators by ``I``. The cheapest way to add ``r·1_I`` is a
shortest path ``0 → r`` on the cycle ``Z_g`` with steps ``(k_t, c_t)`` (Dijkstra;
``w_I = cd`` for unit-cost ``±1``), and ``L = min Σ_I w_I(r_I)`` over ``Σ_I r_I 1_I ≡ d`` —
the minimisation of :mod:`artiplan.exact.moves` with ``w_I`` in place of ``cd``, solved
exactly by the same min-plus recursion (:func:`~artiplan.exact.moves.interval_residues`).
The order is found, not assumed: of the supports and their complements the smallest set is
a prefix or suffix whose elements no support separates, so any of its elements ``x`` can
stand first; then every support, complemented when it misses ``x``, must be a prefix: they
form one chain under inclusion, and sorting the variables by how many of them contain each
gives the order (each support is checked to be a prefix or suffix of it).
(5) *Otherwise*: a shortest path from 0 to ``d`` in the Cayley graph of the component's
group (generators as weighted edges) uses each generator some ``n_t`` times and every
multiset is such a path, so its length is ``L``; :mod:`artiplan.exact.quotient` finds it
with memory ``Π g_i``, refused above :data:`~artiplan.exact.quotient.MAX_STATES` (a
:class:`SizeLimitError`, never a long run). A ``d`` that no multiset reaches is
:class:`UnsolvableError`.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from enum import Enum

import numpy as np

from artiplan.errors import SizeLimitError, UnsolvableError
from artiplan.exact.moves import interval_residues
from artiplan.exact.quotient import MAX_STATES, group_size, shortest_counts

#: Larger than any finite cost here (matches :mod:`artiplan.exact.moves`).
INFINITY = 1 << 40


@dataclass(frozen=True, slots=True)
class Generator:
    """A state-independent effect: ``(variable, amount)`` pairs (amounts mod size, ≠ 0)."""

    shift: tuple[tuple[int, int], ...]
    cost: int


class Method(Enum):
    """How one component of a commutative task was solved."""

    NOTHING = "already at the goal"
    INTERVALS = "min-plus DP over prefix/suffix lines"
    QUOTIENT = "uniform-cost search over the group"


@dataclass(frozen=True, slots=True)
class Solution:
    """An optimal multiset: how often each generator is used, its cost, and the methods."""

    cost: int
    counts: tuple[int, ...]
    methods: tuple[Method, ...]


@dataclass(frozen=True, slots=True)
class _Cut:
    """A generator cut to the constrained variables (``index`` into the caller's list)."""

    index: int
    shift: tuple[tuple[int, int], ...]
    cost: int


def _cut(generators: Sequence[Generator], goal: Sequence[int | None]) -> list[_Cut]:
    cheapest: dict[tuple[tuple[int, int], ...], _Cut] = {}
    for index, gen in enumerate(generators):
        shift = tuple((v, k) for v, k in gen.shift if goal[v] is not None)
        best = cheapest.get(shift)
        if shift and (best is None or gen.cost < best.cost):
            cheapest[shift] = _Cut(index, shift, gen.cost)
    return list(cheapest.values())


def _components(constrained: list[int], cuts: list[_Cut]) -> list[tuple[list[int], list[_Cut]]]:
    root = {v: v for v in constrained}

    def find(v: int) -> int:
        while root[v] != v:
            root[v] = root[root[v]]
            v = root[v]
        return v

    for cut in cuts:
        first = find(cut.shift[0][0])
        for v, _ in cut.shift[1:]:
            root[find(v)] = first
    members: dict[int, list[int]] = {}
    for v in constrained:
        members.setdefault(find(v), []).append(v)
    gens: dict[int, list[_Cut]] = {}
    for cut in cuts:
        gens.setdefault(find(cut.shift[0][0]), []).append(cut)
    return [(variables, gens.get(r, [])) for r, variables in members.items()]


def interval_order(
    variables: Sequence[int], supports: Sequence[frozenset[int]]
) -> list[int] | None:
    """An order of ``variables`` making every support a prefix or a suffix, or None."""
    universe = frozenset(variables)
    sets = set(supports)
    if len(universe) == 1:
        return list(variables)
    sides: set[frozenset[int]] = sets | {universe - s for s in sets if universe - s}
    smallest = min(sides, key=lambda side: (len(side), sorted(side)))
    first = min(smallest)
    oriented = sorted({s if first in s else universe - s for s in sets}, key=len)
    if any(not a <= b for a, b in itertools.pairwise(oriented)):
        return None
    depth = {v: sum(v in s for s in oriented) for v in universe}
    order = sorted(universe, key=lambda v: (-depth[v], v))
    position = {v: p for p, v in enumerate(order)}
    for s in sets:
        spots = sorted(position[v] for v in s)
        contiguous = spots[-1] - spots[0] == len(spots) - 1
        if not contiguous or (spots[0] != 0 and spots[-1] != len(order) - 1):
            return None
    return order


def _line(steps: list[tuple[int, int, int]], size: int) -> tuple[list[int], list[tuple[int, int]]]:
    """Cheapest cost of every residue from ``(amount, cost, generator)`` steps, and how."""
    dist = [INFINITY] * size
    back = [(-1, 0)] * size
    dist[0] = 0
    heap = [(0, 0)]
    while heap:
        cost, r = heapq.heappop(heap)
        if cost > dist[r]:
            continue
        for amount, step_cost, gen in steps:
            nxt, total = (r + amount) % size, cost + step_cost
            if total < dist[nxt]:
                dist[nxt], back[nxt] = total, (gen, r)
                heapq.heappush(heap, (total, nxt))
    return dist, back


def _unroll(back: list[tuple[int, int]], residue: int, counts: list[int]) -> None:
    while residue:
        gen, residue = back[residue]
        counts[gen] += 1


def _solve_intervals(
    order: list[int], d: Sequence[int], cuts: list[_Cut], size: int, counts: list[int]
) -> int | None:
    n = len(order)
    position = {v: p for p, v in enumerate(order)}
    steps: dict[tuple[str, int], list[tuple[int, int, int]]] = {}
    for cut in cuts:
        spots = [position[v] for v, _ in cut.shift]
        low, high = min(spots), max(spots)
        key = ("prefix", high + 1) if low == 0 and high < n - 1 else ("suffix", low + 1)
        steps.setdefault(key, []).append((cut.shift[0][1], cut.cost, cut.index))
    lines = {key: _line(line_steps, size) for key, line_steps in steps.items()}
    missing = [0] + [INFINITY] * (size - 1)
    suffix = np.array([lines[("suffix", i)][0] if ("suffix", i) in lines else missing
                       for i in range(1, n + 1)], dtype=np.int64)
    prefix = np.array([lines[("prefix", m)][0] if ("prefix", m) in lines else missing
                       for m in range(1, n)], dtype=np.int64).reshape(n - 1, size)
    found = interval_residues([d[v] for v in order], suffix, prefix, size)
    if found is None:
        return None
    cost, suffix_residues, prefix_residues = found
    for kind, residues in (("suffix", suffix_residues), ("prefix", prefix_residues)):
        for i, r in enumerate(residues, start=1):
            if r:
                _unroll(lines[(kind, i)][1], r, counts)
    return cost


def _solve_quotient(
    variables: list[int], d: Sequence[int], cuts: list[_Cut], sizes: Sequence[int],
    counts: list[int],
) -> int | None:
    local = {v: i for i, v in enumerate(variables)}
    component_sizes = [sizes[v] for v in variables]
    states = group_size(component_sizes)
    if states > MAX_STATES:
        raise SizeLimitError(
            f"{len(variables)} variables move together without a prefix/suffix order; "
            f"their group has {states} states, over the exact search's limit of {MAX_STATES}"
        )
    vectors = []
    for cut in cuts:
        vector = [0] * len(variables)
        for v, k in cut.shift:
            vector[local[v]] = k
        vectors.append(vector)
    path = shortest_counts(
        component_sizes, [d[v] for v in variables], vectors, [c.cost for c in cuts]
    )
    if path is None:
        return None
    for cut, count in zip(cuts, path.counts, strict=True):
        counts[cut.index] += count
    return path.cost


def _is_interval_shaped(cuts: list[_Cut], variables: list[int], sizes: Sequence[int]) -> bool:
    """One size and every generator one amount on its whole support."""
    if len({sizes[v] for v in variables}) != 1:
        return False
    return all(len({k for _, k in cut.shift}) == 1 for cut in cuts)


def solve_group(
    sizes: Sequence[int],
    initial: Sequence[int],
    goal: Sequence[int | None],
    generators: Sequence[Generator],
    names: Sequence[str] | None = None,
) -> Solution:
    """A cheapest multiset of ``generators`` taking ``initial`` to ``goal`` (None: free).

    ``shift`` pairs are sorted by variable; ``names`` name the variables in messages.

    Raises :class:`UnsolvableError` if none exists and :class:`SizeLimitError` if a
    component needs the general search and is too large (see the module docstring).
    """
    d = [0 if t is None else (t - s) % g for s, t, g in zip(initial, goal, sizes, strict=True)]
    constrained = [v for v, t in enumerate(goal) if t is not None]
    counts = [0] * len(generators)
    total, methods = 0, []
    for variables, cuts in _components(constrained, _cut(generators, goal)):
        if not any(d[v] for v in variables):
            methods.append(Method.NOTHING)
            continue
        order = None
        if _is_interval_shaped(cuts, variables, sizes):
            order = interval_order(variables, [frozenset(v for v, _ in c.shift) for c in cuts])
        if order is not None:
            cost = _solve_intervals(order, d, cuts, sizes[variables[0]], counts)
            methods.append(Method.INTERVALS)
        else:
            cost = _solve_quotient(variables, d, cuts, sizes, counts)
            methods.append(Method.QUOTIENT)
        if cost is None:
            listed = ", ".join(names[v] if names else str(v) for v in variables[:4])
            more = ", …" if len(variables) > 4 else ""
            raise UnsolvableError(
                f"no combination of the operators' shifts reaches the goal of {listed}{more}"
            )
        total += cost
    return Solution(total, tuple(counts), tuple(methods))
