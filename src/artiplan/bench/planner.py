"""``artiplan bench planner``: the built-in planner against FD lama-first, same run.

Grids (conditional model): ``paper`` = j* 3..20 at 90° and j* ∈ {5,10,15,20} × {90,60,30}°,
both variants; ``cap`` = 3..14 links × {2,4,6,8,9,12,18,36} orientations, exact variant.
Each instance runs the builtin planner (``artiplan solve --json`` in a fresh process, so
time and peak memory are its own) and then FD lama-first on the same files, interleaved so
both see the same load. The report gives coverage, the median of the per-instance time
ratios builtin/FD (instances both solved; wall and CPU, both whole processes), mean plan
length / the exact optimum, and peak memory; plus grounding time for 20 joints × 36
orientations and the basic model with 1000 joints at 30°. ``--quick`` runs a small subset
of every part.
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

PAPER_CELLS = [(j, 90) for j in range(3, 21)] + [(j, s) for j in (5, 10, 15, 20) for s in (60, 30)]
CAP_CELLS = [(j, 360 // n) for j in range(3, 15) for n in (2, 4, 6, 8, 9, 12, 18, 36)]
QUICK_PAPER = [(4, 90), (8, 90), (12, 90), (5, 60), (10, 30)]
QUICK_CAP = [(4, 10), (6, 30), (8, 45), (10, 90)]


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench planner``."""
    parser.add_argument("--quick", action="store_true", help="a small subset of every part")
    parser.add_argument("--grid", choices=("paper", "cap", "both", "none"), default="both")
    parser.add_argument("--seeds", type=int, default=1, help="instances per cell, seeds 1..N")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per run")
    parser.add_argument("--search", default="default", help="builtin search (default)")
    parser.add_argument("--no-fd", action="store_true", help="builtin only (no ratios)")
    parser.add_argument("--max-joints", type=int, default=None, help="skip larger cells")
    parser.add_argument("--out", type=Path, default=None, help="also write the report here")


@dataclass(frozen=True, slots=True)
class Run:
    """One planner on one instance."""

    solved: bool
    seconds: float
    length: int | None
    memory_mb: float
    cpu: float = 0.0


def _builtin(domain: Path, problem: Path, search: str, timeout: float) -> Run:
    argv = [
        sys.executable,
        "-m",
        "artiplan.cli.main",
        "solve",
        str(domain),
        str(problem),
        "--search",
        search,
        "--timeout",
        str(timeout),
        "--json",
        "--quiet",
    ]
    started = time.perf_counter()
    cpu_before = _children_cpu()
    try:
        done = subprocess.run(
            argv, capture_output=True, text=True, timeout=timeout + 60, check=False
        )
    except subprocess.TimeoutExpired:
        return Run(False, timeout, None, 0.0)
    seconds = time.perf_counter() - started
    cpu = _children_cpu() - cpu_before
    try:
        payload = json.loads(done.stdout)
    except json.JSONDecodeError:
        return Run(False, seconds, None, 0.0)
    solved = payload["status"] == "solved"
    return Run(solved, seconds, payload["cost"], float(payload["peak_memory_mb"]), cpu)


