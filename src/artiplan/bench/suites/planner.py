"""``artiplan bench planner``: the built-in planner against FD lama-first, same run.

Grids (conditional model): ``paper`` = j* 3..20 at 90° and j* ∈ {5,10,15,20} × {60,30}°,
both variants; ``cap`` = 3..14 links × {2,4,6,8,9,12,18,36} orientations, exact variant.
Each instance runs the builtin planner and then FD lama-first on the same files, each as a
whole process (:mod:`artiplan.bench.measure`), interleaved so both see the same load. The
report gives coverage, the median of the per-instance time ratios builtin/FD (instances
both solved; wall and CPU), mean plan length / the exact optimum, and peak memory; plus
grounding time (in-process) for 20 joints × 36 orientations and the basic model with 1000
joints at 30°. ``--quick`` runs a small subset of every part.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import option
from artiplan.bench.spec import RunKey, Task

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord

PAPER_CELLS = [(j, 90) for j in range(3, 21)] + [(j, s) for j in (5, 10, 15, 20) for s in (60, 30)]
CAP_CELLS = [(j, 360 // n) for j in range(3, 15) for n in (2, 4, 6, 8, 9, 12, 18, 36)]
QUICK_PAPER = [(4, 90), (8, 90), (12, 90), (5, 60), (10, 30)]
QUICK_CAP = [(4, 10), (6, 30), (8, 45), (10, 90)]
PEER = "fd-lama-first"


@dataclass(frozen=True, slots=True)
class PlannerOptions:
    """The options of ``bench planner``."""

    quick: bool = option(False, "a small subset of every part")
    grid: str = option("both", "grid cells to race on: the paper's, the CAP-style ones, both "
                       "(default) or none", choices=("paper", "cap", "both", "none"))
    seeds: int = option(1, "instances per cell, seeds 1..N", parse=values.count)
    timeout: float = option(300.0, "cutoff in CPU seconds per run", parse=values.seconds)
    search: str = option("default", "builtin search (default)")
    no_fd: bool = option(False, "builtin only (no ratios)")
    max_joints: int | None = option(None, "skip larger cells", parse=values.count)
    output: Path | None = option(None, "also write the report to this file", short="-o",
                                 aliases=("--out",))


#: One instance: the exact optimum, the builtin's run, FD's run (None with ``--no-fd``).
Trial = tuple[int, "RunRecord", "RunRecord | None"]


def _task(domain: Path, problem: Path, key: RunKey, options: PlannerOptions) -> Task:
    extra = (("search", options.search),) if key.planner == "builtin" else ()
    return Task(key, domain.read_text(encoding="utf-8"), problem.read_text(encoding="utf-8"),
                options.timeout, options=extra)


def _grid(options: PlannerOptions, name: str, cells: Sequence[tuple[int, int]],
          variants: Sequence[str], log: TextIO) -> list[str]:
    import tempfile

    from artiplan.bench.worker import run_task
    from artiplan.exact import optimal_length
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.pddl.parser import load_domain, load_problem

    trials: list[Trial] = []
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        for variant in variants:
            for joints, step in cells:
                if options.max_joints is not None and joints > options.max_joints:
                    continue
                for seed in range(1, options.seeds + 1):
                    instance = generate_instance(Model.CONDITIONAL, joints, step, seed,
                                                 Variant(variant))
                    folder = write_instance_files(instance, Path(tmp) / instance.name)
                    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
                    optimum = optimal_length(load_domain(domain), load_problem(problem))
                    key = RunKey(f"planner-{name}", "conditional", variant, joints, step, seed,
                                 "builtin")
                    ours = run_task(_task(domain, problem, key, options))
                    theirs = None if options.no_fd else run_task(
                        _task(domain, problem, RunKey(*key.cell, PEER), options))
                    trials.append((optimum, ours, theirs))
                    log.write(f"bench planner: {instance.name}: opt={optimum} "
                              f"builtin={ours.length} {ours.wall:.2f}s"
                              + (f" fd={theirs.length} {theirs.wall:.2f}s" if theirs else "")
                              + "\n")
                    log.flush()
    return _summary(name, variants, trials)


def _quality(pairs: Sequence[tuple[int, RunRecord | None]]) -> str:
    import statistics

    ratios = [r.length / opt for opt, r in pairs
              if r and r.solved and r.length and opt > 0]
    return f"{statistics.mean(ratios):.3f}" if ratios else "-"


def _planner_row(name: str, trials: Sequence[tuple[int, RunRecord | None]]) -> str:
    import statistics

    runs = [r for _, r in trials if r is not None]
    times = [r.wall for r in runs if r.solved]
    return (f"| {name} | {sum(1 for r in runs if r.solved)}/{len(trials)} | "
            f"{statistics.median(times) if times else float('nan'):.2f} | "
            f"{_quality(trials)} | {max((r.memory for r in runs), default=0):.0f} |")


def _summary(name: str, variants: Sequence[str], trials: Sequence[Trial]) -> list[str]:
    import statistics

    lines = [f"### {name} grid ({', '.join(variants)}; {len(trials)} instances)", "",
             "| planner | coverage | median s | mean length / optimum | peak MB |",
             "|---|---|---|---|---|",
             _planner_row("builtin", [(o, r) for o, r, _ in trials])]
    if any(t is not None for _, _, t in trials):
        lines.append(_planner_row(PEER, [(o, t) for o, _, t in trials]))
        both = [(r, t) for _, r, t in trials if r.solved and t and t.solved]
        if both:
            wall = statistics.median(r.wall / t.wall for r, t in both)
            cpu = statistics.median(r.cpu / t.cpu for r, t in both if t.cpu > 0)
            lines += [
                "",
                f"Median time ratio builtin / FD (per instance, both solved, n={len(both)}): "
                f"wall {wall:.3f}, CPU {cpu:.3f} (whole processes: interpreter start, "
                "parse, ground, search, validate)",
            ]
    return [*lines, ""]


def _grounding(quick: bool) -> list[str]:
    import statistics

    from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
    from artiplan.grounding.ground import ground
    from artiplan.instances import generate_instance
    from artiplan.pddl.parser import parse_domain, parse_problem

    lines = ["### Grounding (in-process), conditional model, 20 joints × 36 orientations", ""]
    for variant in (Variant.EXACT, Variant.PAPER):
        domain = parse_domain(domain_pddl(Model.CONDITIONAL, variant))
        instance = generate_instance(Model.CONDITIONAL, 20, 10, 1, variant)
        problem = parse_problem(problem_pddl(instance), domain=domain)
        # The grounder's own clock: the pass alone, without parsing.
        times = []
        for _ in range(1 if quick else 3):
            stats = ground(domain, problem).stats
            times.append(float(stats["ground_seconds"]))
        lines.append(
            f"- {variant.value}: {statistics.median(times):.2f} s (median of {len(times)}), "
            f"{stats['facts']} facts, {stats['operators']} operators, "
            f"{stats['conditional_effects']} distinct conditional effects"
        )
    return [*lines, ""]


def _basic(options: PlannerOptions) -> list[str]:
    import tempfile

    from artiplan.bench.worker import run_task
    from artiplan.exact import optimal_length
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.pddl.parser import load_domain, load_problem

    joints = 200 if options.quick else 1000
    instance = generate_instance(Model.BASIC, joints, 30, 1, Variant.EXACT)
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        folder = write_instance_files(instance, Path(tmp) / "basic")
        domain, problem = folder / "domain.pddl", folder / "problem.pddl"
        optimum = optimal_length(load_domain(domain), load_problem(problem))
        key = RunKey("planner-basic", "basic", "exact", joints, 30, 1, "builtin")
        run = run_task(_task(domain, problem, key, options))
    verdict = "optimal" if run.length == optimum else f"optimum {optimum}"
    return [
        f"### Basic model, {joints} joints at 30°",
        "",
        f"- builtin: {'solved' if run.solved else 'NOT solved'} in {run.wall:.2f} s "
        f"(whole process: parse, ground, search, validate), length {run.length} ({verdict}), "
        f"peak {run.memory:.0f} MB",
        "",
    ]


def run(options: PlannerOptions, log: TextIO) -> str:
    """Run the selected parts; returns the Markdown report (also written to ``--out``)."""
    from artiplan.engines.registry import create
    from artiplan.fileio import atomic_write_text

    create("builtin", search=options.search)  # a bad --search is one line, before any run
    lines = ["## bench planner: builtin vs FD lama-first (same run)", ""]
    if options.grid in ("paper", "both"):
        cells = QUICK_PAPER if options.quick else PAPER_CELLS
        lines += _grid(options, "paper", cells, ["exact", "paper"], log)
    if options.grid in ("cap", "both"):
        lines += _grid(options, "cap", QUICK_CAP if options.quick else CAP_CELLS, ["exact"], log)
    lines += _grounding(options.quick)
    lines += _basic(options)
    report = "\n".join(lines)
    if options.output is not None:
        atomic_write_text(options.output, report)
    return report
