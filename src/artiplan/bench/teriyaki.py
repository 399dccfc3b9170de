"""``artiplan bench teriyaki``: our planners on the authors' data set (domain_m_0 problems).

Each row also carries the length of Probe's plan from the data set
(``plans/probe-nomacro``); a missing plan file means Probe found no plan.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from artiplan.bench.journal import COLUMNS
from artiplan.bench.paper import add_common_arguments, check_common
from artiplan.bench.spec import RunKey, Task
from artiplan.bench.stats import Row, charged_cpu, is_solved
from artiplan.errors import InputError

DEFAULT_PLANNERS = ("builtin", "fd-lama-first")
TERIYAKI_COLUMNS = (*COLUMNS, "problem", "probe_length")
#: The data set as seen from the repository root (the shared folder beside it).
DEFAULT_DATA = Path("..") / "shared" / "external" / "teriyaki"


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench teriyaki``."""
    add_common_arguments(parser, "bench-teriyaki")
    parser.add_argument("--data", type=Path, default=DEFAULT_DATA,
                        help="the data set directory (default ../shared/external/teriyaki)")
    parser.add_argument("--limit", type=int, default=None,
                        help="only the first N problems (in name order)")


def probe_length(data: Path, problem: str) -> int | None:
    """Length of Probe's plan for ``problem`` (``pNNNNN``), None if Probe found none."""
    from artiplan.validate.planfile import load_plan

    path = data / "plans" / "probe-nomacro" / f"{problem}.plan"
    return len(load_plan(path)) if path.exists() else None


def render(rows: Sequence[Row], cutoff: float) -> str:
    """Markdown: per planner, solved count, CPU and plan length against Probe's."""
    out = ["# artiplan on the authors' data set (TERIYAKI, domain_m_0)", "",
           f"Cutoff {cutoff:g} CPU s. Probe's plans are from the data set (`plans/probe-"
           "nomacro`); a missing plan counts as Probe unsolved.", ""]
    problems = {r["problem"]: r["probe_length"] for r in rows}
    probe_solved = sum(1 for length in problems.values() if length)
    out += [f"Probe (from the data set): {probe_solved}/{len(problems)} solved.", "",
            "| planner | solved | mean CPU s | median CPU s | mean length | Probe's mean length "
            "(same problems) | length / Probe's | solved where Probe failed | invalid | "
            "most common failure |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for planner in dict.fromkeys(r["planner"] for r in rows):
        own = [r for r in rows if r["planner"] == planner]
        solved = [r for r in own if is_solved(r)]
        both = [r for r in solved if r["probe_length"] and r["length"]]
        times = [charged_cpu(r, cutoff) for r in own]
        # An empty plan (goal true initially, e.g. p00042) has no length ratio.
        ratios = [int(r["length"]) / int(r["probe_length"]) for r in both
                  if int(r["probe_length"]) > 0]
        ratio = statistics.fmean(ratios) if ratios else None
        mine = statistics.fmean(int(r["length"]) for r in both) if both else None
        probe = statistics.fmean(int(r["probe_length"]) for r in both) if both else None
        rescued = sum(1 for r in solved if not r["probe_length"])
        invalid = sum(1 for r in own if r["valid"] == "false")
        failures = Counter(f"{r['status']}: {r['message'][:60]}" for r in own if not is_solved(r))
        common = failures.most_common(1)[0][0] if failures else "–"
        common = common.replace("|", "/")
        out.append(f"| {planner} | {len(solved)}/{len(own)} | {statistics.fmean(times):.2f} | "
                   f"{statistics.median(times):.2f} | "
                   f"{'–' if mine is None else f'{mine:.1f}'} | "
                   f"{'–' if probe is None else f'{probe:.1f}'} | "
                   f"{'–' if ratio is None else f'{ratio:.2f}'} | {rescued} | {invalid} | "
                   f"{common} |")
    return "\n".join(out) + "\n"


def run(args: argparse.Namespace) -> int:
    """Run the planners on every domain_m_0 problem; write results.csv and report.md."""
    from artiplan.bench.paper import resolve_planners
    from artiplan.bench.sweep import sweep
    from artiplan.fileio import atomic_write_text

    jobs = check_common(args)
    planners = resolve_planners(args.planners, DEFAULT_PLANNERS)
    data: Path = args.data
    domain = data / "domains" / "domain_m_0.pddl"
    if not domain.exists():
        raise InputError("the data set has no domains/domain_m_0.pddl", file=str(data))
    problem_files = sorted((data / "problems").glob("p*.pddl"))
    if args.limit is not None:
        if args.limit < 1:
            raise InputError(f"--limit must be at least 1, got {args.limit}")
        problem_files = problem_files[: args.limit]
    if not problem_files:
        raise InputError("the data set has no problems/p*.pddl", file=str(data))
    timeout = args.timeout if args.timeout is not None else 60.0
    domain_text = domain.read_text(encoding="utf-8")
    tasks = []
    for path in problem_files:
        name = path.stem
        length = probe_length(data, name)
        extra = (("problem", name), ("probe_length", "" if length is None else str(length)))
        number = int(name.lstrip("p")) if name.lstrip("p").isdigit() else 0
        for planner in planners:
            key = RunKey("teriyaki", "m_0", "authors", 3, 15, number, planner)
            tasks.append(Task(key, domain_text, path.read_text(encoding="utf-8"), timeout,
                              extra=extra))
    output: Path = args.output
    output.mkdir(exist_ok=True)
    rows = sweep(tasks, output / "results.csv", resume=args.resume, jobs=jobs,
                 dask_address=args.dask, stream=sys.stderr, label="runs",
                 columns=TERIYAKI_COLUMNS, retry_errors=args.retry_errors)
    atomic_write_text(output / "report.md", render(rows, timeout))
    print(f"wrote {output / 'results.csv'} ({len(rows)} runs) and report.md", file=sys.stderr)
    return 0
