"""Optimal plans of 3D chains (docs/explanation/spatial.md), the benchmark's
reference lengths.

The planar min-plus programme does not carry over: rotations in space do not commute, so
the order of moves matters. Two exact methods remain:

- **Breadth-first search** over all 24ⁿ configurations, for either model and n ≤
  :data:`MAX_BFS_JOINTS` (331 776 states at n = 4), one level at a time on integer codes
  with numpy: a configuration is ``Σ R_k · 24^(k−1)`` over its absolute orientations.
- **Per-joint distances** for ``basic3d``, any n: each of its operators changes exactly one
  joint's rotation by one quarter turn (left-multiplication in the upstream link's frame)
  and no other, so a plan needs at least the Cayley distance d(rel_goal · rel_initᵀ) per
  joint, and the shortest words per joint, in any order, achieve that sum.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING

from artiplan.errors import InputError, UnsolvableError
from artiplan.formulations import Model, spatial_formulation
from artiplan.model import AxisFrame, Side, SpatialConfiguration, SpatialTurn
from artiplan.model.rotations import CUBE_GROUP, IDENTITY, INVERSE, PRODUCT, QuarterTurn
from artiplan.plan import Plan

if TYPE_CHECKING:
    import numpy as np

    from artiplan.instances import SpatialInstance

#: The largest chain breadth-first search takes (24⁴ states; 24⁵ would be 8 million).
MAX_BFS_JOINTS = 4
_SIZE = len(CUBE_GROUP)


@dataclass(frozen=True, slots=True)
class SpatialOptimum:
    """A shortest plan, and how optimality is known (``bfs`` or ``per-joint``)."""

    plan: Plan
    method: str

    @property
    def length(self) -> int:
        """The optimal plan length."""
        return len(self.plan)


def quarter_turn_words() -> dict[int, tuple[QuarterTurn, ...]]:
    """For each rotation g, a shortest sequence of quarter turns whose product is g (the
    first turn applied first)."""
    words: dict[int, tuple[QuarterTurn, ...]] = {IDENTITY: ()}
    queue = deque([IDENTITY])
    while queue:
        a = queue.popleft()
        for turn in QuarterTurn:
            b = PRODUCT[turn.rotation][a]
            if b not in words:
                words[b] = (*words[a], turn)
                queue.append(b)
    return words


def _plan(instance: SpatialInstance, turns: list[SpatialTurn]) -> Plan:
    made = spatial_formulation(instance.model)
    config, steps = instance.initial, []
    for turn in turns:
        steps.append(made.encode_step(instance.obj, config, turn))
        config = config.turned(instance.obj, turn)
    if config != instance.goal:
        raise AssertionError("the optimal turns do not reach the goal")  # a bug, not input
    return Plan(tuple(steps))


def per_joint_optimum(instance: SpatialInstance) -> SpatialOptimum:
    """The optimum of a ``basic3d`` task, any size (see the module docstring)."""
    if instance.model is not Model.BASIC3D:
        raise InputError("per-joint distances are exact for basic3d only")
    words = quarter_turn_words()
    turns = [
        SpatialTurn(i, Side.DOWNSTREAM, q)
        for i, (a, b) in enumerate(zip(instance.initial.relative, instance.goal.relative,
                                       strict=True), start=1)
        for q in words[PRODUCT[b][INVERSE[a]]]
    ]
    return SpatialOptimum(_plan(instance, turns), "per-joint")


def upper_bound(instance: SpatialInstance) -> int:
    """The length of the per-joint plan of the same task: the ``basic3d`` optimum, and an
    upper bound for ``conditional3d``, whose moves include every ``basic3d`` motion."""
    words = quarter_turn_words()
    return sum(len(words[PRODUCT[b][INVERSE[a]]])
               for a, b in zip(instance.initial.relative, instance.goal.relative, strict=True))


def _tables() -> np.ndarray:
    """[0]: the product table; [1][h, q]: the table-frame index of H·Q·Hᵀ."""
    import numpy as np

    product = np.array(PRODUCT, dtype=np.int64)
    frames = np.array([[PRODUCT[PRODUCT[h][q]][INVERSE[h]] for q in range(_SIZE)]
                       for h in range(_SIZE)], dtype=np.int64)
    return np.stack([product, frames])


@dataclass(frozen=True)
class _Space:
    """The configuration graph of a model's moves on a chain, on integer codes."""

    moves: tuple[SpatialTurn, ...]
    joints: int
    tables: np.ndarray

    def successors(self, codes: np.ndarray, move: SpatialTurn) -> np.ndarray:
        """The codes after ``move`` from every configuration in ``codes``."""
        import numpy as np

        digits = [(codes // _SIZE**k) % _SIZE for k in range(self.joints)]
        if move.side is Side.DOWNSTREAM:
            moving = range(move.joint, self.joints + 1)
        else:
            moving = range(1, move.joint)
        if move.frame is AxisFrame.TABLE:
            world = np.full(codes.shape, move.turn.rotation)
        else:  # the held link's axes, named in the table frame per configuration
            held = digits[move.held - 1] if move.held else np.zeros_like(codes)
            world = self.tables[1][held, move.turn.rotation]
        out = codes.copy()
        for k in moving:
            new = self.tables[0][world, digits[k - 1]]
            out += (new - digits[k - 1]) * _SIZE ** (k - 1)
        return out

    def search(self, start: int, goal: int) -> np.ndarray:
        """Level by level from ``start`` until ``goal``: the move that first reached each
        state (−1: not reached; ``len(moves)``: the start)."""
        import numpy as np

        via = np.full(_SIZE**self.joints, -1, dtype=np.int16)
        via[start] = len(self.moves)
        frontier = np.array([start], dtype=np.int64)
        while via[goal] < 0 and frontier.size:
            reached = []
            for index, move in enumerate(self.moves):
                nxt = self.successors(frontier, move)
                fresh = np.unique(nxt[via[nxt] < 0])
                via[fresh] = index
                reached.append(fresh)
            frontier = np.unique(np.concatenate(reached))
        return via

    def path(self, via: np.ndarray, start: int, goal: int) -> list[SpatialTurn]:
        """The moves from ``start`` to ``goal`` that :meth:`search` recorded."""
        import numpy as np

        # Each move's inverse is the opposite turn on the same side; the held side (and so
        # the held link's frame) is unchanged by the move, so it undoes it in either frame.
        turns, code = [], goal
        while code != start:
            move = self.moves[int(via[code])]
            turns.append(move)
            back = SpatialTurn(move.joint, move.side, move.turn.inverse, move.frame)
            code = int(self.successors(np.array([code], dtype=np.int64), back)[0])
        return turns[::-1]


def _code(config: SpatialConfiguration) -> int:
    return sum(r * _SIZE**k for k, r in enumerate(config.orientations))


def bfs_optimum(instance: SpatialInstance) -> SpatialOptimum:
    """The optimum by breadth-first search over all configurations (n ≤ 4)."""
    n = instance.obj.joints
    if n > MAX_BFS_JOINTS:
        raise InputError(f"breadth-first search takes at most {MAX_BFS_JOINTS} joints "
                         f"(24^{n} states), got {n}")
    space = _Space(spatial_formulation(instance.model).moves(n), n, _tables())
    start, goal = _code(instance.initial), _code(instance.goal)
    via = space.search(start, goal)
    if via[goal] < 0:
        raise UnsolvableError("the goal configuration is unreachable")  # never, for a group
    return SpatialOptimum(_plan(instance, space.path(via, start, goal)), "bfs")


def spatial_optimum(instance: SpatialInstance) -> SpatialOptimum | None:
    """The best exact method for ``instance``, or None when none applies (a
    ``conditional3d`` chain of more than :data:`MAX_BFS_JOINTS` joints)."""
    if instance.model is Model.BASIC3D:
        return per_joint_optimum(instance)
    if instance.obj.joints <= MAX_BFS_JOINTS:
        return bfs_optimum(instance)
    return None
