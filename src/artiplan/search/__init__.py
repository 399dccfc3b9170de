"""Search engines over ground tasks: one algorithm per module, one signature.

Every engine is ``search(task, heuristic, limits, progress) -> SearchResult``.
"""

from artiplan.search.common import (
    Progress,
    SearchLimits,
    SearchResult,
    SearchStatus,
    no_progress,
)

__all__ = ["Progress", "SearchLimits", "SearchResult", "SearchStatus", "no_progress"]
