r"""Shortest operator multisets for the two models, on grid-index vectors (no PDDL here).

Notation. ``g`` orientations, ``n`` joints ``j1 … jn`` ordered from the hidden link ``l0``.
A state is a vector in ``Z_g^n`` (one ``angle-joint`` value per joint); ``cd(r) =
min(r mod g, g − r mod g)`` is the circular distance of a residue from 0. A *shift*
``[a..b] += c`` adds ``c`` to entries ``a … b`` and stands for ``|c|`` ground operators,
``increase`` if ``c > 0`` and ``decrease`` otherwise.

**Both models are abelian.** Every reachable state gives each joint exactly one angle (the
initial state does, and each update deletes the old angle and adds its neighbour), so the
cascade's ``when`` fires exactly once per affected joint and every ground operator adds
``+1`` or ``−1`` (mod g) to a fixed set of entries, whatever the state. Its precondition
(``?a1`` the current angle of ``?joint``, ``?a2`` its neighbour on the cycle; the static
``connected``/inequality parts hold or fail independently of the state) is met in every
state by binding ``?a1``/``?a2`` to the current values.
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

``F_n`` is the cyclic min-plus convolution ``f_2 ⊕ … ⊕ f_n`` with ``(a ⊕ b)(R) = min_ρ
a(ρ) + b(R − ρ)``. Each ``⊕`` enumerates all ``g × g`` pairs, so ``F_n`` is computed
exactly, not bounded; as ``⊕`` is associative and commutative we reduce the tables in a
balanced binary tree (``O(n g²)`` work in ``O(log n)`` vectorised steps). Splitting the
best ``R`` back down the tree (an arg-min of each ``⊕`` at the residue it must produce)
gives each ``ρ_k``, hence all counts ``s``, ``p``: an optimal plan.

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

#: Entries per temporary min-plus table (bounds memory on large batches).
_CHUNK = 1 << 22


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


def _signed_array(values: IntArray, size: int) -> IntArray:
    r = values % size
    result: IntArray = np.where(r <= size - r, r, r - size)
    return result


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


def _pair_up(tables: IntArray, size: int, infinity: int) -> IntArray:
    """Min-plus convolve tables ``2t`` and ``2t+1`` of every row.

    ``tables`` has shape ``(B, 2p, g)``. Returns the ``(B, p, g)`` convolutions ``C(R) =
    min_ρ left(ρ) + right(R − ρ)``; :func:`_split` recovers an arg-min where needed.
    """
    rows, width, _ = tables.shape
    rho = np.arange(size)
    left, right = tables[:, 0::2], tables[:, 1::2]
    # right(R − ρ) as a strided view, no gather: with u(x) = right(−x) doubled, row
    # r = g−1−R of the sliding windows over u[1:] is u(ρ − R) = right(R − ρ) for ρ = 0…g−1.
    mirrored = right[:, :, (-rho) % size]
    doubled = np.concatenate([mirrored, mirrored], axis=2)[:, :, 1:]
    windows = np.lib.stride_tricks.sliding_window_view(doubled, size, axis=2)  # (B, p, r, ρ)
    combined = np.empty_like(left)
    step = max(1, _CHUNK // (rows * size * size))  # bound the (B, p, g, g) temporary
    for start in range(0, width // 2, step):
        part = slice(start, start + step)
        combined[:, part] = (left[:, part, None, :] + windows[:, part]).min(axis=3)[:, :, ::-1]
    np.minimum(combined, infinity, out=combined)
    return combined


def _split(tables: IntArray, residues: IntArray, size: int) -> IntArray:
    """Undo one :func:`_pair_up` of row 0: the best ``(left ρ, right R − ρ)`` per residue."""
    left, right = tables[0, 0::2], tables[0, 1::2]
    pairs = np.arange(residues.size)[:, None]
    rho = np.arange(size)[None, :]
    taken = (left[pairs[:, 0]] + right[pairs, (residues[:, None] - rho) % size]).argmin(axis=1)
    return np.stack([taken, (residues - taken) % size], axis=1).reshape(-1)


def _reduce(
    f: IntArray, bound: int, size: int
) -> tuple[IntArray, list[IntArray]]:
    """The min-plus convolution of the ``m`` tables of every row, and each level's input.

    ``f`` has shape ``(B, m, g)``; entries at or above the chosen dtype's infinity mean
    "impossible". ``bound`` is an upper bound on any finite total, which picks the dtype:
    int32 halves the memory traffic when it fits. The tables are reduced pairwise in a
    balanced tree (commutative and associative), so the work stays ``O(m g²)`` in
    ``O(log m)`` array operations.
    """
    rows, count, _ = f.shape
    small = bound < 1 << 28
    dtype, infinity = (np.int32, 1 << 29) if small else (np.int64, _INFINITY)
    width = 1 << max(0, (count - 1).bit_length()) if count else 1
    tables = np.full((rows, width, size), infinity, dtype=dtype)
    tables[:, :, 0] = 0  # padding: the identity of min-plus convolution
    tables[:, :count] = np.minimum(f, infinity)
    levels: list[IntArray] = []
    while tables.shape[1] > 1:
        levels.append(tables)
        tables = _pair_up(tables, size, infinity)
    root: IntArray = tables[:, 0].astype(np.int64)
    root[root >= infinity] = _INFINITY
    return root, levels


def _hub_recursion(hub: IntArray, inner: IntArray, size: int) -> tuple[IntArray, list[IntArray]]:
    """Row-wise ``cd(hub − R) + F(R)`` for every ``R``, and each level's input tables.

    ``hub`` has shape ``(B,)``, ``inner`` ``(B, m)``. ``F`` is the min-plus convolution of
    the inner nodes' ``f_k`` (see :func:`_reduce`).
    """
    count = inner.shape[1]
    rho = np.arange(size, dtype=np.int64)
    f = _cd(rho, size) + _cd(inner[:, :, None] + rho, size)  # f_k(ρ)
    # Any finite total is at most (m + 1) g.
    root, levels = _reduce(f, (count + 1) * size, size)
    totals: IntArray = root + _cd(hub[:, None] - rho[None, :], size)
    return totals, levels


def _unwind(levels: list[IntArray], total_flow: int, size: int) -> IntArray:
    """Each inner node's ``ρ_k`` under the best total ``R`` (arg-mins down the tree)."""
    residues = np.array([total_flow], dtype=np.int64)
    for tables in reversed(levels):  # split each table's residue between its two halves
        residues = _split(tables, residues, size)
    return residues


