"""Statistics over run records: per-cell means with the cutoff rule, Wilcoxon tests, quality.

As in the paper, an unsolved run counts as the cutoff (and is marked); runs whose planner
answered ``unsupported`` are left out altogether. A plan the validator rejects is unsolved.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from artiplan.bench.records import RunRecord

#: Below this many non-zero paired differences a two-sided test cannot reach p < 0.05.
MIN_PAIRS = 6


def median(values: Sequence[float]) -> float | None:
    """The median, or None for no values."""
    return statistics.median(values) if values else None


def charged_cpu(run: RunRecord, cutoff: float) -> float:
    """CPU seconds as the paper counts them: the cutoff for every unsolved run."""
    return min(run.cpu, cutoff) if run.solved else cutoff


@dataclass(frozen=True, slots=True)
class Cell:
    """One planner on one (model, j*, g*) cell, over its seeds."""

    runs: int
    solved: int
    mean_cpu: float
    mean_length: float | None
    mean_optimum: float | None

    @property
    def unsolved(self) -> int:
        """Runs counted at the cutoff."""
        return self.runs - self.solved


def _mean(values: Sequence[float]) -> float | None:
    return statistics.fmean(values) if values else None


def cells(
    runs: Iterable[RunRecord], cutoff: float
) -> dict[tuple[str, str, int, int], Cell]:
    """(planner, model, joints, step) → :class:`Cell`, unsupported runs left out."""
    groups: dict[tuple[str, str, int, int], list[RunRecord]] = defaultdict(list)
    for run in runs:
        if run.supported:
            groups[(run.key.planner, run.key.model, run.key.joints, run.key.step)].append(run)
    result: dict[tuple[str, str, int, int], Cell] = {}
    for key, group in groups.items():
        solved = [run for run in group if run.solved]
        result[key] = Cell(
            runs=len(group),
            solved=len(solved),
            mean_cpu=statistics.fmean(charged_cpu(run, cutoff) for run in group),
            mean_length=_mean([float(run.length) for run in solved if run.length is not None]),
            mean_optimum=_mean([float(run.optimum) for run in group if run.optimum is not None]),
        )
    return result


def supported_planners(runs: Iterable[RunRecord], model: str) -> list[str]:
    """Planners with at least one supported run on ``model``, in first-seen order."""
    seen: dict[str, bool] = {}
    for run in runs:
        if run.key.model == model:
            seen[run.key.planner] = seen.get(run.key.planner, False) or run.supported
    return [planner for planner, ok in seen.items() if ok]


@dataclass(frozen=True, slots=True)
class Comparison:
    """A Wilcoxon signed-rank test of two planners' charged CPU times on the same instances."""

    first: str
    second: str
    pairs: int
    nonzero: int
    statistic: float | None
    p_value: float | None
    faster: str | None
    note: str

    @property
    def significant(self) -> bool:
        """p < 0.05 with enough pairs to mean it."""
        return self.p_value is not None and self.p_value < 0.05 and self.nonzero >= MIN_PAIRS


def wilcoxon(runs: Sequence[RunRecord], first: str, second: str, cutoff: float) -> Comparison:
    """Paired two-sided test on instances both planners ran (ties and zeros handled)."""
    from scipy.stats import wilcoxon as scipy_wilcoxon

    def by_instance(planner: str) -> dict[tuple[str, str, str, int, int, int], float]:
        return {r.key.cell: charged_cpu(r, cutoff)
                for r in runs if r.key.planner == planner and r.supported}

    a, b = by_instance(first), by_instance(second)
    common = sorted(a.keys() & b.keys())
    differences = [a[k] - b[k] for k in common]
    nonzero = [d for d in differences if d != 0.0]
    faster = None
    if nonzero:
        median = statistics.median(differences)
        if median != 0.0:
            faster = first if median < 0 else second
        else:
            faster = first if sum(nonzero) < 0 else second
    if not common:
        return Comparison(first, second, 0, 0, None, None, None, "no common instances")
    if not nonzero:
        return Comparison(first, second, len(common), 0, None, None, None,
                          "identical times on every instance (e.g. all at the cutoff)")
    # zero_method="wilcox" drops tied pairs (both timed out, equal times), as is standard.
    test = scipy_wilcoxon(differences, zero_method="wilcox", alternative="two-sided")
    p_value = float(test.pvalue)
    statistic = float(test.statistic)
    note = ""
    if len(nonzero) < MIN_PAIRS:
        note = f"only {len(nonzero)} non-tied pairs: cannot reach p < 0.05"
    if math.isnan(p_value):
        return Comparison(first, second, len(common), len(nonzero), None, None, faster,
                          "test undefined")
    return Comparison(first, second, len(common), len(nonzero), statistic, p_value, faster, note)


@dataclass(frozen=True, slots=True)
class Quality:
    """Plan quality of one planner on one model over its valid plans."""

    plans: int
    mean_length: float | None
    over_optimum: float | None  # mean of length / optimum − 1
    over_best: float | None  # mean of length / shortest non-optimal planner's plan − 1


def quality(runs: Sequence[RunRecord], model: str, optimal: Sequence[str] = ("exact",)
            ) -> dict[str, Quality]:
    """Per planner on ``model``: lengths against the optimum and against the shortest plan of
    the other, non-optimal planners on the same instance (the paper's comparison)."""
    mine = [(r, r.length) for r in runs
            if r.key.model == model and r.solved and r.length is not None]
    shortest: dict[tuple[str, str, str, int, int, int], int] = {}
    for r, length in mine:
        if r.key.planner not in optimal:
            shortest[r.key.cell] = min(shortest.get(r.key.cell, 1 << 30), length)
    result: dict[str, Quality] = {}
    for planner in dict.fromkeys(r.key.planner for r, _ in mine):
        own = [(r, length) for r, length in mine if r.key.planner == planner]
        lengths = [length for _, length in own]
        vs_optimum = [length / r.optimum - 1 for r, length in own
                      if r.optimum is not None and r.optimum > 0]
        vs_best = [length / shortest[r.key.cell] - 1 for r, length in own
                   if shortest.get(r.key.cell, 0) > 0]
        result[planner] = Quality(len(own), _mean(lengths), _mean(vs_optimum), _mean(vs_best))
    return result
