"""Sum of atomic projections: each SAS+ variable's distance to its goal value.

The SAS+ variables come from :mod:`artiplan.grounding.invariants`. For each variable with a
goal value the domain transition graph (every effect that changes its value, other
conditions ignored, each transition costing its cheapest operator) gives a goal distance
per value, in operator costs (steps on a unit-cost task); the heuristic is the sum over goal
variables plus one per unsatisfied goal literal outside every goal variable. Under that sum the
value of a state is LINEAR in its true facts: one evaluation is a few big-int ANDs and
popcounts. Inadmissible when one operator changes several variables (the conditional
model); exact when every operator changes one (the basic one).
"""

from __future__ import annotations

import heapq

from artiplan.grounding.invariants import Variable, sas_variables
from artiplan.grounding.task import Task, bits
from artiplan.search.heuristics.base import NoPreferredOperators

#: A weight meaning "this value can never reach the goal value": a dead end.
DEAD = 1 << 40


def _transitions(task: Task, variables: list[Variable]) -> list[dict[int, dict[int, int]]]:
    """Predecessors of every variable's domain transition graph: fact -> {source: cost}.

    A transition costs the cheapest operator that makes it (an effect group's effects cost
    the cheapest operator owning the group). One pass over the operators and the shared
    effect groups for all variables.
    """
    preds: list[dict[int, dict[int, int]]] = [{f: {} for f in v.facts} for v in variables]
    var_of = {f: i for i, v in enumerate(variables) for f in v.facts}
    watched = 0
    for v in variables:
        watched |= v.mask

    def unit(pre: int, add: int, cost: int) -> None:
        for target in bits(add & watched):
            i = var_of[target]
            req = pre & variables[i].mask
            sources = preds[i][target]
            for s in bits(req) if req else variables[i].facts:
                if s != target and cost < sources.get(s, DEAD):
                    sources[s] = cost

    group_cost: dict[int, int] = {}
    groups = {}
    for op in task.operators:
        unit(op.pre, op.add, op.cost)
        for group in op.groups:
            groups[id(group)] = group
            group_cost[id(group)] = min(op.cost, group_cost.get(id(group), DEAD))
    for key, group in groups.items():
        for eff in group.effects():
            unit(eff.pre, eff.add, group_cost[key])
    return preds


def _distances(target: int, preds: dict[int, dict[int, int]]) -> dict[int, int]:
    """Cheapest cost from every value to ``target`` (Dijkstra backwards over the DTG)."""
    distance = {target: 0}
    heap = [(0, target)]
    while heap:
        d, f = heapq.heappop(heap)
        if d > distance[f]:
            continue
        for src, cost in preds[f].items():
            if d + cost < distance.get(src, DEAD):
                distance[src] = d + cost
                heapq.heappush(heap, (d + cost, src))
    return distance


class ProjectionSum(NoPreferredOperators):
    """h(s) = Σ goal-variable DTG distances + unsatisfied goal facts outside variables."""

    name = "projection"
    admissible = False  # one operator may move several goal variables (conditional model)

    def __init__(self, task: Task) -> None:
        self.task = task
        self.variables = sas_variables(task)
        weight: dict[int, int] = {}
        constant = 0
        covered = 0
        goal_vars = [v for v in self.variables if task.goal & v.mask]
        for var in self.variables:
            covered |= var.mask
        for var, preds in zip(goal_vars, _transitions(task, goal_vars), strict=True):
            target = (task.goal & var.mask).bit_length() - 1
            distance = _distances(target, preds)
            for f in var.facts:
                weight[f] = distance.get(f, DEAD)
        for f in bits(task.goal & ~covered):
            weight[f] = -1
            constant += 1
        for f in bits(task.goal_neg):  # a true fact the goal wants false costs at least 1
            if weight.get(f, 0) == 0:
                weight[f] = 1
        #: Weight of each fact index (0 for facts that do not count).
        self.weights = [weight.get(i, 0) for i in range(len(task.facts))]
        self.relevant = 0
        #: True facts of this mask are values of goal variables away from their goal value:
        #: the operators they enable are the candidates for improving steps.
        self.preferred_mask = 0
        for f, w in weight.items():
            self.relevant |= 1 << f
            if w > 0:
                self.preferred_mask |= 1 << f
        self.constant = constant
        self.goal_variables = sum(1 for v in self.variables if task.goal & v.mask)
        #: Every goal literal is a value of an SAS+ variable: the sum is more than goal count.
        self.covers_goal = constant == 0 and not task.goal_neg

        # The value is linear in the true facts: Σ_k 2^k · |state ∩ plane_k| over the binary
        # digits of the weights, so one evaluation is a few big-int ANDs and popcounts.
        self.dead_mask = sum(1 << f for f, w in weight.items() if w >= DEAD)
        self.negative_mask = sum(1 << f for f, w in weight.items() if w < 0)
        top = max((w for w in weight.values() if 0 < w < DEAD), default=0)
        self.planes = [
            (1 << k, sum(1 << f for f, w in weight.items() if 0 < w < DEAD and w >> k & 1))
            for k in range(top.bit_length())
        ]

    def __call__(self, state: int) -> int | None:
        """The heuristic value, or None for a recognised dead end."""
        if state & self.dead_mask:
            return None
        value = self.constant - (state & self.negative_mask).bit_count()
        for scale, plane in self.planes:
            value += scale * (state & plane).bit_count()
        return value


class ProjectionMax(NoPreferredOperators):
    """Admissible: the largest goal distance of one variable (or, for a missing goal fact,
    the cheapest operator's cost: 1 on a unit-cost task).

    Each variable's distance in its domain transition graph is a lower bound on the plan
    cost, so their maximum is too; h_max with far fewer operations per state.
    """

    name = "pmax"
    admissible = True
    preferred_mask = 0

    def __init__(self, task: Task) -> None:
        self.sum = ProjectionSum(task)
        self.task = task
        self.floor = min((op.cost for op in task.operators), default=1)

    def __call__(self, state: int) -> int | None:
        best = 0
        hits = state & self.sum.relevant
        weights = self.sum.weights
        while hits:
            bit = hits & -hits
            hits ^= bit
            w = weights[bit.bit_length() - 1]
            if w >= DEAD:
                return None
            best = max(best, w)
        if best == 0 and not self.task.goal_reached(state):
            best = self.floor
        return best