def interval_residues(
    difference: Sequence[int], suffix: IntArray, prefix: IntArray, size: int
) -> tuple[int, list[int], list[int]] | None:
    """The cheapest residues on the interval lines ``S_i = [i..n]`` and ``P_m = [1..m]``.

    The recursion above with a cost table per line instead of ``cd``: ``suffix[i − 1][r]``
    is the cost of adding ``r`` (mod g) to entries ``i … n``, ``prefix[m − 1][r]`` that of
    adding ``r`` to ``1 … m`` (m < n); any entry ``≥ 2^40`` means impossible, row 0 of
    every table must be ``0``. ``f_k(ρ) = prefix_{k−1}(ρ) + suffix_k(e_k + ρ)`` and the hub
    edge costs ``suffix_1(e_1 − R)``; the minimisation is the same, so the result is exact
    for any such tables (a missing line is the table ``0, ∞, …, ∞``). Every entry of
    ``difference`` is constrained. Returns ``(cost, suffix residues, prefix residues)``,
    or None if no combination of the lines reaches ``difference``.
    """
    n = len(difference)
    d = np.asarray(difference, dtype=np.int64) % size
    e = np.diff(d, prepend=0)
    rho = np.arange(size, dtype=np.int64)
    suffix = np.minimum(np.asarray(suffix, dtype=np.int64), _INFINITY)
    prefix = np.minimum(np.asarray(prefix, dtype=np.int64), _INFINITY).reshape(n - 1, size)
    f = prefix + suffix[1:][np.arange(n - 1)[:, None], (e[1:, None] + rho) % size]
    finite = [int(t[t < _INFINITY].max()) for t in (*suffix, *prefix)]
    root, levels = _reduce(f[None], sum(finite) + 1, size)
    totals = root[0] + suffix[0][(e[0] - rho) % size]
    total_flow = int(totals.argmin())
    if totals[total_flow] >= _INFINITY:
        return None
    flows = _unwind(levels, total_flow, size)[: n - 1]
    suffix_residues = [int(e[0] - total_flow) % size]
    suffix_residues += [int(r) for r in (e[1:] + flows) % size]
    return int(totals[total_flow]), suffix_residues, [int(r) for r in flows]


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
        totals, _ = _hub_recursion(e[part, 0], e[part, 1:], size)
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
    totals, levels = _hub_recursion(np.array([hub]), imbalances, size)
    total_flow = int(totals[0].argmin())
    residues = _unwind(levels, total_flow, size)
    nodes = np.array([node for node, _ in inner], dtype=np.int64)
    rho = residues[: nodes.size]
    prefix = _signed_array(rho, size)  # on P_{node-1}
    suffix = _signed_array(np.array([e for _, e in inner], dtype=np.int64) + rho, size)  # S_node
    at = nodes.tolist()
    moves = [
        *(Shift(1, node - 1, a) for node, a in zip(at, prefix.tolist(), strict=True) if a),
        *(Shift(node, n, a) for node, a in zip(at, suffix.tolist(), strict=True) if a),
    ]
    if amount := _signed(hub - total_flow, size):
        moves.append(Shift(1, n, amount))  # S_1, the hub-to-hub edge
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
