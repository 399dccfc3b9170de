"""The fuzz suite's short run, part of ``make test``: 200 seeded cases of the real
``artiplan validate`` and ``solve`` on the mutated corpus, none of which may fail (README,
*Fuzzing*; the long run is ``make fuzz``)."""

from __future__ import annotations

import io
from pathlib import Path

from artiplan.fuzz.corpus import load_corpus
from artiplan.fuzz.oracle import Limits
from artiplan.fuzz.runner import FuzzConfig, run_fuzz

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "pddl"
SHORT = FuzzConfig(cases=200, seed=0, jobs=2, limits=Limits(timeout=10.0, memory_mb=2000))


def test_the_short_fuzz_run_finds_nothing(tmp_path: Path,
                                          teriyaki_if_present: Path | None) -> None:
    corpus = load_corpus([FIXTURES], teriyaki_if_present)
    log = io.StringIO()
    report = run_fuzz(FuzzConfig(SHORT.cases, SHORT.seed, SHORT.jobs, SHORT.limits, tmp_path),
                      corpus, log)
    assert len(report.verdicts) == SHORT.cases
    # The cases reach past the reader: some solve or validate, some are judged invalid.
    codes = {v.returncode for v in report.verdicts}
    assert {0, 1, 2} <= codes
    assert not report.failures, report.summary()
