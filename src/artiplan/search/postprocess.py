"""Plan post-processing: action elimination (Nakhost & Müller 2010), greedy and sound.

For each step in turn, drop it together with every later step that becomes inapplicable;
keep the shorter plan if it still reaches the goal. Repeats until nothing can be removed
or the time budget is spent.
"""

from __future__ import annotations

import time

from artiplan.grounding.task import Operator, Task


def _try_without(task: Task, plan: tuple[Operator, ...], skip: int) -> tuple[Operator, ...] | None:
    state = task.init
    kept: list[Operator] = []
    for i, op in enumerate(plan):
        if i == skip:
            continue
        if i > skip and not op.applicable(state):
            continue
        if not op.applicable(state):
            return None
        kept.append(op)
        state = op.apply(state)
    return tuple(kept) if task.goal_reached(state) else None


def eliminate_actions(
    task: Task, plan: tuple[Operator, ...], seconds: float = 1.0
) -> tuple[Operator, ...]:
    """A plan that is a subsequence of ``plan``, no longer, still valid."""
    deadline = time.perf_counter() + seconds
    improved = True
    while improved:
        improved = False
        i = 0
        while i < len(plan):
            if time.perf_counter() > deadline:
                return plan
            shorter = _try_without(task, plan, i)
            if shorter is not None:
                plan = shorter
                improved = True
            else:
                i += 1
    return plan
