"""``artiplan bench paper``: the paper's section-5 experiments, report and figures.

Phase 1 runs the exact solver once per instance (``DIR/optima.csv``) for the optimum column;
phase 2 runs every planner (``DIR/results.csv``); then ``report.md`` and the figures.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path
from typing import Any

from artiplan.bench.experiments import (
    EXPERIMENTS,
    PaperConfig,
    prepare_instances,
    run_keys,
)
from artiplan.errors import InputError


def _int_list(text: str) -> tuple[int, ...]:
    try:
        values = tuple(int(part) for part in text.split(",") if part.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated integers, got {text!r}"
        ) from None
    if not values:
        raise argparse.ArgumentTypeError("expected at least one integer")
    return values


def _name_list(text: str) -> tuple[str, ...]:
    return tuple(part.strip() for part in text.split(",") if part.strip())


def add_common_arguments(parser: Any, default_dir: str) -> None:
    """Options shared by every sweep: output, planners, cutoff, parallelism, resume."""
    parser.add_argument("-o", "--output", type=Path, default=Path(default_dir),
                        help=f"output directory (default {default_dir})")
    parser.add_argument("--planners", type=_name_list, default=None,
                        help="comma-separated registry names")
    parser.add_argument("--timeout", type=float, default=None, help="cutoff in CPU seconds")
    parser.add_argument("--jobs", type=int, default=None,
                        help="parallel runs on this machine (default: number of cores)")
    parser.add_argument("--dask", metavar="ADDRESS", default=None,
                        help="run on a Dask cluster, e.g. tcp://host:8786")
    parser.add_argument("--resume", action="store_true",
                        help="keep finished runs in DIR/results.csv and run only the rest")
    parser.add_argument("--retry-errors", action="store_true",
                        help="with --resume, also re-run the runs that ended in error")


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench paper``."""
    add_common_arguments(parser, "bench-paper")
    parser.add_argument("--quick", action="store_true",
                        help="CI/demo size: j* 3..6, one seed, 20 s cutoff, 3 planners")
    parser.add_argument("--variant", choices=["exact", "paper"], default="exact",
                        help="formulation variant of the conditional model (default exact)")
    parser.add_argument("--joints", type=_int_list, default=None,
                        help="override the j* values of E1/E2 (and of E3)")
    parser.add_argument("--steps", type=_int_list, default=None,
                        help="override the g* values of E3, in degrees")
    parser.add_argument("--seeds", type=int, default=None,
                        help="instances per cell (seeds 1..N)")
    parser.add_argument("--experiments", type=_name_list, default=None,
                        help=f"subset of {','.join(EXPERIMENTS)}")


def _unusable(name: str) -> str | None:
    """Why planner ``name`` cannot run here (None if it can). Also imports it in the parent,
    so that each forked run starts warm."""
    from artiplan.engines.registry import create

    planner = create(name)
    availability = getattr(planner, "availability", None)
    if callable(availability):
        verdict = availability()
        if not getattr(verdict, "usable", True):
            return str(getattr(verdict, "reason", "not usable"))
    return None


def resolve_planners(requested: tuple[str, ...] | None, default: tuple[str, ...]) -> tuple[
        str, ...]:
    """The planners to run: those requested (all must exist and be usable here), or the
    defaults that are registered and usable (the others are named on stderr)."""
    from artiplan.engines.registry import planner_names

    known = planner_names()
    if requested is None:
        chosen = []
        for name in default:
            why = "not registered" if name not in known else _unusable(name)
            if why is None:
                chosen.append(name)
            else:
                print(f"artiplan bench: skipping planner {name}: {why}", file=sys.stderr)
        if not chosen:
            raise InputError(f"none of the default planners can run ({', '.join(default)})")
        return tuple(chosen)
    unknown = [p for p in requested if p not in known]
    if unknown:
        raise InputError(f"unknown planner(s) {', '.join(unknown)} "
                         f"(known: {', '.join(known) or 'none'})")
    if not requested:
        raise InputError("--planners is empty")
    for name in requested:
        why = _unusable(name)
        if why is not None:
            raise InputError(f"planner {name} cannot run here: {why}")
    return requested


