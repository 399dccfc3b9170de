"""Statistics of the report: the cutoff rule, unsupported runs, Wilcoxon edge cases, quality."""

from __future__ import annotations

import dataclasses

from artiplan.bench.records import RunRecord
from artiplan.bench.stats import cells, quality, supported_planners, wilcoxon

CUTOFF = 10.0


def _row(planner: str, seed: int, cpu: float, *, status: str = "solved", length: int = 5,
         optimum: int = 4, joints: int = 3) -> RunRecord:
    return RunRecord.from_row({"experiment": "E2", "model": "conditional", "variant": "exact",
            "joints": str(joints), "step": "90", "seed": str(seed), "planner": planner,
            "status": status, "cpu": str(cpu), "wall": str(cpu), "memory": "1",
            "length": str(length) if status == "solved" else "", "optimum": str(optimum),
            "valid": "true" if status == "solved" else "", "message": ""})


def test_unsolved_runs_count_as_the_cutoff_and_unsupported_ones_not_at_all() -> None:
    rows = [_row("a", 1, 1.0), _row("a", 2, 3.0, status="timeout"),
            _row("lpg", 1, 0.0, status="unsupported")]
    table = cells(rows, CUTOFF)
    cell = table[("a", "conditional", 3, 90)]
    assert cell.mean_cpu == (1.0 + CUTOFF) / 2
    assert (cell.runs, cell.solved, cell.unsolved) == (2, 1, 1)
    assert cell.mean_length == 5
    assert ("lpg", "conditional", 3, 90) not in table
    assert supported_planners(rows, "conditional") == ["a"]


def test_an_invalid_plan_is_unsolved() -> None:
    row = dataclasses.replace(_row("a", 1, 1.0), valid=False)
    assert cells([row], CUTOFF)[("a", "conditional", 3, 90)].solved == 0


def test_wilcoxon_finds_the_consistently_faster_planner() -> None:
    rows = [_row("fast", s, 0.1 * s) for s in range(1, 11)]
    rows += [_row("slow", s, 1.0 + s) for s in range(1, 11)]
    comparison = wilcoxon(rows, "fast", "slow", CUTOFF)
    assert comparison.pairs == comparison.nonzero == 10
    assert comparison.faster == "fast"
    assert comparison.significant
    assert comparison.p_value is not None and comparison.p_value < 0.01


def test_wilcoxon_with_all_ties_reports_no_test() -> None:
    rows = [_row("a", s, 50.0, status="timeout") for s in range(1, 8)]
    rows += [_row("b", s, 70.0, status="timeout") for s in range(1, 8)]
    comparison = wilcoxon(rows, "a", "b", CUTOFF)
    assert comparison.p_value is None and comparison.nonzero == 0
    assert "identical" in comparison.note


def test_wilcoxon_with_too_few_pairs_is_never_significant() -> None:
    rows = [_row("a", s, 0.1) for s in range(1, 4)] + [_row("b", s, 5.0) for s in range(1, 4)]
    comparison = wilcoxon(rows, "a", "b", CUTOFF)
    assert comparison.nonzero == 3
    assert not comparison.significant
    assert "cannot reach" in comparison.note


def test_wilcoxon_without_common_instances() -> None:
    comparison = wilcoxon([_row("a", 1, 1.0), _row("b", 2, 1.0)], "a", "b", CUTOFF)
    assert comparison.pairs == 0 and comparison.p_value is None


def test_quality_against_optimum_and_best_planner() -> None:
    rows = [_row("short", 1, 1.0, length=4), _row("long", 1, 1.0, length=6)]
    q = quality(rows, "conditional")
    assert q["short"].over_optimum == 0.0
    assert q["long"].over_optimum == 0.5
    assert q["long"].over_best == 0.5
    assert q["short"].over_best == 0.0


def test_the_optimal_planner_is_not_the_heuristic_reference() -> None:
    rows = [_row("exact", 1, 1.0, length=4), _row("short", 1, 1.0, length=5),
            _row("long", 1, 1.0, length=10)]
    q = quality(rows, "conditional")
    assert q["short"].over_best == 0.0
    assert q["long"].over_best == 1.0
    assert q["exact"].over_optimum == 0.0
