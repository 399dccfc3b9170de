"""``artiplan solve DOMAIN PROBLEM`` or ``artiplan solve INSTANCE.json``: plan and print it.

The plan goes to stdout in IPC form, ending with ``; cost = N (unit cost)``,
``; cost = N (optimal)`` when the planner proved it, or ``; cost = N (general cost)``
(the total-cost) when the problem has a total-cost metric; the statistics (grounded facts
and operators, expansions, time, peak memory) go to stderr as ``;`` comment lines, so
stdout is a plan file. ``--json`` prints one JSON object instead. Progress of a long
search is on stderr.

Exit codes: 0 solved, 2 bad input or unsupported requirement, 3 unsolvable, 4 time limit,
5 memory limit, 6 an incomplete search gave up, 70 internal error (for instance a plan the
validator rejects, or a planner that crashed).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from artiplan.cli.choices import RegistryChoices
from artiplan.cli.values import MEGABYTES, SECONDS
from artiplan.engines.protocol import Limits, PlanResult, Status

#: Status -> exit code (documented in docs/reference/solving.md); ERROR is an internal
#: error, 70.
EXIT_CODES = {
    Status.SOLVED: 0,
    Status.UNSUPPORTED: 2,
    Status.UNSOLVABLE: 3,
    Status.TIMEOUT: 4,
    Status.MEMOUT: 5,
    Status.INCOMPLETE: 6,
}


def _searches() -> Iterable[str]:
    from artiplan.search.registry import SEARCHES

    return SEARCHES


def _heuristics() -> Iterable[str]:
    from artiplan.search.heuristics import HEURISTICS

    return HEURISTICS


def add_parser(subparsers: Any) -> None:
    """Register ``solve``."""
    parser = subparsers.add_parser(
        "solve",
        help="solve a PDDL task (or an instance.json) and print the validated plan",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("task", nargs="+", metavar="FILE", help="DOMAIN PROBLEM, or INSTANCE.json")
    parser.add_argument("--planner", default="builtin", help="registered planner (default builtin)")
    parser.add_argument(
        "--search", choices=RegistryChoices(_searches), metavar="NAME",
        help="builtin search engine: %(choices)s (default: default)",
    )
    parser.add_argument(
        "--heuristic", choices=RegistryChoices(_heuristics), metavar="NAME",
        help="builtin heuristic instead of the engine's own: %(choices)s",
    )
    parser.add_argument("--anytime", action="store_true",
                        help="builtin: improve the plan until the time limit "
                        "(search default-anytime)")
    parser.add_argument("--timeout", type=SECONDS, default=300.0,
                        help="CPU seconds, > 0 and finite (default 300)")
    parser.add_argument("--wall-timeout", type=SECONDS, metavar="SECONDS",
                        help="also limit wall-clock seconds (default: none of its own)")
    parser.add_argument("--memory", type=MEGABYTES, help="memory limit in MB (≥ 1)")
    parser.add_argument("-o", "--output", help="also write the plan to this file (atomically)")
    parser.add_argument("--json", action="store_true", help="print status, plan and stats as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    parser.add_argument(
        "--planner-cmd", action="append", metavar="[NAME=]TEMPLATE",
        help="command template of planner 'command', or NAME=TEMPLATE: a planner called NAME "
        "(repeatable)")
    parser.add_argument(
        "--plan-glob", action="append", metavar="[NAME=]GLOB",
        help="where the command planner (or NAME) writes its plan(s) (repeatable)")
    parser.add_argument("--fd-search", help="Fast Downward search string (planner 'fd')")
    parser.add_argument("--force", action="store_true",
                        help="generate an instance's PDDL beyond the size limit "
                             "(docs/explanation/limits.md)")
    parser.set_defaults(func=run)


def _progress(engine: str, counters: Mapping[str, float | int]) -> None:
    text = " ".join(f"{k}={v}" for k, v in counters.items())
    print(f"artiplan: {engine}: {text}", file=sys.stderr, flush=True)


def _solve_guarded(planner: Any, domain: Path, problem: Path, limits: Limits,
                   cpu_started: float) -> PlanResult:
    """``planner.solve``; the built-in planner (in this process) under the CPU backstop
    of :mod:`artiplan.cli.cpu_guard` (a timeout if it fires). ``cpu_started``: the process
    CPU time at which the command began (:func:`artiplan.cli.main.main`)."""
    from artiplan.cli.cpu_guard import CpuLimitReached, cpu_guard, planner_budget
    from artiplan.engines.builtin import BuiltinPlanner  # loaded already when it is one

    if not isinstance(planner, BuiltinPlanner):
        outcome: PlanResult = planner.solve(domain, problem, limits)
        return outcome
    if limits.cpu_seconds is not None:
        # The limit is the command's, as RLIMIT_CPU counts it for an external planner:
        # the interpreter's start, the imports and the parse above are spent already.
        spent = time.process_time() - cpu_started
        left = planner_budget(max(limits.cpu_seconds - spent, 0.001))
        limits = dataclasses.replace(limits, cpu_seconds=left)
    wall_started = time.perf_counter()
    try:
        with cpu_guard(limits.cpu_seconds):
            result: PlanResult = planner.solve(domain, problem, limits)
            return result
    except CpuLimitReached:
        # The planner's own counters are lost with its frame; the process's are the report.
        from artiplan.usage import peak_memory_mb

        return PlanResult(Status.TIMEOUT, planner.name,
                          message="time limit reached (CPU backstop)",
                          cpu_seconds=time.process_time() - cpu_started,
                          wall_seconds=time.perf_counter() - wall_started,
                          peak_memory_mb=peak_memory_mb())


def _planner_options(args: argparse.Namespace) -> dict[str, Any]:
    options: dict[str, Any] = {}
    if args.planner == "builtin":
        if args.search:
            options["search"] = args.search
        elif args.anytime:
            options["search"] = "default-anytime"
        if args.heuristic:
            options["heuristic"] = args.heuristic
        if not args.quiet:
            options["progress"] = _progress
    else:
        from artiplan.engines.command import command_options
        from artiplan.engines.registry import planner_names
        from artiplan.errors import InputError

        if args.search or args.heuristic or args.anytime:
            raise InputError("--search, --heuristic and --anytime apply to the builtin "
                             "planner only")
        commands = command_options(args.planner_cmd or (), args.plan_glob or (),
                                   planner_names())
        if args.planner in commands.named:
            return dict(commands.named[args.planner].options())
        # Unset ones are None, which the registry drops.
        options.update(planner_cmd=commands.template, plan_glob=commands.plan_glob,
                       fd_search=args.fd_search)
    return options


def _stats_lines(result: PlanResult) -> list[str]:
    lines = [
        f"; planner: {result.planner}",
        f"; status: {result.status.value}",
        f"; wall time: {result.wall_seconds:.3f} s",
        f"; cpu time: {result.cpu_seconds:.3f} s",
        f"; peak memory: {result.peak_memory_mb:.1f} MB",
    ]
    names = {
        "facts": "grounded facts",
        "operators": "grounded operators",
        "conditional_effects": "conditional effects",
        "ground_seconds": "grounding time (s)",
        "expansions": "expansions",
        "evaluations": "evaluations",
    }
    for key, label in names.items():
        if key in result.stats:
            lines.append(f"; {label}: {result.stats[key]}")
    return lines


def _readable_again(path: Path, text: str, copy: Path) -> Path:
    """``path`` if the planner can read it again, else a copy of ``text`` (a pipe such as
    ``<(…)`` was read once already, by the check above)."""
    if path.is_file():
        return path
    copy.write_text(text, encoding="utf-8")
    return copy


def _solve(args: argparse.Namespace, domain: Path, problem: Path) -> int:
    from artiplan.engines import registry
    from artiplan.errors import InternalError
    from artiplan.fileio import atomic_write_text, read_text
    from artiplan.pddl.checks import domain_mismatch
    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.validate.costs import plan_cost

    # Parse first, so bad input is one `file:line: cause` line (exit 2) for every planner
    # (planners report it as a status, which would lose the line).
    texts = (read_text(domain, "PDDL file"), read_text(problem, "PDDL file"))
    parsed_domain = parse_domain(texts[0], str(domain))
    parsed_problem = parse_problem(texts[1], str(problem), parsed_domain)
    mismatch = domain_mismatch(parsed_domain, parsed_problem)
    if mismatch is not None:  # first, so that a surprising status below is explained
        print(f"artiplan: warning: {problem}: {mismatch}", file=sys.stderr)
    planner = registry.create(args.planner, **_planner_options(args))
    limits = Limits(cpu_seconds=args.timeout, wall_seconds=args.wall_timeout,
                    memory_mb=args.memory)
    with tempfile.TemporaryDirectory(prefix="artiplan-solve-input-") as tmp:
        files = [_readable_again(path, text, Path(tmp) / name) for path, text, name in
                 zip((domain, problem), texts, ("domain.pddl", "problem.pddl"), strict=True)]
        result = _solve_guarded(planner, files[0], files[1], limits, args.cpu_started)
    if result.status is Status.ERROR:
        raise InternalError(f"planner {result.planner} failed: {result.message}")
    plan_text = ""
    cost = None
    if result.status is Status.SOLVED and result.plan is not None:
        # `; cost = N (optimal)` (issue 3); `(general cost)` under a total-cost metric.
        cost = plan_cost(parsed_domain, parsed_problem, result.plan)
        plan_text = result.plan.to_ipc(comment=cost.comment(result.optimal))
        if args.output:
            atomic_write_text(args.output, plan_text)
    if args.json:
        payload = {
            "status": result.status.value,
            "planner": result.planner,
            "optimal": result.optimal,
            "plan": [str(s) for s in result.plan] if result.plan is not None else None,
            "cost": cost.value if cost is not None else None,
            "wall_seconds": round(result.wall_seconds, 4),
            "cpu_seconds": round(result.cpu_seconds, 4),
            "peak_memory_mb": round(result.peak_memory_mb, 1),
            "message": result.message,
            "stats": dict(result.stats),
        }
        sys.stdout.write(json.dumps(payload, indent=2) + "\n")
    else:
        sys.stdout.write(plan_text)
        sys.stderr.write("\n".join(_stats_lines(result)) + "\n")
    if result.status is not Status.SOLVED:
        message = result.message or result.status.value
        print(f"artiplan: {result.status.value}: {message}", file=sys.stderr)
    return EXIT_CODES.get(result.status, 70)


def _is_instance(path: Path) -> bool:
    """Whether ``path`` looks like an instance file (JSON) rather than PDDL."""
    if path.suffix.lower() == ".json":
        return True
    if not path.is_file():
        return False  # a pipe (<(…)) is read once, by the PDDL reader
    try:
        with path.open("rb") as handle:
            head = handle.read(4096).lstrip(b"\xef\xbb\xbf \t\r\n")
    except OSError:
        return False  # reading it again will give the one-line error
    return head.startswith(b"{")


def run(args: argparse.Namespace) -> int:
    """Solve the task given as two PDDL files, a domain and an instance file, or an
    instance file alone."""
    from artiplan.errors import InputError

    if len(args.task) not in (1, 2):
        raise InputError("give DOMAIN PROBLEM, or one INSTANCE.json")
    given = [Path(name) for name in args.task]
    if not _is_instance(given[-1]):
        if len(given) == 1:
            raise InputError("a PDDL file alone is not a task: a problem file or "
                             "instance.json is expected after the domain", file=str(given[0]))
        return _solve(args, given[0], given[1])
    from artiplan.instances import load_task, write_instance_files
    from artiplan.instances.size import check_instance_size

    instance = load_task(given[-1])
    check_instance_size(instance, force=args.force)
    with tempfile.TemporaryDirectory(prefix="artiplan-solve-") as tmp:
        directory = write_instance_files(instance, Path(tmp) / "task")
        # DOMAIN instance.json: the user's domain with the instance's problem.
        domain = given[0] if len(given) == 2 else directory / "domain.pddl"
        return _solve(args, domain, directory / "problem.pddl")
