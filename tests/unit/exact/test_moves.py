"""The dynamic programme against breadth-first search over the whole group, exhaustively.

States of a chain with n joints and g orientations form Z_g^n; every operator adds a fixed
±vector, so the distance from ``init`` to ``goal`` is the BFS distance from 0 to
``goal − init``. One BFS from 0 therefore gives the optimum of every (init, goal) pair, and
comparing it with the DP on all g^n differences is exhaustive for that size.
"""

from __future__ import annotations

import functools
import itertools
import random

import numpy as np
import numpy.typing as npt
import pytest

from artiplan.exact.moves import (
    Shift,
    apply_shifts,
    basic_length,
    basic_shifts,
    conditional_length,
    conditional_lengths,
    conditional_shifts,
)
from artiplan.model import ArticulatedObject, Configuration, Grid, Side

SIZES = [(n, g) for n in range(1, 6) for g in range(1, 13)]


def exact_generators(n: int) -> list[tuple[int, ...]]:
    """What each physical rotation does to the orientation vector (the model package)."""
    obj = ArticulatedObject.uniform(n)
    zero = Configuration((0,) * n, Grid(1))  # 360 orientations: read +1 off directly
    result = []
    for joint in range(1, n + 1):
        for side in Side:
            if side is Side.UPSTREAM and joint == 1:
                continue
            result.append(zero.rotated(obj, joint, side, 1).orientations)
    return result


def paper_generators(n: int) -> list[tuple[int, ...]]:
    """Fig. 5 literally: ?joint always changes; l0 may turn about j1."""
    result = []
    for i in range(1, n + 1):
        result.append(tuple(int(k >= i) for k in range(1, n + 1)))  # l_i about j_i
        result.append(tuple(int(k <= i) for k in range(1, n + 1)))  # l_{i-1} about j_i
    return result


@functools.cache
def distances(n: int, g: int, variant: str) -> npt.NDArray[np.int64]:
    """BFS distances for one size and transformation set, computed once per test session."""
    if variant == "basic":
        return bfs_distances(n, g, [tuple(int(k == i) for k in range(n)) for i in range(n)])
    gens = exact_generators(n) if variant == "exact" else paper_generators(n)
    return bfs_distances(n, g, gens)


def bfs_distances(n: int, g: int, generators: list[tuple[int, ...]]) -> npt.NDArray[np.int64]:
    """Distance from 0 to every state (indexed in mixed radix, first joint most significant)."""
    digits = np.array(list(itertools.product(range(g), repeat=n)), dtype=np.int64)
    weights = g ** np.arange(n - 1, -1, -1)
    neighbours = [
        ((digits + sign * np.array(v)) % g) @ weights for v in generators for sign in (1, -1)
    ]
    dist = np.full(g**n, -1, dtype=np.int64)
    dist[0] = 0
    frontier = np.array([0])
    depth = 0
    while frontier.size:
        depth += 1
        reached = np.unique(np.concatenate([table[frontier] for table in neighbours]))
        reached = reached[dist[reached] < 0]
        dist[reached] = depth
        frontier = reached
    assert (dist >= 0).all(), "the operators do not generate the whole group"
    return dist


def all_states(n: int, g: int) -> npt.NDArray[np.int64]:
    return np.array(list(itertools.product(range(g), repeat=n)), dtype=np.int64)


def test_the_two_variants_have_the_same_transformations() -> None:
    for n in range(1, 8):
        assert set(exact_generators(n)) == set(paper_generators(n))


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["exact", "paper"])
def test_conditional_dp_equals_bfs_on_every_pair(variant: str) -> None:
    for n, g in SIZES:
        dist = distances(n, g, variant)
        assert (conditional_lengths(all_states(n, g), g) == dist).all(), (n, g)


def test_basic_dp_equals_bfs_on_every_pair() -> None:
    for n, g in SIZES:
        dist = distances(n, g, "basic")
        lengths = [basic_length((0,) * n, tuple(int(x) for x in d), g) for d in all_states(n, g)]
        assert (np.array(lengths) == dist).all(), (n, g)


def _index(diff: list[int], g: int) -> int:
    return int(np.array(diff) @ (g ** np.arange(len(diff) - 1, -1, -1)))


def test_reconstructed_moves_reach_the_goal_in_the_optimal_number() -> None:
    rng = random.Random(20261214)
    for n, g in SIZES:
        dist = distances(n, g, "exact")
        for _ in range(40):
            initial = [rng.randrange(g) for _ in range(n)]
            goal = [rng.randrange(g) for _ in range(n)]
            moves = conditional_shifts(initial, goal, g)
            assert apply_shifts(initial, moves, g) == tuple(goal)
            diff = [(b - a) % g for a, b in zip(initial, goal, strict=True)]
            assert sum(abs(m.amount) for m in moves) == dist[_index(diff, g)]
            assert all(m.first == 1 or m.last == n for m in moves)
            assert conditional_length(initial, goal, g) == dist[_index(diff, g)]


def test_free_links_take_the_best_goal_completion() -> None:
    rng = random.Random(7)
    for n, g in [(3, 5), (4, 6), (5, 4), (4, 12)]:
        dist = distances(n, g, "paper")
        states = all_states(n, g)
        for _ in range(60):
            initial = [rng.randrange(g) for _ in range(n)]
            goal = [rng.randrange(g) if rng.random() < 0.5 else None for _ in range(n)]
            moves = conditional_shifts(initial, goal, g)
            reached = apply_shifts(initial, moves, g)
            assert all(t is None or t == r for t, r in zip(goal, reached, strict=True))
            match = np.ones(len(states), dtype=bool)
            for k, t in enumerate(goal):
                if t is not None:
                    match &= states[:, k] == t
            best = dist[((states[match] - np.array(initial)) % g) @ (g ** np.arange(n - 1, -1, -1))]
            assert sum(abs(m.amount) for m in moves) == best.min()


def test_basic_moves_go_the_short_way_and_skip_free_joints() -> None:
    assert basic_shifts([0, 1, 2], [3, None, 2], 12) == [Shift(1, 1, 3)]
    assert basic_shifts([0], [9], 12) == [Shift(1, 1, -3)]
    assert conditional_shifts([0, 0], [None, None], 4) == []


def test_whole_chain_rotation_is_one_shift() -> None:
    assert conditional_shifts([0, 0, 0, 0], [1, 1, 1, 1], 12) == [Shift(1, 4, 1)]
    assert conditional_shifts([0, 0, 0], [2, 2, 0], 12) == [Shift(1, 2, 2)]
