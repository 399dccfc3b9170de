r"""Shortest operator multisets for the two models, on grid-index vectors (no PDDL here).

Notation. ``g`` orientations, ``n`` joints ``j1 … jn`` ordered from the hidden link ``l0``.
A state is a vector in ``Z_g^n`` (one ``angle-joint`` value per joint); ``cd(r) =
min(r mod g, g − r mod g)`` is the circular distance of a residue from 0. A *shift*
``[a..b] += c`` adds ``c`` to entries ``a … b`` and stands for ``|c|`` ground operators,
``increase`` if ``c > 0`` and ``decrease`` otherwise.

**Both models are abelian.** Every ground operator adds ``+1`` or ``−1`` (mod g) to a fixed
set of entries, whatever the state, and its precondition (``?a1`` is the current angle of
``?joint``, ``?a2`` its neighbour on the cycle) can always be met by binding ``?a1``/``?a2``.
So a plan's effect is ``Σ_t c_t v_t`` over the distinct transformations ``v_t`` with
integer net counts ``c_t`` (increases minus decreases), in any order, and its length is at
least ``Σ_t |c_t|``; conversely every such ``c`` is a plan of exactly that length.
Transformations listed twice (two ground actions with one effect) merge, since
``|a| + |b| ≥ |a + b|``. Only ``c_t mod g`` matters and the cheapest integer with residue
``r`` has size ``cd(r)``, so with ``d = goal − init``::

    L(d) = min { Σ_t cd(r_t) : r ∈ Z_g^T, Σ_t r_t v_t ≡ d }.

**Basic model.** Each operator changes one joint angle by ±1: ``v_t`` are unit vectors,
the entries are independent and ``L(d) = Σ_i cd(d_i)``.

**Conditional model.** The transformations are the suffixes ``S_i = [i..n]`` (turn
``l_i`` about ``j_i``, i = 1 … n) and the prefixes ``P_m = [1..m]`` (turn ``l_m`` about
``j_{m+1}`` in the exact variant, m = 1 … n−1). The paper variant (Fig. 5 literally)
moves ``[1..i]`` when ``l_{i−1}`` turns about ``j_i`` (its direct effect on ``?joint``
always fires) and ``[1..1]`` when the table ``l0`` turns about ``j1``: prefixes
``m = 1 … n``, and ``P_n = S_1``. So both variants have the same ``2n − 1`` distinct
transformations and the same optimum. With counts ``s_i`` on ``S_i`` and ``p_m`` on
``P_m``, entry ``k`` of the effect is ``Σ_{i≤k} s_i + Σ_{m≥k} p_m``.

*Differences.* Put ``d_0 = d_{n+1} = 0`` and ``e_k = d_k − d_{k−1}`` for ``k = 1 … n+1``
(``Σ e_k = 0``; ``d ↦ e`` is invertible). ``S_i`` changes ``e`` by ``+1`` at node ``i``
and ``−1`` at node ``n+1``; ``P_m`` by ``+1`` at node ``1`` and ``−1`` at node ``m+1``.
So every operator carries a unit between two nodes of a graph with two hubs ``A = 1`` and
``B = n+1``: each inner node ``k = 2 … n`` has one edge to ``B`` (``S_k``) and one to
``A`` (``P_{k−1}``), and ``S_1`` joins ``A`` to ``B``. The constraints read

    inner node k:  s_k − p_{k−1} ≡ e_k        hub A:  s_1 + Σ_{m<n} p_m ≡ e_1

(hub ``B``'s is their negated sum). Write ``ρ_k = p_{k−1}``: then ``s_k = e_k + ρ_k`` and
``s_1 = e_1 − R`` with ``R = Σ_k ρ_k``. Every feasible ``r`` arises from exactly one
``ρ ∈ Z_g^{n−1}``, hence

    L(d) = min_R [ cd(e_1 − R) + F_n(R) ],   F_n(R) = min_{Σ ρ_k ≡ R} Σ_{k=2}^{n} f_k(ρ_k),
    f_k(ρ) = cd(ρ) + cd(e_k + ρ).

``F`` is a cyclic min-plus convolution: ``F_1 = [0, ∞, …]``, ``F_k(R) = min_ρ F_{k−1}(R − ρ)
+ f_k(ρ)``. Each step enumerates all ``g × g`` pairs, so the recursion is exact, not a
bound: ``O(n g²)`` time. Remembering the arg-min ``ρ`` of each step and walking back from
the best ``R`` yields the counts, i.e. an optimal plan.

*Free entries* (a link without a goal angle). Dropping the constraint on ``d_k`` leaves
only ``e_k + e_{k+1}`` constrained: nodes ``k`` and ``k+1`` merge. After merging, inner
super-nodes still have (parallel) edges to both hubs and parallel edges merge as above;
edges inside one super-node do nothing. A super-node of nodes ``a … b`` carries
``E = d_b − d_{a−1}`` and keeps ``S_a`` and ``P_{a−1}``; the hub ``A`` of nodes ``1 … a``
carries ``d_a``. The same recursion then solves the relaxed task; if ``A`` and ``B`` merge
(no goal at all) the empty plan is optimal.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

IntArray = npt.NDArray[np.int64]

#: Larger than any plan length the recursion can meet (n · g ≪ 2^40).
_INFINITY = 1 << 40


@dataclass(frozen=True, slots=True)
class Shift:
    """Add ``amount`` (signed grid steps) to joints ``first … last`` (1-based, inclusive).

    It stands for ``|amount|`` operators; ``first == 1`` is a prefix, ``last == n`` a suffix.
    """

    first: int
    last: int
    amount: int


def circular_distance(value: int, size: int) -> int:
    """``cd``: the number of ±1 steps from 0 to ``value`` on a cycle of ``size``."""
    r = value % size
    return min(r, size - r)


def _signed(value: int, size: int) -> int:
    """The smallest-magnitude integer congruent to ``value`` (ties go up)."""
    r = value % size
    return r if r <= size - r else r - size


def _check(initial: Sequence[int], goal: Sequence[int | None], size: int) -> None:
    if size < 1:
        raise ValueError(f"the angle cycle needs at least one orientation, got {size}")
    if len(initial) != len(goal) or not initial:
        raise ValueError(f"initial has {len(initial)} joints, goal {len(goal)}")


def basic_shifts(initial: Sequence[int], goal: Sequence[int | None], size: int) -> list[Shift]:
    """Optimal moves of the basic model: each joint angle the short way round its cycle."""
    _check(initial, goal, size)
    moves = []
    for i, (start, target) in enumerate(zip(initial, goal, strict=True), start=1):
        if target is not None and (amount := _signed(target - start, size)):
            moves.append(Shift(i, i, amount))
    return moves


def basic_length(initial: Sequence[int], goal: Sequence[int | None], size: int) -> int:
    """The optimal plan length of the basic model: the sum of circular distances."""
    return sum(abs(s.amount) for s in basic_shifts(initial, goal, size))


def _cd(values: IntArray, size: int) -> IntArray:
    r = values % size
    result: IntArray = np.minimum(r, size - r)
    return result


def _hub_recursion(
    hub: IntArray, inner: IntArray, size: int, keep_choices: bool
) -> tuple[IntArray, list[IntArray]]:
    """Row-wise ``min_R cd(hub − R) + F(R)`` over the inner imbalances of each row.

    ``hub`` has shape ``(B,)``, ``inner`` ``(B, m)``. Returns the per-row totals ``(B, g)``
    (indexed by ``R``) and, if asked, each step's arg-min ``ρ`` table ``(B, g)``.
    """
    rows = hub.shape[0]
    rho = np.arange(size, dtype=np.int64)
    before = (rho[:, None] - rho[None, :]) % size  # before[R, ρ] = R − ρ
    cost_rho = _cd(rho, size)[None, :]
    best = np.full((rows, size), _INFINITY, dtype=np.int64)
    best[:, 0] = 0
    choices: list[IntArray] = []
    for k in range(inner.shape[1]):
        step = cost_rho + _cd(inner[:, k : k + 1] + rho[None, :], size)  # f_k(ρ), (B, g)
        table = best[:, before] + step[:, None, :]  # (B, R, ρ)
        if keep_choices:
            choice = table.argmin(axis=2)
            choices.append(choice)
            best = np.take_along_axis(table, choice[:, :, None], axis=2)[:, :, 0]
        else:
            best = table.min(axis=2)
    totals: IntArray = best + _cd(hub[:, None] - rho[None, :], size)
    return totals, choices


def conditional_lengths(differences: npt.ArrayLike, size: int, chunk: int = 8192) -> IntArray:
    """Optimal plan lengths of the conditional model for many ``goal − init`` rows at once.

    ``differences`` has shape ``(B, n)``; every entry is constrained. Used to sweep whole
    state spaces; it runs the same recursion as :func:`conditional_shifts`.
    """
    d = np.asarray(differences, dtype=np.int64) % size
    if d.ndim != 2 or d.shape[1] < 1:
        raise ValueError(f"expected a (rows, joints) array, got shape {d.shape}")
    e = np.diff(d, axis=1, prepend=0)  # e_1 … e_n; e_{n+1} is implied
    out = np.empty(d.shape[0], dtype=np.int64)
    for start in range(0, d.shape[0], chunk):
        part = slice(start, start + chunk)
        totals, _ = _hub_recursion(e[part, 0], e[part, 1:], size, keep_choices=False)
        out[part] = totals.min(axis=1)
    return out


def _super_nodes(goal_diff: Sequence[int | None]) -> tuple[int, list[tuple[int, int]]]:
    """Hub A's imbalance and each inner super-node ``(first node, imbalance)``.

    Nodes are ``1 … n+1``; a free entry ``k`` merges nodes ``k`` and ``k+1``. Returns
    ``(-1, [])`` when the hubs merge (nothing is constrained).
    """
    known = [(k, v) for k, v in enumerate(goal_diff, start=1) if v is not None]
    if not known:
        return -1, []
    hub = known[0][1]
    inner = [
        (lower + 1, upper_value - lower_value)
        for (lower, lower_value), (_, upper_value) in itertools.pairwise(known)
    ]
    return hub, inner


def conditional_shifts(
    initial: Sequence[int], goal: Sequence[int | None], size: int
) -> list[Shift]:
    """Optimal moves of the conditional model (prefix and suffix shifts); ``None`` = free."""
    _check(initial, goal, size)
    n = len(initial)
    diff = [None if t is None else (t - s) % size for s, t in zip(initial, goal, strict=True)]
    hub, inner = _super_nodes(diff)
    if hub < 0:
        return []
    imbalances = np.array([[e for _, e in inner]], dtype=np.int64).reshape(1, len(inner))
    totals, choices = _hub_recursion(np.array([hub]), imbalances, size, keep_choices=True)
    residue = int(totals[0].argmin())
    moves: list[Shift] = []
    total_flow = residue
    for (node, imbalance), choice in zip(reversed(inner), reversed(choices), strict=True):
        rho = int(choice[0, residue])
        residue = (residue - rho) % size
        if amount := _signed(rho, size):
            moves.append(Shift(1, node - 1, amount))  # P_{node-1}
        if amount := _signed(imbalance + rho, size):
            moves.append(Shift(node, n, amount))  # S_node
    if amount := _signed(hub - total_flow, size):
        moves.append(Shift(1, n, amount))  # S_1, the hub-to-hub edge
    moves.reverse()
    return moves


def conditional_length(initial: Sequence[int], goal: Sequence[int | None], size: int) -> int:
    """The optimal plan length of the conditional model."""
    return sum(abs(s.amount) for s in conditional_shifts(initial, goal, size))


def apply_shifts(state: Sequence[int], moves: Sequence[Shift], size: int) -> tuple[int, ...]:
    """The state after ``moves`` (a check for callers and tests)."""
    values = list(state)
    for move in moves:
        for i in range(move.first - 1, move.last):
            values[i] = (values[i] + move.amount) % size
    return tuple(values)
