"""``artiplan bench teriyaki``: our planners on the authors' data set (domain_m_0 problems).

Each run also carries the length of Probe's plan from the data set
(``plans/probe-nomacro``); a missing plan file means Probe found no plan.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import SweepOptions, option
from artiplan.bench.records import COLUMNS
from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord
    from artiplan.bench.spec import Task

DEFAULT_PLANNERS = ("builtin", "fd-lama-first")
TERIYAKI_COLUMNS = (*COLUMNS, "problem", "probe_length")
#: The data set as seen from the repository root (the shared folder beside it).
DEFAULT_DATA = Path("..") / "shared" / "external" / "teriyaki"


@dataclass(frozen=True, slots=True)
class TeriyakiOptions(SweepOptions):
    """The options of ``bench teriyaki``: the shared sweep options, then the data set's."""

    output: Path = option(Path("bench-teriyaki"), "output directory (default bench-teriyaki)",
                          short="-o")
    data: Path = option(DEFAULT_DATA,
                        "the data set directory (default ../shared/external/teriyaki)")
    limit: int | None = option(None, "only the first N problems (in name order)",
                               parse=values.count)


def probe_length(data: Path, problem: str) -> int | None:
    """Length of Probe's plan for ``problem`` (``pNNNNN``), None if Probe found none."""
    from artiplan.validate.planfile import load_plan

    path = data / "plans" / "probe-nomacro" / f"{problem}.plan"
    return len(load_plan(path)) if path.exists() else None


def _planner_line(own: Sequence[RunRecord], cutoff: float) -> str:
    """One planner's table row: solved, CPU, length against Probe's, failures."""
    import statistics
    from collections import Counter

    from artiplan.bench.stats import charged_cpu

    solved = [r for r in own if r.solved]
    # Runs Probe also solved; an empty plan (goal true initially, e.g. p00042) has no ratio.
    both = [(r.length, int(r.column("probe_length"))) for r in solved
            if r.column("probe_length") and r.length is not None]
    times = [charged_cpu(r, cutoff) for r in own]
    ratios = [mine / probe for mine, probe in both if probe > 0]
    ratio = statistics.fmean(ratios) if ratios else None
    mine = statistics.fmean(length for length, _ in both) if both else None
    probe = statistics.fmean(length for _, length in both) if both else None
    rescued = sum(1 for r in solved if not r.column("probe_length"))
    invalid = sum(1 for r in own if r.valid is False)
    failures = Counter(f"{r.status.value}: {r.message[:60]}" for r in own if not r.solved)
    common = failures.most_common(1)[0][0] if failures else "–"
    common = common.replace("|", "/")
    return (f"| {own[0].key.planner} | {len(solved)}/{len(own)} | {statistics.fmean(times):.2f} "
            f"| {statistics.median(times):.2f} | "
            f"{'–' if mine is None else f'{mine:.1f}'} | "
            f"{'–' if probe is None else f'{probe:.1f}'} | "
            f"{'–' if ratio is None else f'{ratio:.2f}'} | {rescued} | {invalid} | "
            f"{common} |")


def render(runs: Sequence[RunRecord], cutoff: float) -> str:
    """Markdown: per planner, solved count, CPU and plan length against Probe's."""
    out = ["# artiplan on the authors' data set (TERIYAKI, domain_m_0)", "",
           f"Cutoff {cutoff:g} CPU s, every run timed as a whole process. Probe's plans are "
           "from the data set (`plans/probe-nomacro`); a missing plan counts as Probe "
           "unsolved.", ""]
    problems = {r.column("problem"): r.column("probe_length") for r in runs}
    probe_solved = sum(1 for length in problems.values() if length)
    out += [f"Probe (from the data set): {probe_solved}/{len(problems)} solved.", "",
            "| planner | solved | mean CPU s | median CPU s | mean length | Probe's mean length "
            "(same problems) | length / Probe's | solved where Probe failed | invalid | "
            "most common failure |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for planner in dict.fromkeys(r.key.planner for r in runs):
        out.append(_planner_line([r for r in runs if r.key.planner == planner], cutoff))
    return "\n".join(out) + "\n"


def _tasks(data: Path, problem_files: Sequence[Path], planners: Sequence[str],
           timeout: float, options: Mapping[str, tuple[tuple[str, str], ...]]) -> list[Task]:
    from artiplan.bench.spec import RunKey, Task

    domain_text = (data / "domains" / "domain_m_0.pddl").read_text(encoding="utf-8")
    tasks = []
    for path in problem_files:
        name = path.stem
        length = probe_length(data, name)
        extra = (("problem", name), ("probe_length", "" if length is None else str(length)))
        number = int(name.lstrip("p")) if name.lstrip("p").isdigit() else 0
        for planner in planners:
            key = RunKey("teriyaki", "m_0", "authors", 3, 15, number, planner)
            tasks.append(Task(key, domain_text, path.read_text(encoding="utf-8"), timeout,
                              extra=extra, options=options.get(planner, ())))
    return tasks


def run(options: TeriyakiOptions, log: TextIO) -> str:
    """Run the planners on every domain_m_0 problem; write results.csv and report.md."""
    from artiplan.bench.sweep import (
        start_sweep,
        sweep,
    )
    from artiplan.fileio import atomic_write_text

    start = start_sweep(options, DEFAULT_PLANNERS, log)
    data = options.data
    if not (data / "domains" / "domain_m_0.pddl").exists():
        raise InputError("the data set has no domains/domain_m_0.pddl", file=str(data))
    problem_files = sorted((data / "problems").glob("p*.pddl"))
    if options.limit is not None:
        if options.limit < 1:
            raise InputError(f"--limit must be at least 1, got {options.limit}")
        problem_files = problem_files[: options.limit]
    if not problem_files:
        raise InputError("the data set has no problems/p*.pddl", file=str(data))
    timeout = options.timeout if options.timeout is not None else 60.0
    tasks = _tasks(data, problem_files, start.planners, timeout, start.options)
    output = options.output
    output.mkdir(exist_ok=True)
    runs = sweep(tasks, output / "results.csv", resume=options.resume, jobs=start.jobs,
                 dask_address=options.dask, stream=log, label="runs",
                 columns=TERIYAKI_COLUMNS, retry_errors=options.retry_errors)
    atomic_write_text(output / "report.md", render(runs, timeout))
    log.write(f"wrote {output / 'results.csv'} ({len(runs)} runs) and report.md\n")
    return ""
