"""3D tasks (docs/explanation/spatial.md): the frozen :class:`SpatialInstance`,
its seeded generator, and its versioned JSON file.

Every link's absolute orientation is drawn uniformly from the 24 of the cube group, for the
initial and then the goal configuration, from one explicit ``random.Random(seed)``; the goal
is redrawn while it equals the initial configuration. As in the plane, a seed gives the
same physical task in both 3D models. The grid is δ = 90° and nothing else: the cube group
is what makes orientations exact.

File layout (format ``artiplan-instance-3d``, version 1)::

    {"format": "artiplan-instance-3d", "version": 1, "name": …, "model": "conditional3d",
     "seed": 1, "step": 90,
     "object": {"name": …, "lengths": [0.2, …], "base": [0.0, 0.0]},
     "initial": {"orientations": ["px-py", …], "joint_rotations": ["px-py", …]},
     "goal": {…}}

``orientations`` (absolute, l1…ln, named as in the PDDL: where the link's x and y axes
point) is authoritative; ``joint_rotations`` (relative) is for people and must agree.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Any

from artiplan.errors import InputError
from artiplan.formulations import Model
from artiplan.instances.instance import check_instance_name
from artiplan.instances.jsonio import FieldReader, compact_json, read_json
from artiplan.model import CUBE_GROUP, ArticulatedObject, SpatialConfiguration

FORMAT = "artiplan-instance-3d"
VERSION = 1
#: The only angle step of the 3D models.
SPATIAL_STEP = 90
LINK_LENGTH_M = 0.2
_GOAL_REDRAWS = 100


@dataclass(frozen=True, slots=True)
class SpatialInstance:
    """One 3D task, validated on construction; ``seed`` is None for hand-made instances."""

    name: str
    obj: ArticulatedObject
    initial: SpatialConfiguration
    goal: SpatialConfiguration
    model: Model
    seed: int | None = None

    def __post_init__(self) -> None:
        check_instance_name(self.name)
        if not isinstance(self.model, Model) or not self.model.spatial:
            raise InputError("model must be a 3D Model value (basic3d or conditional3d)")
        for label, config in (("initial", self.initial), ("goal", self.goal)):
            if config.joints != self.obj.joints:
                raise InputError(f"{label} configuration has {config.joints} links, "
                                 f"the object {self.obj.joints}")
        if self.seed is not None and (isinstance(self.seed, bool) or not isinstance(self.seed,
                                                                                    int)):
            raise InputError(f"seed must be an integer or null, got {self.seed!r}")

    def to_json(self) -> str:
        """The versioned JSON text of this instance (see the module docstring)."""
        return spatial_to_json(self)


def spatial_instance_name(model: Model, joints: int, seed: int | None) -> str:
    """A readable, sortable name such as ``conditional3d-j04-s090-seed1``."""
    tail = "manual" if seed is None else f"seed{seed}"
    return f"{model.value}-j{joints:02d}-s{SPATIAL_STEP:03d}-{tail}"


def sample_spatial_configuration(rng: random.Random, joints: int) -> SpatialConfiguration:
    """Absolute orientations of ``joints`` links, uniform over the cube group."""
    return SpatialConfiguration(tuple(rng.randrange(len(CUBE_GROUP)) for _ in range(joints)))


def check_spatial_step(step: int) -> None:
    """The 3D models exist at δ = 90° only; any other step is an InputError."""
    if step != SPATIAL_STEP:
        raise InputError(f"the 3D models need --step {SPATIAL_STEP} (orientations are the 24 "
                         f"rotations of the cube), got {step}")


def generate_spatial_instance(model: Model, joints: int, seed: int,
                              step: int = SPATIAL_STEP) -> SpatialInstance:
    """A random 3D task of ``joints`` links, byte-identical per seed."""
    check_spatial_step(step)
    for value, what in ((joints, "number of joints"), (seed, "seed")):
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"{what} must be a whole number, got {value!r}")
    if joints < 1:
        raise InputError(f"number of joints must be at least 1, got {joints}")
    rng = random.Random(seed)
    initial = sample_spatial_configuration(rng, joints)
    goal = sample_spatial_configuration(rng, joints)
    for _ in range(_GOAL_REDRAWS):
        if goal != initial:
            break
        goal = sample_spatial_configuration(rng, joints)
    return SpatialInstance(
        name=spatial_instance_name(model, joints, seed),
        obj=ArticulatedObject.uniform(joints, LINK_LENGTH_M, name=f"chain-{joints}"),
        initial=initial, goal=goal, model=model, seed=seed,
    )


def spatial_to_json(instance: SpatialInstance) -> str:
    """Deterministic JSON text (fixed key order, two-space indent, final newline)."""
    document: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "name": instance.name,
        "model": instance.model.value,
        "seed": instance.seed,
        "step": SPATIAL_STEP,
        "object": {"name": instance.obj.name, "lengths": list(instance.obj.lengths),
                   "base": list(instance.obj.base)},
        "initial": _configuration(instance.initial),
        "goal": _configuration(instance.goal),
    }
    return compact_json(document)


def _configuration(config: SpatialConfiguration) -> dict[str, list[str]]:
    return {"orientations": list(config.names()), "joint_rotations": list(config.relative_names())}


def _read_configuration(read: FieldReader, document: Any, key: str) -> SpatialConfiguration:
    table = read.get(document, key, dict, "")
    names = read.get(table, "orientations", list, key)
    if not all(isinstance(n, str) for n in names):
        raise read.fail(f"{key}.orientations must be orientation names such as px-py")
    try:
        config = SpatialConfiguration.from_names(names)
    except InputError as exc:
        raise read.fail(f"{key}.orientations: {exc.message}") from None
    if "joint_rotations" in table and table["joint_rotations"] != list(config.relative_names()):
        raise read.fail(f"{key}.joint_rotations disagree with {key}.orientations")
    return config


def spatial_from_json(text: str, source: str = "<string>") -> SpatialInstance:
    """Parse 3D instance JSON; malformed text or fields raise InputError naming ``source``."""
    document = read_json(text, source)
    read = FieldReader(source)
    read.version(document, FORMAT, (VERSION,), "3D instance")
    try:
        model = Model.parse(read.get(document, "model", str, ""), spatial=True)
        check_spatial_step(read.get(document, "step", int, ""))
        obj, seed = read.articulated_object(document), read.seed(document)
        return SpatialInstance(read.get(document, "name", str, ""), obj,
                               _read_configuration(read, document, "initial"),
                               _read_configuration(read, document, "goal"), model, seed)
    except InputError as exc:
        if exc.file is not None:
            raise
        raise read.fail(exc.message) from None
