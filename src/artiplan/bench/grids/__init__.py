"""The grids of ``artiplan bench extensions``, by name: one module each plus one line here."""

from __future__ import annotations

from artiplan.bench.grids import limits, ropes, spatial
from artiplan.bench.grids.cell import ExtensionGrid, GridCell, GridSize, Reference

#: Grid name -> the grid. Add one line per grid.
GRIDS: dict[str, ExtensionGrid] = {
    "limits": limits.GRID,
    "ropes": ropes.GRID,
    "spatial": spatial.GRID,
}

__all__ = ["GRIDS", "ExtensionGrid", "GridCell", "GridSize", "Reference"]