def _children_cpu() -> float:
    """CPU seconds (user + system) of the waited-for children, whole process included."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _fd(domain: Path, problem: Path, timeout: float) -> Run:
    from artiplan.engines import registry
    from artiplan.engines.protocol import Limits, Status

    started = time.perf_counter()
    result = registry.create("fd-lama-first").solve(
        domain, problem, Limits(cpu_seconds=timeout, wall_seconds=timeout)
    )
    seconds = time.perf_counter() - started
    solved = result.status is Status.SOLVED and result.plan is not None
    length = len(result.plan) if result.plan is not None else None
    return Run(solved, seconds, length, result.peak_memory_mb, result.cpu_seconds)


def _grid(args: Any, name: str, cells: list[tuple[int, int]], variants: list[str]) -> list[str]:
    from artiplan.exact import optimal_length
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.pddl.parser import load_domain, load_problem

    rows: list[tuple[int, Run, Run | None]] = []
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        for variant in variants:
            for joints, step in cells:
                if args.max_joints is not None and joints > args.max_joints:
                    continue
                for seed in range(1, args.seeds + 1):
                    instance = generate_instance(
                        Model.CONDITIONAL, joints, step, seed, Variant(variant)
                    )
                    folder = write_instance_files(instance, Path(tmp) / instance.name)
                    domain, problem = folder / "domain.pddl", folder / "problem.pddl"
                    optimum = optimal_length(load_domain(domain), load_problem(problem))
                    ours = _builtin(domain, problem, args.search, args.timeout)
                    theirs = None if args.no_fd else _fd(domain, problem, args.timeout)
                    rows.append((optimum, ours, theirs))
                    print(
                        f"bench planner: {instance.name}: opt={optimum} "
                        f"builtin={ours.length} {ours.seconds:.2f}s"
                        + (f" fd={theirs.length} {theirs.seconds:.2f}s" if theirs else ""),
                        file=sys.stderr,
                        flush=True,
                    )
    return _summary(name, variants, rows)


def _quality(rows: list[tuple[int, Run | None]]) -> str:
    ratios = [r.length / opt for opt, r in rows if r and r.solved and r.length and opt > 0]
    return f"{statistics.mean(ratios):.3f}" if ratios else "-"


def _summary(name: str, variants: list[str], rows: list[tuple[int, Run, Run | None]]) -> list[str]:
    n = len(rows)
    ours_solved = sum(1 for _, r, _ in rows if r.solved)
    lines = [f"### {name} grid ({', '.join(variants)}; {n} instances)", ""]
    lines.append("| planner | coverage | median s | mean length / optimum | peak MB |")
    lines.append("|---|---|---|---|---|")
    ours_times = [r.seconds for _, r, _ in rows if r.solved]
    lines.append(
        f"| builtin | {ours_solved}/{n} | "
        f"{statistics.median(ours_times) if ours_times else float('nan'):.2f} | "
        f"{_quality([(o, r) for o, r, _ in rows])} | "
        f"{max((r.memory_mb for _, r, _ in rows), default=0):.0f} |"
    )
    if any(t is not None for _, _, t in rows):
        fd_times = [t.seconds for _, _, t in rows if t and t.solved]
        fd_solved = sum(1 for _, _, t in rows if t and t.solved)
        lines.append(
            f"| fd-lama-first | {fd_solved}/{n} | "
            f"{statistics.median(fd_times) if fd_times else float('nan'):.2f} | "
            f"{_quality([(o, t) for o, _, t in rows])} | "
            f"{max((t.memory_mb for _, _, t in rows if t), default=0):.0f} |"
        )
        both = [(r, t) for _, r, t in rows if r.solved and t and t.solved]
        if both:
            wall = statistics.median(r.seconds / t.seconds for r, t in both)
            cpu = statistics.median(r.cpu / t.cpu for r, t in both if t.cpu > 0)
            lines += [
                "",
                f"Median time ratio builtin / FD (per instance, both solved, n={len(both)}): "
                f"wall {wall:.3f}, CPU {cpu:.3f} (whole processes: interpreter start, "
                "parse, ground, search, validate)",
            ]
    return [*lines, ""]


def _grounding(quick: bool) -> list[str]:
    from artiplan.formulations import Model, Variant, domain_pddl, problem_pddl
    from artiplan.grounding.ground import ground
    from artiplan.instances import generate_instance
    from artiplan.pddl.parser import parse_domain, parse_problem

    lines = ["### Grounding, conditional model, 20 joints × 36 orientations", ""]
    for variant in (Variant.EXACT, Variant.PAPER):
        domain = parse_domain(domain_pddl(Model.CONDITIONAL, variant))
        instance = generate_instance(Model.CONDITIONAL, 20, 10, 1, variant)
        problem = parse_problem(problem_pddl(instance), domain=domain)
        times = []
        for _ in range(1 if quick else 3):
            task = ground(domain, problem)
            times.append(float(task.stats["ground_seconds"]))
        lines.append(
            f"- {variant.value}: {statistics.median(times):.2f} s (median of {len(times)}), "
            f"{task.stats['facts']} facts, {task.stats['operators']} operators, "
            f"{task.stats['conditional_effects']} distinct conditional effects"
        )
    return [*lines, ""]


def _basic(args: Any) -> list[str]:
    from artiplan.exact import optimal_length
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.pddl.parser import load_domain, load_problem

    joints = 200 if args.quick else 1000
    instance = generate_instance(Model.BASIC, joints, 30, 1, Variant.EXACT)
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-") as tmp:
        folder = write_instance_files(instance, Path(tmp) / "basic")
        domain, problem = folder / "domain.pddl", folder / "problem.pddl"
        optimum = optimal_length(load_domain(domain), load_problem(problem))
        run = _builtin(domain, problem, args.search, args.timeout)
    verdict = "optimal" if run.length == optimum else f"optimum {optimum}"
    return [
        f"### Basic model, {joints} joints at 30°",
        "",
        f"- builtin: {'solved' if run.solved else 'NOT solved'} in {run.seconds:.2f} s "
        f"(whole process: parse, ground, search, validate), length {run.length} ({verdict}), "
        f"peak {run.memory_mb:.0f} MB",
        "",
    ]


def run(args: Any) -> int:
    """Run the selected parts and print a Markdown report."""
    from artiplan.fileio import atomic_write_text

    lines = ["## bench planner: builtin vs FD lama-first (same run)", ""]
    if args.grid in ("paper", "both"):
        cells = QUICK_PAPER if args.quick else PAPER_CELLS
        lines += _grid(args, "paper", cells, ["exact", "paper"])
    if args.grid in ("cap", "both"):
        lines += _grid(args, "cap", QUICK_CAP if args.quick else CAP_CELLS, ["exact"])
    lines += _grounding(args.quick)
    lines += _basic(args)
    report = "\n".join(lines)
    sys.stdout.write(report)
    if args.out is not None:
        atomic_write_text(args.out, report)
    return 0
