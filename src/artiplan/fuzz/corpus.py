"""The fuzz suite's seed corpus: real tasks and plans that the mutations start from.

Three sources (docs/how-to/fuzz.md): tasks generated here (both planar models and both
variants, a 3D model, each with its exact plan and its ``instance.json``), directories laid
out like ``tests/fixtures/pddl`` (``NAME/domain.pddl``, problems ``NAME/*.pddl``, plans
``NAME/<problem>*.plan``), and the authors' TERIYAKI data set (``domains/domain_m_0.pddl``,
``problems/``, Probe's ``plans/probe-nomacro/``) when it is given.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path


class SeedKind(enum.Enum):
    """What a seed is run as: PDDL files (``validate``/``solve``) or an instance file."""

    PDDL = "pddl"
    INSTANCE = "instance"


@dataclass(frozen=True, slots=True)
class Seed:
    """One corpus entry: its name and the bytes of its files (``instance`` for INSTANCE)."""

    name: str
    kind: SeedKind
    domain: bytes = b""
    problem: bytes = b""
    plan: bytes = b""
    instance: bytes = b""


def generated_seeds() -> list[Seed]:
    """Small generated tasks with their optimal plans, and their instance files."""
    from artiplan.exact import solve_instance
    from artiplan.formulations import Model, Variant
    from artiplan.instances import generate_instance, generate_spatial_instance, task_texts

    seeds = []
    for model, variant, joints, step in ((Model.BASIC, Variant.EXACT, 3, 90),
                                         (Model.CONDITIONAL, Variant.EXACT, 4, 90),
                                         (Model.CONDITIONAL, Variant.PAPER, 3, 60)):
        instance = generate_instance(model, joints, step, 1, variant)
        domain, problem = task_texts(instance)
        plan = solve_instance(instance).to_ipc()
        seeds.append(Seed(instance.name, SeedKind.PDDL, domain.encode(), problem.encode(),
                          plan.encode()))
        seeds.append(Seed(f"{instance.name}.json", SeedKind.INSTANCE,
                          instance=instance.to_json().encode()))
    spatial = generate_spatial_instance(Model.CONDITIONAL3D, 2, 1)
    domain, problem = task_texts(spatial)
    seeds.append(Seed(spatial.name, SeedKind.PDDL, domain.encode(), problem.encode()))
    seeds.append(Seed(f"{spatial.name}.json", SeedKind.INSTANCE,
                      instance=spatial.to_json().encode()))
    return seeds


def _plan_for(folder: Path, problem: Path) -> bytes:
    plans = sorted(folder.glob(f"{problem.stem}*.plan"))
    return plans[0].read_bytes() if plans else b""


def directory_seeds(root: Path) -> Iterator[Seed]:
    """Every ``NAME/domain.pddl`` under ``root`` with each problem beside it."""
    for domain in sorted(root.glob("*/domain.pddl")):
        folder = domain.parent
        for problem in sorted(folder.glob("*.pddl")):
            if problem.name != "domain.pddl":
                yield Seed(f"{folder.name}/{problem.stem}", SeedKind.PDDL, domain.read_bytes(),
                           problem.read_bytes(), _plan_for(folder, problem))


def teriyaki_seeds(root: Path, count: int = 12) -> Iterator[Seed]:
    """The first ``count`` TERIYAKI problems with the gripper domain and Probe's plan."""
    domain = root / "domains" / "domain_m_0.pddl"
    if not domain.is_file():
        return
    text = domain.read_bytes()
    for problem in sorted((root / "problems").glob("p*.pddl"))[:count]:
        plan = root / "plans" / "probe-nomacro" / f"{problem.stem}.plan"
        yield Seed(f"teriyaki/{problem.stem}", SeedKind.PDDL, text, problem.read_bytes(),
                   plan.read_bytes() if plan.is_file() else b"")


def load_corpus(directories: Iterable[Path], teriyaki: Path | None) -> list[Seed]:
    """The whole corpus: generated seeds, then each directory's, then TERIYAKI's."""
    seeds = generated_seeds()
    for directory in directories:
        seeds.extend(directory_seeds(directory))
    if teriyaki is not None:
        seeds.extend(teriyaki_seeds(teriyaki))
    return seeds
