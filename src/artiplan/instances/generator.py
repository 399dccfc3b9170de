"""Random instances and the experiment suites (paper section 5, and a larger cap grid).

Orientations are sampled per link from a discretised normal distribution, as the paper
says: θ ~ N(μ = 180°, σ = 90°), rounded to the nearest grid orientation and taken mod 360.
Initial and goal configurations are drawn independently from one ``random.Random(seed)``;
the goal is redrawn (at most 100 times) while it equals the initial configuration, so
that no generated task is trivial when the grid has more than one orientation.
Absolute orientations are sampled for both models, so a seed gives the same physical task
in the basic and in the conditional formulation.

With joint limits (docs/explanation/joint-limits.md) the same distribution is conditioned on the
limits link by link: ``l1`` is drawn as above (``j1`` is free), and each further link is
drawn from N(180°, 90°) again until its bend with the previous link is within the limit
(rejection sampling, so each link follows the discretised normal restricted to the
orientations its joint allows). Drawing whole configurations until all bends fit would
almost never succeed beyond a few joints.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Iterator

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances.instance import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits, LimitPreset

#: Mean and standard deviation of the orientation distribution, in degrees.
MEAN_DEG = 180.0
SIGMA_DEG = 90.0
#: Link length of generated objects (the paper's 7-link object has 20 cm links).
LINK_LENGTH_M = 0.2
_GOAL_REDRAWS = 100

PAPER_JOINTS_AT_90 = tuple(range(3, 21))
PAPER_GRID_JOINTS = (5, 10, 15, 20)
PAPER_GRID_STEPS = (90, 60, 30)
CAP_JOINTS = tuple(range(3, 15))
CAP_STEPS = (180, 90, 60, 45, 40, 30, 20, 10)  # 2, 4, 6, 8, 9, 12, 18, 36 orientations
DEFAULT_SEEDS = (1, 2, 3)


def instance_name(
    model: Model,
    variant: Variant,
    joints: int,
    step: int,
    seed: int | None,
    *,
    limits: LimitPreset = LimitPreset.FREE,
) -> str:
    """A readable, sortable name such as ``conditional-exact-j05-s090-seed1`` (with limits:
    ``conditional-exact-wooden-j05-s090-seed1``)."""
    tail = "manual" if seed is None else f"seed{seed}"
    preset = "" if limits is LimitPreset.FREE else f"{limits.value}-"
    return f"{model.value}-{variant.value}-{preset}j{joints:02d}-s{step:03d}-{tail}"


def sample_configuration(rng: random.Random, joints: int, grid: Grid) -> Configuration:
    """Absolute orientations of ``joints`` links from the discretised normal distribution."""
    return Configuration(
        tuple(grid.nearest(rng.normalvariate(MEAN_DEG, SIGMA_DEG)) for _ in range(joints)), grid
    )


def sample_within(rng: random.Random, grid: Grid, limits: BendLimits) -> Configuration:
    """Orientations from the discretised normal distribution, each link redrawn until its
    bend with the previous one is within ``limits`` (see the module docstring)."""
    orientations: list[int] = []
    for joint in range(1, limits.joints + 1):
        while True:
            theta = grid.nearest(rng.normalvariate(MEAN_DEG, SIGMA_DEG))
            previous = orientations[-1] if orientations else 0
            if limits.allows(joint, theta - previous):
                break
        orientations.append(theta)
    return Configuration(tuple(orientations), grid)


def _check_int(value: object, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"{what} must be a whole number, got {value!r}")
    return value


def generate_instance(
    model: Model,
    joints: int,
    step: int,
    seed: int,
    variant: Variant = Variant.EXACT,
    *,
    limits: LimitPreset = LimitPreset.FREE,
    encoding: str | None = None,
) -> Instance:
    """A random instance: ``joints`` links on a ``step``-degree grid, byte-identical per seed,
    within the bend limits of preset ``limits`` (written in PDDL as ``encoding`` says)."""
    joints = _check_int(joints, "number of joints")
    if joints < 1:
        raise InputError(f"number of joints must be at least 1, got {joints}")
    grid = Grid(_check_int(step, "angle step"))
    rng = random.Random(_check_int(seed, "seed"))
    bends = limits.limits(joints, grid, encoding)

    def sample() -> Configuration:
        if bends is None:
            return sample_configuration(rng, joints, grid)
        return sample_within(rng, grid, bends)

    initial, goal = sample(), sample()
    for _ in range(_GOAL_REDRAWS):
        if goal != initial or grid.size == 1:
            break
        goal = sample()
    return Instance(
        name=instance_name(model, variant, joints, step, seed, limits=limits),
        obj=ArticulatedObject.uniform(joints, LINK_LENGTH_M, name=f"chain-{joints}"),
        grid=grid,
        initial=initial,
        goal=goal,
        model=model,
        variant=variant,
        seed=seed,
        limits=bends,
    )


def _cells(
    cells: Iterable[tuple[int, int]],
    variant: Variant,
    seeds: Iterable[int],
    models: Iterable[Model],
) -> Iterator[Instance]:
    seen: set[tuple[int, int]] = set()
    seed_list, model_list = list(seeds), list(models)
    for joints, step in cells:
        if (joints, step) in seen:  # the two paper grids share their 90-degree cells
            continue
        seen.add((joints, step))
        for model in model_list:
            for seed in seed_list:
                yield generate_instance(model, joints, step, seed, variant)


def paper_suite(
    variant: Variant = Variant.EXACT,
    seeds: Iterable[int] = DEFAULT_SEEDS,
    models: Iterable[Model] = Model.planar(),
) -> Iterator[Instance]:
    """The paper's grids: j* 3..20 at 90°, and j* ∈ {5,10,15,20} × {90,60,30}° (156 tasks)."""
    cells = [(j, 90) for j in PAPER_JOINTS_AT_90]
    cells += [(j, s) for j in PAPER_GRID_JOINTS for s in PAPER_GRID_STEPS]
    return _cells(cells, variant, seeds, models)


def cap_suite(
    variant: Variant = Variant.EXACT,
    seeds: Iterable[int] = DEFAULT_SEEDS,
    models: Iterable[Model] = Model.planar(),
) -> Iterator[Instance]:
    """The larger grid: 3..14 links × {2,4,6,8,9,12,18,36} orientations (576 tasks)."""
    return _cells([(j, s) for j in CAP_JOINTS for s in CAP_STEPS], variant, seeds, models)
