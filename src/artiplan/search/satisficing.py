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
2. action elimination drops redundant steps;
3. plan neighbourhood graph search (:mod:`artiplan.search.neighbourhood`, depth 2, a budget
   of generated states) finds the cheapest plan among the states near it.
Measured on the paper's grid (both variants, 52 instances): mean length 1.095 × the optimum
after step 2, 1.03 after step 3 (docs/reference/solving.md, "Plan improvement").
"""

from __future__ import annotations

from dataclasses import replace

from artiplan.grounding.task import Task
from artiplan.search import alternation, anytime, general, neighbourhood
from artiplan.search.common import Progress, SearchLimits, SearchResult, SearchStatus
from artiplan.search.costs import is_unit_cost
from artiplan.search.heuristics import Heuristic
from artiplan.search.heuristics.ff import HFF
from artiplan.search.heuristics.projection import ProjectionSum
from artiplan.search.postprocess import eliminate_actions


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
    """A first plan from the alternation search, shortened by action elimination and
    improved by neighbourhood search; the status is the first search's."""
    first = alternation.search(task, heuristic, limits, progress)
    if first.status is not SearchStatus.SOLVED or first.plan is None:
        return first
    best = eliminate_actions(task, first.plan, seconds=0.5)
    best, generated = neighbourhood.improve(task, best, limits=limits)
    return replace(
        first, plan=best, generated=first.generated + generated,
        stats={"first_plan_length": len(first.plan), "improvement_generated": generated},
    )
