"""The paper's experiments (section 5) as lists of run keys, and their instances on disk.

E1: basic model, j* 3..20 at 90°. E2: conditional model, same grid (Fig. 6). E3: both
models, j* ∈ {5,10,15,20} × g* ∈ {90,60,30} (Fig. 7). E4 (quality) reuses the E1–E3 runs.
Three seeds per cell. Every instance also gets one ``exact`` run for the optimum column.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan.bench.spec import RunKey, Task

if TYPE_CHECKING:
    from artiplan.instances import Instance

#: Planners of a full run, when registered: ours plus the paper's SIW and LPG.
DEFAULT_PLANNERS = ("builtin", "exact", "fd-lama-first", "lpg", "bfws", "siw")
QUICK_PLANNERS = ("builtin", "exact", "fd-lama-first")
EXPERIMENTS = ("E1", "E2", "E3")


@dataclass(frozen=True, slots=True)
class PaperConfig:
    """Which cells to run: the full paper grid by default, ``quick()`` for CI and demos."""

    planners: tuple[str, ...] = DEFAULT_PLANNERS
    sweep_joints: tuple[int, ...] = tuple(range(3, 21))
    grid_joints: tuple[int, ...] = (5, 10, 15, 20)
    grid_steps: tuple[int, ...] = (90, 60, 30)
    seeds: tuple[int, ...] = (1, 2, 3)
    timeout: float = 300.0
    variant: str = "exact"
    experiments: tuple[str, ...] = EXPERIMENTS

    @classmethod
    def quick(cls) -> PaperConfig:
        """CI/demo size: small j*, one seed, a 20 s cutoff, three planners."""
        return cls(planners=QUICK_PLANNERS, sweep_joints=(3, 4, 5, 6), grid_joints=(3, 5),
                   grid_steps=(90, 60), seeds=(1,), timeout=20.0)


def cells(config: PaperConfig) -> list[tuple[str, str, int, int]]:
    """(experiment, model, joints, step) of every cell, in run order."""
    result: list[tuple[str, str, int, int]] = []
    if "E1" in config.experiments:
        result += [("E1", "basic", j, 90) for j in config.sweep_joints]
    if "E2" in config.experiments:
        result += [("E2", "conditional", j, 90) for j in config.sweep_joints]
    if "E3" in config.experiments:
        result += [("E3", model, j, step) for model in ("conditional", "basic")
                   for step in config.grid_steps for j in config.grid_joints]
    return result


def run_keys(config: PaperConfig) -> list[RunKey]:
    """Every planner run of the configuration (seed-major so early results span cells)."""
    return [RunKey(experiment, model, config.variant, joints, step, seed, planner)
            for seed in config.seeds
            for experiment, model, joints, step in cells(config)
            for planner in config.planners]


def optimum_key(key: RunKey) -> RunKey:
    """The key of the exact-solver run that gives ``key``'s optimum column."""
    return RunKey("optimum", key.model, key.variant, key.joints, key.step, key.seed, "exact")


def instance_name(key: RunKey) -> str:
    """Directory name of a run's instance under ``DIR/instances``, named as ``artiplan
    generate`` names it (docs/how-to/generate.md)."""
    from artiplan.formulations import Model, Variant
    from artiplan.instances import instance_name as generated_name

    return generated_name(Model(key.model), Variant(key.variant), key.joints, key.step, key.seed)


def check_sizes(keys: Iterable[RunKey]) -> None:
    """Refuse, before anything is written, a sweep with an instance beyond the size guard
    (:mod:`artiplan.instances.size`)."""
    from artiplan.formulations import Model, Variant
    from artiplan.instances.size import BENCH_HINT, check_task_size

    for cell in sorted({(k.model, k.variant, k.joints, k.step) for k in keys}):
        check_task_size(Model(cell[0]), Variant(cell[1]), cell[2], cell[3], hint=BENCH_HINT)


def prepare_instances(keys: Iterable[RunKey], directory: Path) -> dict[str, tuple[str, str]]:
    """Generate each distinct instance with the seeded generator (docs/how-to/generate.md) and write
    it; name → (domain, problem) text."""
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance

    instances = {}
    for key in keys:
        name = instance_name(key)
        if name not in instances:
            instances[name] = generate_instance(Model(key.model), key.joints, key.step,
                                                key.seed, variant=Variant(key.variant))
    return write_instances(instances.values(), directory)


def write_instances(instances: Iterable[Instance], directory: Path) -> dict[str, tuple[str, str]]:
    """Write each instance under ``directory`` (kept if already there); name → PDDL texts."""
    from artiplan.instances import write_instance_files

    texts: dict[str, tuple[str, str]] = {}
    for instance in instances:
        target = directory / instance.name
        if not (target / "problem.pddl").exists():
            write_instance_files(instance, target)
        texts[instance.name] = ((target / "domain.pddl").read_text(encoding="utf-8"),
                                (target / "problem.pddl").read_text(encoding="utf-8"))
    return texts


def key_of(instance: Instance, experiment: str, planner: str) -> RunKey:
    """The run key of ``planner`` on a generated instance."""
    return RunKey(experiment, instance.model.value, instance.variant.value, instance.obj.joints,
                  instance.grid.step, instance.seed if instance.seed is not None else 0, planner)


def tasks_for(
    keys: Sequence[RunKey],
    texts: dict[str, tuple[str, str]],
    timeout: float,
    optima: dict[str, int] | None = None,
    options: Mapping[str, tuple[tuple[str, str], ...]] | None = None,
) -> list[Task]:
    """Self-contained tasks for ``keys``, with the optimum filled in where known and each
    planner's registry ``options`` (a named command planner's template)."""
    result = []
    for key in keys:
        name = instance_name(key)
        domain, problem = texts[name]
        optimum = (optima or {}).get(name)
        result.append(Task(key, domain, problem, timeout, optimum=optimum,
                           options=(options or {}).get(key.planner, ())))
    return result