def check_common(args: argparse.Namespace) -> int:
    """Validate the shared options before anything is written; returns the job count."""
    if args.timeout is not None and args.timeout <= 0:
        raise InputError(f"--timeout must be positive, got {args.timeout:g}")
    if args.retry_errors and not args.resume:
        raise InputError("--retry-errors needs --resume")
    jobs: int = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    if jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {jobs}")
    output: Path = args.output
    if output.exists() and not output.is_dir():
        raise InputError("output path exists and is not a directory", file=str(output))
    if not output.parent.exists():
        raise InputError("parent directory does not exist", file=str(output))
    if args.dask:
        from artiplan.bench.runner import check_dask

        check_dask(args.dask)
    return jobs


def config_from(args: argparse.Namespace) -> PaperConfig:
    """The configuration the options describe."""
    config = PaperConfig.quick() if args.quick else PaperConfig()
    changes: dict[str, Any] = {"variant": args.variant,
                               "planners": resolve_planners(args.planners, config.planners)}
    if args.timeout is not None:
        changes["timeout"] = args.timeout
    if args.joints is not None:
        bad = [j for j in args.joints if j < 1]
        if bad:
            raise InputError(f"--joints must be positive, got {bad[0]}")
        changes["sweep_joints"] = args.joints
        changes["grid_joints"] = args.joints
    if args.steps is not None:
        bad = [s for s in args.steps if s <= 0 or 360 % s]
        if bad:
            raise InputError(f"--steps: {bad[0]} does not divide 360")
        changes["grid_steps"] = args.steps
    if args.seeds is not None:
        if args.seeds < 1:
            raise InputError(f"--seeds must be at least 1, got {args.seeds}")
        changes["seeds"] = tuple(range(1, args.seeds + 1))
    if args.experiments is not None:
        unknown = [e for e in args.experiments if e not in EXPERIMENTS]
        if unknown or not args.experiments:
            raise InputError(f"--experiments: choose among {', '.join(EXPERIMENTS)}")
        changes["experiments"] = args.experiments
    return dataclasses.replace(config, **changes)


def run(args: argparse.Namespace) -> int:
    """Run the sweep, then write ``report.md`` and the figures; returns the exit code."""
    from artiplan.bench import plots, report
    from artiplan.bench.sweep import sweep_with_optima
    from artiplan.fileio import atomic_write_text

    jobs = check_common(args)
    config = config_from(args)
    output: Path = args.output
    output.mkdir(exist_ok=True)
    (output / "instances").mkdir(exist_ok=True)
    keys = run_keys(config)
    texts = prepare_instances(keys, output / "instances")
    rows = sweep_with_optima(keys, texts, output, config.timeout, resume=args.resume,
                             jobs=jobs, dask_address=args.dask, stream=sys.stderr,
                             retry_errors=args.retry_errors)
    # Tables and colours follow the planners' order on the command line, not run order.
    order = {planner: index for index, planner in enumerate(config.planners)}
    rows = sorted(rows, key=lambda row: order.get(row["planner"], len(order)))
    settings = report.Settings(cutoff=config.timeout, variant=config.variant,
                               seeds=len(config.seeds),
                               jobs=f"dask {args.dask}" if args.dask else f"{jobs} local",
                               planners=config.planners)
    atomic_write_text(output / "report.md", report.render(rows, settings))
    plots.fig6(rows, config.timeout, output / "fig6.png")
    plots.fig7(rows, config.timeout, output / "fig7.png")
    plots.quality_plot(rows, config.timeout, output / "quality.png")
    print(f"wrote {output / 'results.csv'} ({len(rows)} runs), report.md, fig6.png, "
          "fig7.png, quality.png", file=sys.stderr)
    return 0

