"""``artiplan bench cap``: the 3..14 links × {2,…,36} orientations grid (the ``cap`` suite of
docs/how-to/generate.md).

Same pipeline as ``bench paper`` (optima, journaled runs, resume, parallel/Dask); the report
is one table per model and planner: rows j*, columns the number of orientations g.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import SweepOptions, joints_list, name_list, option, step_list
from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.bench.records import RunRecord

DEFAULT_PLANNERS = ("builtin", "exact", "fd-lama-first")


@dataclass(frozen=True, slots=True)
class CapOptions(SweepOptions):
    """The options of ``bench cap``: the shared sweep options, then the grid's."""

    output: Path = option(Path("bench-cap"), "output directory (default bench-cap)", short="-o")
    models: tuple[str, ...] = option(("basic", "conditional"),
                                     "comma-separated models (default basic,conditional)",
                                     parse=name_list)
    seeds: int = option(3, "instances per cell (default 3)", parse=values.count)
    joints: tuple[int, ...] | None = option(None, "keep only these j* of the grid",
                                            parse=joints_list)
    steps: tuple[int, ...] | None = option(None, "keep only these g* (degrees) of the grid",
                                           parse=step_list)
    variant: str = option("exact", "formulation variant (default exact)",
                          choices=("exact", "paper"))


def render(runs: Sequence[RunRecord], cutoff: float) -> str:
    """Markdown: per model and planner, solved/runs and mean CPU per (j*, orientations)."""
    from artiplan.bench.stats import cells, supported_planners

    out = ["# artiplan: capability grid (3..14 links × 2..36 orientations)", "",
           f"Cutoff {cutoff:g} CPU s. Cell: solved/runs, mean CPU s (unsolved = cutoff); "
           "every run timed as a whole process.", ""]
    for model in dict.fromkeys(r.key.model for r in runs):
        mine = [r for r in runs if r.key.model == model]
        table = cells(mine, cutoff)
        steps = sorted({s for (_, _, _, s) in table}, reverse=True)
        joints = sorted({j for (_, _, j, _) in table})
        for planner in supported_planners(mine, model):
            out += [f"## {model} model — `{planner}`", "",
                    "| j* | " + " | ".join(f"g={360 // s}" for s in steps) + " |",
                    "|---|" + "---|" * len(steps)]
            for j in joints:
                entries = []
                for s in steps:
                    c = table.get((planner, model, j, s))
                    entries.append("–" if c is None else f"{c.solved}/{c.runs} {c.mean_cpu:.2f}")
                out.append(f"| {j} | " + " | ".join(entries) + " |")
            out.append("")
    return "\n".join(out) + "\n"


def run(options: CapOptions, log: TextIO) -> str:
    """Run the grid, then write ``report.md`` (nothing for stdout)."""
    from artiplan.bench.experiments import key_of, write_instances
    from artiplan.bench.sweep import (
        start_sweep,
        sweep_with_optima,
    )
    from artiplan.fileio import atomic_write_text
    from artiplan.formulations import Model, Variant
    from artiplan.instances import cap_suite

    start = start_sweep(options, DEFAULT_PLANNERS, log)
    if options.seeds < 1:
        raise InputError(f"--seeds must be at least 1, got {options.seeds}")
    try:
        models = [Model(m) for m in options.models]
    except ValueError:
        raise InputError(f"--models: choose among basic, conditional ({options.models})"
                         ) from None
    timeout = options.timeout if options.timeout is not None else 60.0
    instances = [i for i in cap_suite(Variant(options.variant), range(1, options.seeds + 1),
                                      models)
                 if (options.joints is None or i.obj.joints in options.joints)
                 and (options.steps is None or i.grid.step in options.steps)]
    if not instances:
        raise InputError("--joints/--steps leave no cell of the grid")
    output = options.output
    output.mkdir(exist_ok=True)
    (output / "instances").mkdir(exist_ok=True)
    texts = write_instances(instances, output / "instances")
    keys = [key_of(i, "cap", p) for i in instances for p in start.planners]
    runs = sweep_with_optima(keys, texts, output, timeout, start.options,
                             resume=options.resume, jobs=start.jobs,
                             dask_address=options.dask, stream=log,
                             retry_errors=options.retry_errors)
    atomic_write_text(output / "report.md", render(runs, timeout))
    log.write(f"wrote {output / 'results.csv'} ({len(runs)} runs) and report.md\n")
    return ""
