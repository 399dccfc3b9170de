"""The experiment grid: the paper's cells, the quick size, and the progress bar."""

from __future__ import annotations

import io

from artiplan.bench.experiments import PaperConfig, optimum_key, run_keys
from artiplan.bench.progress import Progress


def test_full_grid_is_the_papers() -> None:
    keys = run_keys(PaperConfig(planners=("exact",)))
    by_experiment = {e: [k for k in keys if k.experiment == e] for e in ("E1", "E2", "E3")}
    assert len(by_experiment["E1"]) == 18 * 3  # j* 3..20 at 90°, three seeds
    assert len(by_experiment["E2"]) == 18 * 3
    assert len(by_experiment["E3"]) == 4 * 3 * 2 * 3  # j* x g* x both models x seeds
    assert {k.model for k in by_experiment["E2"]} == {"conditional"}
    assert {(k.joints, k.step) for k in by_experiment["E3"]} == {
        (j, s) for j in (5, 10, 15, 20) for s in (90, 60, 30)}
    assert len(set(keys)) == len(keys)


def test_quick_grid_is_small_and_shares_optima_across_experiments() -> None:
    keys = run_keys(PaperConfig.quick())
    assert len(keys) == (4 + 4 + 8) * 3
    optima = {optimum_key(k) for k in keys}
    # E1 and the basic half of E3 share their 90° instances, and so do E2 and E3.
    assert len(optima) < len(keys) // 3


def test_progress_reports_counts_and_an_eta() -> None:
    stream = io.StringIO()
    progress = Progress(4, stream, "runs")
    for solved in (True, False, True, True):
        progress.advance(solved)
    text = stream.getvalue()
    assert "4/4" in text and "100%" in text and "ETA" in text
    assert "(1 unsolved)" in text.splitlines()[-1]
