"""``artiplan bench ipc DIR``: builtin against FD lama-first on a directory of classical tasks.

``DIR`` has the layout of the public IPC collections: one folder per domain holding
``domain.pddl`` and its problems, or a domain file per problem (``domain_p01.pddl``,
``p01-domain.pddl``, …). Every problem runs with every planner (default builtin and
fd-lama-first), each as a whole process under the same CPU cutoff and memory cap, one
problem after the other so that both see the same load; every returned plan is checked by
the real VAL, whose final value is the plan's cost. ``results.csv`` is a journal
(``--resume`` keeps finished runs); ``report.md`` gives per domain and overall: coverage,
invalid plans, crashes (status ``error``) and the median ratios
(wall and CPU seconds, cost) on the problems both solved.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import SweepOptions, name_list, option
from artiplan.bench.records import COLUMNS
from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord
    from artiplan.bench.spec import Task

DEFAULT_PLANNERS = ("builtin", "fd-lama-first")
IPC_COLUMNS = (*COLUMNS, "domain_file", "cost")
#: The peer every ratio divides by.
PEER = "fd-lama-first"


@dataclass(frozen=True, slots=True)
class IpcOptions(SweepOptions):
    """The options of ``bench ipc``: the shared sweep options, then the collection's."""

    directory: Path = option(Path("."), "the benchmark directory: one folder per domain",
                             positional=True, metavar="DIR")
    output: Path = option(Path("bench-ipc"), "output directory (default bench-ipc)",
                          short="-o")
    timeout: float | None = option(30.0, "cutoff in CPU seconds per run (default 30)",
                                   parse=values.seconds)
    jobs: int | None = option(1, "parallel runs (default 1: timings are ratios)",
                              parse=values.jobs)
    memory: int = option(4000, "memory cap per run in MB (default 4000)",
                         parse=values.megabytes)
    problems_per_domain: int | None = option(None, "only the first N problems of each domain",
                                             parse=values.count)
    domains: tuple[str, ...] | None = option(None, "only these domain folders",
                                             parse=name_list)


@dataclass(frozen=True, slots=True)
class Instance:
    """One problem of the collection and the domain file it goes with."""

    domain: str
    problem: Path
    domain_file: Path


def _natural(path: Path) -> tuple[object, ...]:
    """``p2`` before ``p10``: digit runs compare as numbers."""
    return tuple(int(part) if part.isdigit() else part
                 for part in re.split(r"(\d+)", path.name.lower()))


def domain_file_for(problem: Path) -> Path | None:
    """The domain file of ``problem``: a per-problem one if present, else ``domain.pddl``."""
    stem, folder = problem.stem, problem.parent
    prefix = stem.split("-")[0]
    names = [f"domain_{stem}.pddl", f"{stem}-domain.pddl", f"domain-{stem}.pddl",
             f"{stem}_domain.pddl", f"{prefix}-domain.pddl", f"domain_{prefix}.pddl",
             "domain.pddl"]
    return next((folder / name for name in names if (folder / name).is_file()), None)


def discover(directory: Path, per_domain: int | None,
             domains: Sequence[str] | None = None) -> list[Instance]:
    """The problems of every domain folder of ``directory`` (in natural order, the first
    ``per_domain`` of each); a problem without a domain file is left out."""
    if not directory.is_dir():
        raise InputError("not a directory", file=str(directory))
    folders = sorted((p for p in directory.iterdir() if p.is_dir()), key=_natural)
    if domains is not None:
        unknown = sorted(set(domains) - {p.name for p in folders})
        if unknown:
            raise InputError(f"no domain folder {', '.join(unknown)}", file=str(directory))
        folders = [p for p in folders if p.name in domains]
    found: list[Instance] = []
    for folder in folders:
        problems = sorted((p for p in folder.glob("*.pddl") if "domain" not in p.name.lower()),
                          key=_natural)
        paired = [(p, domain_file_for(p)) for p in problems]
        chosen = [(p, d) for p, d in paired if d is not None][:per_domain]
        found += [Instance(folder.name, p, d) for p, d in chosen]
    if not found:
        raise InputError("no domain folder with PDDL problems here", file=str(directory))
    return found


def _tasks(instances: Sequence[Instance], planners: Sequence[str], timeout: float,
           memory: int, options_of: Mapping[str, tuple[tuple[str, str], ...]]) -> list[Task]:
    from artiplan.bench.spec import Referee, RunKey, Task
    from artiplan.fileio import read_text

    tasks = []
    for number, instance in enumerate(instances, 1):
        domain_text = read_text(instance.domain_file, "PDDL domain")
        problem_text = read_text(instance.problem, "PDDL problem")
        extra = (("domain_file", instance.domain_file.name),)
        for planner in planners:
            key = RunKey("ipc", instance.domain, instance.problem.stem, 0, 0, number, planner)
            tasks.append(Task(key, domain_text, problem_text, timeout, memory_mb=memory,
                              extra=extra, options=options_of.get(planner, ()),
                              referee=Referee.VAL))
    return tasks


