"""``artiplan bench paper``: the paper's section-5 experiments, report and figures.

Phase 1 runs the exact solver once per instance (``DIR/optima.csv``) for the optimum column;
phase 2 runs every planner (``DIR/results.csv``); then ``report.md`` and the figures.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from artiplan import values
from artiplan.bench.experiments import (
    EXPERIMENTS,
    PaperConfig,
    check_sizes,
    prepare_instances,
    run_keys,
)
from artiplan.bench.options import SweepOptions, joints_list, name_list, option, step_list
from artiplan.errors import InputError


@dataclass(frozen=True, slots=True)
class PaperOptions(SweepOptions):
    """The options of ``bench paper``: the shared sweep options, then the grid's."""

    output: Path = option(Path("bench-paper"), "output directory (default bench-paper)",
                          short="-o")
    quick: bool = option(False, "CI/demo size: j* 3..6, one seed, 20 s cutoff, 3 planners")
    variant: str = option("exact", "formulation variant of the conditional model (default "
                          "exact)", choices=("exact", "paper"))
    joints: tuple[int, ...] | None = option(None, "override the j* values of E1/E2 (and of E3)",
                                            parse=joints_list)
    steps: tuple[int, ...] | None = option(None, "override the g* values of E3, in degrees",
                                           parse=step_list)
    seeds: int | None = option(None, "instances per cell (seeds 1..N)", parse=values.count)
    experiments: tuple[str, ...] | None = option(None, f"subset of {','.join(EXPERIMENTS)}",
                                                 parse=name_list)


def config_from(options: PaperOptions, log: TextIO) -> PaperConfig:
    """The configuration the options describe."""
    from artiplan.bench.sweep import named_planners, resolve_planners

    config = PaperConfig.quick() if options.quick else PaperConfig()
    planners = resolve_planners(options.planners, config.planners, log, named_planners(options))
    changes: dict[str, Any] = {"variant": options.variant, "planners": planners}
    if options.timeout is not None:
        changes["timeout"] = options.timeout
    if options.joints is not None:
        bad = [j for j in options.joints if j < 1]
        if bad:
            raise InputError(f"--joints must be positive, got {bad[0]}")
        changes["sweep_joints"] = options.joints
        changes["grid_joints"] = options.joints
    if options.steps is not None:
        bad = [s for s in options.steps if s <= 0 or 360 % s]
        if bad:
            raise InputError(f"--steps: {bad[0]} does not divide 360")
        changes["grid_steps"] = options.steps
    if options.seeds is not None:
        if options.seeds < 1:
            raise InputError(f"--seeds must be at least 1, got {options.seeds}")
        changes["seeds"] = tuple(range(1, options.seeds + 1))
    if options.experiments is not None:
        unknown = [e for e in options.experiments if e not in EXPERIMENTS]
        if unknown or not options.experiments:
            raise InputError(f"--experiments: choose among {', '.join(EXPERIMENTS)}")
        changes["experiments"] = options.experiments
    return dataclasses.replace(config, **changes)


def run(options: PaperOptions, log: TextIO) -> str:
    """Run the sweep, then write ``report.md`` and the figures (nothing for stdout)."""
    from artiplan.bench import plots, report
    from artiplan.bench.sweep import (
        check_sweep,
        named_planners,
        planner_options,
        sweep_with_optima,
    )
    from artiplan.fileio import atomic_write_text

    jobs = check_sweep(options)
    config = config_from(options, log)
    output = options.output
    keys = run_keys(config)
    check_sizes(keys)
    output.mkdir(exist_ok=True)
    (output / "instances").mkdir(exist_ok=True)
    texts = prepare_instances(keys, output / "instances")
    options_of = planner_options(named_planners(options))
    runs = sweep_with_optima(keys, texts, output, config.timeout, options_of,
                             resume=options.resume,
                             jobs=jobs, dask_address=options.dask, stream=log,
                             retry_errors=options.retry_errors)
    # Tables and colours follow the planners' order on the command line, not run order.
    order = {planner: index for index, planner in enumerate(config.planners)}
    runs = sorted(runs, key=lambda run: order.get(run.key.planner, len(order)))
    settings = report.Settings(cutoff=config.timeout, variant=config.variant,
                               seeds=len(config.seeds),
                               jobs=f"dask {options.dask}" if options.dask else f"{jobs} local",
                               planners=config.planners)
    atomic_write_text(output / "report.md", report.render(runs, settings))
    plots.fig6(runs, config.timeout, output / "fig6.png")
    plots.fig7(runs, config.timeout, output / "fig7.png")
    plots.quality_plot(runs, config.timeout, output / "quality.png")
    log.write(f"wrote {output / 'results.csv'} ({len(runs)} runs), report.md, fig6.png, "
              "fig7.png, quality.png\n")
    return ""
