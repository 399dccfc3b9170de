"""``artiplan bench spatial``: planners on 3D chains (README, "Multi-dimensional joints (3D)").

The grid (:class:`SpatialGrid`) is j* × seeds × both 3D models at δ = 90°; every instance
gets its optimum in this process before the sweep (per-joint distances for ``basic3d``,
breadth-first search for ``conditional3d`` up to 4 joints: :mod:`artiplan.exact.spatial`),
then every planner runs on it as a whole process, journaled in ``results.csv`` like
``bench paper``. The report gives, per model, j* and planner: solved/runs, the median CPU
seconds, the median per-instance CPU ratio to ``fd-lama-first`` in the same run (an
unsolved run counted at the cutoff), the mean plan length and its mean ratio to the optimum.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from artiplan import values
from artiplan.bench.options import SweepOptions, joints_list, name_list, option
from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord
    from artiplan.bench.spec import Task

DEFAULT_PLANNERS = ("builtin", "fd-lama-first", "bfws")
REFERENCE = "fd-lama-first"
EXPERIMENT = "3d"
MODELS = ("basic3d", "conditional3d")


@dataclass(frozen=True, slots=True)
class SpatialGrid:
    """Which 3D tasks to run: every (model, j*, seed), with planners and a CPU cutoff."""

    joints: tuple[int, ...] = tuple(range(2, 9))
    seeds: tuple[int, ...] = (1, 2, 3)
    models: tuple[str, ...] = MODELS
    planners: tuple[str, ...] = DEFAULT_PLANNERS
    timeout: float = 60.0

    @classmethod
    def quick(cls) -> SpatialGrid:
        """CI size: j* 2..4, one seed, a 20 s cutoff."""
        return cls(joints=(2, 3, 4), seeds=(1,), timeout=20.0)

    def tasks(self, options: Mapping[str, tuple[tuple[str, str], ...]] | None = None
              ) -> list[Task]:
        """One task per planner and instance, the optimum filled in where it is known, with
        each planner's registry ``options`` (a named command planner's template)."""
        from artiplan.bench.spec import RunKey, Task
        from artiplan.exact.spatial import spatial_optimum, upper_bound
        from artiplan.formulations import SpatialModel
        from artiplan.instances import generate_spatial_instance, task_texts

        tasks = []
        for model in self.models:
            for joints in self.joints:
                for seed in self.seeds:
                    instance = generate_spatial_instance(SpatialModel(model), joints, seed)
                    optimum = spatial_optimum(instance)
                    domain, problem = task_texts(instance)
                    extra = (("optimum_method", optimum.method if optimum else ""),
                             ("upper_bound", str(upper_bound(instance))))
                    tasks += [Task(RunKey(EXPERIMENT, model, "exact", joints, 90, seed, planner),
                                   domain, problem, self.timeout,
                                   optimum=optimum.length if optimum else None, extra=extra,
                                   options=(options or {}).get(planner, ()))
                              for planner in self.planners]
        return tasks


def _charged(run: RunRecord, cutoff: float) -> float:
    return run.cpu if run.solved else cutoff


def _cell(runs: Sequence[RunRecord], reference: dict[tuple[Any, ...], RunRecord],
          cutoff: float) -> str:
    solved = [r for r in runs if r.solved]
    if not any(r.supported for r in runs):
        return "unsupported"
    text = f"{len(solved)}/{len(runs)}"
    if solved:
        text += f" · {statistics.median(r.cpu for r in solved):.2f} s"
    ratios = [_charged(r, cutoff) / max(_charged(reference[r.key.cell], cutoff), 1e-3)
              for r in runs if r.key.cell in reference]
    if ratios and runs[0].key.planner != REFERENCE:
        text += f" · {statistics.median(ratios):.2f}×"
    lengths = [r.length for r in solved if r.length is not None]
    if lengths:
        text += f" · L {statistics.fmean(lengths):.1f}"
    quality = [r.length / r.optimum for r in solved if r.length is not None and r.optimum]
    if quality:
        text += f" ({statistics.fmean(quality):.2f})"
    return text


def render(runs: Sequence[RunRecord], grid: SpatialGrid) -> str:
    """Markdown: per model, rows j*, a column per planner (see the module docstring)."""
    planners = [p for p in grid.planners if any(r.key.planner == p for r in runs)]
    out = ["# artiplan: 3D chains (δ = 90°)", "",
           f"Cutoff {grid.timeout:g} CPU s, seeds {','.join(map(str, grid.seeds))}; every run a "
           "whole process. Cell: solved/runs · median CPU s of the solved runs · median "
           f"per-instance CPU ratio to {REFERENCE} in the same run (unsolved = cutoff) · L mean "
           "plan length (mean length / optimum). Optimum: per-joint distances (basic3d), "
           "breadth-first search (conditional3d, j* ≤ 4); beyond, ≤ the basic3d optimum of the "
           "same tasks (conditional3d has every basic3d motion).", ""]
    for model in grid.models:
        mine = [r for r in runs if r.key.model == model]
        if not mine:
            continue
        reference = {r.key.cell: r for r in mine if r.key.planner == REFERENCE}
        out += [f"## {model}", "",
                "| j* | optimum | " + " | ".join(planners) + " |",
                "|---|---|" + "---|" * len(planners)]
        for joints in sorted({r.key.joints for r in mine}):
            row = [r for r in mine if r.key.joints == joints]
            optima = {r.key.seed: r.optimum for r in row if r.optimum is not None}
            bounds = {r.key.seed: int(r.column("upper_bound")) for r in row
                      if r.column("upper_bound")}
            if optima:
                opt = f"{statistics.fmean(optima.values()):.1f}"
            else:
                opt = f"≤ {statistics.fmean(bounds.values()):.1f}" if bounds else "–"
            cells = [_cell([r for r in row if r.key.planner == p], reference, grid.timeout)
                     for p in planners]
            out.append(f"| {joints} | {opt} | " + " | ".join(cells) + " |")
        out.append("")
    invalid = [r for r in runs if r.valid is False]
    out.append(f"Invalid plans: {len(invalid)}.")
    return "\n".join(out) + "\n"


def plot(runs: Sequence[RunRecord], grid: SpatialGrid, path: Path) -> None:
    """Median CPU against j*, one panel per model, one line per planner (log scale)."""
    from artiplan.bench.plots import pyplot, save_figure

    plt = pyplot()
    figure, panels = plt.subplots(1, len(grid.models), figsize=(5.2 * len(grid.models), 4.2),
                                  squeeze=False, sharey=True)
    for axes, model in zip(panels[0], grid.models, strict=True):
        for index, planner in enumerate(grid.planners):
            mine = [r for r in runs if r.key.model == model and r.key.planner == planner]
            xs = sorted({r.key.joints for r in mine})
            ys = [statistics.median(_charged(r, grid.timeout) for r in mine
                                    if r.key.joints == j) for j in xs]
            if xs:
                axes.plot(xs, [max(y, 1e-3) for y in ys], marker="osD^v"[index % 5],
                          color=f"C{index}", label=planner)
        axes.set_yscale("log")
        axes.axhline(grid.timeout, color="grey", ls="--", lw=1, label="cutoff")
        axes.set_xlabel("number of joints j*")
        axes.set_ylabel("median CPU s (unsolved = cutoff)")
        axes.set_title(f"{model} (δ = 90°)", fontsize=10)
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=8)
    figure.tight_layout()
    save_figure(figure, path)
    plt.close(figure)


@dataclass(frozen=True, slots=True)
class SpatialOptions(SweepOptions):
    """The options of ``bench spatial``: the shared sweep options, then the grid's."""

    output: Path = option(Path("bench-spatial"), "output directory (default bench-spatial)",
                          short="-o")
    quick: bool = option(False, "CI size: j* 2..4, one seed, 20 s cutoff")
    joints: tuple[int, ...] | None = option(None, "the j* values (default 2..8)",
                                            parse=joints_list)
    seeds: int | None = option(None, "instances per cell, seeds 1..N (default 3)",
                               parse=values.count)
    models: tuple[str, ...] | None = option(None, "basic3d,conditional3d (default both)",
                                            parse=name_list)


