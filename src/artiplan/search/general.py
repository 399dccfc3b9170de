"""The satisficing search for general classical tasks: LAMA's first iteration, then a
short cost-bounded improvement.

1. LAMA's first iteration (:mod:`artiplan.search.lama`): lazy greedy best-first search
   alternating h_FF and the landmark count, both on unit costs, with h_FF's helpful actions
   as preferred operators, as Fast Downward's lama-first;
2. lazy weighted A* (w = 5, then 3, 2, 1, restarting on each new plan, g in the real
   costs) bounded by the incumbent's cost, with h_FF on costs plus one (``GUIDANCE``:
   zero-cost actions are not free for the heuristic, and a unit-cost task is unchanged),
   for as long as the first search took (between 0.1 s and 1 s, within the limits);
3. action elimination (never raises the cost: it keeps a subsequence).

The status is the first search's; the plan is the cheapest found.
"""

from __future__ import annotations

import time
from dataclasses import replace

from artiplan.grounding.task import Operator, SuccessorGenerator, Task
from artiplan.search import lama, lazy
from artiplan.search.common import Clock, Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.costs import CostType, adapt_costs, is_unit_cost, plan_cost
from artiplan.search.heuristics import Heuristic
from artiplan.search.heuristics.ff import HFF
from artiplan.search.postprocess import eliminate_actions

#: The costs h_FF is computed in (LAMA's ``plusone`` after its first iteration).
GUIDANCE = CostType.PLUSONE
#: Weights of the restarting improvement phases.
WEIGHTS = (5.0, 3.0, 2.0, 1.0)
#: The improvement phase gets as long as the first search took, clamped to these seconds.
#: The floor is for small tasks: 0.02 s left IPC elevators 1.34x FD's cost, 0.1 s gives
#: 0.95x, for a median CPU ratio of 1.15 instead of 1.03 (docs/reference/solving.md, "Classical
#: benchmarks").
IMPROVEMENT = (1.0, 0.1, 1.0)


def guidance(task: Task) -> Heuristic:
    """The heuristic the default builds for a general task: h_FF on ``GUIDANCE`` costs."""
    return HFF(adapt_costs(task, GUIDANCE))


def first_guidance(task: Task, heuristic: Heuristic) -> Heuristic:
    """h_FF for LAMA's first iteration, on unit costs (``heuristic`` itself on a unit-cost
    task, where the cost types agree)."""
    return heuristic if is_unit_cost(task) else HFF(adapt_costs(task, CostType.ONE))


def improve(
    task: Task,
    heuristic: Heuristic,
    plan: tuple[Operator, ...],
    window: SearchLimits,
    progress: Progress,
) -> tuple[tuple[Operator, ...], int, int]:
    """A plan no costlier than ``plan`` from restarting bounded lazy weighted A* within
    ``window``; with the expansions and evaluations spent."""
    best = plan
    expansions = evaluations = 0
    generator = SuccessorGenerator(task)
    for weight in WEIGHTS:
        if not best:
            break
        settings = lazy.LazySettings(weight=weight, bound=plan_cost(best), reopen=True)
        found = lazy.search(task, heuristic, window, progress, settings=settings,
                            generator=generator)
        expansions += found.expansions
        evaluations += found.evaluations
        if found.status in (SearchStatus.TIMEOUT, SearchStatus.MEMOUT):
            break
        if found.plan is not None and plan_cost(found.plan) < plan_cost(best):
            best = eliminate_actions(task, found.plan, seconds=0.2)
    return best, expansions, evaluations


def improvement_window(started: float, limits: SearchLimits,
                       share: tuple[float, float, float] = IMPROVEMENT) -> SearchLimits | None:
    """The improvement phase's limits: ``factor`` times the wall-clock time spent since
    ``started`` (a :func:`time.perf_counter` reading), clamped to [``low``, ``high``] seconds
    (``share``) and to what the limits leave; None when nothing is left.

    The window is wall-clock time, as the measured shares were (docs/reference/solving.md): under
    load a window in CPU seconds would be several times longer. A wall window never uses
    more CPU seconds than its length, so it stays within a CPU limit too.
    """
    factor, low, high = share
    budget = min(high, max(low, factor * (time.perf_counter() - started)))
    left = limits.remaining()
    if left is not None:
        budget = min(budget, left)
    return SearchLimits(budget, limits.memory_mb, clock=Clock.WALL) if budget > 0 else None


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """A first plan from LAMA's first iteration, improved for a moment with ``heuristic``."""
    started = time.perf_counter()
    first = lama.search(task, first_guidance(task, heuristic), limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan, seconds=0.5)
    expansions, evaluations = first.expansions, first.evaluations
    window = improvement_window(started, limits)
    if best and window is not None:
        best, more_expansions, more_evaluations = improve(task, heuristic, best, window,
                                                          progress)
        expansions += more_expansions
        evaluations += more_evaluations
    return replace(first, plan=best, expansions=expansions, evaluations=evaluations,
                   stats={**first.stats, "first_plan_cost": plan_cost(first.plan)})


def anytime(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """LAMA's anytime iterations: the first iteration, then restarting bounded lazy weighted
    A* (w = 5, 3, 2, 1, then 1 again on each cheaper plan) until the limits stop it or a
    bounded search exhausts the states below the incumbent's cost (then it is optimal)."""
    first = lama.search(task, first_guidance(task, heuristic), limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan, seconds=0.5)
    best, expansions, evaluations = improve(task, heuristic, best, limits, progress)
    generator = SuccessorGenerator(task)
    optimal = not best
    while best and not optimal:
        settings = lazy.LazySettings(weight=1.0, bound=plan_cost(best), reopen=True)
        found = lazy.search(task, heuristic, limits, progress, settings=settings,
                            generator=generator)
        expansions += found.expansions
        evaluations += found.evaluations
        if found.status is SearchStatus.NO_PLAN_BELOW_BOUND:
            optimal = True
        elif found.plan is None or plan_cost(found.plan) >= plan_cost(best):
            break  # a limit
        else:
            best = eliminate_actions(task, found.plan, seconds=0.2)
            progress("anytime", {"plan_cost": plan_cost(best)})
    return replace(first, plan=best, expansions=expansions, evaluations=evaluations,
                   optimal=optimal,
                   stats={**first.stats, "first_plan_cost": plan_cost(first.plan)})
