"""``artiplan bench extensions``: the grids of the extensions beyond the paper (joint
limits, ropes, 3D chains) in one sweep (docs/explanation/ropes.md).

Each grid (:mod:`artiplan.bench.grids`) gives its instances and planners. Phase 1 runs each
grid's optimal reference once per instance (``DIR/optima.csv``; a grid may compute optima
itself instead); phase 2 every planner (``DIR/results.csv``, journaled, ``--resume``); then
``report.md`` and one figure per grid. ``bench spatial`` is this suite with the 3D grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from artiplan import values
from artiplan.bench.grids import GRIDS, GridCell, GridSize
from artiplan.bench.options import SweepOptions, name_list, option
from artiplan.bench.spec import Task
from artiplan.errors import InputError


@dataclass(frozen=True, slots=True)
class ExtensionsOptions(SweepOptions):
    """The options of ``bench extensions``: the shared sweep options, then the grids'."""

    output: Path = option(Path("bench-extensions"), "output directory (default "
                          "bench-extensions)", short="-o")
    quick: bool = option(False, "CI size: a few small instances per grid, 20 s cutoffs")
    grids: tuple[str, ...] | None = option(None, f"subset of {','.join(GRIDS)} (default all)",
                                           parse=name_list)
    seeds: int = option(2, "instances per cell, seeds 1..N (default 2; --quick: 1)",
                        parse=values.count)
    optimum_timeout: float | None = option(None, "cutoff of the optimal reference runs "
                                           "in CPU seconds (default 60; --quick 20)",
                                           parse=values.seconds)
    memory: int = option(4000, "memory limit per run in MB (default 4000)",
                         parse=values.megabytes)


@dataclass(frozen=True, slots=True)
class SpatialOptions(ExtensionsOptions):
    """``bench spatial``: ``bench extensions --grids spatial`` under its earlier name."""

    output: Path = option(Path("bench-spatial"), "output directory (default bench-spatial)",
                          short="-o")
    grids: tuple[str, ...] | None = option(("spatial",), "grids (default spatial)",
                                           parse=name_list)


def _write(cells: list[GridCell], directory: Path) -> None:
    from artiplan.fileio import staged_directory

    for cell in cells:
        target = directory / cell.name
        if (target / "problem.pddl").exists():
            continue
        with staged_directory(target) as stage:
            (stage / "domain.pddl").write_text(cell.domain, encoding="utf-8")
            (stage / "problem.pddl").write_text(cell.problem, encoding="utf-8")
            if cell.instance_json is not None:
                (stage / "instance.json").write_text(cell.instance_json, encoding="utf-8")


def _check(options: ExtensionsOptions) -> tuple[str, ...]:
    names = options.grids if options.grids is not None else tuple(GRIDS)
    unknown = [n for n in names if n not in GRIDS]
    if unknown or not names:
        raise InputError(f"--grids: choose among {', '.join(GRIDS)}")
    if options.memory < 100:
        raise InputError(f"--memory must be at least 100 MB, got {options.memory}")
    return names


def run(options: ExtensionsOptions, log: TextIO) -> str:
    """Run the grids, then write ``report.md`` and the figures (nothing for stdout)."""
    from artiplan.bench.extension_report import Section, figure, render
    from artiplan.bench.sweep import (
        check_sweep,
        named_planners,
        planner_options,
        resolve_planners,
        sweep,
    )
    from artiplan.engines.protocol import Status
    from artiplan.fileio import atomic_write_text

    jobs = check_sweep(options)
    names = _check(options)
    timeout = options.timeout or (20.0 if options.quick else 300.0)
    optimum_timeout = options.optimum_timeout or (20.0 if options.quick else 60.0)
    size = GridSize(options.quick, tuple(range(1, options.seeds + 1)))
    output = options.output
    (output / "instances").mkdir(parents=True, exist_ok=True)
    named = named_planners(options)
    settings = planner_options(named)
    chosen = []
    for name in names:
        grid = GRIDS[name]
        planners = resolve_planners(options.planners, grid.planners, log, named)
        cells = grid.cells(size)
        _write(cells, output / "instances")
        chosen.append((name, grid, planners, cells))
    common: dict[str, Any] = {"resume": options.resume, "jobs": jobs, "dask_address": options.dask,
              "stream": log, "retry_errors": options.retry_errors}
    references = [Task(c.key(g.reference.planner), c.domain, c.problem, optimum_timeout,
                       options.memory, options=g.reference.options)
                  for _, g, _, cells in chosen if g.reference for c in cells]
    optima: dict[Any, int | None] = {
        r.key.cell: r.length for r in (sweep(references, output / "optima.csv", label="optima",
                                             **common) if references else ())
        if r.status is Status.SOLVED and r.valid is not False}
    optima.update({c.key("").cell: c.optimum for _, _, _, cells in chosen for c in cells
                   if c.optimum is not None})
    tasks = [Task(c.key(p), c.domain, c.problem, timeout, options.memory,
                  optimum=optima.get(c.key(p).cell), options=settings.get(p, ()))
             for _, _, planners, cells in chosen for c in cells for p in planners]
    runs = sweep(tasks, output / "results.csv", label="runs", **common)
    sections = []
    for name, grid, planners, cells in chosen:
        keys = {c.key("").cell for c in cells}
        mine = tuple(r for r in runs if r.key.cell in keys and r.key.planner in planners)
        section = Section(name, grid, planners, mine, {k: optima.get(k) for k in keys})
        figure(section, timeout, output / f"{name}.png")
        sections.append(section)
    atomic_write_text(output / "report.md", render(sections, timeout, optimum_timeout))
    log.write(f"wrote {output / 'results.csv'} ({len(runs)} runs), report.md and "
              f"{', '.join(f'{n}.png' for n in names)}\n")
    return ""
