"""Search engines over ground tasks: one algorithm per module, one signature.

Every engine is ``search(task, heuristic, limits, progress) -> SearchResult``; the eager
ones share :func:`artiplan.search.best_first.best_first`, and
:data:`artiplan.search.registry.SEARCHES` names them.
"""

from artiplan.search.common import (
    Progress,
    SearchLimits,
    SearchResult,
    SearchStatus,
    no_progress,
)

__all__ = ["Progress", "SearchLimits", "SearchResult", "SearchStatus", "no_progress"]
