"""Eager best-first search alternating two open lists: g + 3·h, and novelty then h.

The second list orders states by their novelty first: a state is novel if it makes true a
fact no earlier state with the same heuristic value had (width 1 of best-first width
search). Alternating the two lists escapes the wide plateaus of the projection sum on the
conditional model while keeping the plan quality of plain greedy search (measured: see the
docs/reference/solving.md). The first list is weighted A*'s g + WEIGHT·h rather than greedy
h alone (measured better plans, same speed). Ties are broken by lower g, then first in
first out; the goal is tested when a state is generated, and states are never reopened.

When the initial state has more than :data:`LAZY_BRANCHING` applicable operators and the
heuristic offers preferred facts, :mod:`artiplan.search.lazy_greedy` runs instead.
"""

from __future__ import annotations

from artiplan.grounding.task import SuccessorGenerator, Task
from artiplan.search import lazy_greedy
from artiplan.search.best_first import (
    AlternationOpenList,
    Entry,
    Expansion,
    MakeEntry,
    best_first,
)
from artiplan.search.common import Progress, SearchLimits, SearchResult
from artiplan.search.heuristics import Heuristic

#: The first list orders by g + WEIGHT·h: measured (conditional model, exact and paper
#: variants, 29 instances, 3..20 joints) 1.13 × optimum vs 1.16 for greedy h alone, and
#: faster on the 20-joint tasks.
WEIGHT = 3
#: Above this many applicable operators in the initial state, expand lazily.
LAZY_BRANCHING = 400
#: Puts every non-novel state behind every novel one in the novelty list.
_NOT_NOVEL = 1 << 40


def weighted_entry(state: int, g: int, h: int, order: int) -> Entry:
    """The first list's entry: g + WEIGHT·h, then lower g.

    The initial state (g = 0) is keyed by h alone. It is expanded first, from the novelty
    list, so its copy here only costs the alternation one turn when popped, usually second;
    the measured figures in docs/reference/solving.md were taken with this order, so it is kept.
    """
    return (g + WEIGHT * h if g else h, g, order, state, g, h)


def novelty_entry() -> MakeEntry:
    """The second list's entries: novel states first, then lower h, then lower g.

    Novelty is judged when a state is pushed, against the facts of the states pushed before
    it with the same h, so the order of pushes matters (it is generation order).
    """
    seen: dict[int, int] = {}  # h -> union of the facts of the states pushed with that h

    def make(state: int, g: int, h: int, order: int) -> Entry:
        facts = seen.get(h, 0)
        seen[h] = facts | state
        return (h if state & ~facts else _NOT_NOVEL + h, g, order, state, g, h)

    return make


def search(
    task: Task, heuristic: Heuristic, limits: SearchLimits, progress: Progress
) -> SearchResult:
    """A plan, or UNSOLVABLE when the reachable space is exhausted."""
    generator = SuccessorGenerator(task)
    if heuristic.preferred_mask and len(generator.applicable(task.init)) > LAZY_BRANCHING:
        return lazy_greedy.search(task, heuristic, limits, progress, generator)
    open_list = AlternationOpenList(weighted_entry, novelty_entry())
    return best_first(
        task, heuristic, limits, progress, open_list,
        engine="alternation", expansion=Expansion(goal_on_generation=True), generator=generator,
    )
