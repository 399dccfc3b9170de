"""The paper's figures from run records, with matplotlib's Agg backend (no display)."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from artiplan.bench.records import RunRecord
from artiplan.bench.stats import Cell, cells, supported_planners

MARKERS = "osD^vP*Xh<>"


def pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(figure: Any, path: Path) -> None:
    """Write by the output-file rules (:func:`artiplan.fileio.output_path`): no
    half-written PNG is left, and a symlink or device is written, not replaced."""
    from artiplan.fileio import output_path

    with output_path(path) as tmp:
        figure.savefig(tmp, format="png", dpi=120)


def _integer_x(axes: Any) -> None:
    from matplotlib.ticker import MaxNLocator

    axes.xaxis.set_major_locator(MaxNLocator(integer=True))


def _runtime_axes(axes: Any, cutoff: float) -> None:
    _integer_x(axes)
    axes.set_yscale("log")
    axes.axhline(cutoff, color="grey", linestyle="--", linewidth=1, label=f"cutoff {cutoff:g} s")
    axes.set_ylabel("mean CPU time [s] (log scale)")
    axes.grid(True, which="major", alpha=0.3)


def _legend(axes: Any, **options: Any) -> None:
    if axes.get_legend_handles_labels()[0]:
        axes.legend(**options)
    else:
        axes.text(0.5, 0.5, "no runs", transform=axes.transAxes, ha="center", color="grey")


def _floor(value: float) -> float:
    return max(value, 1e-3)  # a log axis cannot show 0 s


def _style(runs: Sequence[RunRecord], planner: str) -> tuple[str, str]:
    """The same colour and marker for a planner in every figure of a run."""
    index = list(dict.fromkeys(r.key.planner for r in runs)).index(planner)
    return f"C{index % 10}", MARKERS[index % len(MARKERS)]


def _mark_unsolved(axes: Any, points: Sequence[tuple[int, Cell]], marker: str,
                   color: Any) -> None:
    """Large hollow markers on cells where some seeds were charged at the cutoff."""
    unsolved = [(j, _floor(c.mean_cpu)) for j, c in points if c.unsolved]
    if unsolved:
        axes.plot(*zip(*unsolved, strict=True), linestyle="none", marker=marker,
                  markersize=11, markerfacecolor="none", color=color)


def fig6(runs: Sequence[RunRecord], cutoff: float, path: Path) -> None:
    """Mean CPU time against j*, conditional model at 90°, one line per planner (Fig. 6)."""
    plt = pyplot()
    mine = [r for r in runs if r.key.experiment == "E2"]
    table = cells(mine, cutoff)
    figure, axes = plt.subplots(figsize=(9.0, 4.8))
    for planner in supported_planners(mine, "conditional"):
        points = sorted((j, c) for (p, _, j, _), c in table.items() if p == planner)
        if not points:
            continue
        xs = [j for j, _ in points]
        ys = [_floor(c.mean_cpu) for _, c in points]
        color, marker = _style(runs, planner)
        axes.plot(xs, ys, marker=marker, color=color, label=planner)
        _mark_unsolved(axes, points, marker, color)
    _runtime_axes(axes, cutoff)
    axes.set_xlabel("number of joints j*  (g* = 90°)")
    axes.set_title("E2 (Fig. 6): conditional model, mean CPU time vs j*\n"
                   "large hollow marker = some runs unsolved, counted at the cutoff",
                   fontsize=10)
    _legend(axes, fontsize=9, loc="center left", bbox_to_anchor=(1.01, 0.5))  # off the data
    figure.tight_layout()
    save_figure(figure, path)
    plt.close(figure)


def fig7(runs: Sequence[RunRecord], cutoff: float, path: Path) -> None:
    """Mean CPU time against j* for each g*, conditional model, one panel per planner."""
    plt = pyplot()
    mine = [r for r in runs if r.key.experiment == "E3" and r.key.model == "conditional"]
    table = cells(mine, cutoff)
    planners = supported_planners(mine, "conditional") or ["(none)"]
    columns = min(3, len(planners))
    lines = (len(planners) + columns - 1) // columns
    figure, grid = plt.subplots(lines, columns, figsize=(max(7.0, 4.6 * columns), 3.8 * lines),
                                squeeze=False, sharey=True)
    steps = sorted({s for (_, _, _, s) in table}, reverse=True)
    for index, planner in enumerate(planners):
        axes = grid[index // columns][index % columns]
        for k, step in enumerate(steps):
            points = sorted((j, c) for (p, _, j, s), c in table.items()
                            if p == planner and s == step)
            if points:
                marker = MARKERS[k % len(MARKERS)]
                line = axes.plot([j for j, _ in points], [_floor(c.mean_cpu) for _, c in points],
                                 marker=marker, label=f"g* = {step}°")[0]
                _mark_unsolved(axes, points, marker, line.get_color())
        _runtime_axes(axes, cutoff)
        axes.set_xticks(sorted({j for (p, _, j, _) in table if p == planner}) or [0])
        if index % columns:
            axes.set_ylabel("")
        axes.set_title(planner)
        axes.set_xlabel("number of joints j*")
        _legend(axes, fontsize=8, loc="best")
    for index in range(len(planners), lines * columns):
        grid[index // columns][index % columns].set_visible(False)
    figure.suptitle("E3 (Fig. 7): conditional model, mean CPU time vs j* per granularity g*\n"
                    "large hollow marker = some runs unsolved, counted at the cutoff",
                    fontsize=10)
    figure.tight_layout()
    save_figure(figure, path)
    plt.close(figure)


def quality_plot(runs: Sequence[RunRecord], cutoff: float, path: Path) -> None:
    """Mean plan length / exact optimum against j* per planner, one panel per model (E4)."""
    del cutoff  # quality uses solved runs only
    plt = pyplot()
    panels = [("basic", "E1"), ("conditional", "E2")]
    figure, grid = plt.subplots(1, 2, figsize=(11, 4.6), squeeze=False)
    for (model, experiment), axes in zip(panels, grid[0], strict=True):
        mine = [r for r in runs if r.key.experiment == experiment]
        planners = [p for p in supported_planners(mine, model) if p != "exact"]
        for index, planner in enumerate(planners):
            ratios: dict[int, list[float]] = {}
            for r in mine:
                if (r.key.planner == planner and r.solved and r.length is not None
                        and r.optimum is not None and r.optimum > 0):
                    ratios.setdefault(r.key.joints, []).append(r.length / r.optimum)
            if ratios:
                # Dodge planners sideways so that equal values stay visible.
                offset = (index - (len(planners) - 1) / 2) * 0.12
                xs = sorted(ratios)
                color, marker = _style(runs, planner)
                axes.plot([x + offset for x in xs], [statistics.fmean(ratios[x]) for x in xs],
                          marker=marker, color=color, label=planner, alpha=0.85)
        axes.axhline(1.0, color="black", linestyle="--", linewidth=1.5,
                     label="optimum (exact solver)")
        axes.set_title(f"{experiment}: {model} model, g* = 90°")
        axes.set_xlabel("number of joints j*")
        axes.set_ylabel("mean plan length / optimal length")
        _integer_x(axes)
        axes.grid(True, alpha=0.3)
        _legend(axes, fontsize=8, loc="upper left")
    figure.suptitle("E4: plan quality (valid plans only; 1.0 = optimal)")
    figure.tight_layout()
    save_figure(figure, path)
    plt.close(figure)
