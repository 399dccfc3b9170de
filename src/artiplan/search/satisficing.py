"""The default satisficing search: a first plan, a short cost-bounded improvement, action
elimination — on one of two pipelines, chosen by the task.

The rule (docs/reference/solving.md): when every goal literal is a value of an SAS+ variable (the
exactly-one groups the projections need) and the projection sum at the initial state is at
least h_FF's, the projection guides (:func:`articulated`); otherwise the task gets the
general pipeline of :mod:`artiplan.search.general` (lazy greedy search with h_FF and
preferred operators). On the articulated tasks under conditional effects one relaxed turn
reaches many goals, so h_FF collapses (2 at the initial state where the projection says
14-24) and costs milliseconds per state; on most IPC domains the goals are not SAS+ values
and the projection degenerates to goal count.

:func:`articulated`:

1. :mod:`artiplan.search.alternation` (g + 3·h alternating with novelty) finds a first plan;
2. weighted A* (w = 2) bounded by that plan's cost looks for a cheaper one, for at most
   twice the time the first search took (between 0.1 s and 1 s, within the limits);
3. action elimination drops redundant steps.
Measured on the conditional model (29 instances, 3..20 joints): mean length 1.09 × the
optimum with the improvement phase, 1.13 without it.
"""

from __future__ import annotations

import time
from dataclasses import replace

from artiplan.grounding.task import Task
from artiplan.search import alternation, anytime, astar, general
from artiplan.search.common import Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.costs import is_unit_cost, plan_cost
from artiplan.search.heuristics import Heuristic
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.projection import ProjectionSum
from artiplan.search.postprocess import eliminate_actions

IMPROVEMENT_WEIGHT = 2.0
#: Twice the first search's time, between 0.1 s and 1 s (measured on the conditional model).
IMPROVEMENT = (2.0, 0.1, 1.0)


def projection_guides(task: Task, heuristic: Heuristic, ff: HFF | None = None) -> bool:
    """The default's rule: the projection covers the goal and is at least as informed as
    h_FF (``ff``, built here if not given) at the initial state (``heuristic`` itself is the
    projection by default)."""
    projection = heuristic if isinstance(heuristic, ProjectionSum) else ProjectionSum(task)
    if not projection.covers_goal:
        return False
    ours, theirs = projection(task.init), (ff or HFF(task))(task.init)
    return ours is None or theirs is None or ours >= theirs


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """The projection pipeline or the general one, by :func:`projection_guides`."""
    ff = HFF(task)
    if projection_guides(task, heuristic, ff):
        return articulated(task, heuristic, limits, progress)
    # On a unit-cost task the general pipeline's h_FF is this one: not built twice.
    guidance = ff if is_unit_cost(task) else general.guidance(task)
    return general.search(task, guidance, limits, progress)


def anytime_search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """Until the limit, by the same rule: :mod:`artiplan.search.anytime` where the projection
    guides, LAMA's anytime iterations (:func:`artiplan.search.general.anytime`) elsewhere."""
    if projection_guides(task, heuristic):
        return anytime.search(task, heuristic, limits, progress)
    return general.anytime(task, general.guidance(task), limits, progress)


def articulated(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """A first plan from the alternation search, improved for a moment; the status is the
    first search's."""
    started = time.perf_counter()
    first = alternation.search(task, heuristic, limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan, seconds=0.5)
    expansions, evaluations = first.expansions, first.evaluations
    window = general.improvement_window(started, limits, IMPROVEMENT)
    if best and window is not None:
        better = astar.weighted_search(
            task, heuristic, window, progress, weight=IMPROVEMENT_WEIGHT, bound=plan_cost(best)
        )
        expansions += better.expansions
        evaluations += better.evaluations
        if better.plan is not None and plan_cost(better.plan) < plan_cost(best):
            best = eliminate_actions(task, better.plan, seconds=0.5)
    return replace(
        first, plan=best, expansions=expansions, evaluations=evaluations,
        stats={"first_plan_length": len(first.plan)},
    )