def grid_from(options: SpatialOptions, log: TextIO) -> SpatialGrid:
    """The grid the options describe."""
    import dataclasses

    from artiplan.bench.sweep import named_planners, resolve_planners
    from artiplan.formulations import SpatialModel
    from artiplan.instances.size import BENCH_HINT, check_spatial_size

    grid = SpatialGrid.quick() if options.quick else SpatialGrid()
    planners = resolve_planners(options.planners, grid.planners, log, named_planners(options))
    changes: dict[str, Any] = {"planners": planners}
    if options.timeout is not None:
        changes["timeout"] = options.timeout
    if options.joints is not None:
        if not options.joints or min(options.joints) < 1:
            raise InputError("--joints must be positive")
        changes["joints"] = options.joints
    if options.seeds is not None:
        if options.seeds < 1:
            raise InputError(f"--seeds must be at least 1, got {options.seeds}")
        changes["seeds"] = tuple(range(1, options.seeds + 1))
    if options.models is not None:
        unknown = [m for m in options.models if m not in MODELS]
        if unknown or not options.models:
            raise InputError("--models: choose among basic3d, conditional3d")
        changes["models"] = options.models
    grid = dataclasses.replace(grid, **changes)
    for model in grid.models:
        for joints in grid.joints:
            check_spatial_size(SpatialModel(model), joints, hint=BENCH_HINT)
    return grid


def run(options: SpatialOptions, log: TextIO) -> str:
    """Run the grid; write ``results.csv``, ``report.md`` and ``spatial.png`` (nothing for
    stdout)."""
    from artiplan.bench.journal import COLUMNS
    from artiplan.bench.sweep import check_sweep, named_planners, planner_options, sweep
    from artiplan.fileio import atomic_write_text

    jobs = check_sweep(options)
    grid = grid_from(options, log)
    tasks = grid.tasks(planner_options(named_planners(options)))
    options.output.mkdir(exist_ok=True)
    runs = sweep(tasks, options.output / "results.csv", resume=options.resume, jobs=jobs,
                 dask_address=options.dask, stream=log, label="3d runs",
                 columns=(*COLUMNS, "optimum_method", "upper_bound"),
                 retry_errors=options.retry_errors)
    atomic_write_text(options.output / "report.md", render(runs, grid))
    plot(runs, grid, options.output / "spatial.png")
    log.write(f"wrote {options.output / 'results.csv'} ({len(runs)} runs), report.md, "
              "spatial.png\n")
    return ""
