"""A planning instance: object, grid, initial and goal configuration, and formulation."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances.jsonio import (
    FORMAT,
    LIMITS_VERSION,
    VERSION,
    FieldReader,
    compact_json,
    read_json,
)
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits

# PDDL names: a letter, then letters, digits, '-' or '_'.
_NAME = re.compile(r"[a-z][a-z0-9_-]*\Z")


def check_instance_name(name: object) -> None:
    """An instance's name must be a PDDL name; anything else is an :class:`InputError`."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise InputError(
            f"instance name {name!r} is not a PDDL name "
            "(a lower-case letter, then letters, digits, '-' or '_')"
        )


@dataclass(frozen=True, slots=True)
class Instance:
    """One task, validated on construction; ``seed`` is None for hand-made instances.

    ``limits`` are the joints' bend limits (None: free); initial and goal must keep them.
    """

    name: str
    obj: ArticulatedObject
    grid: Grid
    initial: Configuration
    goal: Configuration
    model: Model
    variant: Variant = Variant.EXACT
    seed: int | None = None
    limits: BendLimits | None = None

    def __post_init__(self) -> None:
        check_instance_name(self.name)
        if not isinstance(self.model, Model) or not isinstance(self.variant, Variant):
            raise InputError("model and variant must be Model and Variant values")
        if self.model.spatial:
            raise InputError(f"a planar instance cannot use the 3D model {self.model.value!r}")
        for label, config in (("initial", self.initial), ("goal", self.goal)):
            if config.grid != self.grid:
                raise InputError(
                    f"{label} configuration is on a {config.grid.step}-degree grid, "
                    f"the instance on {self.grid.step}"
                )
            if config.joints != self.obj.joints:
                raise InputError(
                    f"{label} configuration has {config.joints} links, the object {self.obj.joints}"
                )
        if self.limits is not None:
            self._check_limits(self.limits)
        bad_seed = isinstance(self.seed, bool) or not isinstance(self.seed, int)
        if self.seed is not None and bad_seed:
            raise InputError(f"seed must be an integer or null, got {self.seed!r}")

    def _check_limits(self, limits: BendLimits) -> None:
        if not isinstance(limits, BendLimits):
            raise InputError("limits must be BendLimits or None")
        if limits.grid != self.grid or limits.joints != self.obj.joints:
            raise InputError(
                f"the joint limits are for {limits.joints} joints on a {limits.grid.step}-degree "
                f"grid, the instance has {self.obj.joints} on {self.grid.step}"
            )
        for label, config in (("initial", self.initial), ("goal", self.goal)):
            why = limits.violation(config)
            if why is not None:
                raise InputError(f"the {label} configuration leaves the joint limits: {why}")
        from artiplan.formulations import formulation_of

        formulation_of(self)  # the variant and the encoding must suit the model

    def to_json(self) -> str:
        """The versioned JSON text of this instance (see :mod:`artiplan.instances.jsonio`)."""
        return instance_to_json(self)

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> Instance:
        """Read an instance from JSON text; errors name ``source`` and the cause."""
        return instance_from_json(text, source)


def _configuration(config: Configuration) -> dict[str, list[int]]:
    return {"orientations": list(config.degrees()), "joint_angles": list(config.relative_degrees())}


def instance_to_json(instance: Instance) -> str:
    """Deterministic JSON text (fixed key order, two-space indent, final newline)."""
    document: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION if instance.limits is None else LIMITS_VERSION,
        "name": instance.name,
        "model": instance.model.value,
        "variant": instance.variant.value,
        "seed": instance.seed,
        "step": instance.grid.step,
        "object": {
            "name": instance.obj.name,
            "lengths": list(instance.obj.lengths),
            "base": list(instance.obj.base),
        },
        "initial": _configuration(instance.initial),
        "goal": _configuration(instance.goal),
    }
    if instance.limits is not None:
        document["limits"] = {"preset": instance.limits.preset,
                              "degrees": list(instance.limits.degrees())}
        if instance.limits.encoding is not None:
            document["limits"]["encoding"] = instance.limits.encoding
    return compact_json(document)


def instance_from_json(text: str, source: str = "<string>") -> Instance:
    """Parse instance JSON; malformed text or fields raise InputError naming ``source``."""
    document = read_json(text, source)
    read = FieldReader(source)
    version = read.version(document, FORMAT, (VERSION, LIMITS_VERSION), "instance")
    if version == VERSION and "limits" in document:
        raise read.fail(f"limits need instance version {LIMITS_VERSION}")
    try:
        model = Model.parse(read.get(document, "model", str, ""))
        variant = Variant.parse(read.get(document, "variant", str, ""))
        grid = Grid(read.get(document, "step", int, ""))
        obj = read.articulated_object(document)
        seed = read.seed(document)
        limits = read.limits(document, obj.joints, grid) if "limits" in document else None
        return Instance(
            name=read.get(document, "name", str, ""),
            obj=obj,
            grid=grid,
            initial=read.configuration(document, "initial", grid),
            goal=read.configuration(document, "goal", grid),
            model=model,
            variant=variant,
            seed=seed,
            limits=limits,
        )
    except InputError as exc:
        if exc.file is not None:
            raise
        raise read.fail(exc.message) from None
