"""The report and figures of ``artiplan bench extensions``: one section and one figure per grid.

Every figure is a same-run comparison: per instance, each planner's CPU time relative to
the grid's first planner on the instances both solved (medians), and plan length relative
to the optimal reference where it finished.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from artiplan.bench.grids import ExtensionGrid
from artiplan.bench.plots import MARKERS, pyplot, save_figure
from artiplan.bench.records import RunRecord
from artiplan.bench.report import _table
from artiplan.engines.protocol import Status

Instance = tuple[str, str, str, int, int, int]


@dataclass(frozen=True, slots=True)
class Section:
    """One grid's runs: ``runs`` of its planners, ``optima`` by instance (None: unknown)."""

    name: str
    grid: ExtensionGrid
    planners: tuple[str, ...]
    runs: tuple[RunRecord, ...]
    optima: dict[Instance, int | None]


def _outcome(run: RunRecord | None) -> str:
    if run is None:
        return "–"
    if run.solved:
        return f"{run.cpu:.2f} s · {run.length}"
    if run.status is Status.SOLVED:
        return "invalid plan"
    return str(run.status.value)


def _by_instance(section: Section) -> dict[Instance, dict[str, RunRecord]]:
    table: dict[Instance, dict[str, RunRecord]] = defaultdict(dict)
    for run in section.runs:
        table[run.key.cell][run.key.planner] = run
    return table


def _ratio(pairs: Sequence[tuple[float, float]]) -> str:
    ratios = [a / b for a, b in pairs if b > 0]
    return f"{statistics.median(ratios):.2f} (n={len(ratios)})" if ratios else "–"


def _summary(section: Section) -> list[str]:
    table = _by_instance(section)
    groups: dict[tuple[str, str, str], list[Instance]] = defaultdict(list)
    for instance in table:
        groups[instance[:3]].append(instance)
    first = section.planners[0]
    body = []
    for (experiment, model, variant), instances in sorted(groups.items()):
        known = [i for i in instances if section.optima.get(i) is not None]
        for planner in section.planners:
            runs = [table[i].get(planner) for i in instances]
            solved = [r for r in runs if r is not None and r.solved]
            pairs = [(table[i][planner].cpu, table[i][first].cpu) for i in instances
                     if planner in table[i] and first in table[i]
                     and table[i][planner].solved and table[i][first].solved]
            quality = [table[i][planner].length / section.optima[i]  # type: ignore[operator]
                       for i in known if planner in table[i] and table[i][planner].solved
                       and section.optima[i]]
            cpu = statistics.median(r.cpu for r in solved) if solved else math.nan
            body.append([experiment, model, variant, planner, f"{len(solved)}/{len(instances)}",
                         f"{cpu:.2f}", _ratio(pairs) if planner != first else "1",
                         f"{statistics.fmean(quality):.3f} (n={len(quality)})" if quality
                         else "–", f"{len(known)}/{len(instances)}"])
    header = ["experiment", "model", "variant", "planner", "solved", "median CPU s (solved)",
              f"CPU / {first} (median, both solved)", "length / optimum (mean)",
              "optimum known"]
    return _table(header, body)


def _instances(section: Section) -> list[str]:
    table = _by_instance(section)
    body = []
    for instance in sorted(table):
        optimum = section.optima.get(instance)
        body.append([instance[0], instance[1], instance[2], str(instance[3]), f"{instance[4]}°",
                     str(instance[5]), "–" if optimum is None else str(optimum),
                     *(_outcome(table[instance].get(p)) for p in section.planners)])
    header = ["experiment", "model", "variant", "j*", "δ", "seed", "optimum",
              *section.planners]
    return _table(header, body)


def render(sections: Sequence[Section], cutoff: float, optimum_cutoff: float) -> str:
    """Markdown: per grid, a summary per (experiment, model) and a row per instance."""
    out = ["# artiplan: beyond the paper's models", "",
           f"Cutoff {cutoff:g} CPU s per run ({optimum_cutoff:g} s for the optimal reference); "
           "every run timed as a whole process (builtin as `artiplan solve`), its plan "
           "re-validated. An entry is CPU seconds · plan length, or the run's status.", ""]
    for section in sections:
        invalid = sum(1 for r in section.runs if r.valid is False)
        reference = section.grid.reference
        label = (reference.label if reference else
                 "computed per instance" if any(section.optima.values()) else "none")
        out += [f"## {section.grid.title} (`{section.name}`)", "", section.grid.notes, "",
                f"Invalid plans: {invalid}. Optimal reference: "
                f"{label}. Figure: `{section.name}.png`.",
                "", *_summary(section), "", "### Every instance", "", *_instances(section), ""]
    return "\n".join(out) + "\n"


def figure(section: Section, cutoff: float, path: Path) -> None:
    """Per panel of the grid, each planner's CPU time (median over seeds) along x; runs
    that did not solve are drawn at the cutoff as hollow markers."""
    plt = pyplot()
    panels: dict[str, dict[str, dict[int | str, list[RunRecord]]]] = defaultdict(
        lambda: defaultdict(lambda: defaultdict(list)))
    for run in section.runs:
        label, x = section.grid.panel(run.key)
        panels[label][run.key.planner][x].append(run)
    names = sorted(panels)
    columns = min(5, max(1, len(names)))
    rows = math.ceil(len(names) / columns) or 1
    fig, axes = plt.subplots(rows, columns, figsize=(3.6 * columns, 3.2 * rows + 0.6),
                             squeeze=False, sharey=True)
    for index, label in enumerate(names):
        ax = axes[index // columns][index % columns]
        for planner in section.planners:
            points = panels[label].get(planner, {})
            xs = sorted(points, key=lambda v: (isinstance(v, str), v))
            ys = [_median_cpu(points[x], cutoff) for x in xs]
            number = section.planners.index(planner)
            colour, marker = f"C{number % 10}", MARKERS[number % len(MARKERS)]
            ax.plot([str(x) for x in xs], ys, marker=marker, color=colour, label=planner)
            missed = [(str(x), y) for x, y in zip(xs, ys, strict=True)
                      if not all(r.solved for r in points[x])]
            if missed:
                ax.plot(*zip(*missed, strict=True), linestyle="none", marker=marker,
                        markersize=11, markerfacecolor="none", color=colour)
        ax.set_yscale("log")
        ax.axhline(cutoff, color="grey", linestyle="--", linewidth=1)
        ax.set_title(label, fontsize=9)
        ax.set_xlabel(section.grid.x_label, fontsize=8)
        ax.tick_params(labelsize=8)
        ax.grid(True, alpha=0.3)
    for index in range(len(names), rows * columns):
        axes[index // columns][index % columns].axis("off")
    axes[0][0].set_ylabel("CPU s (log; dashed: cutoff)")
    if axes[0][0].get_legend_handles_labels()[0]:
        axes[0][0].legend(fontsize=8)
    fig.suptitle(f"{section.grid.title}: CPU time per planner (hollow: not solved, drawn at "
                 "the cutoff)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)


def _median_cpu(runs: Sequence[RunRecord], cutoff: float) -> float:
    return max(1e-3, statistics.median(r.cpu if r.solved else cutoff for r in runs))
