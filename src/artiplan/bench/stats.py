"""Statistics over results rows: per-cell means with the cutoff rule, Wilcoxon tests, quality.

As in the paper, an unsolved run counts as the cutoff (and is marked); runs whose planner
answered ``unsupported`` are left out altogether. A plan the validator rejects is unsolved.
"""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

Row = dict[str, str]

#: Below this many non-zero paired differences a two-sided test cannot reach p < 0.05.
MIN_PAIRS = 6


def is_supported(row: Row) -> bool:
    """False for a run whose planner does not handle the model (e.g. conditional effects)."""
    return row["status"] != "unsupported"


def is_solved(row: Row) -> bool:
    """Solved with a plan the validator accepted (or could not judge)."""
    return row["status"] == "solved" and row["valid"] != "false"


def charged_cpu(row: Row, cutoff: float) -> float:
    """CPU seconds as the paper counts them: the cutoff for every unsolved run."""
    return min(float(row["cpu"]), cutoff) if is_solved(row) else cutoff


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
    rows: Iterable[Row], cutoff: float
) -> dict[tuple[str, str, int, int], Cell]:
    """(planner, model, joints, step) → :class:`Cell`, unsupported runs left out."""
    groups: dict[tuple[str, str, int, int], list[Row]] = defaultdict(list)
    for row in rows:
        if is_supported(row):
            key = (row["planner"], row["model"], int(row["joints"]), int(row["step"]))
            groups[key].append(row)
    result: dict[tuple[str, str, int, int], Cell] = {}
    for key, group in groups.items():
        solved = [row for row in group if is_solved(row)]
        result[key] = Cell(
            runs=len(group),
            solved=len(solved),
            mean_cpu=statistics.fmean(charged_cpu(row, cutoff) for row in group),
            mean_length=_mean([float(row["length"]) for row in solved if row["length"]]),
            mean_optimum=_mean([float(row["optimum"]) for row in group if row["optimum"]]),
        )
    return result


def supported_planners(rows: Iterable[Row], model: str) -> list[str]:
    """Planners with at least one supported run on ``model``, in first-seen order."""
    seen: dict[str, bool] = {}
    for row in rows:
        if row["model"] == model:
            seen[row["planner"]] = seen.get(row["planner"], False) or is_supported(row)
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


def wilcoxon(rows: Sequence[Row], first: str, second: str, cutoff: float) -> Comparison:
    """Paired two-sided test on instances both planners ran (ties and zeros handled)."""
    from scipy.stats import wilcoxon as scipy_wilcoxon

    def by_instance(planner: str) -> dict[tuple[str, ...], float]:
        return {
            (r["experiment"], r["model"], r["variant"], r["joints"], r["step"], r["seed"]):
                charged_cpu(r, cutoff)
            for r in rows if r["planner"] == planner and is_supported(r)
        }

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


def quality(rows: Sequence[Row], model: str, optimal: Sequence[str] = ("exact",)
            ) -> dict[str, Quality]:
    """Per planner on ``model``: lengths against the optimum and against the shortest plan of
    the other, non-optimal planners on the same instance (the paper's comparison)."""
    mine = [r for r in rows if r["model"] == model and is_solved(r) and r["length"]]
    shortest: dict[tuple[str, ...], int] = {}
    for r in mine:
        if r["planner"] in optimal:
            continue
        k = (r["experiment"], r["variant"], r["joints"], r["step"], r["seed"])
        shortest[k] = min(shortest.get(k, 1 << 30), int(r["length"]))
    result: dict[str, Quality] = {}
    for planner in dict.fromkeys(r["planner"] for r in mine):
        own = [r for r in mine if r["planner"] == planner]
        lengths = [int(r["length"]) for r in own]
        vs_optimum = [int(r["length"]) / int(r["optimum"]) - 1 for r in own
                      if r["optimum"] and int(r["optimum"]) > 0]
        vs_best = []
        for r in own:
            best = shortest.get((r["experiment"], r["variant"], r["joints"], r["step"], r["seed"]),
                                0)
            if best > 0:
                vs_best.append(int(r["length"]) / best - 1)
        result[planner] = Quality(len(own), _mean(lengths), _mean(vs_optimum), _mean(vs_best))
    return result
