"""A fuzz run: draw the cases, run them in parallel, report the failures (docs/how-to/fuzz.md).

Each case is whole processes of the real ``artiplan`` (:mod:`artiplan.fuzz.oracle`), so the
workers are threads that wait on them. A failing case's files, command line and stderr are
written under ``REPORT/failures/NNNNN/`` so that it can be rerun by hand.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

from artiplan.fuzz.corpus import Seed
from artiplan.fuzz.oracle import Limits, Verdict, case_files, judge, write_files
from artiplan.fuzz.strategies import Case, draw_cases

#: The short run's per-case limits: ``solve --timeout 10``, 2000 MB per process.
DEFAULT_LIMITS = Limits(timeout=10.0, memory_mb=2000)


@dataclass(frozen=True, slots=True)
class FuzzConfig:
    """How many cases, from which seed, how parallel, with which per-case limits."""

    cases: int = 200
    seed: int = 0
    jobs: int = 2
    limits: Limits = DEFAULT_LIMITS
    report: Path | None = None
    #: Wall seconds after which no further case starts (None: run them all).
    budget: float | None = None


@dataclass(frozen=True, slots=True)
class FuzzReport:
    """Every case's verdict and the run's wall time."""

    config: FuzzConfig
    corpus: int
    verdicts: tuple[Verdict, ...]
    seconds: float

    @property
    def failures(self) -> tuple[Verdict, ...]:
        """The failing cases."""
        return tuple(v for v in self.verdicts if v.failure is not None)

    def summary(self) -> str:
        """The report: figures, exit codes seen, then one line per failure."""
        codes: dict[int, int] = {}
        for verdict in self.verdicts:
            codes[verdict.returncode] = codes.get(verdict.returncode, 0) + 1
        seen = ", ".join(f"{code}: {n}" for code, n in sorted(codes.items()))
        config = self.config
        lines = [
            f"artiplan fuzz: {len(self.verdicts)} cases, seed {config.seed}, corpus "
            f"{self.corpus} seeds, {config.jobs} jobs, timeout {config.limits.timeout:g} s, "
            f"memory {config.limits.memory_mb} MB, wall {self.seconds:.1f} s"
            + (f" (budget {config.budget:g} s: stopped after {len(self.verdicts)} of "
               f"{config.cases})" if len(self.verdicts) < config.cases else ""),
            f"exit codes: {seen}",
            f"failures: {len(self.failures)}",
        ]
        lines += [f"  case {v.number}: {v.failure}: artiplan {' '.join(v.argv)}"
                  for v in self.failures]
        return "\n".join(lines) + "\n"


def _keep(report: Path, verdict: Verdict, case: Case, corpus: Sequence[Seed]) -> None:
    """The failing case's files and what it did, for rerunning by hand."""
    folder = report / "failures" / f"{verdict.number:05d}"
    folder.mkdir(parents=True, exist_ok=True)
    write_files(folder, case_files(case, corpus))
    (folder / "case.txt").write_text(
        f"failure: {verdict.failure}\nexit: {verdict.returncode}\n"
        f"command (files in this directory): artiplan {' '.join(verdict.argv)}\n"
        f"case: {case!r}\n\nstderr:\n{verdict.stderr}\n", encoding="utf-8")


def _collect(futures: Sequence[Future[Verdict]], config: FuzzConfig, started: float,
             log: TextIO) -> list[Verdict]:
    """The verdicts in case order, with progress on ``log``; past the budget, the cases
    not started yet are cancelled."""
    verdicts: list[Verdict] = []
    for future in futures:
        if future.cancelled():
            continue
        verdict = future.result()
        verdicts.append(verdict)
        if verdict.failure is not None:
            log.write(f"artiplan fuzz: case {verdict.number} fails: {verdict.failure}\n")
        if len(verdicts) % 100 == 0:
            log.write(f"artiplan fuzz: {len(verdicts)}/{len(futures)} cases, "
                      f"{sum(v.failure is not None for v in verdicts)} failing, "
                      f"{time.monotonic() - started:.0f} s\n")
            log.flush()
        if config.budget is not None and time.monotonic() - started > config.budget:
            for later in futures:
                later.cancel()  # those not started yet; the running ones finish
    return verdicts


def run_fuzz(config: FuzzConfig, corpus: Sequence[Seed], log: TextIO) -> FuzzReport:
    """Draw ``config.cases`` cases from ``config.seed`` and run them; progress on ``log``."""
    started = time.monotonic()
    cases = draw_cases(len(corpus), config.cases, config.seed)
    with tempfile.TemporaryDirectory(prefix="artiplan-fuzz-") as tmp, \
            ThreadPoolExecutor(max_workers=max(1, config.jobs)) as pool:
        futures = [pool.submit(judge, number, case, corpus, config.limits, Path(tmp))
                   for number, case in enumerate(cases)]
        try:
            verdicts = _collect(futures, config, started, log)
        except BaseException:  # Ctrl-C or SIGTERM: the cases not started are dropped
            for future in futures:
                future.cancel()
            raise
    report = FuzzReport(config, len(corpus), tuple(verdicts), time.monotonic() - started)
    if config.report is not None:
        for verdict in report.failures:
            _keep(config.report, verdict, cases[verdict.number], corpus)
    return report
