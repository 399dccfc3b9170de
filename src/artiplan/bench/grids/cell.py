"""What a grid of ``artiplan bench extensions`` is: its instances (cells) and what to run.

A grid is one module in this package returning :class:`GridCell` objects, plus one entry in
:data:`artiplan.bench.grids.GRIDS` (docs/how-to/extend.md). A cell carries its PDDL (and
its instance file, for ``artiplan draw``), so the suite needs no knowledge of its model.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from artiplan.bench.spec import RunKey


@dataclass(frozen=True, slots=True)
class GridCell:
    """One instance of a grid: ``base`` is its runs' key without a planner (``planner`` '');
    ``optimum`` is its optimal plan length where the grid computes it itself (else the
    grid's :class:`Reference` run, if any, gives it)."""

    base: RunKey
    name: str
    domain: str
    problem: str
    instance_json: str | None = None
    optimum: int | None = None

    def key(self, planner: str) -> RunKey:
        """The run key of ``planner`` on this cell."""
        return dataclasses.replace(self.base, planner=planner)


@dataclass(frozen=True, slots=True)
class GridSize:
    """How big a grid is made: ``quick`` for CI, else the full grid with ``seeds``."""

    quick: bool
    seeds: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class Reference:
    """The run that gives a cell its optimal plan length: a planner and its options."""

    planner: str
    options: tuple[tuple[str, str], ...]
    label: str


def cell_panel(key: RunKey) -> tuple[str, int | str]:
    """Default figure layout: one panel per (experiment, model, variant, δ), j* along x."""
    return f"{key.experiment}, {key.model} ({key.variant}), δ = {key.step}°", key.joints


@dataclass(frozen=True, slots=True)
class ExtensionGrid:
    """One grid: its cells, its planners (the first is the reference of time ratios), the
    optimal-length reference (None: none known), and how its figure is laid out."""

    title: str
    notes: str
    cells: Callable[[GridSize], list[GridCell]]
    planners: tuple[str, ...]
    reference: Reference | None = None
    panel: Callable[[RunKey], tuple[str, int | str]] = cell_panel
    x_label: str = "j* (joints)"
