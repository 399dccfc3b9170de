"""``artiplan bench cap``: the 3..14 links × {2,…,36} orientations grid (contract 4's cap_suite).

Same pipeline as ``bench paper`` (optima, journaled runs, resume, parallel/Dask); the report
is one table per model and planner: rows j*, columns the number of orientations g.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from artiplan.bench.paper import _int_list, _name_list, add_common_arguments, check_common
from artiplan.bench.stats import Row, cells, supported_planners
from artiplan.errors import InputError

DEFAULT_PLANNERS = ("builtin", "exact", "fd-lama-first")


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench cap``."""
    add_common_arguments(parser, "bench-cap")
    parser.add_argument("--models", type=_name_list, default=("basic", "conditional"),
                        help="comma-separated models (default basic,conditional)")
    parser.add_argument("--seeds", type=int, default=3, help="instances per cell (default 3)")
    parser.add_argument("--joints", type=_int_list, default=None,
                        help="keep only these j* of the grid")
    parser.add_argument("--steps", type=_int_list, default=None,
                        help="keep only these g* (degrees) of the grid")
    parser.add_argument("--variant", choices=["exact", "paper"], default="exact")


def render(rows: Sequence[Row], cutoff: float) -> str:
    """Markdown: per model and planner, solved/runs and mean CPU per (j*, orientations)."""
    out = ["# artiplan: capability grid (3..14 links × 2..36 orientations)", "",
           f"Cutoff {cutoff:g} CPU s. Cell: solved/runs, mean CPU s (unsolved = cutoff).", ""]
    for model in dict.fromkeys(r["model"] for r in rows):
        mine = [r for r in rows if r["model"] == model]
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


def run(args: argparse.Namespace) -> int:
    """Run the grid, then write ``report.md``; returns the exit code."""
    from artiplan.bench.experiments import key_of, write_instances
    from artiplan.bench.paper import resolve_planners
    from artiplan.bench.sweep import sweep_with_optima
    from artiplan.fileio import atomic_write_text
    from artiplan.formulations import Model, Variant
    from artiplan.instances import cap_suite

    jobs = check_common(args)
    planners = resolve_planners(args.planners, DEFAULT_PLANNERS)
    if args.seeds < 1:
        raise InputError(f"--seeds must be at least 1, got {args.seeds}")
    try:
        models = [Model(m) for m in args.models]
    except ValueError:
        raise InputError(f"--models: choose among basic, conditional ({args.models})") from None
    timeout = args.timeout if args.timeout is not None else 60.0
    instances = [i for i in cap_suite(Variant(args.variant), range(1, args.seeds + 1), models)
                 if (args.joints is None or i.obj.joints in args.joints)
                 and (args.steps is None or i.grid.step in args.steps)]
    if not instances:
        raise InputError("--joints/--steps leave no cell of the grid")
    output: Path = args.output
    output.mkdir(exist_ok=True)
    (output / "instances").mkdir(exist_ok=True)
    texts = write_instances(instances, output / "instances")
    keys = [key_of(i, "cap", p) for i in instances for p in planners]
    rows = sweep_with_optima(keys, texts, output, timeout, resume=args.resume, jobs=jobs,
                             dask_address=args.dask, stream=sys.stderr,
                             retry_errors=args.retry_errors)
    atomic_write_text(output / "report.md", render(rows, timeout))
    print(f"wrote {output / 'results.csv'} ({len(rows)} runs) and report.md", file=sys.stderr)
    return 0
