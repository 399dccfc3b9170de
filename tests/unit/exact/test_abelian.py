"""The group solver against uniform-cost search over the whole state space, on random
generator sets: interval-shaped ones with any costs and signs (the min-plus DP), general
ones (the search in the quotient), free entries, zero costs, unreachable goals."""

from __future__ import annotations

import heapq
import itertools
import random

import numpy as np
import pytest

from artiplan.errors import SizeLimitError, UnsolvableError
from artiplan.exact.abelian import Generator, Method, interval_order, solve_group
from artiplan.exact.moves import conditional_length, interval_residues


def brute_force(
    sizes: list[int], initial: list[int], goal: list[int | None], gens: list[Generator]
) -> int | None:
    """Dijkstra over every state, no commutativity assumed."""
    start = tuple(initial)
    dist = {start: 0}
    heap = [(0, start)]
    while heap:
        cost, state = heapq.heappop(heap)
        if cost > dist[state]:
            continue
        if all(t is None or state[i] == t for i, t in enumerate(goal)):
            return cost
        for gen in gens:
            nxt = list(state)
            for v, k in gen.shift:
                nxt[v] = (nxt[v] + k) % sizes[v]
            key = tuple(nxt)
            if cost + gen.cost < dist.get(key, 1 << 60):
                dist[key] = cost + gen.cost
                heapq.heappush(heap, (cost + gen.cost, key))
    return None


def intervals(n: int, g: int, rng: random.Random) -> list[Generator]:
    """A random subset of ±prefixes and ±suffixes with random costs, on shuffled variables."""
    order = rng.sample(range(n), n)
    supports = [order[i:] for i in range(n)] + [order[: m + 1] for m in range(n - 1)]
    gens = []
    for support in supports:
        for sign in (1, -1):
            if rng.random() < 0.75:
                shift = tuple(sorted((v, sign % g) for v in support))
                gens.append(Generator(shift, rng.randint(0, 3)))
    return gens


def general(n: int, g: int, rng: random.Random) -> list[Generator]:
    gens = []
    for _ in range(rng.randint(1, 2 * n)):
        support = sorted(rng.sample(range(n), rng.randint(1, n)))
        gens.append(Generator(tuple((v, rng.randrange(1, g)) for v in support), rng.randint(0, 3)))
    return gens


def check(sizes: list[int], initial: list[int], goal: list[int | None],
          gens: list[Generator]) -> set[Method]:
    expected = brute_force(sizes, initial, goal, gens)
    if expected is None:
        with pytest.raises(UnsolvableError):
            solve_group(sizes, initial, goal, gens)
        return set()
    solution = solve_group(sizes, initial, goal, gens)
    assert solution.cost == expected
    assert sum(c * gen.cost for c, gen in zip(solution.counts, gens, strict=True)) == expected
    state = list(initial)
    for count, gen in zip(solution.counts, gens, strict=True):
        for v, k in gen.shift:
            state[v] = (state[v] + count * k) % sizes[v]
    assert all(t is None or state[i] == t for i, t in enumerate(goal))
    return set(solution.methods)


@pytest.mark.parametrize("seed", range(4))
def test_the_optimum_equals_uniform_cost_search(seed: int) -> None:
    rng = random.Random(seed)
    used: set[Method] = set()
    for _ in range(60):
        n, g = rng.randint(1, 4), rng.randint(2, 7)
        initial = [rng.randrange(g) for _ in range(n)]
        goal = [rng.randrange(g) if rng.random() < 0.8 else None for _ in range(n)]
        gens = intervals(n, g, rng) if rng.random() < 0.5 else general(n, g, rng)
        used |= check([g] * n, initial, goal, gens)
    assert {Method.INTERVALS, Method.QUOTIENT} <= used


def test_mixed_cycle_lengths_take_the_general_search_until_projection_splits_them() -> None:
    sizes = [3, 4, 5]
    gens = [Generator(((0, 1), (1, 1)), 1), Generator(((1, 3), (2, 1)), 2),
            Generator(((0, 2),), 1), Generator(((2, 4),), 1)]
    assert check(sizes, [0, 0, 0], [2, 3, 4], gens) == {Method.QUOTIENT}
    # With the middle variable free, the cut generators fall apart into two single-variable
    # components, each a line of its own.
    assert check(sizes, [1, 2, 3], [0, None, 1], gens) == {Method.INTERVALS}


def test_the_weighted_recursion_with_cd_tables_is_the_unit_cost_dp() -> None:
    for n, g in [(1, 5), (2, 4), (3, 6), (4, 3)]:
        r = np.arange(g, dtype=np.int64)
        table = np.minimum(r, g - r)  # cd, the unit-cost line
        for d in itertools.product(range(g), repeat=n):
            found = interval_residues(list(d), np.tile(table, (n, 1)),
                                      np.tile(table, (n - 1, 1)), g)
            assert found is not None and found[0] == conditional_length([0] * n, list(d), g)


def fits(order: list[int], supports: list[frozenset[int]]) -> bool:
    spots = {v: p for p, v in enumerate(order)}
    for s in supports:
        places = sorted(spots[v] for v in s)
        contiguous = places[-1] - places[0] == len(s) - 1
        if not contiguous or (places[0] != 0 and places[-1] != len(order) - 1):
            return False
    return True


def test_interval_orders_are_found_or_refused() -> None:
    rng = random.Random(5)
    for n in range(2, 9):
        order = rng.sample(range(n), n)
        supports = [frozenset(order[i:]) for i in range(1, n)] + [frozenset(order[:2])]
        found = interval_order(list(range(n)), supports)
        assert found is not None and fits(found, supports)
    for supports in ([frozenset({1}), frozenset({0, 1, 2, 3}), frozenset({0})],
                     [frozenset({1, 2})]):
        found = interval_order([0, 1, 2, 3], supports)
        assert found is not None and fits(found, supports)
    ring = [frozenset({0, 1}), frozenset({1, 2}), frozenset({0, 2})]
    assert interval_order([0, 1, 2], ring) is None
    # Three disjoint sets covering four variables: one of them sits in the middle.
    assert interval_order([0, 1, 2, 3], [frozenset({0}), frozenset({3}), frozenset({1, 2})]) is None


def test_no_plan_and_too_large_are_told_apart() -> None:
    with pytest.raises(UnsolvableError, match="no combination"):
        solve_group([4, 4], [0, 0], [1, 0], [Generator(((0, 2),), 1)], names=["x", "y"])
    ring = [Generator(((v, 1), ((v + 1) % 8, 1)), 1) for v in range(8)]
    with pytest.raises(SizeLimitError, match="over the exact search's limit"):
        solve_group([36] * 8, [0] * 8, [1] * 8, ring)
    # The same generators with nothing to do need no search at all.
    assert solve_group([36] * 8, [0] * 8, [0] * 8, ring).cost == 0
