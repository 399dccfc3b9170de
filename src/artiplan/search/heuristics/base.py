"""What heuristics without preferred operators share (see the ``Heuristic`` protocol)."""

from __future__ import annotations

from collections.abc import Sequence


class NoPreferredOperators:
    """A heuristic that names no preferred operators: ``helpful`` is False."""

    helpful = False

    def preferred(self, state: int) -> Sequence[int]:
        """Always empty."""
        del state
        return ()