def _ratio(values: Sequence[float]) -> str:
    import statistics

    return f"{statistics.median(values):.2f}" if values else "–"


def cost_ratio(mine: float, peer: float) -> float:
    """``mine / peer``; against a zero-cost peer plan, 1 for another and ``mine + 1`` else."""
    if peer:
        return mine / peer
    return 1.0 if not mine else mine + 1.0


def _cost(run: RunRecord) -> float | None:
    text = run.column("cost")
    return float(text) if run.solved and text else None


def _row(name: str, runs: Sequence[RunRecord], planners: Sequence[str]) -> str:
    """One table row: per planner solved/invalid/crashes, then each one's ratios to the peer."""
    from artiplan.engines.protocol import Status

    cells = [name, str(len({r.key.cell for r in runs}))]
    by_planner = {p: {r.key.cell: r for r in runs if r.key.planner == p} for p in planners}
    for planner in planners:
        own = list(by_planner[planner].values())
        cells += [str(sum(r.solved for r in own)), str(sum(r.valid is False for r in own)),
                  str(sum(r.status is Status.ERROR for r in own))]
    peer = by_planner.get(PEER, {})
    for planner in (p for p in planners if p != PEER and PEER in planners):
        walls, cpus, costs = [], [], []
        for cell, ours in by_planner[planner].items():
            theirs = peer.get(cell)
            if theirs is None or not (ours.solved and theirs.solved):
                continue
            walls.append(ours.wall / max(theirs.wall, 1e-3))
            cpus.append(ours.cpu / max(theirs.cpu, 1e-3))
            mine, peer_cost = _cost(ours), _cost(theirs)
            if mine is not None and peer_cost is not None:
                costs.append(cost_ratio(mine, peer_cost))
        cells += [_ratio(walls), _ratio(cpus), _ratio(costs)]
    return "| " + " | ".join(cells) + " |"


def render(runs: Sequence[RunRecord], planners: Sequence[str], cutoff: float,
           memory: int) -> str:
    """Markdown: per domain and overall, coverage, invalid plans, crashes and ratios."""
    others = [p for p in planners if p != PEER and PEER in planners]
    head = ["domain", "problems"]
    for planner in planners:
        head += [f"{planner} solved", "invalid", "crashes"]
    for planner in others:
        head += [f"wall {planner} / {PEER}", "CPU", "cost"]
    out = ["# Classical planning benchmark (IPC layout)", "",
           f"Cutoff {cutoff:g} CPU s and {memory} MB per run, every run a whole process, "
           "every plan checked by VAL (its final value is the cost). Ratios are medians over "
           "the problems both planners solved, of wall and CPU seconds of the whole process "
           "and of the cost.",
           "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    domains = list(dict.fromkeys(r.key.model for r in runs))
    out += [_row(d, [r for r in runs if r.key.model == d], planners) for d in domains]
    out.append(_row("**all**", runs, planners))
    solved = {p: sum(r.solved for r in runs if r.key.planner == p) for p in planners}
    for planner in others:
        if solved[PEER]:
            share = 100.0 * solved[planner] / solved[PEER]
            out += ["", f"Coverage {planner} / {PEER}: {solved[planner]} / {solved[PEER]} "
                        f"= {share:.1f} %."]
    failures = [r for r in runs if not r.solved]
    if failures:
        out += ["", "Not solved:", ""]
        out += [f"- {r.key.model}/{r.key.variant} {r.key.planner}: {r.status.value}"
                + ("" if r.valid is not False else " (plan rejected by VAL)")
                + (f": {r.message[:120]}" if r.message else "") for r in failures]
    return "\n".join(out) + "\n"


def run(options: IpcOptions, log: TextIO) -> str:
    """Run the planners on the collection; write results.csv and report.md."""
    from artiplan.bench.sweep import (
        check_sweep,
        named_planners,
        planner_options,
        resolve_planners,
        sweep,
    )
    from artiplan.fileio import atomic_write_text

    jobs = check_sweep(options)
    named = named_planners(options)
    planners = resolve_planners(options.planners, DEFAULT_PLANNERS, log, named)
    instances = discover(options.directory, options.problems_per_domain, options.domains)
    timeout = options.timeout if options.timeout is not None else 30.0
    output = options.output
    output.mkdir(exist_ok=True)
    tasks = _tasks(instances, planners, timeout, options.memory, planner_options(named))
    runs = sweep(tasks, output / "results.csv",
                 resume=options.resume, jobs=jobs, dask_address=options.dask, stream=log,
                 label="runs", columns=IPC_COLUMNS, retry_errors=options.retry_errors)
    report = render(runs, planners, timeout, options.memory)
    atomic_write_text(output / "report.md", report)
    log.write(f"wrote {output / 'results.csv'} ({len(runs)} runs) and report.md\n")
    return report
